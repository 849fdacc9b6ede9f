//! Floor plans: offices along a corridor or recursively split plans, with L-shaped rooms, a
//! corridor that turns, false ceilings, doors and windows.
//!
//! Walls are centred on the partition lines of a guillotine partition of the building's outline,
//! so every wall is straight, runs axis to axis, and has one thickness. A room is one leaf of the
//! partition or two merged leaves (the wall between them removed): an L-shape when they do not
//! line up, a T-shape when one's side lies strictly inside the other's.

use crate::rng::Rng;
use crate::{LayoutKind, SynthOptions};
use spacewise_geometry::{largest_component, outline_cells, Rect, RectPoly};

/// A wall on a partition line.
#[derive(Debug, Clone, PartialEq)]
pub struct LWall {
    pub horizontal: bool,
    pub c: f64,
    pub a0: f64,
    pub a1: f64,
    pub t: f64,
    pub exterior: bool,
}

/// A door or window cut through a wall.
#[derive(Debug, Clone, PartialEq)]
pub struct LOpening {
    pub wall: usize,
    /// Centre along the wall's axis coordinate (x for horizontal walls).
    pub centre: f64,
    pub width: f64,
    pub z0: f64,
    pub z1: f64,
    pub door: bool,
}

/// A room: one or two leaves of the partition.
#[derive(Debug, Clone, PartialEq)]
pub struct LRoom {
    pub leaves: Vec<usize>,
    pub height: f64,
    pub corridor: bool,
}

/// A storey's plan in its own axis-aligned frame (floor at z = 0).
#[derive(Debug, Clone)]
pub struct Layout {
    pub outline: Rect,
    pub leaves: Vec<Rect>,
    pub rooms: Vec<LRoom>,
    pub walls: Vec<LWall>,
    pub openings: Vec<LOpening>,
}

fn split_bsp(
    r: Rect,
    rng: &mut Rng,
    max_area: f64,
    min_side: f64,
    leaves: &mut Vec<Rect>,
    walls: &mut Vec<LWall>,
) {
    let can_x = r.w() >= 2.0 * min_side;
    let can_y = r.h() >= 2.0 * min_side;
    if (!can_x && !can_y) || (r.area() <= max_area && rng.chance(0.7)) || r.area() <= max_area * 0.6
    {
        leaves.push(r);
        return;
    }
    let vertical = if can_x && can_y {
        r.w() > r.h() || (r.w() > 0.8 * r.h() && rng.chance(0.4))
    } else {
        can_x
    };
    let t = rng.range(0.08, 0.30);
    if vertical {
        let lo = (r.x0 + min_side).max(r.x0 + 0.3 * r.w());
        let hi = (r.x1 - min_side).min(r.x0 + 0.7 * r.w());
        let x = rng.range(lo.min(hi), hi.max(lo));
        walls.push(LWall {
            horizontal: false,
            c: x,
            a0: r.y0,
            a1: r.y1,
            t,
            exterior: false,
        });
        split_bsp(Rect { x1: x, ..r }, rng, max_area, min_side, leaves, walls);
        split_bsp(Rect { x0: x, ..r }, rng, max_area, min_side, leaves, walls);
    } else {
        let lo = (r.y0 + min_side).max(r.y0 + 0.3 * r.h());
        let hi = (r.y1 - min_side).min(r.y0 + 0.7 * r.h());
        let y = rng.range(lo.min(hi), hi.max(lo));
        walls.push(LWall {
            horizontal: true,
            c: y,
            a0: r.x0,
            a1: r.x1,
            t,
            exterior: false,
        });
        split_bsp(Rect { y1: y, ..r }, rng, max_area, min_side, leaves, walls);
        split_bsp(Rect { y0: y, ..r }, rng, max_area, min_side, leaves, walls);
    }
}

fn strip_offices(
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
    rng: &mut Rng,
    leaves: &mut Vec<Rect>,
    walls: &mut Vec<LWall>,
) {
    let mut x = x0;
    loop {
        let w = rng.range(2.8, 5.0);
        if x1 - (x + w) < 2.5 {
            leaves.push(Rect { x0: x, y0, x1, y1 });
            break;
        }
        leaves.push(Rect {
            x0: x,
            y0,
            x1: x + w,
            y1,
        });
        walls.push(LWall {
            horizontal: false,
            c: x + w,
            a0: y0,
            a1: y1,
            t: rng.range(0.08, 0.2),
            exterior: false,
        });
        x += w;
    }
}

