//! Stage "adjust" (thesis 3.2.4): connecting the spaces' boundaries.
//!
//! `midpoint` (the thesis): where two adjacent rooms face each other across a gap narrower than
//! the common-edge tolerance, both edges move to the middle of the gap. `snap` (default): every
//! edge moves to the inner face of its wall as measured by [`super::face::find_face`], so rooms
//! are net spaces and the walls lie in the gaps between them.

use super::face::{find_face, Face, Neighbours, RoomPoints, Search};
use crate::config::Config;
use crate::geometry::{quantile, Rect, RectPoly};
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
/// `ceiling` and `floor` are the room's ceiling and floor heights, when known (see
/// [`Search::ceiling`] and [`Search::floor`]).
/// With `others` (every room's points, and this room's index), an edge never moves outward
/// past where the next room's floor begins: a wall further out bounds that room, not this one
/// (a room shaped by a wall of another direction, whose box reaches past it).
#[allow(clippy::too_many_arguments)]
pub fn snap(
    poly: &mut RectPoly,
    edges: &[usize],
    room: &RoomPoints,
    walls: &ClassPoints,
    others: Option<(&Neighbours, usize)>,
    range: f64,
    (floor, ceiling): (Option<f64>, Option<f64>),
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
                ceiling,
                top_band: cfg.adjust.top_band,
                floor,
                low_band: cfg.adjust.low_band,
                min_low: cfg.adjust.min_low,
                recess: cfg.adjust.recess,
                lean: cfg.adjust.lean,
                sill_max: cfg.adjust.sill_max,
            };
            if let Some(f) = find_face(&e, room, walls, &search) {
                poly.c[k] = f.coord;
                faces[k] = Some(f);
            }
        }
    }
    faces
}

/// A room's ceiling (or floor) height: the median height of the ceiling (floor) points (main
/// frame, in the box `area` of the main frame) that lie over the room's own labelled points (`room`, in its frame
/// at `angle` radians from the main one), in the 0.5 m cells of the room's index. Over the
/// room's points only: the room's box may reach over a neighbour with another ceiling (the
/// room in a corner cut by a diagonal wall). `None` without such points.
pub fn height_over(
    room: &RoomPoints,
    ceiling: &ClassPoints,
    area: &Rect,
    angle: f64,
) -> Option<f64> {
    let (s, c) = (-angle).sin_cos();
    let mut z = Vec::new();
    ceiling.grid.for_each_in(area, |i| {
        let p = ceiling.xy[i];
        if area.contains(p)
            && room
                .grid
                .occupied([c * p[0] - s * p[1], s * p[0] + c * p[1]])
        {
            z.push(ceiling.z[i]);
        }
    });
    quantile(&mut z, 0.5)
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

    #[test]
    fn a_rooms_ceiling_is_the_one_over_its_own_points() {
        // The room's labelled points fill x 0..2 (its ceiling at 2.5 m); its box reaches to
        // x = 4 over a neighbour whose 3.0 m ceiling holds more points.
        let room = RoomPoints::new(
            (0..40)
                .flat_map(|i| (0..40).map(move |j| [i as f64 * 0.05, j as f64 * 0.05]))
                .collect(),
        );
        let (mut xy, mut z) = (Vec::new(), Vec::new());
        for i in 0..80 {
            for j in 0..40 {
                let x = i as f64 * 0.05 + 0.01;
                xy.push([x, j as f64 * 0.05]);
                z.push(if x < 2.0 { 2.5 } else { 3.0 });
                if x >= 2.0 {
                    xy.push([x, j as f64 * 0.05 + 0.02]);
                    z.push(3.0);
                }
            }
        }
        let ceiling = ClassPoints::new(xy, z);
        let area = Rect {
            x0: 0.0,
            y0: 0.0,
            x1: 4.0,
            y1: 2.0,
        };
        assert_eq!(height_over(&room, &ceiling, &area, 0.0), Some(2.5));
        // The same room in a frame at 90° to the main one (its points turned by -90°): the
        // ceiling points are turned into it.
        let turned = RoomPoints::new(room.pts.iter().map(|p| [p[1], -p[0]]).collect());
        let quarter = std::f64::consts::FRAC_PI_2;
        assert_eq!(height_over(&turned, &ceiling, &area, quarter), Some(2.5));
        let empty = RoomPoints::new(vec![[10.0, 10.0]]);
        assert_eq!(height_over(&empty, &ceiling, &area, 0.0), None);
    }
}
