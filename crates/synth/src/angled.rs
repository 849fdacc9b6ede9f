//! Angled plans: a main block of offices along a corridor, a wing at 30–45° with its own angled
//! corridor, a diagonal exterior wall across one corner and, in some plans, a diagonal wall
//! cutting a corner off a room (a triangular store).
//!
//! The storey is a set of convex pieces (the main block, the wing) split by chords into convex
//! leaves, one room each. Every chord is a wall centred on its line, ending on the walls it
//! meets (axes meet at their intersection); the pieces' outline edges are the exterior walls,
//! and the edge the wing shares with the block is an interior wall as thick as the exterior
//! ones. The corridors meet through a wide opening in that wall.

use crate::rng::Rng;
use crate::scan::{Plan, Solid, Station, Surface, Turn};
use crate::SynthOptions;
use spacewise_cloud::Adjacency;
use spacewise_geometry::Rect;
use spacewise_model::geom::{self, Frame};
use spacewise_model::{Label, Model, Opening, OpeningKind, Space, Wall, WallKind};

/// A straight wall: its axis from `p0` to `p1`.
#[derive(Debug, Clone, PartialEq)]
pub struct AWall {
    pub p0: [f64; 2],
    pub p1: [f64; 2],
    pub t: f64,
    pub exterior: bool,
}

impl AWall {
    fn len(&self) -> f64 {
        geom::dist(self.p0, self.p1)
    }
    fn u(&self) -> [f64; 2] {
        let l = self.len().max(1e-12);
        [(self.p1[0] - self.p0[0]) / l, (self.p1[1] - self.p0[1]) / l]
    }
    /// Along from `p0` and across (left positive) of a point.
    fn local(&self, p: [f64; 2]) -> (f64, f64) {
        let u = self.u();
        let d = [p[0] - self.p0[0], p[1] - self.p0[1]];
        (d[0] * u[0] + d[1] * u[1], -d[0] * u[1] + d[1] * u[0])
    }
}

/// A door or window: its centre along the wall from `p0`.
#[derive(Debug, Clone, PartialEq)]
pub struct AOpening {
    pub wall: usize,
    pub centre: f64,
    pub width: f64,
    pub z0: f64,
    pub z1: f64,
    pub door: bool,
}

/// A room: one leaf, counter-clockwise to the wall axes.
#[derive(Debug, Clone, PartialEq)]
pub struct ARoom {
    pub leaf: Vec<[f64; 2]>,
    /// The floor free of walls.
    pub free: Vec<[f64; 2]>,
    pub height: f64,
    pub corridor: bool,
}

/// An angled storey in its own frame (floor at z = 0).
#[derive(Debug, Clone)]
pub struct AngledPlan {
    /// The building's outline on the exterior walls' axes, counter-clockwise: the main block
    /// and the wing as one polygon.
    pub outline: Vec<[f64; 2]>,
    pub walls: Vec<AWall>,
    pub rooms: Vec<ARoom>,
    pub openings: Vec<AOpening>,
}

/// The parts of a convex polygon below and above the line `n · p = c`.
fn split(poly: &[[f64; 2]], n: [f64; 2], c: f64) -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
    let side = |p: [f64; 2]| n[0] * p[0] + n[1] * p[1] - c;
    let (mut lo, mut hi) = (Vec::new(), Vec::new());
    let k = poly.len();
    for i in 0..k {
        let (a, b) = (poly[i], poly[(i + 1) % k]);
        let (sa, sb) = (side(a), side(b));
        if sa <= 1e-12 {
            lo.push(a);
        }
        if sa >= -1e-12 {
            hi.push(a);
        }
        if (sa < -1e-12 && sb > 1e-12) || (sa > 1e-12 && sb < -1e-12) {
            let t = sa / (sa - sb);
            let x = [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t];
            lo.push(x);
            hi.push(x);
        }
    }
    (lo, hi)
}

/// Where the line `n · p = c` crosses a convex polygon.
fn chord(poly: &[[f64; 2]], n: [f64; 2], c: f64) -> Option<([f64; 2], [f64; 2])> {
    let (lo, hi) = split(poly, n, c);
    let on: Vec<[f64; 2]> = lo
        .iter()
        .filter(|p| hi.iter().any(|q| geom::dist(**p, *q) < 1e-9))
        .copied()
        .collect();
    if on.len() < 2 || geom::area(&lo).abs() < 0.5 || geom::area(&hi).abs() < 0.5 {
        return None;
    }
    Some((on[0], on[on.len() - 1]))
}

fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// Split leaves with chords; the walls they make.
struct Builder {
    leaves: Vec<(Vec<[f64; 2]>, bool)>,
    walls: Vec<AWall>,
}

impl Builder {
    /// Splits leaf `k` by `n · p = c` with a wall of thickness `t`; the low part stays at `k`,
    /// the high part is appended. Returns the high part's index.
    fn cut(&mut self, k: usize, n: [f64; 2], c: f64, t: f64) -> Option<usize> {
        let (poly, corridor) = self.leaves[k].clone();
        let (a, b) = chord(&poly, n, c)?;
        let (lo, hi) = split(&poly, n, c);
        self.leaves[k] = (geom::ccw(lo), corridor);
        self.leaves.push((geom::ccw(hi), corridor));
        self.walls.push(AWall {
            p0: a,
            p1: b,
            t,
            exterior: false,
        });
        Some(self.leaves.len() - 1)
    }

    /// Cuts a strip of leaves `k` into offices 2.8–5 m wide along `u` (lines `u · p = s`).
    fn offices(&mut self, k: usize, u: [f64; 2], rng: &mut Rng) {
        let along: Vec<f64> = self.leaves[k].0.iter().map(|&p| dot(u, p)).collect();
        let lo = along.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = along.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        // Start past a slanted end (the wing's joint, a diagonal corner), so that the first
        // office keeps a floor of its own.
        let slant = along
            .iter()
            .copied()
            .filter(|&a| a < lo + 5.0)
            .fold(lo, f64::max);
        let mut cur = k;
        let mut s = (lo + rng.range(2.8, 5.0)).max(slant + 1.5);
        while hi - s > 2.5 {
            let t = rng.range(0.08, 0.2);
            match self.cut(cur, u, s, t) {
                Some(next) => cur = next,
                None => break,
            }
            s += rng.range(2.8, 5.0);
        }
    }
}

