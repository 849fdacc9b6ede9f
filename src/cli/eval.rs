//! `spacewise eval`: score a `model.json` against a reference `model.json` (Table 4.3 figures).

use super::input::read_model;
use super::print::{out, outln};
use anyhow::Result;
use clap::Args;
use std::path::PathBuf;

/// The arguments of `spacewise eval`.
#[derive(Args)]
pub struct EvalArgs {
    #[arg(long)]
    reference: PathBuf,
    #[arg(long)]
    model: PathBuf,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    json: bool,
}

/// Runs `spacewise eval`.
pub fn run(a: &EvalArgs) -> Result<()> {
    let r = spacewise_eval::evaluate(
        &read_model(&a.reference)?,
        &read_model(&a.model)?,
        &Default::default(),
    );
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&r)?);
    } else {
        out!("{}", r.table());
    }
    Ok(())
}
