//! Stage "directions": every dominant wall direction of the storey, and each room's frame.
//!
//! # Algorithm
//! The orientation stage turned the storey so that its main walls follow the axes. Here the
//! wall points are cut into `cell`-metre cells in plan; a cell whose points lie along a line
//! (the principal axis of their covariance holds at least `linearity` of it) votes for that
//! line's direction, weighted by its points. The votes' angles from the main frame's axes
//! (modulo 90°, in (-45°, 45°]) are histogrammed in 0.5° bins; besides the main frame (0°), every
//! peak at least `min_angle` from it and from stronger peaks, carrying at least `min_share` of
//! the votes, is a frame of its own (a wing at 30°, a diagonal wall at 45°). Each such angle is
//! then measured precisely from the points of its cells, with the orientation stage's search.
//!
//! A room takes the frame of most of the wall cells around it: those within `reach` of its
//! labelled points. A room in a wing is rectilinear in the wing's frame, and is seeded, refined
//! and snapped there; walls of other frames that cut it (a diagonal corner, the wing's joint
//! with the main block) are found afterwards ([`super::cuts`]).

use crate::config::Directions as Params;
use crate::geometry::{floor_i64, runs, CellMap};
use crate::scene::ClassPoints;

/// A direction's angle from the main frame's axes, wrapped into (-45°, 45°] (radians).
fn wrap(a: f64) -> f64 {
    let q = std::f64::consts::FRAC_PI_2;
    let a = a.rem_euclid(q);
    if a > q / 2.0 {
        a - q
    } else {
        a
    }
}

/// One cell's vote: its direction (wrapped), its points and where it is.
#[derive(Debug, Clone, Copy)]
struct Vote {
    angle: f64,
    weight: f64,
    centre: [f64; 2],
}

/// Wall point indices by cell, the cells in the order of their keys (as a B-tree would hold
/// them) and each cell's points in the order of the input, laid out in one array.
struct Cells {
    keys: Vec<(i64, i64)>,
    /// The points of cell `c` are `points[start[c]..start[c + 1]]`.
    start: Vec<usize>,
    points: Vec<u32>,
}

impl Cells {
    fn get(&self, key: &(i64, i64)) -> Option<&[u32]> {
        let c = self.keys.binary_search(key).ok()?;
        Some(&self.points[self.start[c]..self.start[c + 1]])
    }
}

/// The votes of the wall cells.
///
/// Each point's cell is looked up once (a run of points in one cell, a scan line's, at once)
/// and numbered; the sums then run over the points in their order into per-cell slots, so each
/// cell adds up its points in the order the per-cell lists of indices used to give them, without
/// a list allocated per cell.
fn votes(walls: &[[f64; 2]], p: &Params) -> (Vec<Vote>, Cells) {
    let key = |q: &[f64; 2]| (floor_i64(q[0] / p.cell), floor_i64(q[1] / p.cell));
    // Cells numbered in the order they are first met, then renumbered in key order.
    let mut number: CellMap<(i64, i64), u32> = Default::default();
    let mut first: Vec<(i64, i64)> = Vec::new();
    let mut id = Vec::with_capacity(walls.len());
    for (k, run) in runs(walls.iter().map(key)) {
        let next = first.len() as u32;
        let c = *number.entry(k).or_insert_with(|| {
            first.push(k);
            next
        });
        id.extend(std::iter::repeat_n(c, run));
    }
    let mut order: Vec<u32> = (0..first.len() as u32).collect();
    order.sort_unstable_by_key(|&c| first[c as usize]);
    let mut rank = vec![0u32; first.len()];
    for (r, &c) in order.iter().enumerate() {
        rank[c as usize] = r as u32;
    }
    for c in id.iter_mut() {
        *c = rank[*c as usize];
    }
    let keys: Vec<(i64, i64)> = order.iter().map(|&c| first[c as usize]).collect();
    let nc = keys.len();
    let mut start = vec![0usize; nc + 1];
    for &c in &id {
        start[c as usize + 1] += 1;
    }
    for c in 0..nc {
        start[c + 1] += start[c];
    }
    let mut next = start.clone();
    let mut points = vec![0u32; walls.len()];
    for (i, &c) in id.iter().enumerate() {
        points[next[c as usize]] = i as u32;
        next[c as usize] += 1;
    }
    // Means, then the centred second moments, each summed over a cell's points in order.
    let count = |c: usize| (start[c + 1] - start[c]) as f64;
    let mut mean = vec![(0.0f64, 0.0f64); nc];
    for (q, &c) in walls.iter().zip(&id) {
        let n = count(c as usize);
        let m = &mut mean[c as usize];
        *m = (m.0 + q[0] / n, m.1 + q[1] / n);
    }
    let mut moments = vec![(0.0f64, 0.0f64, 0.0f64); nc];
    for (q, &c) in walls.iter().zip(&id) {
        let (mx, my) = mean[c as usize];
        let (dx, dy) = (q[0] - mx, q[1] - my);
        let s = &mut moments[c as usize];
        *s = (s.0 + dx * dx, s.1 + dx * dy, s.2 + dy * dy);
    }
    let mut out = Vec::new();
    for c in 0..nc {
        if start[c + 1] - start[c] < 10 {
            continue;
        }
        let n = count(c);
        let (mx, my) = mean[c];
        let (sxx, sxy, syy) = moments[c];
        let tr = sxx + syy;
        let det = sxx * syy - sxy * sxy;
        let disc = (tr * tr / 4.0 - det).max(0.0).sqrt();
        let (l1, l2) = (tr / 2.0 + disc, tr / 2.0 - disc);
        if l1 <= 0.0 || (l1 - l2) / l1 < p.linearity {
            continue;
        }
        let angle = 0.5 * (2.0 * sxy).atan2(sxx - syy);
        out.push(Vote {
            angle: wrap(angle),
            weight: n,
            centre: [mx, my],
        });
    }
    (
        out,
        Cells {
            keys,
            start,
            points,
        },
    )
}

