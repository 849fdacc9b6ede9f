//! Scanning like a terrestrial laser scanner.
//!
//! Each scanner position casts rays in directions spread evenly over the sphere (so density
//! falls off with range squared and with the cosine of the incidence angle), keeps the first hit
//! against wall boxes (with their door and window holes), furniture boxes, the floor and the
//! rooms' ceilings, adds range noise along the ray, and drops weak grazing returns. A point's
//! space label is the room of the scanner that saw it, so labels leak through doors as in real
//! data sets.

use crate::layout::Layout;
use crate::rng::Rng;
use crate::SynthOptions;
use spacewise_geometry::Rect;

/// What a ray hit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Surface {
    Wall,
    Floor,
    Ceiling,
    /// Furniture; `near_wall` for cabinets standing against a wall.
    Furniture {
        near_wall: bool,
    },
    /// Window glass: returns [`GLASS_RETURN`] of the rays that reach it and lets the rest
    /// pass (annotated as clutter, as the S3DIS annotators label windows).
    Glass,
}

/// Share of the rays reaching a pane of glass that return from it (the rest pass through).
pub const GLASS_RETURN: f64 = 0.25;

/// A solid box: axis-aligned, or in the plan frame `turn` (its x along `u` from `o`, its y
/// along `u` turned counter-clockwise), `min` and `max` then in that frame.
#[derive(Debug, Clone, Copy)]
pub struct Solid {
    pub min: [f64; 3],
    pub max: [f64; 3],
    pub surface: Surface,
    pub turn: Option<Turn>,
}

/// A plan frame: origin and unit x axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Turn {
    pub o: [f64; 2],
    pub u: [f64; 2],
}

impl Turn {
    /// A point of the plan in this frame.
    pub fn local(&self, p: [f64; 2]) -> [f64; 2] {
        let d = [p[0] - self.o[0], p[1] - self.o[1]];
        [
            d[0] * self.u[0] + d[1] * self.u[1],
            -d[0] * self.u[1] + d[1] * self.u[0],
        ]
    }

    /// A direction of the plan in this frame.
    pub fn local_dir(&self, d: [f64; 2]) -> [f64; 2] {
        [
            d[0] * self.u[0] + d[1] * self.u[1],
            -d[0] * self.u[1] + d[1] * self.u[0],
        ]
    }
}

impl Solid {
    /// An axis-aligned box.
    pub fn aligned(min: [f64; 3], max: [f64; 3], surface: Surface) -> Solid {
        Solid {
            min,
            max,
            surface,
            turn: None,
        }
    }

    /// The same box axis-aligned where its frame is turned by a multiple of 90° (cheaper to
    /// cast rays against); otherwise itself.
    pub fn aligned_if_square(self) -> Solid {
        let whole = Turn {
            o: [0.0, 0.0],
            u: [1.0, 0.0],
        };
        match self.in_frame(&whole) {
            Some((min, max)) if self.turn.is_some() => Solid::aligned(min, max, self.surface),
            _ => self,
        }
    }

    /// The box's bounds in the frame `f` (`None` where its own frame is not turned from `f` by a
    /// multiple of 90°, so that the bounds would not be the box).
    fn in_frame(&self, f: &Turn) -> Option<([f64; 3], [f64; 3])> {
        let own = self.turn.unwrap_or(Turn {
            o: [0.0, 0.0],
            u: [1.0, 0.0],
        });
        let cos = own.u[0] * f.u[0] + own.u[1] * f.u[1];
        let sin = own.u[0] * f.u[1] - own.u[1] * f.u[0];
        if cos.abs() > 1e-9 && sin.abs() > 1e-9 {
            return None;
        }
        let (mut min, mut max) = (self.min, self.max);
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for (x, y) in [
            (self.min[0], self.min[1]),
            (self.max[0], self.min[1]),
            (self.min[0], self.max[1]),
            (self.max[0], self.max[1]),
        ] {
            let p = [
                own.o[0] + own.u[0] * x - own.u[1] * y,
                own.o[1] + own.u[1] * x + own.u[0] * y,
            ];
            let q = f.local(p);
            for k in 0..2 {
                // Snap the rounding of a quarter turn (1e-16) away.
                let v = (q[k] * 1e9).round() / 1e9;
                lo[k] = lo[k].min(v);
                hi[k] = hi[k].max(v);
            }
        }
        min[..2].copy_from_slice(&lo);
        max[..2].copy_from_slice(&hi);
        Some((min, max))
    }

