//! Stage "fill" (issues 28 and 30): a room takes in its own floor that its outline leaves out.
//! Boxes placed and cut from labelled points miss what is not a box: a corridor's arm round a
//! neighbour, the strip of a hall between two rooms. Where a room's own points (its floor and
//! ceiling, in the main frame) fill cells of `fill.cell` metres that no room's outline covers,
//! and those cells touch the room, the room grows over them: by the box of the points there
//! (so that its new edges lie where its floor ends, not on the raster), less what other rooms
//! hold, when that box is mostly the room's floor (`fill.max_spread`) and at least
//! `fill.min_width` across, seen at least `fill.min_density` times as densely as the room
//! inside its outline (labels leaked through a door are a thin fan; a window's recess, the bays between pilasters and a door's reveal
//! stay out: the room's edge is on the wall's main face). A cell claimed by several
//! rooms goes to the one with most points in it.

use super::overlaps::{polygon, ring};
use crate::config::Fill;
use geo::{Area, BooleanOps, MultiPolygon, Polygon};
use spacewise_geometry::LinePoly;

/// One room grown: `room` took in `area` m².
#[derive(Debug, Clone, PartialEq)]
pub struct Grown {
    pub room: usize,
    pub area: f64,
}

const NONE: u32 = u32::MAX;

fn rect(b: [f64; 4]) -> Polygon<f64> {
    ring(&[[b[0], b[1]], [b[2], b[1]], [b[2], b[3]], [b[0], b[3]]])
}

