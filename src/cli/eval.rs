//! `spacewise eval`: score a `model.json` against a reference `model.json` (Table 4.3 figures),
//! and with `--report FILE` write an HTML report of the one against the other.

use super::input::read_model;
use super::output::{self, WriteArgs};
use super::print::{out, outln};
use super::reconstruct::title_of;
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
    /// Also write an HTML report of the model against the reference.
    #[arg(long, value_name = "FILE")]
    report: Option<PathBuf>,
    #[command(flatten)]
    write: WriteArgs,
}

/// Runs `spacewise eval`.
pub fn run(a: &EvalArgs) -> Result<()> {
    let (reference, model) = (read_model(&a.reference)?, read_model(&a.model)?);
    let r = spacewise_eval::evaluate(&reference, &model, &Default::default());
    if let Some(path) = &a.report {
        let title = format!(
            "{} against {}",
            title_of(&[&Some(a.model.clone())]),
            title_of(&[&Some(a.reference.clone())])
        );
        let mut input = spacewise_report::ReportInput::new(&title, &model);
        input.reference = Some(spacewise_report::Reference {
            model: &reference,
            scores: &r,
        });
        let html = spacewise_report::html(&input);
        output::write_files(&[(path, html.into_bytes())], &a.write)?;
    }
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&r)?);
    } else {
        out!("{}", r.table());
    }
    Ok(())
}