    /// This box less `cut` (in this box's frame; a cut turned from it by other than a multiple
    /// of 90° cuts nothing): up to six boxes.
    pub fn minus(&self, cut: &Solid) -> Vec<Solid> {
        let frame = self.turn.unwrap_or(Turn {
            o: [0.0, 0.0],
            u: [1.0, 0.0],
        });
        let Some((cmin, cmax)) = cut.in_frame(&frame) else {
            return vec![*self];
        };
        if (0..3).any(|k| cmin[k] >= self.max[k] || cmax[k] <= self.min[k]) {
            return vec![*self];
        }
        let mut out = Vec::new();
        let mut rest = *self;
        for k in 0..3 {
            if cmin[k] > rest.min[k] {
                let mut below = rest;
                below.max[k] = cmin[k];
                out.push(below);
                rest.min[k] = cmin[k];
            }
            if cmax[k] < rest.max[k] {
                let mut above = rest;
                above.min[k] = cmax[k];
                out.push(above);
                rest.max[k] = cmax[k];
            }
        }
        out
    }
}

/// What the scanner needs of a floor plan besides its solids: where the floor is, and the
/// room (with its ceiling height) above a plan point.
pub trait Plan: Sync {
    fn on_floor(&self, p: [f64; 2]) -> bool;
    fn room_at(&self, p: [f64; 2]) -> Option<usize>;
    fn room_height(&self, room: usize) -> f64;
}

impl Plan for Layout {
    fn on_floor(&self, p: [f64; 2]) -> bool {
        self.outline.contains(p)
    }
    fn room_at(&self, p: [f64; 2]) -> Option<usize> {
        Layout::room_at(self, p)
    }
    fn room_height(&self, room: usize) -> f64 {
        self.rooms[room].height
    }
}

/// One simulated return.
#[derive(Debug, Clone, Copy)]
pub struct Hit {
    pub p: [f64; 3],
    pub surface: Surface,
    /// Room of the scanner.
    pub room: usize,
}

/// A scanner station.
#[derive(Debug, Clone, Copy)]
pub struct Station {
    pub p: [f64; 3],
    pub room: usize,
    pub rays: usize,
}

/// Wall boxes with openings cut out.
pub fn wall_solids(l: &Layout) -> Vec<Solid> {
    let mut out = Vec::new();
    for (wi, w) in l.walls.iter().enumerate() {
        let b = l.wall_box(w);
        let h = l.wall_height(w);
        let (lo, hi) = if w.horizontal {
            (b.x0, b.x1)
        } else {
            (b.y0, b.y1)
        };
        let mut ops: Vec<_> = l.openings.iter().filter(|o| o.wall == wi).collect();
        ops.sort_by(|a, b| a.centre.total_cmp(&b.centre));
        let mut solid = |a0: f64, a1: f64, z0: f64, z1: f64| {
            if a1 - a0 < 1e-6 || z1 - z0 < 1e-6 {
                return;
            }
            let (min, max) = if w.horizontal {
                ([a0, b.y0, z0], [a1, b.y1, z1])
            } else {
                ([b.x0, a0, z0], [b.x1, a1, z1])
            };
            out.push(Solid::aligned(min, max, Surface::Wall));
        };
        let mut at = lo;
        for o in ops {
            let (o0, o1) = (o.centre - o.width / 2.0, o.centre + o.width / 2.0);
            solid(at, o0, 0.0, h);
            solid(o0, o1, 0.0, o.z0);
            solid(o0, o1, o.z1, h);
            at = o1;
        }
        solid(at, hi, 0.0, h);
    }
    out
}

