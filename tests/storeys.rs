//! Whole buildings (issue 11): generated buildings of several storeys through
//! `reconstruct_building`, scored storey by storey against the generator's reference.

use spacewise_cloud::{Class, PointCloud};
use spacewise_eval::{evaluate_storeys, BuildingReport};
use spacewise_model::{Model, SlabKind, Source};
use spacewise_pipeline::{reconstruct_building, Config, Input, PipelineError, Reconstruction};
use spacewise_synth::storeys::generate_storeys;
use spacewise_synth::{generate, Building, Difficulty, SynthOptions};

fn run(b: &Building, cfg: &Config) -> Result<Reconstruction, PipelineError> {
    reconstruct_building(
        &Input {
            semantic: b.cloud.view(),
            spaces: None,
            adjacency: Some(&b.adjacency),
        },
        cfg,
    )
}

fn score(b: &Building, m: &Model) -> BuildingReport {
    evaluate_storeys(&b.reference, m, &Default::default())
}

/// Every storey found at its elevation, every measurable slab measured to 3 cm, and each
/// storey's walls as good as a one-storey building's.
fn check(r: &BuildingReport, storeys: usize) {
    let t = r.table();
    assert_eq!(r.storeys_reference, storeys, "{t}");
    assert_eq!(r.storeys_model, storeys, "{t}");
    assert_eq!(r.storeys_matched, storeys, "{t}");
    for s in &r.storeys {
        let e = s.elevation_error.unwrap();
        assert!(e <= 0.02, "{}: elevation off by {e:.3}\n{t}", s.name);
        assert!(
            s.report.length_error <= 0.05,
            "{}: length {:.3}\n{t}",
            s.name,
            s.report.length_error
        );
        assert!(
            s.report.thickness_error <= 0.03,
            "{}: thickness {:.3}\n{t}",
            s.name,
            s.report.thickness_error
        );
        assert!(
            s.report.walls_matched >= s.report.walls_reference * 9 / 10,
            "{t}"
        );
    }
    assert_eq!(r.slabs_measured, r.slabs_measurable, "{t}");
    assert_eq!(r.slabs_measurable, storeys - 1, "{t}");
    for s in &r.slabs {
        if let Some(e) = s.thickness_error {
            assert!(e <= 0.03, "{} slab off by {e:.3}\n{t}", s.storey);
        }
    }
}

#[test]
fn two_storeys_of_different_heights() {
    let o = SynthOptions::for_difficulty(301, Difficulty::Easy);
    let (b, stack) = generate_storeys(&o, 2);
    let (h0, h1) = (stack.storeys[0].1, stack.storeys[1].1);
    assert!((h0 - h1).abs() > 0.05, "heights {h0} and {h1}");
    let out = run(&b, &Config::default()).unwrap();
    let m = &out.model;
    m.validate().unwrap();
    assert_eq!(m.storeys.len(), 2);
    let r = score(&b, m);
    check(&r, 2);
    for (k, s) in m.storeys.iter().enumerate() {
        assert!(
            (s.height - stack.storeys[k].1).abs() <= 0.03,
            "storey {k} height {} against {}\n{}",
            s.height,
            stack.storeys[k].1,
            r.table()
        );
    }
    // Every element names its storey; ids unique across the storeys.
    assert!(m.spaces.iter().all(|s| s.storey.is_some()));
    assert!(m.walls.iter().all(|w| w.storey.is_some()));
    let mut ids: Vec<&str> = m.walls.iter().map(|w| w.id.as_str()).collect();
    ids.sort();
    ids.dedup();
    assert_eq!(ids.len(), m.walls.len());
    // A floor slab per storey (the upper one measured), a roof over the top.
    assert!(m.slabs.iter().any(|s| s.kind == SlabKind::Floor
        && s.storey == "Level 1"
        && s.thickness_source == Source::Measured));
    assert!(m
        .slabs
        .iter()
        .any(|s| s.kind == SlabKind::Roof && s.storey == "Level 1"));
    // The model reads back.
    assert_eq!(Model::from_json(&m.to_json()).unwrap().storeys.len(), 2);
}

#[test]
fn three_storeys_rotated() {
    let o = SynthOptions::for_difficulty(305, Difficulty::Medium);
    let (b, _) = generate_storeys(&o, 3);
    let out = run(&b, &Config::default()).unwrap();
    check(&score(&b, &out.model), 3);
}

