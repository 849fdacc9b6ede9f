//! Every file the writers can produce is valid, whatever model they are given (issue 15):
//! property tests (proptest) over odd models — zero-height and zero-area rooms, one-wall and
//! empty models, walls of zero length, NaN and infinite numbers, huge and georeferenced
//! coordinates, self-crossing and clockwise polygons, openings outside their walls.
//!
//! In process, with shrinking: the sanitizer is idempotent, and `model.json`, the IFC, the glTF
//! and the SVG hold no NaN, infinity or null, and no extrusion, profile or quantity that IFC
//! forbids. Then a fixed sample of the same models and the hand-picked cases below is written
//! out and checked by IfcOpenShell (`scripts/validate_ifc.py`: the `ifcopenshell.validate
//! --rules` checks, and a shape for every product) and by the Khronos glTF validator: 0 errors.
//! The tools come from `scripts/setup-checkers.sh`; without them the checks say so loudly, and
//! fail in CI.

mod scratch;
mod unchecked;
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use scratch::Scratch;
use spacewise_export::{glb, ifc, sanitize::sanitize, svg};
use spacewise_model::{Label, Model, Opening, OpeningKind, Space, Wall, WallKind};
use std::path::{Path, PathBuf};
use std::process::Command;

/// A coordinate: mostly a building's, sometimes degenerate or far away.
fn coordinate() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => -30.0..30.0f64,
        1 => Just(0.0),
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => 1e7..2e9f64,
    ]
}

/// A thickness, height or width: mostly sound, sometimes zero, negative, tiny, NaN or huge.
fn size() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => 0.05..4.0f64,
        1 => Just(0.0),
        1 => Just(-0.2),
        1 => Just(1e-4),
        1 => Just(f64::NAN),
        1 => Just(2e4),
    ]
}

fn point() -> impl Strategy<Value = [f64; 2]> {
    [coordinate(), coordinate()]
}

/// A polygon: a rectangle or an L (sound), or any few points (often crossing or flat).
fn polygon() -> impl Strategy<Value = Vec<[f64; 2]>> {
    prop_oneof![
        3 => (point(), 0.0..8.0f64, 0.0..8.0f64).prop_map(|(p, w, h)| vec![
            p,
            [p[0] + w, p[1]],
            [p[0] + w, p[1] + h],
            [p[0], p[1] + h],
        ]),
        1 => (point(), 1.0..8.0f64).prop_map(|(p, s)| vec![
            p,
            [p[0] + s, p[1]],
            [p[0] + s, p[1] + s / 2.0],
            [p[0] + s / 2.0, p[1] + s / 2.0],
            [p[0] + s / 2.0, p[1] + s],
            [p[0], p[1] + s],
        ]),
        2 => prop::collection::vec(point(), 0..7),
    ]
}

fn label() -> impl Strategy<Value = Label> {
    prop_oneof![
        (0..20i64).prop_map(Label::Int),
        prop::sample::select(vec!["Room 1", "Büro 'A'", "hall\\2", "", "寝室"])
            .prop_map(|s| Label::Text(s.to_string())),
    ]
}

/// A storey of up to six walls, four spaces and three openings, perhaps georeferenced.
fn model() -> impl Strategy<Value = Model> {
    let wall = (
        point(),
        prop_oneof![3 => (-6.0..6.0f64, -6.0..6.0f64), 1 => Just((0.0, 0.0))],
        size(),
        size(),
        prop_oneof![4 => 0.0..4.0f64, 1 => coordinate()],
        any::<bool>(),
        prop::collection::vec(0..4usize, 0..3),
    );
    let space = (polygon(), label(), 0.0..4.0f64, size(), any::<bool>());
    let opening = (
        0..6usize,
        -1.0..6.0f64,
        size(),
        size(),
        -0.5..2.0f64,
        any::<bool>(),
    );
    (
        prop::collection::vec(wall, 0..6),
        prop::collection::vec(space, 0..4),
        prop::collection::vec(opening, 0..3),
        prop_oneof![
            3 => Just([0.0, 0.0, 0.0]),
            1 => Just([691_000.0, 5_334_000.0, 480.0]),
        ],
    )
        .prop_map(|(walls, spaces, openings, off)| {
            let mut m = Model::default();
            let shift = |p: [f64; 2]| [p[0] + off[0], p[1] + off[1]];
            for (k, (a, (dx, dy), t, h, z, ext, sp)) in walls.into_iter().enumerate() {
                m.walls.push(Wall {
                    id: format!("W{}", k + 1),
                    axis: [shift(a), shift([a[0] + dx, a[1] + dy])],
                    thickness: t,
                    height: h,
                    base_elevation: z + off[2],
                    kind: if ext {
                        WallKind::Exterior
                    } else {
                        WallKind::Interior
                    },
                    spaces: sp.iter().map(|s| format!("S{}", s + 1)).collect(),
                    evidence: None,
                    storey: None,
                });
            }
            for (k, (poly, l, z, h, cw)) in spaces.into_iter().enumerate() {
                let mut poly: Vec<[f64; 2]> = poly.into_iter().map(shift).collect();
                if cw {
                    poly.reverse();
                }
                let area = spacewise_model::geom::area(&poly).abs();
                m.spaces.push(Space {
                    id: format!("S{}", k + 1),
                    source_label: l,
                    polygon: poly,
                    floor_elevation: z + off[2],
                    height: h,
                    area,
                    reliability: 1.0,
                    storey: None,
                });
            }
            for (k, (w, offset, width, height, sill, door)) in openings.into_iter().enumerate() {
                m.openings.push(Opening {
                    id: format!("O{}", k + 1),
                    wall: format!("W{}", w + 1),
                    kind: if door {
                        OpeningKind::Door
                    } else {
                        OpeningKind::Window
                    },
                    offset,
                    width,
                    height,
                    sill,
                    spaces: vec!["S1".into()],
                    evidence: None,
                    storey: None,
                });
            }
            m.connectivity = m.derive_connectivity();
            m
        })
}