/// The frames of the storey: angles (radians) from the main frame, the main frame (0) first.
pub fn frames(walls: &ClassPoints, p: &Params) -> Vec<f64> {
    let mut out = vec![0.0];
    if !p.enabled || walls.is_empty() {
        return out;
    }
    let (votes, cells) = votes(&walls.xy, p);
    let total: f64 = votes.iter().map(|v| v.weight).sum();
    if total <= 0.0 {
        return out;
    }
    let bin = 0.5f64.to_radians();
    let nb = 180;
    let mut h = vec![0.0f64; nb];
    let index = |a: f64| (((a + std::f64::consts::FRAC_PI_4) / bin) as usize).min(nb - 1);
    for v in &votes {
        h[index(v.angle)] += v.weight;
    }
    let smooth: Vec<f64> = (0..nb)
        .map(|k| h[(k + nb - 1) % nb] + 2.0 * h[k] + h[(k + 1) % nb])
        .collect();
    let mut peaks: Vec<(f64, usize)> = (0..nb)
        .filter(|&k| smooth[k] >= smooth[(k + nb - 1) % nb] && smooth[k] > smooth[(k + 1) % nb])
        .map(|k| (smooth[k] / 4.0, k))
        .filter(|&(w, _)| w >= p.min_share * total)
        .collect();
    peaks.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
    let far = |a: f64, b: f64| wrap(a - b).abs() >= p.min_angle.to_radians();
    for (_, k) in peaks {
        let centre = (k as f64 + 0.5) * bin - std::f64::consts::FRAC_PI_4;
        if !out.iter().all(|&f| far(centre, f)) {
            continue;
        }
        // Measure it on the points of the cells that voted for it.
        let mut pts = Vec::new();
        for v in votes
            .iter()
            .filter(|v| wrap(v.angle - centre).abs() <= 2.0 * bin)
        {
            let key = (
                floor_i64(v.centre[0] / p.cell),
                floor_i64(v.centre[1] / p.cell),
            );
            if let Some(idx) = cells.get(&key) {
                pts.extend(idx.iter().map(|&i| walls.xy[i as usize]));
            }
        }
        let measured = super::orientation::dominant_angle(&pts);
        let a = if wrap(measured - centre).abs() <= 2.0 * bin {
            measured
        } else {
            centre
        };
        if out.iter().all(|&f| far(a, f)) {
            tracing::debug!(
                "wall direction at {:.2}° from the main frame",
                a.to_degrees()
            );
            out.push(a);
        }
    }
    out
}

