//! The `spacewise` binary as a user meets it: the demo, the formats, and bad input.

mod scratch;
use scratch::Scratch;
use std::path::Path;
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_spacewise"))
}

fn tmp(name: &str) -> Scratch {
    Scratch::new(&format!("cli-{name}"))
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

fn synth(dir: &Path, seed: &str, extra: &[&str]) {
    let mut a = vec![
        "synth",
        "--seed",
        seed,
        "--points",
        "150000",
        "--out",
        dir.to_str().unwrap(),
    ];
    a.extend_from_slice(extra);
    let o = run(&a);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn demo_writes_every_output() {
    let d = tmp("demo");
    let o = run(&["demo", "--out", d.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    // The demo's building is reconstructed exactly (every room IoU 1.000): nothing to warn
    // of. Rooms whose slid boxes fell back to their own extents, which hold their points, are
    // the reliability check working, not a doubt.
    let all = format!("{}{}", String::from_utf8_lossy(&o.stdout), stderr(&o));
    assert!(
        !all.contains("warning") && !all.contains("reliability below"),
        "{all}"
    );
    for f in [
        "model.json",
        "plan.svg",
        "accuracy.json",
        "input/semantic.txt",
        "input/adjacency.csv",
        "input/reference.json",
    ] {
        assert!(d.join(f).exists(), "{f}");
    }
    let m =
        spacewise_model::Model::from_json(&std::fs::read_to_string(d.join("model.json")).unwrap())
            .unwrap();
    assert!(m.spaces.len() >= 8 && m.walls.len() >= 10);
    let svg = std::fs::read_to_string(d.join("plan.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("W1") && svg.contains("m²"));
}

fn model(p: &Path) -> spacewise_model::Model {
    spacewise_model::Model::from_json(&std::fs::read_to_string(p).unwrap()).unwrap()
}

/// Wall axes of two models agree within `tol` metres, wall by wall.
fn same_walls(a: &spacewise_model::Model, b: &spacewise_model::Model, tol: f64, what: &str) {
    assert_eq!(a.walls.len(), b.walls.len(), "{what}: wall count");
    for (x, y) in a.walls.iter().zip(&b.walls) {
        for k in 0..2 {
            assert!(
                spacewise_model::geom::dist(x.axis[k], y.axis[k]) < tol,
                "{what}: {x:?} {y:?}"
            );
        }
        assert!(
            (x.thickness - y.thickness).abs() <= tol && (x.height - y.height).abs() <= tol,
            "{what}: {x:?} {y:?}"
        );
    }
}

#[test]
fn every_format_gives_the_same_model_and_eval_scores_it() {
    let d = tmp("formats");
    synth(&d, "4", &[]);
    let s = |p: &str| d.join(p).to_str().unwrap().to_string();
    let o = run(&[
        "reconstruct",
        "--semantic",
        &s("semantic.txt"),
        "--spaces",
        &s("spaces.txt"),
        "--adjacency",
        &s("adjacency.csv"),
        "--out",
        &s("pair"),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let base = model(&d.join("pair/model.json"));
    for f in [
        "cloud.txt",
        "cloud.ply",
        "cloud.las",
        "cloud.laz",
        "cloud.pcd",
    ] {
        let out = s(&format!("out-{f}"));
        let o = run(&[
            "reconstruct",
            "--cloud",
            &s(f),
            "--adjacency",
            &s("adjacency.csv"),
            "--out",
            &out,
        ]);
        assert!(o.status.success(), "{f}: {}", stderr(&o));
        // Text and LAS store coordinates to 0.1 mm, PLY, PCD and E57 as doubles.
        same_walls(&base, &model(&Path::new(&out).join("model.json")), 0.002, f);
    }
    // S3DIS: rooms are folders (room_<label>), every point of a room is labelled, adjacency is
    // derived: the same walls to the centimetre.
    let o = run(&[
        "reconstruct",
        "--cloud",
        &s("s3dis/Area_1"),
        "--out",
        &s("out-s3dis"),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let m = model(&d.join("out-s3dis/model.json"));
    assert!(m
        .spaces
        .iter()
        .all(|sp| sp.source_label.to_string().starts_with("room_")));
    same_walls(&base, &m, 0.02, "s3dis");
    let o = run(&[
        "eval",
        "--reference",
        &s("reference.json"),
        "--model",
        &s("pair/model.json"),
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for k in [
        "length_error",
        "thickness_error",
        "height_error",
        "completeness_10cm",
        "correctness_10cm",
        "room_iou_mean",
        "walls_matched",
        "walls_reference",
    ] {
        assert!(v.get(k).is_some(), "{k}");
    }
    assert!(v["length_error"].as_f64().unwrap() < 0.13);
    let o = run(&["info", &s("cloud.laz")]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success() && out.contains("spaces: 12") && out.contains("wall"),
        "{out}"
    );
}

#[test]
fn output_is_deterministic() {
    let d = tmp("det");
    synth(&d, "6", &["--difficulty", "hard"]);
    let s = |p: &str| d.join(p).to_str().unwrap().to_string();
    for out in ["x", "y"] {
        let o = run(&["reconstruct", "--cloud", &s("cloud.ply"), "--out", &s(out)]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    assert_eq!(
        std::fs::read(d.join("x/model.json")).unwrap(),
        std::fs::read(d.join("y/model.json")).unwrap()
    );
    assert_eq!(
        std::fs::read(d.join("x/plan.svg")).unwrap(),
        std::fs::read(d.join("y/plan.svg")).unwrap()
    );
    // The report too, but for the stage timings (one line of their own).
    let report = |out: &str| {
        let text = std::fs::read_to_string(d.join(out).join("report.html")).unwrap();
        let lines: Vec<&str> = text
            .lines()
            .filter(|l| !l.contains("id=\"sw-timings\""))
            .collect();
        assert_eq!(text.lines().count(), lines.len() + 1, "one timings line");
        lines.join("\n")
    };
    assert!(
        report("x") == report("y"),
        "two reports of one model differ"
    );
}

/// Writes `text` to `dir/name`; returns the path.
fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

/// Runs a reconstruct that must fail cleanly: exit code 1, the message, no output written.
fn fails(args: &[&str], out: &Path, message: &str) {
    let mut a = vec!["reconstruct"];
    a.extend_from_slice(args);
    a.extend_from_slice(&["--out", out.to_str().unwrap()]);
    let o = run(&a);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(e.contains(message), "expected {message:?} in {e:?}");
    assert!(!e.contains("panicked"), "{e}");
    assert!(!out.join("model.json").exists());
}

#[test]
fn bad_input_is_a_clear_error() {
    let d = tmp("bad");
    let out = d.join("out");
    let f = |name: &str, text: &str| write(&d, name, text);
    let good_sem = f("sem.txt", "x y z class\n0 0 0 3\n1 0 0 3\n");
    let good_sp = f("sp.txt", "0.5 0.5 0 1\n");
    fails(
        &["--semantic", "/nonexistent/sem.txt", "--spaces", &good_sp],
        &out,
        "/nonexistent/sem.txt",
    );
    let bad = f("bad.txt", "x y z class\n0 0 0 3\n0 zero 0 3\n");
    fails(
        &["--semantic", &bad, "--spaces", &good_sp],
        &out,
        "bad.txt:3: y coordinate \"zero\" is not a number",
    );
    let nan = f("nan.txt", "0 0 0 3\n1 1 inf 3\n");
    fails(
        &["--semantic", &nan, "--spaces", &good_sp],
        &out,
        "nan.txt:2: z coordinate \"inf\" is not finite",
    );
    let walls = f("nowall.txt", "0 0 0 1\n1 1 0 1\n");
    fails(
        &["--semantic", &walls, "--spaces", &good_sp],
        &out,
        "no wall points",
    );
    let adj = f("adj.csv", "Rooms,Room 1,Room 2\nRoom 1,0,1\n");
    fails(
        &[
            "--semantic",
            &good_sem,
            "--spaces",
            &good_sp,
            "--adjacency",
            &adj,
        ],
        &out,
        "not square",
    );
    let ply = f("c.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nproperty int label\nend_header\n0 0 0 3\n");
    // Classes but no spaces: segmented (which one point cannot be).
    fails(&["--cloud", &ply], &out, "so it was segmented, and");
    let trunc = f("t.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 10\nproperty double x\nproperty double y\nproperty double z\nproperty int class\nproperty int space\nend_header\nabc");
    fails(
        &["--cloud", &trunc],
        &out,
        "announces 10 vertices of 32 bytes",
    );
    fails(
        &[
            "--semantic",
            &good_sem,
            "--spaces",
            &good_sp,
            "--set",
            "placement.d9=1",
        ],
        &out,
        "no key \"d9\"",
    );
    fails(
        &[
            "--semantic",
            &good_sem,
            "--spaces",
            &good_sp,
            "--classes",
            "wal=3",
        ],
        &out,
        "unknown class name",
    );
    fails(
        &["--semantic", &good_sem, "--spaces", &good_sp, "--d1=-1"],
        &out,
        "placement.d1 must be a number from 0.01 to 10, not -1",
    );
}

#[test]
fn thesis_preset_and_config_file() {
    let d = tmp("preset");
    synth(&d, "8", &["--difficulty", "easy"]);
    let s = |p: &str| d.join(p).to_str().unwrap().to_string();
    let o = run(&["config", "--preset", "thesis"]);
    assert!(o.status.success());
    let toml = String::from_utf8(o.stdout).unwrap();
    assert!(
        toml.contains("d1 = 0.3048") && toml.contains("cell = 2.0"),
        "{toml}"
    );
    std::fs::write(d.join("thesis.toml"), &toml).unwrap();
    let o = run(&[
        "reconstruct",
        "--cloud",
        &s("cloud.ply"),
        "--config",
        &s("thesis.toml"),
        "--out",
        &s("t"),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let m = spacewise_model::Model::from_json(
        &std::fs::read_to_string(d.join("t/model.json")).unwrap(),
    )
    .unwrap();
    assert!(m.walls.iter().all(|w| w.height >= 3.0 - 1e-9));
}

/// Runs `sh -c SCRIPT` with `$B` the binary and `$D` the folder `dir`; returns the exit code
/// and stderr.
fn shell(script: &str, dir: &Path) -> (Option<i32>, String) {
    let o = Command::new("sh")
        .arg("-c")
        .arg(script)
        .env("B", env!("CARGO_BIN_EXE_spacewise"))
        .env("D", dir)
        .output()
        .expect("runs sh");
    (o.status.code(), stderr(&o))
}

#[test]
fn a_closed_pipe_is_quiet_and_a_full_disk_is_an_error() {
    let d = tmp("print");
    synth(&d, "3", &["--formats", "ply"]);
    let ply = d.join("cloud.ply");
    // `set -o pipefail` is not POSIX: the command's own status is echoed through a file.
    for script in [
        "\"$B\" config | true; echo $? > \"$D/rc\"".to_string(),
        "( \"$B\" config; echo $? > \"$D/rc\" ) | head -c 1 > /dev/null".to_string(),
        format!(
            "( \"$B\" info {}; echo $? > \"$D/rc\" ) | head -1 > /dev/null",
            ply.display()
        ),
        "( \"$B\" eval --help > /dev/null; \"$B\" config; echo $? > \"$D/rc\" ) | true".to_string(),
    ] {
        let (_, e) = shell(&script, &d);
        let rc = std::fs::read_to_string(d.join("rc")).unwrap();
        assert_eq!(rc.trim(), "0", "{script}: {e}");
        assert!(e.is_empty(), "{script}: {e}");
    }
    let full = std::fs::metadata("/dev/full").unwrap();
    assert!(
        std::os::unix::fs::FileTypeExt::is_char_device(&full.file_type()),
        "/dev/full is not the full device on this machine (something replaced it): restore it with `mknod -m 666 /dev/full c 1 7`"
    );
    for cmd in ["config", &format!("info {}", ply.display())] {
        let (code, e) = shell(&format!("\"$B\" {cmd} > /dev/full"), &d);
        assert_eq!(code, Some(1), "{cmd}: {e}");
        assert_eq!(
            e.trim(),
            "error: cannot write to stdout: No space left on device (os error 28)",
            "{cmd}"
        );
    }
}

#[test]
fn errors_are_one_line_name_the_input_and_show_causes_under_v() {
    let d = tmp("messages");
    let f = |name: &str, text: &str| write(&d, name, text);
    let walls = f("nowall.txt", "0 0 0 1\n1 1 0 1\n");
    let sp = f("sp.txt", "0.5 0.5 0 1\n");
    let out = d.join("out");
    let o = run(&[
        "reconstruct",
        "--semantic",
        &walls,
        "--spaces",
        &sp,
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(
        stderr(&o),
        format!(
            "error: {walls}: the cloud has no wall points: check the class codes (--classes wall=N,...)\n"
        )
    );
    // No space labels (and one class): the cloud is segmented, and the file named.
    let nolabel = f("nolabel.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nproperty int class\nproperty int space\nend_header\n0 0 0 3 -1\n1 0 0 3 -1\n");
    let o = run(&[
        "reconstruct",
        "--cloud",
        &nolabel,
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        stderr(&o).starts_with(&format!(
            "error: {nolabel}: every point has the same class, so it was segmented, and "
        )),
        "{}",
        stderr(&o)
    );
    // A TOML error is one line with its line number, not the library's drawing.
    let toml = f("bad.toml", "[placement]\nd1 = \n");
    let o = run(&[
        "reconstruct",
        "--cloud",
        &nolabel,
        "--config",
        &toml,
        "--out",
        out.to_str().unwrap(),
    ]);
    let e = stderr(&o);
    assert!(e.starts_with(&format!("error: {toml}:2: ")), "{e}");
    assert_eq!(e.lines().count(), 1, "{e}");
    // A missing file: one line by default, the cause on a line of its own under -v.
    let missing = d.join("missing.json");
    let args = [
        "eval",
        "--reference",
        missing.to_str().unwrap(),
        "--model",
        missing.to_str().unwrap(),
    ];
    let e = stderr(&run(&args));
    assert_eq!(
        e,
        format!(
            "error: cannot read {}: No such file or directory (os error 2)\n",
            missing.display()
        )
    );
    let mut v = args.to_vec();
    v.push("-v");
    let e = stderr(&run(&v));
    assert_eq!(
        e,
        format!(
            "error: cannot read {}\n  caused by: No such file or directory (os error 2)\n",
            missing.display()
        )
    );
    // No Rust debug formatting: a bad --offset says what it wanted.
    let o = run(&["synth", "--offset", "1,2", "--out", out.to_str().unwrap()]);
    assert_eq!(
        stderr(&o),
        "error: --offset takes X,Y,Z (three numbers), not 2 numbers\n"
    );
    assert!(!out.exists(), "nothing written");
}

#[test]
fn synth_real_features_give_tall_windows_and_columns_in_the_reference() {
    // `--real-features` (issue 27): tall windows in the reference with their true sill and head,
    // the pilasters and corner columns listed with their wall and room; the same seed without
    // them keeps its plan's walls and rooms.
    let d = tmp("real-features");
    let (a, b) = (d.join("with"), d.join("without"));
    synth(&a, "4", &["--real-features", "--formats", "ply"]);
    synth(&b, "4", &["--formats", "ply"]);
    let read = |p: &Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(p.join("reference.json")).unwrap()).unwrap()
    };
    let (with, without) = (read(&a), read(&b));
    assert_eq!(with["walls"], without["walls"]);
    assert_eq!(with["spaces"], without["spaces"]);
    let columns = with["columns"].as_array().expect("columns");
    assert!(columns.len() >= 4, "{} columns", columns.len());
    assert!(columns
        .iter()
        .all(|c| c["wall"].is_string() && c["space"].is_string()));
    assert!(without.get("columns").is_none());
    let heads: Vec<f64> = with["openings"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|o| o["type"] == "window")
        .map(|o| o["sill"].as_f64().unwrap() + o["height"].as_f64().unwrap())
        .collect();
    assert!(
        !heads.is_empty() && heads.iter().all(|h| *h > 2.3),
        "{heads:?}"
    );
}

/// Issue 31: a Leica PTS export (its point count first, then `x y z intensity r g b`) was
/// refused, and the same lines in an XYZ file had their intensity read as a class. Both are
/// raw scans now: `info` counts them, `reconstruct` segments them as an unlabelled PLY.
#[test]
fn pts_and_coloured_xyz_scans_are_segmented_and_reconstructed() {
    let d = tmp("pts");
    synth(&d, "3", &["--raw", "--formats", "txt"]);
    let text = std::fs::read_to_string(d.join("cloud.txt")).unwrap();
    let points: Vec<&str> = text.lines().skip(1).collect();
    // As scanner software writes them: intensity, colour, CRLF; one scan per count line.
    let half = points.len() / 2;
    let mut pts = String::new();
    for (k, part) in [&points[..half], &points[half..]].iter().enumerate() {
        pts.push_str(&format!("{}\r\n", part.len()));
        for (i, p) in part.iter().enumerate() {
            pts.push_str(&format!(
                "{p} {} {} {} {}\r\n",
                -2047 + (i % 4000) as i32,
                90 + k,
                120,
                140
            ));
        }
    }
    let xyz: String = points
        .iter()
        .map(|p| format!("{p} 0.25 200 180 160\n"))
        .collect();
    for (name, body) in [("scan.pts", pts), ("scan.xyz", xyz)] {
        let f = write(&d, name, &body);
        let o = run(&["info", &f]);
        let out = String::from_utf8_lossy(&o.stdout);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        assert!(
            out.contains(&format!("{} points read", points.len())),
            "{name}: {out}"
        );
        assert!(out.contains("spaces: 0"), "{name}: {out}");
        let out_dir = d.join(format!("out-{name}"));
        let o = run(&[
            "reconstruct",
            "--cloud",
            &f,
            "--out",
            out_dir.to_str().unwrap(),
        ]);
        let (so, se) = (String::from_utf8_lossy(&o.stdout), stderr(&o));
        assert!(o.status.success(), "{name}: {se}");
        assert!(so.contains("segmented the cloud"), "{name}: {so}");
        let m: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out_dir.join("model.json")).unwrap())
                .unwrap();
        assert!(m["walls"].as_array().unwrap().len() >= 4, "{name}");
    }
    // A line that does not fit says what the columns were taken to be.
    let bad = write(&d, "bad.pts", "2\n0 0 0 -5 1 2 3\n1 0 0 -5\n");
    let o = run(&["info", &bad]);
    assert!(
        stderr(&o).contains(
            "bad.pts:3: expected 7 columns (x y z intensity r g b, taken from line 2), found 4"
        ),
        "{}",
        stderr(&o)
    );
}