/// Whether a JSON value holds a null anywhere.
fn has_null(v: &serde_json::Value) -> bool {
    match v {
        serde_json::Value::Null => true,
        serde_json::Value::Array(a) => a.iter().any(has_null),
        serde_json::Value::Object(o) => o.values().any(has_null),
        _ => false,
    }
}

/// The STEP text without its strings (names and GlobalIds may spell anything).
fn outside_strings(step: &str) -> String {
    let mut out = String::with_capacity(step.len());
    let mut inside = false;
    for c in step.chars() {
        if c == '\'' {
            inside = !inside;
        } else if !inside {
            out.push(c);
        }
    }
    out
}

/// The entities of a STEP file named `kind`, each as its attribute text.
fn entities<'a>(ifc: &'a str, kind: &str) -> Vec<&'a str> {
    let tag = format!("={kind}(");
    ifc.lines()
        .filter_map(|l| l.find(&tag).map(|i| &l[i + tag.len()..l.len() - 2]))
        .collect()
}

/// The last attribute of an entity's text, as a number.
fn last_real(attrs: &str) -> f64 {
    attrs.rsplit(',').next().unwrap().trim().parse().unwrap()
}

/// The model's four files, with every property the validators would check that can be checked
/// here; returns them (IFC, glTF) for the external tools.
fn write_checked(m: &Model) -> Result<(String, Vec<u8>), TestCaseError> {
    let clean = sanitize(m);
    let again = sanitize(&clean.model);
    prop_assert!(
        again.repairs.is_empty(),
        "not idempotent: {:?}",
        again.repairs
    );
    prop_assert_eq!(&again.model, &clean.model);
    let json = clean.model.to_json();
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    prop_assert!(!has_null(&v), "null in model.json: {json}");
    prop_assert_eq!(
        Model::from_json(&json)
            .map(|_| ())
            .map_err(|e| e.to_string()),
        Ok(())
    );
    let ifc = ifc::write(m, &ifc::IfcOptions::default());
    let numbers = outside_strings(&ifc).to_lowercase();
    prop_assert!(
        !numbers.contains("nan") && !numbers.contains("inf"),
        "NaN or inf in the IFC"
    );
    for a in entities(&ifc, "IFCEXTRUDEDAREASOLID") {
        prop_assert!(last_real(a) > 0.0, "extrusion depth: {a}");
    }
    for a in entities(&ifc, "IFCRECTANGLEPROFILEDEF") {
        let dims: Vec<f64> = a
            .rsplitn(3, ',')
            .take(2)
            .map(|x| x.parse().unwrap())
            .collect();
        prop_assert!(dims.iter().all(|&d| d > 0.0), "profile: {a}");
    }
    for kind in ["IFCQUANTITYLENGTH", "IFCQUANTITYAREA", "IFCQUANTITYVOLUME"] {
        for a in entities(&ifc, kind) {
            let v: f64 = a.split(',').nth(3).unwrap().parse().unwrap();
            prop_assert!(v >= 0.0, "{kind}: {a}");
        }
    }
    prop_assert!(!ifc.contains("=IFCPOLYLINE(());"), "an empty polyline");
    let g = glb::write(m);
    let jl = u32::from_le_bytes(g[12..16].try_into().unwrap()) as usize;
    let doc: serde_json::Value = serde_json::from_slice(&g[20..20 + jl]).unwrap();
    prop_assert!(!has_null(&doc), "null in the glTF");
    for acc in doc["accessors"].as_array().into_iter().flatten() {
        prop_assert!(acc["count"].as_u64().unwrap() > 0);
    }
    let plan = svg::plan(m, None, 0);
    prop_assert!(
        !plan.contains("NaN") && !plan.contains("inf\""),
        "NaN or inf in the SVG"
    );
    Ok((ifc, g))
}

