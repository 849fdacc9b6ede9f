//! Rooms: the free space of the storey cut by its walls, seeded by the scan stations when they
//! are known.
//!
//! # Algorithm
//! Room segmentation of a free-space map, as surveyed by Bormann et al. ("Room Segmentation:
//! Survey, Implementation, and Analysis", ICRA 2016), with the walls found in the cloud as
//! obstacles:
//!
//! 1. **Free space**: the plan cells under a seen ceiling or on the floor, with gaps up to
//!    twice `free_closing` closed (a scan is sparse far from its station), minus the wall cells
//!    closed by
//!    `wall_closing` (so a sparsely seen lintel still closes its door: walls are projected over
//!    their whole height, lintels and sills included, so a door or window is closed in plan
//!    wherever its lintel was seen).
//! 2. **Pieces**: the free space is split at necks narrower than `door_width` (a door whose
//!    lintel was not seen, an opening): eroded by half that width (through the exact distance
//!    transform) it falls apart there, and every free cell goes to the eroded part it is
//!    geodesically nearest (the morphological segmentation of Bormann et al.). A region wider
//!    than a door everywhere, such as a corridor, stays whole.
//! 3. **Seeds.** With stations (scan positions, as Ochmann et al., "Automatic Reconstruction of
//!    Parametric Building Models from Indoor Point Clouds", Computers & Graphics 54, 2016, and
//!    Mura et al., "Automatic Room Detection and Reconstruction in Cluttered Indoor
//!    Environments with Complex Room Layouts", Computers & Graphics 44, 2014, use them), each
//!    station claims the piece it stands in; stations standing in one piece (their floors meet
//!    without a wall or a neck between them) make one room; a piece without a station joins
//!    the seeded piece it opens into (most touching boundary, then most boundary across a
//!    wall), and one closed off by walls stays a room of its own (with a warning). Without
//!    stations every piece is a room.
//! 4. **Clean-up.** Pieces narrower than `min_room_width` everywhere (the inside of a thick
//!    wall, a door's reveal) or with less than `min_ceiling_share` of their cells under the
//!    seen ceiling (the outside, seen through windows and doors) are no rooms; rooms smaller than `min_room_area` join the
//!    neighbour they share most boundary with, smallest first.
//! 5. **Adjacency.** Every room grows through the walls around it by half `adjacency_max_gap`;
//!    two rooms whose growths meet along at least `adjacency_min_contact` are adjacent.
//! 6. **Labels.** Floor and ceiling points take their cell's room, those just inside the wall
//!    band the nearest room's; those in a doorway (the free space the walls close over when
//!    gaps up to `doorway_width` are bridged) none, so that no room reaches into a wall.

use crate::grid::{close, components, distance2, grow, Raster, NONE};
use crate::Params;
use std::collections::BTreeMap;

/// The rooms over the plan raster.
#[derive(Debug, Clone)]
pub struct RoomMap {
    pub raster: Raster,
    /// Per cell, the room whose floor and ceiling points there take its label, or [`NONE`].
    pub label: Vec<u32>,
    /// Number of rooms; rooms are numbered 0.. in the order of their first station, then (rooms
    /// without one) of their first cell.
    pub rooms: usize,
    /// Floor area (m²) of each room's free space.
    pub areas: Vec<f64>,
    /// Adjacent rooms, `a < b`, sorted.
    pub pairs: Vec<(usize, usize)>,
    /// Per station given, the room it seeded.
    pub station_room: Vec<Option<usize>>,
    pub warnings: Vec<String>,
}