impl AngledPlan {
    /// A random angled plan.
    pub fn generate(opts: &SynthOptions, rng: &mut Rng) -> AngledPlan {
        let s = opts.size;
        let w = rng.range(14.0, 20.0) * s;
        let d = rng.range(9.5, 13.0) * s.sqrt();
        let cw = rng.range(1.6, 2.4);
        let yc = d * rng.range(0.42, 0.58);
        let (y1, y2) = (yc - cw / 2.0, yc + cw / 2.0);
        let te = rng.range(0.25, 0.45);
        let alpha = rng.range(30.0, 45.0).to_radians() * if rng.chance(0.5) { 1.0 } else { -1.0 };
        let wing_len = rng.range(8.0, 12.0) * s;
        let chamfer = rng.range(2.0, 3.2).min(d - y2 - 1.2);
        let store = rng.chance(0.6);
        // The main block with its top-left corner cut at 45°.
        let mut block = vec![
            [0.0, 0.0],
            [w, 0.0],
            [w, d],
            [chamfer, d],
            [0.0, d - chamfer],
        ];
        block = geom::ccw(block);
        // The wing on the block's right side, its long sides at `alpha`, its far end square.
        let u = [alpha.cos(), alpha.sin()];
        let (a, b) = ([w, 0.0], [w, d]);
        let far = dot(u, a).max(dot(u, b)) + wing_len;
        let a_far = [
            a[0] + u[0] * (far - dot(u, a)),
            a[1] + u[1] * (far - dot(u, a)),
        ];
        let b_far = [
            b[0] + u[0] * (far - dot(u, b)),
            b[1] + u[1] * (far - dot(u, b)),
        ];
        let wing = geom::ccw(vec![a, a_far, b_far, b]);
        // The two pieces as one outline: the block's vertices with the wing's far end between
        // the ends of the edge they share.
        let outline = geom::ccw(vec![
            [0.0, 0.0],
            a,
            a_far,
            b_far,
            b,
            [chamfer, d],
            [0.0, d - chamfer],
        ]);
        // Exterior walls: the outline, but for the edge the two pieces share.
        let mut walls = Vec::new();
        for piece in [&block, &wing] {
            let k = piece.len();
            for i in 0..k {
                let (p, q) = (piece[i], piece[(i + 1) % k]);
                let shared = (p[0] - w).abs() < 1e-9 && (q[0] - w).abs() < 1e-9;
                if !shared {
                    walls.push(AWall {
                        p0: p,
                        p1: q,
                        t: te,
                        exterior: true,
                    });
                }
            }
        }
        walls.push(AWall {
            p0: a,
            p1: b,
            t: te,
            exterior: false,
        });
        let mut bld = Builder {
            leaves: vec![(block, false), (wing, false)],
            walls,
        };
        // The block: offices, the corridor, offices.
        let up = [0.0, 1.0];
        let top = bld.cut(0, up, y2, rng.range(0.12, 0.25));
        let corridor = bld.cut(0, up, y1, rng.range(0.12, 0.25));
        // The wing: its corridor continues the block's at the joint.
        let nw = [-u[1], u[0]];
        let (c1, c2) = (dot(nw, [w, y1]), dot(nw, [w, y2]));
        let wing_top = bld.cut(1, nw, c2, rng.range(0.12, 0.25));
        let wing_corridor = bld.cut(1, nw, c1, rng.range(0.12, 0.25));
        for k in [corridor, wing_corridor].into_iter().flatten() {
            bld.leaves[k].1 = true;
        }
        // Offices along each strip.
        let bottom = 0;
        let wing_bottom = 1;
        for (k, dir) in [
            (Some(bottom), [1.0, 0.0]),
            (top, [1.0, 0.0]),
            (Some(wing_bottom), u),
            (wing_top, u),
        ] {
            if let Some(k) = k {
                bld.offices(k, dir, rng);
            }
        }
        // A store cut off a bottom office's corner by a diagonal wall.
        if store {
            let leg = rng.range(2.4, 3.2);
            let n = [
                std::f64::consts::FRAC_1_SQRT_2,
                std::f64::consts::FRAC_1_SQRT_2,
            ];
            let k = bottom;
            let x0 = bld.leaves[k]
                .0
                .iter()
                .map(|p| p[0])
                .fold(f64::INFINITY, f64::min);
            let _ = bld.cut(k, n, dot(n, [x0 + leg, 0.0]), rng.range(0.08, 0.15));
        }
        // Rooms.
        let storey = rng.range(2.6, 3.2);
        let rooms: Vec<ARoom> = bld
            .leaves
            .iter()
            .map(|(leaf, corridor)| {
                let height = if !corridor && rng.chance(opts.false_ceilings) {
                    storey - rng.range(0.2, 0.45)
                } else {
                    storey
                };
                ARoom {
                    leaf: leaf.clone(),
                    free: Vec::new(),
                    height,
                    corridor: *corridor,
                }
            })
            .collect();
        let mut plan = AngledPlan {
            outline,
            walls: bld.walls,
            rooms,
            openings: Vec::new(),
        };
        for r in 0..plan.rooms.len() {
            plan.rooms[r].free = plan.free_polygon(r);
        }
        plan.add_openings(rng, corridor, wing_corridor);
        plan
    }

    /// The rooms along a wall, each with its side (+1 left of `p0 → p1`) and its stretch along
    /// the wall.
    pub fn sides(&self, wi: usize) -> Vec<(usize, f64, f64, f64)> {
        let w = &self.walls[wi];
        let mut out = Vec::new();
        for (r, room) in self.rooms.iter().enumerate() {
            let k = room.leaf.len();
            for i in 0..k {
                let (p, q) = (room.leaf[i], room.leaf[(i + 1) % k]);
                let (ap, cp) = w.local(p);
                let (aq, cq) = w.local(q);
                if cp.abs() > 1e-6 || cq.abs() > 1e-6 {
                    continue;
                }
                let (s0, s1) = (ap.min(aq).max(0.0), ap.max(aq).min(w.len()));
                if s1 - s0 > 0.1 {
                    // The room lies left of its own counter-clockwise edge.
                    let side = if aq > ap { 1.0 } else { -1.0 };
                    out.push((r, side, s0, s1));
                }
            }
        }
        out
    }

    /// Rooms bounded by wall `wi`, sorted.
    pub fn rooms_of_wall(&self, wi: usize) -> Vec<usize> {
        let mut r: Vec<usize> = self.sides(wi).into_iter().map(|s| s.0).collect();
        r.sort_unstable();
        r.dedup();
        r
    }

    /// The highest ceiling of a wall's rooms.
    pub fn wall_height(&self, wi: usize) -> f64 {
        self.rooms_of_wall(wi)
            .iter()
            .map(|&r| self.rooms[r].height)
            .fold(0.0, f64::max)
    }