proptest! {
    // Failures are shown shrunk, not saved into the source tree.
    #![proptest_config(ProptestConfig { cases: 400, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn odd_models_give_valid_files(m in model()) {
        write_checked(&m)?;
    }
}

/// A room with its four walls, at `at`, `height` high.
fn room(at: [f64; 3], height: f64) -> Model {
    let o = |x: f64, y: f64| [at[0] + x, at[1] + y];
    let wall = |id: &str, a, b| Wall {
        id: id.into(),
        axis: [a, b],
        thickness: 0.2,
        height: 2.6,
        base_elevation: at[2],
        kind: WallKind::Exterior,
        spaces: vec!["S1".into()],
        evidence: None,
        storey: None,
    };
    Model {
        walls: vec![
            wall("W1", o(0.0, 0.0), o(5.0, 0.0)),
            wall("W2", o(5.0, 0.0), o(5.0, 4.0)),
            wall("W3", o(5.0, 4.0), o(0.0, 4.0)),
            wall("W4", o(0.0, 4.0), o(0.0, 0.0)),
        ],
        spaces: vec![Space::new(
            "S1",
            Label::Int(1),
            vec![o(0.1, 0.1), o(4.9, 0.1), o(4.9, 3.9), o(0.1, 3.9)],
            at[2],
            height,
        )],
        ..Model::default()
    }
}

/// The odd models named in issue 15, written by hand.
fn hand_picked() -> Vec<(&'static str, Model)> {
    let mut one_wall = Model::default();
    one_wall.walls.push(room([0.0; 3], 2.6).walls.remove(0));
    let mut lone_zero = room([0.0; 3], 0.0);
    lone_zero.walls.clear();
    lone_zero.walls.push(one_wall.walls[0].clone());
    lone_zero.walls[0].spaces.clear();
    // A georeferenced two-storey model whose upper storey's ceiling was not seen, with a wall
    // of zero length and one of NaN thickness (the failing IFC).
    let mut two = room([691_000.0, 5_334_000.0, 480.0], 2.6);
    let mut upper = room([691_000.0, 5_334_000.0, 483.2], 0.0);
    for w in &mut upper.walls {
        w.id = format!("U{}", w.id);
        w.spaces = vec!["S2".into()];
        w.height = 0.0;
    }
    upper.spaces[0].id = "S2".into();
    upper.spaces[0].source_label = Label::Int(2);
    two.walls.extend(upper.walls);
    two.spaces.extend(upper.spaces);
    let mut stub = two.walls[0].clone();
    stub.id = "W9".into();
    stub.axis[1] = stub.axis[0];
    two.walls.push(stub);
    two.walls[1].thickness = f64::NAN;
    // Issue 11: the same building with its storeys (listed upper first) and slabs, one of NaN
    // thickness and one naming a storey the model lacks, a wall naming an unknown storey.
    let mut storeys = two.clone();
    let st = |index, name: &str, elevation, height| spacewise_model::Storey {
        index,
        name: name.into(),
        elevation,
        height,
    };
    storeys.storeys = vec![st(0, "Upper", 483.2, 0.0), st(1, "Ground", 480.0, 2.6)];
    for w in &mut storeys.walls {
        w.storey = Some(
            if w.id.starts_with('U') {
                "Upper"
            } else {
                "Ground"
            }
            .into(),
        );
    }
    storeys.walls[2].storey = Some("Attic".into());
    storeys.spaces[0].storey = Some("Ground".into());
    storeys.spaces[1].storey = Some("Upper".into());
    let outline = storeys.spaces[0].polygon.clone();
    let slab = |id: &str, kind, storey: &str, top, thickness| spacewise_model::Slab {
        id: id.into(),
        kind,
        storey: storey.into(),
        polygon: outline.clone(),
        top,
        thickness,
        thickness_source: spacewise_model::Source::Assumed,
    };
    use spacewise_model::SlabKind::{Floor, Roof};
    storeys.slabs = vec![
        slab("F1", Floor, "Ground", 480.0, 0.25),
        slab("F2", Floor, "Upper", 483.2, 0.6),
        slab("F3", Roof, "Upper", 483.5, f64::NAN),
        slab("F4", Roof, "Attic", 490.0, 0.3),
    ];
    let mut huge = room([9.9e7, -9.9e7, 1e4], 2.6);
    huge.walls[2].axis[1] = [f64::INFINITY, 0.0];
    vec![
        ("empty", Model::default()),
        ("one-wall", one_wall),
        ("zero-height-room", room([0.0; 3], 0.0)),
        ("zero-height-room-alone", lone_zero),
        ("two-storeys-georeferenced", two),
        ("storeys-and-slabs", storeys),
        ("huge-coordinates", huge),
    ]
}

