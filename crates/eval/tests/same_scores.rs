//! `evaluate` gives the same figures, to the last bit, as the evaluator before issue 16 did, on
//! generated models scored against perturbed copies of themselves: walls moved, turned, split,
//! dropped, added beside others and renamed, rooms moved, relabelled and dropped, openings moved
//! across the 0.3 m threshold, retyped and sent to missing walls; under the default tolerances
//! and two other sets.
//!
//! The old evaluator (every wall against every wall) was run beside the new one on these 90
//! pairs and gave the same reports (commit 8c71f75, `tests/same_scores/old.rs`: 81 s a run in
//! release, too slow to keep); the digests below are those reports', so that any change of a
//! figure fails here. A change meant to alter the figures updates them (the failure prints the
//! new ones).

use spacewise_model::{Label, Model, OpeningKind, Wall};
use spacewise_synth::large::{campus, grid, CampusOptions, GridOptions};
use spacewise_synth::rng::Rng;
use spacewise_synth::{reference, Difficulty, LayoutKind, SynthOptions};

/// Reference models: grids, a turned and georeferenced campus, generated buildings.
fn models() -> Vec<(&'static str, Model)> {
    vec![
        (
            "grid 12 x 10",
            grid(&GridOptions {
                nx: 12,
                ny: 10,
                ..GridOptions::default()
            }),
        ),
        (
            "grid 8 x 6, panels, staggered, turned 20°",
            grid(&GridOptions {
                nx: 8,
                ny: 6,
                module: 0.6,
                stagger: true,
                rotation_deg: 20.0,
                ..GridOptions::default()
            }),
        ),
        ("campus 2 x 2 of 4 x 3", campus(&CampusOptions::small())),
        (
            "synth 104 medium",
            reference(&SynthOptions::for_difficulty(104, Difficulty::Medium)),
        ),
        (
            "synth 110 hard",
            reference(&SynthOptions::for_difficulty(110, Difficulty::Hard)),
        ),
        (
            "synth 7 split",
            reference(&SynthOptions {
                seed: 7,
                layout: LayoutKind::Split,
                rooms: 14,
                ..SynthOptions::default()
            }),
        ),
    ]
}

/// A copy of `m` with every kind of error a reconstruction makes, `sigma` metres strong.
fn perturb(m: &Model, seed: u64, sigma: f64) -> Model {
    let mut r = Rng::new(seed);
    let mut out = m.clone();
    let mut walls: Vec<Wall> = Vec::new();
    for w in &m.walls {
        let mut w = w.clone();
        if r.chance(0.05) {
            continue;
        }
        for p in &mut w.axis {
            p[0] += sigma * r.normal();
            p[1] += sigma * r.normal();
        }
        if r.chance(0.05) {
            // Turned about its middle, up to 8° (the rule allows 5°).
            let a = r.range(-8.0, 8.0f64).to_radians();
            let c = [
                (w.axis[0][0] + w.axis[1][0]) / 2.0,
                (w.axis[0][1] + w.axis[1][1]) / 2.0,
            ];
            let (s, co) = a.sin_cos();
            for p in &mut w.axis {
                let d = [p[0] - c[0], p[1] - c[1]];
                *p = [c[0] + co * d[0] - s * d[1], c[1] + s * d[0] + co * d[1]];
            }
        }
        w.thickness += r.range(-0.05, 0.05);
        w.height += r.range(-0.1, 0.1);
        if r.chance(0.1) {
            // Split in two with a gap.
            let t = r.range(0.2, 0.8);
            let g = r.range(0.0, 0.3) / w.length().max(0.1);
            let at = |f: f64| {
                [
                    w.axis[0][0] + (w.axis[1][0] - w.axis[0][0]) * f,
                    w.axis[0][1] + (w.axis[1][1] - w.axis[0][1]) * f,
                ]
            };
            let mut a = w.clone();
            let mut b = w.clone();
            a.axis[1] = at(t);
            b.axis[0] = at((t + g).min(1.0));
            b.id = format!("{}b", w.id);
            walls.push(a);
            walls.push(b);
            continue;
        }
        if r.chance(0.04) {
            // A wall beside it, across the 0.5 m offset rule.
            let mut b = w.clone();
            let len = w.length().max(1e-9);
            let n = [
                -(w.axis[1][1] - w.axis[0][1]) / len,
                (w.axis[1][0] - w.axis[0][0]) / len,
            ];
            let d = r.range(0.2, 0.8);
            for p in &mut b.axis {
                p[0] += n[0] * d;
                p[1] += n[1] * d;
            }
            b.id = format!("{}x", w.id);
            walls.push(b);
        }
        if r.chance(0.02) {
            // A duplicate id: openings find the first.
            w.id = walls.last().map_or(w.id.clone(), |l| l.id.clone());
        }
        walls.push(w);
    }
    if let Some(w) = walls.first().cloned() {
        // A wall of length 0.
        walls.push(Wall {
            id: "W0".into(),
            axis: [w.axis[0], w.axis[0]],
            ..w
        });
    }
    out.walls = walls;
    let mut spaces = Vec::new();
    for (k, s) in m.spaces.iter().enumerate() {
        let mut s = s.clone();
        if r.chance(0.05) {
            continue;
        }
        let d = [sigma * r.normal(), sigma * r.normal()];
        for p in &mut s.polygon {
            p[0] += d[0] + 0.3 * sigma * r.normal();
            p[1] += d[1] + 0.3 * sigma * r.normal();
        }
        if r.chance(0.03) {
            s.source_label = Label::Text(format!("renamed {k}"));
        }
        spaces.push(s);
    }
    if spaces.len() > 2 {
        // Two rooms with one label: the first counts.
        let l = spaces[0].source_label.clone();
        spaces[2].source_label = l;
    }
    out.spaces = spaces;
    let mut openings = Vec::new();
    for o in &m.openings {
        let mut o = o.clone();
        if r.chance(0.1) {
            continue;
        }
        o.offset += r.range(-0.45, 0.45);
        o.width += r.range(-0.05, 0.05);
        o.height += r.range(-0.05, 0.05);
        o.sill = (o.sill + r.range(-0.02, 0.02)).max(0.0);
        if r.chance(0.05) {
            o.kind = match o.kind {
                OpeningKind::Door => OpeningKind::Window,
                OpeningKind::Window => OpeningKind::Door,
            };
        }
        if r.chance(0.02) {
            o.wall = "missing".into();
        }
        openings.push(o);
    }
    out.openings = openings;
    out.adjacency.retain(|_| !r.chance(0.1));
    for _ in 0..3 {
        if let (Some(a), Some(b)) = (m.spaces.first(), m.spaces.last()) {
            out.adjacency
                .push([a.source_label.clone(), b.source_label.clone()]);
        }
    }
    out
}

