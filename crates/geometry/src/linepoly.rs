//! Polygons whose edges are lines in any direction: rooms with angled and diagonal walls.
//!
//! A [`LinePoly`] stores, for each edge, the line it lies on (a [`Dir`] and an offset `c`:
//! `dir.across(p) = c`); vertex `k` is where lines `k - 1` and `k` meet. Moving a wall is
//! changing one `c`, as with [`super::RectPoly`], of which it is the generalisation: a
//! rectilinear polygon is a `LinePoly` whose lines are [`Dir::H`] and [`Dir::V`].

use super::{Dir, Rect, RectPoly};
use spacewise_model::geom;

/// A line `dir.across(p) = c`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Line {
    pub dir: Dir,
    pub c: f64,
}

/// One edge of a polygon, on the line `dir.across(p) = c` from `along = a0` to `a1` (`a0 <
/// a1`); `outward` is +1 when the polygon lies on the edge's low side (its outward normal is
/// `dir.n`), -1 when on the high side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineEdge {
    pub dir: Dir,
    pub c: f64,
    pub a0: f64,
    pub a1: f64,
    pub outward: f64,
}

impl From<super::Edge> for LineEdge {
    fn from(e: super::Edge) -> LineEdge {
        LineEdge {
            dir: if e.horizontal { Dir::H } else { Dir::V },
            c: e.c,
            a0: e.a0,
            a1: e.a1,
            outward: e.outward,
        }
    }
}

impl LineEdge {
    pub fn len(&self) -> f64 {
        self.a1 - self.a0
    }

    pub fn is_empty(&self) -> bool {
        self.len() <= 0.0
    }
}

/// A simple counter-clockwise polygon as the lines of its edges.
///
/// ```
/// use spacewise_geometry::{Dir, LinePoly, Rect, RectPoly};
/// let box_ = RectPoly::from_rect(&Rect { x0: 0.0, y0: 0.0, x1: 4.0, y1: 3.0 });
/// let p = LinePoly::from_rectpoly(&box_, 0.0);
/// assert_eq!(p.vertices(), box_.vertices());
/// // Cut the top-right corner with a 45° wall through (4, 2) and (3, 3).
/// let d = Dir::new(135f64.to_radians());
/// let cut = p.clip(d, d.across([4.0, 2.0]), d.across([0.0, 0.0]) < d.across([4.0, 2.0])).unwrap();
/// assert_eq!(cut.lines.len(), 5);
/// assert!((cut.area() - 11.5).abs() < 1e-9);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct LinePoly {
    pub lines: Vec<Line>,
}

/// Tolerance (m) for points on lines and zero-length edges.
const EPS: f64 = 1e-9;

impl LinePoly {
    /// A rectilinear polygon of a frame turned by `rot` (radians) from this one, about the
    /// origin: frame coordinates are this frame's turned by `-rot`.
    pub fn from_rectpoly(p: &RectPoly, rot: f64) -> LinePoly {
        let (s, c) = rot.sin_cos();
        let lines = (0..p.c.len())
            .map(|k| {
                // The frame's normal of the edge, turned into this frame.
                let m = if p.is_horizontal(k) { [-s, c] } else { [c, s] };
                let (dir, sign) = Dir::of_normal(m);
                Line {
                    dir,
                    c: sign * p.c[k],
                }
            })
            .collect();
        LinePoly { lines }
    }

    /// The vertices; vertex `k` joins edges `k - 1` and `k`. Parallel neighbours (which a valid
    /// polygon has not) give the point on the first line nearest the origin.
    pub fn vertices(&self) -> Vec<[f64; 2]> {
        let n = self.lines.len();
        (0..n)
            .map(|k| {
                let (a, b) = (self.lines[(k + n - 1) % n], self.lines[k]);
                match a.dir.meet(a.c, &b.dir, b.c) {
                    Some((s, _)) => a.dir.point(s, a.c),
                    None => a.dir.point(0.0, a.c),
                }
            })
            .collect()
    }

    pub fn area(&self) -> f64 {
        geom::area(&self.vertices())
    }

    pub fn bbox(&self) -> Rect {
        Rect::around(self.vertices())
    }

    pub fn contains(&self, p: [f64; 2]) -> bool {
        geom::contains(&self.vertices(), p)
    }