/// Counts, per pair of labels, the 4-neighbour cells where one meets the other after each has
/// grown `steps` cells into the unlabelled cells around it.
fn contacts(r: &Raster, label: &[u32], steps: u32) -> BTreeMap<(u32, u32), usize> {
    let mut grown = label.to_vec();
    let pass = vec![true; label.len()];
    grow(r, &mut grown, &pass, steps);
    let mut out = BTreeMap::new();
    for k in 0..grown.len() {
        let a = grown[k];
        if a == NONE {
            continue;
        }
        for m in [k + 1, k + r.nx] {
            let same_row = m != k + 1 || (k + 1) % r.nx != 0;
            if m < grown.len() && same_row {
                let b = grown[m];
                if b != NONE && b != a {
                    *out.entry((a.min(b), a.max(b))).or_insert(0) += 1;
                }
            }
        }
    }
    out
}

/// Pieces of free space being merged into rooms: a union-find over the pieces with the
/// boundary each pair shares, touching (free space meets free space) and near (across a wall).
struct Merger {
    parent: Vec<u32>,
    area: Vec<usize>,
    first: Vec<usize>,
    seeded: Vec<bool>,
    touch: BTreeMap<(u32, u32), usize>,
    near: BTreeMap<(u32, u32), usize>,
}

impl Merger {
    fn root(&self, mut g: u32) -> u32 {
        while g != NONE && self.parent[g as usize] != g {
            g = self.parent[g as usize];
        }
        g
    }

    /// `(neighbour, touching cells, near cells)` of piece `g`.
    fn neighbours(&self, g: u32) -> Vec<(u32, usize, usize)> {
        let mut out: BTreeMap<u32, (usize, usize)> = BTreeMap::new();
        for (map, slot) in [(&self.touch, 0), (&self.near, 1)] {
            for ((a, b), c) in map {
                if *a == g || *b == g {
                    let e = out.entry(if *a == g { *b } else { *a }).or_default();
                    if slot == 0 {
                        e.0 += c;
                    } else {
                        e.1 += c;
                    }
                }
            }
        }
        out.into_iter().map(|(o, (t, n))| (o, t, n)).collect()
    }

    /// Moves `g`'s contacts to `to` (or drops them when `to` is [`NONE`]).
    fn move_contacts(&mut self, g: u32, to: u32) {
        for map in [&mut self.touch, &mut self.near] {
            let moved: Vec<((u32, u32), usize)> = map
                .iter()
                .filter(|((a, b), _)| *a == g || *b == g)
                .map(|(k, v)| (*k, *v))
                .collect();
            for (k, v) in moved {
                map.remove(&k);
                let other = if k.0 == g { k.1 } else { k.0 };
                if to != NONE && other != to {
                    *map.entry((to.min(other), to.max(other))).or_insert(0) += v;
                }
            }
        }
    }

    fn merge(&mut self, g: u32, to: u32) {
        let (gi, ti) = (g as usize, to as usize);
        self.parent[gi] = to;
        self.area[ti] += self.area[gi];
        self.first[ti] = self.first[ti].min(self.first[gi]);
        self.seeded[ti] |= self.seeded[gi];
        self.move_contacts(g, to);
    }

    fn drop(&mut self, g: u32) {
        self.parent[g as usize] = NONE;
        self.area[g as usize] = usize::MAX;
        self.move_contacts(g, NONE);
    }
}

