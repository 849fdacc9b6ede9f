//! `report.html` in a real browser: headless Chromium (Debian's `chromium`, driven by
//! playwright-core through `scripts/check_report.js`) opens the demo's report and the report of
//! `eval --report` from `file://`, and checks that no console error is printed, that the walls
//! and rooms tables have one row per element, that clicking a wall on the plan shows its
//! thickness, that the 3D view starts, that neither view is blank, and, at 1600×1000,
//! 1200×1100 and 800×1400, that every wall's points are drawn within 2 px of the wall (the
//! canvas of points and the SVG of walls in one transform).
//!
//! The browser and playwright-core come from `scripts/setup-checkers.sh` (which `.ci/run`
//! calls). Without them the test fails in CI and, elsewhere, says loudly that it checked
//! nothing. `SPACEWISE_UPDATE_DOCS=1` copies the screenshots to `docs/` for the README.

mod scratch;
mod unchecked;
use scratch::Scratch;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Chromium, node and playwright-core, or what is missing.
fn browser() -> Result<PathBuf, String> {
    let chromium =
        std::env::var("SPACEWISE_CHROMIUM").unwrap_or_else(|_| "/usr/bin/chromium".into());
    if !Path::new(&chromium).exists() {
        return Err(format!("no Chromium at {chromium}"));
    }
    if !root().join(".tools/node_modules/playwright-core").exists() {
        return Err("no playwright-core in .tools/node_modules".into());
    }
    match Command::new("node").arg("--version").output() {
        Ok(o) if o.status.success() => Ok(PathBuf::from(chromium)),
        _ => Err("no node on PATH".into()),
    }
}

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

/// Runs the browser check on one report; returns what it measured (one JSON line).
fn check(report: &Path, model: &Path, out: &Path) -> serde_json::Value {
    let o = Command::new("node")
        .arg(root().join("scripts/check_report.js"))
        .args([report, model, out])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{}: {stdout}{}",
        report.display(),
        String::from_utf8_lossy(&o.stderr)
    );
    println!("{}: {stdout}", report.display());
    serde_json::from_str(stdout.trim()).expect("check_report.js prints one JSON line")
}

#[test]
fn reports_work_in_headless_chromium() {
    if let Err(missing) = browser() {
        unchecked::unchecked(
            "report.html in a browser",
            &format!("{missing} (run scripts/setup-checkers.sh: Debian's chromium, playwright-core in .tools/)"),
        );
        return;
    }
    let d = Scratch::new("report");
    let demo = d.join("demo");
    run(&["demo", "--out", demo.to_str().unwrap()]);
    let m = check(&demo.join("report.html"), &demo.join("model.json"), &demo);
    // The demo's report holds 200 000 points, like any large storey's: it must open quickly.
    // (BENCHMARKS.md, "Not regenerated here", names the command that measures it; this bound
    // leaves room for the other tests running beside this one.)
    let ready = m["readyMs"].as_f64().unwrap();
    assert!(
        ready < 4000.0,
        "the demo's report took {ready} ms to show its plan"
    );
    assert!(m["bytes"].as_u64().unwrap() < 5_000_000, "{m}");

    // eval --report: the model against its reference, no points.
    let ev = d.join("eval");
    std::fs::create_dir_all(&ev).unwrap();
    let report = ev.join("report.html");
    run(&[
        "eval",
        "--reference",
        demo.join("input/reference.json").to_str().unwrap(),
        "--model",
        demo.join("model.json").to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
    ]);
    let html = std::fs::read_to_string(&report).unwrap();
    assert!(
        html.contains("\"misfit\":{\"W1\":"),
        "the eval report carries misfits"
    );
    check(&report, &demo.join("model.json"), &ev);

    if std::env::var_os("SPACEWISE_UPDATE_DOCS").is_some() {
        for f in ["report.png", "report-3d.png"] {
            std::fs::copy(demo.join(f), root().join("docs").join(f)).unwrap();
        }
    }
}
