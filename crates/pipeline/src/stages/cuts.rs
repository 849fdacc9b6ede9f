//! Stage "cuts": walls of other directions that cut a room's outline — a diagonal wall across
//! a corner, the joint where a wing meets the main block, the end of an angled corridor.
//!
//! # Algorithm
//! A room was seeded, refined and snapped in its own frame, so walls of other directions lie
//! inside its outline. The wall points inside the outline (more than `margin` from its edges,
//! which are the room's own walls) that reach the top of the walls (within `top_band` of the
//! room's ceiling: walls reach the ceiling, furniture does not) are the evidence. Candidate
//! directions: the storey's frames' directions other than the room's own, and the direction of
//! every group of such points that lies along a line (the principal axis of its spread),
//! measured precisely by the sharpness of its points' histogram across it; a group's direction
//! within `snap_angle` of a storey direction takes that direction.
//!
//! Along each candidate direction the points are histogrammed across it (1 cm bins); a peak
//! whose points cover at least `min_length` along it is a face. The room keeps the side with
//! its labelled points, and the face nearest them: the cut must leave at most `max_loss` of the
//! room's points on the far side, and take at least `min_area` off the outline. The outline is
//! cut by the face's line ([`LinePoly::clip`]), strongest cut first, up to `max_cuts` times.
//! An edge with no wall face behind it (where the floor's points ended, as in the sparse acute
//! corner of a room cut by a wall at an angle) is first pushed out by `extend`, so that the wall
//! that really bounds the room cuts it back; with no such cut the outline stays as it was.
//! All free edges are pushed at once first; when that brings none back (each cut's line then
//! runs past the room's other sides and fronts too little of its floor) they are pushed one at
//! a time, each on the outline the ones before left, and only most of the way to where its
//! neighbours meet. A pushed edge that the cuts closed the outline beyond is pulled back when
//! the lines closing it have no wall along most of them (outside the building, past an exterior
//! corner whose other wall runs in the room's own frame).

use super::face::{find_face, RoomPoints, Search};
use crate::config::Cuts as Params;
use crate::geometry::{quantile, Dir, Grid, LineEdge, LinePoly};
use crate::scene::ClassPoints;
use rayon::prelude::*;

/// The cut outlines; `rooms` are the rooms' labelled points (indexed) and `ceilings` their ceiling
/// heights, `frames` the storey's frames and `room_frame` each room's.
///
/// `boxes` holds, for a room refinement made notches in, its plain snapped box: cut too, and
/// taken instead when its cut outline fits the room's points better (a diagonal wall that
/// refinement had approximated by a staircase of notches).
#[allow(clippy::too_many_arguments)]
pub fn cut_rooms(
    outlines: &[LinePoly],
    boxes: &[Option<LinePoly>],
    rooms: &[RoomPoints],
    ceilings: &[f64],
    walls: &ClassPoints,
    frames: &[f64],
    room_frame: &[usize],
    p: &Params,
) -> (Vec<LinePoly>, usize) {
    // Rooms in parallel (each reads only its own outline, box and points), gathered in order.
    let rows: Vec<(LinePoly, usize)> = outlines
        .par_iter()
        .enumerate()
        .map(|(k, poly)| {
            if !p.enabled {
                return (poly.clone(), 0);
            }
            let own = frames[room_frame[k]];
            let storey: Vec<Dir> = frames
                .iter()
                .filter(|&&f| (f - own).abs() > 1e-9)
                .flat_map(|&f| [Dir::new(f), Dir::new(f + std::f64::consts::FRAC_PI_2)])
                .collect();
            let _span = tracing::debug_span!("room", k).entered();
            let room_pts = &rooms[k];
            let cut = |start: &LinePoly| -> (LinePoly, usize) {
                let mut poly = start.clone();
                let mut n = 0;
                for _ in 0..p.max_cuts {
                    match best_cut(
                        &poly,
                        &room_pts.pts,
                        room_pts,
                        ceilings[k],
                        walls,
                        &storey,
                        own,
                        p,
                    ) {
                        Some(next) => {
                            poly = next;
                            n += 1;
                        }
                        None => break,
                    }
                }
                (poly, n)
            };
            // Edges with no wall behind them may stop short of a wall of another direction
            // (the floor's sparse acute corner): pushed out, they are cut back by it.
            // An edge no cut brought back returns to where it was.
            let try_ext = |base: &LinePoly, which: &[usize]| -> Option<(LinePoly, usize)> {
                let ext = extend(base, which, p)?;
                match cut(&ext) {
                    (c, n) if n > 0 => pull_back(&c, base, &ext, walls)
                        .filter(LinePoly::is_simple)
                        .map(|back| (back, n)),
                    _ => None,
                }
            };
            // All free edges pushed at once first. When that brings none back (pushed past a
            // wall, every cut fronts the next rooms' floor too), each in turn on its own, on
            // the outline the ones before it left.
            let cut_extended = |start: &LinePoly| -> (LinePoly, usize) {
                let free = free_edges(start, room_pts, walls);
                if let Some(r) = try_ext(start, &free) {
                    return r;
                }
                let (mut current, mut n) = (start.clone(), 0);
                if free.len() > 1 {
                    for line in free.iter().map(|&i| start.lines[i]) {
                        let Some(i) = current.lines.iter().position(|l| *l == line) else {
                            continue;
                        };
                        if let Some((c, m)) = try_ext(&current, &[i]) {
                            (current, n) = (c, n + m);
                        }
                    }
                }
                if n > 0 {
                    // And the cuts the outline they left still needs.
                    let (c, m) = cut(&current);
                    (c, n + m)
                } else {
                    cut(start)
                }
            };
            let (mut best, mut n) = cut_extended(poly);
            if let Some(b) = boxes.get(k).and_then(|b| b.as_ref()) {
                let (cb, nb) = cut_extended(b);
                if nb > 0 && fit(&cb, &room_pts.pts) > fit(&best, &room_pts.pts) {
                    tracing::debug!("the cut box fits the room better than its notches");
                    (best, n) = (cb, nb);
                }
            }
            (best, n)
        })
        .collect();
    let count = rows.iter().map(|r| r.1).sum();
    (rows.into_iter().map(|r| r.0).collect(), count)
}

