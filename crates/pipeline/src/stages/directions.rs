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
use crate::scene::ClassPoints;
use std::collections::BTreeMap;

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

/// Wall point indices by cell.
type Cells = BTreeMap<(i64, i64), Vec<usize>>;

/// The votes of the wall cells.
fn votes(walls: &[[f64; 2]], p: &Params) -> (Vec<Vote>, Cells) {
    // Gathered in a hash map (a B-tree entry per point was most of the stage), then ordered.
    let mut by_cell: crate::geometry::CellMap<(i64, i64), Vec<usize>> = Default::default();
    for (i, q) in walls.iter().enumerate() {
        let k = (
            (q[0] / p.cell).floor() as i64,
            (q[1] / p.cell).floor() as i64,
        );
        by_cell.entry(k).or_default().push(i);
    }
    let cells: Cells = by_cell.into_iter().collect();
    let mut out = Vec::new();
    for idx in cells.values() {
        if idx.len() < 10 {
            continue;
        }
        let n = idx.len() as f64;
        let (mx, my) = idx.iter().fold((0.0, 0.0), |a, &i| {
            (a.0 + walls[i][0] / n, a.1 + walls[i][1] / n)
        });
        let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
        for &i in idx {
            let (dx, dy) = (walls[i][0] - mx, walls[i][1] - my);
            sxx += dx * dx;
            sxy += dx * dy;
            syy += dy * dy;
        }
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
    (out, cells)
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
                (v.centre[0] / p.cell).floor() as i64,
                (v.centre[1] / p.cell).floor() as i64,
            );
            if let Some(idx) = cells.get(&key) {
                pts.extend(idx.iter().map(|&i| walls.xy[i]));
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
    // Which rooms have points in each coarse cell.
    let c = p.reach.max(p.cell);
    let key = |q: [f64; 2]| ((q[0] / c).floor() as i64, (q[1] / c).floor() as i64);
    let mut near: BTreeMap<(i64, i64), Vec<usize>> = BTreeMap::new();
    for (r, pts) in rooms.iter().enumerate() {
        for q in pts.iter() {
            let v = near.entry(key(*q)).or_default();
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
