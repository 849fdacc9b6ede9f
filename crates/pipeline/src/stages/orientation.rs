//! Stage "orientation": the building's dominant wall direction.
//!
//! # Algorithm
//! Wall points projected on a candidate axis pile up in narrow histogram bins when the axis is
//! perpendicular to the walls. The score of an angle θ is the sum of squared bin counts of the
//! points' coordinates along θ and θ + 90°; it is searched over [0°, 90°) at 1°, then refined
//! at 0.1° and 0.01° with narrower bins. Last, the points near each strong histogram peak (a
//! wall face) are fitted with a line by total least squares, and the count-weighted mean of
//! those lines' deviations corrects the angle below the bins' resolution. Works for any
//! rotation; the answer is modulo 90°.

use rayon::prelude::*;

/// The rotation (radians, in (-45°, 45°]) that brings the walls parallel to the axes.
///
/// ```
/// use spacewise_pipeline::stages::orientation::dominant_angle;
/// let a = 20f64.to_radians();
/// let (s, c) = a.sin_cos();
/// // Two perpendicular walls, 10 m each, rotated by 20°.
/// let pts: Vec<[f64; 2]> = (0..1000)
///     .flat_map(|i| {
///         let t = i as f64 * 0.01;
///         [[c * t, s * t], [-s * t, c * t]]
///     })
///     .collect();
/// assert!((dominant_angle(&pts) - a).abs() < 0.005f64.to_radians());
/// ```
pub fn dominant_angle(pts: &[[f64; 2]]) -> f64 {
    if pts.len() < 2 {
        return 0.0;
    }
    let stride = (pts.len() / 60_000).max(1);
    let sample: Vec<[f64; 2]> = pts.iter().step_by(stride).copied().collect();
    // The coarse search needs fewer points.
    let coarse: Vec<[f64; 2]> = sample
        .iter()
        .step_by((sample.len() / 15_000).max(1))
        .copied()
        .collect();
    let angles: Vec<f64> = (0..90).map(|k| (k as f64).to_radians()).collect();
    let (coarse_hull, hull) = rayon::join(|| convex_hull(&coarse), || convex_hull(&sample));
    let mut best = best_of(&angles, |a| score(&coarse, &coarse_hull, a, 0.1));
    for (span, step, bin) in [(1.5, 0.1, 0.05), (0.15, 0.01, 0.02)] {
        let centre = best;
        let n = (span / step) as i64;
        let angles: Vec<f64> = (-n..=n)
            .map(|k| centre + (k as f64 * step).to_radians())
            .collect();
        best = best_of(&angles, |a| score(&sample, &hull, a, bin));
    }
    best += line_fit_correction(&sample, best);
    let q = std::f64::consts::FRAC_PI_2;
    let mut a = best.rem_euclid(q);
    if a > q / 2.0 {
        a -= q;
    }
    a
}

/// Mean deviation (radians) of the wall faces from the axes of the frame rotated by `a`.
fn line_fit_correction(pts: &[[f64; 2]], a: f64) -> f64 {
    let (s, c) = a.sin_cos();
    let bin = 0.02;
    let mut sum = 0.0;
    let mut weight = 0.0;
    for axis in 0..2 {
        // (across, along) in the rotated frame; for axis 1 the roles swap.
        let rot: Vec<[f64; 2]> = pts
            .iter()
            .map(|p| {
                let u = c * p[0] + s * p[1];
                let v = -s * p[0] + c * p[1];
                if axis == 0 {
                    [v, u]
                } else {
                    [u, v]
                }
            })
            .collect();
        let lo = rot.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min);
        let hi = rot.iter().map(|p| p[0]).fold(f64::NEG_INFINITY, f64::max);
        let n = ((hi - lo) / bin) as usize + 2;
        let mut h = vec![0usize; n];
        for p in &rot {
            h[((p[0] - lo) / bin) as usize] += 1;
        }
        let strong = (pts.len() / 200).max(20);
        for k in 0..n {
            if h[k] < strong || (k > 0 && h[k - 1] > h[k]) || (k + 1 < n && h[k + 1] > h[k]) {
                continue;
            }
            let centre = lo + (k as f64 + 0.5) * bin;
            let near: Vec<&[f64; 2]> = rot
                .iter()
                .filter(|p| (p[0] - centre).abs() <= 0.03)
                .collect();
            let m = near.len() as f64;
            let (ma, mb) = near
                .iter()
                .fold((0.0, 0.0), |acc, p| (acc.0 + p[0] / m, acc.1 + p[1] / m));
            let (mut sab, mut sbb) = (0.0, 0.0);
            let mut bmin = f64::INFINITY;
            let mut bmax = f64::NEG_INFINITY;
            for p in &near {
                sab += (p[0] - ma) * (p[1] - mb);
                sbb += (p[1] - mb) * (p[1] - mb);
                bmin = bmin.min(p[1]);
                bmax = bmax.max(p[1]);
            }
            if bmax - bmin < 1.0 || sbb <= 0.0 {
                continue;
            }
            // Slope of across on along: the face's deviation from the axis.
            let dev = (sab / sbb).atan();
            if dev.abs() > 0.3f64.to_radians() {
                continue;
            }
            // Axis 0 holds faces along the frame's x axis: a positive slope means the walls
            // are rotated further counter-clockwise. Axis 1 faces (along y) swap the sign.
            let signed = if axis == 0 { dev } else { -dev };
            let w = m * (bmax - bmin);
            sum += signed * w;
            weight += w;
        }
    }
    if weight > 0.0 {
        sum / weight
    } else {
        0.0
    }
}