/// The pairs each reference model is scored on: itself, perturbed copies both ways round, and
/// two perturbed copies against each other.
fn cases() -> Vec<(String, Model, Model)> {
    let mut out = Vec::new();
    for (k, (name, m)) in models().into_iter().enumerate() {
        let k = k as u64;
        let weak = perturb(&m, 100 + k, 0.01);
        let strong = perturb(&m, 200 + k, 0.08);
        out.push((format!("{name}: itself"), m.clone(), m.clone()));
        out.push((format!("{name}: 1 cm"), m.clone(), weak.clone()));
        out.push((format!("{name}: 8 cm"), m.clone(), strong.clone()));
        out.push((format!("{name}: 8 cm, roles swapped"), strong.clone(), m));
        out.push((format!("{name}: 1 cm against 8 cm"), weak, strong));
    }
    out
}

/// The default tolerances, and others that move every threshold.
fn options() -> Vec<(f64, f64, f64, f64)> {
    vec![
        (5.0, 0.5, 0.3, 0.3),
        (12.0, 0.25, 0.0, 0.6),
        (2.0, 1.5, 0.8, 0.05),
    ]
}

/// FNV-1a, 64 bits.
fn fnv(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ *b as u64).wrapping_mul(0x0000_0100_0000_01B3)
    })
}

#[test]
fn scores_are_those_of_the_evaluator_before_indexing() {
    let want: [u64; 30] = [
        0x49d2e8a2e282dc50,
        0x9e899905e23107e7,
        0x83235533bbb12c20,
        0x076d45255d976498,
        0x98871b9d2c0548e3,
        0x6e1cb46e4fc1ecf3,
        0xe83efb6453ec9822,
        0xd65b28599e9219b1,
        0xd82a79b00cced844,
        0x94914e49b73052de,
        0x558b8b584f163e15,
        0x709ed1c17a1d70e7,
        0x9487d48d568c1c45,
        0x7958ea7d7ab18ef6,
        0x3dfdeb9da921db5a,
        0xa8f2f1659ee87ca4,
        0x85f427c50acdc37d,
        0xe26aa3c145256744,
        0xf8a1df61b6a29fb8,
        0x5b73a1c7c1e5c3ab,
        0xb3bb7522258ac648,
        0x2761296000ea7426,
        0x9a870eb0b38b08a1,
        0xcd12f458b62c7bbb,
        0x61d8a62fed484ce9,
        0x3851944069ef626a,
        0x4640c55bf7a688b9,
        0xa369c1e46b5f8d3c,
        0x77c2b7bb24e69664,
        0x493edddd5d02273b,
    ];
    let mut got = Vec::new();
    for (name, reference, model) in cases() {
        let mut text = String::new();
        for (angle, offset, overlap, opening) in options() {
            let o = spacewise_eval::EvalOptions {
                max_angle_deg: angle,
                max_offset: offset,
                min_overlap: overlap,
                opening_distance: opening,
            };
            let r = spacewise_eval::evaluate(&reference, &model, &o);
            assert!(r.walls_matched > 0, "{name}: something matched");
            text.push_str(&serde_json::to_string(&r).unwrap());
        }
        got.push(fnv(text.as_bytes()));
    }
    let listing: Vec<String> = got.iter().map(|h| format!("{h:#018x},")).collect();
    assert_eq!(got, want, "new digests:\n{}", listing.join("\n"));
}
