//! Stage "merge" (thesis 3.3.1, Appendix A.1): merging common walls.
//!
//! # Algorithm
//! Every room edge is a candidate wall face. Two parallel edges of different rooms that face
//! each other across a gap no wider than the common-edge tolerance, over a shared stretch of at
//! least `min_overlap`, bound one interior wall on that stretch; pairs are taken closest first,
//! so an edge that faces several rooms is split among them. What is left of an edge bounds one
//! room only: an exterior wall. Collinear pieces with the same faces (within
//! `collinear_tolerance`) and gaps up to `max_join_gap` (a perpendicular wall's thickness) are
//! merged into one wall, as a corridor wall that runs past several offices is one wall.

use crate::config::Merge as Params;
use crate::geometry::{Dir, LineEdge, LinePoly};
use spacewise_model::WallKind;

/// A wall before its parameters: which faces bound it and where it runs, in the coordinates of
/// its direction (`lo`, `hi` across, `a0`, `a1` along).
#[derive(Debug, Clone, PartialEq)]
pub struct WallFaces {
    pub dir: Dir,
    pub kind: WallKind,
    /// Interior: the faces on the low and high side. Exterior: both are the one face.
    pub lo: f64,
    pub hi: f64,
    /// Exterior: +1 when the wall lies on the high side of its face, -1 on the low side.
    pub outward: f64,
    pub a0: f64,
    pub a1: f64,
    /// Room indices, sorted.
    pub rooms: Vec<usize>,
    /// Where each face borders a room: `sides[0]` the low side's face (`lo`), `sides[1]` the
    /// high side's (`hi`), as `(a0, a1, room)` stretches along the wall. An exterior wall has
    /// one side only. Openings are looked for on these stretches, and name their rooms from them.
    pub sides: [Vec<(f64, f64, usize)>; 2],
}

impl WallFaces {
    pub fn len(&self) -> f64 {
        self.a1 - self.a0
    }
}

/// `iv` minus the covered intervals.
fn subtract(iv: (f64, f64), covered: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut parts = vec![iv];
    for &(c0, c1) in covered {
        let mut next = Vec::new();
        for (a, b) in parts {
            if c1 <= a || c0 >= b {
                next.push((a, b));
            } else {
                if c0 > a {
                    next.push((a, c0));
                }
                if c1 < b {
                    next.push((c1, b));
                }
            }
        }
        parts = next;
    }
    parts
}

/// Pairs the room edges into interior and exterior wall pieces, then merges collinear pieces.
pub fn merge_walls(polys: &[LinePoly], p: &Params) -> Vec<WallFaces> {
    merge_walls_with_adjacency(polys, p).0
}

/// Edges within this angle (radians) of each other are one direction: those of rooms of
/// different frames that face each other across a wall.
const SAME_DIRECTION: f64 = 0.02;

/// Every room's edges, each expressed in its direction class's [`Dir`] (the first edge's
/// direction of the class, so rooms of one frame keep their exact coordinates).
fn classed_edges(polys: &[LinePoly]) -> Vec<(usize, LineEdge)> {
    let mut classes: Vec<Dir> = Vec::new();
    let mut out = Vec::new();
    for (r, poly) in polys.iter().enumerate() {
        for e in poly.edges() {
            if e.a1 - e.a0 <= 1e-6 {
                continue;
            }
            let d = match classes
                .iter()
                .find(|c| c.angle_to(&e.dir) <= SAME_DIRECTION)
            {
                Some(&d) => d,
                None => {
                    classes.push(e.dir);
                    e.dir
                }
            };
            if d == e.dir {
                out.push((r, e));
                continue;
            }
            // Re-expressed in the class's direction: the mid-point's offset, the ends' extent.
            let (p0, p1) = (e.dir.point(e.a0, e.c), e.dir.point(e.a1, e.c));
            let (s0, s1) = (d.along(p0), d.along(p1));
            let flip = d.n[0] * e.dir.n[0] + d.n[1] * e.dir.n[1] < 0.0;
            out.push((
                r,
                LineEdge {
                    dir: d,
                    c: d.across([(p0[0] + p1[0]) / 2.0, (p0[1] + p1[1]) / 2.0]),
                    a0: s0.min(s1),
                    a1: s0.max(s1),
                    outward: if flip { -e.outward } else { e.outward },
                },
            ));
        }
    }
    out
}

