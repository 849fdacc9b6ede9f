//! `spacewise benchmark`: generate buildings from easy to hard, reconstruct and score each, and
//! write the table (a Table 4.3) as `benchmark.md`.

use super::output::{self, write_file, WriteArgs};
use super::preset::PresetArg;
use super::print::out;
use anyhow::{Context, Result};
use clap::Args;
use spacewise_edit::regularise::wall_types;
use spacewise_export::outputs::OutputDir;
use spacewise_pipeline::{Config, Input};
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
    /// Run every building raw too (coordinates only, segmented first), without and with its
    /// scanner stations, and write those tables (`benchmark.md`) instead: per-point classes,
    /// rooms matched by overlap, walls, and the time against the labelled run.
    #[arg(long)]
    raw: bool,
    /// The plans: the generator's classic offices and split plans, or angled ones (a wing at
    /// 30-45°, diagonal walls).
    #[arg(long, value_enum, default_value_t = PlansArg::Classic)]
    plans: PlansArg,
    /// Share of window pairs with a pilaster between them (`synth --pilasters`): the same
    /// buildings with piers standing out of their walls' faces.
    #[arg(long, default_value_t = 0.0, value_parser = super::synth::share)]
    pilasters: f64,
    /// The same buildings with real rooms' features (`synth --tall-windows`, `--bands`,
    /// `--open-doors`, `--columns`, `--off-plane`, `--real-features`), and (one storey, labelled)
    /// a table of the figures issue 27 asks of them after the others.
    #[command(flatten)]
    features: super::synth::FeatureArgs,
    /// Whole buildings of 2 to N storeys instead (issue 11): storeys, slabs and each storey's
    /// walls scored (see `benchmark_storeys.rs`); with --raw, from their raw clouds.
    #[arg(long, value_parser = clap::value_parser!(u64).range(2..=5))]
    storeys: Option<u64>,
    /// Regularise every model too (`[regularise]` of the preset, enabled) and add a table of
    /// the figures without and with it: thickness error, wall types against the distinct true
    /// thicknesses, what moved (issue 12).
    #[arg(long)]
    regularise: bool,
    /// Real scans instead: every folder of DIR holding a `cloud.ply` reconstructed, and scored
    /// against its annotators' `reference.json` where it has one (`../shared/real`).
    #[arg(long, value_name = "DIR", conflicts_with_all = ["storeys", "raw", "regularise"])]
    real: Option<PathBuf>,
    /// Architects' IFC models instead (`../shared/ifc`): every `.ifc` file of DIR scanned by
    /// simulation from its own triangles (as `synth --from-ifc`), reconstructed labelled and
    /// raw, and scored storey by storey against the reference read from the same IFC; plans
    /// in a folder per model.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["storeys", "raw", "regularise", "real"])]
    ifc: Option<PathBuf>,
    /// With --ifc: the scan's angular step (degrees; `synth --from-ifc --step`).
    #[arg(long, value_name = "DEGREES", requires = "ifc")]
    step: Option<f64>,
    /// Parameters over the preset (`--config FILE`, `--set section.key=value`), as
    /// `reconstruct` takes them.
    #[command(flatten)]
    params: super::reconstruct::ParamArgs,
    #[command(flatten)]
    write: WriteArgs,
}

