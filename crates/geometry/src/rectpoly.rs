//! Rectilinear polygons as alternating edge coordinates, and the outline of a set of grid cells.
//!
//! In a frame whose axes follow a room's walls, the room is a rectilinear polygon stored as its
//! edges' coordinates ([`RectPoly`]): moving one wall is changing one number.

use super::Rect;
use std::collections::BTreeMap;

/// A rectilinear polygon, counter-clockwise, as alternating edge coordinates.
///
/// Edge `k` is horizontal (`y = c[k]`) when `k` is even and `first_horizontal`, vertical
/// (`x = c[k]`) otherwise; vertex `k` is where edge `k-1` meets edge `k`.
///
/// ```
/// use spacewise_geometry::{Rect, RectPoly};
/// let p = RectPoly::from_rect(&Rect { x0: 0.0, y0: 0.0, x1: 4.0, y1: 3.0 });
/// assert_eq!(p.vertices(), vec![[0.0, 0.0], [4.0, 0.0], [4.0, 3.0], [0.0, 3.0]]);
/// assert_eq!(p.area(), 12.0);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct RectPoly {
    pub first_horizontal: bool,
    pub c: Vec<f64>,
}

/// One edge of a [`RectPoly`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Edge {
    pub horizontal: bool,
    /// The fixed coordinate (y for horizontal edges).
    pub c: f64,
    /// The range along the edge, `a0 < a1`.
    pub a0: f64,
    pub a1: f64,
    /// +1 when the room lies on the low side (outward normal points to +x or +y).
    pub outward: f64,
}

impl RectPoly {
    pub fn from_rect(r: &Rect) -> RectPoly {
        RectPoly {
            first_horizontal: true,
            c: vec![r.y0, r.x1, r.y1, r.x0],
        }
    }

    pub fn is_horizontal(&self, k: usize) -> bool {
        k.is_multiple_of(2) == self.first_horizontal
    }

    pub fn vertices(&self) -> Vec<[f64; 2]> {
        let n = self.c.len();
        (0..n)
            .map(|k| {
                let prev = self.c[(k + n - 1) % n];
                if self.is_horizontal(k) {
                    [prev, self.c[k]]
                } else {
                    [self.c[k], prev]
                }
            })
            .collect()
    }

    pub fn area(&self) -> f64 {
        spacewise_model::geom::area(&self.vertices())
    }

    pub fn bbox(&self) -> Rect {
        Rect::around(self.vertices())
    }

    pub fn edge(&self, k: usize) -> Edge {
        let v = self.vertices();
        let n = v.len();
        let (a, b) = (v[k], v[(k + 1) % n]);
        let horizontal = self.is_horizontal(k);
        if horizontal {
            // Counter-clockwise: moving +x along the bottom edge, the room is above (outward -y).
            Edge {
                horizontal,
                c: self.c[k],
                a0: a[0].min(b[0]),
                a1: a[0].max(b[0]),
                outward: if b[0] > a[0] { -1.0 } else { 1.0 },
            }
        } else {
            Edge {
                horizontal,
                c: self.c[k],
                a0: a[1].min(b[1]),
                a1: a[1].max(b[1]),
                outward: if b[1] > a[1] { 1.0 } else { -1.0 },
            }
        }
    }

    pub fn edges(&self) -> Vec<Edge> {
        (0..self.c.len()).map(|k| self.edge(k)).collect()
    }

    pub fn contains(&self, p: [f64; 2]) -> bool {
        spacewise_model::geom::contains(&self.vertices(), p)
    }

    /// Whether the outline is a simple counter-clockwise polygon: positive area, every edge
    /// running the way its neighbours' order needs, and no two edges that are not neighbours
    /// touching.
    pub fn is_simple(&self) -> bool {
        let n = self.c.len();
        if n < 4 || n % 2 == 1 || self.area() <= 0.0 {
            return false;
        }
        let v = self.vertices();
        let seg = |k: usize| (v[k], v[(k + 1) % n]);
        let touches = |a: ([f64; 2], [f64; 2]), b: ([f64; 2], [f64; 2])| {
            let (ax0, ax1) = (a.0[0].min(a.1[0]), a.0[0].max(a.1[0]));
            let (ay0, ay1) = (a.0[1].min(a.1[1]), a.0[1].max(a.1[1]));
            let (bx0, bx1) = (b.0[0].min(b.1[0]), b.0[0].max(b.1[0]));
            let (by0, by1) = (b.0[1].min(b.1[1]), b.0[1].max(b.1[1]));
            ax0 <= bx1 && bx0 <= ax1 && ay0 <= by1 && by0 <= ay1
        };
        for i in 0..n {
            let (a, b) = seg(i);
            if (a[0] - b[0]).abs() + (a[1] - b[1]).abs() < 1e-9 {
                return false;
            }
            for j in (i + 2)..n {
                if i == 0 && j == n - 1 {
                    continue;
                }
                if touches(seg(i), seg(j)) {
                    return false;
                }
            }
        }
        true
    }

