//! Real buildings' IFC models (`../shared/ifc`, beside the repository) read by `spacewise-ifc`:
//! every one read without error into a model that validates, its storeys, spaces, walls, doors
//! and windows counted as IfcOpenShell counts them, and each wall's axis, thickness, height and
//! base within 0.01 m of IfcOpenShell's own geometry (`scripts/ifc_reference.py`: the smallest
//! rectangle around its body in plan, straight box or not).
//!
//! The folder must be there (else the test fails; `SPACEWISE_NO_SHARED=1` to run without it).
//! IfcOpenShell comes from `.venv` (`scripts/setup-checkers.sh`) or `$SPACEWISE_PYTHON`: without
//! it the wall comparison says so and passes only outside CI, as the other checks of IFC do;
//! the counts are checked against the folder's README (IfcOpenShell's counts) either way.
//!
//! Through the binary: a generated building's reference exported to IFC and imported again
//! gives its walls, openings and spaces back; `import` writes a model.json and names what it
//! left out; `eval --reference X.ifc` scores as `eval --reference imported.json` does.

#[allow(dead_code)]
mod common;
mod scratch;
mod unchecked;
use scratch::Scratch;

use spacewise_model::{Model, OpeningKind};
use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;
use std::time::Instant;

/// IfcOpenShell's counts of the shared models (their README): storeys, spaces, walls, doors,
/// windows.
const COUNTS: [(&str, [usize; 5]); 5] = [
    ("fzk-haus.ifc", [2, 7, 13, 5, 11]),
    ("sample-house.ifc", [2, 4, 5, 3, 4]),
    ("tall-building.ifc", [5, 3, 24, 5, 21]),
    ("revit-example.ifc", [2, 1, 17, 0, 0]),
    ("ifcopenhouse.ifc", [1, 0, 4, 1, 5]),
];

/// What the model says: storeys, spaces, walls, doors, windows.
fn model_counts(m: &Model) -> [usize; 5] {
    let of = |k| m.openings.iter().filter(|o| o.kind == k).count();
    [
        m.storeys.len(),
        m.spaces.len(),
        m.walls.len(),
        of(OpeningKind::Door),
        of(OpeningKind::Window),
    ]
}

fn name(p: &Path) -> String {
    p.file_name().unwrap().to_string_lossy().into_owned()
}

#[test]
fn every_shared_model_is_read_and_counted() {
    for path in common::shared_ifc() {
        let t = Instant::now();
        let r = spacewise_ifc::read_path(&path).unwrap_or_else(|e| panic!("{}: {e}", name(&path)));
        let dt = t.elapsed().as_secs_f64();
        r.model.validate().unwrap();
        let c = r.counts;
        let file = [c.storeys, c.spaces, c.walls, c.doors, c.windows];
        let said = model_counts(&r.model);
        println!(
            "{}: {} in {dt:.3} s; file {file:?}, model {said:?}, {} elements, warnings {:?}",
            name(&path),
            r.schema,
            r.elements.len(),
            r.warning_counts()
        );
        assert!(!r.elements.is_empty(), "{}: no triangles", name(&path));
        if let Some((_, want)) = COUNTS.iter().find(|(n, _)| *n == name(&path)) {
            assert_eq!(file, *want, "{}: counts in the file", name(&path));
            assert_eq!(said, *want, "{}: counts in the model", name(&path));
        }
        // every element's triangles index its vertices, all finite
        for e in &r.elements {
            let n = e.vertices.len() as u32;
            assert!(e.triangles.iter().flatten().all(|&i| i < n), "{}", e.id);
            assert!(
                e.vertices.iter().flatten().all(|v| v.is_finite()),
                "{}",
                e.id
            );
        }
        // each opening inside its wall
        for o in &r.model.openings {
            let w = r.model.walls.iter().find(|w| w.id == o.wall).unwrap();
            assert!(
                o.offset - o.width / 2.0 >= -1e-9 && o.offset + o.width / 2.0 <= w.length() + 1e-9,
                "{}",
                o.id
            );
            assert!(o.sill + o.height <= w.height + 1e-9, "{}", o.id);
        }
    }
}

