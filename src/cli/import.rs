//! `spacewise import`: a design's IFC (IFC2x3 or IFC4) as a `model.json` (`spacewise_ifc`):
//! what the model can say of it, and a summary of what was read and what was not, counted
//! and named.

use super::input::read_ifc;
use super::output::{self, WriteArgs};
use super::print::outln;
use anyhow::Result;
use clap::Args;
use spacewise_ifc::WarningKind;
use spacewise_model::OpeningKind;
use std::path::PathBuf;
use std::time::Instant;

/// The arguments of `spacewise import`.
#[derive(Args)]
pub struct ImportArgs {
    /// The IFC file (STEP text, IFC2x3 or IFC4).
    ifc: PathBuf,
    /// The model.json to write.
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    #[command(flatten)]
    write: WriteArgs,
}

/// How many warnings of each kind the summary names one by one (all with `-v`).
const NAMED_PER_KIND: usize = 3;

/// Runs `spacewise import`.
pub fn run(a: &ImportArgs, verbose: bool) -> Result<()> {
    let t = Instant::now();
    let r = read_ifc(&a.ifc)?;
    let secs = t.elapsed().as_secs_f64();
    output::write_files(&[(&a.out, r.model.to_json().into_bytes())], &a.write)?;
    let (m, c) = (&r.model, r.counts);
    let units = match r.unit_scale {
        s if (s - 1.0).abs() < 1e-12 => "metres".to_string(),
        s if (s - 0.001).abs() < 1e-12 => "millimetres".to_string(),
        s => format!("{s} m per unit"),
    };
    outln!(
        "read {} ({}, {units}) in {secs:.2} s",
        a.ifc.display(),
        r.schema
    );
    let of = |k| m.openings.iter().filter(|o| o.kind == k).count();
    outln!(
        "  in the model (of those in the file): storeys {} of {}, spaces {} of {}, walls {} of {}, doors {} of {}, windows {} of {}, slabs {} of {}, columns {} of {}",
        m.storeys.len(),
        c.storeys,
        m.spaces.len(),
        c.spaces,
        m.walls.len(),
        c.walls,
        of(OpeningKind::Door),
        c.doors,
        of(OpeningKind::Window),
        c.windows,
        m.slabs.len(),
        c.slabs,
        m.columns.len(),
        c.columns
    );
    let classes: Vec<String> = r
        .class_counts()
        .iter()
        .map(|(k, n)| format!("{k} {n}"))
        .collect();
    outln!(
        "  elements with triangles: {} ({})",
        r.elements.len(),
        classes.join(", ")
    );
    let counts = r.warning_counts();
    if counts.is_empty() {
        outln!("  nothing left unread");
    } else {
        let list: Vec<String> = counts.iter().map(|(k, n)| format!("{k} {n}")).collect();
        outln!("  warnings: {} ({})", r.warnings.len(), list.join(", "));
        for kind in counts.keys() {
            let of_kind: Vec<_> = r.warnings.iter().filter(|w| w.kind == *kind).collect();
            let shown = if verbose {
                of_kind.len()
            } else {
                NAMED_PER_KIND
            };
            for w in of_kind.iter().take(shown) {
                outln!("    {w}");
            }
            if of_kind.len() > shown {
                outln!(
                    "    ... and {} more {kind} (-v lists them)",
                    of_kind.len() - shown
                );
            }
        }
        if counts.contains_key(&WarningKind::NotStraight) {
            outln!(
                "  (a wall that is not a straight box is kept as the smallest rectangle around it)"
            );
        }
    }
    outln!("wrote {}", a.out.display());
    Ok(())
}
