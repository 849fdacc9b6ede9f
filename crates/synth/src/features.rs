//! What real rooms have and the generator's plain boxes do not (issue 27), each behind its own
//! option of [`SynthOptions`] and off by default, so that a plan without them scans as before:
//!
//! - **tall windows** ([`SynthOptions::tall_windows`], `synth --tall-windows`): windows from a sill
//!   of 0.6–0.9 m to 0.15–0.2 m under the room's ceiling, set in a recess: the hole goes through
//!   the wall, its reveals are wall, and 0.08–0.12 m behind the wall's room face stand the frame
//!   and mullions (wall) and the glass (clutter, as annotators label windows), which returns only
//!   [`crate::scan::GLASS_RETURN`] of the rays and lets the rest pass out of the building. The reference's
//!   opening is the hole: its true width, sill and head.
//! - **bands** ([`SynthOptions::bands`]): on every wall with windows, along each room's stretch
//!   of it, a band in the top 0.25–0.35 m (never below a window's head) standing 0.05–0.15 m out
//!   of the face (a bulkhead, a lintel) or set as far back into it.
//! - **open doors** ([`SynthOptions::open_doors`]): every door up to 1.2 m wide gets its leaf,
//!   4 cm thick, hinged at one jamb and standing open at 60–95° to the wall into one of its rooms
//!   (a room rather than a corridor, as doors open; the entrance out of the building when it
//!   opens on a corridor), 0.4 m clear of the scanners; the leaf is clutter (as annotators
//!   label doors), and the reference's opening stays the gap in the wall.
//! - **columns** ([`SynthOptions::columns`]): pilasters 0.3–0.9 m wide and 0.1–0.5 m deep in the
//!   stretches of wall between and beside windows, and columns of that size in room corners,
//!   floor to ceiling. They are scanned as **wall** (the real room's annotators put their columns
//!   in clutter, but most data sets and a scanner's own segmentation call a pier wall, which is the
//!   harder case: a reconstruction must not take its front for the wall's face) and listed in the
//!   reference's [`Model::columns`] with their wall and room; the walls and rooms do not change
//!   (a room runs past a column).
//! - **off-plane walls** ([`SynthOptions::off_plane`]): every wall face bows by up to 8 mm, waves
//!   by up to 3 mm with a wavelength of 1–3 m and leans by up to 3 mm per metre of height; the
//!   points of the face are moved along its normal by an offset whose mean over the whole face is
//!   zero, so the reference face (the nominal one) is the mean plane.
//!
//! Everything is placed from the plan's own reference model in the plan frame (never from a
//! reconstruction), with generators forked from the plan's, one per feature.

use crate::rng::Rng;
use crate::scan::{Plan, Solid, Surface, Turn};
use crate::SynthOptions;
use spacewise_model::geom::{self, Frame};
use spacewise_model::{Column, Model, OpeningKind};

/// A wall's axis and thickness as the features see it (plan frame).
#[derive(Debug, Clone, Copy)]
pub struct Axis {
    pub p0: [f64; 2],
    pub p1: [f64; 2],
    pub t: f64,
}

impl Axis {
    pub fn len(&self) -> f64 {
        geom::dist(self.p0, self.p1)
    }
    pub fn u(&self) -> [f64; 2] {
        let l = self.len().max(1e-12);
        [(self.p1[0] - self.p0[0]) / l, (self.p1[1] - self.p0[1]) / l]
    }
    /// The plan point `a` along from `p0` and `s` across (left positive).
    pub fn at(&self, a: f64, s: f64) -> [f64; 2] {
        let u = self.u();
        [
            self.p0[0] + u[0] * a - u[1] * s,
            self.p0[1] + u[1] * a + u[0] * s,
        ]
    }
    /// Along from `p0` and across (left positive) of a plan point.
    pub fn local(&self, p: [f64; 2]) -> (f64, f64) {
        let u = self.u();
        let d = [p[0] - self.p0[0], p[1] - self.p0[1]];
        (d[0] * u[0] + d[1] * u[1], -d[0] * u[1] + d[1] * u[0])
    }
    fn turn(&self) -> Turn {
        Turn {
            o: self.p0,
            u: self.u(),
        }
    }
}

/// A solid that stands for a column in the reference: its box, its wall and its room.
#[derive(Debug, Clone, Copy)]
pub struct Placed {
    pub solid: Solid,
    pub wall: usize,
    pub room: usize,
}

impl Placed {
    /// The column's footprint in the plan frame, counter-clockwise.
    pub fn footprint(&self) -> Vec<[f64; 2]> {
        let s = &self.solid;
        let corners = [
            [s.min[0], s.min[1]],
            [s.max[0], s.min[1]],
            [s.max[0], s.max[1]],
            [s.min[0], s.max[1]],
        ];
        match s.turn {
            None => corners.to_vec(),
            Some(t) => corners
                .iter()
                .map(|c| {
                    [
                        t.o[0] + t.u[0] * c[0] - t.u[1] * c[1],
                        t.o[1] + t.u[1] * c[0] + t.u[0] * c[1],
                    ]
                })
                .collect(),
        }
    }
}