/// The shared stretch of two leaves' boundary: (horizontal, c, s0, s1).
pub fn shared(a: &Rect, b: &Rect) -> Option<(bool, f64, f64, f64)> {
    let e = 1e-9;
    let ox = (a.x0.max(b.x0), a.x1.min(b.x1));
    let oy = (a.y0.max(b.y0), a.y1.min(b.y1));
    if ((a.y1 - b.y0).abs() < e || (b.y1 - a.y0).abs() < e) && ox.1 - ox.0 > e {
        let c = if (a.y1 - b.y0).abs() < e { a.y1 } else { a.y0 };
        return Some((true, c, ox.0, ox.1));
    }
    if ((a.x1 - b.x0).abs() < e || (b.x1 - a.x0).abs() < e) && oy.1 - oy.0 > e {
        let c = if (a.x1 - b.x0).abs() < e { a.x1 } else { a.x0 };
        return Some((false, c, oy.0, oy.1));
    }
    None
}

/// Removes the stretch `[s0, s1]` of the wall on line `c` (merging two leaves).
fn remove_wall_part(walls: &mut Vec<LWall>, horizontal: bool, c: f64, s0: f64, s1: f64) {
    let mut out = Vec::new();
    for w in walls.drain(..) {
        if w.horizontal == horizontal && (w.c - c).abs() < 1e-9 && w.a0 < s1 && w.a1 > s0 {
            if s0 - w.a0 > 1e-6 {
                out.push(LWall {
                    a1: s0,
                    ..w.clone()
                });
            }
            if w.a1 - s1 > 1e-6 {
                out.push(LWall {
                    a0: s1,
                    ..w.clone()
                });
            }
        } else {
            out.push(w);
        }
    }
    *walls = out;
}

impl Layout {
    /// A random plan.
    pub fn generate(opts: &SynthOptions, rng: &mut Rng) -> Layout {
        let s = opts.size;
        let kind = match opts.layout {
            LayoutKind::Auto => {
                if rng.chance(0.5) {
                    LayoutKind::Offices
                } else {
                    LayoutKind::Split
                }
            }
            k => k,
        };
        let mut leaves = Vec::new();
        let mut walls = Vec::new();
        let mut merges: Vec<(usize, usize)> = Vec::new();
        let mut corridor = None;
        let (w, d);
        match kind {
            LayoutKind::Offices | LayoutKind::Auto | LayoutKind::Angled => {
                w = rng.range(16.0, 26.0) * s;
                d = rng.range(10.0, 14.0) * s.sqrt();
                let cw = rng.range(1.6, 2.4);
                let yc = d * rng.range(0.42, 0.58);
                let (y1, y2) = (yc - cw / 2.0, yc + cw / 2.0);
                walls.push(LWall {
                    horizontal: true,
                    c: y1,
                    a0: 0.0,
                    a1: w,
                    t: rng.range(0.12, 0.25),
                    exterior: false,
                });
                walls.push(LWall {
                    horizontal: true,
                    c: y2,
                    a0: 0.0,
                    a1: w,
                    t: rng.range(0.12, 0.25),
                    exterior: false,
                });
                strip_offices(0.0, w, 0.0, y1, rng, &mut leaves, &mut walls);
                let first_bottom = 0;
                corridor = Some(leaves.len());
                leaves.push(Rect {
                    x0: 0.0,
                    y0: y1,
                    x1: w,
                    y1: y2,
                });
                strip_offices(0.0, w, y2, d, rng, &mut leaves, &mut walls);
                if opts.l_shapes && rng.chance(0.6) {
                    // The corridor turns into the first office of the lower row.
                    merges.push((corridor.unwrap(), first_bottom));
                }
            }
            LayoutKind::Split => {
                w = rng.range(14.0, 24.0) * s;
                d = rng.range(9.0, 16.0) * s.sqrt();
                let rooms = opts.rooms.max(2) as f64;
                split_bsp(
                    Rect {
                        x0: 0.0,
                        y0: 0.0,
                        x1: w,
                        y1: d,
                    },
                    rng,
                    w * d / rooms * 1.25,
                    2.4,
                    &mut leaves,
                    &mut walls,
                );
                if opts.l_shapes {
                    let mut used = vec![false; leaves.len()];
                    for a in 0..leaves.len() {
                        for b in (a + 1)..leaves.len() {
                            if used[a] || used[b] || merges.len() >= 3 {
                                continue;
                            }
                            if let Some((h, _, s0, s1)) = shared(&leaves[a], &leaves[b]) {
                                let (pa, pb) = (&leaves[a], &leaves[b]);
                                let (ra, rb) = if h {
                                    ((pa.x0, pa.x1), (pb.x0, pb.x1))
                                } else {
                                    ((pa.y0, pa.y1), (pb.y0, pb.y1))
                                };
                                // Notches of at least 1.6 m (the reconstruction's `refine.min_notch`
                                // takes smaller ones for furniture's shadow).
                                let misaligned =
                                    (ra.0 - rb.0).abs() > 1.6 || (ra.1 - rb.1).abs() > 1.6;
                                let aligned_one_end =
                                    (ra.0 - rb.0).abs() < 1e-9 || (ra.1 - rb.1).abs() < 1e-9;
                                // One side strictly inside the other, 1.6 m short at both ends.
                                let t_shape = (rb.0 - ra.0 > 1.6 && ra.1 - rb.1 > 1.6)
                                    || (ra.0 - rb.0 > 1.6 && rb.1 - ra.1 > 1.6);
                                if misaligned
                                    && (aligned_one_end || t_shape)
                                    && s1 - s0 > 1.5
                                    && rng.chance(0.5)
                                {
                                    merges.push((a, b));
                                    used[a] = true;
                                    used[b] = true;
                                }
                            }
                        }
                    }
                }
            }
        }
        let outline = Rect {
            x0: 0.0,
            y0: 0.0,
            x1: w,
            y1: d,
        };
        let te = rng.range(0.25, 0.5);
        for (h, c, a0, a1) in [
            (true, 0.0, 0.0, w),
            (true, d, 0.0, w),
            (false, 0.0, 0.0, d),
            (false, w, 0.0, d),
        ] {
            walls.push(LWall {
                horizontal: h,
                c,
                a0,
                a1,
                t: te,
                exterior: true,
            });
        }
        for &(a, b) in &merges {
            let (h, c, s0, s1) = shared(&leaves[a], &leaves[b]).unwrap();
            remove_wall_part(&mut walls, h, c, s0, s1);
        }
        // Rooms.
        let storey = rng.range(2.6, 3.2);
        let mut in_room = vec![usize::MAX; leaves.len()];
        let mut rooms = Vec::new();
        for k in 0..leaves.len() {
            if in_room[k] != usize::MAX {
                continue;
            }
            let mut l = vec![k];
            for &(a, b) in &merges {
                if a == k {
                    l.push(b);
                } else if b == k {
                    l.push(a);
                }
            }
            for &m in &l {
                in_room[m] = rooms.len();
            }
            let is_corridor = corridor.is_some_and(|c| l.contains(&c));
            let height = if !is_corridor && rng.chance(opts.false_ceilings) {
                storey - rng.range(0.2, 0.45)
            } else {
                storey
            };
            rooms.push(LRoom {
                leaves: l,
                height,
                corridor: is_corridor,
            });
        }
        let mut layout = Layout {
            outline,
            leaves,
            rooms,
            walls,
            openings: Vec::new(),
        };
        layout.add_openings(rng);
        layout
    }

