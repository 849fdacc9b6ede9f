//! The invariants an edit keeps, as a list of violations: each room edge on its wall's face,
//! rooms simple, counter-clockwise and disjoint, no room crossing a wall, areas equal to their
//! polygons', openings within their walls, and [`Model::validate`].
//!
//! An edit compares the violations after it with those of the model it was given (a
//! reconstructed model may already hold some, such as a room a few centimetres off its wall):
//! it fails on a new one, never on what it was given.

use crate::topology::{face_line, Topology};
use geo::{Area, BooleanOps};
use spacewise_model::{geom, Model, Opening, Space, Wall};
use std::collections::{BTreeMap, BTreeSet};

/// Distance (m) within which an edge is on its face after an edit: above `model.json`'s
/// rounding (0.1 mm), so that a written model reads back valid.
pub const FACE_TOL: f64 = 1e-3;

/// Area (m²) of overlap between two rooms, or a room and a wall, that counts as a crossing:
/// a 1 mm sliver along a 5 m wall is rounding, not a crossing.
pub const OVERLAP: f64 = 5e-3;

/// One broken invariant: `key` names the kind and the elements (to compare two lists),
/// `message` says it for people.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Violation {
    pub key: String,
    pub message: String,
}

fn v(key: String, message: String) -> Violation {
    Violation { key, message }
}

/// The polygon of `pts` for `geo`.
pub(crate) fn gpoly(pts: &[[f64; 2]]) -> geo::Polygon<f64> {
    let ring: Vec<(f64, f64)> = pts.iter().map(|p| (p[0], p[1])).collect();
    geo::Polygon::new(geo::LineString::from(ring), vec![])
}

/// The plan outline of a wall's body: its axis widened by its thickness.
pub fn wall_body(w: &Wall) -> Option<Vec<[f64; 2]>> {
    let (l, r) = (
        face_line(w, crate::topology::Side::Left)?,
        face_line(w, crate::topology::Side::Right)?,
    );
    let len = w.length();
    Some(vec![r.p, r.at(len), l.at(len), l.p])
}

/// Whether a polygon is simple: no two edges that are not neighbours meet, as the writers'
/// sanitizer has it ([`geom::crosses_itself`]), so that an edit never makes a room it drops.
pub fn simple(poly: &[[f64; 2]]) -> bool {
    !geom::crosses_itself(poly)
}

/// The bounding box of a polygon: `[min x, min y, max x, max y]`.
fn bbox(pts: &[[f64; 2]]) -> [f64; 4] {
    pts.iter().fold(
        [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ],
        |b, p| {
            [
                b[0].min(p[0]),
                b[1].min(p[1]),
                b[2].max(p[0]),
                b[3].max(p[1]),
            ]
        },
    )
}

/// A polygon with its bounding box, for overlap tests that are mostly rejected by the boxes.
struct Shape<'a> {
    pts: std::borrow::Cow<'a, [[f64; 2]]>,
    bbox: [f64; 4],
}

impl<'a> Shape<'a> {
    fn new(pts: std::borrow::Cow<'a, [[f64; 2]]>) -> Shape<'a> {
        let bbox = bbox(&pts);
        Shape { pts, bbox }
    }

    /// The area two shapes share (0 when their boxes do not overlap).
    fn overlap(&self, o: &Shape) -> f64 {
        let (x, y) = (self.bbox, o.bbox);
        if x[0] < y[2] && y[0] < x[2] && x[1] < y[3] && y[1] < x[3] {
            gpoly(&self.pts)
                .intersection(&gpoly(&o.pts))
                .unsigned_area()
        } else {
            0.0
        }
    }
}

/// The elements an edit touched (by id): only their invariants can have changed, so an edit
/// checks only them ([`violations_in`]) against the model it was given.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Touched {
    pub spaces: BTreeSet<String>,
    pub walls: BTreeSet<String>,
    pub openings: BTreeSet<String>,
}

