//! A real IFC model of `../shared/ifc` (beside the repository) scanned by simulation from its
//! own triangles (`spacewise-scan-ifc`, issue 29): how many points, which classes, every
//! labelled point in an IfcSpace, every point within the model, the same scan twice, and a
//! reconstruction of it that finds its rooms and walls against the IFC's own reference. Then
//! `synth --from-ifc` through the binary: its files, and bad input an error with nothing
//! written.
//!
//! The folder must be there (else the test fails; `SPACEWISE_NO_SHARED=1` to run without it).

#[allow(dead_code)]
mod common;
mod scratch;
mod unchecked;
use scratch::Scratch;

use spacewise_cloud::{Class, NO_SPACE};
use spacewise_scan_ifc::{default_stations, scan, ScanOptions};
use std::path::PathBuf;
use std::process::Command;
use std::time::Instant;

/// The model scanned: a small one (25 000 triangles; two storeys, four IfcSpaces, a 1° scan in
/// about 2 s) with a space on every storey. The smaller files will not do: ifcopenhouse.ifc
/// has no IfcSpace (no room to score), revit-example.ifc one space on two storeys, which its
/// one station's scan does not reconstruct (BENCHMARKS.md).
const MODEL: &str = "sample-house.ifc";

fn model() -> Option<PathBuf> {
    common::shared_ifc()
        .into_iter()
        .find(|p| p.file_name().is_some_and(|n| n == MODEL))
}

/// A coarse scan, so that the test is quick.
fn opts() -> ScanOptions {
    ScanOptions {
        step_deg: 1.0,
        ..ScanOptions::default()
    }
}

#[test]
fn a_shared_model_scanned_reconstructed_and_scored() {
    let Some(path) = model() else { return };
    let read = spacewise_ifc::read_path(&path).unwrap();
    let t = Instant::now();
    let (stations, _) = default_stations(&read.model, &opts());
    assert!(stations.len() >= read.model.spaces.len(), "{stations:?}");
    let s = scan(&read, &stations, &opts(), &|| {}).unwrap();
    let secs = t.elapsed().as_secs_f64();
    let n = s.cloud.len();
    println!(
        "{MODEL}: {n} points from {} stations in {secs:.2} s",
        stations.len()
    );
    assert!((POINTS_MIN..=POINTS_MAX).contains(&n), "{n} points");
    assert_eq!((s.station_of.len(), s.element_of.len()), (n, n));

    // classes: walls, floors and ceilings make most of it
    let share = |c: Class| s.cloud.class.iter().filter(|k| **k == c).count() as f64 / n as f64;
    let (wall, floor, ceiling) = (
        share(Class::Wall),
        share(Class::Floor),
        share(Class::Ceiling),
    );
    println!("wall {wall:.3}, floor {floor:.3}, ceiling {ceiling:.3}, door {:.3}, window {:.3}, clutter {:.3}", share(Class::Door), share(Class::Window), share(Class::Clutter));
    assert!(
        wall > 0.15 && floor > 0.1 && ceiling > 0.1,
        "{wall} {floor} {ceiling}"
    );
    assert!(wall + floor + ceiling > 0.6);
    assert!(share(Class::Other) == 0.0);

    // every labelled point's space is an IfcSpace of the reference, every space seen
    // (numbered 1, 2, ... as the reference the scan goes with labels them)
    let reference = spacewise_scan_ifc::numbered(&read.model);
    let labels: Vec<_> = reference
        .spaces
        .iter()
        .map(|sp| sp.source_label.clone())
        .collect();
    let mut seen = std::collections::BTreeSet::new();
    for i in 0..n {
        if s.cloud.space[i] != NO_SPACE {
            let l = s.cloud.labels.get(s.cloud.space[i]);
            assert!(labels.contains(l), "point {i}: {l} is no IfcSpace");
            assert_eq!(s.cloud.class[i], Class::Floor);
            seen.insert(l.clone());
        }
    }
    assert_eq!(seen.len(), labels.len(), "every space has labelled points");

    // within the model's bounds (and its range noise)
    let (lo, hi) = spacewise_scan_ifc::bounds(&read.elements).unwrap();
    for i in 0..n {
        let p = [s.cloud.x[i], s.cloud.y[i], s.cloud.z[i]];
        assert!(
            (0..3).all(|k| p[k] >= lo[k] - 0.05 && p[k] <= hi[k] + 0.05),
            "point {i} {p:?} outside {lo:?} {hi:?}"
        );
    }

    // the same scan again
    let again = scan(&read, &stations, &opts(), &|| {}).unwrap();
    assert!(
        s.cloud.x == again.cloud.x
            && s.cloud.y == again.cloud.y
            && s.cloud.z == again.cloud.z
            && s.cloud.class == again.cloud.class
            && s.cloud.space == again.cloud.space
    );

    // reconstructed as `reconstruct` does a labelled cloud, scored against the IFC
    let rec = spacewise_pipeline::reconstruct_building(
        &spacewise_pipeline::Input {
            semantic: s.cloud.view(),
            spaces: None,
            adjacency: None,
        },
        &spacewise_pipeline::Config::default(),
    )
    .unwrap();
    let r = spacewise_eval::evaluate_storeys(&reference, &rec.model, &Default::default());
    let found: usize = r.storeys.iter().map(|s| s.report.rooms_found(0.5)).sum();
    let walls: usize = r.storeys.iter().map(|s| s.report.walls_matched).sum();
    println!(
        "{found} rooms found, {walls} walls matched, storeys {}/{}",
        r.storeys_matched, r.storeys_reference
    );
    assert!(found >= ROOMS_MIN, "{found} rooms found");
    assert!(walls >= WALLS_MIN, "{walls} walls matched");

    // raw (coordinates only), segmented from its stations: the ground floor's rooms, though
    // the pitched roof's faces stand where the walls meet the ceiling (issue 28)
    let mut raw = s.raw_cloud();
    let out = spacewise_pipeline::reconstruct_raw(
        &mut raw,
        &spacewise_segment::Seeds::Stations(&s.positions()),
        &spacewise_pipeline::Config::default(),
        &mut |_| {},
    )
    .unwrap();
    let model = spacewise_eval::relabel_storeys_by_overlap(&reference, &out.reconstruction.model);
    let r = spacewise_eval::evaluate_storeys(&reference, &model, &Default::default());
    let ground = r
        .storeys
        .iter()
        .find(|s| s.name == "Ground Floor")
        .expect("the ground floor matched");
    let found = ground.report.rooms_found(0.5);
    println!("raw: ground floor {found} rooms found");
    assert!(found >= RAW_GROUND_ROOMS_MIN, "raw: {found} rooms found");
}

