//! `spacewise demo`: generate the built-in sample building, write its scan into `out/input/`,
//! reconstruct it into `out/` and score it against the generator's reference.

use super::output::write_file;
use super::preset::PresetArg;
use super::print::{out, outln};
use super::reconstruct::ReconstructArgs;
use super::synth::write_building;
use anyhow::Result;
use clap::Args;
use spacewise_synth::{Difficulty, SynthOptions};
use std::path::PathBuf;

/// The arguments of `spacewise demo`.
#[derive(Args)]
pub struct DemoArgs {
    #[arg(long, default_value = "out")]
    out: PathBuf,
    #[arg(long, default_value_t = 1)]
    seed: u64,
}

/// Runs `spacewise demo`.
pub fn run(a: &DemoArgs, verbose: bool) -> Result<()> {
    let (out, seed) = (a.out.as_path(), a.seed);
    let input = out.join("input");
    let b = spacewise_synth::generate(&SynthOptions::for_difficulty(seed, Difficulty::Medium));
    write_building(&b, &input, &["txt".into(), "ply".into()])?;
    outln!(
        "sample building (seed {seed}): {} points, {} rooms, written to {}",
        b.cloud.len(),
        b.reference.spaces.len(),
        input.display()
    );
    let args = ReconstructArgs {
        cloud: None,
        semantic: Some(input.join("semantic.txt")),
        spaces: Some(input.join("spaces.txt")),
        adjacency: Some(input.join("adjacency.csv")),
        out: out.to_path_buf(),
        preset: PresetArg::Default,
        config: None,
        set: vec![],
        classes: None,
        columns: None,
        class_field: None,
        space_field: None,
        d1: None,
        d2: None,
        reliability: None,
        edge_tolerance: None,
        refine_cell: None,
        crs: "EPSG:25832".into(),
        max_points: 25_000_000,
        space_from_scan: false,
    };
    let model = super::reconstruct::run(&args, verbose)?;
    let r = spacewise_eval::evaluate(&b.reference, &model, &Default::default());
    write_file(&out.join("accuracy.json"), |w| {
        w.write_all(serde_json::to_string_pretty(&r)?.as_bytes())
    })?;
    outln!(
        "accuracy against the generator's reference ({}):",
        out.join("accuracy.json").display()
    );
    out!("{}", r.table());
    Ok(())
}
