//! Buildings of several storeys: `spacewise synth --storeys N`.
//!
//! Storey `k` is the building [`crate::generate`] makes for the seed `seed + 1000 k` (so the
//! lowest storey is the one-storey building of the same seed, and the plans, footprints,
//! storey heights and false ceilings differ from storey to storey), scanned on its own from
//! its own stations, and stacked: its floor lies a slab (0.20–0.40 m, drawn from the seed)
//! above the ceiling of the storey below. Its space labels are `100 k + 1`, `100 k + 2`, ...
//! (the lowest storey keeps 1, 2, ...). A staircase rises from each storey to the next, as
//! clutter points on its treads and risers. The reference model holds the storeys, every
//! element naming its storey, and the slabs (floor slabs on each storey's footprint as its
//! plan has it, out to the exterior walls' outer faces, with the slab thicknesses, measured
//! above the lowest; a roof slab over the top storey). Nothing of the reconstruction is used:
//! a reference is not computed by the code it checks.

use crate::rng::Rng;
use crate::{generate_with_footprint, Building, SynthOptions};
use spacewise_cloud::{Adjacency, Class, PointCloud, NO_SPACE};
use spacewise_model::geom::Frame;
use spacewise_model::{Label, Model, Slab, SlabKind, Source, Storey};
use std::collections::BTreeMap;

/// Thickness of the slab the reference gives where the scan cannot measure one (the ground
/// floor's, the roof's): the reconstruction's default `storeys.slab_thickness`.
pub const ASSUMED_SLAB: f64 = 0.25;

/// The heights of a stacked building.
#[derive(Debug, Clone, PartialEq)]
pub struct Stack {
    /// Each storey's floor (m, world) and clear height.
    pub storeys: Vec<(f64, f64)>,
    /// The slab between storey `k` and `k + 1`.
    pub slabs: Vec<f64>,
}

/// A building of `storeys` storeys (1 gives [`generate`]'s building).
pub fn generate_storeys(opts: &SynthOptions, storeys: usize) -> (Building, Stack) {
    let n = storeys.max(1);
    let mut rng = Rng::new(opts.seed ^ 0x0051_07E7);
    let mut parts = Vec::new();
    let mut stack = Stack {
        storeys: Vec::new(),
        slabs: Vec::new(),
    };
    let mut z = opts.offset[2];
    for k in 0..n {
        let mut o = opts.clone();
        o.seed = opts.seed + 1000 * k as u64;
        o.offset[2] = z;
        let (b, footprint) = generate_with_footprint(&o);
        let h = b
            .reference
            .spaces
            .iter()
            .map(|s| s.height)
            .fold(0.0, f64::max);
        stack.storeys.push((z, h));
        parts.push((b, o, footprint));
        if k + 1 < n {
            let t = (rng.range(0.20, 0.40) * 100.0).round() / 100.0;
            stack.slabs.push(t);
            z += h + t;
        }
    }
    if n == 1 {
        return (parts.pop().unwrap().0, stack);
    }
    (stacked(parts, &stack, &mut rng), stack)
}

