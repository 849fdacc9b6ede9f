//! Directions of walls in the plan, and the (along, across) coordinates they give.

use super::Rect;
use std::f64::consts::{FRAC_PI_2, PI};

/// A direction of walls: the unit vector `u` along it and the unit normal `n` across it, so
/// that a straight wall is the line `across(p) = c` from `along = a0` to `a1`.
///
/// `theta` (the angle of `u` from the x axis) lies in [0, π). The two axis directions are
/// exact: [`Dir::H`] (along x, across y) and [`Dir::V`] (along y, across x), so that a
/// rectilinear building's coordinates come out as they went in. Below 90° the normal is `u`
/// turned counter-clockwise, from 90° on clockwise (so that for both axes `across` grows with
/// the other coordinate).
///
/// ```
/// use spacewise_geometry::Dir;
/// let d = Dir::new(30f64.to_radians());
/// let p = d.point(2.0, 0.5);
/// assert!((d.along(p) - 2.0).abs() < 1e-12 && (d.across(p) - 0.5).abs() < 1e-12);
/// assert_eq!(Dir::V.point(2.0, 0.5), [0.5, 2.0]);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dir {
    pub theta: f64,
    pub u: [f64; 2],
    pub n: [f64; 2],
}

impl Dir {
    /// Along x.
    pub const H: Dir = Dir {
        theta: 0.0,
        u: [1.0, 0.0],
        n: [0.0, 1.0],
    };
    /// Along y.
    pub const V: Dir = Dir {
        theta: FRAC_PI_2,
        u: [0.0, 1.0],
        n: [1.0, 0.0],
    };

    /// The direction at angle `theta` (radians, any value; taken modulo π).
    pub fn new(theta: f64) -> Dir {
        let t = theta.rem_euclid(PI);
        // Within a nanoradian of an axis: the axis itself, exactly.
        if !(1e-9..PI - 1e-9).contains(&t) {
            return Dir::H;
        }
        if (t - FRAC_PI_2).abs() < 1e-9 {
            return Dir::V;
        }
        let (s, c) = t.sin_cos();
        let n = if t < FRAC_PI_2 { [-s, c] } else { [s, -c] };
        Dir {
            theta: t,
            u: [c, s],
            n,
        }
    }

    /// The direction of lines whose normal is `m` (any length), and the sign that turns `m`'s
    /// offsets into [`Dir::across`] values: a line `m · p = c` is `across(p) = sign · c / |m|`.
    pub fn of_normal(m: [f64; 2]) -> (Dir, f64) {
        let d = Dir::new(m[1].atan2(m[0]) - FRAC_PI_2);
        let sign = if d.n[0] * m[0] + d.n[1] * m[1] >= 0.0 {
            1.0
        } else {
            -1.0
        };
        (d, sign)
    }

    pub fn along(&self, p: [f64; 2]) -> f64 {
        self.u[0] * p[0] + self.u[1] * p[1]
    }

    pub fn across(&self, p: [f64; 2]) -> f64 {
        self.n[0] * p[0] + self.n[1] * p[1]
    }

    /// The point at (`along`, `across`).
    pub fn point(&self, along: f64, across: f64) -> [f64; 2] {
        [
            self.u[0] * along + self.n[0] * across,
            self.u[1] * along + self.n[1] * across,
        ]
    }

    pub fn is_axis(&self) -> bool {
        *self == Dir::H || *self == Dir::V
    }

    /// The angle between two directions' lines, in [0, π/2].
    pub fn angle_to(&self, o: &Dir) -> f64 {
        let d = (self.theta - o.theta).rem_euclid(PI);
        d.min(PI - d)
    }

    /// The band `a0..a1` along, `c0..c1` (either order) across, as the frame's box around it
    /// (exactly the band for the axes).
    pub fn band(&self, a0: f64, a1: f64, c0: f64, c1: f64) -> Rect {
        if *self == Dir::H {
            return Rect::band(true, a0, a1, c0, c1);
        }
        if *self == Dir::V {
            return Rect::band(false, a0, a1, c0, c1);
        }
        let mut r = Rect {
            x0: f64::INFINITY,
            y0: f64::INFINITY,
            x1: f64::NEG_INFINITY,
            y1: f64::NEG_INFINITY,
        };
        for (a, c) in [(a0, c0), (a0, c1), (a1, c0), (a1, c1)] {
            let p = self.point(a, c);
            r.x0 = r.x0.min(p[0]);
            r.y0 = r.y0.min(p[1]);
            r.x1 = r.x1.max(p[0]);
            r.y1 = r.y1.max(p[1]);
        }
        r
    }

    /// Where the lines `across = c` of `self` and `across = co` of `o` meet, as the along
    /// coordinates on each; `None` when they are (nearly) parallel.
    pub fn meet(&self, c: f64, o: &Dir, co: f64) -> Option<(f64, f64)> {
        // p = u s + n c = o.u t + o.n co: take the across of o and of self.
        let det = o.n[0] * self.u[0] + o.n[1] * self.u[1];
        let det2 = self.n[0] * o.u[0] + self.n[1] * o.u[1];
        if det.abs() < 1e-9 || det2.abs() < 1e-9 {
            return None;
        }
        // o.across(p) = co: (o.n · u) s + (o.n · n) c = co.
        let s = (co - (o.n[0] * self.n[0] + o.n[1] * self.n[1]) * c) / det;
        let p = self.point(s, c);
        Some((s, o.along(p)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_are_exact_and_normals_continue_across_the_axes() {
        assert_eq!(Dir::new(0.0), Dir::H);
        assert_eq!(Dir::new(PI), Dir::H);
        assert_eq!(Dir::new(FRAC_PI_2), Dir::V);
        assert_eq!(Dir::new(-FRAC_PI_2), Dir::V);
        let d = Dir::new(100f64.to_radians());
        assert!((d.theta - 100f64.to_radians()).abs() < 1e-12);
        // Unit and perpendicular.
        for t in [0.1, 0.7, 1.2, 2.0, 3.0] {
            let d = Dir::new(t);
            assert!((d.u[0].hypot(d.u[1]) - 1.0).abs() < 1e-12);
            assert!((d.u[0] * d.n[0] + d.u[1] * d.n[1]).abs() < 1e-12);
        }
    }

    #[test]
    fn lines_by_their_normal() {
        // x = 3 as (1, 0) · p = 3 and as (-2, 0) · p = -6.
        let (d, s) = Dir::of_normal([1.0, 0.0]);
        assert_eq!((d, s), (Dir::V, 1.0));
        let (d, s) = Dir::of_normal([-2.0, 0.0]);
        assert_eq!((d, s), (Dir::V, -1.0));
        assert!((d.across([3.0, 7.0]) - s * -6.0 / 2.0).abs() < 1e-12);
        let m = [-(0.5f64.sin()), 0.5f64.cos()];
        let (d, s) = Dir::of_normal(m);
        assert!((d.theta - 0.5).abs() < 1e-12 && s == 1.0);
    }

    #[test]
    fn lines_meet() {
        let (s, t) = Dir::H.meet(2.0, &Dir::V, 5.0).unwrap();
        assert_eq!((s, t), (5.0, 2.0));
        let d = Dir::new(45f64.to_radians());
        // The diagonal through the origin meets y = 1 at x = 1.
        let (s, t) = Dir::H.meet(1.0, &d, 0.0).unwrap();
        assert!((s - 1.0).abs() < 1e-12 && (t - 2f64.sqrt()).abs() < 1e-12);
        assert!(Dir::H.meet(0.0, &Dir::H, 1.0).is_none());
    }
}