/// The distance from `p` to `q`.
fn dist(p: [f64; 2], q: &serde_json::Value) -> f64 {
    let q = [q[0].as_f64().unwrap(), q[1].as_f64().unwrap()];
    (p[0] - q[0]).hypot(p[1] - q[1])
}

#[test]
fn walls_agree_with_ifcopenshell() {
    let Some(py) = common::ifc_python("walls read from IFC") else {
        return;
    };
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/ifc_reference.py");
    for path in common::shared_ifc() {
        let o = Command::new(&py).arg(&script).arg(&path).output().unwrap();
        assert!(
            o.status.success(),
            "{}: {}",
            name(&path),
            String::from_utf8_lossy(&o.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let r = spacewise_ifc::read_path(&path).unwrap();
        let c = &v["counts"];
        let theirs: Vec<usize> = ["storeys", "spaces", "walls", "doors", "windows"]
            .iter()
            .map(|k| c[k].as_u64().unwrap() as usize)
            .collect();
        assert_eq!(
            model_counts(&r.model).to_vec(),
            theirs,
            "{}: counts",
            name(&path)
        );
        let mut worst: BTreeMap<&str, (f64, String)> = BTreeMap::new();
        let mut skipped = Vec::new();
        for (id, w) in v["walls"].as_object().unwrap() {
            let ours = r.model.walls.iter().find(|x| &x.id == id);
            let ours = ours.unwrap_or_else(|| panic!("{}: wall {id} not read", name(&path)));
            // a body that is not a straight box (IfcOpenShell's vertices off its long faces)
            // is still its smallest rectangle on both sides: compared too, and counted
            if !w["straight"].as_bool().unwrap() {
                skipped.push(id.clone());
            }
            let [a, b] = ours.axis;
            let (e0, e1) = (&w["axis"][0], &w["axis"][1]);
            let axis = (dist(a, e0).max(dist(b, e1))).min(dist(a, e1).max(dist(b, e0)));
            for (k, d) in [
                ("axis", axis),
                (
                    "thickness",
                    (ours.thickness - w["thickness"].as_f64().unwrap()).abs(),
                ),
                (
                    "height",
                    (ours.height - w["height"].as_f64().unwrap()).abs(),
                ),
                (
                    "base",
                    (ours.base_elevation - w["base"].as_f64().unwrap()).abs(),
                ),
            ] {
                let e = worst.entry(k).or_insert((0.0, String::new()));
                if d >= e.0 {
                    *e = (d, id.clone());
                }
            }
        }
        println!(
            "{}: {} walls against IfcOpenShell, {} of them not straight boxes {skipped:?}; worst {worst:?}",
            name(&path),
            v["walls"].as_object().unwrap().len(),
            skipped.len()
        );
        for (k, (d, id)) in &worst {
            assert!(
                *d <= 0.01,
                "{}: wall {id}'s {k} differs by {d:.4} m",
                name(&path)
            );
        }
        assert!(
            v["unmeshed"].as_array().unwrap().is_empty(),
            "{}: {}",
            name(&path),
            v["unmeshed"]
        );
    }
}

fn spacewise(args: &[&std::ffi::OsStr]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_spacewise"))
        .args(args)
        .output()
        .unwrap()
}

macro_rules! args {
    ($($a:expr),* $(,)?) => { &[$(std::ffi::OsStr::new(&$a)),*] };
}

fn ok(o: &std::process::Output) -> String {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn model(p: &Path) -> Model {
    Model::from_json(&std::fs::read_to_string(p).unwrap()).unwrap()
}

/// A generated building of two storeys, exported to IFC by `spacewise export` and imported
/// again: the same storeys, walls (axis, thickness, height, base), openings and spaces.
#[test]
fn export_then_import_gives_the_model_back() {
    let d = Scratch::new("ifc-roundtrip");
    let dir = d.join("b");
    ok(&spacewise(args![
        "synth",
        "--seed",
        "5",
        "--storeys",
        "2",
        "--formats",
        "txt",
        "--out",
        dir
    ]));
    round_trip(&d, &dir);
}

/// As [`export_then_import_gives_the_model_back`], walls in any direction (a wing at 30-45°,
/// diagonal walls) turned a further 17°.
#[test]
fn export_then_import_angled_walls() {
    let d = Scratch::new("ifc-roundtrip-angled");
    let dir = d.join("b");
    ok(&spacewise(args![
        "synth",
        "--seed",
        "8",
        "--layout",
        "angled",
        "--rotation",
        "17",
        "--formats",
        "txt",
        "--out",
        dir
    ]));
    round_trip(&d, &dir);
}

fn round_trip(d: &Path, dir: &Path) {
    let reference = dir.join("reference.json");
    let ifc = d.join("b.ifc");
    ok(&spacewise(args![
        "export", "--model", reference, "--ifc", ifc
    ]));
    let imported = d.join("imported.json");
    let out = ok(&spacewise(args!["import", ifc, "--out", imported]));
    println!("{out}");
    assert!(out.contains("in the model (of those in the file)"), "{out}");
    let (a, b) = (model(&reference), model(&imported));
    // a model of one storey may name none; its IFC has one
    assert_eq!(a.storeys.len().max(1), b.storeys.len());
    for (x, y) in a.storeys.iter().zip(&b.storeys) {
        assert!((x.elevation - y.elevation).abs() < 1e-3, "{x:?} {y:?}");
    }
    assert_eq!(a.walls.len(), b.walls.len());
    assert_eq!(a.openings.len(), b.openings.len());
    assert_eq!(a.spaces.len(), b.spaces.len());
    let close = |p: [f64; 2], q: [f64; 2]| (p[0] - q[0]).hypot(p[1] - q[1]) < 1e-3;
    for w in &a.walls {
        let v = b
            .walls
            .iter()
            .find(|v| {
                (close(w.axis[0], v.axis[0]) && close(w.axis[1], v.axis[1]))
                    || (close(w.axis[0], v.axis[1]) && close(w.axis[1], v.axis[0]))
            })
            .unwrap_or_else(|| panic!("wall {} ({:?}) not imported", w.id, w.axis));
        assert!((w.thickness - v.thickness).abs() < 1e-3, "{}", w.id);
        assert!((w.height - v.height).abs() < 1e-3, "{}", w.id);
        assert!(
            (w.base_elevation - v.base_elevation).abs() < 1e-3,
            "{}",
            w.id
        );
        // its openings, measured from whichever end the import starts the axis at
        let flip = !close(w.axis[0], v.axis[0]);
        let mut ours: Vec<[f64; 4]> = a
            .openings
            .iter()
            .filter(|o| o.wall == w.id)
            .map(|o| [o.offset, o.width, o.sill, o.height])
            .collect();
        let mut theirs: Vec<[f64; 4]> = b
            .openings
            .iter()
            .filter(|o| o.wall == v.id)
            .map(|o| {
                let off = if flip {
                    v.length() - o.offset
                } else {
                    o.offset
                };
                [off, o.width, o.sill, o.height]
            })
            .collect();
        ours.sort_by(|p, q| p[0].total_cmp(&q[0]));
        theirs.sort_by(|p, q| p[0].total_cmp(&q[0]));
        assert_eq!(ours.len(), theirs.len(), "openings of {}", w.id);
        for (p, q) in ours.iter().zip(&theirs) {
            assert!(
                p.iter().zip(q).all(|(x, y)| (x - y).abs() < 2e-3),
                "{}: {p:?} {q:?}",
                w.id
            );
        }
    }
    for s in &a.spaces {
        let best = b
            .spaces
            .iter()
            .map(|t| spacewise_eval::iou(&s.polygon, &t.polygon))
            .fold(0.0, f64::max);
        assert!(best > 0.99, "space {}: IoU {best}", s.id);
    }

    // eval against the IFC is eval against the imported model.json
    let scores = |r: &Path| -> serde_json::Value {
        let o = spacewise(args![
            "eval",
            "--reference",
            r,
            "--model",
            reference,
            "--json"
        ]);
        serde_json::from_str(&ok(&o)).unwrap()
    };
    let (x, y) = (scores(&ifc), scores(&imported));
    same_numbers(&x, &y, "");
}

/// Every number of `a` within 0.001 of `b`'s, the rest equal.
fn same_numbers(a: &serde_json::Value, b: &serde_json::Value, at: &str) {
    use serde_json::Value::*;
    match (a, b) {
        (Number(x), Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            assert!((x - y).abs() <= 1e-3, "{at}: {x} against {y}");
        }
        (Array(x), Array(y)) => {
            assert_eq!(x.len(), y.len(), "{at}");
            for (i, (p, q)) in x.iter().zip(y).enumerate() {
                same_numbers(p, q, &format!("{at}[{i}]"));
            }
        }
        (Object(x), Object(y)) => {
            assert_eq!(x.len(), y.len(), "{at}");
            for (k, p) in x {
                same_numbers(p, &y[k], &format!("{at}.{k}"));
            }
        }
        _ => assert_eq!(a, b, "{at}"),
    }
}

/// `import` and `eval --reference X.ifc` on the shared models: a model.json that reads back,
/// the summary naming what was left out, and eval of the IFC as of the imported json.
#[test]
fn import_and_eval_the_shared_models() {
    let d = Scratch::new("ifc-import");
    for path in common::shared_ifc() {
        let json = d.join(format!("{}.json", name(&path)));
        let out = ok(&spacewise(args!["import", path, "--out", json]));
        println!("{out}");
        assert!(out.contains("wrote"), "{out}");
        let m = model(&json);
        assert!(!m.walls.is_empty(), "{}", name(&path));
        let scores = |r: &Path| -> serde_json::Value {
            let o = spacewise(args!["eval", "--reference", r, "--model", json, "--json"]);
            serde_json::from_str(&ok(&o)).unwrap()
        };
        same_numbers(&scores(&path), &scores(&json), &name(&path));
    }
    // not an IFC: one line naming the file, exit 1
    let bad = d.join("bad.ifc");
    std::fs::write(&bad, "not ifc").unwrap();
    let o = spacewise(args!["import", bad, "--out", d.join("bad.json")]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("bad.ifc") && err.contains("not an IFC file"),
        "{err}"
    );
    assert!(!d.join("bad.json").exists());
}

/// Broken files (a shared model cut short, records garbled) read to a model or an error,
/// never a panic.
#[test]
fn broken_files_do_not_panic() {
    let Some(path) = common::shared_ifc()
        .into_iter()
        .find(|p| name(p) == "ifcopenhouse.ifc")
    else {
        return;
    };
    let bytes = std::fs::read(&path).unwrap();
    let mut cases: Vec<Vec<u8>> = (1..16)
        .map(|k| bytes[..bytes.len() * k / 16].to_vec())
        .collect();
    for k in 1..16 {
        let mut b = bytes.clone();
        let at = b.len() * k / 16;
        for (i, c) in b[at..].iter_mut().take(400).enumerate() {
            if i % 7 == 0 {
                *c = b"#(),.'$*1eE-"[(i / 7 + k) % 12];
            }
        }
        cases.push(b);
    }
    let (mut read, mut refused) = (0, 0);
    for b in &cases {
        match spacewise_ifc::read(b) {
            Ok(r) => {
                r.model.validate().unwrap();
                read += 1;
            }
            Err(_) => refused += 1,
        }
    }
    println!("{read} broken files read, {refused} refused");
}
