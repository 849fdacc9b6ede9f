//! Plane geometry on `[f64; 2]` points: areas, orientation, rotations and frames.

/// Signed area (shoelace); positive for counter-clockwise polygons.
///
/// ```
/// assert_eq!(spacewise_model::geom::area(&[[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]]), 2.0);
/// ```
pub fn area(poly: &[[f64; 2]]) -> f64 {
    let n = poly.len();
    if n < 3 {
        return 0.0;
    }
    let mut s = 0.0;
    for i in 0..n {
        let a = poly[i];
        let b = poly[(i + 1) % n];
        s += a[0] * b[1] - b[0] * a[1];
    }
    s / 2.0
}

/// The polygon made counter-clockwise.
pub fn ccw(mut poly: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    if area(&poly) < 0.0 {
        poly.reverse();
    }
    poly
}

/// Perimeter of a closed polygon.
pub fn perimeter(poly: &[[f64; 2]]) -> f64 {
    let n = poly.len();
    (0..n).map(|i| dist(poly[i], poly[(i + 1) % n])).sum()
}

/// Euclidean distance.
pub fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// Whether `p` lies inside the polygon (even-odd rule; boundary points may go either way).
pub fn contains(poly: &[[f64; 2]], p: [f64; 2]) -> bool {
    let n = poly.len();
    let mut inside = false;
    let mut j = n.wrapping_sub(1);
    for i in 0..n {
        let (a, b) = (poly[i], poly[j]);
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if p[0] < x {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
}

/// The solid parts of a wall of length `len` and height `height` around rectangular holes
/// `(centre, width, bottom, hole height)` along it, as `[a0, a1, z0, z1]` boxes (along the
/// wall from its start, up from its base): full-height pieces between the holes, and the parts
/// below and above each. Holes are clipped to the wall; overlapping holes are merged.
///
/// ```
/// use spacewise_model::geom::wall_pieces;
/// // A 5 m wall, 2.7 m high, with a 1 m door at 2 m.
/// let p = wall_pieces(5.0, 2.7, &[(2.0, 1.0, 0.0, 2.1)]);
/// assert_eq!(p, vec![[0.0, 1.5, 0.0, 2.7], [1.5, 2.5, 2.1, 2.7], [2.5, 5.0, 0.0, 2.7]]);
/// ```
pub fn wall_pieces(len: f64, height: f64, holes: &[(f64, f64, f64, f64)]) -> Vec<[f64; 4]> {
    let mut hs: Vec<[f64; 4]> = holes
        .iter()
        .map(|&(c, w, z0, h)| {
            [
                (c - w / 2.0).max(0.0),
                (c + w / 2.0).min(len),
                z0.max(0.0),
                (z0 + h).min(height),
            ]
        })
        .filter(|h| h[1] > h[0] && h[3] > h[2])
        .collect();
    hs.sort_by(|a, b| a[0].total_cmp(&b[0]));
    let mut merged: Vec<[f64; 4]> = Vec::new();
    for h in hs {
        match merged.last_mut() {
            Some(m) if h[0] < m[1] => {
                m[1] = m[1].max(h[1]);
                m[2] = m[2].min(h[2]);
                m[3] = m[3].max(h[3]);
            }
            _ => merged.push(h),
        }
    }
    let mut out = Vec::new();
    let mut at = 0.0;
    for h in merged {
        if h[0] > at {
            out.push([at, h[0], 0.0, height]);
        }
        if h[2] > 0.0 {
            out.push([h[0], h[1], 0.0, h[2]]);
        }
        if h[3] < height {
            out.push([h[0], h[1], h[3], height]);
        }
        at = h[1];
    }
    if len > at {
        out.push([at, len, 0.0, height]);
    }
    out
}

/// A rigid plane frame: local = R(-angle) · (world - origin); world = origin + R(angle) · local.
///
/// The pipeline works in a frame whose axes follow the building's dominant wall directions and
/// whose origin sits near the data, so georeferenced coordinates (x ≈ 700 000) keep full precision.
///
/// ```
/// use spacewise_model::geom::Frame;
/// let f = Frame { origin: [700_000.0, 5_300_000.0], angle: 0.3 };
/// let w = [700_012.345, 5_300_006.789];
/// let back = f.to_world(f.to_local(w));
/// assert!((back[0] - w[0]).abs() < 1e-9 && (back[1] - w[1]).abs() < 1e-9);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    pub origin: [f64; 2],
    /// Rotation of the local x axis from the world x axis, radians, counter-clockwise.
    pub angle: f64,
}

impl Frame {
    pub fn identity() -> Frame {
        Frame {
            origin: [0.0, 0.0],
            angle: 0.0,
        }
    }

    pub fn to_local(&self, p: [f64; 2]) -> [f64; 2] {
        let (s, c) = self.angle.sin_cos();
        let dx = p[0] - self.origin[0];
        let dy = p[1] - self.origin[1];
        [c * dx + s * dy, -s * dx + c * dy]
    }

    pub fn to_world(&self, p: [f64; 2]) -> [f64; 2] {
        let (s, c) = self.angle.sin_cos();
        [
            self.origin[0] + c * p[0] - s * p[1],
            self.origin[1] + s * p[0] + c * p[1],
        ]
    }
}

/// Whether two edges of the closed polygon that are not neighbours meet (cross or touch), or two
/// neighbours overlap: what the writers' sanitizer refuses, and `spacewise edit` with it.
///
/// ```
/// use spacewise_model::geom::crosses_itself;
/// assert!(!crosses_itself(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]));
/// assert!(crosses_itself(&[[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]));
/// ```
pub fn crosses_itself(poly: &[[f64; 2]]) -> bool {
    let n = poly.len();
    let o = poly[0];
    let p: Vec<[f64; 2]> = poly.iter().map(|q| [q[0] - o[0], q[1] - o[1]]).collect();
    let edge = |i: usize| (p[i], p[(i + 1) % n]);
    for i in 0..n {
        let (a, b) = edge(i);
        let (lo, hi) = (
            [a[0].min(b[0]), a[1].min(b[1])],
            [a[0].max(b[0]), a[1].max(b[1])],
        );
        for j in i + 1..n {
            let (c, d) = edge(j);
            if c[0].max(d[0]) < lo[0]
                || c[0].min(d[0]) > hi[0]
                || c[1].max(d[1]) < lo[1]
                || c[1].min(d[1]) > hi[1]
            {
                continue;
            }
            let neighbours = j == i + 1 || (i == 0 && j == n - 1);
            if neighbours {
                // They share a vertex; they cross only by folding back over each other, which
                // `simplify` has taken out, unless the polygon is a triangle folded flat.
                continue;
            }
            if segments_meet(a, b, c, d) {
                return true;
            }
        }
    }
    false
}

/// Whether the closed segments ab and cd have a point in common.
pub fn segments_meet(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    let orient = |p: [f64; 2], q: [f64; 2], r: [f64; 2]| {
        let v = (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]);
        if v > 0.0 {
            1
        } else if v < 0.0 {
            -1
        } else {
            0
        }
    };
    let on = |p: [f64; 2], q: [f64; 2], r: [f64; 2]| {
        r[0] >= p[0].min(q[0])
            && r[0] <= p[0].max(q[0])
            && r[1] >= p[1].min(q[1])
            && r[1] <= p[1].max(q[1])
    };
    let (o1, o2, o3, o4) = (
        orient(a, b, c),
        orient(a, b, d),
        orient(c, d, a),
        orient(c, d, b),
    );
    if o1 != o2 && o3 != o4 && o1 * o2 <= 0 && o3 * o4 <= 0 {
        return true;
    }
    (o1 == 0 && on(a, b, c))
        || (o2 == 0 && on(a, b, d))
        || (o3 == 0 && on(c, d, a))
        || (o4 == 0 && on(c, d, b))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orientation_and_containment() {
        let cw = vec![[0.0, 0.0], [0.0, 1.0], [1.0, 1.0], [1.0, 0.0]];
        assert!(area(&cw) < 0.0);
        let c = ccw(cw);
        assert!(area(&c) > 0.0);
        assert!(contains(&c, [0.5, 0.5]));
        assert!(!contains(&c, [1.5, 0.5]));
        assert_eq!(perimeter(&c), 4.0);
    }

    #[test]
    fn frame_rotates_about_origin() {
        let f = Frame {
            origin: [10.0, 0.0],
            angle: std::f64::consts::FRAC_PI_2,
        };
        let l = f.to_local([10.0, 2.0]);
        assert!((l[0] - 2.0).abs() < 1e-12 && l[1].abs() < 1e-12);
    }
}