/// The first of `angles` with the highest score (scored in parallel; the same answer as a
/// sequential search).
fn best_of(angles: &[f64], score: impl Fn(f64) -> f64 + Sync) -> f64 {
    let scores: Vec<f64> = angles.par_iter().map(|&a| score(a)).collect();
    let mut best = 0.0;
    let mut best_score = f64::NEG_INFINITY;
    for (&a, &s) in angles.iter().zip(&scores) {
        if s > best_score {
            best_score = s;
            best = a;
        }
    }
    best
}

/// The sum of squared bin counts (bins of `bin`) of the points' coordinates along the axes of
/// the frame rotated by `a`. The bins start at the least coordinate, which is a vertex's of the
/// points' convex hull `hull`: found among a few dozen vertices, not all the points.
fn score(pts: &[[f64; 2]], hull: &[[f64; 2]], a: f64, bin: f64) -> f64 {
    let (s, c) = a.sin_cos();
    let mut total = 0.0;
    for axis in 0..2 {
        let proj = |p: &[f64; 2]| {
            if axis == 0 {
                c * p[0] + s * p[1]
            } else {
                -s * p[0] + c * p[1]
            }
        };
        let (lo, hi) = hull
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                let v = proj(p);
                (lo.min(v), hi.max(v))
            });
        // By the reciprocal: a division per point was a good part of the search's cost. A
        // point a rounding below the hull's least coordinate counts in the first bin (the
        // cast saturates at 0), one above its greatest in the spare last.
        let per = 1.0 / bin;
        let n = ((hi - lo) * per) as usize + 2;
        let mut h = vec![0u32; n];
        for p in pts {
            h[(((proj(p) - lo) * per) as i64).clamp(0, n as i64 - 1) as usize] += 1;
        }
        total += h.iter().map(|&c| (c as f64) * (c as f64)).sum::<f64>();
    }
    total
}

/// The vertices of the convex hull of `pts` (Andrew's monotone chain), counter-clockwise;
/// every point when there are fewer than three. Only the points [`outside_octagon`] keeps are
/// sorted: a few hundred of a wall sample's tens of thousands.
fn convex_hull(pts: &[[f64; 2]]) -> Vec<[f64; 2]> {
    monotone_chain(outside_octagon(pts))
}

/// The points of `pts` that may be vertices of its convex hull (Akl and Toussaint's
/// heuristic): all but those inside the octagon of its extreme points along x, y, x + y and
/// x - y by more than a margin far above rounding (a millionth of the points' extent), so that
/// the chain over the rest finds the same vertices as over all of them.
fn outside_octagon(pts: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let Some(first) = pts.first() else {
        return Vec::new();
    };
    let keys = |p: &[f64; 2]| [p[0], p[1], p[0] + p[1], p[0] - p[1]];
    // Per direction the least and the greatest key, and their points.
    let mut ext = [(*first, *first); 4];
    let mut lim = keys(first).map(|k| (k, k));
    for p in pts {
        for (d, k) in keys(p).into_iter().enumerate() {
            if k < lim[d].0 {
                (lim[d].0, ext[d].0) = (k, *p);
            }
            if k > lim[d].1 {
                (lim[d].1, ext[d].1) = (k, *p);
            }
        }
    }
    let octagon = monotone_chain(ext.iter().flat_map(|&(a, b)| [a, b]).collect());
    if octagon.len() < 3 {
        return pts.to_vec();
    }
    let extent = (lim[0].1 - lim[0].0) + (lim[1].1 - lim[1].0);
    let margin = 1e-6 * extent * extent;
    let edges: Vec<([f64; 2], [f64; 2])> = octagon
        .iter()
        .zip(octagon.iter().cycle().skip(1))
        .map(|(&a, &b)| (a, [b[0] - a[0], b[1] - a[1]]))
        .collect();
    // Inside: to the left of every counter-clockwise edge, by the margin (the cross product is
    // the edge's length times the distance).
    let inside = |q: &[f64; 2]| {
        edges
            .iter()
            .all(|(a, d)| d[0] * (q[1] - a[1]) - d[1] * (q[0] - a[0]) > margin)
    };
    pts.iter().copied().filter(|q| !inside(q)).collect()
}

