//! Stage "overlaps" (issues 28 and 30): no room overlaps another. Boxes placed from labelled
//! points overlap where a room's labelled floor is not a box (an L wrapped round its
//! neighbour, a corridor bent round a room): each box takes in what it spans. Where two
//! outlines intersect, one room gives the intersection up: its outline is cut back along the
//! other's edge when one straight cut does (losing at most `overlaps.clip_loss` m² more than
//! the exact difference), else it becomes the difference of the two (notched round its
//! neighbour). Of the two ways round, the one that leaves fewer of the loser's own points
//! outside it is taken (on a tie, the one that loses less area). A room lying wholly inside
//! another keeps its place and the other is notched or cut round it.

use crate::config::Overlaps;
use geo::{Area, BooleanOps, BoundingRect, Contains, Coord, LineString, MultiPolygon, Polygon};
use spacewise_geometry::{Dir, Line, LinePoly};

/// One overlap taken out: room `loser` gave up `area` m² to room `winner`.
#[derive(Debug, Clone, PartialEq)]
pub struct Change {
    pub loser: usize,
    pub winner: usize,
    pub area: f64,
    /// Cut back along one line (else the exact difference).
    pub straight: bool,
}

/// What [`resolve`] did, and the overlaps it could not take out (rooms `a`, `b`, m²).
#[derive(Debug, Clone, Default)]
pub struct Resolved {
    pub changes: Vec<Change>,
    pub left: Vec<(usize, usize, f64)>,
}

/// The simple polygon of a ring of vertices (`geo`'s).
pub(crate) fn ring(v: &[[f64; 2]]) -> Polygon<f64> {
    Polygon::new(
        LineString::from(
            v.iter()
                .map(|p| Coord { x: p[0], y: p[1] })
                .collect::<Vec<_>>(),
        ),
        vec![],
    )
}

/// An outline as `geo`'s polygon.
pub(crate) fn polygon(p: &LinePoly) -> Polygon<f64> {
    ring(&p.vertices())
}

/// The area (m²) where `a` and `b` intersect, and the intersection.
fn intersection(a: &LinePoly, b: &LinePoly) -> (f64, MultiPolygon<f64>) {
    let (pa, pb) = (polygon(a), polygon(b));
    match (pa.bounding_rect(), pb.bounding_rect()) {
        (Some(ra), Some(rb))
            if ra.min().x < rb.max().x
                && rb.min().x < ra.max().x
                && ra.min().y < rb.max().y
                && rb.min().y < ra.max().y => {}
        _ => return (0.0, MultiPolygon::new(vec![])),
    }
    let i = pa.intersection(&pb);
    (i.unsigned_area(), i)
}

/// The outline of a simple ring whose edges lie on lines of `from` (within a micrometre; an
/// edge on none takes its own line), counter-clockwise, simplified; `None` when it is not a
/// simple polygon.
pub(crate) fn from_ring(ring: &LineString<f64>, from: &[&LinePoly]) -> Option<LinePoly> {
    let mut v: Vec<[f64; 2]> = ring.coords().map(|c| [c.x, c.y]).collect();
    if v.len() > 1 && v.first() == v.last() {
        v.pop();
    }
    if v.len() < 3 {
        return None;
    }
    if spacewise_model::geom::area(&v) < 0.0 {
        v.reverse();
    }
    let n = v.len();
    let lines = (0..n)
        .map(|k| {
            let (a, b) = (v[k], v[(k + 1) % n]);
            from.iter()
                .flat_map(|p| p.lines.iter())
                .find(|l| {
                    (l.dir.across(a) - l.c).abs() < 1e-6 && (l.dir.across(b) - l.c).abs() < 1e-6
                })
                .copied()
                .unwrap_or_else(|| {
                    let (dir, _) = Dir::of_normal([a[1] - b[1], b[0] - a[0]]);
                    Line {
                        dir,
                        c: dir.across(a),
                    }
                })
        })
        .collect::<Vec<Line>>();
    // Neighbours on one line (within 0.1 mm and a microradian), from the two outlines or a
    // spike the difference left along a shared edge, become one line.
    let mut lines = lines;
    for k in 1..=lines.len() {
        let n = lines.len();
        let (a, b) = (lines[(k - 1) % n], lines[k % n]);
        if a.dir.angle_to(&b.dir) < 1e-6 && (a.c - b.c).abs() < 1e-4 {
            lines[k % n] = a;
        }
    }
    let mut p = LinePoly { lines };
    p.simplify();
    p.is_simple().then_some(p)
}