/// Which plans a benchmark generates.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum PlansArg {
    Classic,
    Angled,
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
    if a.regularise && (a.storeys.is_some() || a.raw) {
        anyhow::bail!("--regularise adds its table to the labelled one-storey benchmark: leave out --storeys and --raw");
    }
    if let Some(dir) = &a.real {
        let names = super::benchmark_real::scans(dir)?;
        let own = names.clone();
        let owned = move |n: &str| n == "benchmark.md" || own.iter().any(|s| s == n);
        let tx = output::begin(&a.out, Box::new(owned), &a.write)?;
        let (cfg, _) = super::reconstruct::config_from(a.preset.into(), &a.params, &[])?;
        let md = super::benchmark_real::benchmark(&tx, dir, &names, &cfg)?;
        tx.commit()?;
        out!("{md}");
        return Ok(());
    }
    if let Some(dir) = &a.ifc {
        let files = super::benchmark_ifc::models(dir)?;
        let own: Vec<String> = files
            .iter()
            .map(|f| super::benchmark_ifc::folder(f))
            .collect();
        let owned = move |n: &str| n == "benchmark.md" || own.iter().any(|s| s == n);
        let mut o = spacewise_scan_ifc::ScanOptions::default();
        if let Some(s) = a.step {
            o.step_deg = s;
        }
        o.validate()?;
        let (cfg, _) = super::reconstruct::config_from(a.preset.into(), &a.params, &[])?;
        let tx = output::begin(&a.out, Box::new(owned), &a.write)?;
        let md = super::benchmark_ifc::benchmark(&tx, &files, &cfg, &o)?;
        tx.commit()?;
        out!("{md}");
        return Ok(());
    }
    let tx = output::begin(&a.out, Box::new(owned), &a.write)?;
    if let Some(n) = a.storeys {
        let (cfg, _) = super::reconstruct::config_from(a.preset.into(), &a.params, &[])?;
        let md = super::benchmark_storeys::benchmark(
            &tx,
            a.first_seed..a.first_seed + a.count as u64,
            a.points,
            &cfg,
            a.pilasters,
            &a.features,
            n as usize,
            a.raw,
        )?;
        tx.commit()?;
        out!("{md}");
        return Ok(());
    }
    let md = if a.raw {
        raw_benchmark(&tx, a)?
    } else {
        benchmark(&tx, a)?
    };
    tx.commit()?;
    out!("{md}");
    Ok(())
}