    /// A leaf minus half the wall on each of its edges.
    fn free_polygon(&self, r: usize) -> Vec<[f64; 2]> {
        self.moved_in(&self.rooms[r].leaf, 1.0)
    }

    /// The building's footprint: the outline of the wall axes moved out by half the exterior
    /// walls' thickness (their outer faces), corners mitred.
    pub fn footprint(&self) -> Vec<[f64; 2]> {
        self.moved_in(&self.outline, -1.0)
    }

    /// The thickness of the thickest wall whose axis runs along the edge `p`–`q` (0 if none).
    fn edge_thickness(&self, p: [f64; 2], q: [f64; 2]) -> f64 {
        self.walls
            .iter()
            .filter(|w| {
                let (ap, cp) = w.local(p);
                let (aq, cq) = w.local(q);
                cp.abs() < 1e-6
                    && cq.abs() < 1e-6
                    && ap.max(aq).min(w.len()) - ap.min(aq).max(0.0) > 1e-6
            })
            .map(|w| w.t)
            .fold(0.0, f64::max)
    }

    /// A counter-clockwise polygon on wall axes with each edge's line moved inward
    /// (`side` 1) or outward (`side` -1) by half its wall's thickness, corners where the
    /// moved lines meet.
    fn moved_in(&self, poly: &[[f64; 2]], side: f64) -> Vec<[f64; 2]> {
        let k = poly.len();
        // Each edge's line moved by half its wall's thickness: a point and a direction.
        let lines: Vec<([f64; 2], [f64; 2])> = (0..k)
            .map(|i| {
                let (p, q) = (poly[i], poly[(i + 1) % k]);
                let t = side * self.edge_thickness(p, q);
                let l = geom::dist(p, q).max(1e-12);
                let e = [(q[0] - p[0]) / l, (q[1] - p[1]) / l];
                let inward = [-e[1], e[0]];
                ([p[0] + inward[0] * t / 2.0, p[1] + inward[1] * t / 2.0], e)
            })
            .collect();
        (0..k)
            .map(|i| {
                let (a, da) = lines[(i + k - 1) % k];
                let (b, db) = lines[i];
                let det = da[0] * db[1] - da[1] * db[0];
                if det.abs() < 1e-12 {
                    return b;
                }
                let s = ((b[0] - a[0]) * db[1] - (b[1] - a[1]) * db[0]) / det;
                [a[0] + da[0] * s, a[1] + da[1] * s]
            })
            .collect()
    }

    fn push_opening(&mut self, o: AOpening) {
        let clash = self.openings.iter().any(|q| {
            q.wall == o.wall && (q.centre - o.centre).abs() < (q.width + o.width) / 2.0 + 0.3
        });
        if !clash {
            self.openings.push(o);
        }
    }

