//! Stage "cuts": walls of other directions that cut a room's outline — a diagonal wall across
//! a corner, the joint where a wing meets the main block, the end of an angled corridor.
//!
//! # Algorithm
//! A room was seeded, refined and snapped in its own frame, so walls of other directions lie
//! inside its outline. The wall points inside the outline (more than `margin` from its edges,
//! which are the room's own walls) that reach the top of the walls (within `top_band` of the
//! room's ceiling: walls reach the ceiling, furniture does not) are the evidence. Candidate
//! directions: the storey's frames' directions other than the room's own, and the direction of
//! every group of such points that lies along a line (the principal axis of its spread),
//! measured precisely by the sharpness of its points' histogram across it; a group's direction
//! within `snap_angle` of a storey direction takes that direction.
//!
//! Along each candidate direction the points are histogrammed across it (1 cm bins); a peak
//! whose points cover at least `min_length` along it is a face. The room keeps the side with
//! its labelled points, and the face nearest them: the cut must leave at most `max_loss` of the
//! room's points on the far side, and take at least `min_area` off the outline. The outline is
//! cut by the face's line ([`LinePoly::clip`]), strongest cut first, up to `max_cuts` times.

use crate::config::Cuts as Params;
use crate::geometry::{quantile, Dir, LinePoly};
use crate::scene::ClassPoints;

/// The cut outlines; `rooms` are the rooms' labelled points and `ceilings` their ceiling
/// heights, `frames` the storey's frames and `room_frame` each room's.
pub fn cut_rooms(
    outlines: &[LinePoly],
    rooms: &[Vec<[f64; 2]>],
    ceilings: &[f64],
    walls: &ClassPoints,
    frames: &[f64],
    room_frame: &[usize],
    p: &Params,
) -> (Vec<LinePoly>, usize) {
    let mut count = 0;
    let out = outlines
        .iter()
        .enumerate()
        .map(|(k, poly)| {
            if !p.enabled {
                return poly.clone();
            }
            let own = frames[room_frame[k]];
            let storey: Vec<Dir> = frames
                .iter()
                .filter(|&&f| (f - own).abs() > 1e-9)
                .flat_map(|&f| [Dir::new(f), Dir::new(f + std::f64::consts::FRAC_PI_2)])
                .collect();
            let mut poly = poly.clone();
            for _ in 0..p.max_cuts {
                match best_cut(&poly, &rooms[k], ceilings[k], walls, &storey, own, p) {
                    Some(next) => {
                        poly = next;
                        count += 1;
                    }
                    None => break,
                }
            }
            poly
        })
        .collect();
    (out, count)
}

/// Distance of `q` from the nearest edge line of a polygon (positive inside).
fn depth_inside(poly: &LinePoly, q: [f64; 2]) -> f64 {
    poly.edges()
        .iter()
        .map(|e| (e.c - e.dir.across(q)) * e.outward)
        .fold(f64::INFINITY, f64::min)
}

/// The sharpness of points' histogram across `d` (sum of squared 1 cm bin counts).
fn sharpness(pts: &[[f64; 2]], d: &Dir) -> f64 {
    let mut bins: std::collections::BTreeMap<i64, f64> = std::collections::BTreeMap::new();
    for q in pts {
        *bins
            .entry((d.across(*q) / 0.01).floor() as i64)
            .or_default() += 1.0;
    }
    bins.values().map(|v| v * v).sum()
}

/// The direction along which `pts` lie, measured: their principal axis, then the sharpest
/// histogram within a degree of it.
fn line_direction(pts: &[[f64; 2]]) -> Option<Dir> {
    let n = pts.len() as f64;
    if pts.len() < 10 {
        return None;
    }
    let (mx, my) = pts
        .iter()
        .fold((0.0, 0.0), |a, q| (a.0 + q[0] / n, a.1 + q[1] / n));
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for q in pts {
        let (dx, dy) = (q[0] - mx, q[1] - my);
        sxx += dx * dx;
        sxy += dx * dy;
        syy += dy * dy;
    }
    let tr = sxx + syy;
    let det = sxx * syy - sxy * sxy;
    let disc = (tr * tr / 4.0 - det).max(0.0).sqrt();
    let (l1, l2) = (tr / 2.0 + disc, tr / 2.0 - disc);
    if l1 <= 0.0 || (l1 - l2) / l1 < 0.95 {
        return None;
    }
    let theta = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    let mut best = (f64::NEG_INFINITY, theta);
    for k in -40..=40 {
        let t = theta + (k as f64 * 0.025).to_radians();
        let s = sharpness(pts, &Dir::new(t));
        if s > best.0 {
            best = (s, t);
        }
    }
    Some(Dir::new(best.1))
}