/// `loser` without what it shares with `winner`: the largest straight cut along one of
/// `winner`'s edges that leaves less than `min_area` of the overlap, or the exact difference
/// (its largest piece, when it has no hole), whichever keeps more (the cut preferred within
/// `clip_loss`). `None` when neither exists.
fn shrink(loser: &LinePoly, winner: &LinePoly, p: &Overlaps) -> Option<(LinePoly, bool)> {
    // The winner's lines within 2 cm of one of the loser's, parallel, are taken as that one:
    // two boxes whose sides run along one wall leave no millimetre sliver between them.
    let mut snapped = winner.clone();
    for l in snapped.lines.iter_mut() {
        if let Some(o) = loser
            .lines
            .iter()
            .find(|o| o.dir.angle_to(&l.dir) < 1e-4 && (o.c - l.c).abs() < 0.02)
        {
            *l = *o;
        }
    }
    if !snapped.is_simple() {
        snapped = winner.clone();
    }
    let winner = &snapped;
    let mut best_clip: Option<(f64, LinePoly)> = None;
    for e in winner.edges() {
        // The winner lies on the edge's low side when `outward` is +1: keep the high side.
        let Some(c) = loser.clip(e.dir, e.c, e.outward < 0.0) else {
            continue;
        };
        if intersection(&c, winner).0 >= p.min_area {
            continue;
        }
        let a = c.area();
        if best_clip.as_ref().is_none_or(|b| a > b.0) {
            best_clip = Some((a, c));
        }
    }
    let diff = polygon(loser).difference(&polygon(winner));
    let best_diff = diff
        .0
        .iter()
        .filter(|q| q.interiors().is_empty())
        .max_by(|a, b| a.unsigned_area().total_cmp(&b.unsigned_area()))
        .filter(|q| q.unsigned_area() >= p.min_area)
        .and_then(|q| from_ring(q.exterior(), &[loser, winner]))
        .map(|d| (d.area(), d));
    match (best_clip, best_diff) {
        (Some(c), Some(d)) if c.0 >= d.0 - p.clip_loss => Some((c.1, true)),
        (_, Some(d)) => Some((d.1, false)),
        (Some(c), None) => Some((c.1, true)),
        (None, None) => None,
    }
}

/// The edges of `loser` that lie on lines of `winner` (where it was cut or notched) pulled
/// back into it to where its own `points` begin (their `p.pull_quantile` distance from the
/// edge, within `p.pull_max`; at least `p.pull_min_points` of them along the edge): the
/// neighbour's face is not the room's, the wall between them is. An edge with too few points
/// near it, or whose move would leave no simple polygon, stays.
fn pull_back(loser: &mut LinePoly, winner: &LinePoly, points: &[[f64; 2]], p: &Overlaps) {
    for k in 0..loser.lines.len() {
        let l = loser.lines[k];
        if !winner
            .lines
            .iter()
            .any(|w| w.dir == l.dir && (w.c - l.c).abs() < 1e-9)
        {
            continue;
        }
        let e = loser.edge(k);
        // Inside is where `outward * (c - across)` is positive.
        let margin = 0.2_f64.min(e.len() / 4.0);
        let mut d: Vec<f64> = points
            .iter()
            .filter(|q| {
                let a = e.dir.along(**q);
                a > e.a0 + margin && a < e.a1 - margin
            })
            .map(|q| e.outward * (e.c - e.dir.across(*q)))
            .filter(|&d| (0.0..p.pull_max).contains(&d))
            .collect();
        if d.len() < p.pull_min_points {
            continue;
        }
        let Some(at) = spacewise_geometry::quantile(&mut d, p.pull_quantile) else {
            continue;
        };
        let mut moved = loser.clone();
        moved.lines[k].c = l.c - e.outward * at;
        if moved.is_simple() {
            *loser = moved;
        }
    }
}

