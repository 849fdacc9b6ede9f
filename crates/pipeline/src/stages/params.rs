//! Stage "wall parameters" (thesis 3.3.3): thickness, height and the axis of every wall.
//!
//! # Algorithm
//! - Interior thickness: the gap between the wall's two faces (default), or, as the thesis
//!   does, twice the mean distance of the wall points in the wall's box to its centre line,
//!   rounded to `thickness_step` and clamped to `[interior_min, interior_max]`.
//! - Exterior thickness: a scan from inside sees one face only, but window and door reveals
//!   show the wall's depth: wall points behind the face spread evenly over `[0, t]` and stop
//!   there, so `t` is where their depth histogram drops to a quarter. Without reveals (or when
//!   the histogram shows no clear drop above the stray points), `exterior_thickness`.
//! - Height: from the rooms' floor and ceiling elevations (default: a wall spans from the lowest
//!   floor to the highest ceiling of its rooms, so a room's walls agree), or, as the thesis does,
//!   the z range of the wall points in the wall's box, rounded up in `height_step` steps with
//!   `height_min` as a floor.
//! - Axis: midway between the faces, or half a thickness behind an exterior face; each end then
//!   moves to the axis of the perpendicular wall it meets (within `join_tolerance` of that wall's
//!   face), as Revit and IFC join walls, so a wall's length is its axis length.

use super::merge::WallFaces;
use crate::config::{quantise, Config};
use crate::geometry::{quantile, Dir};
use crate::scene::ClassPoints;
use rayon::prelude::*;
use spacewise_model::{Evidence, Source, WallKind};

/// A room's vertical extent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Elevation {
    pub floor: f64,
    pub ceiling: f64,
}

/// A wall with its parameters, in the building frame: its axis is the line
/// `dir.across(p) = c` from `along = a0` to `a1`.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameWall {
    pub dir: Dir,
    /// The axis's offset across its direction.
    pub c: f64,
    pub a0: f64,
    pub a1: f64,
    pub thickness: f64,
    pub height: f64,
    pub base: f64,
    pub kind: WallKind,
    pub rooms: Vec<usize>,
    pub evidence: Evidence,
    /// The faces' stretches along rooms, as in [`WallFaces::sides`]: side 0 is the face at
    /// `c - thickness / 2`, side 1 the face at `c + thickness / 2`.
    pub sides: [Vec<(f64, f64, usize)>; 2],
}

/// Wall points in the band `a0..a1` along `dir`, within `half` of the line at `c` across, as
/// (distance across from `c`, z).
fn across(walls: &ClassPoints, dir: Dir, a0: f64, a1: f64, c: f64, half: f64) -> Vec<(f64, f64)> {
    let b = dir.band(a0, a1, c - half, c + half);
    let mut out = Vec::new();
    // In the grid's cell order (the same points in the same order as `for_each_in`).
    let packed = walls.packed();
    walls.grid.for_each_slot_in(&b, |k| {
        let p = packed.xy[k];
        if b.contains(p) {
            let (a, d) = (dir.along(p), dir.across(p) - c);
            if a >= a0 && a <= a1 && d.abs() <= half {
                out.push((d, packed.z[k]));
            }
        }
    });
    out
}

fn trimmed(a0: f64, a1: f64) -> (f64, f64) {
    let m = 0.1f64.min(0.2 * (a1 - a0));
    (a0 + m, a1 - m)
}

/// Thesis 3.3.3: twice the mean distance of the box's wall points to the centre line.
fn thesis_thickness(walls: &ClassPoints, w: &WallFaces, c: f64, half: f64) -> Option<(f64, usize)> {
    let (a0, a1) = trimmed(w.a0, w.a1);
    let pts = across(walls, w.dir, a0, a1, c, half);
    if pts.len() < 10 {
        return None;
    }
    let mean = pts.iter().map(|p| p.0.abs()).sum::<f64>() / pts.len() as f64;
    Some((2.0 * mean, pts.len()))
}

/// The most a wall face's own scatter (m) is taken to be when reveals are measured: three times
/// the range noise of a scan at 20 m.
const MAX_SCATTER: f64 = 0.015;