    /// Edge `k`, from vertex `k` to vertex `k + 1`.
    pub fn edge(&self, k: usize) -> LineEdge {
        let v = self.vertices();
        self.edge_of(&v, k)
    }

    fn edge_of(&self, v: &[[f64; 2]], k: usize) -> LineEdge {
        let n = v.len();
        let l = self.lines[k];
        let (a, b) = (v[k], v[(k + 1) % n]);
        let (sa, sb) = (l.dir.along(a), l.dir.along(b));
        // Counter-clockwise: the outward normal is the travel direction turned clockwise.
        let t = [b[0] - a[0], b[1] - a[1]];
        let out = t[1] * l.dir.n[0] - t[0] * l.dir.n[1];
        LineEdge {
            dir: l.dir,
            c: l.c,
            a0: sa.min(sb),
            a1: sa.max(sb),
            outward: if out >= 0.0 { 1.0 } else { -1.0 },
        }
    }

    pub fn edges(&self) -> Vec<LineEdge> {
        let v = self.vertices();
        (0..self.lines.len()).map(|k| self.edge_of(&v, k)).collect()
    }

    /// Whether the outline is a simple counter-clockwise polygon: at least three edges, no two
    /// neighbours parallel, positive area, every edge of positive length, and no two edges
    /// that are not neighbours touching.
    pub fn is_simple(&self) -> bool {
        let n = self.lines.len();
        if n < 3 {
            return false;
        }
        for k in 0..n {
            let (a, b) = (self.lines[k], self.lines[(k + 1) % n]);
            if a.dir.meet(a.c, &b.dir, b.c).is_none() {
                return false;
            }
        }
        if self.area() <= 0.0 {
            return false;
        }
        let v = self.vertices();
        let seg = |k: usize| (v[k], v[(k + 1) % n]);
        for i in 0..n {
            let (a, b) = seg(i);
            if geom::dist(a, b) < EPS {
                return false;
            }
            for j in (i + 2)..n {
                if i == 0 && j == n - 1 {
                    continue;
                }
                if segments_touch(seg(i), seg(j)) {
                    return false;
                }
            }
        }
        true
    }

    /// Removes edges of zero length and merges collinear neighbours.
    pub fn simplify(&mut self) {
        loop {
            let n = self.lines.len();
            if n <= 3 {
                return;
            }
            // Collinear neighbours: one line.
            if let Some(k) = (0..n).find(|&k| {
                let (a, b) = (self.lines[k], self.lines[(k + 1) % n]);
                a.dir == b.dir && (a.c - b.c).abs() < EPS
            }) {
                self.lines.remove((k + 1) % n);
                continue;
            }
            let v = self.vertices();
            match (0..n).find(|&k| geom::dist(v[k], v[(k + 1) % n]) < EPS) {
                Some(k) => {
                    self.lines.remove(k);
                }
                None => return,
            }
        }
    }

    /// The polygon cut by the line `dir.across(p) = c`, keeping the side below it (`keep_low`)
    /// or above it; `None` when the line does not cross the polygon exactly twice (it misses it,
    /// or the cut would leave several pieces).
    pub fn clip(&self, dir: Dir, c: f64, keep_low: bool) -> Option<LinePoly> {
        let v = self.vertices();
        let n = v.len();
        let inside = |p: [f64; 2]| {
            let d = dir.across(p) - c;
            if keep_low {
                d <= EPS
            } else {
                d >= -EPS
            }
        };
        let mut out: Vec<Line> = Vec::new();
        let mut exits = 0;
        let mut entries = 0;
        let cut = Line { dir, c };
        for k in 0..n {
            let (a, b) = (inside(v[k]), inside(v[(k + 1) % n]));
            match (a, b) {
                (true, true) => out.push(self.lines[k]),
                (true, false) => {
                    out.push(self.lines[k]);
                    out.push(cut);
                    exits += 1;
                }
                (false, true) => {
                    out.push(self.lines[k]);
                    entries += 1;
                }
                (false, false) => {}
            }
        }
        if exits != 1 || entries != 1 {
            return None;
        }
        let mut p = LinePoly { lines: out };
        p.simplify();
        p.is_simple().then_some(p)
    }
}

