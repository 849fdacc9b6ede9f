//! Issue 12: walls as global parameters. `spacewise_edit::apply` on the generator's reference
//! models (classic rectilinear plans, rotated ones, `--layout angled` ones): random sequences
//! of edits keep every invariant, checked here independently of the crate's own checker
//! (each room edge on a wall face, rooms disjoint, areas their polygons', openings within
//! their walls, `Model::validate`, files the writers accept); moving an interior wall by 0.3 m
//! changes its two rooms' areas by 0.3 × its length and nothing else; `spacewise edit` writes
//! nothing on a bad operation; and IfcOpenShell accepts an edited model's IFC.

mod scratch;
use scratch::Scratch;
mod common;
mod unchecked;

use geo::{Area, BooleanOps};
use proptest::prelude::*;
use spacewise_edit::{apply, Op};
use spacewise_model::{geom, Model, Wall, WallKind};
use spacewise_pipeline::{reconstruct_building, Config, Input};
use spacewise_synth::storeys::generate_storeys;
use spacewise_synth::{Difficulty, LayoutKind, SynthOptions};
use std::collections::BTreeSet;
use std::process::Command;
use std::sync::OnceLock;

/// Binding tolerance (m), as `[regularise] bind_tolerance` has it.
const TOL: f64 = 0.05;

fn reference(seed: u64, angled: bool, rotation: f64) -> Model {
    let mut o = SynthOptions {
        seed,
        points: 10_000,
        rotation_deg: rotation,
        ..SynthOptions::default()
    };
    if angled {
        o.layout = LayoutKind::Angled;
    }
    spacewise_synth::reference(&o)
}

/// The models the properties run on: classic, rotated and angled plans.
fn models() -> &'static [Model] {
    static M: OnceLock<Vec<Model>> = OnceLock::new();
    M.get_or_init(|| {
        vec![
            reference(3, false, 0.0),
            reference(101, false, 0.0),
            reference(104, false, -26.0),
            reference(300, true, 0.0),
            reference(301, true, 12.0),
        ]
    })
}

fn dir(w: &Wall) -> [f64; 2] {
    let l = w.length();
    [
        (w.axis[1][0] - w.axis[0][0]) / l,
        (w.axis[1][1] - w.axis[0][1]) / l,
    ]
}

/// Signed distance of `p` from the axis line of `w` (positive on its left).
fn offset(w: &Wall, p: [f64; 2]) -> f64 {
    let d = dir(w);
    -d[1] * (p[0] - w.axis[0][0]) + d[0] * (p[1] - w.axis[0][1])
}

/// Distance of `p` from the face of `w` on either side, the nearer.
fn face_distance(w: &Wall, p: [f64; 2]) -> f64 {
    (offset(w, p).abs() - w.thickness / 2.0).abs()
}

/// Whether the edge `p → q` lies on a face of some wall (parallel, both ends within `tol`).
fn on_a_face(m: &Model, p: [f64; 2], q: [f64; 2], tol: f64) -> bool {
    let l = geom::dist(p, q);
    l < 1e-6
        || m.walls.iter().any(|w| {
            let d = dir(w);
            let e = [(q[0] - p[0]) / l, (q[1] - p[1]) / l];
            (d[0] * e[1] - d[1] * e[0]).abs() < 0.02
                && face_distance(w, p) < tol
                && face_distance(w, q) < tol
        })
}

/// How many room edges lie on a wall face.
fn edges_on_faces(m: &Model, tol: f64) -> usize {
    m.spaces
        .iter()
        .map(|s| {
            let n = s.polygon.len();
            (0..n)
                .filter(|&i| on_a_face(m, s.polygon[i], s.polygon[(i + 1) % n], tol))
                .count()
        })
        .sum()
}

fn poly(p: &[[f64; 2]]) -> geo::Polygon<f64> {
    geo::Polygon::new(
        geo::LineString::from(p.iter().map(|p| (p[0], p[1])).collect::<Vec<_>>()),
        vec![],
    )
}