/// Runs the benchmark, writing each building's models and the table into `tx`; returns the
/// table.
fn benchmark(tx: &OutputDir, a: &BenchmarkArgs) -> Result<String> {
    let count = a.count;
    let (cfg, _) = super::reconstruct::config_from(a.preset.into(), &a.params, &[])?;
    let bar = indicatif::ProgressBar::new(count as u64);
    let mut rows = Vec::new();
    let mut references = Vec::new();
    let mut regularised = Vec::new();
    for k in 0..count {
        let (seed, d, o) = building(k, a);
        let b = spacewise_synth::generate(&o);
        let (rec, secs) = labelled(&b, &cfg, seed, d)?;
        let r = spacewise_eval::evaluate(&b.reference, &rec.model, &Default::default());
        let dir = Path::new(&format!("b{seed}")).to_path_buf();
        if a.regularise {
            let g = spacewise_edit::regularise(&rec.model, &cfg.regularise)
                .with_context(|| format!("building {seed}"))?;
            let rg = spacewise_eval::evaluate(&b.reference, &g.model, &Default::default());
            output::model_json(tx, dir.join("regularised.json"), &g.model)?;
            regularised.push(RegRow {
                seed,
                truth: wall_types(&b.reference).len(),
                before: wall_types(&rec.model).len(),
                after: g.types.len(),
                moved: g.max_moved,
                walls: (rec.model.walls.len(), g.model.walls.len()),
                r: r.clone(),
                rg,
            });
        }
        output::model_json(tx, dir.join("model.json"), &rec.model)?;
        output::model_json(tx, dir.join("reference.json"), &b.reference)?;
        references.push(b.reference.clone());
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
    md.push_str("| building | difficulty | points | rooms | rotation | georef | δ length (m) | δ length worst wall (m) | δ thickness (m) | δ height (m) | walls matched | completeness 10 cm | correctness 10 cm | room IoU | room IoU min | time (s) |\n");
    md.push_str("|---|---|---:|---:|---:|:-:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    let n = rows.len().max(1) as f64;
    let mut avg = [0.0; 7];
    for (seed, d, pts, rooms, rot, geo, secs, r) in &rows {
        md.push_str(&format!(
            "| b{seed} | {} | {pts} | {rooms} | {rot:.1}° | {} | {:.3} | {:.3} | {:.3} | {:.3} | {}/{} | {:.3} | {:.3} | {:.3} | {:.3} | {secs:.3} |\n",
            name(*d),
            if *geo { "yes" } else { "no" },
            r.length_error, worst_wall(r), r.thickness_error, r.height_error, r.walls_matched, r.walls_reference, r.completeness_10cm, r.correctness_10cm, r.room_iou_mean, least_room(r)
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
    let worst = rows.iter().map(|r| worst_wall(&r.7)).fold(0.0, f64::max);
    let least = rows.iter().map(|r| least_room(&r.7)).fold(1.0, f64::min);
    md.push_str(&format!(
        "| **average** (worst: of all) | | | | | | **{:.3}** | **{worst:.3}** | **{:.3}** | **{:.3}** | | **{:.3}** | **{:.3}** | **{:.3}** | **{least:.3}** | **{:.3}** |\n",
        avg[0], avg[1], avg[2], avg[3], avg[4], avg[5], avg[6]
    ));
    md.push_str(
        "| thesis Table 4.3 average | | | | | | 0.13 | | 0.08 | 0.07 | | | | | | 10–22 |\n",
    );
    md.push('\n');
    md.push_str(&openings_table(
        &rows.iter().map(|r| (r.0, r.1, &r.7)).collect::<Vec<_>>(),
    ));
    if a.regularise {
        md.push('\n');
        md.push_str(&regularise_table(&regularised));
    }
    if a.features.any() {
        md.push('\n');
        md.push_str(&format!("With {}:\n\n", a.features.names().join(", ")));
        md.push_str(&features_table(
            &rows
                .iter()
                .zip(&references)
                .map(|(r, m)| (r.0, r.1, &r.7, m))
                .collect::<Vec<_>>(),
        ));
    }
    write_file(tx, "benchmark.md", |w| w.write_all(md.as_bytes()))?;
    Ok(md)
}

/// One building's model without and with regularisation.
struct RegRow {
    seed: u64,
    /// Distinct thicknesses of the reference's walls, of the model's, and the types after.
    truth: usize,
    before: usize,
    after: usize,
    /// Farthest a wall end moved (m).
    moved: f64,
    /// Walls without and with.
    walls: (usize, usize),
    r: spacewise_eval::Report,
    rg: spacewise_eval::Report,
}

/// The regularisation table: per building, the figures without → with.
fn regularise_table(rows: &[RegRow]) -> String {
    let mut md = String::new();
    md.push_str("| building | true thicknesses | thicknesses → wall types | walls | δ thickness (m) | δ length (m) | completeness 10 cm | room IoU | ends moved ≤ (m) |\n");
    md.push_str("|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    let n = rows.len().max(1) as f64;
    let mut avg = [0.0; 8];
    for g in rows {
        let (r, q) = (&g.r, &g.rg);
        md.push_str(&format!(
            "| b{} | {} | {} → {} | {} → {} | {:.4} → {:.4} | {:.3} → {:.3} | {:.3} → {:.3} | {:.3} → {:.3} | {:.3} |\n",
            g.seed, g.truth, g.before, g.after, g.walls.0, g.walls.1,
            r.thickness_error, q.thickness_error, r.length_error, q.length_error,
            r.completeness_10cm, q.completeness_10cm, r.room_iou_mean, q.room_iou_mean, g.moved
        ));
        for (k, v) in [
            r.thickness_error,
            q.thickness_error,
            r.length_error,
            q.length_error,
            r.completeness_10cm,
            q.completeness_10cm,
            r.room_iou_mean,
            q.room_iou_mean,
        ]
        .iter()
        .enumerate()
        {
            avg[k] += v / n;
        }
    }
    md.push_str(&format!(
        "| **average** | | | | **{:.4} → {:.4}** | **{:.3} → {:.3}** | **{:.3} → {:.3}** | **{:.3} → {:.3}** | |\n",
        avg[0], avg[1], avg[2], avg[3], avg[4], avg[5], avg[6], avg[7]
    ));
    md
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

/// The `k`-th of the `a.count` buildings from `a.first_seed`: its seed, difficulty (easy to
/// hard in thirds) and options (`a.points`, `a.plans`).
fn building(k: usize, a: &BenchmarkArgs) -> (u64, Difficulty, SynthOptions) {
    let d = match k * 3 / a.count.max(1) {
        0 => Difficulty::Easy,
        1 => Difficulty::Medium,
        _ => Difficulty::Hard,
    };
    let seed = a.first_seed + k as u64;
    let mut o = SynthOptions::for_difficulty(seed, d);
    o.points = a.points;
    o.pilasters = a.pilasters;
    a.features.apply(&mut o);
    if a.plans == PlansArg::Angled {
        o.layout = spacewise_synth::LayoutKind::Angled;
    }
    (seed, d, o)
}

/// The figures issue 27 asks of buildings with real rooms' features, per building and over all:
/// wall length error (mean and the worst matched wall), exterior walls' thickness error,
/// completeness at 10 cm, openings' precision and recall, room IoU (mean and the least room),
/// and the reference's columns.
fn features_table(
    rows: &[(
        u64,
        Difficulty,
        &spacewise_eval::Report,
        &spacewise_model::Model,
    )],
) -> String {
    let mut md = String::new();
    md.push_str("| building | difficulty | walls matched | δ length mean (m) | δ length worst wall (m) | δ thickness exterior (m) | completeness 10 cm | openings P | openings R | room IoU mean | room IoU min | columns |\n");
    md.push_str("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    let exterior = |r: &spacewise_eval::Report, m: &spacewise_model::Model| -> Vec<f64> {
        r.walls
            .iter()
            .filter(|w| {
                !w.model.is_empty()
                    && m.walls.iter().any(|v| {
                        v.id == w.reference && v.kind == spacewise_model::WallKind::Exterior
                    })
            })
            .map(|w| w.thickness_error)
            .collect()
    };
    let mean = |v: &[f64]| (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64);
    let opt = |v: Option<f64>| v.map_or("–".to_string(), |v| format!("{v:.3}"));
    let (worst, least) = (worst_wall, least_room);
    let share = |a: usize, b: usize| (b > 0).then(|| a as f64 / b as f64);
    for (seed, d, r, m) in rows {
        md.push_str(&format!(
            "| b{seed} | {} | {}/{} | {:.3} | {:.3} | {} | {:.3} | {} | {} | {:.3} | {:.3} | {} |\n",
            name(*d),
            r.walls_matched,
            r.walls_reference,
            r.length_error,
            worst(r),
            opt(mean(&exterior(r, m))),
            r.completeness_10cm,
            opt(share(r.openings_matched, r.openings_model)),
            opt(share(r.openings_matched, r.openings_reference)),
            r.room_iou_mean,
            least(r),
            m.columns.len(),
        ));
    }
    let n = rows.len().max(1) as f64;
    let avg =
        |f: &dyn Fn(&spacewise_eval::Report) -> f64| rows.iter().map(|r| f(r.2)).sum::<f64>() / n;
    let ext: Vec<f64> = rows.iter().flat_map(|r| exterior(r.2, r.3)).collect();
    let (tp, nm, nr) = rows.iter().fold((0, 0, 0), |a, r| {
        (
            a.0 + r.2.openings_matched,
            a.1 + r.2.openings_model,
            a.2 + r.2.openings_reference,
        )
    });
    let (wm, wr) = rows.iter().fold((0, 0), |a, r| {
        (a.0 + r.2.walls_matched, a.1 + r.2.walls_reference)
    });
    md.push_str(&format!(
        "| **all** | | {wm}/{wr} | **{:.3}** | **{:.3}** | **{}** | **{:.3}** | **{}** | **{}** | **{:.3}** | **{:.3}** | {} |\n",
        avg(&|r| r.length_error),
        rows.iter().map(|r| worst(r.2)).fold(0.0, f64::max),
        opt(mean(&ext)),
        avg(&|r| r.completeness_10cm),
        opt(share(tp, nm)),
        opt(share(tp, nr)),
        avg(&|r| r.room_iou_mean),
        rows.iter().map(|r| least(r.2)).fold(1.0, f64::min),
        rows.iter().map(|r| r.3.columns.len()).sum::<usize>(),
    ));
    md.push_str("| target (issue 27) | | | ≤ 0.02 | | ≤ 0.03 | ≥ 0.95 | ≥ 0.9 | ≥ 0.9 | | | |\n");
    md
}

/// The labelled run of a building, and its time (s).
fn labelled(
    b: &spacewise_synth::Building,
    cfg: &Config,
    seed: u64,
    d: Difficulty,
) -> Result<(spacewise_pipeline::Reconstruction, f64)> {
    let t = Instant::now();
    let rec = spacewise_pipeline::reconstruct(
        &Input {
            semantic: b.cloud.view(),
            spaces: None,
            adjacency: Some(&b.adjacency),
        },
        cfg,
    )
    .with_context(|| format!("building {seed} ({})", name(d)))?;
    Ok((rec, t.elapsed().as_secs_f64()))
}

/// One raw run of a building.
struct RawRow {
    seed: u64,
    difficulty: Difficulty,
    points: usize,
    rooms: usize,
    classes: spacewise_eval::ClassReport,
    report: spacewise_eval::Report,
    /// `check`'s floor in no room (from the raw cloud, no reference) and the reference's room
    /// area that no room covers (from the reference): the two should agree.
    check_floor: Option<f64>,
    bare_reference: f64,
    seconds: f64,
    labelled_seconds: f64,
}

/// Runs every building labelled (for the time) and raw without and with its stations, writing
/// each raw model (`b100/raw.json`, `b100/raw-stations.json`) and the two tables into `tx`;
/// returns the tables.
fn raw_benchmark(tx: &OutputDir, a: &BenchmarkArgs) -> Result<String> {
    let count = a.count;
    let (cfg, _) = super::reconstruct::config_from(a.preset.into(), &a.params, &[])?;
    let bar = indicatif::ProgressBar::new(2 * count as u64);
    let mut rows: [Vec<RawRow>; 2] = [Vec::new(), Vec::new()];
    for k in 0..count {
        let (seed, d, o) = building(k, a);
        let b = spacewise_synth::generate(&o);
        let (_, labelled_seconds) = labelled(&b, &cfg, seed, d)?;
        let dir = Path::new(&format!("b{seed}")).to_path_buf();
        output::model_json(tx, dir.join("reference.json"), &b.reference)?;
        for (with, rows) in rows.iter_mut().enumerate() {
            let seeds = if with == 1 {
                spacewise_segment::Seeds::Stations(&b.stations)
            } else {
                spacewise_segment::Seeds::None
            };
            let mut raw = b.raw_cloud();
            let t = Instant::now();
            let out = spacewise_pipeline::reconstruct_raw(&mut raw, &seeds, &cfg, &mut |_| {})
                .with_context(|| format!("building {seed} ({}), raw", name(d)))?;
            let seconds = t.elapsed().as_secs_f64();
            let model = spacewise_eval::relabel_by_overlap(&b.reference, &out.reconstruction.model);
            let file = if with == 1 {
                "raw-stations.json"
            } else {
                "raw.json"
            };
            output::model_json(tx, dir.join(file), &out.reconstruction.model)?;
            let doubts = super::check::doubts(
                &out.reconstruction.model,
                &raw,
                true,
                super::check::CHECK_POINTS,
            );
            rows.push(RawRow {
                seed,
                difficulty: d,
                points: raw.len(),
                rooms: b.reference.spaces.len(),
                classes: spacewise_eval::class_scores(&b.surface, &raw.class),
                report: spacewise_eval::evaluate(&b.reference, &model, &Default::default()),
                check_floor: doubts.floor_outside,
                bare_reference: spacewise_eval::uncovered_share(&b.reference, &model),
                seconds,
                labelled_seconds,
            });
            bar.inc(1);
        }
    }
    bar.finish_and_clear();
    let mut md = String::new();
    for (title, rows) in [("without stations", &rows[0]), ("with stations", &rows[1])] {
        md.push_str(&format!("Raw, {title}:\n\n"));
        md.push_str(&raw_table(rows));
        md.push('\n');
    }
    write_file(tx, "benchmark.md", |w| w.write_all(md.as_bytes()))?;
    Ok(md)
}

/// The table of raw runs: per-point classes (precision / recall), rooms, walls, time.
fn raw_table(rows: &[RawRow]) -> String {
    let mut md = String::new();
    md.push_str("| building | difficulty | points | rooms | rooms found (IoU ≥ 0.5) | room IoU | room IoU min | wall P / R | floor P / R | ceiling P / R | δ length (m) | δ length worst wall (m) | δ thickness (m) | completeness 10 cm | floor in no room: check / reference | time raw (s) | time labelled (s) | raw / labelled |\n");
    md.push_str(
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    let bare = |check: Option<f64>, reference: f64| {
        format!(
            "{} / {reference:.3}",
            check.map_or("–".into(), |c| format!("{c:.3}"))
        )
    };
    let pr = |c: &spacewise_eval::ClassReport, k: spacewise_cloud::Class| {
        c.of(k).map_or("–".into(), |s| {
            format!("{:.3} / {:.3}", s.precision, s.recall)
        })
    };
    use spacewise_cloud::Class;
    for r in rows {
        let e = &r.report;
        md.push_str(&format!(
            "| b{} | {} | {} | {} | {} | {:.3} | {:.3} | {} | {} | {} | {:.3} | {:.3} | {:.3} | {:.3} | {} | {:.3} | {:.3} | {:.2} |\n",
            r.seed,
            name(r.difficulty),
            r.points,
            r.rooms,
            e.rooms_found(0.5),
            e.room_iou_mean,
            least_room(e),
            pr(&r.classes, Class::Wall),
            pr(&r.classes, Class::Floor),
            pr(&r.classes, Class::Ceiling),
            e.length_error,
            worst_wall(e),
            e.thickness_error,
            e.completeness_10cm,
            bare(r.check_floor, r.bare_reference),
            r.seconds,
            r.labelled_seconds,
            r.seconds / r.labelled_seconds.max(1e-9)
        ));
    }
    let n = rows.len().max(1) as f64;
    let mean = |f: &dyn Fn(&RawRow) -> f64| rows.iter().map(f).sum::<f64>() / n;
    // Per-point scores pooled over the buildings' points.
    let pooled = |k: Class| {
        let (mut t, mut f, mut c) = (0, 0, 0);
        for s in rows.iter().filter_map(|r| r.classes.of(k)) {
            (t, f, c) = (t + s.truth, f + s.found, c + s.correct);
        }
        let share = |a: usize, b: usize| if b == 0 { 1.0 } else { a as f64 / b as f64 };
        format!("**{:.3} / {:.3}**", share(c, f), share(c, t))
    };
    let found: usize = rows.iter().map(|r| r.report.rooms_found(0.5)).sum();
    let rooms: usize = rows.iter().map(|r| r.rooms).sum();
    md.push_str(&format!(
        "| **all** | | | {rooms} | **{found} ({:.1} %)** | **{:.3}** | **{:.3}** | {} | {} | {} | **{:.3}** | **{:.3}** | **{:.3}** | **{:.3}** | **{}** | **{:.3}** | **{:.3}** | **{:.2}** |\n",
        100.0 * found as f64 / rooms.max(1) as f64,
        mean(&|r| r.report.room_iou_mean),
        rows.iter().map(|r| least_room(&r.report)).fold(1.0, f64::min),
        pooled(Class::Wall),
        pooled(Class::Floor),
        pooled(Class::Ceiling),
        mean(&|r| r.report.length_error),
        rows.iter().map(|r| worst_wall(&r.report)).fold(0.0, f64::max),
        mean(&|r| r.report.thickness_error),
        mean(&|r| r.report.completeness_10cm),
        bare(
            rows.iter()
                .map(|r| r.check_floor)
                .try_fold(0.0f64, |a, c| c.map(|c| a.max(c))),
            rows.iter().map(|r| r.bare_reference).fold(0.0, f64::max)
        ),
        mean(&|r| r.seconds),
        mean(&|r| r.labelled_seconds),
        rows.iter().map(|r| r.seconds).sum::<f64>() / rows.iter().map(|r| r.labelled_seconds).sum::<f64>().max(1e-9)
    ));
    md.push_str("| target (issue 10) | | | | ≥ 95 % | ≥ 0.93 | | ≥ 0.95 | ≥ 0.95 | ≥ 0.95 | ≤ 0.05 | | ≤ 0.03 | ≥ 0.93 | ≤ 0.03 (issue 28) | | | ≤ 2.5 |\n");
    md
}

/// The worst matched wall's length error (m): the table's column beside the mean.
pub fn worst_wall(r: &spacewise_eval::Report) -> f64 {
    r.walls
        .iter()
        .filter(|w| !w.model.is_empty())
        .map(|w| w.length_error)
        .fold(0.0, f64::max)
}

/// The least room IoU of a report (1 without rooms): the table's column beside the mean.
pub fn least_room(r: &spacewise_eval::Report) -> f64 {
    r.rooms.iter().map(|s| s.iou).fold(1.0, f64::min)
}

/// A difficulty as the table names it.
pub fn name(d: Difficulty) -> &'static str {
    match d {
        Difficulty::Easy => "Easy",
        Difficulty::Medium => "Medium",
        Difficulty::Hard => "Hard",
    }
}