/// Takes every overlap of at least `p.min_area` out of `outlines`, largest first; `points`
/// are each room's own points in the same frame (they decide who keeps an overlap).
pub fn resolve(outlines: &mut [LinePoly], points: &[&[[f64; 2]]], p: &Overlaps) -> Resolved {
    let n = outlines.len();
    let mut out = Resolved::default();
    let mut given_up: Vec<(usize, usize)> = Vec::new();
    // Each change removes one overlap for good (the loser only shrinks); the bound is a guard.
    for _ in 0..4 * n * n.max(1) {
        let mut worst: Option<(f64, usize, usize)> = None;
        for i in 0..n {
            for j in i + 1..n {
                if given_up.contains(&(i, j)) {
                    continue;
                }
                let (a, _) = intersection(&outlines[i], &outlines[j]);
                if a >= p.min_area && worst.as_ref().is_none_or(|w| a > w.0) {
                    worst = Some((a, i, j));
                }
            }
        }
        let Some((area, i, j)) = worst else {
            break;
        };
        // Each way round: the loser's outline after, and how many of its own points it loses
        // (in its outline before, not after). The way that loses fewer gives it up; on a tie
        // the one that loses less area.
        let lost_points = |k: usize, after: &LinePoly| {
            let (before, after) = (polygon(&outlines[k]), polygon(after));
            points[k]
                .iter()
                .map(|q| Coord { x: q[0], y: q[1] })
                .filter(|c| before.contains(c) && !after.contains(c))
                .count()
        };
        let way = |loser: usize, winner: usize| {
            // A room wholly inside the other does not give way (it would vanish).
            if (outlines[loser].area() - area).abs() < p.min_area {
                return None;
            }
            shrink(&outlines[loser], &outlines[winner], p).map(|(s, straight)| {
                let cost = (lost_points(loser, &s), outlines[loser].area() - s.area());
                (cost, loser, winner, s, straight)
            })
        };
        let best = [way(i, j), way(j, i)]
            .into_iter()
            .flatten()
            .min_by(|a, b| a.0 .0.cmp(&b.0 .0).then(a.0 .1.total_cmp(&b.0 .1)));
        match best {
            Some((_, loser, winner, mut s, straight)) => {
                pull_back(&mut s, &outlines[winner], points[loser], p);
                outlines[loser] = s;
                out.changes.push(Change {
                    loser,
                    winner,
                    area,
                    straight,
                });
            }
            None => {
                given_up.push((i, j));
                out.left.push((i, j, area));
            }
        }
    }
    out
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use spacewise_geometry::{Rect, RectPoly};

    /// The box `x0..x1` × `y0..y1` as an outline.
    pub(crate) fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> LinePoly {
        LinePoly::from_rectpoly(&RectPoly::from_rect(&Rect { x0, y0, x1, y1 }), 0.0)
    }

    /// Points every 0.1 m over the box, its edges included.
    fn grid(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<[f64; 2]> {
        let (nx, ny) = (
            ((x1 - x0) / 0.1).round() as usize,
            ((y1 - y0) / 0.1).round() as usize,
        );
        (0..=nx)
            .flat_map(|i| (0..=ny).map(move |j| [x0 + i as f64 * 0.1, y0 + j as f64 * 0.1]))
            .collect()
    }

    #[test]
    fn a_box_over_its_neighbours_floor_is_cut_back_along_the_neighbours_edge() {
        // Room 0's box (0..6 x 0..4) reaches 1 m into room 1 (5..9 x 0..4), whose points are
        // there; room 0's points stop at x = 5.
        let mut o = vec![rect(0.0, 0.0, 6.0, 4.0), rect(5.0, 0.0, 9.0, 4.0)];
        let (p0, p1) = (grid(0.0, 0.0, 5.0, 4.0), grid(5.0, 0.0, 9.0, 4.0));
        let r = resolve(&mut o, &[&p0, &p1], &Overlaps::default());
        assert_eq!(r.changes.len(), 1);
        assert_eq!((r.changes[0].loser, r.changes[0].straight), (0, true));
        assert!((o[0].area() - 20.0).abs() < 1e-9, "{}", o[0].area());
        assert!((o[1].area() - 16.0).abs() < 1e-9);
        assert!(r.left.is_empty());
    }

    #[test]
    fn a_box_over_a_room_in_its_corner_is_notched_round_it() {
        // An L-shaped room's box (0..8 x 0..6) over room 1 in its corner (5..8 x 3..6).
        let mut o = vec![rect(0.0, 0.0, 8.0, 6.0), rect(5.0, 3.0, 8.0, 6.0)];
        let mut p0 = grid(0.0, 0.0, 8.0, 3.0);
        p0.extend(grid(0.0, 3.0, 5.0, 6.0));
        let p1 = grid(5.0, 3.0, 8.0, 6.0);
        let r = resolve(&mut o, &[&p0, &p1], &Overlaps::default());
        assert_eq!(r.changes.len(), 1);
        assert!(!r.changes[0].straight, "a straight cut would lose 15 m²");
        assert_eq!(o[0].lines.len(), 6, "an L");
        assert!((o[0].area() - 39.0).abs() < 1e-9, "{}", o[0].area());
        assert!(intersection(&o[0], &o[1]).0 < 1e-9);
    }

    #[test]
    fn a_room_inside_another_keeps_its_place() {
        // Room 1 (2..4 x 2..4) lies inside room 0 (0..8 x 0..6), which has more points there
        // (its floor is seen around and, mislabelled, under room 1): room 0 gives way all the
        // same, by the straight cut that keeps most of it (a hole cannot be).
        let mut o = vec![rect(0.0, 0.0, 8.0, 6.0), rect(2.0, 2.0, 4.0, 4.0)];
        let p0 = grid(0.0, 0.0, 8.0, 6.0);
        let p1 = grid(2.5, 2.5, 3.5, 3.5);
        let r = resolve(&mut o, &[&p0, &p1], &Overlaps::default());
        assert_eq!(r.changes.len(), 1);
        assert_eq!(r.changes[0].loser, 0);
        assert!((o[1].area() - 4.0).abs() < 1e-9);
        assert!((o[0].area() - 24.0).abs() < 1e-9, "{}", o[0].area());
    }

    #[test]
    fn the_cut_edge_is_pulled_back_to_the_rooms_own_points_behind_the_wall() {
        // Room 1's face is at x = 5; room 0's points stop at x = 4.7 (a 0.3 m wall between).
        let mut o = vec![rect(0.0, 0.0, 6.0, 4.0), rect(5.0, 0.0, 9.0, 4.0)];
        let (p0, p1) = (grid(0.0, 0.0, 4.7, 4.0), grid(5.0, 0.0, 9.0, 4.0));
        let r = resolve(&mut o, &[&p0, &p1], &Overlaps::default());
        assert_eq!(r.changes.len(), 1);
        assert!((o[0].bbox().x1 - 4.7).abs() < 1e-6, "{:?}", o[0].bbox());
        assert!((o[1].area() - 16.0).abs() < 1e-9);
    }

    #[test]
    fn rooms_that_only_touch_are_left_alone() {
        let mut o = vec![rect(0.0, 0.0, 5.0, 4.0), rect(5.0, 0.0, 9.0, 4.0)];
        let r = resolve(&mut o, &[&[], &[]], &Overlaps::default());
        assert!(r.changes.is_empty() && r.left.is_empty());
    }
}