/// Whether two segments share a point.
fn segments_touch(a: ([f64; 2], [f64; 2]), b: ([f64; 2], [f64; 2])) -> bool {
    let cross = |o: [f64; 2], p: [f64; 2], q: [f64; 2]| {
        (p[0] - o[0]) * (q[1] - o[1]) - (p[1] - o[1]) * (q[0] - o[0])
    };
    let within = |o: [f64; 2], p: [f64; 2], q: [f64; 2]| {
        q[0] >= o[0].min(p[0]) - EPS
            && q[0] <= o[0].max(p[0]) + EPS
            && q[1] >= o[1].min(p[1]) - EPS
            && q[1] <= o[1].max(p[1]) + EPS
    };
    let (d1, d2) = (cross(a.0, a.1, b.0), cross(a.0, a.1, b.1));
    let (d3, d4) = (cross(b.0, b.1, a.0), cross(b.0, b.1, a.1));
    if ((d1 > EPS && d2 < -EPS) || (d1 < -EPS && d2 > EPS))
        && ((d3 > EPS && d4 < -EPS) || (d3 < -EPS && d4 > EPS))
    {
        return true;
    }
    (d1.abs() <= EPS && within(a.0, a.1, b.0))
        || (d2.abs() <= EPS && within(a.0, a.1, b.1))
        || (d3.abs() <= EPS && within(b.0, b.1, a.0))
        || (d4.abs() <= EPS && within(b.0, b.1, a.1))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn l_shape() -> RectPoly {
        RectPoly {
            first_horizontal: true,
            c: vec![0.0, 8.0, 4.0, 4.0, 6.0, 0.0],
        }
    }

    #[test]
    fn a_rectilinear_polygon_keeps_its_vertices_and_edges() {
        let r = l_shape();
        let p = LinePoly::from_rectpoly(&r, 0.0);
        assert_eq!(p.vertices(), r.vertices());
        for (e, f) in p.edges().iter().zip(r.edges()) {
            let d = if f.horizontal { Dir::H } else { Dir::V };
            assert_eq!(
                (e.dir, e.c, e.a0, e.a1, e.outward),
                (d, f.c, f.a0, f.a1, f.outward)
            );
        }
        assert!(p.is_simple());
    }

    #[test]
    fn a_turned_frame_turns_the_polygon() {
        let rot = 30f64.to_radians();
        let r = l_shape();
        let p = LinePoly::from_rectpoly(&r, rot);
        let f = spacewise_model::geom::Frame {
            origin: [0.0, 0.0],
            angle: rot,
        };
        for (a, b) in p.vertices().iter().zip(r.vertices()) {
            let w = f.to_world(b);
            assert!(geom::dist(*a, w) < 1e-9, "{a:?} {w:?}");
        }
        assert!((p.area() - 40.0).abs() < 1e-9);
        assert!(p.is_simple());
        // Outward normals point away from the polygon.
        for e in p.edges() {
            let mid = e.dir.point((e.a0 + e.a1) / 2.0, e.c + e.outward * 0.01);
            assert!(!p.contains(mid));
        }
    }

    #[test]
    fn cuts_and_degenerate_cuts() {
        let p = LinePoly::from_rectpoly(
            &RectPoly::from_rect(&Rect {
                x0: 0.0,
                y0: 0.0,
                x1: 4.0,
                y1: 3.0,
            }),
            0.0,
        );
        // A line that misses the box cuts nothing.
        assert!(p.clip(Dir::H, 5.0, true).is_none());
        // Cutting a U across its arms would leave two pieces.
        let u = LinePoly::from_rectpoly(
            &RectPoly {
                first_horizontal: true,
                c: vec![0.0, 9.0, 6.0, 6.0, 3.0, 3.0, 6.0, 0.0],
            },
            0.0,
        );
        assert!(u.is_simple());
        assert!(u.clip(Dir::H, 4.0, false).is_none());
        let base = u.clip(Dir::H, 2.0, true).unwrap();
        assert!((base.area() - 18.0).abs() < 1e-9);
        // Moving an edge past the opposite one is not simple.
        let mut q = p.clone();
        q.lines[1].c = -1.0;
        assert!(!q.is_simple());
    }

    #[test]
    fn simplify_merges_collinear_edges() {
        let mut p = LinePoly::from_rectpoly(&l_shape(), 0.0);
        // Pull the notch's inner corner out to the box: the L becomes a box.
        p.lines[3].c = 8.0;
        p.lines[2].c = 6.0;
        p.simplify();
        assert_eq!(p.lines.len(), 4, "{p:?}");
        assert!((p.area() - 48.0).abs() < 1e-9);
    }
}
