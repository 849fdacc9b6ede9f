//! The topology that ties a model's rooms to its walls: each room edge on a face of a wall
//! (its id and side), wall ends at junctions on other walls' axes, and openings on walls by
//! offset (as `model.json` has them).
//!
//! # Algorithm
//!
//! An edge `p → q` of a counter-clockwise room polygon has the room on its left. It lies on
//! the face of wall `W` on side `s` (+1 left of `W`'s axis direction, -1 right) when it is
//! parallel to the axis (within [`ANGLE`]), both its ends are at signed distance `s · t / 2`
//! from the axis (within the tolerance), its inward normal points to side `s` (away from the
//! wall), and its projection overlaps the axis. Of several such walls the one it overlaps most
//! is taken. An axis end is at a junction with the wall whose axis it lies on (within the
//! tolerance, not parallel to it). Everything is derived from the geometry, so a model read
//! from any `model.json` has a topology; edges on no face are free (their line stays put when
//! walls move).

use crate::line::{cross, dot, left, Line, P};
use spacewise_model::{Model, Wall};
use std::collections::BTreeMap;

/// Sine of the largest angle between an edge and a wall axis for the edge to lie on its face,
/// and between two axes for them to be parallel (about 1.1°).
pub const ANGLE: f64 = 0.02;

/// Which side of a wall's axis (left or right of the direction from `axis[0]` to `axis[1]`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Side {
    Left,
    Right,
}

impl Side {
    /// +1 for left, -1 for right.
    pub fn sign(self) -> f64 {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }
}

/// The wall face a room edge lies on.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct EdgeRef {
    pub wall: String,
    pub side: Side,
}

/// A wall end that lies on another wall's axis.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Junction {
    pub wall: String,
    /// 0 for `axis[0]`, 1 for `axis[1]`.
    pub end: usize,
    pub on: String,
}

/// The topology of a model: see the module's documentation.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Topology {
    /// For each space id, one entry per polygon edge (edge `i` runs from vertex `i` to `i + 1`).
    pub edges: BTreeMap<String, Vec<Option<EdgeRef>>>,
    pub junctions: Vec<Junction>,
}

/// The axis line of a wall (`None` for a wall of zero length).
pub fn axis_line(w: &Wall) -> Option<Line> {
    Line::through(w.axis[0], w.axis[1])
}

/// The face line of a wall on `side`.
pub fn face_line(w: &Wall, side: Side) -> Option<Line> {
    axis_line(w).map(|l| l.shifted(side.sign() * w.thickness / 2.0))
}

impl Topology {
    /// Derives the topology of `m`, with `tol` (m) as the distance within which an edge is on
    /// a face and an axis end on another axis.
    ///
    /// ```
    /// use spacewise_edit::topology::{Side, Topology};
    /// use spacewise_model::{Label, Model, Space, Wall};
    /// let mut m = Model::default();
    /// m.spaces.push(Space::new("S1", Label::Int(1), vec![[0.1, 0.1], [3.9, 0.1], [3.9, 2.9], [0.1, 2.9]], 0.0, 2.7));
    /// m.walls.push(Wall { id: "W1".into(), axis: [[0.0, 0.0], [4.0, 0.0]], thickness: 0.2, height: 2.7,
    ///     base_elevation: 0.0, kind: Default::default(), spaces: vec!["S1".into()], evidence: None, storey: None });
    /// let t = Topology::derive(&m, 0.01);
    /// let e = t.edges["S1"][0].as_ref().unwrap();
    /// assert_eq!((e.wall.as_str(), e.side), ("W1", Side::Left));
    /// assert!(t.edges["S1"][1].is_none());
    /// ```
    pub fn derive(m: &Model, tol: f64) -> Topology {
        let mut t = Topology::default();
        for s in &m.spaces {
            let refs = space_edges(m, &s.polygon, s.storey.as_deref(), tol);
            t.edges.insert(s.id.clone(), refs);
        }
        t.junctions = junctions(m, tol);
        t
    }

    /// The spaces with an edge on a face of `wall`, with the side they are on.
    pub fn spaces_of(&self, wall: &str) -> Vec<(String, Side)> {
        let mut out: Vec<(String, Side)> = Vec::new();
        for (s, refs) in &self.edges {
            for r in refs.iter().flatten() {
                if r.wall == wall && !out.iter().any(|(o, _)| o == s) {
                    out.push((s.clone(), r.side));
                }
            }
        }
        out
    }
}

/// The face each edge of `poly` lies on (see the module's documentation).
pub fn space_edges(
    m: &Model,
    poly: &[[f64; 2]],
    storey: Option<&str>,
    tol: f64,
) -> Vec<Option<EdgeRef>> {
    let n = poly.len();
    (0..n)
        .map(|i| edge_face(m, poly[i], poly[(i + 1) % n], storey, tol))
        .collect()
}

fn edge_face(m: &Model, p: P, q: P, storey: Option<&str>, tol: f64) -> Option<EdgeRef> {
    let e = Line::through(p, q)?;
    let inward = left(e.d);
    let len = e.along(q);
    let mut best: Option<(f64, f64, EdgeRef)> = None;
    for w in m.walls.iter().filter(|w| w.storey.as_deref() == storey) {
        let Some(a) = axis_line(w) else { continue };
        if cross(a.d, e.d).abs() > ANGLE {
            continue;
        }
        let side = if dot(left(a.d), inward) > 0.0 {
            Side::Left
        } else {
            Side::Right
        };
        let want = side.sign() * w.thickness / 2.0;
        let off = (a.offset(p) - want).abs().max((a.offset(q) - want).abs());
        if off > tol {
            continue;
        }
        let (u0, u1) = (a.along(p), a.along(q));
        let overlap = u0.max(u1).min(w.length() + tol) - u0.min(u1).max(-tol);
        if overlap < (len / 2.0).min(0.05) {
            continue;
        }
        let better = match &best {
            None => true,
            Some((o, d, _)) => overlap > o + 1e-9 || (overlap > o - 1e-9 && off < *d),
        };
        if better {
            best = Some((
                overlap,
                off,
                EdgeRef {
                    wall: w.id.clone(),
                    side,
                },
            ));
        }
    }
    best.map(|b| b.2)
}

/// Each wall end lying on another wall's axis (the nearest such axis).
pub fn junctions(m: &Model, tol: f64) -> Vec<Junction> {
    let mut out = Vec::new();
    for w in &m.walls {
        let Some(a) = axis_line(w) else { continue };
        for end in 0..2 {
            let x = w.axis[end];
            let mut best: Option<(f64, &str)> = None;
            for o in m
                .walls
                .iter()
                .filter(|o| o.id != w.id && o.storey == w.storey)
            {
                let Some(b) = axis_line(o) else { continue };
                if cross(a.d, b.d).abs() <= ANGLE {
                    continue;
                }
                let d = b.offset(x).abs();
                let u = b.along(x);
                if d <= tol && u >= -tol && u <= o.length() + tol && best.is_none_or(|b| d < b.0) {
                    best = Some((d, &o.id));
                }
            }
            if let Some((_, on)) = best {
                out.push(Junction {
                    wall: w.id.clone(),
                    end,
                    on: on.to_string(),
                });
            }
        }
    }
    out
}