/// Depth of the reveals behind an exterior face.
///
/// Depths are histogrammed in 1 cm bins from 3 cm to `max`; the reveals (jambs, sills,
/// lintels) fill the bins evenly up to the wall's depth, stray points spread thinly beyond.
fn reveal_depth(walls: &ClassPoints, w: &WallFaces, max: f64) -> Option<(f64, usize)> {
    let (a0, a1) = trimmed(w.a0, w.a1);
    let face = w.lo;
    let pts = across(
        walls,
        w.dir,
        a0,
        a1,
        face + w.outward * (max - 0.1) / 2.0,
        (max + 0.1) / 2.0,
    );
    let depth = |p: &(f64, f64)| (p.0 + w.outward * (max - 0.1) / 2.0) * w.outward;
    // The face's own scatter, from the points just in front of it (the room's side has no
    // reveals): the histogram starts beyond three times that. At most `MAX_SCATTER`: the sides
    // of a pilaster standing out of the face spread points evenly in front of it, and would
    // push the start past the reveals.
    let front: Vec<f64> = pts
        .iter()
        .map(depth)
        .filter(|&s| (-0.1..0.0).contains(&s))
        .collect();
    let sigma = (front.iter().map(|s| s * s).sum::<f64>() / front.len().max(1) as f64)
        .sqrt()
        .min(MAX_SCATTER);
    let bin = 0.01;
    let start = (3.0 * sigma + 0.01).max(0.03);
    if start > max / 2.0 {
        return None;
    }
    let n = ((max - start) / bin).round() as usize;
    let mut h = vec![0.0f64; n];
    for p in &pts {
        let s = depth(p);
        if s > start && s < max {
            h[(((s - start) / bin) as usize).min(n - 1)] += 1.0;
        }
    }
    // The reveals end where the depth histogram drops: the first bin after which the next five
    // hold less than a quarter of the mean before it, that mean being well above the background
    // of stray points (the deepest 30 cm, where no reveal reaches).
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    let background = mean(&h[n - 30..]);
    tracing::trace!("reveal depths from {start:.2} m, 1 cm bins: {h:?}");
    // A plane across the reveals (a window's frame and glass set back in the wall, seen
    // densely) is no measure of them: each bin counts at most three times the median filled
    // bin.
    let mut filled: Vec<f64> = h[..n - 30].iter().copied().filter(|&v| v > 0.0).collect();
    let cap = quantile(&mut filled, 0.5).map_or(f64::INFINITY, |m| 3.0 * m);
    let h: Vec<f64> = h.iter().map(|&v| v.min(cap)).collect();
    let mut acc = 0.0;
    for k in 0..n - 5 {
        acc += h[k];
        if k < 4 {
            continue;
        }
        let inside = acc / (k + 1) as f64;
        // Reveals seen on beyond a sparse stretch (the outer reveal of a window set back in
        // the wall, seen through its glass past the frame) do not end here: some five bins of
        // the next 25 hold what the drop's test asks of the reveals.
        let resumes = (k + 6..(k + 26).min(n - 5)).any(|j| {
            let m = mean(&h[j..j + 5]);
            m > 0.25 * inside && m >= 3.0 * (background + 0.5)
        });
        if inside >= 3.0 * (background + 0.5) && mean(&h[k + 1..k + 6]) <= 0.25 * inside && !resumes
        {
            return Some((start + (k + 1) as f64 * bin, acc as usize));
        }
    }
    None
}

