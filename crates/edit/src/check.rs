//! The invariants an edit keeps, as a list of violations: each room edge on its wall's face,
//! rooms simple, counter-clockwise and disjoint, no room crossing a wall, areas equal to their
//! polygons', openings within their walls, and [`Model::validate`].
//!
//! An edit compares the violations after it with those of the model it was given (a
//! reconstructed model may already hold some, such as a room a few centimetres off its wall):
//! it fails on a new one, never on what it was given.

use crate::topology::{face_line, Topology};
use geo::{Area, BooleanOps, BoundingRect};
use spacewise_model::{geom, Model, Wall};
use std::collections::BTreeMap;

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

fn overlaps(a: &geo::Polygon<f64>, b: &geo::Polygon<f64>) -> f64 {
    match (a.bounding_rect(), b.bounding_rect()) {
        (Some(x), Some(y))
            if x.min().x < y.max().x
                && y.min().x < x.max().x
                && x.min().y < y.max().y
                && y.min().y < x.max().y =>
        {
            a.intersection(b).unsigned_area()
        }
        _ => 0.0,
    }
}

/// Every invariant `m` breaks, with `t` saying which face each room edge is on.
pub fn violations(m: &Model, t: &Topology) -> Vec<Violation> {
    let mut out = Vec::new();
    if let Err(e) = m.validate() {
        out.push(v("validate".into(), e.to_string()));
    }
    let walls: BTreeMap<&str, &Wall> = m.walls.iter().map(|w| (w.id.as_str(), w)).collect();
    for s in &m.spaces {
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
    let rooms: Vec<geo::Polygon<f64>> = m.spaces.iter().map(|s| gpoly(&s.polygon)).collect();
    for (i, a) in m.spaces.iter().enumerate() {
        for (j, b) in m.spaces.iter().enumerate().skip(i + 1) {
            if a.storey == b.storey {
                let o = overlaps(&rooms[i], &rooms[j]);
                if o > OVERLAP {
                    out.push(v(
                        format!("overlap {} {}", a.id, b.id),
                        format!("rooms {} and {} would overlap by {o:.3} m²", a.id, b.id),
                    ));
                }
            }
        }
        for w in m.walls.iter().filter(|w| w.storey == a.storey) {
            let Some(body) = wall_body(w) else { continue };
            let o = overlaps(&rooms[i], &gpoly(&body));
            if o > OVERLAP {
                out.push(v(
                    format!("cross {} {}", a.id, w.id),
                    format!("room {} would cross wall {} by {o:.3} m²", a.id, w.id),
                ));
            }
        }
    }
    for o in &m.openings {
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

    #[test]
    fn simple_polygons() {
        assert!(simple(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]));
        assert!(!simple(&[[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]));
    }
}
