//! `spacewise benchmark --ifc DIR`: every IFC model of `DIR` (`../shared/ifc`: architects'
//! buildings) scanned by simulation from its own triangles (`spacewise_scan_ifc`, as
//! `synth --from-ifc` scans it), reconstructed labelled (as `reconstruct` does a labelled
//! cloud: `reconstruct_building`) and raw (segmented first, its stations as seeds:
//! `reconstruct_raw`), and each model scored against the reference read from the same IFC,
//! storey by storey. A model that cannot be read, scanned or reconstructed is a row saying
//! so. Each model's plans and models go into a folder named after the file.

use super::input::read_ifc;
use super::output::{self, write_file};
use anyhow::{Context, Result};
use spacewise_cloud::{Class, PointCloud};
use spacewise_eval::{BuildingReport, ClassReport, Report};
use spacewise_export::outputs::OutputDir;
use spacewise_model::Model;
use spacewise_pipeline::{Config, Input};
use spacewise_scan_ifc::ScanOptions;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The IFC files of `dir` (`.ifc` in any case), sorted by name.
pub fn models(dir: &Path) -> Result<Vec<PathBuf>> {
    let mut v = Vec::new();
    for e in std::fs::read_dir(dir).with_context(|| format!("reading {}", dir.display()))? {
        let p = e?.path();
        if p.is_file() && super::input::is_ifc(&p) {
            v.push(p);
        }
    }
    if v.is_empty() {
        anyhow::bail!("{}: no IFC files (.ifc)", dir.display());
    }
    v.sort();
    Ok(v)
}

/// The folder a model's files go into: its file's stem.
pub fn folder(p: &Path) -> String {
    p.file_stem()
        .map_or("model".into(), |s| s.to_string_lossy().into_owned())
}

/// One reconstruction of a model: its scores and time, or why it failed.
enum Run {
    Scored {
        report: Box<BuildingReport>,
        classes: Option<ClassReport>,
        seconds: f64,
    },
    Failed(String),
}

/// One model's row set.
struct Row {
    file: String,
    /// Points and stations of the scan, its time; or why it could not be scanned.
    scan: Result<(usize, usize, f64), String>,
    reference: Option<Model>,
    labelled: Option<Run>,
    raw: Option<Run>,
}

/// `f()`, a panic in it an error (a model the pipeline fails on is a row, not an abort).
fn guarded<T>(f: impl FnOnce() -> Result<T>) -> Result<T> {
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(p) => {
            let why: &str = if let Some(s) = p.downcast_ref::<&str>() {
                s
            } else if let Some(s) = p.downcast_ref::<String>() {
                s
            } else {
                "no message"
            };
            Err(anyhow::anyhow!("panicked: {why}"))
        }
    }
}

/// Writes a reconstruction's `model.json` and `plan.svg` (over `cloud`) into `dir`.
fn write_model(tx: &OutputDir, dir: &Path, model: &Model, cloud: &PointCloud) -> Result<()> {
    output::model_json(tx, dir.join("model.json"), model)?;
    let svg = spacewise_export::svg::plan(model, Some(cloud), 40_000);
    write_file(tx, dir.join("plan.svg"), |w| w.write_all(svg.as_bytes()))
}

