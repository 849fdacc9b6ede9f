//! Raw scans (issue 10): unlabelled generated buildings segmented and reconstructed, scored
//! against the generator's truth (per-point classes) and reference (rooms matched by overlap,
//! walls); the binary on an E57 of several scans, a folder of one scan per file, one room, and
//! clouds without walls or floor.

mod scratch;
use scratch::Scratch;
use spacewise_cloud::{Class, PointCloud, NO_SPACE};
use spacewise_eval::{
    class_scores, evaluate, evaluate_storeys, relabel_by_overlap, relabel_storeys_by_overlap,
};
use spacewise_pipeline::{reconstruct_raw, Config};
use spacewise_segment::{segment, Seeds, SegmentError};
use spacewise_synth::{generate, storeys::generate_storeys, Building, Difficulty, SynthOptions};
use std::path::Path;
use std::process::{Command, Output};

/// Per-point precision and recall of wall, floor and ceiling in the segmented `raw` cloud of
/// `b`, against the generator's truth: at least 0.95 each.
fn check_classes(b: &Building, raw: &PointCloud) {
    let classes = class_scores(&b.surface, &raw.class);
    for k in [Class::Wall, Class::Floor, Class::Ceiling] {
        let s = classes.of(k).unwrap();
        assert!(
            s.precision >= 0.95 && s.recall >= 0.95,
            "{}: precision {:.3}, recall {:.3}",
            s.class,
            s.precision,
            s.recall
        );
    }
}

/// Segments and reconstructs the raw cloud of `b`, checking the targets: per-point
/// precision and recall of wall, floor and ceiling, every room found (IoU ≥ 0.5), room IoU,
/// wall length, thickness and completeness.
fn check_raw(b: &Building, seeds: &Seeds, iou: f64, length: f64, thickness: f64) {
    let mut raw = b.raw_cloud();
    let out = reconstruct_raw(&mut raw, seeds, &Config::default(), &mut |_| {}).expect("segments");
    check_classes(b, &raw);
    let model = relabel_by_overlap(&b.reference, &out.reconstruction.model);
    let r = evaluate(&b.reference, &model, &Default::default());
    let t = r.table();
    assert_eq!(r.rooms_found(0.5), b.reference.spaces.len(), "{t}");
    assert!(
        r.room_iou_mean >= iou,
        "room IoU {:.3}\n{t}",
        r.room_iou_mean
    );
    assert!(
        r.length_error <= length,
        "length {:.3}\n{t}",
        r.length_error
    );
    assert!(
        r.thickness_error <= thickness,
        "thickness {:.3}\n{t}",
        r.thickness_error
    );
    assert!(r.completeness_10cm >= 0.93, "completeness\n{t}");
    let names: Vec<&str> = out
        .reconstruction
        .diagnostics
        .stages
        .iter()
        .map(|s| s.name)
        .collect();
    assert_eq!(
        names[..4],
        spacewise_segment::STAGES,
        "segmentation stages first"
    );
}

#[test]
fn a_raw_building_without_stations() {
    let b = generate(&SynthOptions::for_difficulty(105, Difficulty::Medium));
    check_raw(&b, &Seeds::None, 0.95, 0.03, 0.02);
}

#[test]
fn a_raw_building_with_stations() {
    let b = generate(&SynthOptions::for_difficulty(109, Difficulty::Hard));
    check_raw(&b, &Seeds::Stations(&b.stations), 0.95, 0.05, 0.03);
    // The scans alone (stations estimated from each scan's ceiling) do as well.
    check_raw(&b, &Seeds::Scans(&b.station_of), 0.95, 0.05, 0.03);
}

#[test]
fn a_raw_building_tilted_by_two_degrees_is_levelled_by_its_floor() {
    // A mobile-mapping map comes tilted by 1-2.5°: over this 20 m storey 2° spans 0.7 m of
    // heights, and the floor falls apart into "levels" (before levelling: "floor levels ...
    // the storeys overlap and cannot be separated").
    use spacewise_pipeline::level;
    let b = generate(&SynthOptions::for_difficulty(105, Difficulty::Medium));
    let mut raw = b.raw_cloud();
    let a = 2f64.to_radians();
    let tilt = level::Levelled {
        tilt_deg: 2.0,
        normal: [a.sin() * 0.6, a.sin() * 0.8, a.cos()],
        centre: [10.0, 5.0, 0.0],
        inliers: 1.0,
    };
    level::apply(&mut raw, &tilt);
    let cfg = Config::default();
    let l = level::level(&mut raw, &cfg.level).expect("the tilt is found");
    assert!((l.tilt_deg - 2.0).abs() < 0.05, "{l:?}");
    let out = reconstruct_raw(&mut raw, &Seeds::None, &cfg, &mut |_| {}).expect("segments");
    assert_eq!(out.reconstruction.model.storeys.len(), 1);
    let model = relabel_by_overlap(&b.reference, &out.reconstruction.model);
    let r = evaluate(&b.reference, &model, &Default::default());
    let t = r.table();
    assert_eq!(r.rooms_found(0.5), b.reference.spaces.len(), "{t}");
    assert!(r.room_iou_mean >= 0.93, "{t}");
    assert!(r.length_error <= 0.05, "{t}");
}