/// The reference's columns of `placed` in world coordinates (`f`, floor at `z0`), numbered `C1`, ...
pub fn columns(placed: &[Placed], f: &Frame, z0: f64) -> Vec<Column> {
    placed
        .iter()
        .enumerate()
        .map(|(k, p)| Column {
            id: format!("C{}", k + 1),
            polygon: p.footprint().into_iter().map(|q| f.to_world(q)).collect(),
            base_elevation: z0 + p.solid.min[2],
            height: p.solid.max[2] - p.solid.min[2],
            wall: Some(format!("W{}", p.wall + 1)),
            space: Some(format!("S{}", p.room + 1)),
            storey: None,
        })
        .collect()
}

/// One window or door of a plan while the tall windows are made: its wall, centre (from the
/// wall's `p0`), width, sill and head.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hole {
    pub wall: usize,
    pub centre: f64,
    pub width: f64,
    pub z0: f64,
    pub z1: f64,
    pub door: bool,
}

/// The side (+1 left, −1 right of `p0 → p1`) and room of a wall at `a` along it: the first side
/// a room lies on.
fn room_side(plan: &dyn Plan, w: &Axis, a: f64) -> Option<(f64, usize)> {
    [1.0, -1.0].into_iter().find_map(|s: f64| {
        plan.room_at(w.at(a, s * (w.t / 2.0 + 0.05)))
            .map(|r| (s, r))
    })
}

/// Makes the windows of `holes` tall: sill 0.6–0.9 m, head 0.15–0.2 m under the ceiling of the
/// room they light, and 1.2–2.0 m wide where the room's stretch of wall and the neighbouring
/// openings leave space (0.4 m to any other opening, the same room 0.35 m beyond each side).
pub fn tall_windows(plan: &dyn Plan, walls: &[Axis], holes: &mut [Hole], rng: &Rng) {
    let mut rng = rng.fork(0x7a11_0001);
    for k in 0..holes.len() {
        let h = holes[k];
        let sill = rng.range(0.6, 0.9);
        let gap = rng.range(0.15, 0.2);
        let wide = rng.range(1.2, 2.0);
        if h.door {
            continue;
        }
        let w = &walls[h.wall];
        let Some((side, room)) = room_side(plan, w, h.centre) else {
            continue;
        };
        let head = plan.room_height(room) - gap;
        if head - sill < 1.0 {
            continue;
        }
        let width = if wide > h.width {
            let fits = |width: f64| {
                let clear = holes.iter().enumerate().all(|(q, o)| {
                    q == k
                        || o.wall != h.wall
                        || (o.centre - h.centre).abs() - (o.width + width) / 2.0 >= 0.4
                });
                let same = [-1.0, 1.0].iter().all(|e: &f64| {
                    let a = h.centre + e * (width / 2.0 + 0.35);
                    a > 0.0
                        && a < w.len()
                        && plan.room_at(w.at(a, side * (w.t / 2.0 + 0.05))) == Some(room)
                        && plan.room_at(w.at(a, side * (w.t / 2.0 + 0.6))) == Some(room)
                });
                clear && same
            };
            if fits(wide) {
                wide
            } else {
                h.width
            }
        } else {
            h.width
        };
        holes[k] = Hole {
            width,
            z0: sill,
            z1: head,
            ..h
        };
    }
}

/// What the features add to a plan's scan.
#[derive(Debug, Clone, Default)]
pub struct Extras {
    /// Solids added: frames, glass, bands, leaves, columns.
    pub solids: Vec<Solid>,
    /// Boxes cut out of the walls' solids (bands set back).
    pub cuts: Vec<Solid>,
    /// The columns of the reference (in `solids` too).
    pub columns: Vec<Placed>,
    /// The faces that are off plane.
    pub faces: Vec<Face>,
}