impl Touched {
    /// What differs from `before` (with its topology `tb`) to `after` (with `ta`): walls,
    /// rooms and openings added, removed or changed in any field, the rooms whose edges were
    /// tied to other faces or have an edge on a touched wall's face, and the openings in a
    /// touched wall.
    pub fn between(before: &Model, tb: &Topology, after: &Model, ta: &Topology) -> Touched {
        let mut t = Touched::default();
        let was: BTreeMap<&str, &Wall> = before.walls.iter().map(|w| (w.id.as_str(), w)).collect();
        for w in &after.walls {
            if was.get(w.id.as_str()) != Some(&w) {
                t.walls.insert(w.id.clone());
            }
        }
        let now: BTreeSet<&str> = after.walls.iter().map(|w| w.id.as_str()).collect();
        t.walls.extend(
            was.keys()
                .filter(|id| !now.contains(*id))
                .map(|id| id.to_string()),
        );
        let rooms: BTreeMap<&str, &Space> =
            before.spaces.iter().map(|s| (s.id.as_str(), s)).collect();
        for s in &after.spaces {
            let refs = ta.edges.get(&s.id);
            if rooms.get(s.id.as_str()) != Some(&s)
                || refs != tb.edges.get(&s.id)
                || refs
                    .into_iter()
                    .flatten()
                    .flatten()
                    .any(|r| t.walls.contains(&r.wall))
            {
                t.spaces.insert(s.id.clone());
            }
        }
        let openings: BTreeMap<&str, &Opening> =
            before.openings.iter().map(|o| (o.id.as_str(), o)).collect();
        for o in &after.openings {
            if openings.get(o.id.as_str()) != Some(&o) || t.walls.contains(&o.wall) {
                t.openings.insert(o.id.clone());
            }
        }
        t
    }
}

/// Every invariant `m` breaks, with `t` saying which face each room edge is on.
pub fn violations(m: &Model, t: &Topology) -> Vec<Violation> {
    violations_in(m, t, None)
}

