//! Levelling (issue 28): a cloud tilted by a few degrees (a mobile-mapping map, a tripod not
//! levelled) is turned so that its floor is horizontal, before storeys, levels and rooms are
//! looked for in its heights. Every stage after it takes z as up: a floor tilted by 1° over a
//! 20 m storey spans 0.35 m of heights and falls apart into "levels".
//!
//! # Algorithm
//! The floor is the lowest surface seen in most places: in each plan cell of `level.cell` m,
//! the lowest points (their `level.low_quantile`) are taken as the floor's height there (a
//! cell whose floor was not seen gives a table top or nothing, an outlier). A plane through
//! those heights is found by RANSAC (`level.tolerance`; the planes through three cells at a
//! time, tried deterministically) and refined by least squares on its inliers; it must hold at
//! least `level.min_inliers` of the cells. Its tilt from horizontal, when between
//! `level.min_tilt` and `level.max_tilt` degrees, is taken out by the rotation about the
//! horizontal axis that makes its normal vertical, about the cloud's centre.
//!
//! A file whose up axis is y (`--up y`) is turned a quarter about x first ([`y_up`]).

use crate::config::Level;
use spacewise_cloud::{Class, PointCloud};

/// A rotation that levelled a cloud.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Levelled {
    /// The tilt taken out (degrees) and the floor's normal before (unit, z up).
    pub tilt_deg: f64,
    pub normal: [f64; 3],
    /// The point the cloud was turned about.
    pub centre: [f64; 3],
    /// Share of the plan cells on the floor's plane.
    pub inliers: f64,
}

/// The floor's plane `z = a x + b y + c` through `cells` (x, y, low z), by RANSAC and least
/// squares on the inliers, and the share of cells on it.
fn floor_plane(cells: &[[f64; 3]], p: &Level) -> Option<([f64; 3], f64)> {
    let n = cells.len();
    if n < 10 {
        return None;
    }
    let fit3 = |a: [f64; 3], b: [f64; 3], c: [f64; 3]| -> Option<[f64; 3]> {
        // Solve z = A x + B y + C through three points.
        let (ux, uy, uz) = (b[0] - a[0], b[1] - a[1], b[2] - a[2]);
        let (vx, vy, vz) = (c[0] - a[0], c[1] - a[1], c[2] - a[2]);
        let nz = ux * vy - uy * vx;
        if nz.abs() < 1e-6 {
            return None;
        }
        let nx = uy * vz - uz * vy;
        let ny = uz * vx - ux * vz;
        let (ca, cb) = (-nx / nz, -ny / nz);
        Some([ca, cb, a[2] - ca * a[0] - cb * a[1]])
    };
    let inliers = |pl: &[f64; 3]| {
        cells
            .iter()
            .filter(|q| (q[2] - (pl[0] * q[0] + pl[1] * q[1] + pl[2])).abs() <= p.tolerance)
            .count()
    };
    let max_slope = p.max_tilt.to_radians().tan();
    // Deterministic tries: a fixed linear congruential sequence of cell triples.
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut next = || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((state >> 33) as usize) % n
    };
    let mut best: Option<([f64; 3], usize)> = None;
    for _ in 0..p.tries {
        let (i, j, k) = (next(), next(), next());
        let Some(pl) = fit3(cells[i], cells[j], cells[k]) else {
            continue;
        };
        if pl[0].hypot(pl[1]) > max_slope {
            continue;
        }
        let c = inliers(&pl);
        if best.is_none_or(|b| c > b.1) {
            best = Some((pl, c));
        }
    }
    let (pl, _) = best?;
    // Least squares on the inliers (normal equations of z = a x + b y + c, centred).
    let on: Vec<&[f64; 3]> = cells
        .iter()
        .filter(|q| (q[2] - (pl[0] * q[0] + pl[1] * q[1] + pl[2])).abs() <= p.tolerance)
        .collect();
    let m = on.len() as f64;
    let (mx, my, mz) = on.iter().fold((0.0, 0.0, 0.0), |s, q| {
        (s.0 + q[0] / m, s.1 + q[1] / m, s.2 + q[2] / m)
    });
    let (mut sxx, mut sxy, mut syy, mut sxz, mut syz) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for q in &on {
        let (dx, dy, dz) = (q[0] - mx, q[1] - my, q[2] - mz);
        sxx += dx * dx;
        sxy += dx * dy;
        syy += dy * dy;
        sxz += dx * dz;
        syz += dy * dz;
    }
    let det = sxx * syy - sxy * sxy;
    if det.abs() < 1e-9 {
        return None;
    }
    let a = (sxz * syy - syz * sxy) / det;
    let b = (syz * sxx - sxz * sxy) / det;
    let plane = [a, b, mz - a * mx - b * my];
    Some((plane, inliers(&plane) as f64 / n as f64))
}