/// Every invariant, checked without the crate's checker.
fn invariants(given: &Model, m: &Model) -> Result<(), TestCaseError> {
    prop_assert!(m.validate().is_ok(), "{:?}", m.validate());
    let back = Model::from_json(&m.to_json()).map_err(|e| TestCaseError::fail(e.to_string()))?;
    prop_assert_eq!(back.spaces.len(), m.spaces.len());
    for s in &m.spaces {
        let a = geom::area(&s.polygon);
        prop_assert!(a > 0.0, "{} is not counter-clockwise", s.id);
        prop_assert!(
            (a - s.area).abs() < 1e-6,
            "{}: area {} for {a}",
            s.id,
            s.area
        );
    }
    // Room edges on faces: none lost (a removal merges edges; a split adds some).
    prop_assert!(
        edges_on_faces(m, 1e-3) + 2 * (given.spaces.len() - m.spaces.len())
            >= edges_on_faces(given, 1e-3)
                .saturating_sub(2 * (given.spaces.len() - m.spaces.len()) + 2),
        "room edges left their faces"
    );
    for (i, a) in m.spaces.iter().enumerate() {
        for b in &m.spaces[i + 1..] {
            let o = poly(&a.polygon)
                .intersection(&poly(&b.polygon))
                .unsigned_area();
            prop_assert!(o < 5e-3, "{} and {} overlap by {o} m²", a.id, b.id);
        }
    }
    for o in &m.openings {
        let w = m
            .wall(&o.wall)
            .ok_or_else(|| TestCaseError::fail("no wall"))?;
        prop_assert!(
            o.offset - o.width / 2.0 > -1e-3 && o.offset + o.width / 2.0 < w.length() + 1e-3,
            "{} outside {}",
            o.id,
            w.id
        );
    }
    let clean = spacewise_export::sanitize::sanitize(m);
    prop_assert!(clean.repairs.is_empty(), "{:?}", clean.repairs);
    let ifc = spacewise_export::ifc::write(m, &Default::default());
    prop_assert!(ifc.contains("IFCWALL") && ifc.ends_with("END-ISO-10303-21;\n"));
    Ok(())
}

/// The `k`-th wall of `m` nearly parallel to wall `w` (another one), if any.
fn parallel_to(m: &Model, w: usize, k: usize) -> Option<String> {
    let d = dir(&m.walls[w]);
    let ps: Vec<&Wall> = m
        .walls
        .iter()
        .enumerate()
        .filter(|(j, o)| *j != w && (d[0] * dir(o)[1] - d[1] * dir(o)[0]).abs() < 0.1)
        .map(|(_, o)| o)
        .collect();
    (!ps.is_empty()).then(|| ps[k % ps.len()].id.clone())
}