/// The stretches of wall `wi`'s face on `side` that bound a room of `m` (plan frame): along
/// from and to, and the room's index.
fn stretches(m: &Model, w: &Axis, side: f64) -> Vec<(f64, f64, usize)> {
    let mut out = Vec::new();
    for (r, s) in m.spaces.iter().enumerate() {
        let n = s.polygon.len();
        for k in 0..n {
            let (a, b) = (w.local(s.polygon[k]), w.local(s.polygon[(k + 1) % n]));
            let face = side * w.t / 2.0;
            if (a.1 - face).abs() < 1e-6 && (b.1 - face).abs() < 1e-6 && (a.0 - b.0).abs() > 1e-6 {
                out.push((a.0.min(b.0), a.0.max(b.0), r));
            }
        }
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

/// The walls holding `windows` (their first field), each once, in order.
fn walls_with(windows: &[(usize, f64, f64, f64, f64)]) -> Vec<usize> {
    let mut v: Vec<usize> = windows.iter().map(|w| w.0).collect();
    v.sort_unstable();
    v.dedup();
    v
}

/// A box in wall `w`'s frame: along `a0..a1`, across `s0..s1` (either order), up `z0..z1`.
fn boxed(w: &Axis, a: (f64, f64), s: (f64, f64), z: (f64, f64), surface: Surface) -> Solid {
    Solid {
        min: [a.0.min(a.1), s.0.min(s.1), z.0.min(z.1)],
        max: [a.0.max(a.1), s.0.max(s.1), z.0.max(z.1)],
        surface,
        turn: Some(w.turn()),
    }
    .aligned_if_square()
}

/// What the features keep clear of: which rooms are corridors (doors open away from them) and
/// where the scanners stand (plan frame).
#[derive(Debug, Clone, Default)]
pub struct Site {
    pub corridors: Vec<bool>,
    pub stations: Vec<[f64; 2]>,
}

/// The plan's features for `opts`: `m` is the plan's reference model in the plan frame (floor at
/// 0), `walls` its walls' axes in `m`'s order.
pub fn build(
    plan: &dyn Plan,
    m: &Model,
    walls: &[Axis],
    site: &Site,
    opts: &SynthOptions,
    rng: &Rng,
) -> Extras {
    let mut x = Extras::default();
    let wall_of = |id: &str| m.walls.iter().position(|w| w.id == id);
    let windows: Vec<(usize, f64, f64, f64, f64)> = m
        .openings
        .iter()
        .filter(|o| o.kind == OpeningKind::Window)
        .filter_map(|o| {
            Some((
                wall_of(&o.wall)?,
                o.offset,
                o.width,
                o.sill,
                o.sill + o.height,
            ))
        })
        .collect();
    if opts.tall_windows {
        let mut rng = rng.fork(0x7a11_0002);
        for &(wi, c, width, z0, z1) in &windows {
            let w = &walls[wi];
            let Some((side, _)) = room_side(plan, w, c) else {
                continue;
            };
            let r = rng.range(0.08, 0.12);
            let b = rng.range(0.05, 0.08);
            let (front, back) = (side * (w.t / 2.0 - r), side * (w.t / 2.0 - r - 0.05));
            let (a0, a1) = (c - width / 2.0, c + width / 2.0);
            let mut frame = |a: (f64, f64), z: (f64, f64)| {
                x.solids.push(boxed(w, a, (front, back), z, Surface::Wall));
            };
            frame((a0, a0 + b), (z0, z1));
            frame((a1 - b, a1), (z0, z1));
            frame((a0, a1), (z0, z0 + b));
            frame((a0, a1), (z1 - b, z1));
            let panes = (width / rng.range(0.6, 1.0)).round().max(1.0) as usize;
            let bar = rng.range(0.05, 0.07);
            for i in 1..panes {
                let at = a0 + width * i as f64 / panes as f64;
                frame((at - bar / 2.0, at + bar / 2.0), (z0, z1));
            }
            let transom = z1 - rng.range(0.3, 0.6);
            if rng.chance(0.5) && transom - z0 > 1.0 {
                frame((a0, a1), (transom - bar / 2.0, transom + bar / 2.0));
            }
            let glass = side * (w.t / 2.0 - r - 0.02);
            x.solids.push(boxed(
                w,
                (a0, a1),
                (glass, glass - side * 0.01),
                (z0, z1),
                Surface::Glass,
            ));
        }
    }
    if opts.bands {
        let mut rng = rng.fork(0x7a11_0003);
        for wi in walls_with(&windows) {
            let w = &walls[wi];
            for side in [1.0, -1.0] {
                for (s0, s1, room) in stretches(m, w, side) {
                    let mine: Vec<_> = windows
                        .iter()
                        .filter(|o| o.0 == wi && o.1 > s0 && o.1 < s1)
                        .collect();
                    let h = m.spaces[room].height;
                    let band = rng.range(0.25, 0.35);
                    let d = rng.range(0.05, 0.15);
                    let out = rng.chance(0.5);
                    if mine.is_empty() {
                        continue;
                    }
                    let head = mine.iter().map(|o| o.4).fold(0.0, f64::max);
                    let zb = (h - band).max(head);
                    if h - zb < 0.08 {
                        continue;
                    }
                    let face = side * w.t / 2.0;
                    if out {
                        x.solids.push(boxed(
                            w,
                            (s0, s1),
                            (face, face + side * d),
                            (zb, h),
                            Surface::Wall,
                        ));
                    } else {
                        let d = d.min(0.4 * w.t);
                        x.cuts.push(boxed(
                            w,
                            (s0, s1),
                            (face + side * 0.01, face - side * d),
                            (zb, h + 0.5),
                            Surface::Wall,
                        ));
                    }
                }
            }
        }
    }
    if opts.open_doors {
        let mut rng = rng.fork(0x7a11_0004);
        for o in m.openings.iter().filter(|o| o.kind == OpeningKind::Door) {
            let Some(wi) = wall_of(&o.wall) else { continue };
            let w = &walls[wi];
            let first = rng.chance(0.5);
            let left = rng.chance(0.5);
            let angle = rng.range(60.0f64, 95.0).to_radians();
            if o.width > 1.2 {
                continue;
            }
            // Into a room rather than a corridor (as doors open), else either way; out of the
            // building where the entrance opens on a corridor.
            let mut sides: Vec<(f64, bool)> = [1.0, -1.0]
                .into_iter()
                .map(|s: f64| {
                    let room = plan.room_at(w.at(o.offset, s * (w.t / 2.0 + 0.3)));
                    (s, room.is_some_and(|r| !site.corridors[r]))
                })
                .collect();
            if !first {
                sides.reverse();
            }
            sides.sort_by_key(|s| !s.1);
            // The hinge at one jamb on the room's face; the closed leaf runs to the other jamb.
            let (jamb, towards) = if left {
                (o.offset - o.width / 2.0, 1.0)
            } else {
                (o.offset + o.width / 2.0, -1.0)
            };
            let len = o.width - 0.03;
            let leaf = sides.into_iter().find_map(|(side, _)| {
                let hinge = w.at(jamb, side * (w.t / 2.0 + 0.025));
                let (u, n) = (w.u(), [-w.u()[1] * side, w.u()[0] * side]);
                let e = [u[0] * towards, u[1] * towards];
                let v = [
                    e[0] * angle.cos() + n[0] * angle.sin(),
                    e[1] * angle.cos() + n[1] * angle.sin(),
                ];
                // Clear of the scanners (0.4 m from the leaf).
                let leaf = Axis {
                    p0: hinge,
                    p1: [hinge[0] + v[0] * len, hinge[1] + v[1] * len],
                    t: 0.0,
                };
                let clear = site.stations.iter().all(|q| {
                    let (a, s) = leaf.local(*q);
                    let off = if a < 0.0 { -a } else { (a - len).max(0.0) };
                    off.hypot(s) > 0.4
                });
                clear.then_some((hinge, v))
            });
            let Some((hinge, v)) = leaf else { continue };
            x.solids.push(Solid {
                min: [0.0, -0.02, 0.01],
                max: [len, 0.02, o.sill + o.height - 0.01],
                surface: Surface::Furniture { near_wall: false },
                turn: Some(Turn { o: hinge, u: v }),
            });
        }
    }
    if opts.columns {
        let placed = columns_of(plan, m, walls, &windows, rng);
        x.solids.extend(placed.iter().map(|p| p.solid));
        x.columns = placed;
    }
    if opts.off_plane {
        let mut rng = rng.fork(0x7a11_0006);
        for (wi, w) in walls.iter().enumerate() {
            for side in [1.0, -1.0] {
                x.faces
                    .push(Face::random(wi, *w, side, m.walls[wi].height, &mut rng));
            }
        }
    }
    x
}

/// Corner columns and pilasters (`--columns`).
fn columns_of(
    plan: &dyn Plan,
    m: &Model,
    walls: &[Axis],
    windows: &[(usize, f64, f64, f64, f64)],
    rng: &Rng,
) -> Vec<Placed> {
    let mut rng = rng.fork(0x7a11_0005);
    let mut out: Vec<Placed> = Vec::new();
    let openings: Vec<(usize, f64, f64)> = m
        .openings
        .iter()
        .filter_map(|o| {
            let wi = m.walls.iter().position(|w| w.id == o.wall)?;
            Some((wi, o.offset - o.width / 2.0, o.offset + o.width / 2.0))
        })
        .collect();
    // Along-ranges taken on each wall and side, so that columns and openings keep apart.
    let free = |wi: usize, a0: f64, a1: f64, taken: &[(usize, f64, f64)]| {
        openings
            .iter()
            .chain(taken)
            .all(|&(q, b0, b1)| q != wi || a1 + 0.15 < b0 || a0 - 0.15 > b1)
    };
    let mut taken: Vec<(usize, f64, f64)> = Vec::new();
    // Corner columns: in right-angled convex corners of rooms, both sides along a wall's face.
    for (r, s) in m.spaces.iter().enumerate() {
        let n = s.polygon.len();
        let h = s.height;
        for k in 0..n {
            let (p, c, q) = (
                s.polygon[(k + n - 1) % n],
                s.polygon[k],
                s.polygon[(k + 1) % n],
            );
            let want = rng.chance(0.3);
            let (wa, wb) = (rng.range(0.3, 0.9), rng.range(0.1, 0.5));
            let swap = rng.chance(0.5);
            let (la, lb) = (geom::dist(c, p), geom::dist(c, q));
            if !want || la < 1e-6 || lb < 1e-6 {
                continue;
            }
            let da = [(p[0] - c[0]) / la, (p[1] - c[1]) / la];
            let db = [(q[0] - c[0]) / lb, (q[1] - c[1]) / lb];
            let turn = da[0] * db[1] - da[1] * db[0];
            // Convex (counter-clockwise polygon: from `c`, `q` lies clockwise of `p`) and square.
            if (da[0] * db[0] + da[1] * db[1]).abs() > 1e-6 || turn > 0.0 {
                continue;
            }
            let (sa, sb) = if swap { (wb, wa) } else { (wa, wb) };
            if sa > la - 0.8 || sb > lb - 0.8 {
                continue;
            }
            // The walls whose faces hold the two edges, and the column's range along each.
            let on = |d: [f64; 2], len: f64| {
                walls.iter().enumerate().find_map(|(wi, w)| {
                    let (a, s) = w.local(c);
                    let (b, z) = w.local([c[0] + d[0] * len, c[1] + d[1] * len]);
                    ((s.abs() - w.t / 2.0).abs() < 1e-6
                        && (z - s).abs() < 1e-6
                        && a.min(b) > -1e-6
                        && a.max(b) < w.len() + 1e-6)
                        .then_some((wi, a, b))
                })
            };
            let (Some(ea), Some(eb)) = (on(da, sa), on(db, sb)) else {
                continue;
            };
            let ra = (ea.1.min(ea.2), ea.1.max(ea.2));
            let rb = (eb.1.min(eb.2), eb.1.max(eb.2));
            if !free(ea.0, ra.0, ra.1, &taken) || !free(eb.0, rb.0, rb.1, &taken) {
                continue;
            }
            // In the frame of the edge towards `p`: `q` lies to its right.
            let solid = Solid {
                min: [0.0, -sb, 0.0],
                max: [sa, 0.0, h],
                surface: Surface::Wall,
                turn: Some(Turn { o: c, u: da }),
            }
            .aligned_if_square();
            let wall = if sa >= sb { ea.0 } else { eb.0 };
            taken.push((ea.0, ra.0, ra.1));
            taken.push((eb.0, rb.0, rb.1));
            out.push(Placed {
                solid,
                wall,
                room: r,
            });
        }
    }
    // Pilasters: in the middle of each stretch of a window wall between two windows or a window
    // and the stretch's end, where one room lies all along it.
    for wi in walls_with(windows) {
        let w = &walls[wi];
        for side in [1.0, -1.0] {
            for (s0, s1, room) in stretches(m, w, side) {
                let mut cuts: Vec<(f64, f64)> = windows
                    .iter()
                    .filter(|o| o.0 == wi && o.1 > s0 && o.1 < s1)
                    .map(|o| (o.1 - o.2 / 2.0, o.1 + o.2 / 2.0))
                    .collect();
                if cuts.is_empty() {
                    continue;
                }
                cuts.sort_by(|a, b| a.0.total_cmp(&b.0));
                let mut gaps = vec![(s0, cuts[0].0)];
                gaps.extend(cuts.windows(2).map(|p| (p[0].1, p[1].0)));
                gaps.push((cuts[cuts.len() - 1].1, s1));
                for (g0, g1) in gaps {
                    let want = rng.chance(0.7);
                    let width = rng.range(0.3, 0.9).min(g1 - g0 - 0.6);
                    let depth = rng.range(0.1, 0.5);
                    let mid = (g0 + g1) / 2.0;
                    let (a0, a1) = (mid - width / 2.0, mid + width / 2.0);
                    if !want || width < 0.3 || !free(wi, a0, a1, &taken) {
                        continue;
                    }
                    let reach = [a0 - 0.3, a1 + 0.3, mid];
                    let one_room = reach.iter().enumerate().all(|(k, &a)| {
                        let s = if k == 2 { depth + 0.5 } else { 0.05 };
                        plan.room_at(w.at(a, side * (w.t / 2.0 + s))) == Some(room)
                    });
                    if !one_room {
                        continue;
                    }
                    let face = side * w.t / 2.0;
                    taken.push((wi, a0, a1));
                    out.push(Placed {
                        solid: boxed(
                            w,
                            (a0, a1),
                            (face, face + side * depth),
                            (0.0, m.spaces[room].height),
                            Surface::Wall,
                        ),
                        wall: wi,
                        room,
                    });
                }
            }
        }
    }
    out
}

/// One wall face off its plane: the offset of its points along its normal is
/// `bow · (sin(π a / L) − 2/π) + wave · (sin(2π a / λ + φ) − mean) + lean · (z − h/2)`, zero
/// on average over the face.
#[derive(Debug, Clone, Copy)]
pub struct Face {
    pub wall: usize,
    pub axis: Axis,
    /// +1 the left face of `p0 → p1`, −1 the right.
    pub side: f64,
    pub height: f64,
    pub bow: f64,
    pub wave: f64,
    pub wavelength: f64,
    pub phase: f64,
    pub lean: f64,
}

impl Face {
    fn random(wall: usize, axis: Axis, side: f64, height: f64, rng: &mut Rng) -> Face {
        Face {
            wall,
            axis,
            side,
            height,
            bow: rng.range(-0.008, 0.008),
            wave: rng.range(0.0, 0.003),
            wavelength: rng.range(1.0, 3.0),
            phase: rng.range(0.0, std::f64::consts::TAU),
            lean: rng.range(-0.003, 0.003),
        }
    }

    /// The offset (m, along the face's outward normal into the room) at `a` along the wall and
    /// height `z`.
    pub fn offset(&self, a: f64, z: f64) -> f64 {
        use std::f64::consts::PI;
        let len = self.axis.len().max(1e-9);
        let a = a.clamp(0.0, len);
        let k = 2.0 * PI / self.wavelength;
        let wave_mean = (self.phase.cos() - (k * len + self.phase).cos()) / (k * len);
        self.bow * ((PI * a / len).sin() - 2.0 / PI)
            + self.wave * ((k * a + self.phase).sin() - wave_mean)
            + self.lean * (z - self.height / 2.0)
    }

    /// The point moved off plane, if it lies on this face (within 2 cm of it, along the wall).
    pub fn warp(&self, p: [f64; 3]) -> Option<[f64; 3]> {
        let (a, s) = self.axis.local([p[0], p[1]]);
        let face = self.side * self.axis.t / 2.0;
        if (s - face).abs() > 0.02 || a < -0.02 || a > self.axis.len() + 0.02 {
            return None;
        }
        let d = self.offset(a, p[2]) * self.side;
        let u = self.axis.u();
        Some([p[0] - u[1] * d, p[1] + u[0] * d, p[2]])
    }
}

/// Moves wall points onto their off-plane faces (the first face a point lies on).
pub fn warp(faces: &[Face], p: [f64; 3]) -> [f64; 3] {
    faces.iter().find_map(|f| f.warp(p)).unwrap_or(p)
}

/// `solids` with the `cuts` taken out of the walls among them.
pub fn cut_walls(solids: Vec<Solid>, cuts: &[Solid]) -> Vec<Solid> {
    if cuts.is_empty() {
        return solids;
    }
    let mut out = Vec::new();
    for s in solids {
        let mut pieces = vec![s];
        if s.surface == Surface::Wall {
            for c in cuts {
                pieces = pieces.into_iter().flat_map(|p| p.minus(c)).collect();
            }
        }
        out.extend(pieces);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn faces_are_off_plane_by_a_centimetre_at_most_and_zero_on_average() {
        let mut rng = Rng::new(4);
        let axis = Axis {
            p0: [0.0, 0.0],
            p1: [7.3, 0.0],
            t: 0.3,
        };
        for _ in 0..20 {
            let f = Face::random(0, axis, 1.0, 2.9, &mut rng);
            let (mut sum, mut n, mut most) = (0.0, 0.0, 0.0f64);
            for i in 0..=730 {
                for j in 0..=29 {
                    let d = f.offset(i as f64 * 0.01, j as f64 * 0.1);
                    sum += d;
                    n += 1.0;
                    most = most.max(d.abs());
                }
            }
            assert!((sum / n).abs() < 2e-4, "mean {}", sum / n);
            assert!(most > 0.0 && most < 0.02, "most {most}");
        }
    }

    #[test]
    fn a_cut_leaves_the_rest_of_the_box() {
        let s = Solid::aligned([0.0, 0.0, 0.0], [4.0, 0.3, 3.0], Surface::Wall);
        let c = Solid::aligned([1.0, -0.1, 2.7], [3.0, 0.1, 3.5], Surface::Wall);
        let parts = s.minus(&c);
        let vol = |b: &Solid| (0..3).map(|k| b.max[k] - b.min[k]).product::<f64>();
        let total: f64 = parts.iter().map(vol).sum();
        assert!(
            (total - (vol(&s) - 2.0 * 0.1 * 0.3)).abs() < 1e-9,
            "{total}"
        );
        // The same cut given in a turned frame with a square angle.
        let t = Solid {
            min: [-0.1, 1.0, 2.7],
            max: [0.1, 3.0, 3.5],
            surface: Surface::Wall,
            turn: Some(Turn {
                o: [0.0, 0.0],
                u: [0.0, -1.0],
            }),
        };
        let total: f64 = s.minus(&t).iter().map(vol).sum();
        assert!(
            (total - (vol(&s) - 2.0 * 0.1 * 0.3)).abs() < 1e-9,
            "{total}"
        );
    }

    use crate::{generate, Difficulty};
    use spacewise_cloud::Class;
    use spacewise_model::{Model, Wall};

    /// An easy building (no mislabels, no outliers, not turned) with `f` on.
    fn easy(seed: u64, f: impl Fn(&mut SynthOptions)) -> (SynthOptions, crate::Building) {
        let mut o = SynthOptions::for_difficulty(seed, Difficulty::Easy);
        o.points = 150_000;
        f(&mut o);
        let b = generate(&o);
        (o, b)
    }

    fn axis_of(w: &Wall) -> Axis {
        Axis {
            p0: w.axis[0],
            p1: w.axis[1],
            t: w.thickness,
        }
    }

    /// The side of wall `w` its room lies on at `a` along it (reference model).
    fn side_of(m: &Model, w: &Wall, a: f64) -> f64 {
        let ax = axis_of(w);
        let p = ax.at(a, ax.t / 2.0 + 0.05);
        if m.spaces.iter().any(|s| geom::contains(&s.polygon, p)) {
            1.0
        } else {
            -1.0
        }
    }

    #[test]
    fn the_recessed_plane_is_seen_between_sill_and_head_only() {
        for seed in [100, 103] {
            let (_, b) = easy(seed, |o| o.tall_windows = true);
            let m = &b.reference;
            let c = &b.cloud;
            let mut windows = 0;
            for o in m.openings.iter().filter(|o| o.kind == OpeningKind::Window) {
                let w = m.walls.iter().find(|w| w.id == o.wall).unwrap();
                let ax = axis_of(w);
                let side = side_of(m, w, o.offset);
                let h = m.spaces.iter().map(|s| s.height).fold(0.0, f64::max);
                assert!(
                    o.sill >= 0.6 - 1e-9 && o.sill <= 0.9 + 1e-9,
                    "sill {}",
                    o.sill
                );
                assert!(
                    o.sill + o.height > h - 0.7,
                    "head {} under {h}",
                    o.sill + o.height
                );
                // Points 0.07-0.15 m behind the room face, in front of the window's middle.
                let (mut wall, mut glass, mut beyond) = (0, 0, 0);
                for i in 0..c.len() {
                    let (a, s) = ax.local([c.x[i], c.y[i]]);
                    if (a - o.offset).abs() > o.width / 2.0 - 0.1 {
                        continue;
                    }
                    let depth = w.thickness / 2.0 - s * side;
                    if (0.07..0.16).contains(&depth) {
                        assert!(
                            c.z[i] > o.sill - 0.02 && c.z[i] < o.sill + o.height + 0.02,
                            "seed {seed} {}: a point on the recessed plane at z {}",
                            o.id,
                            c.z[i]
                        );
                        match c.class[i] {
                            Class::Wall => wall += 1,
                            _ => glass += 1,
                        }
                    } else if depth > 0.2 {
                        beyond += 1;
                    }
                }
                assert!(wall > 20, "seed {seed} {}: {wall} frame points", o.id);
                assert!(glass > 20, "seed {seed} {}: {glass} glass points", o.id);
                assert!(
                    beyond * 5 < wall + glass,
                    "{beyond} points beyond the glass"
                );
                windows += 1;
            }
            assert!(windows >= 2, "seed {seed}: {windows} windows");
            // Wall points 0.07-0.15 m behind a face only in front of a window.
            for i in (0..c.len()).filter(|&i| c.class[i] == Class::Wall) {
                for w in m
                    .walls
                    .iter()
                    .filter(|w| w.kind == spacewise_model::WallKind::Exterior)
                {
                    let ax = axis_of(w);
                    let (a, s) = ax.local([c.x[i], c.y[i]]);
                    if a < 0.5 || a > ax.len() - 0.5 {
                        continue;
                    }
                    let side = side_of(m, w, a);
                    let depth = w.thickness / 2.0 - s * side;
                    if (0.07..0.16).contains(&depth) {
                        let on = m
                            .openings
                            .iter()
                            .any(|o| o.wall == w.id && (a - o.offset).abs() < o.width / 2.0 + 0.03);
                        assert!(
                            on,
                            "seed {seed}: a recessed point on {} away from windows",
                            w.id
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn column_points_lie_in_their_boxes_and_columns_in_the_reference() {
        let (_, b) = easy(101, |o| o.columns = true);
        let m = &b.reference;
        let c = &b.cloud;
        assert!(m.columns.len() >= 4, "{} columns", m.columns.len());
        let near = |poly: &[[f64; 2]], p: [f64; 2], e: f64| {
            let (x0, x1) = poly
                .iter()
                .fold((f64::MAX, f64::MIN), |a, q| (a.0.min(q[0]), a.1.max(q[0])));
            let (y0, y1) = poly
                .iter()
                .fold((f64::MAX, f64::MIN), |a, q| (a.0.min(q[1]), a.1.max(q[1])));
            p[0] > x0 - e && p[0] < x1 + e && p[1] > y0 - e && p[1] < y1 + e
        };
        for col in &m.columns {
            assert!(
                spacewise_model::geom::area(&col.polygon) > 0.0,
                "counter-clockwise"
            );
            let (w, d) = (
                geom::dist(col.polygon[0], col.polygon[1]),
                geom::dist(col.polygon[1], col.polygon[2]),
            );
            assert!((0.1 - 1e-9..=0.9 + 1e-9).contains(&w.min(d)) && w.max(d) <= 0.9 + 1e-9);
            assert!(col.wall.is_some() && col.space.is_some());
        }
        let seen = m
            .columns
            .iter()
            .filter(|col| {
                (0..c.len()).any(|i| {
                    c.class[i] == Class::Wall && near(&col.polygon, [c.x[i], c.y[i]], 0.01)
                })
            })
            .count();
        assert!(
            seen * 10 >= m.columns.len() * 8,
            "{seen} of {} columns seen",
            m.columns.len()
        );
        // Every wall point more than 3 cm inside a room lies on a column's box.
        for i in (0..c.len()).filter(|&i| c.class[i] == Class::Wall) {
            let p = [c.x[i], c.y[i]];
            let inside = m.spaces.iter().any(|s| {
                let n = s.polygon.len();
                geom::contains(&s.polygon, p)
                    && (0..n).all(|k| {
                        let w = Axis {
                            p0: s.polygon[k],
                            p1: s.polygon[(k + 1) % n],
                            t: 0.0,
                        };
                        let (a, d) = w.local(p);
                        d.abs() > 0.03 || a < -0.03 || a > w.len() + 0.03
                    })
            });
            if inside {
                assert!(
                    m.columns.iter().any(|col| near(&col.polygon, p, 0.03)),
                    "a wall point at {p:?} in a room, on no column"
                );
            }
        }
    }

    #[test]
    fn open_leaves_are_clutter_in_front_of_the_gap() {
        let (_, b) = easy(102, |o| o.open_doors = true);
        let m = &b.reference;
        let c = &b.cloud;
        let mut doors = 0;
        for o in m
            .openings
            .iter()
            .filter(|o| o.kind == OpeningKind::Door && o.width <= 1.2)
        {
            let w = m.walls.iter().find(|w| w.id == o.wall).unwrap();
            let ax = axis_of(w);
            let (mut leaf, mut in_gap) = (0, 0);
            for i in 0..c.len() {
                let (a, s) = ax.local([c.x[i], c.y[i]]);
                let out = s.abs() - w.thickness / 2.0;
                let z = c.z[i];
                if (a - o.offset).abs() < o.width / 2.0 + 0.15
                    && (0.1..0.95).contains(&out)
                    && z > 0.2
                    && z < 1.9
                {
                    assert_eq!(b.surface[i], Class::Clutter, "the leaf's surface");
                    if c.class[i] == Class::Clutter {
                        leaf += 1;
                    }
                }
                if (a - o.offset).abs() < o.width / 2.0 - 0.05
                    && out < -0.01
                    && z > 0.1
                    && z < o.height - 0.1
                {
                    in_gap += 1;
                }
            }
            assert!(leaf > 10, "{}: {leaf} leaf points", o.id);
            assert_eq!(in_gap, 0, "{}: the gap stays open", o.id);
            doors += 1;
        }
        assert!(doors >= 3);
    }

    #[test]
    fn bands_stand_in_the_top_of_window_walls_only() {
        let (_, b) = easy(104, |o| o.bands = true);
        let (_, plain) = easy(104, |_| {});
        let m = &b.reference;
        assert_eq!(m, &plain.reference, "bands leave the reference alone");
        let c = &b.cloud;
        let mut band = 0;
        for i in (0..c.len()).filter(|&i| c.class[i] == Class::Wall) {
            for w in m.walls.iter().filter(|w| {
                m.openings
                    .iter()
                    .any(|o| o.wall == w.id && o.kind == OpeningKind::Window)
            }) {
                let ax = axis_of(w);
                let (a, s) = ax.local([c.x[i], c.y[i]]);
                if a < 0.6 || a > ax.len() - 0.6 {
                    continue;
                }
                let off = (s.abs() - w.thickness / 2.0).abs();
                let on_other = m.walls.iter().any(|v| {
                    let (va, vs) = axis_of(v).local([c.x[i], c.y[i]]);
                    v.id != w.id
                        && vs.abs() < v.thickness / 2.0 + 0.02
                        && va > -v.thickness
                        && va < v.length() + v.thickness
                });
                if !on_other && (0.045..0.2).contains(&off) && s.abs() < w.thickness / 2.0 + 0.2 {
                    let near_window = m
                        .openings
                        .iter()
                        .any(|o| o.wall == w.id && (a - o.offset).abs() < o.width / 2.0 + 0.05);
                    if !near_window {
                        let h = m.spaces.iter().map(|s| s.height).fold(0.0, f64::max);
                        assert!(c.z[i] > h - 0.36 - 0.45, "a band point at z {}", c.z[i]);
                        band += 1;
                    }
                }
            }
        }
        assert!(band > 50, "{band} band points");
    }

    #[test]
    fn off_plane_faces_move_points_by_a_centimetre_at_most() {
        let (_, b) = easy(105, |o| o.off_plane = true);
        let (_, plain) = easy(105, |_| {});
        assert_eq!(b.reference, plain.reference);
        assert_eq!(b.cloud.len(), plain.cloud.len());
        let moved: Vec<f64> = (0..b.cloud.len())
            .map(|i| (b.cloud.x[i] - plain.cloud.x[i]).hypot(b.cloud.y[i] - plain.cloud.y[i]))
            .collect();
        assert!(moved.iter().all(|d| *d < 0.02));
        assert!(moved.iter().filter(|d| **d > 0.003).count() > b.cloud.len() / 20);
    }

    #[test]
    fn real_features_are_deterministic_and_the_reference_is_the_plans() {
        let mut o = SynthOptions::for_difficulty(7, Difficulty::Medium).with_real_features();
        o.points = 40_000;
        let (a, b) = (generate(&o), generate(&o));
        assert_eq!(a.cloud.x, b.cloud.x);
        assert_eq!(a.cloud.class, b.cloud.class);
        assert_eq!(a.reference, b.reference);
        assert_eq!(crate::reference(&o), a.reference);
        assert!(!a.reference.columns.is_empty());
        a.reference.validate().unwrap();
        o.layout = crate::LayoutKind::Angled;
        let g = generate(&o);
        assert_eq!(crate::reference(&o), g.reference);
        g.reference.validate().unwrap();
    }
}