/// The edges of `poly` with no wall face behind them.
fn free_edges(poly: &LinePoly, room: &RoomPoints, walls: &ClassPoints) -> Vec<usize> {
    let search = Search::top_only(0.15, None);
    poly.edges()
        .iter()
        .enumerate()
        .filter(|(_, e)| find_face(e, room, walls, &search).is_none_or(|f| f.points == 0))
        .map(|(i, _)| i)
        .collect()
}

/// The outline with the edges `which` (free ones, `free_edges`) moved outward by `p.extend`
/// (or less, see below);
/// `None` when there are none or the outline would cross itself. (A cut must then bring them
/// back: the face nearest the room's points is the wall between it and whatever the edge
/// reached into.)
fn extend(poly: &LinePoly, which: &[usize], p: &Params) -> Option<LinePoly> {
    if p.extend <= 0.0 || which.is_empty() {
        return None;
    }
    let edges = poly.edges();
    let n = poly.lines.len();
    let mut ext = poly.clone();
    for &i in which {
        // Where its neighbours meet beyond the edge (a cut that came before has closed the
        // corner), it is pushed only most of the way there: further it would vanish.
        let (a, b) = (poly.lines[(i + n - 1) % n], poly.lines[(i + 1) % n]);
        let room = a.dir.meet(a.c, &b.dir, b.c).map(|(s, _)| {
            let q = a.dir.point(s, a.c);
            (edges[i].dir.across(q) - edges[i].c) * edges[i].outward
        });
        let push = match room {
            Some(r) if r > 0.0 => p.extend.min(0.9 * r),
            _ => p.extend,
        };
        ext.lines[i].c += edges[i].outward * push;
    }
    ext.is_simple().then_some(ext)
}