/// Runs the benchmark over `files` into `tx` (`benchmark.md`; per model `reference.json`,
/// `reference.svg`, `labelled/` and `raw/` with `model.json` and `plan.svg`); returns the
/// tables.
pub fn benchmark(
    tx: &OutputDir,
    files: &[PathBuf],
    cfg: &Config,
    o: &ScanOptions,
) -> Result<String> {
    let bar = indicatif::ProgressBar::new(3 * files.len() as u64);
    let mut rows = Vec::new();
    for f in files {
        let file = f
            .file_name()
            .map_or(String::new(), |s| s.to_string_lossy().into_owned());
        let dir = PathBuf::from(folder(f));
        let mut row = Row {
            file: file.clone(),
            scan: Err(String::new()),
            reference: None,
            labelled: None,
            raw: None,
        };
        let t = Instant::now();
        let scanned = guarded(|| {
            let read = read_ifc(f)?;
            let st = super::synth_ifc::stations(&read, None, o)?;
            let scan = spacewise_scan_ifc::scan(&read, &st, o, &|| {})?;
            Ok((read, scan))
        });
        bar.inc(1);
        let (read, scan) = match scanned {
            Ok(v) => v,
            Err(e) => {
                row.scan = Err(format!("{e:#}"));
                bar.inc(2);
                rows.push(row);
                continue;
            }
        };
        row.scan = Ok((
            scan.cloud.len(),
            scan.stations.len(),
            t.elapsed().as_secs_f64(),
        ));
        let numbered = spacewise_scan_ifc::numbered(&read.model);
        let reference = &numbered;
        output::model_json(tx, dir.join("reference.json"), reference)?;
        let svg = spacewise_export::svg::plan(reference, Some(&scan.cloud), 40_000);
        write_file(tx, dir.join("reference.svg"), |w| {
            w.write_all(svg.as_bytes())
        })?;
        let adjacency = spacewise_scan_ifc::adjacency(reference);

        let t = Instant::now();
        let labelled = guarded(|| {
            Ok(spacewise_pipeline::reconstruct_building(
                &Input {
                    semantic: scan.cloud.view(),
                    spaces: None,
                    adjacency: (!adjacency.pairs.is_empty()).then_some(&adjacency),
                },
                cfg,
            )?)
        });
        let seconds = t.elapsed().as_secs_f64();
        row.labelled = Some(match labelled {
            Ok(rec) => {
                write_model(tx, &dir.join("labelled"), &rec.model, &scan.cloud)?;
                Run::Scored {
                    report: Box::new(spacewise_eval::evaluate_storeys(
                        reference,
                        &rec.model,
                        &Default::default(),
                    )),
                    classes: None,
                    seconds,
                }
            }
            Err(e) => Run::Failed(e.to_string()),
        });
        bar.inc(1);

        let mut raw = scan.raw_cloud();
        let stations = scan.positions();
        let t = Instant::now();
        let made = guarded(|| {
            Ok(spacewise_pipeline::reconstruct_raw(
                &mut raw,
                &spacewise_segment::Seeds::Stations(&stations),
                cfg,
                &mut |_| {},
            )?)
        });
        let seconds = t.elapsed().as_secs_f64();
        row.raw = Some(match made {
            Ok(out) => {
                let model = spacewise_eval::relabel_storeys_by_overlap(
                    reference,
                    &out.reconstruction.model,
                );
                write_model(tx, &dir.join("raw"), &model, &raw)?;
                Run::Scored {
                    report: Box::new(spacewise_eval::evaluate_storeys(
                        reference,
                        &model,
                        &Default::default(),
                    )),
                    classes: Some(spacewise_eval::class_scores(&scan.cloud.class, &raw.class)),
                    seconds,
                }
            }
            Err(e) => Run::Failed(e.to_string()),
        });
        bar.inc(1);
        row.reference = Some(numbered);
        rows.push(row);
    }
    bar.finish_and_clear();
    let md = tables(&rows, o);
    write_file(tx, "benchmark.md", |w| w.write_all(md.as_bytes()))?;
    Ok(md)
}

/// `Some(v)` to three decimals, `None` a dash.
fn opt(v: Option<f64>) -> String {
    v.map_or("–".into(), |v| format!("{v:.3}"))
}

/// The model's walls that match no reference wall.
fn extra_walls(r: &Report) -> usize {
    let matched: std::collections::BTreeSet<&str> = r
        .walls
        .iter()
        .flat_map(|w| w.model.iter().map(String::as_str))
        .collect();
    r.walls_model.saturating_sub(matched.len())
}

/// The matched reference wall whose length is worst: its error and the first characters of
/// its id.
fn worst_wall(r: &Report) -> Option<(f64, String)> {
    r.walls
        .iter()
        .filter(|w| !w.model.is_empty())
        .max_by(|a, b| a.length_error.total_cmp(&b.length_error))
        .map(|w| (w.length_error, w.reference.chars().take(8).collect()))
}