/// [`convex_hull`] of all of `p`.
fn monotone_chain(mut p: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    p.sort_unstable_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let cross = |o: &[f64; 2], a: &[f64; 2], b: &[f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    // The lower chain left to right, then the upper right to left; each chain's last point
    // is the other's first, so it is dropped.
    let chain = |order: &mut dyn Iterator<Item = &[f64; 2]>| {
        let mut c: Vec<[f64; 2]> = Vec::with_capacity(32);
        for q in order {
            while c.len() >= 2 && cross(&c[c.len() - 2], &c[c.len() - 1], q) <= 0.0 {
                c.pop();
            }
            c.push(*q);
        }
        c.pop();
        c
    };
    let mut hull = chain(&mut p.iter());
    hull.extend(chain(&mut p.iter().rev()));
    hull
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hull_holds_the_extremes_in_every_direction() {
        // A square's corners, points on its edges and inside, and a repeated point.
        let mut pts = vec![[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0], [0.0, 0.0]];
        pts.extend((1..20).map(|i| [i as f64 * 0.1, 0.0]));
        pts.extend((1..20).map(|i| [1.0, i as f64 * 0.1]));
        let hull = convex_hull(&pts);
        assert_eq!(hull.len(), 4, "{hull:?}");
        for deg in 0..360 {
            let (s, c) = (deg as f64).to_radians().sin_cos();
            let proj = |p: &[f64; 2]| c * p[0] + s * p[1];
            let all = pts.iter().map(proj).fold(f64::INFINITY, f64::min);
            let some = hull.iter().map(proj).fold(f64::INFINITY, f64::min);
            assert_eq!(all, some, "{deg}°");
        }
        assert_eq!(convex_hull(&[[1.0, 1.0], [1.0, 1.0]]), vec![[1.0, 1.0]]);
        // Collinear points: the two ends.
        let line: Vec<[f64; 2]> = (0..10).map(|i| [i as f64, 2.0 * i as f64]).collect();
        assert_eq!(convex_hull(&line), vec![[0.0, 0.0], [9.0, 18.0]]);
    }

    #[test]
    fn the_octagons_filter_leaves_the_hull_as_it_is() {
        // Random clouds, rotated rooms' walls (many collinear points on the hull), grids,
        // repeated points and tiny sets: the hull of the points the filter keeps is the hull
        // of all of them, vertex for vertex.
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut rnd = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut sets: Vec<Vec<[f64; 2]>> = Vec::new();
        for n in [0, 1, 2, 3, 5, 40, 1000, 20_000] {
            sets.push(
                (0..n)
                    .map(|_| [rnd() * 30.0 - 5.0, rnd() * 12.0 + 400.0])
                    .collect(),
            );
        }
        for deg in [0.0f64, 0.01, 15.0, 45.0, 89.99] {
            let (s, c) = deg.to_radians().sin_cos();
            let mut pts = Vec::new();
            for i in 0..2000 {
                let t = i as f64 * 0.01;
                for p in [
                    [t, 0.0],
                    [t, 7.0],
                    [0.0, t * 0.35],
                    [20.0, t * 0.35],
                    [9.0, t * 0.2],
                ] {
                    let jitter = [(rnd() - 0.5) * 0.004, (rnd() - 0.5) * 0.004];
                    let q = [p[0] + jitter[0], p[1] + jitter[1]];
                    pts.push([c * q[0] - s * q[1] + 1e5, s * q[0] + c * q[1] - 3e4]);
                }
            }
            sets.push(pts);
        }
        sets.push(
            (0..50)
                .flat_map(|i| (0..50).map(move |j| [i as f64 * 0.1, j as f64 * 0.1]))
                .collect(),
        );
        sets.push(vec![[1.0, 1.0]; 100]);
        sets.push((0..100).map(|i| [i as f64, 3.0]).collect());
        for (k, pts) in sets.iter().enumerate() {
            let kept = outside_octagon(pts);
            assert!(kept.len() <= pts.len());
            assert_eq!(convex_hull(pts), monotone_chain(pts.clone()), "set {k}");
        }
        // The filter is what makes it fast: of a room's wall points it keeps none of the inner
        // wall's (a fifth of them) and about half of the outer walls' (those their jitter put
        // outside the octagon of the corners).
        let room = &sets[10];
        let kept = outside_octagon(room).len();
        assert!(kept * 5 < room.len() * 3, "{kept} of {}", room.len());
    }

    #[test]
    fn recovers_rotations_of_a_room() {
        for deg in [0.0f64, 7.5, 33.0, -12.0, 44.0] {
            let a = deg.to_radians();
            let (s, c) = a.sin_cos();
            let mut pts = Vec::new();
            for i in 0..800 {
                let t = i as f64 * 0.01;
                for p in [[t, 0.0], [t, 5.0], [0.0, t * 0.6], [8.0, t * 0.6]] {
                    pts.push([c * p[0] - s * p[1], s * p[0] + c * p[1]]);
                }
            }
            let got = dominant_angle(&pts).to_degrees();
            assert!((got - deg).abs() < 0.005, "{deg}: {got}");
        }
    }
}