/// `cut` with every line that `extend` moved (from `start` to `ext`) clipped back to its place
/// in `start` where no cut brought it back: where it still bounds `cut`, or where the cuts
/// closed the outline beyond it along lines with no wall there (under half their length with
/// wall points on them: outside the building, past an exterior corner whose other wall runs in
/// the room's own direction and so is no cut). An acute corner the floor hardly reaches is
/// closed by the walls themselves.
fn pull_back(
    cut: &LinePoly,
    start: &LinePoly,
    ext: &LinePoly,
    walls: &ClassPoints,
) -> Option<LinePoly> {
    let start_edges = start.edges();
    let mut out = cut.clone();
    for ((s, e), se) in start.lines.iter().zip(&ext.lines).zip(&start_edges) {
        if s.c == e.c {
            continue;
        }
        // The room lies on the edge's low side when its outward normal is +dir.n.
        let low = se.outward > 0.0;
        let bounds = out
            .edges()
            .into_iter()
            .any(|x| x.dir == e.dir && (x.c - e.c).abs() < 1e-9);
        if !bounds {
            let Some(beyond) = out.clip(e.dir, s.c, !low) else {
                continue;
            };
            let (mut walled, mut all) = (0, 0);
            for x in beyond.edges() {
                if !(x.dir == s.dir && (x.c - s.c).abs() < 1e-9) {
                    // On the edge's line or just behind it (5 cm in front to 15 cm behind).
                    let (w, n) =
                        samples_with_points(&x, &walls.xy, &walls.grid, 0.05, (-0.05, 0.15));
                    (walled, all) = (walled + w, all + n);
                }
            }
            if 2 * walled >= all {
                continue;
            }
            tracing::debug!(
                "{walled} of {all} samples walled on {:.2} m² beyond a pushed edge: pulled back",
                beyond.area()
            );
        }
        out = out.clip(e.dir, s.c, low)?;
    }
    Some(out)
}

/// How well an outline fits a room's points: intersection over union of the outline and the
/// 0.2 m cells that hold points.
fn fit(poly: &LinePoly, room: &[[f64; 2]]) -> f64 {
    let cell = 0.2;
    let occupied: std::collections::BTreeSet<(i64, i64)> = room
        .iter()
        .map(|q| ((q[0] / cell).floor() as i64, (q[1] / cell).floor() as i64))
        .collect();
    let b = poly.bbox();
    let v = poly.vertices();
    let (mut inside, mut both) = (0usize, 0usize);
    let mut i = (b.x0 / cell).floor() as i64;
    while (i as f64) * cell <= b.x1 {
        let mut j = (b.y0 / cell).floor() as i64;
        while (j as f64) * cell <= b.y1 {
            let c = [(i as f64 + 0.5) * cell, (j as f64 + 0.5) * cell];
            if spacewise_model::geom::contains(&v, c) {
                inside += 1;
                both += occupied.contains(&(i, j)) as usize;
            }
            j += 1;
        }
        i += 1;
    }
    let union = inside + occupied.len() - both;
    both as f64 / union.max(1) as f64
}

/// Distance of `q` from the nearest edge line of a polygon (positive inside).
fn depth_inside(poly: &LinePoly, q: [f64; 2]) -> f64 {
    poly.edges()
        .iter()
        .map(|e| (e.c - e.dir.across(q)) * e.outward)
        .fold(f64::INFINITY, f64::min)
}

/// The points' histogram across `d`: counts per 1 cm strip.
fn strips(pts: &[[f64; 2]], d: &Dir) -> std::collections::BTreeMap<i64, usize> {
    let mut bins = std::collections::BTreeMap::new();
    for q in pts {
        *bins
            .entry((d.across(*q) / 0.01).floor() as i64)
            .or_default() += 1;
    }
    bins
}

/// The sharpness of points' histogram across `d` (sum of squared 1 cm bin counts).
fn sharpness(pts: &[[f64; 2]], d: &Dir) -> f64 {
    strips(pts, d).values().map(|&v| (v * v) as f64).sum()
}

/// The direction along which most of `pts` lie, measured: the sharpest histogram across the
/// direction, a degree at a time, then within a degree of the best, 0.025° at a time; `None`
/// when no 1 cm strip along it holds a tenth of the points (no straight face among them).
/// Unlike a principal axis, a wall's direction is found even when other walls' ends or a
/// door's reveals lie in the same group.
fn line_direction(pts: &[[f64; 2]]) -> Option<Dir> {
    if pts.len() < 10 {
        return None;
    }
    let best_of =
        |angles: &mut dyn Iterator<Item = f64>| {
            angles.map(|t| (sharpness(pts, &Dir::new(t)), t)).fold(
                (f64::NEG_INFINITY, 0.0),
                |a, b| if b.0 > a.0 { b } else { a },
            )
        };
    let (_, coarse) = best_of(&mut (0..180).map(|k| (k as f64).to_radians()));
    let (_, fine) = best_of(&mut (-40..=40).map(|k| coarse + (k as f64 * 0.025).to_radians()));
    let d = Dir::new(fine);
    let top = strips(pts, &d).values().copied().max().unwrap_or(0);
    (top as f64 >= 0.1 * pts.len() as f64).then_some(d)
}

