//! Axis-aligned boxes of a frame.

/// An axis-aligned box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub y1: f64,
}

impl Rect {
    pub fn w(&self) -> f64 {
        self.x1 - self.x0
    }
    pub fn h(&self) -> f64 {
        self.y1 - self.y0
    }
    pub fn area(&self) -> f64 {
        self.w().max(0.0) * self.h().max(0.0)
    }
    pub fn at(x0: f64, y0: f64, w: f64, h: f64) -> Rect {
        Rect {
            x0,
            y0,
            x1: x0 + w,
            y1: y0 + h,
        }
    }
    /// The smallest box around `points` (inverted, from +inf to -inf, around none).
    pub fn around(points: impl IntoIterator<Item = [f64; 2]>) -> Rect {
        let mut r = Rect {
            x0: f64::INFINITY,
            y0: f64::INFINITY,
            x1: f64::NEG_INFINITY,
            y1: f64::NEG_INFINITY,
        };
        for p in points {
            r.x0 = r.x0.min(p[0]);
            r.y0 = r.y0.min(p[1]);
            r.x1 = r.x1.max(p[0]);
            r.y1 = r.y1.max(p[1]);
        }
        r
    }

    /// Area shared with another box.
    pub fn overlap(&self, o: &Rect) -> f64 {
        let w = self.x1.min(o.x1) - self.x0.max(o.x0);
        let h = self.y1.min(o.y1) - self.y0.max(o.y0);
        if w > 0.0 && h > 0.0 {
            w * h
        } else {
            0.0
        }
    }
    pub fn contains(&self, p: [f64; 2]) -> bool {
        p[0] >= self.x0 && p[0] <= self.x1 && p[1] >= self.y0 && p[1] <= self.y1
    }

    /// The box along an axis-parallel line: `a0..a1` along it, `c0..c1` (either order) across.
    pub fn band(horizontal: bool, a0: f64, a1: f64, c0: f64, c1: f64) -> Rect {
        let (lo, hi) = (c0.min(c1), c0.max(c1));
        if horizontal {
            Rect {
                x0: a0,
                x1: a1,
                y0: lo,
                y1: hi,
            }
        } else {
            Rect {
                x0: lo,
                x1: hi,
                y0: a0,
                y1: a1,
            }
        }
    }
}

/// The end points of an axis-parallel segment at `c` running from `a0` to `a1`.
pub fn axis_points(horizontal: bool, c: f64, a0: f64, a1: f64) -> [[f64; 2]; 2] {
    if horizontal {
        [[a0, c], [a1, c]]
    } else {
        [[c, a0], [c, a1]]
    }
}