/// The tilt of `cloud`'s floor (its floor-class points when it has some, else every point),
/// `None` when the floor is level within `p.min_tilt`, tilted more than `p.max_tilt` (not a
/// tilt but a slope, or no floor) or not found.
pub fn tilt(cloud: &PointCloud, p: &Level) -> Option<Levelled> {
    let n = cloud.len();
    if n == 0 {
        return None;
    }
    let labelled = cloud.class.contains(&Class::Floor);
    let step = n.div_ceil(p.max_points.max(1)).max(1);
    let mut cells: std::collections::BTreeMap<(i64, i64), Vec<f64>> = Default::default();
    for i in (0..n).step_by(step) {
        if labelled && cloud.class[i] != Class::Floor {
            continue;
        }
        let (x, y, z) = (cloud.x[i], cloud.y[i], cloud.z[i]);
        if !(x.is_finite() && y.is_finite() && z.is_finite()) {
            continue;
        }
        let k = ((x / p.cell).floor() as i64, (y / p.cell).floor() as i64);
        cells.entry(k).or_default().push(z);
    }
    let low: Vec<[f64; 3]> = cells
        .into_iter()
        .filter(|(_, v)| v.len() >= p.min_cell_points)
        .map(|((i, j), mut v)| {
            let k = ((v.len() - 1) as f64 * p.low_quantile).round() as usize;
            let z = *v.select_nth_unstable_by(k, f64::total_cmp).1;
            [(i as f64 + 0.5) * p.cell, (j as f64 + 0.5) * p.cell, z]
        })
        .collect();
    let (pl, share) = floor_plane(&low, p)?;
    if share < p.min_inliers {
        return None;
    }
    let norm = (pl[0] * pl[0] + pl[1] * pl[1] + 1.0).sqrt();
    let normal = [-pl[0] / norm, -pl[1] / norm, 1.0 / norm];
    let tilt_deg = normal[2].clamp(-1.0, 1.0).acos().to_degrees();
    if tilt_deg < p.min_tilt || tilt_deg > p.max_tilt {
        return None;
    }
    let (cx, cy) = {
        let m = low.len() as f64;
        low.iter()
            .fold((0.0, 0.0), |s, q| (s.0 + q[0] / m, s.1 + q[1] / m))
    };
    Some(Levelled {
        tilt_deg,
        normal,
        centre: [cx, cy, pl[0] * cx + pl[1] * cy + pl[2]],
        inliers: share,
    })
}

impl Levelled {
    /// The rotation that makes `normal` vertical (Rodrigues' formula about the horizontal axis
    /// `normal × z`), as a matrix.
    fn rotation(&self) -> [[f64; 3]; 3] {
        let [nx, ny, nz] = self.normal;
        // Axis k = n × z / |n × z| = (ny, -nx, 0) / s; angle θ with cos θ = nz, sin θ = s.
        let s = nx.hypot(ny);
        if s < 1e-15 {
            return [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        }
        let (kx, ky) = (ny / s, -nx / s);
        let (c, t) = (nz, 1.0 - nz);
        [
            [c + kx * kx * t, kx * ky * t, ky * s],
            [kx * ky * t, c + ky * ky * t, -kx * s],
            [-ky * s, kx * s, c],
        ]
    }

    /// `p` turned as [`apply`] turns the cloud (a station, a pose).
    pub fn turn(&self, p: [f64; 3]) -> [f64; 3] {
        let r = self.rotation();
        let [ox, oy, oz] = self.centre;
        let (x, y, z) = (p[0] - ox, p[1] - oy, p[2] - oz);
        [
            ox + r[0][0] * x + r[0][1] * y + r[0][2] * z,
            oy + r[1][0] * x + r[1][1] * y + r[1][2] * z,
            oz + r[2][0] * x + r[2][1] * y + r[2][2] * z,
        ]
    }
}

/// Turns `cloud` by the rotation that makes `l.normal` vertical, about `l.centre`.
pub fn apply(cloud: &mut PointCloud, l: &Levelled) {
    let r = l.rotation();
    let [ox, oy, oz] = l.centre;
    for i in 0..cloud.len() {
        let (x, y, z) = (cloud.x[i] - ox, cloud.y[i] - oy, cloud.z[i] - oz);
        cloud.x[i] = ox + r[0][0] * x + r[0][1] * y + r[0][2] * z;
        cloud.y[i] = oy + r[1][0] * x + r[1][1] * y + r[1][2] * z;
        cloud.z[i] = oz + r[2][0] * x + r[2][1] * y + r[2][2] * z;
    }
}

/// A point of a file whose up axis is y, in spacewise's frame (z up): a quarter turn about x,
/// `(x, y, z) -> (x, -z, y)`, which keeps the frame right-handed.
pub fn y_up(p: [f64; 3]) -> [f64; 3] {
    [p[0], -p[2], p[1]]
}

/// [`y_up`] of every point of `cloud`.
pub fn y_up_cloud(cloud: &mut PointCloud) {
    for i in 0..cloud.len() {
        let (y, z) = (cloud.y[i], cloud.z[i]);
        cloud.y[i] = -z;
        cloud.z[i] = y;
    }
}

/// [`tilt`], then [`apply`] when the cloud is tilted; what was done (`None`: left as it is).
pub fn level(cloud: &mut PointCloud, p: &Level) -> Option<Levelled> {
    if !p.enabled {
        return None;
    }
    let l = tilt(cloud, p)?;
    apply(cloud, &l);
    Some(l)
}

#[cfg(test)]
mod tests {
    use super::*;
    use spacewise_cloud::NO_SPACE;