/// The strongest cut of `poly`, if any.
#[allow(clippy::too_many_arguments)]
fn best_cut(
    poly: &LinePoly,
    room: &[[f64; 2]],
    room_pts: &RoomPoints,
    ceiling: f64,
    walls: &ClassPoints,
    storey: &[Dir],
    own: f64,
    p: &Params,
) -> Option<LinePoly> {
    let b = poly.bbox();
    let mut inner: Vec<[f64; 2]> = Vec::new();
    // In the grid's cell order (the same points in the same order as `for_each_in`).
    let packed = walls.packed();
    walls.grid.for_each_slot_in(&b, |k| {
        let q = packed.xy[k];
        if b.contains(q) && packed.z[k] >= ceiling - p.top_band && depth_inside(poly, q) > p.margin
        {
            inner.push(q);
        }
    });
    if inner.len() < p.min_points {
        return None;
    }
    // Candidate directions: the storey's, and the groups' own.
    let own_dirs = [Dir::new(own), Dir::new(own + std::f64::consts::FRAC_PI_2)];
    let mut dirs: Vec<Dir> = storey.to_vec();
    for group in groups(&inner, 0.3) {
        let pts: Vec<[f64; 2]> = group.iter().map(|&i| inner[i]).collect();
        if let Some(d) = line_direction(&pts) {
            let snapped = storey
                .iter()
                .chain(own_dirs.iter())
                .find(|s| s.angle_to(&d) <= p.snap_angle.to_radians())
                .copied()
                .unwrap_or(d);
            if !dirs.iter().any(|x| x.angle_to(&snapped) < 1e-6) {
                dirs.push(snapped);
            }
        }
    }
    dirs.retain(|d| {
        own_dirs
            .iter()
            .all(|o| o.angle_to(d) > p.snap_angle.to_radians())
    });
    let area = poly.area();
    let mut best: Option<(f64, LinePoly)> = None;
    for d in dirs {
        let Some((c, keep_low, support)) = face_across(&inner, room, &d, p) else {
            continue;
        };
        let Some(cut) = poly.clip(d, c, keep_low) else {
            continue;
        };
        let lost = area - cut.area();
        if lost < p.min_area || lost > 0.7 * area {
            continue;
        }
        // The room's floor runs up to the wall that bounds it: most of the new edge has the
        // room's points just in front of it (a wall reached by pushing an edge into the next
        // room has that room's floor in front).
        let fronted = fronted_share(&cut, &d, c, room_pts);
        if fronted < 0.5 {
            tracing::debug!(
                "cut at {:.1}° rejected: the room's floor fronts {:.0} % of it",
                d.theta.to_degrees(),
                fronted * 100.0
            );
            continue;
        }
        let score = support * fronted;
        if best.as_ref().is_none_or(|b| score > b.0) {
            tracing::debug!(
                "cut at {:.1}°: {lost:.2} m² off, support {support:.2} m, fronted {:.0} %",
                d.theta.to_degrees(),
                fronted * 100.0
            );
            best = Some((score, cut));
        }
    }
    best.map(|b| b.1)
}

/// The share of the cut edge (on the line `d.across = c` of `poly`) that has room points within
/// 0.6 m in front of it, sampled every 0.1 m.
fn fronted_share(poly: &LinePoly, d: &Dir, c: f64, room: &RoomPoints) -> f64 {
    let Some(e) = poly
        .edges()
        .into_iter()
        .find(|e| e.dir == *d && (e.c - c).abs() < 1e-9)
    else {
        return 0.0;
    };
    // A box 0.2 m along, 0.6 m deep into the room.
    let (hits, n) = samples_with_points(&e, &room.pts, &room.grid, 0.1, (-0.6, -1e-12));
    hits as f64 / n as f64
}

