//! `spacewise benchmark`: generate buildings from easy to hard, reconstruct and score each, and
//! write the table (a Table 4.3) as `benchmark.md`.

use super::output::{self, write_file, WriteArgs};
use super::preset::PresetArg;
use super::print::out;
use anyhow::{Context, Result};
use clap::Args;
use spacewise_export::outputs::OutputDir;
use spacewise_pipeline::{Config, Input, Preset};
use spacewise_synth::{Difficulty, SynthOptions};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The arguments of `spacewise benchmark`.
#[derive(Args)]
pub struct BenchmarkArgs {
    #[arg(long, default_value = "out/benchmark")]
    out: PathBuf,
    #[arg(long, default_value_t = 12)]
    count: usize,
    /// Seed of the first building (the benchmark's are 100 on; others are held out).
    #[arg(long, default_value_t = 100)]
    first_seed: u64,
    #[arg(long, default_value_t = 400_000)]
    points: usize,
    #[arg(long, value_enum, default_value_t = PresetArg::Default)]
    preset: PresetArg,
    #[command(flatten)]
    write: WriteArgs,
}

/// What the benchmark writes into `--out`: `benchmark.md` and one folder per building (`b100`,
/// ...); a run with fewer buildings removes the folders of the others.
fn owned(name: &str) -> bool {
    name == "benchmark.md"
        || name
            .strip_prefix('b')
            .is_some_and(|n| !n.is_empty() && n.bytes().all(|c| c.is_ascii_digit()))
}

/// Runs `spacewise benchmark`.
pub fn run(a: &BenchmarkArgs) -> Result<()> {
    let tx = output::begin(&a.out, Box::new(owned), &a.write)?;
    let md = benchmark(&tx, a.count, a.first_seed, a.points, a.preset.into())?;
    tx.commit()?;
    out!("{md}");
    Ok(())
}