/// Finds the rooms. `wall` marks the wall cells of `r`, `covered` those under a seen ceiling
/// (see [`crate::walls::WallMap`]); `floor` are the plan positions of the floor points and
/// `stations` those of the scanners.
pub fn find(
    r: &Raster,
    wall: &[bool],
    covered: &[bool],
    floor: &[[f64; 2]],
    stations: Option<&[[f64; 2]]>,
    p: &Params,
) -> RoomMap {
    let cells = |m: f64| m / r.cell;
    let walls = close(r, wall, cells(p.wall_closing));
    // Under the ceiling, or on the floor next to it (where the ceiling was seen sparsely).
    let mut seen = covered.to_vec();
    for q in floor {
        if let Some(k) = r.index(q[0], q[1]) {
            seen[k] = true;
        }
    }
    let free: Vec<bool> = close(r, &seen, cells(p.free_closing))
        .into_iter()
        .zip(&walls)
        .map(|(f, w)| f && !w)
        .collect();
    let (regions, n_regions) = components(r, &free, false);
    let to_wall = distance2(r, &free.iter().map(|f| !f).collect::<Vec<_>>());

    // Pieces: the regions split at door-width necks.
    let half = cells(p.door_width / 2.0);
    let core: Vec<bool> = (0..r.len())
        .map(|k| free[k] && to_wall[k] > half * half)
        .collect();
    let (mut piece, mut n) = components(r, &core, false);
    grow(r, &mut piece, &free, u32::MAX);
    // Regions without a core (narrower than a door everywhere) stay pieces of their own.
    let mut own = vec![NONE; n_regions];
    for k in 0..r.len() {
        if free[k] && piece[k] == NONE {
            let g = regions[k] as usize;
            if own[g] == NONE {
                own[g] = n as u32;
                n += 1;
            }
            piece[k] = own[g];
        }
    }

    // What each piece is: area, widest point, ceiling seen, first cell.
    let mut area = vec![0usize; n];
    let mut widest = vec![0.0f64; n];
    let mut with_ceiling = vec![0usize; n];
    let mut first = vec![usize::MAX; n];
    for k in 0..r.len() {
        let g = piece[k];
        if g == NONE {
            continue;
        }
        let g = g as usize;
        area[g] += 1;
        widest[g] = widest[g].max(to_wall[k]);
        with_ceiling[g] += covered[k] as usize;
        first[g] = first[g].min(k);
    }
    let mut warnings = Vec::new();
    let min_half = cells(p.min_room_width / 2.0);
    let keep: Vec<bool> = (0..n)
        .map(|g| {
            widest[g] >= min_half * min_half
                && with_ceiling[g] as f64 >= p.min_ceiling_share * area[g] as f64
        })
        .collect();
    for l in piece.iter_mut() {
        if *l != NONE && !keep[*l as usize] {
            *l = NONE;
        }
    }

    // Stations claim their pieces.
    let snap = cells(p.station_snap).ceil() as i64;
    let station_piece: Vec<Option<u32>> = stations
        .unwrap_or(&[])
        .iter()
        .map(|s| {
            let (ci, cj) = (
                ((s[0] - r.x0) / r.cell).floor() as i64,
                ((s[1] - r.y0) / r.cell).floor() as i64,
            );
            let mut best: Option<(i64, usize)> = None;
            for dj in -snap..=snap {
                for di in -snap..=snap {
                    let (i, j) = (ci + di, cj + dj);
                    if i < 0 || j < 0 || i >= r.nx as i64 || j >= r.ny as i64 {
                        continue;
                    }
                    let k = j as usize * r.nx + i as usize;
                    let d = di * di + dj * dj;
                    if piece[k] != NONE && d <= snap * snap && best.is_none_or(|b| d < b.0) {
                        best = Some((d, k));
                    }
                }
            }
            best.map(|(_, k)| piece[k])
        })
        .collect();
    for (s, g) in station_piece.iter().enumerate() {
        if g.is_none() {
            let q = stations.unwrap()[s];
            warnings.push(format!(
                "station {} at ({:.2}, {:.2}) stands in no room (farther than segment.station_snap = {} m from free space); it seeds nothing",
                s + 1,
                q[0],
                q[1],
                p.station_snap
            ));
        }
    }

    let steps = cells(p.adjacency_max_gap / 2.0).ceil() as u32;
    let mut m = Merger {
        parent: (0..n as u32).collect(),
        area,
        first,
        seeded: vec![false; n],
        touch: contacts(r, &piece, 0),
        near: contacts(r, &piece, steps),
    };
    for g in station_piece.iter().flatten() {
        m.seeded[*g as usize] = true;
    }
    let alive = |m: &Merger, g: usize| keep[g] && m.parent[g] == g as u32;
    // With stations, pieces without one join the seeded piece they open into (most touching
    // boundary, then most boundary across a wall): a station seeds a room, and what its
    // floor reaches through a neck is part of it. A piece closed off by walls stays a room of
    // its own.
    if stations.is_some() {
        loop {
            let best = (0..n)
                .filter(|&g| alive(&m, g) && !m.seeded[g])
                .flat_map(|g| {
                    m.neighbours(g as u32)
                        .into_iter()
                        .filter(|x| m.seeded[x.0 as usize] && x.1 > 0)
                        .map(move |x| ((x.1, x.2, std::cmp::Reverse(g)), g, x.0))
                })
                .max_by_key(|x| x.0);
            let Some((_, g, o)) = best else { break };
            m.merge(g as u32, o);
        }
    }
    // Small pieces join their neighbour of most boundary, smallest first.
    let min_cells = (p.min_room_area / (r.cell * r.cell)).ceil() as usize;
    loop {
        let small = (0..n)
            .filter(|&g| alive(&m, g) && m.area[g] < min_cells)
            .min_by_key(|&g| (m.area[g], g));
        let Some(g) = small else { break };
        let best = m
            .neighbours(g as u32)
            .into_iter()
            .max_by_key(|x| (x.2, std::cmp::Reverse(x.0)));
        match best {
            Some((o, _, _)) => m.merge(g as u32, o),
            None => m.drop(g as u32),
        }
    }
    let root = |g: u32| m.root(g);
    let (area, first) = (&m.area, &m.first);
    let alive = |g: usize| alive(&m, g) && m.area[g] != usize::MAX;

    // Number the rooms: by first station, then by first cell.
    let mut order: Vec<(usize, usize, u32)> = Vec::new();
    let mut first_station = vec![usize::MAX; n];
    for (s, g) in station_piece.iter().enumerate() {
        if let Some(g) = g {
            let g = root(*g);
            if g != NONE {
                first_station[g as usize] = first_station[g as usize].min(s);
            }
        }
    }
    for g in 0..n {
        if alive(g) {
            order.push((first_station[g], first[g], g as u32));
        }
    }
    order.sort_unstable();
    let mut room_of = vec![NONE; n];
    for (k, &(_, _, g)) in order.iter().enumerate() {
        room_of[g as usize] = k as u32;
    }
    for &(st, f, g) in &order {
        if stations.is_some() && st == usize::MAX {
            let c = r.centre(f);
            warnings.push(format!(
                "a region of {:.1} m² near ({:.2}, {:.2}) holds no station; it is kept as a room of its own",
                area[g as usize] as f64 * r.cell * r.cell,
                c[0],
                c[1]
            ));
        }
    }
    let mut label: Vec<u32> = piece
        .iter()
        .map(|&g| {
            let g = root(g);
            if g == NONE {
                NONE
            } else {
                room_of[g as usize]
            }
        })
        .collect();
    let rooms = order.len();
    let mut areas = vec![0.0; rooms];
    for &l in &label {
        if l != NONE {
            areas[l as usize] += r.cell * r.cell;
        }
    }
    let min_contact = (p.adjacency_min_contact / r.cell).ceil() as usize;
    let pairs: Vec<(usize, usize)> = contacts(r, &label, steps)
        .into_iter()
        .filter(|(_, c)| *c >= min_contact.max(1))
        .map(|((a, b), _)| (a as usize, b as usize))
        .collect();
    // Floor and ceiling points just inside the wall band take the nearest room's label.
    let all = vec![true; r.len()];
    grow(r, &mut label, &all, cells(p.wall_closing).ceil() as u32 + 1);
    // The floor of a doorway (where the walls close when gaps up to `doorway_width` are
    // bridged) is no room's: given to the room on either side it would widen it into the wall.
    let bridged = close(r, &walls, cells(p.doorway_width / 2.0));
    for k in 0..r.len() {
        if bridged[k] && !walls[k] {
            label[k] = NONE;
        }
    }
    let station_room = station_piece
        .iter()
        .map(|g| {
            g.map(root)
                .filter(|&g| g != NONE)
                .map(|g| room_of[g as usize] as usize)
        })
        .collect();
    RoomMap {
        raster: *r,
        label,
        rooms,
        areas,
        pairs,
        station_room,
        warnings,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two 4 x 3 m rooms side by side, a wall at x = 4 with a door (lintel closed in plan) or
    /// an open passage 0.9 m wide, ceiling points every 5 cm.
    fn two_rooms(passage: bool) -> (Raster, Vec<bool>, Vec<bool>) {
        let p = Params::default();
        let r = Raster::new([-0.5, -0.5], [8.5, 3.5], p.wall_cell);
        let mut wall = vec![false; r.len()];
        let mut ceiling = Vec::new();
        for (k, w) in wall.iter_mut().enumerate() {
            let c = r.centre(k);
            let inside = (0.0..8.0).contains(&c[0]) && (0.0..3.0).contains(&c[1]);
            let on_wall = (3.95..4.05).contains(&c[0])
                || !(0.05..7.95).contains(&c[0])
                || !(0.05..2.95).contains(&c[1]);
            let in_passage = passage && (1.0..1.9).contains(&c[1]) && (3.9..4.1).contains(&c[0]);
            *w = inside && on_wall && !in_passage;
            ceiling.push(inside);
        }
        (r, wall, ceiling)
    }

    #[test]
    fn a_wall_with_a_door_makes_two_adjacent_rooms_with_or_without_stations() {
        let p = Params::default();
        let (r, wall, ceiling) = two_rooms(false);
        let m = find(&r, &wall, &ceiling, &[], None, &p);
        assert_eq!(m.rooms, 2);
        assert_eq!(m.pairs, vec![(0, 1)]);
        assert!((m.areas[0] - 3.9 * 2.9).abs() < 0.3, "{:?}", m.areas);
        let st = [[6.0, 1.5], [1.0, 1.0], [2.0, 2.0]];
        let m = find(&r, &wall, &ceiling, &[], Some(&st), &p);
        assert_eq!(m.rooms, 2);
        assert_eq!(m.station_room, vec![Some(0), Some(1), Some(1)]);
        assert_eq!(
            m.label[r.index(7.0, 1.0).unwrap()],
            0,
            "numbered by station"
        );
    }

    #[test]
    fn an_open_passage_splits_rooms_with_or_without_stations() {
        let p = Params::default();
        let (r, wall, ceiling) = two_rooms(true);
        assert_eq!(find(&r, &wall, &ceiling, &[], None, &p).rooms, 2);
        let st = [[1.0, 1.0], [6.0, 1.5], [7.0, 2.5]];
        let m = find(&r, &wall, &ceiling, &[], Some(&st), &p);
        assert_eq!(m.rooms, 2);
        assert_eq!(
            m.station_room,
            vec![Some(0), Some(1), Some(1)],
            "stations whose floors meet without a wall or neck share a room"
        );
        // A room without a station joins the seeded room it opens into.
        let m = find(&r, &wall, &ceiling, &[], Some(&st[1..]), &p);
        assert_eq!(m.rooms, 1);
    }

    #[test]
    fn a_station_outside_seeds_nothing() {
        let p = Params::default();
        let (r, wall, ceiling) = two_rooms(false);
        let m = find(
            &r,
            &wall,
            &ceiling,
            &[],
            Some(&[[30.0, 30.0], [1.0, 1.0]]),
            &p,
        );
        assert_eq!(m.station_room[0], None);
        assert!(m.warnings.iter().any(|w| w.contains("station 1")));
        assert_eq!(m.rooms, 2, "the unseeded room is kept, with a warning");
        assert!(m.warnings.iter().any(|w| w.contains("holds no station")));
    }
}