/// The free rectangle of each leaf (leaf minus half the walls on its sides).
fn leaf_inner(l: &Layout, k: usize) -> Rect {
    let r = l.leaves[k];
    let half = |horizontal: bool, c: f64, a0: f64, a1: f64| {
        l.walls
            .iter()
            .filter(|w| {
                w.horizontal == horizontal && (w.c - c).abs() < 1e-9 && w.a0 < a1 && w.a1 > a0
            })
            .map(|w| w.t / 2.0)
            .fold(0.0, f64::max)
    };
    Rect {
        x0: r.x0 + half(false, r.x0, r.y0, r.y1),
        x1: r.x1 - half(false, r.x1, r.y0, r.y1),
        y0: r.y0 + half(true, r.y0, r.x0, r.x1),
        y1: r.y1 - half(true, r.y1, r.x0, r.x1),
    }
}

/// Scanner stations and furniture for every room.
pub fn furnish(l: &Layout, opts: &SynthOptions, rng: &mut Rng) -> (Vec<Station>, Vec<Solid>) {
    let mut stations = Vec::new();
    let mut furniture = Vec::new();
    let total_area: f64 = l.leaves.iter().map(|r| r.area()).sum();
    for (ri, room) in l.rooms.iter().enumerate() {
        for (li, &k) in room.leaves.iter().enumerate() {
            let inner = leaf_inner(l, k);
            let per = if li == 0 || inner.area() > 6.0 { 1 } else { 0 };
            let extra = if inner.area() > 35.0 && opts.stations_per_room > 1 {
                1
            } else {
                0
            };
            let mut mine = Vec::new();
            for s in 0..(per + extra) {
                let mx = (inner.w() / 2.0 - 0.8).max(0.0) * 0.6;
                let my = (inner.h() / 2.0 - 0.8).max(0.0) * 0.6;
                let cx = if extra == 1 {
                    inner.x0 + inner.w() * (0.3 + 0.4 * s as f64)
                } else {
                    (inner.x0 + inner.x1) / 2.0 + rng.range(-mx, mx)
                };
                let cy = (inner.y0 + inner.y1) / 2.0 + rng.range(-my, my);
                let p = [cx, cy, rng.range(1.3, 1.7)];
                mine.push(p);
                let rays =
                    (opts.points as f64 * inner.area() / total_area / (per + extra) as f64 / 0.73)
                        as usize;
                stations.push(Station {
                    p,
                    room: ri,
                    rays: rays.max(2000),
                });
            }
            if !opts.clutter || room.corridor {
                continue;
            }
            let n = ((inner.area() / 8.0).ceil() as usize).clamp(1, 5);
            for _ in 0..n {
                for _attempt in 0..8 {
                    let cabinet = rng.chance(0.5);
                    let (w, d, h) = if cabinet {
                        (
                            rng.range(0.8, 2.0),
                            rng.range(0.4, 0.6),
                            rng.range(1.7, 2.1),
                        )
                    } else {
                        (
                            rng.range(0.8, 1.6),
                            rng.range(0.6, 0.8),
                            rng.range(0.72, 0.76),
                        )
                    };
                    let gap = 0.03;
                    let b = if cabinet {
                        match rng.int(0, 3) {
                            0 => Rect::at(
                                rng.range(inner.x0, (inner.x1 - w).max(inner.x0)),
                                inner.y0 + gap,
                                w,
                                d,
                            ),
                            1 => Rect::at(
                                rng.range(inner.x0, (inner.x1 - w).max(inner.x0)),
                                inner.y1 - gap - d,
                                w,
                                d,
                            ),
                            2 => Rect::at(
                                inner.x0 + gap,
                                rng.range(inner.y0, (inner.y1 - w).max(inner.y0)),
                                d,
                                w,
                            ),
                            _ => Rect::at(
                                inner.x1 - gap - d,
                                rng.range(inner.y0, (inner.y1 - w).max(inner.y0)),
                                d,
                                w,
                            ),
                        }
                    } else {
                        Rect::at(
                            rng.range(inner.x0 + 0.5, (inner.x1 - 0.5 - w).max(inner.x0 + 0.5)),
                            rng.range(inner.y0 + 0.5, (inner.y1 - 0.5 - d).max(inner.y0 + 0.5)),
                            w,
                            d,
                        )
                    };
                    let clear = |p: &[f64; 3]| {
                        p[0] < b.x0 - 0.6
                            || p[0] > b.x1 + 0.6
                            || p[1] < b.y0 - 0.6
                            || p[1] > b.y1 + 0.6
                    };
                    let fits = b.x0 >= inner.x0
                        && b.x1 <= inner.x1
                        && b.y0 >= inner.y0
                        && b.y1 <= inner.y1;
                    let doors_clear = l.openings.iter().filter(|o| o.door).all(|o| {
                        let w = &l.walls[o.wall];
                        let door = if w.horizontal {
                            Rect {
                                x0: o.centre - o.width / 2.0 - 0.3,
                                x1: o.centre + o.width / 2.0 + 0.3,
                                y0: w.c - 1.2,
                                y1: w.c + 1.2,
                            }
                        } else {
                            Rect {
                                y0: o.centre - o.width / 2.0 - 0.3,
                                y1: o.centre + o.width / 2.0 + 0.3,
                                x0: w.c - 1.2,
                                x1: w.c + 1.2,
                            }
                        };
                        door.overlap(&b) == 0.0
                    });
                    // Cupboards stand in front of a window only where the seed allows it
                    // (`window_furniture` of the windows).
                    let windows_clear =
                        !cabinet
                            || l.openings.iter().enumerate().filter(|(_, o)| !o.door).all(
                                |(k, o)| {
                                    let w = &l.walls[o.wall];
                                    let zone = Rect::band(
                                        w.horizontal,
                                        o.centre - o.width / 2.0 - 0.1,
                                        o.centre + o.width / 2.0 + 0.1,
                                        w.c - 0.8,
                                        w.c + 0.8,
                                    );
                                    zone.overlap(&b) == 0.0
                                        || rng
                                            .fork(0x5717_0000 + k as u64)
                                            .chance(opts.window_furniture)
                                },
                            );
                    let free = furniture.iter().all(|f: &Solid| {
                        Rect {
                            x0: f.min[0],
                            y0: f.min[1],
                            x1: f.max[0],
                            y1: f.max[1],
                        }
                        .overlap(&b)
                            == 0.0
                    });
                    if fits && doors_clear && windows_clear && free && mine.iter().all(clear) {
                        let f = Surface::Furniture { near_wall: cabinet };
                        if cabinet {
                            furniture.push(Solid::aligned([b.x0, b.y0, 0.0], [b.x1, b.y1, h], f));
                        } else {
                            // A table: a top and four legs, so the floor beneath stays visible.
                            furniture.push(Solid::aligned(
                                [b.x0, b.y0, h - 0.04],
                                [b.x1, b.y1, h],
                                f,
                            ));
                            for (lx, ly) in [
                                (b.x0, b.y0),
                                (b.x1 - 0.05, b.y0),
                                (b.x0, b.y1 - 0.05),
                                (b.x1 - 0.05, b.y1 - 0.05),
                            ] {
                                furniture.push(Solid::aligned(
                                    [lx, ly, 0.0],
                                    [lx + 0.05, ly + 0.05, h - 0.04],
                                    f,
                                ));
                            }
                        }
                        break;
                    }
                }
            }
        }
    }
    (stations, furniture)
}

