//! Stage "adjust" (thesis 3.2.4): connecting the spaces' boundaries.
//!
//! `midpoint` (the thesis): where two adjacent rooms face each other across a gap narrower than
//! the common-edge tolerance, both edges move to the middle of the gap. `snap` (default): every
//! edge moves to the inner face of its wall as measured by [`super::face::find_face`], so rooms
//! are net spaces and the walls lie in the gaps between them.

use super::face::{find_face, Face, Neighbours, RoomPoints, Search};
use crate::config::Config;
use crate::geometry::{Rect, RectPoly};
use crate::scene::ClassPoints;

/// Moves facing edges of adjacent rooms to the middle of the gap between them.
pub fn midpoint(rects: &mut [Rect], neighbours: &[Vec<usize>], tolerance: f64) {
    for a in 0..rects.len() {
        for &b in &neighbours[a] {
            if b <= a {
                continue;
            }
            let (p, q) = (rects[a], rects[b]);
            let over_x = p.x1.min(q.x1) - p.x0.max(q.x0);
            let over_y = p.y1.min(q.y1) - p.y0.max(q.y0);
            if over_y > 0.0 {
                if (0.0..=tolerance).contains(&(q.x0 - p.x1)) {
                    let m = (q.x0 + p.x1) / 2.0;
                    rects[a].x1 = m;
                    rects[b].x0 = m;
                } else if (0.0..=tolerance).contains(&(p.x0 - q.x1)) {
                    let m = (p.x0 + q.x1) / 2.0;
                    rects[a].x0 = m;
                    rects[b].x1 = m;
                }
            }
            if over_x > 0.0 {
                if (0.0..=tolerance).contains(&(q.y0 - p.y1)) {
                    let m = (q.y0 + p.y1) / 2.0;
                    rects[a].y1 = m;
                    rects[b].y0 = m;
                } else if (0.0..=tolerance).contains(&(p.y0 - q.y1)) {
                    let m = (p.y0 + q.y1) / 2.0;
                    rects[a].y0 = m;
                    rects[b].y1 = m;
                }
            }
        }
    }
}

/// Snaps the chosen edges of `poly` to their wall faces: two passes with `range` (the second
/// sees the first's corrected neighbours), then a fine pass.
/// Returns the faces found, by edge.
///
/// With `others` (every room's points, and this room's index), an edge never moves outward
/// past where the next room's floor begins: a wall further out bounds that room, not this one
/// (a room shaped by a wall of another direction, whose box reaches past it).
pub fn snap(
    poly: &mut RectPoly,
    edges: &[usize],
    room: &RoomPoints,
    walls: &ClassPoints,
    others: Option<(&Neighbours, usize)>,
    range: f64,
    cfg: &Config,
) -> Vec<Option<Face>> {
    let mut faces = vec![None; poly.c.len()];
    for r in [range, range, 0.1f64.min(range)] {
        for &k in edges {
            let e = poly.edge(k).into();
            let outward = match others {
                Some((n, own)) => n
                    .begins(&e, own, r)
                    .map_or(r, |b| (b - cfg.adjust.neighbour_gap).max(0.0).min(r)),
                None => r,
            };
            let search = Search {
                outward,
                inward: r.min(0.45 * depth_behind(poly, k)),
                min_support: cfg.adjust.min_support,
            };
            if let Some(f) = find_face(&e, room, walls, &search) {
                poly.c[k] = f.coord;
                faces[k] = Some(f);
            }
        }
    }
    faces
}

/// How deep the room is behind edge `k`: the distance to the nearest opposite edge that
/// overlaps it (for an L-shaped room, the arm's width, not the bounding box's).
pub fn depth_behind(poly: &RectPoly, k: usize) -> f64 {
    let e = poly.edge(k);
    poly.edges()
        .iter()
        .filter(|o| {
            o.horizontal == e.horizontal
                && o.outward != e.outward
                && o.a0.max(e.a0) < o.a1.min(e.a1)
        })
        .map(|o| (o.c - e.c).abs())
        .fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn depth_behind_an_l_shaped_rooms_edges() {
        // L: 0..8 x 0..6 without the corner x > 4, y > 4.
        let p = RectPoly {
            first_horizontal: true,
            c: vec![0.0, 8.0, 4.0, 4.0, 6.0, 0.0],
        };
        assert!(p.area() > 0.0);
        assert_eq!(
            depth_behind(&p, 5),
            4.0,
            "the left edge faces the notch edge at x = 4"
        );
        assert_eq!(
            depth_behind(&p, 0),
            4.0,
            "the bottom edge faces the notch edge at y = 4"
        );
        assert_eq!(depth_behind(&p, 1), 8.0);
    }

    #[test]
    fn joint_edges_meet_in_the_middle() {
        let mut r = vec![
            Rect {
                x0: 0.0,
                y0: 0.0,
                x1: 4.0,
                y1: 3.0,
            },
            Rect {
                x0: 4.3,
                y0: 0.0,
                x1: 8.0,
                y1: 3.0,
            },
            Rect {
                x0: 0.0,
                y0: 3.2,
                x1: 4.0,
                y1: 6.0,
            },
        ];
        midpoint(&mut r, &[vec![1, 2], vec![0], vec![0]], 0.5);
        assert_eq!((r[0].x1, r[1].x0), (4.15, 4.15));
        assert!((r[0].y1 - 3.1).abs() < 1e-12 && (r[2].y0 - 3.1).abs() < 1e-12);
    }
}