/// The Python of `scripts/setup-checkers.sh`'s `.venv` (or `$SPACEWISE_PYTHON`); without it the
/// check is skipped loudly outside CI and fails in CI.
fn checker(what: &str) -> Option<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let p = match what {
        "python" => std::env::var("SPACEWISE_PYTHON")
            .map(PathBuf::from)
            .unwrap_or_else(|_| root.join(".venv/bin/python")),
        _ => root.join(".tools/node_modules/gltf-validator"),
    };
    if p.exists() {
        return Some(p);
    }
    unchecked::unchecked(
        &format!("odd models with {what}"),
        "the checker is not installed (run scripts/setup-checkers.sh)",
    );
    None
}

/// A fixed sample of generated models (the same on every run) and the hand-picked ones, each
/// written as IFC and glTF into `dir`; returns the file stems.
fn write_sample(dir: &Path, generated: usize) -> Vec<String> {
    let _ = std::fs::remove_dir_all(dir);
    std::fs::create_dir_all(dir).unwrap();
    let mut runner = TestRunner::new_with_rng(
        Config::default(),
        TestRng::deterministic_rng(RngAlgorithm::ChaCha),
    );
    let strategy = model();
    let mut models: Vec<(String, Model)> = hand_picked()
        .into_iter()
        .map(|(n, m)| (n.to_string(), m))
        .collect();
    for k in 0..generated {
        let m = strategy.new_tree(&mut runner).unwrap().current();
        models.push((format!("generated-{k:02}"), m));
    }
    let mut stems = Vec::new();
    for (name, m) in models {
        let (ifc, g) = write_checked(&m).unwrap_or_else(|e| panic!("{name}: {e}"));
        // The raw model beside its files, to reproduce a failure (NaN written as a string).
        std::fs::write(dir.join(format!("{name}.txt")), format!("{m:?}")).unwrap();
        std::fs::write(dir.join(format!("{name}.ifc")), ifc).unwrap();
        std::fs::write(dir.join(format!("{name}.glb")), g).unwrap();
        stems.push(name);
    }
    stems
}

fn sample_dir(what: &str) -> Scratch {
    Scratch::new(&format!("odd-{what}"))
}

#[test]
fn ifcopenshell_finds_no_error_in_odd_models() {
    let Some(py) = checker("python") else { return };
    let dir = sample_dir("ifc");
    let stems = write_sample(&dir, 48);
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/validate_ifc.py");
    let o = Command::new(py)
        .arg(script)
        .args(stems.iter().map(|s| dir.join(format!("{s}.ifc"))))
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    let summary = out.lines().last().unwrap_or_default().to_string();
    println!("{summary}");
    assert!(
        o.status.success() && summary == format!("{} files, 0 errors", stems.len()),
        "{out}{}",
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn the_validator_command_accepts_the_hand_picked_models() {
    let Some(py) = checker("python") else { return };
    let dir = sample_dir("cli");
    let stems = write_sample(&dir, 0);
    let o = Command::new(py)
        .args(["-m", "ifcopenshell.validate", "--rules"])
        .args(stems.iter().map(|s| dir.join(format!("{s}.ifc"))))
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success() && out.contains("0 error(s) found"),
        "{out}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_eq!(
        out.matches("No validation issues found.").count(),
        stems.len()
    );
}

#[test]
fn the_gltf_validator_finds_no_error_in_odd_models() {
    if checker("node").is_none() {
        return;
    }
    let dir = sample_dir("glb");
    let stems = write_sample(&dir, 48);
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/check_glb.js");
    let o = Command::new("node")
        .arg(script)
        .args(stems.iter().map(|s| dir.join(format!("{s}.glb"))))
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{out}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_eq!(out.matches(": 0 errors").count(), stems.len(), "{out}");
}