    /// A 12 x 8 m room, floor at 0 and ceiling at 2.6 (points every 0.1 m), with a table top
    /// at 0.75 m over 2 x 1 m and walls, turned by `deg` about the axis (1, 2, 0).
    fn room(deg: f64) -> PointCloud {
        let mut c = PointCloud::default();
        for i in 0..120 {
            for j in 0..80 {
                let (x, y) = (i as f64 * 0.1 + 0.05, j as f64 * 0.1 + 0.05);
                let table = (3.0..5.0).contains(&x) && (2.0..3.0).contains(&y);
                c.push(
                    [x, y, if table { 0.75 } else { 0.0 }],
                    Class::Other,
                    NO_SPACE,
                );
                c.push([x, y, 2.6], Class::Other, NO_SPACE);
            }
        }
        for k in 0..26 {
            for i in 0..120 {
                c.push(
                    [i as f64 * 0.1, 0.0, k as f64 * 0.1],
                    Class::Other,
                    NO_SPACE,
                );
            }
        }
        let a = deg.to_radians();
        let n = [2.0 * a.sin() / 5f64.sqrt(), -a.sin() / 5f64.sqrt(), a.cos()];
        let tilted = Levelled {
            tilt_deg: deg,
            normal: n,
            centre: [6.0, 4.0, 0.0],
            inliers: 1.0,
        };
        apply(&mut c, &tilted);
        c
    }

    #[test]
    fn a_floor_tilted_by_two_degrees_is_levelled() {
        let p = Level::default();
        let mut c = room(2.0);
        let z: Vec<f64> = c.z.clone();
        let span =
            z.iter().cloned().fold(f64::MIN, f64::max) - z.iter().cloned().fold(f64::MAX, f64::min);
        assert!(span > 2.9, "tilted: {span}");
        let l = level(&mut c, &p).expect("levelled");
        assert!((l.tilt_deg - 2.0).abs() < 0.02, "{l:?}");
        // The floor's points are at one height again, within a millimetre.
        let floor: Vec<f64> = (0..c.len())
            .filter(|&i| c.z[i] < 0.05)
            .map(|i| c.z[i])
            .collect();
        let (lo, hi) = floor
            .iter()
            .fold((f64::MAX, f64::MIN), |s, &v| (s.0.min(v), s.1.max(v)));
        assert!(hi - lo < 2e-3, "{lo} .. {hi}");
    }

    #[test]
    fn y_up_is_a_proper_quarter_turn() {
        assert_eq!(y_up([1.0, 2.0, 3.0]), [1.0, -3.0, 2.0]);
        let mut c = PointCloud::default();
        c.push([1.0, 2.0, 3.0], Class::Other, NO_SPACE);
        y_up_cloud(&mut c);
        assert_eq!([c.x[0], c.y[0], c.z[0]], [1.0, -3.0, 2.0]);
        // A turned station stays where the turned cloud puts it.
        let l = tilt(&room(2.0), &Level::default()).unwrap();
        let mut one = PointCloud::default();
        one.push([3.0, 1.0, 1.5], Class::Other, NO_SPACE);
        apply(&mut one, &l);
        let t = l.turn([3.0, 1.0, 1.5]);
        assert!(
            (one.x[0] - t[0]).abs() + (one.y[0] - t[1]).abs() + (one.z[0] - t[2]).abs() < 1e-12
        );
    }

    #[test]
    fn a_level_floor_and_a_steep_slope_are_left_alone() {
        let p = Level::default();
        assert!(level(&mut room(0.0), &p).is_none());
        assert!(level(&mut room(0.02), &p).is_none(), "within min_tilt");
        assert!(level(&mut room(12.0), &p).is_none(), "beyond max_tilt");
        let off = Level {
            enabled: false,
            ..p
        };
        assert!(level(&mut room(2.0), &off).is_none());
    }
}