    /// Which room a leaf belongs to.
    pub fn room_of_leaf(&self, leaf: usize) -> usize {
        self.rooms
            .iter()
            .position(|r| r.leaves.contains(&leaf))
            .unwrap()
    }

    /// Room containing the plan point, if any.
    pub fn room_at(&self, p: [f64; 2]) -> Option<usize> {
        self.leaves
            .iter()
            .position(|l| l.contains(p))
            .map(|k| self.room_of_leaf(k))
    }

    /// Rooms bounded by wall `w`, sorted.
    pub fn rooms_of_wall(&self, w: &LWall) -> Vec<usize> {
        let mut out = Vec::new();
        for (k, l) in self.leaves.iter().enumerate() {
            let (lo, hi, a0, a1) = if w.horizontal {
                (l.y0, l.y1, l.x0, l.x1)
            } else {
                (l.x0, l.x1, l.y0, l.y1)
            };
            let touches = (lo - w.c).abs() < 1e-9 || (hi - w.c).abs() < 1e-9;
            if touches && a0.max(w.a0) + 0.1 < a1.min(w.a1) {
                out.push(self.room_of_leaf(k));
            }
        }
        out.sort_unstable();
        out.dedup();
        out
    }

    /// Height of a wall: the highest ceiling of its rooms.
    pub fn wall_height(&self, w: &LWall) -> f64 {
        self.rooms_of_wall(w)
            .iter()
            .map(|&r| self.rooms[r].height)
            .fold(0.0, f64::max)
    }