/// Ray against a solid: entry distance and the cosine of the incidence on the face hit.
fn ray_solid(o: [f64; 3], d: [f64; 3], inv: [f64; 3], b: &Solid) -> Option<(f64, f64)> {
    match &b.turn {
        None => ray_box(o, inv, b).map(|(t, axis)| (t, d[axis].abs())),
        Some(f) => {
            let lo = f.local([o[0], o[1]]);
            let ld = f.local_dir([d[0], d[1]]);
            let lo = [lo[0], lo[1], o[2]];
            let ld = [ld[0], ld[1], d[2]];
            let linv = [1.0 / ld[0], 1.0 / ld[1], 1.0 / ld[2]];
            ray_box(lo, linv, b).map(|(t, axis)| (t, ld[axis].abs()))
        }
    }
}

/// Ray against box (slab test): entry distance and the axis of the face hit.
fn ray_box(o: [f64; 3], inv: [f64; 3], b: &Solid) -> Option<(f64, usize)> {
    let mut t0 = 0.0f64;
    let mut t1 = f64::INFINITY;
    let mut axis = 0;
    for k in 0..3 {
        let mut a = (b.min[k] - o[k]) * inv[k];
        let mut c = (b.max[k] - o[k]) * inv[k];
        if a > c {
            std::mem::swap(&mut a, &mut c);
        }
        if a.is_nan() || c.is_nan() {
            if o[k] < b.min[k] || o[k] > b.max[k] {
                return None;
            }
            continue;
        }
        if a > t0 {
            t0 = a;
            axis = k;
        }
        t1 = t1.min(c);
        if t0 > t1 {
            return None;
        }
    }
    (t0 > 1e-9).then_some((t0, axis))
}