    /// Removes zero-length edges and merges collinear neighbours; keeps the polygon valid.
    pub fn simplify(&mut self) {
        loop {
            let n = self.c.len();
            if n <= 4 {
                return;
            }
            // An edge k of zero length means c[k-1] == c[k+1]: drop edges k and k+1.
            let v = self.vertices();
            let mut hit = None;
            for k in 0..n {
                let (a, b) = (v[k], v[(k + 1) % n]);
                if (a[0] - b[0]).abs() + (a[1] - b[1]).abs() < 1e-9 {
                    hit = Some(k);
                    break;
                }
            }
            match hit {
                None => return,
                Some(k) => {
                    // Edges k-1 and k+1 are now one line: drop edge k and edge k+1.
                    let j = (k + 1) % n;
                    if j == 0 {
                        self.c.remove(k);
                        self.c.remove(0);
                        self.first_horizontal = !self.first_horizontal;
                    } else {
                        self.c.remove(j);
                        self.c.remove(k);
                    }
                }
            }
        }
    }
}

/// Traces the counter-clockwise outline of a 4-connected set of cells of a grid whose column
/// and row boundaries are `xs` (`nx + 1` values) and `ys` (`ny + 1`).
pub fn outline_cells(
    keep: &[bool],
    nx: usize,
    ny: usize,
    xs: &[f64],
    ys: &[f64],
) -> Option<RectPoly> {
    let at = |i: isize, j: isize| -> bool {
        i >= 0
            && j >= 0
            && (i as usize) < nx
            && (j as usize) < ny
            && keep[j as usize * nx + i as usize]
    };
    // Directed boundary edges between grid vertices, interior on the left.
    let mut out: BTreeMap<(usize, usize), Vec<(usize, usize)>> = BTreeMap::new();
    for j in 0..ny as isize {
        for i in 0..nx as isize {
            if !at(i, j) {
                continue;
            }
            let (u, v) = (i as usize, j as usize);
            if !at(i, j - 1) {
                out.entry((u, v)).or_default().push((u + 1, v));
            }
            if !at(i + 1, j) {
                out.entry((u + 1, v)).or_default().push((u + 1, v + 1));
            }
            if !at(i, j + 1) {
                out.entry((u + 1, v + 1)).or_default().push((u, v + 1));
            }
            if !at(i - 1, j) {
                out.entry((u, v + 1)).or_default().push((u, v));
            }
        }
    }
    let start = *out.keys().min_by_key(|k| (k.1, k.0))?;
    let mut path = vec![start];
    let mut cur = start;
    loop {
        let next = {
            let list = out.get_mut(&cur)?;
            if list.is_empty() {
                return None;
            }
            list.remove(0)
        };
        if next == start {
            break;
        }
        path.push(next);
        cur = next;
        if path.len() > 4 * (nx + 1) * (ny + 1) {
            return None;
        }
    }
    // Compress straight runs into alternating horizontal / vertical edges.
    let n = path.len();
    let mut c = Vec::new();
    for k in 0..n {
        let (a, b) = (path[k], path[(k + 1) % n]);
        let horizontal = a.1 == b.1;
        let coord = if horizontal { ys[a.1] } else { xs[a.0] };
        if c.is_empty() || horizontal != (c.len() % 2 == 1) {
            c.push(coord);
        }
    }
    if c.len() % 2 == 1 {
        return None;
    }
    Some(RectPoly {
        first_horizontal: true,
        c,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edges_of_a_box_point_outward() {
        let p = RectPoly::from_rect(&Rect {
            x0: 0.0,
            y0: 0.0,
            x1: 4.0,
            y1: 3.0,
        });
        let e = p.edges();
        assert_eq!((e[0].horizontal, e[0].c, e[0].outward), (true, 0.0, -1.0));
        assert_eq!((e[1].horizontal, e[1].c, e[1].outward), (false, 4.0, 1.0));
        assert_eq!((e[2].horizontal, e[2].c, e[2].outward), (true, 3.0, 1.0));
        assert_eq!((e[3].horizontal, e[3].c, e[3].outward), (false, 0.0, -1.0));
        assert_eq!((e[2].a0, e[2].a1), (0.0, 4.0));
    }

    #[test]
    fn simple_and_self_intersecting_outlines() {
        let l = RectPoly {
            first_horizontal: true,
            c: vec![0.0, 8.0, 4.0, 4.0, 6.0, 0.0],
        };
        assert!(l.is_simple());
        // A step outward is still simple; the notch's vertical edge pushed past the left side
        // makes the outline cross itself.
        let step = RectPoly {
            first_horizontal: true,
            c: vec![0.0, 8.0, 4.0, 9.0, 6.0, 0.0],
        };
        assert!(step.is_simple());
        let bad = RectPoly {
            first_horizontal: true,
            c: vec![0.0, 8.0, 4.0, -1.0, 6.0, 0.0],
        };
        assert!(!bad.is_simple());
        let inverted = RectPoly::from_rect(&Rect {
            x0: 2.0,
            y0: 0.0,
            x1: 1.0,
            y1: 1.0,
        });
        assert!(!inverted.is_simple());
    }
}