    fn add_openings(
        &mut self,
        rng: &mut Rng,
        corridor: Option<usize>,
        wing_corridor: Option<usize>,
    ) {
        // Candidate doors: stretches of interior walls two rooms share.
        let mut cands: Vec<(usize, usize, usize, f64, f64)> = Vec::new();
        for wi in 0..self.walls.len() {
            if self.walls[wi].exterior {
                continue;
            }
            let sides = self.sides(wi);
            for a in &sides {
                for b in &sides {
                    if a.0 < b.0 && a.1 > 0.0 && b.1 < 0.0 || a.0 < b.0 && a.1 < 0.0 && b.1 > 0.0 {
                        let (s0, s1) = (a.2.max(b.2), a.3.min(b.3));
                        if s1 - s0 >= 1.6 {
                            cands.push((a.0, b.0, wi, s0, s1));
                        }
                    }
                }
            }
        }
        cands.sort_by(|x, y| {
            (x.0, x.1, x.2)
                .cmp(&(y.0, y.1, y.2))
                .then(x.3.total_cmp(&y.3))
        });
        let n = self.rooms.len();
        let mut connected = vec![false; n];
        connected[corridor.unwrap_or(0)] = true;
        let mut chosen: Vec<usize> = Vec::new();
        // The corridors meet through a wide opening.
        if let (Some(a), Some(b)) = (corridor, wing_corridor) {
            if let Some(k) = cands
                .iter()
                .position(|c| (c.0, c.1) == (a.min(b), a.max(b)))
            {
                let (_, _, wi, s0, s1) = cands[k];
                let width = (s1 - s0 - 0.5).min(1.8);
                self.push_opening(AOpening {
                    wall: wi,
                    centre: (s0 + s1) / 2.0,
                    width,
                    z0: 0.0,
                    z1: 2.1,
                    door: true,
                });
                connected[a] = true;
                connected[b] = true;
                chosen.push(k);
            }
        }
        loop {
            let next = (0..cands.len())
                .find(|&k| !chosen.contains(&k) && connected[cands[k].0] != connected[cands[k].1]);
            match next {
                Some(k) => {
                    connected[cands[k].0] = true;
                    connected[cands[k].1] = true;
                    chosen.push(k);
                    let (_, _, wi, s0, s1) = cands[k];
                    let width = 0.9;
                    let centre = rng.range(s0 + 0.35 + width / 2.0, s1 - 0.35 - width / 2.0);
                    self.push_opening(AOpening {
                        wall: wi,
                        centre,
                        width,
                        z0: 0.0,
                        z1: 2.1,
                        door: true,
                    });
                }
                None => break,
            }
        }
        // The entrance, into a corridor, then windows in the exterior walls.
        let mut entrance = false;
        for wi in 0..self.walls.len() {
            if !self.walls[wi].exterior {
                continue;
            }
            let h = self.wall_height(wi);
            for (r, _, a0, a1) in self.sides(wi) {
                if !entrance && self.rooms[r].corridor && a1 - a0 > 1.5 {
                    self.push_opening(AOpening {
                        wall: wi,
                        centre: (a0 + a1) / 2.0,
                        width: 1.0,
                        z0: 0.0,
                        z1: 2.1,
                        door: true,
                    });
                    entrance = true;
                    continue;
                }
                let (s0, s1) = (a0 + 0.6, a1 - 0.6);
                let count = if s1 - s0 >= 1.4 {
                    ((s1 - s0) / 3.2).round().max(1.0) as usize
                } else {
                    0
                };
                for i in 0..count {
                    let centre = s0 + (i as f64 + 0.5) * (s1 - s0) / count as f64;
                    self.push_opening(AOpening {
                        wall: wi,
                        centre,
                        width: 1.2,
                        z0: 0.9,
                        z1: (h - 0.3).min(2.2),
                        door: false,
                    });
                }
            }
        }
    }

    /// How far a wall's box reaches past each axis end, so that corners and junctions close.
    fn end_extension(&self, wi: usize) -> (f64, f64) {
        let w = &self.walls[wi];
        let ext = |end: [f64; 2]| {
            self.walls
                .iter()
                .enumerate()
                .filter(|(k, _)| *k != wi)
                .filter_map(|(_, v)| {
                    let (a, c) = v.local(end);
                    if c.abs() > 1e-6 || a < -1e-6 || a > v.len() + 1e-6 {
                        return None;
                    }
                    let cross = (w.u()[0] * v.u()[1] - w.u()[1] * v.u()[0]).abs();
                    (cross > 0.1).then(|| (v.t / 2.0 / cross).min(0.8))
                })
                .fold(0.0, f64::max)
        };
        (ext(w.p0), ext(w.p1))
    }

    /// The walls' solids, with their doors' and windows' holes.
    pub fn wall_solids(&self) -> Vec<Solid> {
        let mut out = Vec::new();
        for (wi, w) in self.walls.iter().enumerate() {
            let (e0, e1) = self.end_extension(wi);
            let u = w.u();
            let o = [w.p0[0] - u[0] * e0, w.p0[1] - u[1] * e0];
            let h = self.wall_height(wi);
            let holes: Vec<(f64, f64, f64, f64)> = self
                .openings
                .iter()
                .filter(|q| q.wall == wi)
                .map(|q| (q.centre + e0, q.width, q.z0, q.z1 - q.z0))
                .collect();
            for [a0, a1, z0, z1] in geom::wall_pieces(w.len() + e0 + e1, h, &holes) {
                out.push(Solid {
                    min: [a0, -w.t / 2.0, z0],
                    max: [a1, w.t / 2.0, z1],
                    surface: Surface::Wall,
                    turn: Some(Turn { o, u }),
                });
            }
        }
        out
    }

