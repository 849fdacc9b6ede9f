//! Plane geometry of meshes seen from above: the smallest rectangle around a wall's vertices,
//! and the outline of a set of triangles (a space's floor, a slab's top) in plan.

use geo::{Area, Coord, LineString, Polygon};

/// The convex hull of `points` (counter-clockwise, Andrew's monotone chain), without
/// collinear points.
pub fn hull(points: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut pts: Vec<[f64; 2]> = points.to_vec();
    pts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut lower: Vec<[f64; 2]> = Vec::new();
    for &p in &pts {
        while lower.len() >= 2 && cross(lower[lower.len() - 2], lower[lower.len() - 1], p) <= 0.0 {
            lower.pop();
        }
        lower.push(p);
    }
    let mut upper: Vec<[f64; 2]> = Vec::new();
    for &p in pts.iter().rev() {
        while upper.len() >= 2 && cross(upper[upper.len() - 2], upper[upper.len() - 1], p) <= 0.0 {
            upper.pop();
        }
        upper.push(p);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

/// The smallest rectangle around points in plan, its long side first.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    /// Unit direction of the long side.
    pub dir: [f64; 2],
    /// The range of `p · dir` over the points.
    pub along: [f64; 2],
    /// The range of `p · n`, `n = (-dir.y, dir.x)`, over the points.
    pub across: [f64; 2],
}

impl Rect {
    /// The normal of the long side (`dir` turned a quarter counter-clockwise).
    pub fn normal(&self) -> [f64; 2] {
        [-self.dir[1], self.dir[0]]
    }

    /// The centre line along the long side: its two ends.
    pub fn axis(&self) -> [[f64; 2]; 2] {
        let (d, n) = (self.dir, self.normal());
        let mid = (self.across[0] + self.across[1]) / 2.0;
        let at = |a: f64| [a * d[0] + mid * n[0], a * d[1] + mid * n[1]];
        [at(self.along[0]), at(self.along[1])]
    }

    /// The short side.
    pub fn width(&self) -> f64 {
        self.across[1] - self.across[0]
    }

    /// The long side.
    pub fn length(&self) -> f64 {
        self.along[1] - self.along[0]
    }

    /// Whether every point lies on one of the two long faces (within `tol`): a straight box.
    pub fn is_box(&self, points: &[[f64; 2]], tol: f64) -> bool {
        let n = self.normal();
        points.iter().all(|p| {
            let c = p[0] * n[0] + p[1] * n[1];
            (c - self.across[0]).abs() < tol || (c - self.across[1]).abs() < tol
        })
    }
}

/// The smallest-area rectangle around `points` (rotating calipers over the hull's edges), its
/// long side as the direction; `None` for fewer than two distinct points.
pub fn min_rect(points: &[[f64; 2]]) -> Option<Rect> {
    let h = hull(points);
    let project = |d: [f64; 2]| {
        let mut along = [f64::INFINITY, f64::NEG_INFINITY];
        let mut across = [f64::INFINITY, f64::NEG_INFINITY];
        for p in &h {
            let a = p[0] * d[0] + p[1] * d[1];
            let c = -p[0] * d[1] + p[1] * d[0];
            along = [along[0].min(a), along[1].max(a)];
            across = [across[0].min(c), across[1].max(c)];
        }
        Rect {
            dir: d,
            along,
            across,
        }
    };
    let mut best: Option<(f64, Rect)> = None;
    for i in 0..h.len() {
        let (a, b) = (h[i], h[(i + 1) % h.len()]);
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let n = dx.hypot(dy);
        if n < 1e-9 {
            continue;
        }
        let r = project([dx / n, dy / n]);
        let area = r.length() * r.width();
        if best.as_ref().is_none_or(|(a, _)| area < *a) {
            best = Some((area, r));
        }
    }
    let (_, r) = best?;
    Some(if r.length() < r.width() {
        project([-r.dir[1], r.dir[0]])
    } else {
        r
    })
}

/// The signed area of a ring (positive counter-clockwise).
pub fn signed_area(ring: &[[f64; 2]]) -> f64 {
    let n = ring.len();
    (0..n)
        .map(|i| {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum::<f64>()
        / 2.0
}

/// The union in plan of triangles (each given by its three corners' x and y), as polygons:
/// each an outer ring (counter-clockwise, not closed, collinear corners dropped) and its number
/// of holes, the largest first. Triangles of no area in plan are left out.
pub fn outline(triangles: &[[[f64; 2]; 3]]) -> Vec<(Vec<[f64; 2]>, usize)> {
    let polys: Vec<Polygon<f64>> = triangles
        .iter()
        .filter_map(|t| {
            let mut t = *t;
            let a = signed_area(&t);
            if a.abs() < 1e-9 {
                return None;
            }
            if a < 0.0 {
                t.swap(1, 2);
            }
            let ring: Vec<Coord<f64>> = t.iter().map(|p| Coord { x: p[0], y: p[1] }).collect();
            Some(Polygon::new(LineString::from(ring), vec![]))
        })
        .collect();
    if polys.is_empty() {
        return Vec::new();
    }
    let union = geo::unary_union(&polys);
    let mut out: Vec<(f64, Vec<[f64; 2]>, usize)> = union
        .0
        .iter()
        .map(|p| {
            let mut ring: Vec<[f64; 2]> = p.exterior().0.iter().map(|c| [c.x, c.y]).collect();
            if ring.len() > 1 && ring.first() == ring.last() {
                ring.pop();
            }
            let ring = simplify(ring);
            let holes = p
                .interiors()
                .iter()
                .filter(|h| Polygon::new((*h).clone(), vec![]).unsigned_area() > 1e-4)
                .count();
            (p.unsigned_area(), ring, holes)
        })
        .filter(|(_, r, _)| r.len() >= 3)
        .collect();
    out.sort_by(|a, b| b.0.total_cmp(&a.0));
    out.into_iter().map(|(_, r, h)| (r, h)).collect()
}

/// A ring without repeated and collinear corners (within 0.1 mm of the line through their
/// neighbours), counter-clockwise.
pub fn simplify(mut ring: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    loop {
        let n = ring.len();
        if n < 3 {
            return ring;
        }
        let mut drop = None;
        for i in 0..n {
            let (a, b, c) = (ring[(i + n - 1) % n], ring[i], ring[(i + 1) % n]);
            let (ux, uy) = (c[0] - a[0], c[1] - a[1]);
            let l = ux.hypot(uy);
            let dist = if l < 1e-9 {
                (b[0] - a[0]).hypot(b[1] - a[1])
            } else {
                ((b[0] - a[0]) * uy - (b[1] - a[1]) * ux).abs() / l
            };
            if dist < 1e-4 {
                drop = Some(i);
                break;
            }
        }
        match drop {
            Some(i) => {
                ring.remove(i);
            }
            None => break,
        }
    }
    if signed_area(&ring) < 0.0 {
        ring.reverse();
    }
    ring
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-9
    }

    #[test]
    fn rectangle_of_a_turned_box() {
        // a 4 m × 0.3 m wall turned by 30°
        let (c, s) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
        let pts: Vec<[f64; 2]> = [[0.0, 0.0], [4.0, 0.0], [4.0, 0.3], [0.0, 0.3], [2.0, 0.3]]
            .iter()
            .map(|p| [10.0 + p[0] * c - p[1] * s, 5.0 + p[0] * s + p[1] * c])
            .collect();
        let r = min_rect(&pts).unwrap();
        assert!(close(r.length(), 4.0) && close(r.width(), 0.3), "{r:?}");
        assert!(r.is_box(&pts, 1e-6));
        let [a, b] = r.axis();
        let mid = [10.0 - 0.15 * s, 5.0 + 0.15 * c];
        let ends = [mid, [mid[0] + 4.0 * c, mid[1] + 4.0 * s]];
        let same = |p: [f64; 2], q: [f64; 2]| (p[0] - q[0]).hypot(p[1] - q[1]) < 1e-9;
        assert!(
            (same(a, ends[0]) && same(b, ends[1])) || (same(a, ends[1]) && same(b, ends[0])),
            "{a:?} {b:?}"
        );
    }

    #[test]
    fn an_l_is_not_a_box() {
        let pts = [
            [0.0, 0.0],
            [4.0, 0.0],
            [4.0, 3.0],
            [3.7, 3.0],
            [3.7, 0.3],
            [0.0, 0.3],
        ];
        let r = min_rect(&pts).unwrap();
        assert!(!r.is_box(&pts, 0.005));
    }

    #[test]
    fn degenerate_points() {
        assert!(min_rect(&[]).is_none());
        assert!(min_rect(&[[1.0, 1.0], [1.0, 1.0]]).is_none());
    }

    #[test]
    fn outline_of_two_squares_of_triangles() {
        // an L of three unit squares, each as two triangles, wound either way
        let sq = |x: f64, y: f64| {
            [
                [[x, y], [x + 1.0, y], [x + 1.0, y + 1.0]],
                [[x, y], [x, y + 1.0], [x + 1.0, y + 1.0]],
            ]
        };
        let mut t: Vec<[[f64; 2]; 3]> = Vec::new();
        for (x, y) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)] {
            t.extend(sq(x, y));
        }
        // a far square of its own, and a triangle of no area
        t.extend(sq(10.0, 10.0));
        t.push([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]);
        let o = outline(&t);
        assert_eq!(o.len(), 2);
        assert_eq!(o[0].0.len(), 6, "{:?}", o[0]);
        assert!(close(signed_area(&o[0].0), 3.0));
        assert_eq!(o[0].1, 0);
    }

    #[test]
    fn simplify_drops_collinear_corners() {
        let r = simplify(vec![
            [0.0, 0.0],
            [0.0, 1.0],
            [1.0, 1.0],
            [1.0, 0.5],
            [1.0, 0.0],
            [0.5, 0.0],
        ]);
        assert_eq!(r.len(), 4);
        assert!(signed_area(&r) > 0.0);
    }
}