/// Issue 11: a floor seen over only part of a storey: the storey is still found, with a
/// warning.
#[test]
fn a_half_scanned_floor_still_makes_a_storey() {
    let o = SynthOptions {
        labels_on: spacewise_synth::LabelsOn::Both,
        ..SynthOptions::for_difficulty(302, Difficulty::Easy)
    };
    let (b, stack) = generate_storeys(&o, 2);
    // Storey 1's floor points kept over a third of its plan only.
    let z1 = stack.storeys[1].0;
    let xs: Vec<f64> = (0..b.cloud.len())
        .filter(|&i| b.cloud.class[i] == Class::Floor && (b.cloud.z[i] - z1).abs() < 0.1)
        .map(|i| b.cloud.x[i])
        .collect();
    let (lo, hi) = xs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, c), &x| {
            (a.min(x), c.max(x))
        });
    let cut = lo + (hi - lo) / 3.0;
    let mut c = PointCloud {
        labels: b.cloud.labels.clone(),
        ..PointCloud::default()
    };
    for i in 0..b.cloud.len() {
        let floor1 = b.cloud.class[i] == Class::Floor && (b.cloud.z[i] - z1).abs() < 0.1;
        if floor1 && b.cloud.x[i] > cut {
            continue;
        }
        c.push(
            [b.cloud.x[i], b.cloud.y[i], b.cloud.z[i]],
            b.cloud.class[i],
            b.cloud.space[i],
        );
    }
    let half = Building {
        cloud: c,
        ..b.clone()
    };
    let out = run(&half, &Config::default()).unwrap();
    let m = &out.model;
    assert_eq!(m.storeys.len(), 2, "{:?}", out.diagnostics.warnings);
    assert!((m.storeys[1].elevation - z1).abs() <= 0.02);
    assert!(
        out.diagnostics
            .warnings
            .iter()
            .any(|w| w.starts_with("Level 1: its floor is seen over only")),
        "{:?}",
        out.diagnostics.warnings
    );
    let r = score(&half, m);
    assert!(
        r.storeys[1].report.walls_matched >= r.storeys[1].report.walls_reference * 8 / 10,
        "{}",
        r.table()
    );
}

/// A one-storey cloud gives one storey, and the same spaces, walls and openings as the
/// one-storey pipeline (easy to hard: rotated, georeferenced, labels on the ceiling).
#[test]
fn a_one_storey_cloud_gives_one_storey() {
    for (seed, d) in [
        (103, Difficulty::Easy),
        (106, Difficulty::Medium),
        (108, Difficulty::Hard),
        (110, Difficulty::Hard),
    ] {
        let b = generate(&SynthOptions::for_difficulty(seed, d));
        one_storey(&b, seed);
    }
}

fn one_storey(b: &Building, seed: u64) {
    let out = run(b, &Config::default()).unwrap();
    let plain = spacewise_pipeline::reconstruct(
        &Input {
            semantic: b.cloud.view(),
            spaces: None,
            adjacency: Some(&b.adjacency),
        },
        &Config::default(),
    )
    .unwrap();
    let m = &out.model;
    assert_eq!(m.storeys.len(), 1, "b{seed}");
    assert_eq!(m.storeys[0].name, "Level 0");
    assert!(
        (m.storeys[0].elevation - b.reference.spaces[0].floor_elevation).abs() <= 0.02,
        "b{seed}: {:?}",
        m.storeys
    );
    let strip = |m: &Model| {
        let mut m = m.clone();
        m.storeys.clear();
        m.slabs.clear();
        m.spaces.iter_mut().for_each(|s| s.storey = None);
        m.walls.iter_mut().for_each(|w| w.storey = None);
        m.openings.iter_mut().for_each(|o| o.storey = None);
        m
    };
    assert_eq!(strip(m), plain.model, "b{seed}");
    assert_eq!(
        out.diagnostics.warnings, plain.diagnostics.warnings,
        "b{seed}"
    );
    // Its floor slab assumed (nothing below), its roof where the ceiling is seen.
    let floor: Vec<_> = m
        .slabs
        .iter()
        .filter(|s| s.kind == SlabKind::Floor)
        .collect();
    assert_eq!(floor.len(), 1, "b{seed}");
    assert_eq!(floor[0].thickness_source, Source::Assumed);
    assert!(m.slabs.iter().any(|s| s.kind == SlabKind::Roof), "b{seed}");
    // The slab covers the rooms: its area at least theirs.
    let rooms: f64 = m.spaces.iter().map(|s| s.area).sum();
    let slab = spacewise_model::geom::area(&floor[0].polygon).abs();
    assert!(
        slab > rooms && slab < rooms * 1.3,
        "b{seed}: slab {slab} rooms {rooms}"
    );
}

