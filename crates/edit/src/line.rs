//! The few plane vector operations the topology needs: lines through a point in a direction,
//! their intersection, and signed distances.

pub type P = [f64; 2];

pub fn sub(a: P, b: P) -> P {
    [a[0] - b[0], a[1] - b[1]]
}

pub fn add(a: P, b: P) -> P {
    [a[0] + b[0], a[1] + b[1]]
}

pub fn scale(a: P, k: f64) -> P {
    [a[0] * k, a[1] * k]
}

pub fn dot(a: P, b: P) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

pub fn cross(a: P, b: P) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// The left normal of a direction (turned a quarter counter-clockwise).
pub fn left(d: P) -> P {
    [-d[1], d[0]]
}

/// The unit vector of `a`, or `None` for a zero or non-finite one.
pub fn unit(a: P) -> Option<P> {
    let l = a[0].hypot(a[1]);
    (l > 1e-12 && l.is_finite()).then(|| [a[0] / l, a[1] / l])
}

/// A line through `p` with unit direction `d`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Line {
    pub p: P,
    pub d: P,
}

impl Line {
    /// The line through `a` and `b`, `None` when they coincide.
    pub fn through(a: P, b: P) -> Option<Line> {
        unit(sub(b, a)).map(|d| Line { p: a, d })
    }

    /// Signed distance of `x` from the line, positive on its left.
    pub fn offset(&self, x: P) -> f64 {
        dot(left(self.d), sub(x, self.p))
    }

    /// Coordinate of `x`'s projection along the line from `p`.
    pub fn along(&self, x: P) -> f64 {
        dot(self.d, sub(x, self.p))
    }

    /// The point at `u` along the line.
    pub fn at(&self, u: f64) -> P {
        add(self.p, scale(self.d, u))
    }

    /// `x` projected onto the line.
    pub fn project(&self, x: P) -> P {
        self.at(self.along(x))
    }

    /// The line moved by `k` along its left normal.
    pub fn shifted(&self, k: f64) -> Line {
        Line {
            p: add(self.p, scale(left(self.d), k)),
            d: self.d,
        }
    }

    /// Where two lines meet; `None` when they are parallel (sine of their angle below 1e-9).
    pub fn meet(&self, o: &Line) -> Option<P> {
        let c = cross(self.d, o.d);
        if c.abs() < 1e-9 {
            return None;
        }
        let t = cross(sub(o.p, self.p), o.d) / c;
        Some(self.at(t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_meet_and_measure() {
        let a = Line::through([0.0, 0.0], [2.0, 0.0]).unwrap();
        let b = Line::through([1.0, -1.0], [1.0, 1.0]).unwrap();
        assert_eq!(a.meet(&b), Some([1.0, 0.0]));
        assert_eq!(a.offset([5.0, 0.3]), 0.3);
        assert_eq!(a.shifted(0.5).offset([0.0, 0.0]), -0.5);
        assert!(a.meet(&a.shifted(1.0)).is_none());
    }
}