/// The storeys' buildings as one: labels renumbered per storey, stairs added, the reference
/// joined with its storeys and slabs.
fn stacked(
    parts: Vec<(Building, SynthOptions, Vec<[f64; 2]>)>,
    stack: &Stack,
    rng: &mut Rng,
) -> Building {
    let mut cloud = PointCloud::default();
    let mut seen_from = Vec::new();
    let (mut stations, mut station_of, mut surface) = (Vec::new(), Vec::new(), Vec::new());
    let mut models = Vec::new();
    let mut footprints = Vec::new();
    let mut adjacency = Adjacency::default();
    let mut rooms = 0u32;
    let n = parts.len();
    for (k, (b, o, footprint)) in parts.into_iter().enumerate() {
        let relabel = |l: &Label| match l {
            Label::Int(v) if k > 0 => Label::Int(100 * k as i64 + v),
            other => other.clone(),
        };
        let map: Vec<u32> = b
            .cloud
            .labels
            .iter()
            .map(|l| cloud.labels.intern(relabel(l)))
            .collect();
        for i in 0..b.cloud.len() {
            let s = b.cloud.space[i];
            let s = if s == NO_SPACE {
                NO_SPACE
            } else {
                map[s as usize]
            };
            cloud.push(
                [b.cloud.x[i], b.cloud.y[i], b.cloud.z[i]],
                b.cloud.class[i],
                s,
            );
            seen_from.push(b.seen_from[i] + rooms);
            station_of.push(b.station_of[i] + stations.len() as u32);
            surface.push(b.surface[i]);
        }
        let first_station = stations.len() as u32;
        stations.extend(b.stations.iter().copied());
        let mut reference = b.reference;
        for s in &mut reference.spaces {
            s.source_label = relabel(&s.source_label);
        }
        for p in &mut reference.adjacency {
            *p = [relabel(&p[0]), relabel(&p[1])];
        }
        let base = adjacency.labels.len();
        adjacency
            .labels
            .extend(b.adjacency.labels.iter().map(relabel));
        adjacency
            .pairs
            .extend(b.adjacency.pairs.iter().map(|&(a, c)| (a + base, c + base)));
        if k + 1 < n {
            let (z0, _) = stack.storeys[k];
            let z1 = stack.storeys[k + 1].0;
            let frame = Frame {
                origin: [o.offset[0], o.offset[1]],
                angle: o.rotation_deg.to_radians(),
            };
            let room = stairs(&mut cloud, &reference, &frame, z0, z1, o.noise, rng);
            seen_from.extend(std::iter::repeat_n(
                rooms + room,
                cloud.len() - seen_from.len(),
            ));
            // The stairs: clutter, seen from the storey's first station.
            station_of.resize(cloud.len(), first_station);
            surface.resize(cloud.len(), spacewise_cloud::Class::Clutter);
        }
        rooms += reference.spaces.len() as u32;
        models.push(reference);
        footprints.push(footprint);
    }
    Building {
        cloud,
        reference: join(models, &footprints, stack),
        adjacency,
        seen_from,
        stations,
        station_of,
        surface,
    }
}

/// A straight flight of stairs from `z0` to `z1` in the largest rectangular room of
/// `reference`, along its longer side, as clutter points on the treads and risers; returns
/// that room's index.
fn stairs(
    cloud: &mut PointCloud,
    reference: &Model,
    frame: &Frame,
    z0: f64,
    z1: f64,
    noise: f64,
    rng: &mut Rng,
) -> u32 {
    let Some((k, s)) = reference
        .spaces
        .iter()
        .enumerate()
        .filter(|(_, s)| s.polygon.len() == 4)
        .max_by(|a, b| a.1.area.total_cmp(&b.1.area).then(b.0.cmp(&a.0)))
    else {
        return 0;
    };
    let local: Vec<[f64; 2]> = s.polygon.iter().map(|p| frame.to_local(*p)).collect();
    let (lo, hi) = local
        .iter()
        .fold(([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]), |(a, b), p| {
            (
                [a[0].min(p[0]), a[1].min(p[1])],
                [b[0].max(p[0]), b[1].max(p[1])],
            )
        });
    let along_x = hi[0] - lo[0] >= hi[1] - lo[1];
    let (len, wid) = if along_x {
        (hi[0] - lo[0], hi[1] - lo[1])
    } else {
        (hi[1] - lo[1], hi[0] - lo[0])
    };
    let rise = z1 - z0;
    let steps = (rise / 0.18).ceil().max(1.0) as usize;
    let going = (0.28f64).min(0.8 * len / steps as f64);
    let width = (1.0f64).min(0.5 * wid);
    // Against the room's first long side, from its middle.
    let start = (len - going * steps as f64) / 2.0;
    let side = 0.05;
    let put = |a: f64, c: f64, z: f64, cloud: &mut PointCloud, rng: &mut Rng| {
        let (x, y) = if along_x {
            (lo[0] + a, lo[1] + c)
        } else {
            (lo[0] + c, lo[1] + a)
        };
        let w = frame.to_world([x, y]);
        cloud.push(
            [w[0], w[1], z + noise * rng.normal()],
            Class::Clutter,
            NO_SPACE,
        );
    };
    let d = 0.05;
    for i in 0..steps {
        let a0 = start + going * i as f64;
        let zt = z0 + rise * (i + 1) as f64 / steps as f64;
        let mut c = side;
        while c < side + width {
            let mut a = a0;
            while a < a0 + going {
                put(a, c, zt, cloud, rng);
                a += d;
            }
            let mut z = zt - rise / steps as f64;
            while z < zt {
                put(a0, c, z, cloud, rng);
                z += d;
            }
            c += d;
        }
    }
    k as u32
}