/// Measured at a 1° step (2026-12-25): 228 275 points from 6 stations; 4 of 4 rooms found
/// (IoU ≥ 0.5), 5 of 5 walls matched.
const POINTS_MIN: usize = 150_000;
const POINTS_MAX: usize = 320_000;
const ROOMS_MIN: usize = 3;
const WALLS_MIN: usize = 4;
/// Raw, 2026-12-25: 3 of the ground floor's 3 rooms (none before a ceiling step's face was
/// told from a lintel; the roof storey is not found raw).
const RAW_GROUND_ROOMS_MIN: usize = 3;

/// Runs the binary on `args`.
fn spacewise(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_spacewise"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn synth_from_ifc_writes_the_scan_and_its_reference() {
    let Some(path) = model() else { return };
    let dir = Scratch::new("scan-ifc");
    let (ifc, out, again) = (path.to_str().unwrap(), dir.join("scan"), dir.join("again"));
    let (out, again) = (out.to_str().unwrap(), again.to_str().unwrap());
    let o = spacewise(&["synth", "--from-ifc", ifc, "--out", out, "--step", "1.5"]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(stdout.contains("points from"), "{stdout}");
    let at = |f: &str| std::path::Path::new(out).join(f);
    for f in [
        "cloud.ply",
        "raw.ply",
        "stations.csv",
        "reference.json",
        "reference.svg",
        "adjacency.csv",
        "classes.txt",
        "spaces.csv",
    ] {
        assert!(at(f).is_file(), "{f} missing: {stdout}");
    }
    let m =
        spacewise_model::Model::from_json(&std::fs::read_to_string(at("reference.json")).unwrap())
            .unwrap();
    assert_eq!(m.spaces.len(), 4);
    // the same command again writes the same files
    let o = spacewise(&["synth", "--from-ifc", ifc, "--out", again, "--step", "1.5"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in [
        "cloud.ply",
        "raw.ply",
        "stations.csv",
        "reference.json",
        "spaces.csv",
    ] {
        let same = std::fs::read(at(f)).unwrap()
            == std::fs::read(std::path::Path::new(again).join(f)).unwrap();
        assert!(same, "{f} differs between two runs");
    }
    // the stations it wrote, given back (to 0.1 mm), scan as many points within 1 %
    let points = |stdout: &str| -> usize {
        stdout
            .split_whitespace()
            .find_map(|w| w.parse().ok())
            .unwrap_or(0)
    };
    let n = points(&stdout);
    let stations = at("stations.csv");
    let o = spacewise(&[
        "synth",
        "--from-ifc",
        ifc,
        "--out",
        again,
        "--step",
        "1.5",
        "--stations",
        stations.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let m = points(&String::from_utf8_lossy(&o.stdout));
    assert!(n > 50_000 && m.abs_diff(n) * 100 < n, "{n} and {m} points");

    // bad input: a message, exit 1, nothing written
    let not_ifc = dir.join("not.ifc");
    std::fs::write(&not_ifc, "ply\n").unwrap();
    let bad = dir.join("bad");
    let b = bad.to_str().unwrap();
    for a in [
        vec!["synth", "--from-ifc", not_ifc.to_str().unwrap(), "--out", b],
        vec!["synth", "--from-ifc", ifc, "--out", b, "--step", "0"],
        vec!["synth", "--from-ifc", ifc, "--out", b, "--formats", "s3dis"],
    ] {
        let o = spacewise(&a);
        let err = String::from_utf8_lossy(&o.stderr);
        println!("{a:?}: {err}");
        assert_eq!(o.status.code(), Some(1), "{a:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
        assert!(!bad.exists(), "{a:?} wrote {b}");
    }
}