fn op_of(m: &Model, kind: u8, wall: usize, v: f64, frac: f64) -> Op {
    let k = wall % m.walls.len();
    let w = m.walls[k].id.clone();
    match kind % 6 {
        0 => Op::Move { wall: w, by: v },
        1 => Op::Thickness {
            wall: w,
            value: 0.05 + 0.4 * frac,
        },
        2 => Op::Height {
            wall: w,
            value: 2.2 + frac,
        },
        3 => Op::Remove { wall: w },
        4 => Op::Split {
            wall: w,
            at: frac * m.walls[k].length(),
        },
        _ => match parallel_to(m, k, (frac * 97.0) as usize) {
            Some(onto) => Op::Align { wall: w, onto },
            None => Op::Move { wall: w, by: v },
        },
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 160, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn random_edits_keep_every_invariant(
        which in 0usize..5,
        ops in prop::collection::vec((0u8..6, 0usize..64, -0.6f64..0.6, 0.0f64..1.0), 1..7),
    ) {
        let given = &models()[which];
        let mut m = given.clone();
        for (kind, wall, v, frac) in ops {
            let op = op_of(&m, kind, wall, v, frac);
            match apply(&m, std::slice::from_ref(&op), TOL) {
                Ok(e) => {
                    invariants(&m, &e.model).map_err(|e| TestCaseError::fail(format!("{op}: {e}")))?;
                    // `apply` checks only what the edit touched: the whole model's check finds
                    // nothing new either.
                    let known: Vec<&str> = e.given.iter().map(|v| v.key.as_str()).collect();
                    let new: Vec<String> = spacewise_edit::check::violations(&e.model, &e.topology)
                        .into_iter()
                        .filter(|v| !known.contains(&v.key.as_str()))
                        .map(|v| v.message)
                        .collect();
                    prop_assert!(new.is_empty(), "{op}: {new:?}");
                    m = e.model;
                }
                Err(e) => {
                    // A refusal names its operation; a new height (2.2-3.2 m) is never refused,
                    // so the test sees edits applied, not only refused.
                    prop_assert!(e.to_string().starts_with(&op.to_string()), "{e}");
                    prop_assert!(!matches!(op, Op::Height { .. }), "a height edit refused: {e}");
                }
            }
        }
    }
}

/// The side of `w` (+1 left, -1 right) the room `s`'s edges on it are on.
fn side_of(m: &Model, s: &str, w: &Wall) -> f64 {
    let s = m.space(s).unwrap();
    let d = dir(w);
    s.polygon
        .iter()
        .find(|p| face_distance(w, **p) < 1e-3)
        .map(|p| (-d[1] * (p[0] - w.axis[0][0]) + d[0] * (p[1] - w.axis[0][1])).signum())
        .unwrap()
}

/// The length of `s`'s edges on `wall`'s faces.
fn length_on(m: &Model, s: &str, w: &Wall) -> f64 {
    let s = m.space(s).unwrap();
    let n = s.polygon.len();
    (0..n)
        .map(|i| (s.polygon[i], s.polygon[(i + 1) % n]))
        .filter(|(p, q)| face_distance(w, *p) < 1e-3 && face_distance(w, *q) < 1e-3)
        .filter(|(p, q)| {
            let e = [q[0] - p[0], q[1] - p[1]];
            let d = dir(w);
            (d[0] * e[1] - d[1] * e[0]).abs() < 1e-6
        })
        .map(|(p, q)| geom::dist(p, q))
        .sum()
}

/// The thesis's 5.2 in one number: a wall moved by 0.3 m moves the rooms it bounds, and only
/// them. On rectilinear plans (one of them rotated), every interior wall between two rooms.
#[test]
fn moving_an_interior_wall_changes_its_two_rooms_by_its_length() {
    let (mut tested, mut slid) = (0, 0);
    for m in [
        reference(3, false, 0.0),
        reference(101, false, 0.0),
        reference(104, false, -26.0),
    ] {
        for w in m
            .walls
            .iter()
            .filter(|w| w.kind == WallKind::Interior && w.spaces.len() == 2)
        {
            let Ok(e) = apply(
                &m,
                &[Op::Move {
                    wall: w.id.clone(),
                    by: 0.3,
                }],
                TOL,
            ) else {
                continue;
            };
            let n = e.model.wall(&w.id).unwrap();
            let d = dir(w);
            let left = [-d[1], d[0]];
            // The room on the wall's left loses 0.3 × its edge length there, the other gains it.
            for s in &w.spaces {
                let before = m.space(s).unwrap();
                let after = e.model.space(s).unwrap();
                let l = length_on(&m, s, w);
                let side = side_of(&m, s, w);
                let want = before.area - side.signum() * 0.3 * l;
                assert!(
                    (after.area - want).abs() < 1e-6,
                    "{}: {s} {} -> {}, expected {want} (edge {l} m)",
                    w.id,
                    before.area,
                    after.area
                );
                assert!(l > 0.5, "{s} has an edge on {}", w.id);
                assert!(
                    (length_on(&e.model, s, n) - l).abs() < 1e-9,
                    "edge length kept"
                );
            }
            // Nothing else: other rooms, the adjacency, the other walls' thickness, height and
            // lines (their ends may slide along them to the moved wall), the openings' places.
            for s in &m.spaces {
                if !w.spaces.contains(&s.id) {
                    assert_eq!(Some(s), e.model.space(&s.id), "{}: {} changed", w.id, s.id);
                }
            }
            assert_eq!(m.adjacency, e.model.adjacency);
            assert_eq!(m.walls.len(), e.model.walls.len());
            for o in &m.walls {
                let n = e.model.wall(&o.id).unwrap();
                if o.id == w.id {
                    for k in 0..2 {
                        let p = n.axis[k];
                        let off = left[0] * (p[0] - o.axis[0][0]) + left[1] * (p[1] - o.axis[0][1]);
                        assert!((off - 0.3).abs() < 1e-9);
                    }
                    continue;
                }
                assert_eq!(
                    (o.thickness, o.height, &o.spaces),
                    (n.thickness, n.height, &n.spaces)
                );
                // Each end stays where it was, but an end that met the moved wall (on its axis,
                // not parallel to it): that one slides along its own line onto the moved
                // wall's new axis.
                let (moved_was, moved_now) = (w, e.model.wall(&w.id).unwrap());
                let crosses = (dir(o)[0] * d[1] - dir(o)[1] * d[0]).abs() > 0.02;
                for k in 0..2 {
                    let (was, now) = (o.axis[k], n.axis[k]);
                    let u = d[0] * (was[0] - w.axis[0][0]) + d[1] * (was[1] - w.axis[0][1]);
                    let met = crosses
                        && offset(moved_was, was).abs() < TOL
                        && (-TOL..=w.length() + TOL).contains(&u);
                    assert!(offset(o, now).abs() < 1e-9, "{} left its line", o.id);
                    assert_eq!(was != now, met, "{}'s end {k}, {} moved", o.id, w.id);
                    if met {
                        assert!(offset(moved_now, now).abs() < 1e-9, "{}'s end {k}", o.id);
                        slid += 1;
                    }
                }
            }
            for o in &m.openings {
                let n = e.model.openings.iter().find(|x| x.id == o.id).unwrap();
                let (wo, wn) = (m.wall(&o.wall).unwrap(), e.model.wall(&n.wall).unwrap());
                let at =
                    |w: &Wall, u: f64| [w.axis[0][0] + dir(w)[0] * u, w.axis[0][1] + dir(w)[1] * u];
                let shift = if o.wall == w.id { 0.3 } else { 0.0 };
                let (a, b) = (at(wo, o.offset), at(wn, n.offset));
                let moved = [b[0] - a[0] - left[0] * shift, b[1] - a[1] - left[1] * shift];
                assert!(moved[0].hypot(moved[1]) < 1e-9, "{} moved", o.id);
            }
            tested += 1;
        }
    }
    assert!(tested >= 8, "only {tested} walls could be moved");
    assert!(slid >= 8, "only {slid} wall ends followed the moved walls");
}

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_spacewise")
}