/// Grows `outlines` over their rooms' `points` that no outline covers (see the module).
pub fn fill(outlines: &mut [LinePoly], points: &[&[[f64; 2]]], p: &Fill) -> Vec<Grown> {
    let mut grown = Vec::new();
    let all = points.iter().flat_map(|q| q.iter());
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for q in all {
        for k in 0..2 {
            lo[k] = lo[k].min(q[k]);
            hi[k] = hi[k].max(q[k]);
        }
    }
    if !(lo[0].is_finite() && lo[1].is_finite()) || outlines.len() != points.len() {
        return grown;
    }
    let c = p.cell;
    let (nx, ny) = (
        ((hi[0] - lo[0]) / c).floor() as usize + 1,
        ((hi[1] - lo[1]) / c).floor() as usize + 1,
    );
    if nx.saturating_mul(ny) > 16_000_000 {
        return grown;
    }
    let index = |q: &[f64; 2]| -> usize {
        let i = (((q[0] - lo[0]) / c) as usize).min(nx - 1);
        let j = (((q[1] - lo[1]) / c) as usize).min(ny - 1);
        j * nx + i
    };
    let centre = |k: usize| -> [f64; 2] {
        [
            lo[0] + ((k % nx) as f64 + 0.5) * c,
            lo[1] + ((k / nx) as f64 + 0.5) * c,
        ]
    };
    // The room whose outline covers each cell's centre.
    let owners = |outlines: &[LinePoly]| -> Vec<u32> {
        let mut owner = vec![NONE; nx * ny];
        for (r, o) in outlines.iter().enumerate() {
            let v = o.vertices();
            let b = o.bbox();
            let (i0, j0) = (
                ((b.x0 - lo[0]) / c).floor().max(0.0) as usize,
                ((b.y0 - lo[1]) / c).floor().max(0.0) as usize,
            );
            let (i1, j1) = (
                (((b.x1 - lo[0]) / c).ceil().max(0.0) as usize).min(nx),
                (((b.y1 - lo[1]) / c).ceil().max(0.0) as usize).min(ny),
            );
            for j in j0..j1 {
                for i in i0..i1 {
                    let k = j * nx + i;
                    if owner[k] == NONE && spacewise_model::geom::contains(&v, centre(k)) {
                        owner[k] = r as u32;
                    }
                }
            }
        }
        owner
    };
    let owner = owners(outlines);
    let neighbours8 = |k: usize| {
        let (i, j) = ((k % nx) as i64, (k / nx) as i64);
        (-1..=1i64).flat_map(move |dj| {
            (-1..=1i64).filter_map(move |di| {
                let (a, b) = (i + di, j + dj);
                (a >= 0 && b >= 0 && (a as usize) < nx && (b as usize) < ny)
                    .then(|| b as usize * nx + a as usize)
            })
        })
    };
    let vertices: Vec<Vec<[f64; 2]>> = outlines.iter().map(LinePoly::vertices).collect();
    // Per uncovered cell, the room with most points in it (at least `min_cell_points`); a
    // point of a cell whose centre no outline covers may still lie inside the outline of a
    // neighbouring cell's room (the cells along an edge).
    let mut votes: Vec<(u32, u32)> = Vec::new();
    for (r, pts) in points.iter().enumerate() {
        for q in pts.iter() {
            let k = index(q);
            if owner[k] != NONE {
                continue;
            }
            let covered = neighbours8(k).any(|m| {
                owner[m] != NONE
                    && spacewise_model::geom::contains(&vertices[owner[m] as usize], *q)
            });
            if !covered {
                votes.push((k as u32, r as u32));
            }
        }
    }
    votes.sort_unstable();
    let mut claim = vec![NONE; nx * ny];
    let mut best = vec![0usize; nx * ny];
    let mut s = 0;
    while s < votes.len() {
        let mut e = s;
        while e < votes.len() && votes[e] == votes[s] {
            e += 1;
        }
        let (k, r) = (votes[s].0 as usize, votes[s].1);
        if e - s >= p.min_cell_points && e - s > best[k] {
            best[k] = e - s;
            claim[k] = r;
        }
        s = e;
    }
    let neighbours = |k: usize| spacewise_geometry::neighbours4(k, nx, ny);
    // Components of each room's claimed cells that touch its outline.
    let mut seen = vec![false; nx * ny];
    let mut components: Vec<(u32, Vec<usize>)> = Vec::new();
    for start in 0..nx * ny {
        if seen[start] || claim[start] == NONE {
            continue;
        }
        let r = claim[start];
        let (mut cells, mut stack, mut touches) = (Vec::new(), vec![start], false);
        seen[start] = true;
        while let Some(k) = stack.pop() {
            cells.push(k);
            for m in neighbours(k) {
                touches |= owner[m] == r;
                if !seen[m] && claim[m] == r {
                    seen[m] = true;
                    stack.push(m);
                }
            }
        }
        if touches && cells.len() as f64 * c * c >= p.min_area {
            components.push((r, cells));
        }
    }
    // Each room's density of points (per m²) inside its outline: a stretch outside is its
    // floor only when seen as densely (labels leaked through a door are a thin fan).
    let mut outside = vec![0usize; points.len()];
    for v in &votes {
        outside[v.1 as usize] += 1;
    }
    let density: Vec<f64> = (0..points.len())
        .map(|r| (points[r].len() - outside[r]) as f64 / outlines[r].area().max(1e-9))
        .collect();
    for (r, cells) in components {
        let r = r as usize;
        let inside: std::collections::BTreeSet<usize> = cells.iter().copied().collect();
        // The box of the room's points there, and how many they are.
        let mut b = [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ];
        let mut seen = 0usize;
        for q in points[r].iter().filter(|q| inside.contains(&index(q))) {
            b = [
                b[0].min(q[0]),
                b[1].min(q[1]),
                b[2].max(q[0]),
                b[3].max(q[1]),
            ];
            seen += 1;
        }
        let floor = cells.len() as f64 * c * c;
        let (w, h) = (b[2] - b[0], b[3] - b[1]);
        if w * h > p.max_spread * floor
            || w.min(h) < p.min_width
            || (seen as f64) < p.min_density * density[r] * w * h
        {
            continue;
        }
        let own = polygon(&outlines[r]);
        let own_m = MultiPolygon::new(vec![own.clone()]);
        // The side facing the room reaches it (the points begin a little short of its edge):
        // of the strips 1.5 cells deep beyond the four sides, the one most inside the room.
        let reach = b;
        let strip = |side: usize| {
            let mut e = reach;
            if side < 2 {
                e[side + 2] = reach[side];
                e[side] = reach[side] - 1.5 * c;
            } else {
                e[side - 2] = reach[side];
                e[side] = reach[side] + 1.5 * c;
            }
            e
        };
        let share = |e: [f64; 4]| {
            let a = (e[2] - e[0]) * (e[3] - e[1]);
            rect(e).intersection(&own).unsigned_area() / a.max(1e-12)
        };
        if let Some((side, s)) = (0..4)
            .map(|side| (side, share(strip(side))))
            .max_by(|a, b| a.1.total_cmp(&b.1))
        {
            if s > 0.0 {
                b[side] = strip(side)[side];
            }
        }
        let mut shape = MultiPolygon::new(vec![rect(b)]);
        for (m, o) in outlines.iter().enumerate() {
            if m != r {
                shape = shape.difference(&polygon(o));
            }
        }
        let before = own.unsigned_area();
        let union = own_m.union(&shape);
        let [one] = &union.0[..] else { continue };
        if !one.interiors().is_empty() {
            continue;
        }
        let added = one.unsigned_area() - before;
        if added < 0.5 * p.min_area {
            continue;
        }
        let from: Vec<&LinePoly> = outlines.iter().collect();
        let Some(new) = super::overlaps::from_ring(one.exterior(), &from) else {
            continue;
        };
        outlines[r] = new;
        grown.push(Grown {
            room: r,
            area: added,
        });
    }
    grown
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stages::overlaps::tests::rect as boxed;

    fn grid(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<[f64; 2]> {
        let mut v = Vec::new();
        let mut x = x0 + 0.025;
        while x < x1 {
            let mut y = y0 + 0.025;
            while y < y1 {
                v.push([x, y]);
                y += 0.05;
            }
            x += 0.05;
        }
        v
    }

    #[test]
    fn an_l_shaped_corridor_placed_as_its_long_arm_takes_in_its_short_arm() {
        // Corridor 0: floor along y 0..1.5 for x 0..8 and up x 6.5..8 to y 5; placed as the
        // long arm only. Room 1 beside the short arm: x 0..6.4, y 1.6..5.
        let mut corridor = grid(0.0, 0.0, 8.0, 1.5);
        corridor.extend(grid(6.5, 1.5, 8.0, 5.0));
        let room = grid(0.0, 1.6, 6.4, 5.0);
        let mut outlines = vec![boxed(0.0, 0.0, 8.0, 1.5), boxed(0.0, 1.6, 6.4, 5.0)];
        let g = fill(&mut outlines, &[&corridor, &room], &Fill::default());
        assert_eq!(g.len(), 1, "{g:?}");
        assert_eq!(g[0].room, 0);
        // To where its points end: 1.45 x 3.45 m (points every 5 cm, 2.5 cm in from the edges).
        assert!((g[0].area - 1.45 * 3.45).abs() < 0.05, "{g:?}");
        assert!((outlines[0].area() - (8.0 * 1.5 + g[0].area)).abs() < 1e-6);
        let top = outlines[0]
            .vertices()
            .iter()
            .map(|v| v[1])
            .fold(0.0, f64::max);
        assert!((top - 4.975).abs() < 1e-6, "{top}");
        assert!(
            (outlines[1].area() - 6.4 * 3.4).abs() < 1e-9,
            "the room is as it was"
        );
        // No overlap, and nothing more to take in.
        let a = polygon(&outlines[0]);
        assert!(a.intersection(&polygon(&outlines[1])).unsigned_area() < 1e-9);
        assert!(fill(&mut outlines, &[&corridor, &room], &Fill::default()).is_empty());
    }

    #[test]
    fn points_within_the_outlines_and_scattered_strays_change_nothing() {
        let a = grid(0.0, 0.0, 4.0, 3.0);
        let mut b = grid(4.1, 0.0, 8.0, 3.0);
        // A few points leaked beyond the room's edge.
        b.extend([[8.3, 1.0], [8.6, 2.0], [9.0, 0.5]]);
        let mut outlines = vec![boxed(0.0, 0.0, 4.0, 3.0), boxed(4.1, 0.0, 8.0, 3.0)];
        let before = outlines.clone();
        assert!(fill(&mut outlines, &[&a, &b], &Fill::default()).is_empty());
        assert_eq!(outlines, before);
    }
}