/// [`merge_walls`], also returning the pairs of rooms found to share a wall.
pub fn merge_walls_with_adjacency(
    polys: &[LinePoly],
    p: &Params,
) -> (Vec<WallFaces>, std::collections::BTreeSet<(usize, usize)>) {
    let mut adjacency = std::collections::BTreeSet::new();
    let edges = classed_edges(polys);
    let mut pairs = Vec::new();
    for (i, (ra, a)) in edges.iter().enumerate() {
        if a.outward < 0.0 {
            continue;
        }
        for (j, (rb, b)) in edges.iter().enumerate() {
            if rb == ra || b.outward > 0.0 || b.dir != a.dir {
                continue;
            }
            let gap = b.c - a.c;
            let (o0, o1) = (a.a0.max(b.a0), a.a1.min(b.a1));
            if gap >= -0.1 && gap <= p.edge_tolerance && o1 - o0 >= p.min_overlap {
                pairs.push((gap.abs(), i, j, o0, o1));
            }
        }
    }
    pairs.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)).then(x.2.cmp(&y.2)));
    let mut covered: Vec<Vec<(f64, f64)>> = vec![Vec::new(); edges.len()];
    let mut pieces = Vec::new();
    for (_, i, j, o0, o1) in pairs {
        let free_i = subtract((o0, o1), &covered[i]);
        for (s0, s1) in free_i {
            for (t0, t1) in subtract((s0, s1), &covered[j]) {
                if t1 - t0 < p.min_overlap {
                    continue;
                }
                let (ra, a) = edges[i];
                let (rb, b) = edges[j];
                let mut rooms = vec![ra, rb];
                rooms.sort_unstable();
                adjacency.insert((rooms[0], rooms[1]));
                pieces.push(WallFaces {
                    dir: a.dir,
                    kind: WallKind::Interior,
                    lo: a.c,
                    hi: b.c,
                    outward: 0.0,
                    a0: t0,
                    a1: t1,
                    rooms,
                    // Edge a faces outward to +: its room lies on the wall's low side.
                    sides: [vec![(t0, t1, ra)], vec![(t0, t1, rb)]],
                });
                covered[i].push((t0, t1));
                covered[j].push((t0, t1));
            }
        }
    }
    for (k, (r, e)) in edges.iter().enumerate() {
        let touches = |v: f64| {
            covered[k]
                .iter()
                .any(|c| (c.0 - v).abs() < 1e-9 || (c.1 - v).abs() < 1e-9)
        };
        for (s0, s1) in subtract((e.a0, e.a1), &covered[k]) {
            // Shorter leftovers are where a perpendicular wall meets the edge; so are short
            // stretches beside a common wall (the perpendicular wall's thickness).
            if s1 - s0 < p.min_overlap
                || (s1 - s0 <= p.max_join_gap && (touches(s0) || touches(s1)))
            {
                continue;
            }
            let side = vec![(s0, s1, *r)];
            pieces.push(WallFaces {
                dir: e.dir,
                kind: WallKind::Exterior,
                lo: e.c,
                hi: e.c,
                outward: e.outward,
                a0: s0,
                a1: s1,
                rooms: vec![*r],
                sides: if e.outward > 0.0 {
                    [side, vec![]]
                } else {
                    [vec![], side]
                },
            });
        }
    }
    (merge_collinear(pieces, p), adjacency)
}