/// The storeys' reference models as one: ids numbered on, storeys and slabs (on each storey's
/// `footprints`) added.
fn join(models: Vec<Model>, footprints: &[Vec<[f64; 2]>], stack: &Stack) -> Model {
    let mut out = Model::default();
    let n = models.len();
    for (k, m) in models.into_iter().enumerate() {
        let name = Storey::name_of(k);
        let (ns, nw, no, nc) = (
            out.spaces.len(),
            out.walls.len(),
            out.openings.len(),
            out.columns.len(),
        );
        let ids = |p: &str, ids: Vec<&String>, base: usize| -> BTreeMap<String, String> {
            ids.into_iter()
                .enumerate()
                .map(|(i, id)| (id.clone(), format!("{p}{}", base + i + 1)))
                .collect()
        };
        let smap = ids("S", m.spaces.iter().map(|s| &s.id).collect(), ns);
        let wmap = ids("W", m.walls.iter().map(|w| &w.id).collect(), nw);
        let omap = ids("O", m.openings.iter().map(|o| &o.id).collect(), no);
        let get = |map: &BTreeMap<String, String>, id: &String| {
            map.get(id).cloned().unwrap_or_else(|| id.clone())
        };
        let (z, h) = stack.storeys[k];
        out.storeys.push(Storey {
            index: k,
            name: name.clone(),
            elevation: z,
            height: h,
        });
        let outline = std::slice::from_ref(&footprints[k]);
        let (t, src) = match k.checked_sub(1) {
            Some(b) => (stack.slabs[b], Source::Measured),
            None => (ASSUMED_SLAB, Source::Assumed),
        };
        for poly in outline {
            out.slabs.push(Slab {
                id: String::new(),
                kind: SlabKind::Floor,
                storey: name.clone(),
                polygon: poly.clone(),
                top: z,
                thickness: t,
                thickness_source: src,
            });
        }
        if k + 1 == n {
            for poly in outline {
                out.slabs.push(Slab {
                    id: String::new(),
                    kind: SlabKind::Roof,
                    storey: name.clone(),
                    polygon: poly.clone(),
                    top: z + h + ASSUMED_SLAB,
                    thickness: ASSUMED_SLAB,
                    thickness_source: Source::Assumed,
                });
            }
        }
        for mut s in m.spaces {
            s.id = get(&smap, &s.id);
            s.storey = Some(name.clone());
            out.spaces.push(s);
        }
        for mut w in m.walls {
            w.id = get(&wmap, &w.id);
            w.spaces = w.spaces.iter().map(|s| get(&smap, s)).collect();
            w.storey = Some(name.clone());
            out.walls.push(w);
        }
        for mut o in m.openings {
            o.id = get(&omap, &o.id);
            o.wall = get(&wmap, &o.wall);
            o.spaces = o.spaces.iter().map(|s| get(&smap, s)).collect();
            o.storey = Some(name.clone());
            out.openings.push(o);
        }
        for (i, mut c) in m.columns.into_iter().enumerate() {
            c.id = format!("C{}", nc + i + 1);
            c.wall = c.wall.map(|w| get(&wmap, &w));
            c.space = c.space.map(|s| get(&smap, &s));
            c.storey = Some(name.clone());
            out.columns.push(c);
        }
        out.adjacency.extend(m.adjacency);
        for mut c in m.connectivity {
            c.door = get(&omap, &c.door);
            c.spaces = c.spaces.iter().map(|s| get(&smap, s)).collect();
            out.connectivity.push(c);
        }
    }
    for (i, s) in out.slabs.iter_mut().enumerate() {
        s.id = format!("F{}", i + 1);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{generate, LayoutKind};
    use spacewise_model::geom;

    /// The distance from `p` to the nearest edge of `poly`.
    fn to_boundary(poly: &[[f64; 2]], p: [f64; 2]) -> f64 {
        (0..poly.len())
            .map(|i| {
                let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
                let (d, e) = ([b[0] - a[0], b[1] - a[1]], [p[0] - a[0], p[1] - a[1]]);
                let t = ((e[0] * d[0] + e[1] * d[1]) / (d[0] * d[0] + d[1] * d[1])).clamp(0.0, 1.0);
                geom::dist(p, [a[0] + d[0] * t, a[1] + d[1] * t])
            })
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn slabs_lie_on_the_plans_footprint() {
        for layout in [LayoutKind::Auto, LayoutKind::Angled] {
            let o = SynthOptions {
                seed: 6,
                layout,
                points: 20_000,
                rotation_deg: 25.0,
                offset: [500.0, -300.0, 10.0],
                ..SynthOptions::default()
            };
            let (b, _) = generate_storeys(&o, 2);
            let m = &b.reference;
            for k in 0..2 {
                let name = Storey::name_of(k);
                let floors: Vec<&Slab> = m
                    .slabs
                    .iter()
                    .filter(|s| s.storey == name && s.kind == SlabKind::Floor)
                    .collect();
                assert_eq!(floors.len(), 1, "{layout:?} {name}");
                let slab = &floors[0].polygon;
                assert!(geom::area(slab) > 0.0, "counter-clockwise");
                let on = |s: &Option<String>| s.as_deref() == Some(name.as_str());
                for s in m.spaces.iter().filter(|s| on(&s.storey)) {
                    assert!(s.polygon.iter().all(|&p| geom::contains(slab, p)));
                }
                // Each exterior wall's outer face on the slab's edge, its inner face inside.
                for w in m.walls.iter().filter(|w| on(&w.storey)) {
                    if w.kind != spacewise_model::WallKind::Exterior {
                        continue;
                    }
                    let (p, q) = (w.axis[0], w.axis[1]);
                    let len = geom::dist(p, q);
                    let n = [-(q[1] - p[1]) / len, (q[0] - p[0]) / len];
                    let mid = [(p[0] + q[0]) / 2.0, (p[1] + q[1]) / 2.0];
                    let face = |side: f64| {
                        let e = side * w.thickness / 2.0;
                        [mid[0] + n[0] * e, mid[1] + n[1] * e]
                    };
                    let (a, c) = (face(1.0), face(-1.0));
                    let (da, dc) = (to_boundary(slab, a), to_boundary(slab, c));
                    let (outer, inner) = if da < dc { (a, c) } else { (c, a) };
                    assert!(
                        to_boundary(slab, outer) < 1e-6,
                        "{layout:?} {}: {}",
                        w.id,
                        to_boundary(slab, outer)
                    );
                    assert!(geom::contains(slab, inner), "{layout:?} {}", w.id);
                }
            }
        }
    }

    #[test]
    fn storeys_stack_with_their_slabs() {
        let o = SynthOptions {
            seed: 4,
            points: 30_000,
            ..SynthOptions::default()
        };
        let (b, stack) = generate_storeys(&o, 3);
        let m = &b.reference;
        assert_eq!(m.storeys.len(), 3);
        m.validate().unwrap();
        for k in 1..3 {
            let (z0, h0) = stack.storeys[k - 1];
            let gap = stack.storeys[k].0 - z0 - h0;
            assert!((gap - stack.slabs[k - 1]).abs() < 1e-9);
            assert!((0.2..=0.4).contains(&gap));
        }
        assert_eq!(b.seen_from.len(), b.cloud.len());
        // Labels unique across storeys; the lowest storey's as in the one-storey building.
        let one = generate(&o);
        assert!(m.spaces[..one.reference.spaces.len()]
            .iter()
            .zip(&one.reference.spaces)
            .all(|(a, b)| a.source_label == b.source_label && a.polygon == b.polygon));
        let mut labels: Vec<&Label> = m.spaces.iter().map(|s| &s.source_label).collect();
        labels.sort();
        labels.dedup();
        assert_eq!(labels.len(), m.spaces.len());
        assert!(m.slabs.iter().any(|s| s.kind == SlabKind::Roof));
        // Stairs: clutter points between the storeys' floors.
        let between = (0..b.cloud.len())
            .filter(|&i| {
                b.cloud.class[i] == Class::Clutter
                    && b.cloud.z[i] > stack.storeys[0].0 + stack.storeys[0].1 + 0.05
                    && b.cloud.z[i] < stack.storeys[1].0 - 0.05
            })
            .count();
        assert!(between > 50, "{between} stair points in the slab zone");
    }
}