/// The strongest cut of `poly`, if any.
fn best_cut(
    poly: &LinePoly,
    room: &[[f64; 2]],
    ceiling: f64,
    walls: &ClassPoints,
    storey: &[Dir],
    own: f64,
    p: &Params,
) -> Option<LinePoly> {
    let b = poly.bbox();
    let mut inner: Vec<[f64; 2]> = Vec::new();
    walls.grid.for_each_in(&b, |i| {
        let q = walls.xy[i];
        if b.contains(q) && walls.z[i] >= ceiling - p.top_band && depth_inside(poly, q) > p.margin {
            inner.push(q);
        }
    });
    if inner.len() < p.min_points {
        return None;
    }
    // Candidate directions: the storey's, and the groups' own.
    let own_dirs = [Dir::new(own), Dir::new(own + std::f64::consts::FRAC_PI_2)];
    let mut dirs: Vec<Dir> = storey.to_vec();
    for group in groups(&inner, 0.3) {
        let pts: Vec<[f64; 2]> = group.iter().map(|&i| inner[i]).collect();
        if let Some(d) = line_direction(&pts) {
            let snapped = storey
                .iter()
                .chain(own_dirs.iter())
                .find(|s| s.angle_to(&d) <= p.snap_angle.to_radians())
                .copied()
                .unwrap_or(d);
            if !dirs.iter().any(|x| x.angle_to(&snapped) < 1e-6) {
                dirs.push(snapped);
            }
        }
    }
    dirs.retain(|d| {
        own_dirs
            .iter()
            .all(|o| o.angle_to(d) > p.snap_angle.to_radians())
    });
    let area = poly.area();
    let mut best: Option<(f64, LinePoly)> = None;
    for d in dirs {
        let Some((c, keep_low, support)) = face_across(&inner, room, &d, p) else {
            continue;
        };
        let Some(cut) = poly.clip(d, c, keep_low) else {
            continue;
        };
        let lost = area - cut.area();
        if lost < p.min_area || lost > 0.7 * area {
            continue;
        }
        if best.as_ref().is_none_or(|b| support > b.0) {
            tracing::debug!(
                "cut at {:.1}°: {lost:.2} m² off, support {support:.2} m",
                d.theta.to_degrees()
            );
            best = Some((support, cut));
        }
    }
    best.map(|b| b.1)
}

/// Groups of points within `gap` of each other (cells of `gap` metres, 8-connected).
fn groups(pts: &[[f64; 2]], gap: f64) -> Vec<Vec<usize>> {
    let mut cells: std::collections::BTreeMap<(i64, i64), Vec<usize>> =
        std::collections::BTreeMap::new();
    for (i, q) in pts.iter().enumerate() {
        cells
            .entry(((q[0] / gap).floor() as i64, (q[1] / gap).floor() as i64))
            .or_default()
            .push(i);
    }
    let keys: Vec<(i64, i64)> = cells.keys().copied().collect();
    let mut seen = std::collections::BTreeSet::new();
    let mut out = Vec::new();
    for k in keys {
        if !seen.insert(k) {
            continue;
        }
        let mut stack = vec![k];
        let mut group = Vec::new();
        while let Some(c) = stack.pop() {
            group.extend(cells[&c].iter().copied());
            for di in -1..=1 {
                for dj in -1..=1 {
                    let n = (c.0 + di, c.1 + dj);
                    if cells.contains_key(&n) && seen.insert(n) {
                        stack.push(n);
                    }
                }
            }
        }
        group.sort_unstable();
        out.push(group);
    }
    out
}

