//! `spacewise benchmark --real DIR`: every real scan under `DIR` (a folder per scan holding
//! `cloud.ply`) reconstructed as `reconstruct --cloud` does it; where the folder holds the
//! annotators' `reference.json` (`../shared/real/s3dis_room`), the model is scored against it:
//! each main face against the room's edge on it, the height, the openings matched along
//! their walls and the columns. Scans without a reference are reported by what was made.

use super::input::{class_map, read_cloud};
use super::output::{self, write_file};
use anyhow::{Context, Result};
use spacewise_cloud::{ReadOptions, Role};
use spacewise_eval::annotated::{self, AnnotatedRoom, AnnotatedScore, Axis};
use spacewise_export::outputs::OutputDir;
use spacewise_pipeline::{Config, Input};
use std::path::Path;
use std::time::Instant;

/// The scan folders of `dir` (those holding `cloud.ply`), by name.
pub fn scans(dir: &Path) -> Result<Vec<String>> {
    let mut v = Vec::new();
    for e in std::fs::read_dir(dir).with_context(|| format!("reading {}", dir.display()))? {
        let e = e?;
        if e.path().join("cloud.ply").is_file() {
            v.push(e.file_name().to_string_lossy().into_owned());
        }
    }
    if v.is_empty() {
        anyhow::bail!(
            "{}: no scan folders (a folder per scan holding cloud.ply, and reference.json where annotated)",
            dir.display()
        );
    }
    v.sort();
    Ok(v)
}

/// What one scan gave.
enum Outcome {
    Scored(Box<AnnotatedScore>),
    Made { spaces: usize, walls: usize },
    Failed(String),
}

/// Runs the benchmark over the scan folders `names` of `dir` ([`scans`]), writing each scan's `model.json` and `benchmark.md` into
/// `tx`; returns the tables.
pub fn benchmark(tx: &OutputDir, dir: &Path, names: &[String], cfg: &Config) -> Result<String> {
    let classes = class_map(None)?;
    let mut rows = Vec::new();
    for name in names {
        let folder = dir.join(name);
        let reference = folder.join("reference.json");
        let room: Option<AnnotatedRoom> = if reference.is_file() {
            let text = std::fs::read_to_string(&reference)
                .with_context(|| format!("reading {}", reference.display()))?;
            Some(
                serde_json::from_str(&text)
                    .with_context(|| format!("{}: not an annotated room", reference.display()))?,
            )
        } else {
            None
        };
        let cloud_path = folder.join("cloud.ply");
        let mut cloud = read_cloud(&cloud_path, &ReadOptions::new(Role::Points), &classes)?;
        let points = cloud.len();
        let t = Instant::now();
        let made = if spacewise_segment::unlabelled(&cloud).is_none() {
            spacewise_pipeline::reconstruct_building(
                &Input {
                    semantic: cloud.view(),
                    spaces: None,
                    adjacency: None,
                },
                cfg,
            )
            .map_err(anyhow::Error::from)
        } else {
            spacewise_pipeline::reconstruct_raw(
                &mut cloud,
                &spacewise_segment::Seeds::None,
                cfg,
                &mut |_| {},
            )
            .map(|r| r.reconstruction)
            .map_err(anyhow::Error::from)
        };
        let secs = t.elapsed().as_secs_f64();
        let outcome = match made {
            // (Its Display names its causes already: `{:#}` would repeat them.)
            Err(e) => Outcome::Failed(e.to_string()),
            Ok(rec) => {
                output::model_json(tx, Path::new(name).join("model.json"), &rec.model)?;
                match &room {
                    Some(r) => Outcome::Scored(Box::new(annotated::score(&rec.model, r))),
                    None => Outcome::Made {
                        spaces: rec.model.spaces.len(),
                        walls: rec.model.walls.len(),
                    },
                }
            }
        };
        rows.push((name.clone(), points, secs, outcome));
    }
    let md = tables(&rows);
    write_file(tx, "benchmark.md", |w| w.write_all(md.as_bytes()))?;
    Ok(md)
}

/// The tables: one row per annotated room (its worst face beside each), its openings one by
/// one, and the scans without a reference.
fn tables(rows: &[(String, usize, f64, Outcome)]) -> String {
    let mut md = String::new();
    md.push_str("| real room | points | worst face (m) | faces: offset from the main face (m) | height (m) | openings found | worst width error (m) | extra openings | columns found | time (s) |\n");
    md.push_str("|---|---:|---:|---|---:|---:|---:|---:|---:|---:|\n");
    let mut openings = String::new();
    let mut other = String::new();
    for (name, points, secs, o) in rows {
        match o {
            Outcome::Scored(s) => {
                let faces: Vec<String> = s
                    .walls
                    .iter()
                    .map(|w| {
                        let axis = match w.normal_axis {
                            Axis::X => "x",
                            Axis::Y => "y",
                        };
                        match w.offset {
                            Some(d) => format!("{axis} {:.3}: {d:+.3}", w.main_face),
                            None => format!("{axis} {:.3}: none", w.main_face),
                        }
                    })
                    .collect();
                let height = s.height.map_or("none".to_string(), |h| {
                    format!("{h:.3} ({:+.3})", h - s.reference_height)
                });
                md.push_str(&format!(
                    "| {name} | {points} | {:.3} | {} | {height} | {}/{} | {:.3} | {} | {}/{} ({} extra) | {secs:.2} |\n",
                    s.worst_face(),
                    faces.join("; "),
                    s.openings_found(),
                    s.openings.len(),
                    s.worst_width(),
                    s.extra_openings,
                    s.columns_found,
                    s.columns,
                    s.extra_columns,
                ));
                for r in &s.openings {
                    let found = match &r.found {
                        Some((id, kind, w, sill, head)) => format!(
                            "{id} ({kind:?}) | {w:.3} ({:+.3}) | {sill:.2} | {head:.2}",
                            w - r.width
                        ),
                        None => "not found | | |".into(),
                    };
                    openings.push_str(&format!(
                        "| {name} | {:?} | {:.3} | {:.2} | {:.2} | {found} |\n",
                        r.kind, r.width, r.sill, r.head
                    ));
                }
            }
            Outcome::Made { spaces, walls } => other.push_str(&format!(
                "| {name} | {points} | {spaces} spaces, {walls} walls | {secs:.2} |\n"
            )),
            Outcome::Failed(e) => other.push_str(&format!(
                "| {name} | {points} | failed: {} | {secs:.2} |\n",
                e.replace('|', "/").replace('\n', " ")
            )),
        }
    }
    if !openings.is_empty() {
        md.push_str("\n| real room | annotated opening | width (m) | sill (m) | head (m) | found | width (m) | sill (m) | head (m) |\n");
        md.push_str("|---|---|---:|---:|---:|---|---:|---:|---:|\n");
        md.push_str(&openings);
    }
    if !other.is_empty() {
        md.push_str("\n| real scan without a reference | points | made | time (s) |\n");
        md.push_str("|---|---:|---|---:|\n");
        md.push_str(&other);
    }
    md
}
