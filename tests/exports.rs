//! Every IFC and glTF we write, checked by independent tools: IfcOpenShell
//! (`scripts/check_ifc.py`) and the Khronos glTF validator (`scripts/check_glb.js`), on the demo
//! building, a rotated one, a georeferenced one at x ≈ 691 000, y ≈ 5 334 000, and reference
//! models with doors and windows, exported from their model.json.
//!
//! The tools live in `.venv` and `.tools` (`scripts/setup-checkers.sh`, which `.ci/run` calls;
//! or `$SPACEWISE_PYTHON`). Without them the test says so, and passes only outside CI.

mod scratch;
use scratch::Scratch;
mod common;
mod unchecked;

use std::process::Command;

fn run(args: &[&str]) {
    let o = Command::new(env!("CARGO_BIN_EXE_spacewise"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// Reconstructs the building synthesised in `dir` and exports its reference, adding both
/// (model.json, model.ifc) pairs to `pairs`.
fn reconstruct_and_export(dir: &str, pairs: &mut Vec<String>) {
    run(&[
        "reconstruct",
        "--cloud",
        &format!("{dir}/cloud.ply"),
        "--out",
        &format!("{dir}/out"),
    ]);
    run(&[
        "export",
        "--model",
        &format!("{dir}/reference.json"),
        "--ifc",
        &format!("{dir}/reference.ifc"),
    ]);
    for f in ["out/model", "reference"] {
        pairs.push(format!("{dir}/{f}.json"));
        pairs.push(format!("{dir}/{f}.ifc"));
    }
}

#[test]
fn ifcopenshell_accepts_our_ifc() {
    let Some(py) = common::ifc_python("the IFC output") else {
        return;
    };
    let d = Scratch::new("ifc");
    let p = |s: &str| d.join(s).to_str().unwrap().to_string();
    run(&["demo", "--out", &p("demo")]);
    let mut pairs = vec![p("demo/model.json"), p("demo/model.ifc")];
    for (seed, difficulty, extra) in [
        ("21", "medium", vec!["--rotation", "28"]),
        ("22", "hard", vec!["--offset", "691000,5334000,480"]),
        // Walls in any direction: a wing at 30-45°, a diagonal store, oblique joins.
        ("23", "medium", vec!["--layout", "angled"]),
    ] {
        let dir = p(&format!("b{seed}"));
        let mut a = vec![
            "synth",
            "--seed",
            seed,
            "--difficulty",
            difficulty,
            "--points",
            "200000",
            "--out",
            &dir,
        ];
        a.extend(extra);
        run(&a);
        reconstruct_and_export(&dir, &mut pairs);
    }
    // Issue 11: a building of two storeys, reconstructed and as the generator's reference.
    let dir = p("s23");
    run(&[
        "synth",
        "--seed",
        "23",
        "--difficulty",
        "medium",
        "--points",
        "150000",
        "--storeys",
        "2",
        "--formats",
        "ply",
        "--out",
        &dir,
    ]);
    reconstruct_and_export(&dir, &mut pairs);
    let ifc = std::fs::read_to_string(format!("{dir}/out/model.ifc")).unwrap();
    assert_eq!(ifc.matches("=IFCBUILDINGSTOREY(").count(), 2);
    assert!(ifc.contains(".FLOOR.") && ifc.contains(".ROOF."));
    let ifc = std::fs::read_to_string(d.join("b22/out/model.ifc")).unwrap();
    assert!(ifc.contains("IFCMAPCONVERSION") && ifc.contains("IFCPROJECTEDCRS('EPSG:25832'"));
    // Issue 27: columns and pilasters, as the generator's reference has them.
    let dir = p("c24");
    run(&[
        "synth",
        "--seed",
        "24",
        "--columns",
        "--points",
        "100000",
        "--formats",
        "ply",
        "--out",
        &dir,
    ]);
    let (json, ifc) = (
        format!("{dir}/reference.json"),
        format!("{dir}/reference.ifc"),
    );
    run(&["export", "--model", &json, "--ifc", &ifc]);
    let text = std::fs::read_to_string(&ifc).unwrap();
    assert!(
        text.contains("=IFCCOLUMN(")
            && text.contains(".PILASTER.")
            && text.contains("=IFCCOLUMNTYPE("),
        "the columns are not in the IFC"
    );
    pairs.extend([json, ifc]);
    common::check_ifc(&py, &pairs);
}

#[test]
fn ifc_is_byte_identical_for_the_same_model() {
    let d = Scratch::new("ifc-det");
    let p = |s: &str| d.join(s).to_str().unwrap().to_string();
    run(&[
        "synth",
        "--seed",
        "5",
        "--points",
        "100000",
        "--out",
        &p("b"),
    ]);
    std::fs::create_dir_all(d.join("x")).unwrap();
    std::fs::create_dir_all(d.join("y")).unwrap();
    run(&[
        "export",
        "--model",
        &p("b/reference.json"),
        "--ifc",
        &p("x/m.ifc"),
    ]);
    run(&[
        "export",
        "--model",
        &p("b/reference.json"),
        "--ifc",
        &p("y/m.ifc"),
    ]);
    let (a, b) = (
        std::fs::read(d.join("x/m.ifc")).unwrap(),
        std::fs::read(d.join("y/m.ifc")).unwrap(),
    );
    assert!(a == b, "two exports of one model differ");
}