/// Issue 11: storeys that overlap in height are a clear error, not a muddled model.
#[test]
fn overlapping_levels_are_an_error() {
    let o = SynthOptions::for_difficulty(303, Difficulty::Easy);
    let a = generate(&o);
    // The same building again 1.2 m higher: two full floors closer than a storey.
    let mut c = a.cloud.clone();
    for i in 0..a.cloud.len() {
        c.push(
            [a.cloud.x[i] + 0.01, a.cloud.y[i], a.cloud.z[i] + 1.2],
            a.cloud.class[i],
            a.cloud.space[i],
        );
    }
    let b = Building { cloud: c, ..a };
    match run(&b, &Config::default()) {
        Err(PipelineError::Storeys(m)) => assert!(m.contains("overlap"), "{m}"),
        other => panic!(
            "expected a storeys error, got {:?}",
            other.map(|r| r.model.storeys)
        ),
    }
}

/// Issue 28: a loft over part of a storey (a floor 1.3 m above the storey's, as strong, over a
/// third of its plan) is no storey of its own and no refusal: one storey, with a warning.
#[test]
fn a_loft_over_part_of_a_storey_is_one_storey_with_a_warning() {
    let o = SynthOptions::for_difficulty(303, Difficulty::Easy);
    let a = generate(&o);
    let x0 = a.cloud.x.iter().copied().fold(f64::INFINITY, f64::min);
    let x1 = a.cloud.x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mut c = a.cloud.clone();
    for i in 0..a.cloud.len() {
        if a.cloud.class[i] == Class::Floor && a.cloud.x[i] < x0 + (x1 - x0) / 3.0 {
            // Three points for each, so that the loft is as strong as the floor.
            for d in [0.0, 0.01, 0.02] {
                c.push(
                    [a.cloud.x[i] + d, a.cloud.y[i], a.cloud.z[i] + 1.3],
                    Class::Floor,
                    a.cloud.space[i],
                );
            }
        }
    }
    let b = Building { cloud: c, ..a };
    let out = run(&b, &Config::default()).expect("one storey, not an error");
    assert_eq!(out.model.storeys.len(), 1, "{:?}", out.diagnostics.warnings);
    assert!(
        out.diagnostics
            .warnings
            .iter()
            .any(|w| w.contains("taken as one storey")),
        "{:?}",
        out.diagnostics.warnings
    );
}

/// A label on two storeys is prefixed with its storey's name, with a warning, or is an error
/// when `storeys.label_clash = "error"`.
#[test]
fn labels_on_two_storeys_are_prefixed_or_refused() {
    let o = SynthOptions {
        points: 150_000,
        ..SynthOptions::for_difficulty(304, Difficulty::Easy)
    };
    let (b, _) = generate_storeys(&o, 2);
    // Storey 1's labels 101, 102, ... renamed 1, 2, ...: the same labels as storey 0's.
    let mut c = b.cloud.clone();
    let mut map = Vec::new();
    for l in b.cloud.labels.iter() {
        let to = match l {
            spacewise_model::Label::Int(v) if *v > 100 => spacewise_model::Label::Int(v - 100),
            other => other.clone(),
        };
        map.push(c.labels.intern(to));
    }
    for s in &mut c.space {
        if *s != spacewise_cloud::NO_SPACE {
            *s = map[*s as usize];
        }
    }
    let clash = Building { cloud: c, ..b };
    let input = Input {
        semantic: clash.cloud.view(),
        spaces: None,
        adjacency: None,
    };
    let out = reconstruct_building(&input, &Config::default()).unwrap();
    assert!(out
        .diagnostics
        .warnings
        .iter()
        .any(|w| w.contains("prefixed with their storey's name")));
    let labels: Vec<String> = out
        .model
        .spaces
        .iter()
        .map(|s| s.source_label.to_string())
        .collect();
    assert!(
        labels.iter().any(|l| l.starts_with("Level 1/")),
        "{labels:?}"
    );
    assert!(
        labels.iter().any(|l| l.starts_with("Level 0/")),
        "{labels:?}"
    );
    let mut cfg = Config::default();
    cfg.set("storeys.label_clash=error").unwrap();
    match reconstruct_building(&input, &cfg) {
        Err(PipelineError::Storeys(m)) => assert!(m.contains("more than one storey"), "{m}"),
        other => panic!(
            "expected an error, got {:?}",
            other.map(|r| r.model.storeys)
        ),
    }
}