/// Casts the rays of one station; `heights` are the plan's distinct ceiling heights.
pub fn scan_station(
    l: &dyn Plan,
    heights: &[f64],
    solids: &[Solid],
    st: &Station,
    opts: &SynthOptions,
    mut rng: Rng,
) -> Vec<Hit> {
    let mut out = Vec::with_capacity(st.rays);
    for _ in 0..st.rays {
        // Uniform on the sphere, without the cone below the tripod.
        let z = rng.range(-0.96, 1.0);
        let phi = rng.range(0.0, std::f64::consts::TAU);
        let r = (1.0 - z * z).sqrt();
        let d = [r * phi.cos(), r * phi.sin(), z];
        let inv = [1.0 / d[0], 1.0 / d[1], 1.0 / d[2]];
        let o = st.p;
        let mut best: Option<(f64, Surface, f64)> = None;
        let mut consider = |t: f64, s: Surface, cos: f64| {
            if best.is_none_or(|b| t < b.0) {
                best = Some((t, s, cos));
            }
        };
        for b in solids {
            if let Some((t, cos)) = ray_solid(o, d, inv, b) {
                // Glass draws only where a ray meets it, so a plan without glass scans as before.
                if b.surface == Surface::Glass && !rng.chance(GLASS_RETURN) {
                    continue;
                }
                consider(t, b.surface, cos);
            }
        }
        if d[2] < 0.0 {
            let t = -o[2] / d[2];
            let p = [o[0] + t * d[0], o[1] + t * d[1]];
            if l.on_floor(p) {
                consider(t, Surface::Floor, -d[2]);
            }
        } else if d[2] > 0.0 {
            for &h in heights {
                let t = (h - o[2]) / d[2];
                let p = [o[0] + t * d[0], o[1] + t * d[1]];
                if let Some(room) = l.room_at(p) {
                    if (l.room_height(room) - h).abs() < 1e-9 {
                        consider(t, Surface::Ceiling, d[2]);
                        break;
                    }
                }
            }
        }
        let Some((t, surface, cos)) = best else {
            continue;
        };
        if t > 40.0 || !rng.chance(0.3 + 0.7 * cos) {
            continue;
        }
        let t = t + opts.noise * (1.0 + t / 20.0) * rng.normal();
        out.push(Hit {
            p: [o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2]],
            surface,
            room: st.room,
        });
    }
    out
}