fn merge_collinear(mut pieces: Vec<WallFaces>, p: &Params) -> Vec<WallFaces> {
    pieces.sort_by(|x, y| {
        x.dir
            .theta
            .total_cmp(&y.dir.theta)
            .then(
                (x.kind == WallKind::Exterior, x.outward as i32)
                    .cmp(&(y.kind == WallKind::Exterior, y.outward as i32)),
            )
            .then(x.a0.total_cmp(&y.a0))
            .then(x.lo.total_cmp(&y.lo))
    });
    let mut out: Vec<WallFaces> = Vec::new();
    for w in pieces {
        let hit = out.iter_mut().rev().find(|o| {
            o.dir == w.dir
                && o.kind == w.kind
                && o.outward == w.outward
                && (o.lo - w.lo).abs() <= p.collinear_tolerance
                && (o.hi - w.hi).abs() <= p.collinear_tolerance
                && w.a0 - o.a1 <= p.max_join_gap
                && w.a1 > o.a0
        });
        match hit {
            Some(o) => {
                let (lo_len, w_len) = (o.len(), w.len());
                let t = lo_len + w_len;
                o.lo = (o.lo * lo_len + w.lo * w_len) / t;
                o.hi = (o.hi * lo_len + w.hi * w_len) / t;
                o.a0 = o.a0.min(w.a0);
                o.a1 = o.a1.max(w.a1);
                o.rooms.extend(w.rooms);
                o.rooms.sort_unstable();
                o.rooms.dedup();
                for (mine, theirs) in o.sides.iter_mut().zip(w.sides) {
                    mine.extend(theirs);
                }
            }
            None => out.push(w),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Rect, RectPoly};

    fn rp(x0: f64, y0: f64, x1: f64, y1: f64) -> LinePoly {
        LinePoly::from_rectpoly(&RectPoly::from_rect(&Rect { x0, y0, x1, y1 }), 0.0)
    }

    #[test]
    fn two_offices_on_a_corridor() {
        // Offices A and B (0.1 m wall between them), a corridor above behind a 0.2 m wall.
        let polys = vec![
            rp(0.0, 0.0, 4.0, 3.0),
            rp(4.1, 0.0, 8.0, 3.0),
            rp(0.0, 3.2, 8.0, 5.0),
        ];
        let w = merge_walls(&polys, &crate::Config::default().merge);
        let interior: Vec<&WallFaces> = w.iter().filter(|w| w.kind == WallKind::Interior).collect();
        assert_eq!(interior.len(), 2, "{w:#?}");
        let corridor = interior.iter().find(|w| w.dir == Dir::H).unwrap();
        let near = |a: f64, b: f64| (a - b).abs() < 1e-9;
        assert!(
            near(corridor.lo, 3.0)
                && near(corridor.hi, 3.2)
                && near(corridor.a0, 0.0)
                && near(corridor.a1, 8.0),
            "{corridor:?}"
        );
        assert_eq!(corridor.rooms, vec![0, 1, 2]);
        let ab = interior.iter().find(|w| w.dir == Dir::V).unwrap();
        assert!(near(ab.lo, 4.0) && near(ab.hi, 4.1), "{ab:?}");
        // Exterior: bottom (one wall past both offices), top, left (two faces: offices and
        // corridor, collinear), right likewise.
        let ext: Vec<&WallFaces> = w.iter().filter(|w| w.kind == WallKind::Exterior).collect();
        assert_eq!(ext.len(), 4, "{ext:#?}");
        let bottom = ext
            .iter()
            .find(|w| w.dir == Dir::H && w.outward < 0.0)
            .unwrap();
        assert_eq!((bottom.a0, bottom.a1), (0.0, 8.0));
    }

    #[test]
    fn subtract_intervals() {
        assert_eq!(
            subtract((0.0, 10.0), &[(2.0, 3.0), (5.0, 12.0)]),
            vec![(0.0, 2.0), (3.0, 5.0)]
        );
    }
}