/// A storey's row of the table.
fn storey_row(path: &str, name: &str, r: &Report) -> String {
    let rooms = r.rooms.len();
    let (mean, min) = if rooms == 0 {
        (None, None)
    } else {
        (
            Some(r.room_iou_mean),
            Some(r.rooms.iter().map(|s| s.iou).fold(1.0, f64::min)),
        )
    };
    let matched = r.walls_matched > 0;
    let worst = worst_wall(r).map_or("–".into(), |(e, id)| format!("{e:.3} ({id}…)"));
    format!(
        "| {path} | {name} | {rooms} | {} | {} | {} | {}/{} | {} | {} | {} | {worst} | {} | {} | {:.3} | {}/{} | {} / {} |\n",
        r.rooms_found(0.5),
        opt(mean),
        opt(min),
        r.walls_matched,
        r.walls_reference,
        r.walls_reference.saturating_sub(r.walls_matched),
        extra_walls(r),
        opt(matched.then_some(r.length_error)),
        opt(matched.then_some(r.thickness_error)),
        opt(matched.then_some(r.height_error)),
        r.completeness_10cm,
        r.openings_matched,
        r.openings_reference,
        opt(r.opening_precision),
        opt(r.opening_recall),
    )
}

/// The tables: per model a line of what was scanned and a row per path and storey.
fn tables(rows: &[Row], o: &ScanOptions) -> String {
    let mut md = String::new();
    md.push_str(&format!(
        "Scanned at a {}° step, range noise {} m, doors {}, {} of the rays on a window pane returned; stations at each IfcSpace's pole of inaccessibility {} m over its floor (one per {} m²). Labelled: the scan's own classes and spaces; raw: coordinates only, segmented with the stations as seeds.\n\n",
        o.step_deg,
        o.noise,
        match o.doors {
            spacewise_scan_ifc::Doors::Open => "open",
            spacewise_scan_ifc::Doors::Closed => "closed",
        },
        o.glass_return,
        o.station_height,
        o.area_per_station,
    ));
    for row in rows {
        md.push_str(&format!("**{}**", row.file));
        let (points, stations, secs) = match &row.scan {
            Ok(s) => *s,
            Err(e) => {
                md.push_str(&format!(
                    ": not scanned: {}\n\n",
                    e.replace('|', "/").replace('\n', " ")
                ));
                continue;
            }
        };
        let m = row.reference.as_ref();
        md.push_str(&format!(
            " — reference: {} storeys, {} spaces, {} walls, {} openings; scan: {points} points from {stations} stations in {secs:.1} s",
            m.map_or(0, |m| m.storeys.len()),
            m.map_or(0, |m| m.spaces.len()),
            m.map_or(0, |m| m.walls.len()),
            m.map_or(0, |m| m.openings.len()),
        ));
        for (path, run) in [("labelled", &row.labelled), ("raw", &row.raw)] {
            if let Some(Run::Scored {
                report,
                seconds,
                classes,
            }) = run
            {
                md.push_str(&format!(
                    "; {path} {seconds:.1} s, {}/{} storeys",
                    report.storeys_matched, report.storeys_reference
                ));
                if let Some(c) = classes {
                    let pr = |k: Class| {
                        c.of(k).map_or("–".into(), |s| {
                            format!("{:.2}/{:.2}", s.precision, s.recall)
                        })
                    };
                    md.push_str(&format!(
                        " (per point P/R: wall {}, floor {}, ceiling {})",
                        pr(Class::Wall),
                        pr(Class::Floor),
                        pr(Class::Ceiling)
                    ));
                }
            }
        }
        md.push_str("\n\n");
        md.push_str("| path | storey | rooms | found (IoU ≥ 0.5) | room IoU mean | room IoU min | walls matched | missing | extra | δ length (m) | worst wall δ length (m) | δ thickness (m) | δ height (m) | completeness 10 cm | openings matched | openings P / R |\n");
        md.push_str(
            "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
        );
        for (path, run) in [("labelled", &row.labelled), ("raw", &row.raw)] {
            match run {
                Some(Run::Scored { report, .. }) => {
                    for s in &report.storeys {
                        let name = match &s.model {
                            Some(_) => s.name.clone(),
                            None => format!("{} (not found)", s.name),
                        };
                        md.push_str(&storey_row(path, &name, &s.report));
                    }
                }
                Some(Run::Failed(e)) => md.push_str(&format!(
                    "| {path} | failed: {} | | | | | | | | | | | | | | |\n",
                    e.replace('|', "/").replace('\n', " ")
                )),
                None => {}
            }
        }
        md.push('\n');
    }
    md
}
