//! `spacewise demo`: generate the built-in sample building, write its scan into `out/input/`,
//! reconstruct it into `out/` and score it against the generator's reference.

use super::output::{self, write_file, WriteArgs};
use super::preset::PresetArg;
use super::print::{out, outln};
use super::reconstruct::{self, ReconstructArgs};
use super::synth::write_building;
use anyhow::Result;
use clap::Args;
use spacewise_synth::{Difficulty, SynthOptions};
use std::path::{Path, PathBuf};

/// The arguments of `spacewise demo`.
#[derive(Args)]
pub struct DemoArgs {
    #[arg(long, default_value = "out")]
    out: PathBuf,
    #[arg(long, default_value_t = 1)]
    seed: u64,
    #[command(flatten)]
    write: WriteArgs,
}

/// What the demo writes into `--out`: the reconstruction's files, the scores and the scan.
fn owned(name: &str) -> bool {
    reconstruct::FILES.contains(&name) || name == "accuracy.json" || name == "input"
}

/// Runs `spacewise demo`: the scan, the reconstruction from the scan's files and the scores are
/// one set of outputs, put in place together.
pub fn run(a: &DemoArgs, verbose: bool) -> Result<()> {
    let (out, seed) = (a.out.as_path(), a.seed);
    let tx = output::begin(out, Box::new(owned), &a.write)?;
    let b = spacewise_synth::generate(&SynthOptions::for_difficulty(seed, Difficulty::Medium));
    let input = Path::new("input");
    let mut repairs = write_building(&tx, input, &b, &["txt".into(), "ply".into()])?;
    // Reconstructed from the files just written (still staged), as a user would.
    let args = ReconstructArgs {
        cloud: Vec::new(),
        segment: false,
        raw: Default::default(),
        semantic: Some(tx.staged(input.join("semantic.txt"))),
        spaces: Some(tx.staged(input.join("spaces.txt"))),
        adjacency: Some(tx.staged(input.join("adjacency.csv"))),
        out: out.to_path_buf(),
        preset: PresetArg::Default,
        params: Default::default(),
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
        reference: Some(tx.staged(input.join("reference.json"))),
        regularise: false,
        write: a.write.clone(),
    };
    let mut r = reconstruct::reconstruct(&args)?;
    repairs.extend(r.write(&tx, &args)?);
    let acc = spacewise_eval::evaluate(&b.reference, &r.model, &Default::default());
    let json = serde_json::to_string_pretty(&acc)?;
    write_file(&tx, "accuracy.json", |w| w.write_all(json.as_bytes()))?;
    tx.commit()?;
    outln!(
        "sample building (seed {seed}): {} points, {} rooms, written to {}",
        b.cloud.len(),
        b.reference.spaces.len(),
        out.join(input).display()
    );
    r.report(out, &repairs, verbose)?;
    outln!(
        "accuracy against the generator's reference ({}):",
        out.join("accuracy.json").display()
    );
    out!("{}", acc.table());
    Ok(())
}