/// Segments and reconstructs the raw cloud of a building of `storeys` storeys, checking that
/// the slabs cut it into its storeys and each storey's rooms and walls against the issue's
/// targets (rooms found ≥ 95 %, room IoU ≥ 0.93, wall length error ≤ 0.05 m).
fn check_raw_storeys(b: &Building, storeys: usize, seeds: &Seeds) {
    let mut raw = b.raw_cloud();
    let out = reconstruct_raw(&mut raw, seeds, &Config::default(), &mut |_| {}).expect("segments");
    assert_eq!(
        out.segmentation.cuts.len(),
        storeys - 1,
        "cut into its storeys"
    );
    check_classes(b, &raw);
    let model = &out.reconstruction.model;
    assert_eq!(model.storeys.len(), storeys, "{:?}", model.storeys);
    let model = relabel_storeys_by_overlap(&b.reference, model);
    let r = evaluate_storeys(&b.reference, &model, &Default::default());
    assert_eq!(r.storeys_matched, storeys);
    for s in &r.storeys {
        let e = &s.report;
        let t = e.table();
        let rooms = b.reference.storey_part(&s.name).spaces.len();
        assert!(
            e.rooms_found(0.5) as f64 >= 0.95 * rooms as f64,
            "{}: {} of {rooms} rooms found\n{t}",
            s.name,
            e.rooms_found(0.5)
        );
        assert!(e.room_iou_mean >= 0.93, "{}: room IoU\n{t}", s.name);
        assert!(e.length_error <= 0.05, "{}: length\n{t}", s.name);
        assert!(s.elevation_error.unwrap() <= 0.02, "{}: elevation", s.name);
    }
}

#[test]
fn a_raw_building_of_two_storeys() {
    let o = SynthOptions::for_difficulty(104, Difficulty::Medium);
    let (b, _) = generate_storeys(&o, 2);
    check_raw_storeys(&b, 2, &Seeds::None);
    // Stations seed each storey's rooms with those standing on it.
    check_raw_storeys(&b, 2, &Seeds::Stations(&b.stations));
}