    /// Scanner stations and furniture for every room.
    pub fn furnish(&self, opts: &SynthOptions, rng: &mut Rng) -> (Vec<Station>, Vec<Solid>) {
        let total: f64 = self.rooms.iter().map(|r| geom::area(&r.free).abs()).sum();
        let mut stations = Vec::new();
        let mut furniture: Vec<Solid> = Vec::new();
        for (ri, room) in self.rooms.iter().enumerate() {
            let area = geom::area(&room.free).abs();
            let n = room.free.len() as f64;
            let c = room
                .free
                .iter()
                .fold([0.0, 0.0], |a, p| [a[0] + p[0] / n, a[1] + p[1] / n]);
            let count = if area > 35.0 && opts.stations_per_room > 1 {
                2
            } else {
                1
            };
            // The room's long axis: its longest edge.
            let k = room.free.len();
            let (long, _) = (0..k)
                .map(|i| (i, geom::dist(room.free[i], room.free[(i + 1) % k])))
                .fold((0, 0.0), |b, x| if x.1 > b.1 { x } else { b });
            let (p, q) = (room.free[long], room.free[(long + 1) % k]);
            let l = geom::dist(p, q).max(1e-12);
            let axis = [(q[0] - p[0]) / l, (q[1] - p[1]) / l];
            let mut mine = Vec::new();
            for s in 0..count {
                // Along the long axis from the centroid, inside and clear of the walls.
                let mut pos = c;
                for _ in 0..20 {
                    let spread = if count == 2 {
                        (s as f64 - 0.5) * 0.4 * l
                    } else {
                        0.0
                    };
                    let cand = [
                        c[0] + axis[0] * (spread + rng.range(-0.6, 0.6)) + rng.range(-0.4, 0.4),
                        c[1] + axis[1] * (spread + rng.range(-0.6, 0.6)) + rng.range(-0.4, 0.4),
                    ];
                    if inside_by(&room.free, cand, 0.8) {
                        pos = cand;
                        break;
                    }
                }
                let st = [pos[0], pos[1], rng.range(1.3, 1.7)];
                mine.push(st);
                stations.push(Station {
                    p: st,
                    room: ri,
                    rays: ((opts.points as f64 * area / total / count as f64 / 0.73) as usize)
                        .max(2000),
                });
            }
            if !opts.clutter || room.corridor {
                continue;
            }
            let items = ((area / 8.0).ceil() as usize).clamp(1, 5);
            for _ in 0..items {
                for _attempt in 0..8 {
                    let cabinet = rng.chance(0.5);
                    let b = if cabinet {
                        // Against one of the room's edges, 3 cm off the wall.
                        let e = rng.int(0, k - 1);
                        let (p, q) = (room.free[e], room.free[(e + 1) % k]);
                        let l = geom::dist(p, q);
                        let (w, dd, h) = (
                            rng.range(0.8, 2.0),
                            rng.range(0.4, 0.6),
                            rng.range(1.7, 2.1),
                        );
                        if l < w + 0.6 {
                            continue;
                        }
                        let u = [(q[0] - p[0]) / l, (q[1] - p[1]) / l];
                        let at = rng.range(0.3, l - w - 0.3);
                        let o = [p[0] + u[0] * at, p[1] + u[1] * at];
                        (Turn { o, u }, [0.0, 0.03, 0.0], [w, 0.03 + dd, h], true)
                    } else {
                        let (w, dd, h) = (
                            rng.range(0.8, 1.6),
                            rng.range(0.6, 0.8),
                            rng.range(0.72, 0.76),
                        );
                        let o = [
                            c[0] + rng.range(-2.0, 2.0) - axis[0] * w / 2.0,
                            c[1] + rng.range(-2.0, 2.0) - axis[1] * w / 2.0,
                        ];
                        (Turn { o, u: axis }, [0.0, 0.0, 0.0], [w, dd, h], false)
                    };
                    let (turn, min, max, cabinet) = b;
                    let corners: Vec<[f64; 2]> = [
                        [min[0], min[1]],
                        [max[0], min[1]],
                        [max[0], max[1]],
                        [min[0], max[1]],
                    ]
                    .iter()
                    .map(|l| {
                        [
                            turn.o[0] + turn.u[0] * l[0] - turn.u[1] * l[1],
                            turn.o[1] + turn.u[1] * l[0] + turn.u[0] * l[1],
                        ]
                    })
                    .collect();
                    let margin = if cabinet { 0.0 } else { 0.5 };
                    let fits = corners
                        .iter()
                        .all(|&p| inside_by(&room.free, p, margin - 1e-6));
                    let clear_of_station = mine.iter().all(|s| {
                        corners.iter().all(|p| geom::dist(*p, [s[0], s[1]]) > 0.6)
                            && !geom::contains(&corners, [s[0], s[1]])
                    });
                    let clear_of_openings = self.openings.iter().enumerate().all(|(oi, o)| {
                        let w = &self.walls[o.wall];
                        let allowed = !o.door
                            && rng
                                .fork(0x5717_0000 + oi as u64)
                                .chance(opts.window_furniture);
                        allowed
                            || corners.iter().all(|&p| {
                                let (a, c) = w.local(p);
                                let reach = if o.door { 1.2 } else { 0.8 };
                                c.abs() > reach || (a - o.centre).abs() > o.width / 2.0 + 0.3
                            }) && {
                                // and the opening's centre is not under the box
                                let mid = w.u();
                                let p = [w.p0[0] + mid[0] * o.centre, w.p0[1] + mid[1] * o.centre];
                                !geom::contains(&corners, p)
                            }
                    });
                    let free = furniture.iter().all(|f| {
                        let Some(t) = f.turn else { return true };
                        let fc: Vec<[f64; 2]> = [
                            [f.min[0], f.min[1]],
                            [f.max[0], f.min[1]],
                            [f.max[0], f.max[1]],
                            [f.min[0], f.max[1]],
                        ]
                        .iter()
                        .map(|l| {
                            [
                                t.o[0] + t.u[0] * l[0] - t.u[1] * l[1],
                                t.o[1] + t.u[1] * l[0] + t.u[0] * l[1],
                            ]
                        })
                        .collect();
                        !corners.iter().any(|&p| geom::contains(&fc, p))
                            && !fc.iter().any(|&p| geom::contains(&corners, p))
                    });
                    if !(fits && clear_of_station && clear_of_openings && free) {
                        continue;
                    }
                    let surface = Surface::Furniture { near_wall: cabinet };
                    if cabinet {
                        furniture.push(Solid {
                            min,
                            max,
                            surface,
                            turn: Some(turn),
                        });
                    } else {
                        let h = max[2];
                        furniture.push(Solid {
                            min: [min[0], min[1], h - 0.04],
                            max,
                            surface,
                            turn: Some(turn),
                        });
                        for (lx, ly) in [
                            (min[0], min[1]),
                            (max[0] - 0.05, min[1]),
                            (min[0], max[1] - 0.05),
                            (max[0] - 0.05, max[1] - 0.05),
                        ] {
                            furniture.push(Solid {
                                min: [lx, ly, 0.0],
                                max: [lx + 0.05, ly + 0.05, h - 0.04],
                                surface,
                                turn: Some(turn),
                            });
                        }
                    }
                    break;
                }
            }
        }
        (stations, furniture)
    }