/// Parameters of every wall.
pub fn wall_parameters(
    faces: &[WallFaces],
    elevations: &[Elevation],
    walls: &ClassPoints,
    cfg: &Config,
) -> Vec<FrameWall> {
    let wc = &cfg.walls;
    // Each wall on its own (in parallel), gathered in order.
    let mut out: Vec<FrameWall> = faces
        .par_iter()
        .map(|w| {
            let (thickness, tsrc, npts, residual, c) = match w.kind {
                WallKind::Interior => {
                    let mid = (w.lo + w.hi) / 2.0;
                    let gap = w.hi - w.lo;
                    let measured = if wc.thickness_from_faces && gap >= 0.04 {
                        Some((gap, 0))
                    } else {
                        thesis_thickness(walls, w, mid, cfg.merge.edge_tolerance / 2.0)
                    };
                    let (t, src, n) = match measured {
                        Some((t, n)) => (t, Source::Measured, n),
                        None => (wc.exterior_thickness, Source::Assumed, 0),
                    };
                    let t = quantise(t, wc.thickness_step, wc.interior_min, wc.interior_max);
                    let fit = across(
                        walls,
                        w.dir,
                        trimmed(w.a0, w.a1).0,
                        trimmed(w.a0, w.a1).1,
                        mid,
                        gap / 2.0 + 0.02,
                    );
                    let residual = face_residual(&fit, gap / 2.0);
                    (t, src, n.max(fit.len()), residual, mid)
                }
                WallKind::Exterior => {
                    let measured = if wc.measure_exterior {
                        reveal_depth(walls, w, 0.8)
                    } else {
                        None
                    };
                    let (t, src, n) = match measured {
                        Some((t, n)) => (
                            quantise(t, wc.thickness_step, 0.02, wc.interior_max),
                            Source::Measured,
                            n,
                        ),
                        None => (wc.exterior_thickness, Source::Assumed, 0),
                    };
                    (t, src, n, 0.0, w.lo + w.outward * t / 2.0)
                }
            };
            let (base, height, hsrc) = height_of(w, c, thickness, elevations, walls, cfg);
            FrameWall {
                dir: w.dir,
                c,
                a0: w.a0,
                a1: w.a1,
                thickness,
                height,
                base,
                kind: w.kind,
                rooms: w.rooms.clone(),
                sides: w.sides.clone(),
                evidence: Evidence {
                    thickness_source: tsrc,
                    height_source: hsrc,
                    points: npts,
                    residual,
                },
            }
        })
        .collect();
    // Twice: a wall whose partner was itself short of the joint finds it the second time.
    join_ends(&mut out, cfg.merge.join_tolerance);
    join_ends(&mut out, cfg.merge.join_tolerance);
    out.retain(|w| w.a1 - w.a0 > 0.05);
    out
}

fn face_residual(pts: &[(f64, f64)], half: f64) -> f64 {
    if pts.is_empty() {
        return 0.0;
    }
    let s: f64 = pts.iter().map(|p| (p.0.abs() - half).powi(2)).sum();
    (s / pts.len() as f64).sqrt()
}

fn height_of(
    w: &WallFaces,
    c: f64,
    t: f64,
    el: &[Elevation],
    walls: &ClassPoints,
    cfg: &Config,
) -> (f64, f64, Source) {
    let wc = &cfg.walls;
    let base = w
        .rooms
        .iter()
        .map(|&r| el[r].floor)
        .fold(f64::INFINITY, f64::min);
    if wc.height_from_rooms {
        let top = w
            .rooms
            .iter()
            .map(|&r| el[r].ceiling)
            .fold(f64::NEG_INFINITY, f64::max);
        let h = quantise(top - base, wc.height_step, wc.height_min, f64::INFINITY);
        return (base, h, Source::Measured);
    }
    let (a0, a1) = trimmed(w.a0, w.a1);
    let pts = across(
        walls,
        w.dir,
        a0,
        a1,
        c,
        (t / 2.0).max(cfg.merge.edge_tolerance / 2.0),
    );
    if pts.len() < 10 {
        let top = w
            .rooms
            .iter()
            .map(|&r| el[r].ceiling)
            .fold(f64::NEG_INFINITY, f64::max);
        return (
            base,
            quantise(top - base, wc.height_step, wc.height_min, f64::INFINITY),
            Source::Assumed,
        );
    }
    let lo = pts.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
    let hi = pts.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
    let h = (((hi - lo) / wc.height_step).ceil() * wc.height_step).max(wc.height_min);
    (lo, (h * 1e6).round() / 1e6, Source::Measured)
}

/// Walls meeting at less than this angle (radians) are not joined: they run on side by side.
const MIN_JOIN_ANGLE: f64 = 0.17;