#[test]
fn a_cloud_of_one_room() {
    // The points of a generated building within 0.4 m of one room's box: the room, its walls
    // and a little of what lies behind them.
    let b = generate(&SynthOptions::for_difficulty(101, Difficulty::Easy));
    let st = b.stations[0];
    let bbox = |poly: &[[f64; 2]]| {
        let (mut lo, mut hi) = ([f64::MAX; 2], [f64::MIN; 2]);
        for p in poly {
            for k in 0..2 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        (lo, hi)
    };
    let room = b
        .reference
        .spaces
        .iter()
        .find(|s| {
            let (lo, hi) = bbox(&s.polygon);
            (lo[0]..hi[0]).contains(&st[0]) && (lo[1]..hi[1]).contains(&st[1])
        })
        .expect("the station's room")
        .clone();
    let (lo, hi) = bbox(&room.polygon);
    let raw = b.raw_cloud();
    let mut c = PointCloud::default();
    for i in 0..raw.len() {
        let (x, y) = (raw.x[i], raw.y[i]);
        if x > lo[0] - 0.4 && x < hi[0] + 0.4 && y > lo[1] - 0.4 && y < hi[1] + 0.4 {
            c.push([x, y, raw.z[i]], Class::Other, NO_SPACE);
        }
    }
    let mut reference = b.reference.clone();
    reference.spaces = vec![room];
    let one = [st];
    for seeds in [Seeds::None, Seeds::Stations(&one)] {
        let mut c = c.clone();
        let out = reconstruct_raw(&mut c, &seeds, &Config::default(), &mut |_| {}).unwrap();
        assert_eq!(out.segmentation.rooms, 1);
        assert!(out.segmentation.adjacency.pairs.is_empty());
        let model = &out.reconstruction.model;
        assert_eq!(model.spaces.len(), 1);
        let m = spacewise_eval::match_rooms(&reference, model);
        assert!(m.len() == 1 && m[0].2 >= 0.93, "room IoU {m:?}");
        assert!(model.walls.len() >= 4, "{} walls", model.walls.len());
    }
}

/// A 6 x 4 m floor and a ceiling at 2.7 m (every 5 cm), and `walls` 2.7 m high around them.
fn slab_cloud(walls: bool, floor: bool) -> PointCloud {
    let mut c = PointCloud::default();
    for i in 0..120 {
        for j in 0..80 {
            let (x, y) = (i as f64 * 0.05, j as f64 * 0.05);
            if floor {
                c.push([x, y, 0.0], Class::Other, NO_SPACE);
            }
            c.push([x, y, 2.7], Class::Other, NO_SPACE);
        }
    }
    if walls {
        for k in 0..54 {
            let z = k as f64 * 0.05;
            for i in 0..120 {
                c.push([i as f64 * 0.05, 0.0, z], Class::Other, NO_SPACE);
                c.push([i as f64 * 0.05, 4.0, z], Class::Other, NO_SPACE);
            }
            for j in 0..80 {
                c.push([0.0, j as f64 * 0.05, z], Class::Other, NO_SPACE);
                c.push([6.0, j as f64 * 0.05, z], Class::Other, NO_SPACE);
            }
        }
    }
    c
}

#[test]
fn clouds_without_walls_or_floor_are_typed_errors() {
    let p = Config::default().segment;
    let mut c = slab_cloud(false, true);
    let before = c.class.clone();
    let e = segment(&mut c, &Seeds::None, &p).unwrap_err();
    assert!(matches!(e, SegmentError::NoWalls), "{e}");
    assert_eq!(c.class, before, "nothing written on failure");
    let mut c = slab_cloud(true, false);
    let e = segment(&mut c, &Seeds::None, &p).unwrap_err();
    assert!(
        matches!(e, SegmentError::NoFloor | SegmentError::NoCeiling { .. }),
        "{e}"
    );
    let e = segment(&mut PointCloud::default(), &Seeds::None, &p).unwrap_err();
    assert!(matches!(e, SegmentError::Empty));
    // The walled room is one room.
    let mut c = slab_cloud(true, true);
    assert_eq!(segment(&mut c, &Seeds::None, &p).unwrap().rooms, 1);
}

// The binary.

fn tmp(name: &str) -> Scratch {
    Scratch::new(&format!("seg-{name}"))
}

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_spacewise"))
        .args(args)
        .output()
        .expect("runs")
}