/// The frame of each room: the one most of the wall cells within `reach` of its points follow.
pub fn room_frames(
    walls: &ClassPoints,
    frames: &[f64],
    rooms: &[&[[f64; 2]]],
    p: &Params,
) -> Vec<usize> {
    if frames.len() < 2 {
        return vec![0; rooms.len()];
    }
    let (votes, _) = votes(&walls.xy, p);
    // Which rooms have points in each coarse cell (only looked up, so a hash map; a run of a
    // room's points in one cell is one look-up).
    let c = p.reach.max(p.cell);
    let key = |q: [f64; 2]| (floor_i64(q[0] / c), floor_i64(q[1] / c));
    let mut near: CellMap<(i64, i64), Vec<usize>> = CellMap::default();
    for (r, pts) in rooms.iter().enumerate() {
        for (k, _) in runs(pts.iter().map(|&q| key(q))) {
            let v = near.entry(k).or_default();
            if v.last() != Some(&r) && !v.contains(&r) {
                v.push(r);
            }
        }
    }
    let mut tally = vec![vec![0.0f64; frames.len()]; rooms.len()];
    let tol = 2f64.to_radians();
    for v in &votes {
        let Some(f) = frames.iter().position(|&f| wrap(v.angle - f).abs() <= tol) else {
            continue;
        };
        let (i, j) = key(v.centre);
        let mut seen: Vec<usize> = Vec::new();
        for di in -1..=1 {
            for dj in -1..=1 {
                if let Some(rs) = near.get(&(i + di, j + dj)) {
                    for &r in rs {
                        if !seen.contains(&r) {
                            seen.push(r);
                            tally[r][f] += v.weight;
                        }
                    }
                }
            }
        }
    }
    tally
        .iter()
        .map(|t| {
            (0..t.len())
                .max_by(|&a, &b| t[a].total_cmp(&t[b]).then(b.cmp(&a)))
                .unwrap_or(0)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn points(xy: Vec<[f64; 2]>) -> ClassPoints {
        let n = xy.len();
        ClassPoints::new(xy, vec![1.0; n])
    }

    /// Wall points along a segment, 1 cm apart, with a little scatter.
    fn segment(a: [f64; 2], b: [f64; 2], out: &mut Vec<[f64; 2]>) {
        let len = spacewise_model::geom::dist(a, b);
        let n = (len / 0.01) as usize;
        for k in 0..n {
            let t = k as f64 / n as f64;
            let s = ((k * 7919) % 11) as f64 * 0.0005 - 0.0025;
            let (ux, uy) = ((b[0] - a[0]) / len, (b[1] - a[1]) / len);
            out.push([
                a[0] + (b[0] - a[0]) * t - uy * s,
                a[1] + (b[1] - a[1]) * t + ux * s,
            ]);
        }
    }

    #[test]
    fn a_wing_at_thirty_degrees_is_a_frame_and_its_rooms_follow_it() {
        let mut w = Vec::new();
        // Main block: 10 x 6 m.
        for (a, b) in [
            ([0.0, 0.0], [10.0, 0.0]),
            ([10.0, 0.0], [10.0, 6.0]),
            ([10.0, 6.0], [0.0, 6.0]),
            ([0.0, 6.0], [0.0, 0.0]),
        ] {
            segment(a, b, &mut w);
        }
        // A wing turned 30°, 8 x 4 m, beside it.
        let (s, c) = 30f64.to_radians().sin_cos();
        let at = |x: f64, y: f64| [14.0 + c * x - s * y, 2.0 + s * x + c * y];
        for (a, b) in [
            (at(0.0, 0.0), at(8.0, 0.0)),
            (at(8.0, 0.0), at(8.0, 4.0)),
            (at(8.0, 4.0), at(0.0, 4.0)),
            (at(0.0, 4.0), at(0.0, 0.0)),
        ] {
            segment(a, b, &mut w);
        }
        let walls = points(w);
        let p = crate::Config::default().directions;
        let f = frames(&walls, &p);
        assert_eq!(
            f.len(),
            2,
            "{:?}",
            f.iter().map(|a| a.to_degrees()).collect::<Vec<_>>()
        );
        assert!(
            (f[1].to_degrees() - 30.0).abs() < 0.05,
            "{}",
            f[1].to_degrees()
        );
        // Two rooms' labelled points: one in the block, one in the wing.
        let fill = |f: &dyn Fn(f64, f64) -> [f64; 2], w: f64, h: f64| -> Vec<[f64; 2]> {
            let mut v = Vec::new();
            let mut x = 0.2;
            while x < w - 0.2 {
                let mut y = 0.2;
                while y < h - 0.2 {
                    v.push(f(x, y));
                    y += 0.1;
                }
                x += 0.1;
            }
            v
        };
        let rooms = [fill(&|x, y| [x, y], 10.0, 6.0), fill(&at, 8.0, 4.0)];
        let rooms: Vec<&[[f64; 2]]> = rooms.iter().map(|r| r.as_slice()).collect();
        assert_eq!(room_frames(&walls, &f, &rooms, &p), vec![0, 1]);
        // Off: the main frame only.
        let off = crate::config::Directions {
            enabled: false,
            ..p
        };
        assert_eq!(frames(&walls, &off), vec![0.0]);
    }
}
