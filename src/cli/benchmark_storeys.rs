//! `spacewise benchmark --storeys N`: whole buildings of 2 to N storeys (issue 11), each
//! reconstructed by `reconstruct_building` and scored storey by storey: storey elevations,
//! slab thicknesses, and each storey's walls (the Table 4.3 figures of the one-storey
//! benchmark).

use super::benchmark::name;
use super::output::{self, write_file};
use anyhow::{Context, Result};
use spacewise_export::outputs::OutputDir;
use spacewise_pipeline::{Config, Input};
use spacewise_synth::{Difficulty, SynthOptions};
use std::path::Path;
use std::time::Instant;

/// Runs the storeys benchmark into `tx` (`benchmark.md`, and `b<seed>/model.json` and
/// `reference.json` per building); returns the tables. Building `k` has `2 + k mod (N - 1)`
/// storeys; difficulties easy, medium, hard by thirds as in the one-storey benchmark. With
/// `raw`, each building is reconstructed from its raw cloud (segmented first, without
/// stations: `reconstruct_raw`), its rooms matched to the reference's storey by storey by
/// overlap, and the rooms found are counted. The buildings are those of `seeds`. `cfg` is the preset with `--config` and `--set`
/// over it; `pilasters` as `synth --pilasters`, `features` as `synth --real-features` and the like.
#[allow(clippy::too_many_arguments)]
pub fn benchmark(
    tx: &OutputDir,
    seeds: std::ops::Range<u64>,
    points: usize,
    cfg: &Config,
    pilasters: f64,
    features: &super::synth::FeatureArgs,
    storeys: usize,
    raw: bool,
) -> Result<String> {
    let count = (seeds.end - seeds.start) as usize;
    let bar = indicatif::ProgressBar::new(count as u64);
    let mut rows = Vec::new();
    for k in 0..count {
        let d = match k * 3 / count.max(1) {
            0 => Difficulty::Easy,
            1 => Difficulty::Medium,
            _ => Difficulty::Hard,
        };
        let seed = seeds.start + k as u64;
        let n = 2 + k % (storeys.max(2) - 1);
        let mut o = SynthOptions::for_difficulty(seed, d);
        o.points = points;
        o.pilasters = pilasters;
        features.apply(&mut o);
        let (b, _) = spacewise_synth::storeys::generate_storeys(&o, n);
        let what = || format!("building {seed} ({}, {n} storeys)", name(d));
        let t = Instant::now();
        let model = if raw {
            let mut c = b.raw_cloud();
            let out = spacewise_pipeline::reconstruct_raw(
                &mut c,
                &spacewise_segment::Seeds::None,
                cfg,
                &mut |_| {},
            )
            .with_context(|| format!("{}, raw", what()))?;
            spacewise_eval::relabel_storeys_by_overlap(&b.reference, &out.reconstruction.model)
        } else {
            spacewise_pipeline::reconstruct_building(
                &Input {
                    semantic: b.cloud.view(),
                    spaces: None,
                    adjacency: Some(&b.adjacency),
                },
                cfg,
            )
            .with_context(what)?
            .model
        };
        let secs = t.elapsed().as_secs_f64();
        let r = spacewise_eval::evaluate_storeys(&b.reference, &model, &Default::default());
        let dir = Path::new(&format!("b{seed}")).to_path_buf();
        output::model_json(tx, dir.join("model.json"), &model)?;
        output::model_json(tx, dir.join("reference.json"), &b.reference)?;
        let rooms = (
            r.storeys
                .iter()
                .map(|s| s.report.rooms_found(0.5))
                .sum::<usize>(),
            b.reference.spaces.len(),
        );
        rows.push((seed, d, n, b.cloud.len(), secs, r, rooms));
        bar.inc(1);
    }
    bar.finish_and_clear();
    let mut md = String::new();
    // The raw runs' rooms found (IoU ≥ 0.5), a column before the room IoU.
    let found = |f: String| {
        if raw {
            format!("{f} | ")
        } else {
            String::new()
        }
    };
    md.push_str(&format!("| building | difficulty | storeys found | points | max δ elevation (m) | max δ storey height (m) | slabs measured | max δ slab (m) | slab IoU | δ length (m) | δ thickness (m) | δ height (m) | walls matched | {}room IoU | time (s) |\n", found("rooms found".into())));
    md.push_str(&format!(
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|{}---:|---:|\n",
        if raw { "---:|" } else { "" }
    ));
    let max = |v: Vec<f64>| v.into_iter().fold(0.0, f64::max);
    let mut all_storeys = Vec::new();
    let mut slab_errors = Vec::new();
    let mut elev_errors = Vec::new();
    for (seed, d, n, pts, secs, r, rooms) in &rows {
        let st: Vec<&spacewise_eval::StoreyScore> = r.storeys.iter().collect();
        let walls: usize = st.iter().map(|s| s.report.walls_matched).sum();
        let wref: usize = st.iter().map(|s| s.report.walls_reference).sum();
        // Means over the storeys' matched walls, weighted by their counts.
        let wmean = |f: fn(&spacewise_eval::Report) -> f64| {
            let w: f64 = st.iter().map(|s| s.report.walls_matched as f64).sum();
            st.iter()
                .map(|s| f(&s.report) * s.report.walls_matched as f64)
                .sum::<f64>()
                / w.max(1.0)
        };
        let iou = st.iter().map(|s| s.report.room_iou_mean).sum::<f64>() / st.len().max(1) as f64;
        let slabs: Vec<f64> = r.slabs.iter().filter_map(|s| s.thickness_error).collect();
        slab_errors.extend(slabs.iter().copied());
        elev_errors.extend(st.iter().filter_map(|s| s.elevation_error));
        md.push_str(&format!(
            "| b{seed} | {} | {}/{n} | {pts} | {:.3} | {:.3} | {}/{} | {} | {} | {:.3} | {:.3} | {:.3} | {walls}/{wref} | {}{iou:.3} | {secs:.3} |\n",
            name(*d),
            r.storeys_matched,
            max(st.iter().filter_map(|s| s.elevation_error).collect()),
            max(st.iter().filter_map(|s| s.height_error).collect()),
            r.slabs_measured,
            r.slabs_measurable,
            if slabs.is_empty() { "–".to_string() } else { format!("{:.3}", max(slabs.clone())) },
            r.slab_iou.map_or("–".to_string(), |v| format!("{v:.3}")),
            wmean(|r| r.length_error),
            wmean(|r| r.thickness_error),
            wmean(|r| r.height_error),
            found(format!("{}/{}", rooms.0, rooms.1)),
        ));
        for s in &r.storeys {
            all_storeys.push((*seed, s.clone()));
        }
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    let col = |f: fn(&spacewise_eval::Report) -> f64| {
        mean(
            &all_storeys
                .iter()
                .map(|(_, s)| f(&s.report))
                .collect::<Vec<_>>(),
        )
    };
    md.push_str(&format!(
        "| **all** | | {}/{} | | **{:.3}** (mean {:.4}) | | {}/{} | **{}** (mean {}) | **{:.3}** | **{:.3}** | **{:.3}** | **{:.3}** | | {}**{:.3}** | |\n",
        rows.iter().map(|r| r.5.storeys_matched).sum::<usize>(),
        rows.iter().map(|r| r.2).sum::<usize>(),
        max(elev_errors.clone()),
        mean(&elev_errors),
        rows.iter().map(|r| r.5.slabs_measured).sum::<usize>(),
        rows.iter().map(|r| r.5.slabs_measurable).sum::<usize>(),
        if slab_errors.is_empty() { "–".into() } else { format!("{:.3}", max(slab_errors.clone())) },
        if slab_errors.is_empty() { "–".into() } else { format!("{:.4}", mean(&slab_errors)) },
        mean(&rows.iter().filter_map(|r| r.5.slab_iou).collect::<Vec<_>>()),
        col(|r| r.length_error),
        col(|r| r.thickness_error),
        col(|r| r.height_error),
        found({
            let (f, t) = rows
                .iter()
                .fold((0, 0), |a, r| (a.0 + r.6 .0, a.1 + r.6 .1));
            format!("**{f}/{t}**")
        }),
        col(|r| r.room_iou_mean),
    ));
    md.push('\n');
    md.push_str("| building | storey | δ elevation (m) | δ height (m) | δ length (m) | δ length worst wall (m) | δ thickness (m) | δ height of walls (m) | walls matched | completeness 10 cm | room IoU | room IoU min | openings P / R |\n");
    md.push_str("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    let opt = |v: Option<f64>| v.map_or("–".to_string(), |v| format!("{v:.3}"));
    for (seed, s) in &all_storeys {
        let r = &s.report;
        md.push_str(&format!(
            "| b{seed} | {} | {} | {} | {:.3} | {:.3} | {:.3} | {:.3} | {}/{} | {:.3} | {:.3} | {:.3} | {} / {} |\n",
            s.name,
            opt(s.elevation_error),
            opt(s.height_error),
            r.length_error,
            super::benchmark::worst_wall(r),
            r.thickness_error,
            r.height_error,
            r.walls_matched,
            r.walls_reference,
            r.completeness_10cm,
            r.room_iou_mean,
            super::benchmark::least_room(r),
            opt(r.opening_precision),
            opt(r.opening_recall),
        ));
    }
    write_file(tx, "benchmark.md", |w| w.write_all(md.as_bytes()))?;
    Ok(md)
}