    /// The plan's bounding box.
    pub fn bbox(&self) -> Rect {
        Rect::around(self.rooms.iter().flat_map(|r| r.leaf.iter().copied()))
    }

    /// The reference model and adjacency.
    pub fn reference(&self, labels: &[Label], f: &Frame, z0: f64) -> (Model, Adjacency) {
        let sid = |r: usize| format!("S{}", r + 1);
        let spaces: Vec<Space> = self
            .rooms
            .iter()
            .enumerate()
            .map(|(r, room)| {
                let poly = room.free.iter().map(|p| f.to_world(*p)).collect();
                Space::new(&sid(r), labels[r].clone(), poly, z0, room.height)
            })
            .collect();
        let walls: Vec<Wall> = self
            .walls
            .iter()
            .enumerate()
            .map(|(k, w)| Wall {
                id: format!("W{}", k + 1),
                axis: [f.to_world(w.p0), f.to_world(w.p1)],
                thickness: w.t,
                height: self.wall_height(k),
                base_elevation: z0,
                kind: if w.exterior {
                    WallKind::Exterior
                } else {
                    WallKind::Interior
                },
                spaces: self.rooms_of_wall(k).into_iter().map(sid).collect(),
                evidence: None,
                storey: None,
            })
            .collect();
        let openings: Vec<Opening> = self
            .openings
            .iter()
            .enumerate()
            .map(|(k, o)| {
                let mut spaces: Vec<usize> = self
                    .sides(o.wall)
                    .into_iter()
                    .filter(|s| s.2 <= o.centre && o.centre <= s.3)
                    .map(|s| s.0)
                    .collect();
                spaces.sort_unstable();
                spaces.dedup();
                Opening {
                    id: format!("O{}", k + 1),
                    wall: format!("W{}", o.wall + 1),
                    kind: if o.door {
                        OpeningKind::Door
                    } else {
                        OpeningKind::Window
                    },
                    offset: o.centre,
                    width: o.width,
                    height: o.z1 - o.z0,
                    sill: o.z0,
                    spaces: spaces.into_iter().map(sid).collect(),
                    evidence: None,
                    storey: None,
                }
            })
            .collect();
        let mut adjacency = Adjacency {
            labels: labels.to_vec(),
            ..Adjacency::default()
        };
        for wi in 0..self.walls.len() {
            let sides = self.sides(wi);
            for a in &sides {
                for b in &sides {
                    if a.0 < b.0 && a.1 * b.1 < 0.0 && a.3.min(b.3) - a.2.max(b.2) >= 0.5 {
                        adjacency.pairs.insert((a.0, b.0));
                    }
                }
            }
        }
        let mut model = Model {
            spaces,
            walls,
            adjacency: adjacency.label_pairs(),
            openings,
            ..Model::default()
        };
        model.connectivity = model.derive_connectivity();
        (model, adjacency)
    }
}