    /// How far a wall's box reaches past each axis end: half the thickness of the thickest wall
    /// whose axis passes through that end, so that corners and junctions are closed.
    pub fn end_extension(&self, w: &LWall) -> (f64, f64) {
        let ext = |a: f64| {
            self.walls
                .iter()
                .filter(|v| {
                    v.horizontal != w.horizontal
                        && (v.c - a).abs() < 1e-9
                        && v.a0 - 1e-9 <= w.c
                        && w.c <= v.a1 + 1e-9
                })
                .map(|v| v.t / 2.0)
                .fold(0.0, f64::max)
        };
        (ext(w.a0), ext(w.a1))
    }

    /// A wall's footprint box (with its end extensions).
    /// The building's footprint, counter-clockwise from its lowest corner: the outline out to
    /// the exterior walls' outer faces (the bounds of their boxes, which reach over the
    /// corners).
    pub fn footprint(&self) -> Vec<[f64; 2]> {
        let r = self
            .walls
            .iter()
            .filter(|w| w.exterior)
            .map(|w| self.wall_box(w))
            .reduce(|a, b| Rect {
                x0: a.x0.min(b.x0),
                y0: a.y0.min(b.y0),
                x1: a.x1.max(b.x1),
                y1: a.y1.max(b.y1),
            })
            .unwrap_or(self.outline);
        vec![[r.x0, r.y0], [r.x1, r.y0], [r.x1, r.y1], [r.x0, r.y1]]
    }

    pub fn wall_box(&self, w: &LWall) -> Rect {
        let (e0, e1) = self.end_extension(w);
        if w.horizontal {
            Rect {
                x0: w.a0 - e0,
                x1: w.a1 + e1,
                y0: w.c - w.t / 2.0,
                y1: w.c + w.t / 2.0,
            }
        } else {
            Rect {
                x0: w.c - w.t / 2.0,
                x1: w.c + w.t / 2.0,
                y0: w.a0 - e0,
                y1: w.a1 + e1,
            }
        }
    }

    /// A room's free floor area (leaves minus wall boxes), as a counter-clockwise polygon.
    pub fn room_polygon(&self, r: usize) -> Vec<[f64; 2]> {
        let boxes: Vec<Rect> = self.walls.iter().map(|w| self.wall_box(w)).collect();
        let leaves: Vec<Rect> = self.rooms[r]
            .leaves
            .iter()
            .map(|&k| self.leaves[k])
            .collect();
        let mut xs: Vec<f64> = Vec::new();
        let mut ys: Vec<f64> = Vec::new();
        for b in boxes.iter().chain(leaves.iter()) {
            xs.extend([b.x0, b.x1]);
            ys.extend([b.y0, b.y1]);
        }
        let dedup = |v: &mut Vec<f64>| {
            v.sort_by(|a, b| a.total_cmp(b));
            v.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
        };
        dedup(&mut xs);
        dedup(&mut ys);
        let (nx, ny) = (xs.len() - 1, ys.len() - 1);
        let mut keep = vec![false; nx * ny];
        for j in 0..ny {
            for i in 0..nx {
                let c = [(xs[i] + xs[i + 1]) / 2.0, (ys[j] + ys[j + 1]) / 2.0];
                keep[j * nx + i] =
                    leaves.iter().any(|l| l.contains(c)) && !boxes.iter().any(|b| b.contains(c));
            }
        }
        let keep = largest_component(&keep, nx, ny).unwrap_or(keep);
        let mut p: RectPoly =
            outline_cells(&keep, nx, ny, &xs, &ys).expect("a room has an outline");
        p.simplify();
        p.vertices()
    }