/// Samples every 0.1 m along an edge, and how many of them have points of `pts` within `half`
/// along and between `outward.0` and `outward.1` outward of it.
fn samples_with_points(
    e: &LineEdge,
    pts: &[[f64; 2]],
    grid: &Grid,
    half: f64,
    outward: (f64, f64),
) -> (usize, usize) {
    let n = ((e.a1 - e.a0) / 0.1).ceil().max(1.0) as usize;
    let mut hits = 0;
    for k in 0..n {
        let a = e.a0 + (k as f64 + 0.5) * (e.a1 - e.a0) / n as f64;
        let b = e.dir.band(
            a - half,
            a + half,
            e.c + e.outward * outward.0,
            e.c + e.outward * outward.1,
        );
        let mut hit = false;
        grid.for_each_in(&b, |i| {
            if !hit {
                let q = pts[i];
                let (s, t) = (e.dir.along(q), (e.dir.across(q) - e.c) * e.outward);
                hit = (s - a).abs() <= half && t >= outward.0 && t <= outward.1;
            }
        });
        hits += hit as usize;
    }
    (hits, n)
}

/// Groups of points within `gap` of each other (cells of `gap` metres, 8-connected).
fn groups(pts: &[[f64; 2]], gap: f64) -> Vec<Vec<usize>> {
    let mut cells: std::collections::BTreeMap<(i64, i64), Vec<usize>> =
        std::collections::BTreeMap::new();
    for (i, q) in pts.iter().enumerate() {
        cells
            .entry(((q[0] / gap).floor() as i64, (q[1] / gap).floor() as i64))
            .or_default()
            .push(i);
    }
    let keys: Vec<(i64, i64)> = cells.keys().copied().collect();
    let mut seen = std::collections::BTreeSet::new();
    let mut out = Vec::new();
    for k in keys {
        if !seen.insert(k) {
            continue;
        }
        let mut stack = vec![k];
        let mut group = Vec::new();
        while let Some(c) = stack.pop() {
            group.extend(cells[&c].iter().copied());
            for di in -1..=1 {
                for dj in -1..=1 {
                    let n = (c.0 + di, c.1 + dj);
                    if cells.contains_key(&n) && seen.insert(n) {
                        stack.push(n);
                    }
                }
            }
        }
        group.sort_unstable();
        out.push(group);
    }
    out
}