/// The face of a wall along `d` between the room's points and the rest: its offset, whether
/// the room keeps the low side, and the length along `d` its points cover.
fn face_across(
    inner: &[[f64; 2]],
    room: &[[f64; 2]],
    d: &Dir,
    p: &Params,
) -> Option<(f64, bool, f64)> {
    let across: Vec<f64> = inner.iter().map(|q| d.across(*q)).collect();
    let lo = across.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = across.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let bin = 0.01;
    let n = ((hi - lo) / bin) as usize + 1;
    let mut h = vec![0usize; n];
    for a in &across {
        h[(((a - lo) / bin) as usize).min(n - 1)] += 1;
    }
    let mut room_across: Vec<f64> = room.iter().map(|q| d.across(*q)).collect();
    let median = quantile(&mut room_across, 0.5)?;
    let mut best: Option<(f64, bool, f64)> = None;
    for k in 0..n {
        let s: usize = (k.saturating_sub(1)..=(k + 1).min(n - 1))
            .map(|j| h[j])
            .sum();
        if s < p.min_points / 2 || (k > 0 && h[k - 1] > h[k]) || (k + 1 < n && h[k + 1] > h[k]) {
            continue;
        }
        let centre = lo + (k as f64 + 0.5) * bin;
        // The face's points and their extent along d, in 0.25 m pieces.
        let near: Vec<usize> = (0..inner.len())
            .filter(|&i| (across[i] - centre).abs() <= 0.015)
            .collect();
        let mut pieces: Vec<i64> = near
            .iter()
            .map(|&i| (d.along(inner[i]) / 0.25).floor() as i64)
            .collect();
        pieces.sort_unstable();
        pieces.dedup();
        let support = pieces.len() as f64 * 0.25;
        if support < p.min_length {
            continue;
        }
        let c = near.iter().map(|&i| across[i]).sum::<f64>() / near.len() as f64;
        let keep_low = median < c;
        let beyond = room_across
            .iter()
            .filter(|&&a| if keep_low { a > c } else { a < c })
            .count();
        if beyond as f64 > p.max_loss * room.len() as f64 {
            continue;
        }
        // The face nearest the room: the first met going out from its points.
        let nearer = |b: &(f64, bool, f64)| (c - median).abs() < (b.0 - median).abs();
        if best.as_ref().is_none_or(|b| b.1 != keep_low || nearer(b)) {
            best = Some((c, keep_low, support));
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Grid, Rect, RectPoly};

    #[test]
    fn a_diagonal_wall_cuts_a_rooms_corner() {
        // A 6 x 4 m room; a 45° wall 0.12 m thick cuts its top-right corner through (6, 2.2)
        // and (4.2, 4), faces 6 cm either side of that line.
        let poly = LinePoly::from_rectpoly(
            &RectPoly::from_rect(&Rect {
                x0: 0.0,
                y0: 0.0,
                x1: 6.0,
                y1: 4.0,
            }),
            0.0,
        );
        let d = Dir::new(135f64.to_radians());
        let c0 = d.across([6.0, 2.2]);
        let mut xy = Vec::new();
        let mut z = Vec::new();
        for k in 0..300 {
            let t = k as f64 / 300.0;
            let on = [6.0 - 1.8 * t, 2.2 + 1.8 * t];
            for s in [-0.06, 0.06] {
                for h in [1.0, 2.0, 2.6] {
                    xy.push([on[0] + d.n[0] * s, on[1] + d.n[1] * s]);
                    z.push(h);
                }
            }
        }
        let walls = ClassPoints {
            grid: Grid::new(&xy, 0.5),
            xy,
            z,
        };
        // The room's labelled floor points: all on the origin's side.
        let side = (d.across([0.0, 0.0]) - c0).signum();
        let mut room = Vec::new();
        for i in 0..60 {
            for j in 0..40 {
                let q = [i as f64 * 0.1 + 0.05, j as f64 * 0.1 + 0.05];
                if (d.across(q) - c0) * side > 0.1 {
                    room.push(q);
                }
            }
        }
        let p = crate::Config::default().cuts;
        let (cut, n) = cut_rooms(&[poly], &[room], &[2.7], &walls, &[0.0], &[0], &p);
        assert_eq!(n, 1);
        let cut = &cut[0];
        assert_eq!(cut.lines.len(), 5, "{cut:?}");
        // The new edge lies on the room-side face, 6 cm from the wall's line.
        let e = cut
            .edges()
            .into_iter()
            .find(|e| e.dir.angle_to(&d) < 0.01)
            .unwrap();
        let mid = e.dir.point((e.a0 + e.a1) / 2.0, e.c);
        assert!((d.across(mid) - (c0 + 0.06 * side)).abs() < 0.01, "{e:?}");
        assert!(
            (cut.area() - (24.0 - 1.8 * 1.8 / 2.0)).abs() < 0.3,
            "{}",
            cut.area()
        );
    }
}