/// Moves each wall end to the axis of the wall whose face it meets, at any angle: the end goes
/// to where the two axes cross.
fn join_ends(walls: &mut [FrameWall], tol: f64) {
    let snapshot: Vec<FrameWall> = walls.to_vec();
    for w in walls.iter_mut() {
        for end in 0..2 {
            let (a, dir) = if end == 0 { (w.a0, -1.0) } else { (w.a1, 1.0) };
            let mut best: Option<(f64, f64)> = None;
            for v in &snapshot {
                if v.dir.angle_to(&w.dir) < MIN_JOIN_ANGLE {
                    continue;
                }
                // s: where v's axis crosses w's axis, along w; t: along v.
                let Some((s, t)) = w.dir.meet(w.c, &v.dir, v.c) else {
                    continue;
                };
                let sin = v.dir.angle_to(&w.dir).sin();
                // v's face towards w's body, measured along w's axis; w's end was measured
                // on one of w's faces (a room's corner), which meet v's face that much
                // earlier or later when the walls are oblique.
                let near = s - dir * v.thickness / 2.0 / sin;
                let skew = w.thickness / 2.0 * v.dir.angle_to(&w.dir).cos().abs() / sin;
                let miss = [near, near - skew, near + skew]
                    .iter()
                    .map(|n| (n - a).abs())
                    .fold(f64::INFINITY, f64::min);
                // v's own end may stop short of the joint by its half thickness too (it was
                // measured at a face of w or of a third wall meeting there).
                let reach = (w.thickness + v.thickness) / 2.0 / sin + tol;
                let covers = t >= v.a0 - reach && t <= v.a1 + reach;
                if miss <= tol && covers && best.is_none_or(|b| miss < b.0) {
                    best = Some((miss, s));
                }
            }
            if let Some((_, c)) = best {
                if end == 0 {
                    w.a0 = c;
                } else {
                    w.a1 = c;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn empty() -> ClassPoints {
        ClassPoints::new(vec![], vec![])
    }

    #[test]
    fn walls_join_axis_to_axis() {
        // One room 4 x 3 with exterior walls of 0.3 (assumed) on all sides.
        let poly = crate::geometry::RectPoly::from_rect(&crate::geometry::Rect {
            x0: 0.0,
            y0: 0.0,
            x1: 4.0,
            y1: 3.0,
        });
        let poly = crate::geometry::LinePoly::from_rectpoly(&poly, 0.0);
        let faces = super::super::merge::merge_walls(&[poly], &crate::Config::default().merge);
        let el = [Elevation {
            floor: 0.0,
            ceiling: 2.7,
        }];
        let w = wall_parameters(&faces, &el, &empty(), &crate::Config::default());
        assert_eq!(w.len(), 4);
        for wall in &w {
            assert_eq!(wall.thickness, 0.3);
            assert_eq!(wall.height, 2.7);
            assert_eq!(wall.evidence.thickness_source, Source::Assumed);
            let len = wall.a1 - wall.a0;
            let expect = if wall.dir == Dir::H { 4.3 } else { 3.3 };
            assert!((len - expect).abs() < 1e-9, "{wall:?}");
        }
    }

    #[test]
    fn thesis_rules_round_and_clamp() {
        let mut cfg = crate::Config::thesis();
        cfg.walls.height_from_rooms = false;
        // Wall points on two faces 0.2 apart around x = 4: thesis thickness 0.2 -> clamped 0.30.
        let mut xy = Vec::new();
        let mut z = Vec::new();
        for j in 0..300 {
            for x in [3.9, 4.1] {
                xy.push([x, j as f64 * 0.01]);
                z.push((j % 28) as f64 * 0.1);
            }
        }
        let walls = ClassPoints::new(xy, z);
        let faces = vec![WallFaces {
            dir: Dir::V,
            kind: WallKind::Interior,
            lo: 4.0,
            hi: 4.0,
            outward: 0.0,
            a0: 0.0,
            a1: 3.0,
            rooms: vec![0, 1],
            sides: [vec![(0.0, 3.0, 0)], vec![(0.0, 3.0, 1)]],
        }];
        let el = [Elevation {
            floor: 0.0,
            ceiling: 2.7,
        }; 2];
        let w = wall_parameters(&faces, &el, &walls, &cfg);
        assert_eq!(w[0].thickness, 0.30);
        assert_eq!(w[0].height, 3.0, "2.7 m of points, 3.0 m minimum");
    }
}