/// The face of a wall along `d` between the room's points and the rest: its offset, whether
/// the room keeps the low side, and the length along `d` its points cover.
fn face_across(
    inner: &[[f64; 2]],
    room: &[[f64; 2]],
    d: &Dir,
    p: &Params,
) -> Option<(f64, bool, f64)> {
    let across: Vec<f64> = inner.iter().map(|q| d.across(*q)).collect();
    let lo = across.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = across.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let bin = 0.01;
    let n = ((hi - lo) / bin) as usize + 1;
    let mut h = vec![0usize; n];
    for a in &across {
        h[(((a - lo) / bin) as usize).min(n - 1)] += 1;
    }
    let mut room_across: Vec<f64> = room.iter().map(|q| d.across(*q)).collect();
    let median = quantile(&mut room_across, 0.5)?;
    let mut best: Option<(f64, bool, f64)> = None;
    for k in 0..n {
        let s: usize = (k.saturating_sub(1)..=(k + 1).min(n - 1))
            .map(|j| h[j])
            .sum();
        if s < p.min_points / 2 || (k > 0 && h[k - 1] > h[k]) || (k + 1 < n && h[k + 1] > h[k]) {
            continue;
        }
        let centre = lo + (k as f64 + 0.5) * bin;
        // The face's points and their extent along d, in 0.25 m pieces.
        let near: Vec<usize> = (0..inner.len())
            .filter(|&i| (across[i] - centre).abs() <= 0.015)
            .collect();
        let mut pieces: Vec<i64> = near
            .iter()
            .map(|&i| (d.along(inner[i]) / 0.25).floor() as i64)
            .collect();
        pieces.sort_unstable();
        pieces.dedup();
        let support = pieces.len() as f64 * 0.25;
        if support < p.min_length {
            continue;
        }
        let c = near.iter().map(|&i| across[i]).sum::<f64>() / near.len() as f64;
        let keep_low = median < c;
        let beyond = room_across
            .iter()
            .filter(|&&a| if keep_low { a > c } else { a < c })
            .count();
        if beyond as f64 > p.max_loss * room.len() as f64 {
            continue;
        }
        // The face nearest the room: the first met going out from its points.
        let nearer = |b: &(f64, bool, f64)| (c - median).abs() < (b.0 - median).abs();
        if best.as_ref().is_none_or(|b| b.1 != keep_low || nearer(b)) {
            best = Some((c, keep_low, support));
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Rect, RectPoly};

    /// The box from the origin to (`x1`, `y1`) as a polygon of lines.
    fn boxed(x1: f64, y1: f64) -> LinePoly {
        let r = Rect {
            x0: 0.0,
            y0: 0.0,
            x1,
            y1,
        };
        LinePoly::from_rectpoly(&RectPoly::from_rect(&r), 0.0)
    }

    #[test]
    fn a_free_edge_is_pushed_short_of_where_its_neighbours_meet() {
        // A 4 x 4 m box whose top-right corner a 45° cut (x + y = 5) has taken: the top edge
        // runs from x = 0 to 1 only, and its neighbours (x = 0 and the cut) meet 1 m above it.
        let d = Dir::new(135f64.to_radians());
        let poly = boxed(4.0, 4.0)
            .clip(
                d,
                d.across([2.5, 2.5]),
                d.across([0.0, 0.0]) < d.across([2.5, 2.5]),
            )
            .unwrap();
        let edges = poly.edges();
        let top = (0..edges.len())
            .find(|&i| edges[i].dir.is_axis() && (edges[i].c.abs() - 4.0).abs() < 1e-9)
            .unwrap();
        let p = crate::Config::default().cuts;
        assert!(p.extend > 1.0);
        let ext = extend(&poly, &[top], &p).expect("pushed");
        assert!(ext.is_simple());
        let e = ext.edges()[top];
        assert!(
            ((e.c - edges[top].c) * e.outward - 0.9).abs() < 1e-9,
            "{e:?}"
        );
        // Pushed all the way it would have vanished, the outline crossing itself.
        let mut far = poly.clone();
        far.lines[top].c += edges[top].outward * p.extend;
        assert!(!far.is_simple());
    }

    #[test]
    fn a_diagonal_wall_cuts_a_rooms_corner() {
        // A 6 x 4 m room; a 45° wall 0.12 m thick cuts its top-right corner through (6, 2.2)
        // and (4.2, 4), faces 6 cm either side of that line.
        let poly = boxed(6.0, 4.0);
        let d = Dir::new(135f64.to_radians());
        let c0 = d.across([6.0, 2.2]);
        let mut xy = Vec::new();
        let mut z = Vec::new();
        for k in 0..300 {
            let t = k as f64 / 300.0;
            let on = [6.0 - 1.8 * t, 2.2 + 1.8 * t];
            for s in [-0.06, 0.06] {
                for h in [1.0, 2.0, 2.6] {
                    xy.push([on[0] + d.n[0] * s, on[1] + d.n[1] * s]);
                    z.push(h);
                }
            }
        }
        let walls = ClassPoints::new(xy, z);
        // The room's labelled floor points: all on the origin's side.
        let side = (d.across([0.0, 0.0]) - c0).signum();
        let mut room = Vec::new();
        for i in 0..60 {
            for j in 0..40 {
                let q = [i as f64 * 0.1 + 0.05, j as f64 * 0.1 + 0.05];
                if (d.across(q) - c0) * side > 0.1 {
                    room.push(q);
                }
            }
        }
        let p = crate::Config::default().cuts;
        let room = RoomPoints::new(room);
        let (cut, n) = cut_rooms(&[poly], &[None], &[room], &[2.7], &walls, &[0.0], &[0], &p);
        assert_eq!(n, 1);
        let cut = &cut[0];
        assert_eq!(cut.lines.len(), 5, "{cut:?}");
        // The new edge lies on the room-side face, 6 cm from the wall's line.
        let e = cut
            .edges()
            .into_iter()
            .find(|e| e.dir.angle_to(&d) < 0.01)
            .unwrap();
        let mid = e.dir.point((e.a0 + e.a1) / 2.0, e.c);
        assert!((d.across(mid) - (c0 + 0.06 * side)).abs() < 0.01, "{e:?}");
        assert!(
            (cut.area() - (24.0 - 1.8 * 1.8 / 2.0)).abs() < 0.3,
            "{}",
            cut.area()
        );
    }
}