/// Whether `p` lies inside a convex counter-clockwise polygon, at least `margin` from its edges.
fn inside_by(poly: &[[f64; 2]], p: [f64; 2], margin: f64) -> bool {
    let k = poly.len();
    (0..k).all(|i| {
        let (a, b) = (poly[i], poly[(i + 1) % k]);
        let l = geom::dist(a, b).max(1e-12);
        ((b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])) / l >= margin
    })
}

impl Plan for AngledPlan {
    fn on_floor(&self, p: [f64; 2]) -> bool {
        self.room_at(p).is_some()
    }
    fn room_at(&self, p: [f64; 2]) -> Option<usize> {
        self.rooms.iter().position(|r| inside_by(&r.leaf, p, 0.0))
    }
    fn room_height(&self, room: usize) -> f64 {
        self.rooms[room].height
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angled_plans_are_consistent() {
        for seed in 0..8 {
            let opts = SynthOptions {
                seed,
                ..SynthOptions::default()
            };
            let p = AngledPlan::generate(&opts, &mut Rng::new(seed));
            assert!(p.rooms.len() >= 6, "seed {seed}: {} rooms", p.rooms.len());
            let mut angles = Vec::new();
            for w in &p.walls {
                let u = w.u();
                let a = u[1].atan2(u[0]).to_degrees().rem_euclid(90.0);
                if a > 1.0 && a < 89.0 {
                    angles.push(a);
                }
            }
            assert!(angles.len() >= 4, "seed {seed}: angled walls {angles:?}");
            for (r, room) in p.rooms.iter().enumerate() {
                let free = geom::area(&room.free);
                let leaf = geom::area(&room.leaf);
                assert!(
                    free > 0.0 && free < leaf && free > 0.6 * leaf,
                    "seed {seed} room {r}: {free} of {leaf}"
                );
            }
            for o in &p.openings {
                let w = &p.walls[o.wall];
                assert!(o.centre - o.width / 2.0 > 0.0 && o.centre + o.width / 2.0 < w.len());
            }
            assert!(p
                .openings
                .iter()
                .any(|o| o.door && p.walls[o.wall].exterior));
            // Every room can be walked to from the block's corridor.
            let doors: Vec<Vec<usize>> = p
                .openings
                .iter()
                .filter(|o| o.door && !p.walls[o.wall].exterior)
                .map(|o| {
                    p.sides(o.wall)
                        .into_iter()
                        .filter(|s| s.2 <= o.centre && o.centre <= s.3)
                        .map(|s| s.0)
                        .collect()
                })
                .collect();
            let mut reach = vec![false; p.rooms.len()];
            reach[p.rooms.iter().position(|r| r.corridor).unwrap()] = true;
            for _ in 0..p.rooms.len() {
                for d in &doors {
                    if d.iter().any(|&r| reach[r]) {
                        d.iter().for_each(|&r| reach[r] = true);
                    }
                }
            }
            assert!(reach.iter().all(|&r| r), "seed {seed}: {reach:?}");
        }
    }
}