    fn add_openings(&mut self, rng: &mut Rng) {
        let n = self.rooms.len();
        // Candidate doors: stretches two rooms share on a wall.
        let mut cands: Vec<(usize, usize, usize, f64, f64)> = Vec::new();
        for (wi, w) in self.walls.iter().enumerate() {
            if w.exterior {
                continue;
            }
            for a in 0..self.leaves.len() {
                for b in (a + 1)..self.leaves.len() {
                    if let Some((h, c, s0, s1)) = shared(&self.leaves[a], &self.leaves[b]) {
                        let (s0, s1) = (s0.max(w.a0), s1.min(w.a1));
                        let (ra, rb) = (self.room_of_leaf(a), self.room_of_leaf(b));
                        if h == w.horizontal && (c - w.c).abs() < 1e-9 && s1 - s0 >= 1.6 && ra != rb
                        {
                            cands.push((ra.min(rb), ra.max(rb), wi, s0, s1));
                        }
                    }
                }
            }
        }
        // A spanning tree of doors (corridor first), plus a few more.
        let mut connected = vec![false; n];
        let start = self.rooms.iter().position(|r| r.corridor).unwrap_or(0);
        connected[start] = true;
        let mut chosen: Vec<usize> = Vec::new();
        loop {
            let next = cands
                .iter()
                .enumerate()
                .filter(|(k, c)| !chosen.contains(k) && connected[c.0] != connected[c.1])
                .map(|(k, _)| k)
                .next();
            match next {
                Some(k) => {
                    let c = cands[k];
                    connected[c.0] = true;
                    connected[c.1] = true;
                    chosen.push(k);
                }
                None => break,
            }
        }
        for k in 0..cands.len() {
            if !chosen.contains(&k)
                && rng.chance(0.25)
                && !chosen
                    .iter()
                    .any(|&q| (cands[q].0, cands[q].1) == (cands[k].0, cands[k].1))
            {
                chosen.push(k);
            }
        }
        chosen.sort_unstable();
        for k in chosen {
            let (_, _, wi, s0, s1) = cands[k];
            let width = 0.9;
            let centre = rng.range(s0 + 0.35 + width / 2.0, s1 - 0.35 - width / 2.0);
            self.push_opening(LOpening {
                wall: wi,
                centre,
                width,
                z0: 0.0,
                z1: 2.1,
                door: true,
            });
        }
        // The entrance, then windows in the exterior walls.
        let has_corridor = self.rooms.iter().any(|r| r.corridor);
        let mut entrance_done = false;
        for wi in 0..self.walls.len() {
            let w = self.walls[wi].clone();
            if !w.exterior {
                continue;
            }
            let h = self.wall_height(&w);
            for (k, l) in self.leaves.clone().iter().enumerate() {
                let (lo, hi, a0, a1) = if w.horizontal {
                    (l.y0, l.y1, l.x0, l.x1)
                } else {
                    (l.x0, l.x1, l.y0, l.y1)
                };
                if !((lo - w.c).abs() < 1e-9 || (hi - w.c).abs() < 1e-9) {
                    continue;
                }
                let room = self.room_of_leaf(k);
                let (s0, s1) = (a0 + 0.6, a1 - 0.6);
                if !entrance_done && (!has_corridor || self.rooms[room].corridor) && a1 - a0 > 1.5 {
                    self.push_opening(LOpening {
                        wall: wi,
                        centre: (a0 + a1) / 2.0,
                        width: 1.0,
                        z0: 0.0,
                        z1: 2.1,
                        door: true,
                    });
                    entrance_done = true;
                    continue;
                }
                let count = ((s1 - s0) / 3.2).floor() as usize;
                for i in 0..count {
                    let centre = s0 + (i as f64 + 0.5) * (s1 - s0) / count as f64;
                    let top = (h - 0.3).min(2.2);
                    self.push_opening(LOpening {
                        wall: wi,
                        centre,
                        width: 1.2,
                        z0: 0.9,
                        z1: top,
                        door: false,
                    });
                }
            }
        }
    }

    fn push_opening(&mut self, o: LOpening) {
        let clash = self.openings.iter().any(|q| {
            q.wall == o.wall && (q.centre - o.centre).abs() < (q.width + o.width) / 2.0 + 0.3
        });
        if !clash {
            self.openings.push(o);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plans_are_consistent() {
        for seed in 0..12 {
            let opts = SynthOptions {
                seed,
                ..SynthOptions::default()
            };
            let l = Layout::generate(&opts, &mut Rng::new(seed));
            let total: f64 = l.leaves.iter().map(|r| r.area()).sum();
            assert!(
                (total - l.outline.area()).abs() < 1e-6,
                "leaves tile the outline"
            );
            for (r, room) in l.rooms.iter().enumerate() {
                let poly = l.room_polygon(r);
                let area = spacewise_model::geom::area(&poly);
                let leaves: f64 = room.leaves.iter().map(|&k| l.leaves[k].area()).sum();
                assert!(
                    area > 0.0 && area < leaves,
                    "seed {seed} room {r}: {area} vs {leaves}"
                );
                assert!(
                    area > 0.75 * leaves,
                    "walls take a thin strip only: {area} vs {leaves}"
                );
            }
            for o in &l.openings {
                let w = &l.walls[o.wall];
                assert!(
                    o.centre - o.width / 2.0 > w.a0 && o.centre + o.width / 2.0 < w.a1,
                    "opening inside its wall"
                );
            }
            assert!(
                l.openings
                    .iter()
                    .any(|o| o.door && l.walls[o.wall].exterior),
                "seed {seed}: an entrance"
            );
        }
    }
}
