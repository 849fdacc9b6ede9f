//! `spacewise eval`: score a `model.json` against a reference `model.json` (Table 4.3 figures),
//! and with `--report FILE` write an HTML report of the one against the other. Either may be
//! an IFC file (`.ifc`): its model as `spacewise import` reads it (`spacewise_ifc`).

use super::input::{read_cloud, read_model_or_ifc};
use super::output::{self, WriteArgs};
use super::print::{out, outln};
use super::reconstruct::title_of;
use anyhow::{bail, Result};
use clap::Args;
use spacewise_cloud::{ReadOptions, Role};
use std::path::{Path, PathBuf};

/// The arguments of `spacewise eval`.
#[derive(Args)]
pub struct EvalArgs {
    /// The reference: a model.json, or a design's IFC (read as `spacewise import` reads it).
    #[arg(long)]
    reference: PathBuf,
    /// The model to score: a model.json (or an IFC).
    #[arg(long)]
    model: PathBuf,
    /// The model comes from a raw scan: its rooms' labels are arbitrary, so rooms are matched
    /// to the reference's by overlap (IoU) before scoring.
    #[arg(long)]
    raw: bool,
    /// The true class of every point (e.g. synth --raw's truth.ply), to score the per-point
    /// classes of --labelled against.
    #[arg(long, value_name = "CLOUD", requires = "labelled")]
    truth: Option<PathBuf>,
    /// A segmented cloud (spacewise segment --out), point for point the cloud of --truth.
    #[arg(long, value_name = "CLOUD", requires = "truth")]
    labelled: Option<PathBuf>,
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
    let (reference, mut model) = (
        read_model_or_ifc(&a.reference)?,
        read_model_or_ifc(&a.model)?,
    );
    if a.raw {
        model = spacewise_eval::relabel_storeys_by_overlap(&reference, &model);
    }
    let r = spacewise_eval::evaluate(&reference, &model, &Default::default());
    let classes = match (&a.truth, &a.labelled) {
        (Some(t), Some(l)) => Some(class_scores(t, l)?),
        _ => None,
    };
    if let Some(path) = &a.report {
        let title = format!(
            "{} against {}",
            title_of(&[Some(&a.model)]),
            title_of(&[Some(&a.reference)])
        );
        let mut input = spacewise_report::ReportInput::new(&title, &model);
        input.reference = Some(spacewise_report::Reference {
            model: &reference,
            scores: &r,
        });
        let html = spacewise_report::html(&input);
        output::write_files(&[(path, html.into_bytes())], &a.write)?;
    }
    // Buildings of several storeys are scored storey by storey (walls of two storeys may lie
    // one over the other in plan).
    if reference.storeys.len() > 1 || model.storeys.len() > 1 {
        let b = spacewise_eval::evaluate_storeys(&reference, &model, &Default::default());
        if a.json {
            outln!("{}", serde_json::to_string_pretty(&b)?);
        } else {
            out!("{}", b.table());
        }
        return Ok(());
    }
    if a.json {
        let mut v = serde_json::to_value(&r)?;
        if let (Some(c), Some(o)) = (&classes, v.as_object_mut()) {
            o.insert("classes".into(), serde_json::to_value(c)?);
        }
        outln!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        out!("{}", r.table());
        if a.raw {
            outln!(
                "rooms found (IoU >= 0.5): {} of {}",
                r.rooms_found(0.5),
                r.rooms_reference
            );
        }
        if let Some(c) = &classes {
            outln!(
                "per-point classes ({} points; accuracy on wall, floor and ceiling {:.3})",
                c.points,
                c.accuracy
            );
            for k in &c.classes {
                outln!(
                    "  {:<8} precision {:.3}  recall {:.3}  ({} true, {} found, {} right)",
                    k.class,
                    k.precision,
                    k.recall,
                    k.truth,
                    k.found,
                    k.correct
                );
            }
        }
    }
    Ok(())
}

/// The per-point class scores of the segmented cloud `labelled` against `truth` (read in
/// full, in file order).
fn class_scores(truth: &Path, labelled: &Path) -> Result<spacewise_eval::ClassReport> {
    let classes = spacewise_cloud::ClassMap::thesis();
    let opts = ReadOptions::new(Role::Points);
    let (t, l) = (
        read_cloud(truth, &opts, &classes)?,
        read_cloud(labelled, &opts, &classes)?,
    );
    if t.len() != l.len() {
        bail!(
            "{} has {} points, {} has {}: the truth and the segmented cloud must be the same points in the same order",
            truth.display(),
            t.len(),
            labelled.display(),
            l.len()
        );
    }
    Ok(spacewise_eval::class_scores(&t.class, &l.class))
}