/// The invariants `m` breaks that involve an element of `only` (every one with `None`): a
/// room's own (edges on their faces, simple, its area), two rooms overlapping or a room and a
/// wall body when either is touched, a touched opening outside its wall, and
/// [`Model::validate`] of the touched elements. When the model before the edit broke no more
/// than what is known, these are all the new violations the edit can have made.
pub fn violations_in(m: &Model, t: &Topology, only: Option<&Touched>) -> Vec<Violation> {
    let mut out = Vec::new();
    let valid = match only {
        None => m.validate(),
        Some(o) => {
            let part = Model {
                spaces: m
                    .spaces
                    .iter()
                    .filter(|s| o.spaces.contains(&s.id))
                    .cloned()
                    .collect(),
                walls: m
                    .walls
                    .iter()
                    .filter(|w| o.walls.contains(&w.id))
                    .cloned()
                    .collect(),
                openings: m
                    .openings
                    .iter()
                    .filter(|x| o.openings.contains(&x.id))
                    .cloned()
                    .collect(),
                storeys: m.storeys.clone(),
                ..Model::default()
            };
            // The whole model's error, which names the element by its place in it.
            part.validate().or_else(|_| m.validate())
        }
    };
    if let Err(e) = valid {
        out.push(v("validate".into(), e.to_string()));
    }
    let room_in = |s: &Space| only.is_none_or(|o| o.spaces.contains(&s.id));
    let wall_in = |w: &Wall| only.is_none_or(|o| o.walls.contains(&w.id));
    let walls: BTreeMap<&str, &Wall> = m.walls.iter().map(|w| (w.id.as_str(), w)).collect();
    for s in m.spaces.iter().filter(|s| room_in(s)) {
        if let Some(refs) = t.edges.get(&s.id) {
            let n = s.polygon.len();
            for (i, r) in refs.iter().enumerate().take(n) {
                let Some(r) = r else { continue };
                let Some(face) = walls
                    .get(r.wall.as_str())
                    .and_then(|w| face_line(w, r.side))
                else {
                    out.push(v(
                        format!("face {} {}", s.id, r.wall),
                        format!(
                            "room {} has an edge on wall {}, which is gone",
                            s.id, r.wall
                        ),
                    ));
                    continue;
                };
                let d = face
                    .offset(s.polygon[i])
                    .abs()
                    .max(face.offset(s.polygon[(i + 1) % n]).abs());
                if d > FACE_TOL {
                    out.push(v(
                        format!("face {} {}", s.id, r.wall),
                        format!(
                            "room {}'s edge {i} is {d:.4} m off the face of wall {}",
                            s.id, r.wall
                        ),
                    ));
                }
            }
        }
        if geom::area(&s.polygon) <= 0.0 || !simple(&s.polygon) {
            out.push(v(
                format!("inverted {}", s.id),
                format!("room {} would be inverted or cross itself", s.id),
            ));
        }
        let a = geom::area(&s.polygon).abs();
        if (s.area - a).abs() > 1e-3 + 1e-6 * a {
            out.push(v(
                format!("area {}", s.id),
                format!(
                    "room {}'s area {} is not its polygon's {a:.4}",
                    s.id, s.area
                ),
            ));
        }
    }
    let rooms: Vec<Shape> = m
        .spaces
        .iter()
        .map(|s| Shape::new(std::borrow::Cow::Borrowed(&s.polygon)))
        .collect();
    let bodies: Vec<Option<Shape>> = m
        .walls
        .iter()
        .map(|w| wall_body(w).map(|b| Shape::new(std::borrow::Cow::Owned(b))))
        .collect();
    // Pairs with a touched element: each touched room with every room and wall, each
    // touched wall with every room not touched (in the model's order, the lower index first).
    let mut pairs: Vec<(usize, usize)> = Vec::new();
    let mut crossings: Vec<(usize, usize)> = Vec::new();
    let n = m.spaces.len();
    for i in (0..n).filter(|&i| room_in(&m.spaces[i])) {
        for j in (0..n).filter(|&j| j != i) {
            if !room_in(&m.spaces[j]) || i < j {
                pairs.push((i.min(j), i.max(j)));
            }
        }
        crossings.extend((0..m.walls.len()).map(|k| (i, k)));
    }
    for k in (0..m.walls.len()).filter(|&k| only.is_some() && wall_in(&m.walls[k])) {
        crossings.extend((0..n).filter(|&i| !room_in(&m.spaces[i])).map(|i| (i, k)));
    }
    pairs.sort_unstable();
    crossings.sort_unstable();
    for (i, j) in pairs {
        let (a, b) = (&m.spaces[i], &m.spaces[j]);
        if a.storey == b.storey {
            let o = rooms[i].overlap(&rooms[j]);
            if o > OVERLAP {
                out.push(v(
                    format!("overlap {} {}", a.id, b.id),
                    format!("rooms {} and {} would overlap by {o:.3} m²", a.id, b.id),
                ));
            }
        }
    }
    for (i, k) in crossings {
        let (a, w) = (&m.spaces[i], &m.walls[k]);
        let Some(body) = bodies[k].as_ref().filter(|_| w.storey == a.storey) else {
            continue;
        };
        let o = rooms[i].overlap(body);
        if o > OVERLAP {
            out.push(v(
                format!("cross {} {}", a.id, w.id),
                format!("room {} would cross wall {} by {o:.3} m²", a.id, w.id),
            ));
        }
    }
    for o in m
        .openings
        .iter()
        .filter(|o| only.is_none_or(|t| t.openings.contains(&o.id)))
    {
        let fits = walls.get(o.wall.as_str()).is_some_and(|w| {
            o.offset - o.width / 2.0 >= -FACE_TOL
                && o.offset + o.width / 2.0 <= w.length() + FACE_TOL
                && o.sill + o.height <= w.height + FACE_TOL
        });
        if !fits {
            out.push(v(
                format!("opening {}", o.id),
                format!("opening {} would not fit in wall {}", o.id, o.wall),
            ));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{apply, Op};
    use spacewise_model::{Label, WallKind};

    /// A wall that no room's edge is on, moved into a room: only the wall is touched, and the
    /// room it now crosses is found by the touched wall's side of the check.
    #[test]
    fn a_touched_wall_is_checked_against_the_rooms_it_did_not_bound() {
        let wall = |id: &str, a: [f64; 2], b: [f64; 2]| Wall {
            id: id.into(),
            axis: [a, b],
            thickness: 0.2,
            height: 2.7,
            base_elevation: 0.0,
            kind: WallKind::Interior,
            spaces: vec![],
            evidence: None,
            storey: None,
        };
        let m = Model {
            walls: vec![
                wall("W1", [0.0, 0.0], [4.0, 0.0]),
                wall("W2", [6.0, 0.5], [6.0, 2.5]),
            ],
            spaces: vec![Space::new(
                "S1",
                Label::Int(1),
                vec![[0.1, 0.1], [3.9, 0.1], [3.9, 2.9], [0.1, 2.9]],
                0.0,
                2.7,
            )],
            ..Model::default()
        };
        // W2 runs up (+y): its left is -x.
        let far = Op::Move {
            wall: "W2".into(),
            by: 4.0,
        };
        let t = Topology::derive(&m, 0.05);
        let mut moved = m.clone();
        moved.walls[1].axis = [[2.0, 0.5], [2.0, 2.5]];
        let touched = Touched::between(&m, &t, &moved, &t);
        assert_eq!(touched.walls, BTreeSet::from(["W2".to_string()]));
        assert!(touched.spaces.is_empty());
        let found = violations_in(&moved, &t, Some(&touched));
        assert_eq!(found.len(), 1, "{found:?}");
        assert_eq!(found[0].key, "cross S1 W2");
        let e = apply(&m, &[far], 0.05).unwrap_err().to_string();
        assert!(e.contains("room S1 would cross wall W2"), "{e}");
        // Moved by 1 m it stays outside the room.
        assert!(apply(
            &m,
            &[Op::Move {
                wall: "W2".into(),
                by: 1.0
            }],
            0.05
        )
        .is_ok());
    }

    #[test]
    fn simple_polygons() {
        assert!(simple(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]));
        assert!(!simple(&[[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]));
    }
}