fn scratch(name: &str) -> Scratch {
    Scratch::new(&format!("edit-{name}"))
}

/// An interior wall of `m` that can move by `by` and the id of a wall it could be aligned to
/// (for the command-line tests).
fn movable(m: &Model, by: f64) -> String {
    m.walls
        .iter()
        .filter(|w| w.kind == WallKind::Interior)
        .find(|w| {
            apply(
                m,
                &[Op::Move {
                    wall: w.id.clone(),
                    by,
                }],
                TOL,
            )
            .is_ok()
        })
        .map(|w| w.id.clone())
        .expect("a movable wall")
}

#[test]
fn the_command_applies_operations_in_order_and_writes_nothing_on_a_bad_one() {
    let d = scratch("cli");
    let m = reference(3, false, 0.0);
    let model = d.join("model.json");
    std::fs::write(&model, m.to_json()).unwrap();
    let w = movable(&m, 0.2);
    let out = d.join("out");
    let ops = d.join("ops.txt");
    std::fs::write(
        &ops,
        format!("# an edit file\nmove {w}:0.1\n\nthickness {w}:0.15\n"),
    )
    .unwrap();
    let run = |args: &[&str]| Command::new(bin()).args(args).output().unwrap();
    let o = run(&[
        "edit",
        "--model",
        model.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--ops",
        ops.to_str().unwrap(),
        "--move",
        &format!("{w}:0.1"),
        "--height",
        &format!("{w}:2.9"),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.find(&format!("--thickness {w}:0.15")) < text.find(&format!("--height {w}:2.9")));
    for f in ["model.json", "model.ifc", "model.glb", "plan.svg"] {
        assert!(out.join(f).exists(), "{f}");
    }
    let e = Model::from_json(&std::fs::read_to_string(out.join("model.json")).unwrap()).unwrap();
    let (a, b) = (m.wall(&w).unwrap(), e.wall(&w).unwrap());
    assert_eq!((b.thickness, b.height), (0.15, 2.9));
    let moved = face_distance(a, b.axis[0]) + a.thickness / 2.0;
    assert!((moved - 0.2).abs() < 2e-4, "moved {moved}");
    // Bad operations: an unknown wall, a move that inverts a room; nothing written.
    let before = std::fs::read(out.join("model.json")).unwrap();
    for (args, says) in [
        (
            vec!["--move", "W999:0.3"],
            "--move W999:0.3: no wall \"W999\" in the model",
        ),
        (vec!["--move", &format!("{w}:40")], "would"),
        (vec!["--move", "W1"], "expected WALL:DISTANCE"),
    ] {
        let mut a = vec![
            "edit",
            "--model",
            model.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ];
        a.extend(args.iter().copied());
        let o = run(&a);
        assert_eq!(o.status.code(), Some(1), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(says), "{args:?}: {err}");
        assert_eq!(
            std::fs::read(out.join("model.json")).unwrap(),
            before,
            "{args:?} wrote"
        );
    }
}

/// The first `f(wall, at, the model split there, its second piece)` that is `Some`, over
/// the interior walls of `m` split where another wall's end meets them, `margin` or more from
/// their ends.
fn first_split<T>(
    m: &Model,
    margin: f64,
    mut f: impl FnMut(&str, f64, &Model, &str) -> Option<T>,
) -> Option<T> {
    for w in m.walls.iter().filter(|w| w.kind == WallKind::Interior) {
        let d = dir(w);
        for o in &m.walls {
            for p in o.axis {
                let u = d[0] * (p[0] - w.axis[0][0]) + d[1] * (p[1] - w.axis[0][1]);
                if o.id == w.id
                    || face_distance(w, p) > w.thickness / 2.0 + 1e-6
                    || u < margin
                    || u > w.length() - margin
                {
                    continue;
                }
                let split = Op::Split {
                    wall: w.id.clone(),
                    at: u,
                };
                let Ok(e) = apply(m, std::slice::from_ref(&split), TOL) else {
                    continue;
                };
                let second = e.model.walls.last().unwrap().id.clone();
                if let Some(t) = f(&w.id, u, &e.model, &second) {
                    return Some(t);
                }
            }
        }
    }
    None
}

/// A split of an interior wall where another wall meets it, and the removal of a piece that
/// then has one room on each side (as `--split` and `--remove` arguments).
fn split_and_remove(m: &Model) -> [String; 2] {
    first_split(m, 0.5, |w, u, split, second| {
        [w.to_string(), second.to_string()]
            .into_iter()
            .find(|piece| {
                apply(
                    split,
                    &[Op::Remove {
                        wall: piece.clone(),
                    }],
                    TOL,
                )
                .is_ok()
            })
            .map(|piece| [format!("{w}:{u}"), piece])
    })
    .expect("no wall to split and remove")
}

/// IfcOpenShell on edited models (`scripts/check_ifc.py`, as `tests/exports.rs` runs it): a
/// classic plan with a wall moved, one split and a piece removed, an angled plan with a wall
/// moved and thickened, both regularised.
#[test]
fn ifcopenshell_accepts_edited_models() {
    let Some(py) = common::ifc_python("edited IFC") else {
        return;
    };
    let d = scratch("ifc");
    let mut pairs = Vec::new();
    for (name, m) in [
        ("classic", reference(3, false, 0.0)),
        ("angled", reference(300, true, 0.0)),
    ] {
        let model = d.join(format!("{name}.json"));
        std::fs::write(&model, m.to_json()).unwrap();
        let w = movable(&m, -0.25);
        let out = d.join(name);
        let mut args = vec![
            "edit".to_string(),
            "--model".into(),
            model.to_str().unwrap().into(),
            "--out".into(),
            out.to_str().unwrap().into(),
            "--move".into(),
            format!("{w}:-0.25"),
            "--thickness".into(),
            format!("{w}:0.2"),
            "--regularise".into(),
        ];
        if name == "classic" {
            let [split, remove] = split_and_remove(&m);
            args.extend(["--split".into(), split, "--remove".into(), remove]);
        }
        let o = Command::new(bin()).args(&args).output().unwrap();
        assert!(
            o.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        pairs.push(out.join("model.json"));
        pairs.push(out.join("model.ifc"));
    }
    assert_eq!(pairs.len(), 4);
    common::check_ifc(&py, &pairs);
}

/// The walls of `m` by storey that `r` changed (thickness, line) or joined away.
fn changed_storeys(m: &Model, r: &Model) -> BTreeSet<String> {
    m.walls
        .iter()
        .filter(|w| {
            r.wall(&w.id)
                .is_none_or(|n| n.thickness != w.thickness || n.axis != w.axis)
        })
        .filter_map(|w| w.storey.clone())
        .collect()
}

/// `regularise.enabled` in the pipeline runs the step once, on the whole building with its
/// final ids: a building of two storeys, and one of one storey, reconstructed with it are
/// exactly the building reconstructed without it and then regularised (walls, rooms,
/// openings and the report's lines), with one `regularise` stage; without it nothing is
/// regularised. Run per storey (as it was), the lines carried each storey's own ids and the
/// types were each storey's.
#[test]
fn reconstruct_regularises_the_joined_building_once() {
    for storeys in [2, 1] {
        let mut o = SynthOptions::for_difficulty(106, Difficulty::Medium);
        o.points = 150_000;
        let (b, _) = generate_storeys(&o, storeys);
        let input = Input {
            semantic: b.cloud.view(),
            spaces: None,
            adjacency: Some(&b.adjacency),
        };
        let mut cfg = Config::default();
        let plain = reconstruct_building(&input, &cfg).unwrap();
        cfg.regularise.enabled = true;
        let reg = reconstruct_building(&input, &cfg).unwrap();
        let want = spacewise_edit::regularise(&plain.model, &cfg.regularise).unwrap();
        let stages = |r: &spacewise_pipeline::Reconstruction| {
            r.diagnostics
                .stages
                .iter()
                .filter(|s| s.name == "regularise")
                .count()
        };
        assert_eq!(plain.model.storeys.len(), storeys);
        assert_eq!((stages(&plain), stages(&reg)), (0, 1), "{storeys} storeys");
        assert!(plain.diagnostics.regularised.is_empty());
        assert_eq!(
            reg.diagnostics.regularised, want.changes,
            "{storeys} storeys"
        );
        assert_eq!(reg.model.walls, want.model.walls);
        assert_eq!(reg.model.spaces, want.model.spaces);
        assert_eq!(reg.model.openings, want.model.openings);
        // Not vacuous: walls of every storey were regularised, and the lines name them by the
        // building's ids (a wall of Level 1 by its number after Level 0's walls).
        let on = changed_storeys(&plain.model, &reg.model);
        assert_eq!(on.len(), storeys, "regularised on {on:?}");
        for line in &reg.diagnostics.regularised {
            let id = line.split_whitespace().next().unwrap();
            assert!(
                plain.model.wall(id).is_some() || plain.model.space(id).is_some(),
                "{line}: no {id} in the building"
            );
        }
        if storeys == 2 {
            let first = plain
                .model
                .walls
                .iter()
                .filter(|w| w.storey.as_deref() == Some("Level 0"))
                .count();
            assert!(
                reg.diagnostics.regularised.iter().any(|l| {
                    l.split_whitespace()
                        .next()
                        .and_then(|id| plain.model.wall(id))
                        .is_some_and(|w| w.storey.as_deref() == Some("Level 1"))
                }),
                "no line names a wall of Level 1 (ids after W{first})"
            );
        }
    }
}

/// An interior wall split where another wall meets it, whose second piece can then be moved
/// by `by`: the wall, the split distance and the second piece's id.
fn split_and_move(m: &Model, by: f64) -> Option<(String, f64, String)> {
    first_split(m, 1.0, |w, u, split, second| {
        let shift = Op::Move {
            wall: second.to_string(),
            by,
        };
        apply(split, &[shift], TOL)
            .is_ok()
            .then(|| (w.to_string(), u, second.to_string()))
    })
}

/// Regularise on a model perturbed on purpose, as a measurement errs: the generator's exact
/// reference, then two interior walls' thicknesses set 2 mm either side of one value (no
/// other wall within 1 cm of it) and a wall split where another meets it with its second
/// piece moved 2 cm off the line. Regularised, the two walls are one type again within 5 mm
/// of their measurements, the pieces one wall again on a line between them, and no measured
/// end is farther than `max_shift` from its wall's line.
#[test]
fn regularise_undoes_a_perturbation_within_its_bounds() {
    let m = reference(3, false, 0.0);
    let p = spacewise_edit::Regularise::default();
    let interior: Vec<&Wall> = m
        .walls
        .iter()
        .filter(|w| w.kind == WallKind::Interior)
        .collect();
    let (piece_of, at, second) = split_and_move(&m, 0.02).expect("a wall to split");
    let wall = interior
        .iter()
        .find(|w| {
            w.id != piece_of
                && interior
                    .iter()
                    .all(|o| o.id == w.id || (o.thickness - w.thickness).abs() > 0.01)
        })
        .expect("a wall to jitter")
        .id
        .clone();
    let t = m.wall(&wall).unwrap().thickness;
    let other = interior
        .iter()
        .filter(|o| o.id != wall && o.id != piece_of)
        .min_by(|a, b| (a.thickness - t).abs().total_cmp(&(b.thickness - t).abs()))
        .unwrap()
        .id
        .clone();
    let ops = [
        Op::Thickness {
            wall: wall.clone(),
            value: t + 0.002,
        },
        Op::Thickness {
            wall: other.clone(),
            value: t - 0.002,
        },
        Op::Split {
            wall: piece_of.clone(),
            at,
        },
        Op::Move {
            wall: second.clone(),
            by: 0.02,
        },
    ];
    let measured = apply(&m, &ops, TOL).expect("the perturbation").model;
    let r = spacewise_edit::regularise(&measured, &p).unwrap();
    let g = &r.model;
    // One type again, within the tolerance of each measurement.
    let (a, b) = (g.wall(&wall).unwrap(), g.wall(&other).unwrap());
    assert_eq!(a.thickness, b.thickness, "{:?}", r.changes);
    for id in [&wall, &other] {
        let was = measured.wall(id).unwrap().thickness;
        let now = g.wall(id).unwrap().thickness;
        assert!((now - was).abs() <= p.thickness_tolerance + 1e-9, "{id}");
        assert!(
            r.changes
                .contains(&format!("{id} thickness {was:.4} → {now:.4} m")),
            "{id}: {:?}",
            r.changes
        );
    }
    // The pieces one wall again, on a line between the two pieces' lines.
    assert!(g.wall(&second).is_none(), "{:?}", r.changes);
    assert!(
        r.changes
            .contains(&format!("{second} joined into {piece_of}")),
        "{:?}",
        r.changes
    );
    let joined = g.wall(&piece_of).unwrap();
    let original = m.wall(&piece_of).unwrap();
    let left = offset(measured.wall(&piece_of).unwrap(), joined.axis[0]);
    assert!(
        left.abs() > 1e-4 && left.abs() < 0.02,
        "the joined line at {left}"
    );
    assert!(
        (joined.length() - original.length()).abs() < 1e-6,
        "{} m long, was {} m",
        joined.length(),
        original.length()
    );
    assert_eq!(g.walls.len(), m.walls.len());
    // No measured end farther than max_shift from its wall's line (the second piece's from
    // the wall it was joined into).
    for w in &measured.walls {
        let id = if w.id == second { &piece_of } else { &w.id };
        let now = g.wall(id).unwrap();
        for x in w.axis {
            assert!(
                offset(now, x).abs() <= p.max_shift + 1e-9,
                "{}'s end {x:?} is {} m from {}'s line",
                w.id,
                offset(now, x),
                now.id
            );
        }
    }
    assert!(r.max_moved <= p.max_shift && r.max_moved > 0.005);
}