fn ok(args: &[&str]) -> String {
    let o = run(args);
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn a_y_up_file_is_turned_with_up_y() {
    // The same raw storey written z-up and y-up (file (x, y, z) = (x, z, -y)): with `--up y`
    // the second gives the first's model.
    let d = tmp("up");
    let b = generate(&SynthOptions::for_difficulty(102, Difficulty::Easy));
    let raw = b.raw_cloud();
    let mut zup = String::from("x y z\n");
    let mut yup = String::from("x y z\n");
    for i in 0..raw.len() {
        let (x, y, z) = (raw.x[i], raw.y[i], raw.z[i]);
        zup += &format!("{x:.4} {y:.4} {z:.4}\n");
        yup += &format!("{x:.4} {z:.4} {:.4}\n", -y);
    }
    std::fs::write(d.join("z.txt"), zup).unwrap();
    std::fs::write(d.join("y.txt"), yup).unwrap();
    let spaces = |out: &str| {
        let m: spacewise_model::Model =
            serde_json::from_str(&std::fs::read_to_string(d.join(out).join("model.json")).unwrap())
                .unwrap();
        (m.spaces.len(), m.walls.len())
    };
    ok(&[
        "reconstruct",
        "--cloud",
        s(&d.join("z.txt")),
        "--out",
        s(&d.join("oz")),
    ]);
    ok(&[
        "reconstruct",
        "--cloud",
        s(&d.join("y.txt")),
        "--up",
        "y",
        "--out",
        s(&d.join("oy")),
    ]);
    assert_eq!(spaces("oz"), spaces("oy"));
    assert_eq!(spaces("oz").0, b.reference.spaces.len());
}

#[test]
fn an_e57_with_several_scans_is_segmented_from_its_poses() {
    let d = tmp("e57");
    let input = d.join("in");
    ok(&[
        "synth",
        "--seed",
        "104",
        "--difficulty",
        "medium",
        "--raw",
        "--formats",
        "e57,ply",
        "--out",
        s(&input),
    ]);
    let lab = d.join("labelled.ply");
    let e57 = input.join("cloud.e57");
    let out = ok(&["segment", "--cloud", s(&e57), "--out", s(&lab)]);
    assert!(out.contains("stations from the scan poses"), "{out}");
    let first = std::fs::read(&lab).unwrap();
    ok(&["segment", "--cloud", s(&e57), "--out", s(&lab)]);
    assert_eq!(std::fs::read(&lab).unwrap(), first, "deterministic");
    // Per-point classes against the truth.
    let json = ok(&[
        "eval",
        "--reference",
        s(&input.join("reference.json")),
        "--model",
        s(&input.join("reference.json")),
        "--truth",
        s(&input.join("truth.ply")),
        "--labelled",
        s(&lab),
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    for c in &v["classes"]["classes"].as_array().unwrap()[..3] {
        assert!(c["recall"].as_f64().unwrap() >= 0.95, "{c}");
        assert!(c["precision"].as_f64().unwrap() >= 0.95, "{c}");
    }
    // The labelled cloud goes back into reconstruct as it is; the raw one is segmented.
    let m = d.join("m");
    let out = ok(&["reconstruct", "--cloud", s(&lab), "--out", s(&m)]);
    assert!(!out.contains("segmented"), "{out}");
    let m2 = d.join("m2");
    let out = ok(&[
        "reconstruct",
        "--cloud",
        s(&input.join("cloud.ply")),
        "--out",
        s(&m2),
    ]);
    assert!(
        out.contains("segmented the cloud (no point has a class)"),
        "{out}"
    );
    for m in [&m, &m2] {
        let r = ok(&[
            "eval",
            "--raw",
            "--reference",
            s(&input.join("reference.json")),
            "--model",
            s(&m.join("model.json")),
        ]);
        let reference = std::fs::read_to_string(input.join("reference.json")).unwrap();
        let rooms = serde_json::from_str::<serde_json::Value>(&reference).unwrap()["spaces"]
            .as_array()
            .unwrap()
            .len();
        assert!(
            r.contains(&format!("rooms found (IoU >= 0.5): {rooms} of {rooms}")),
            "{r}"
        );
    }
}

#[test]
fn a_folder_of_scans_and_a_stations_file() {
    let d = tmp("folder");
    let b = generate(&SynthOptions::for_difficulty(101, Difficulty::Easy));
    let raw = b.raw_cloud();
    let scans = d.join("scans");
    std::fs::create_dir_all(&scans).unwrap();
    for k in 0..b.stations.len() as u32 {
        let mut c = PointCloud::default();
        for i in (0..raw.len()).filter(|&i| b.station_of[i] == k) {
            c.push([raw.x[i], raw.y[i], raw.z[i]], Class::Other, NO_SPACE);
        }
        let f = std::fs::File::create(scans.join(format!("scan_{k:03}.ply"))).unwrap();
        spacewise_cloud::ply::write_points(std::io::BufWriter::new(f), &c).unwrap();
    }
    let m = d.join("m");
    let out = ok(&["reconstruct", "--cloud", s(&scans), "--out", s(&m)]);
    assert!(
        out.contains(&format!(
            "one station per file ({} files)",
            b.stations.len()
        )),
        "{out}"
    );
    let stations = d.join("stations.csv");
    let f = std::fs::File::create(&stations).unwrap();
    spacewise_cloud::stations::write_csv(f, &b.stations).unwrap();
    let lab = d.join("labelled.laz");
    let out = ok(&[
        "segment",
        "--cloud",
        s(&scans),
        "--stations",
        s(&stations),
        "--out",
        s(&lab),
    ]);
    assert!(
        out.contains(&format!("{} rooms", b.reference.spaces.len())),
        "{out}"
    );
    assert!(out.contains("stations from"), "{out}");
}

#[test]
fn a_cloud_without_walls_fails_and_writes_nothing() {
    let d = tmp("nowalls");
    let cloud = d.join("slabs.ply");
    let f = std::fs::File::create(&cloud).unwrap();
    spacewise_cloud::ply::write_points(f, &slab_cloud(false, true)).unwrap();
    let lab = d.join("labelled.ply");
    let o = run(&["segment", "--cloud", s(&cloud), "--out", s(&lab)]);
    assert_eq!(o.status.code(), Some(1));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("slabs.ply: no walls found"), "{e}");
    assert!(!lab.exists());
    let m = d.join("m");
    let o = run(&["reconstruct", "--cloud", s(&cloud), "--out", s(&m)]);
    assert_eq!(o.status.code(), Some(1));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("slabs.ply: no point has a class, so it was segmented, and no walls found"),
        "{e}"
    );
    assert!(!m.join("model.json").exists());
    let o = run(&[
        "segment",
        "--cloud",
        s(&cloud),
        "--out",
        s(&d.join("x.txt")),
    ]);
    assert_eq!(o.status.code(), Some(1), "an output format without classes");
}