/// Runs the benchmark, writing each building's models and the table into `tx`; returns the
/// table.
fn benchmark(
    tx: &OutputDir,
    count: usize,
    first_seed: u64,
    points: usize,
    preset: Preset,
) -> Result<String> {
    let cfg = Config::preset(preset);
    let bar = indicatif::ProgressBar::new(count as u64);
    let mut rows = Vec::new();
    for k in 0..count {
        let d = match k * 3 / count.max(1) {
            0 => Difficulty::Easy,
            1 => Difficulty::Medium,
            _ => Difficulty::Hard,
        };
        let seed = first_seed + k as u64;
        let mut o = SynthOptions::for_difficulty(seed, d);
        o.points = points;
        let b = spacewise_synth::generate(&o);
        let t = Instant::now();
        let rec = spacewise_pipeline::reconstruct(
            &Input {
                semantic: &b.cloud,
                spaces: None,
                adjacency: Some(&b.adjacency),
            },
            &cfg,
        )
        .with_context(|| format!("building {seed} ({})", name(d)))?;
        let secs = t.elapsed().as_secs_f64();
        let r = spacewise_eval::evaluate(&b.reference, &rec.model, &Default::default());
        let dir = Path::new(&format!("b{seed}")).to_path_buf();
        output::model_json(tx, dir.join("model.json"), &rec.model)?;
        output::model_json(tx, dir.join("reference.json"), &b.reference)?;
        rows.push((
            seed,
            d,
            b.cloud.len(),
            b.reference.spaces.len(),
            o.rotation_deg,
            o.offset[0] != 0.0,
            secs,
            r,
        ));
        bar.inc(1);
    }
    bar.finish_and_clear();
    let mut md = String::new();
    md.push_str("| building | difficulty | points | rooms | rotation | georef | δ length (m) | δ thickness (m) | δ height (m) | walls matched | completeness 10 cm | correctness 10 cm | room IoU | time (s) |\n");
    md.push_str("|---|---|---:|---:|---:|:-:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    let n = rows.len().max(1) as f64;
    let mut avg = [0.0; 7];
    for (seed, d, pts, rooms, rot, geo, secs, r) in &rows {
        md.push_str(&format!(
            "| b{seed} | {} | {pts} | {rooms} | {rot:.1}° | {} | {:.3} | {:.3} | {:.3} | {}/{} | {:.3} | {:.3} | {:.3} | {secs:.3} |\n",
            name(*d),
            if *geo { "yes" } else { "no" },
            r.length_error, r.thickness_error, r.height_error, r.walls_matched, r.walls_reference, r.completeness_10cm, r.correctness_10cm, r.room_iou_mean
        ));
        for (k, v) in [
            r.length_error,
            r.thickness_error,
            r.height_error,
            r.completeness_10cm,
            r.correctness_10cm,
            r.room_iou_mean,
            *secs,
        ]
        .iter()
        .enumerate()
        {
            avg[k] += v / n;
        }
    }
    md.push_str(&format!(
        "| **average** | | | | | | **{:.3}** | **{:.3}** | **{:.3}** | | **{:.3}** | **{:.3}** | **{:.3}** | **{:.3}** |\n",
        avg[0], avg[1], avg[2], avg[3], avg[4], avg[5], avg[6]
    ));
    md.push_str("| thesis Table 4.3 average | | | | | | 0.13 | 0.08 | 0.07 | | | | | 10–22 |\n");
    md.push('\n');
    md.push_str(&openings_table(
        &rows.iter().map(|r| (r.0, r.1, &r.7)).collect::<Vec<_>>(),
    ));
    write_file(tx, "benchmark.md", |w| w.write_all(md.as_bytes()))?;
    Ok(md)
}

/// Doors and windows per building and per difficulty (pooled: matched over found and over
/// reference openings; errors over the matched ones).
fn openings_table(rows: &[(u64, Difficulty, &spacewise_eval::Report)]) -> String {
    let mut md = String::new();
    md.push_str("| building | difficulty | openings | found | matched | precision | recall | F1 | δ width (m) | δ height (m) | δ sill (m) |\n");
    md.push_str("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    let opt = |v: Option<f64>| v.map_or("–".to_string(), |v| format!("{v:.3}"));
    let mut line = |name: String, d: String, rs: &[&spacewise_eval::Report], bold: bool| {
        let (nr, nm, tp): (usize, usize, usize) = rs.iter().fold((0, 0, 0), |a, r| {
            (
                a.0 + r.openings_reference,
                a.1 + r.openings_model,
                a.2 + r.openings_matched,
            )
        });
        let p = (nm > 0).then(|| tp as f64 / nm as f64);
        let rc = (nr > 0).then(|| tp as f64 / nr as f64);
        let f1 = match (p, rc) {
            (Some(p), Some(r)) if p + r > 0.0 => Some(2.0 * p * r / (p + r)),
            _ => None,
        };
        let err = |f: fn(&spacewise_eval::OpeningMatch) -> f64| {
            let m: Vec<f64> = rs
                .iter()
                .flat_map(|r| r.openings.iter())
                .filter(|o| o.model.is_some())
                .map(f)
                .collect();
            (!m.is_empty()).then(|| m.iter().sum::<f64>() / m.len() as f64)
        };
        let b = |s: String| if bold { format!("**{s}**") } else { s };
        md.push_str(&format!(
            "| {name} | {d} | {nr} | {nm} | {tp} | {} | {} | {} | {} | {} | {} |\n",
            b(opt(p)),
            b(opt(rc)),
            b(opt(f1)),
            b(opt(err(|o| o.width_error))),
            b(opt(err(|o| o.height_error))),
            b(opt(err(|o| o.sill_error))),
        ));
    };
    for (seed, d, r) in rows {
        line(format!("b{seed}"), name(*d).to_string(), &[*r], false);
    }
    for d in [Difficulty::Easy, Difficulty::Medium, Difficulty::Hard] {
        let rs: Vec<&spacewise_eval::Report> =
            rows.iter().filter(|r| r.1 == d).map(|r| r.2).collect();
        if !rs.is_empty() {
            line(format!("**{}**", name(d)), String::new(), &rs, true);
        }
    }
    let all: Vec<&spacewise_eval::Report> = rows.iter().map(|r| r.2).collect();
    line("**all**".into(), String::new(), &all, true);
    md
}

/// A difficulty as the table names it.
fn name(d: Difficulty) -> &'static str {
    match d {
        Difficulty::Easy => "Easy",
        Difficulty::Medium => "Medium",
        Difficulty::Hard => "Hard",
    }
}
