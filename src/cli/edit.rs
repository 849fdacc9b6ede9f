//! `spacewise edit`: walls as global parameters. Reads a `model.json`, applies the operations
//! (`--move W3:0.30`, `--thickness`, `--height`, `--remove`, `--split`, `--align`, an edit
//! file's lines, then `--regularise`) through `spacewise_edit`, and writes the model's four
//! files again as one transaction: an operation that fails writes nothing.

use super::input::read_model;
use super::output::{self, WriteArgs};
use super::preset::PresetArg;
use super::print::outln;
use super::reconstruct::{config_from, ParamArgs};
use anyhow::{Context, Result};
use clap::{ArgMatches, Args};
use spacewise_edit::Op;
use std::path::PathBuf;

/// The files `edit` writes into `--out`.
const FILES: [&str; 4] = ["model.json", "plan.svg", "model.ifc", "model.glb"];

/// The operations' flags, by clap id and operation name.
const OPS: [(&str, &str); 6] = [
    ("moves", "move"),
    ("thickness", "thickness"),
    ("height", "height"),
    ("remove", "remove"),
    ("split", "split"),
    ("align", "align"),
];

/// The arguments of `spacewise edit`.
#[derive(Args)]
pub struct EditArgs {
    /// The model to edit.
    #[arg(long)]
    model: PathBuf,
    /// Output folder for model.json, plan.svg, model.ifc and model.glb.
    #[arg(long)]
    out: PathBuf,
    /// Shift a wall's axis along its left normal (left of axis[0] → axis[1]), m.
    #[arg(long = "move", id = "moves", value_name = "WALL:DISTANCE")]
    moves: Vec<String>,
    /// Set a wall's thickness (m); its axis stays.
    #[arg(long, value_name = "WALL:THICKNESS")]
    thickness: Vec<String>,
    /// Set a wall's height (m).
    #[arg(long, value_name = "WALL:HEIGHT")]
    height: Vec<String>,
    /// Remove an interior wall with one room on each side: they become one room.
    #[arg(long, value_name = "WALL")]
    remove: Vec<String>,
    /// Split a wall in two at this distance from axis[0] (m); the second piece gets a new id.
    #[arg(long, value_name = "WALL:DISTANCE")]
    split: Vec<String>,
    /// Put a wall onto another's axis line (they must be parallel within 10°).
    #[arg(long, value_name = "WALL:ONTO")]
    align: Vec<String>,
    /// An edit file: one operation a line (`move W3:0.30`), `#` comments; applied before the
    /// flags' operations.
    #[arg(long, value_name = "FILE")]
    ops: Option<PathBuf>,
    /// Regularise after the operations (wall types, square corners, one wall across rooms;
    /// tolerances in `[regularise]`).
    #[arg(long)]
    regularise: bool,
    /// Parameter set whose `[regularise]` tolerances apply.
    #[arg(long, value_enum, default_value_t = PresetArg::Default)]
    preset: PresetArg,
    #[command(flatten)]
    params: ParamArgs,
    /// Name of the projected CRS written into the IFC of georeferenced models.
    #[arg(long, default_value = "EPSG:25832")]
    crs: String,
    #[command(flatten)]
    write: WriteArgs,
}

/// The flags' operations in the order they were given on the command line.
fn flag_ops(m: &ArgMatches) -> Result<Vec<Op>> {
    let mut at: Vec<(usize, Op)> = Vec::new();
    for (id, name) in OPS {
        let (Some(vals), Some(idx)) = (m.get_many::<String>(id), m.indices_of(id)) else {
            continue;
        };
        for (v, i) in vals.zip(idx) {
            let op = Op::parse(name, v).map_err(|e| anyhow::anyhow!("--{name} {v}: {e}"))?;
            at.push((i, op));
        }
    }
    at.sort_by_key(|(i, _)| *i);
    Ok(at.into_iter().map(|(_, op)| op).collect())
}

/// Runs `spacewise edit`.
pub fn run(a: &EditArgs, matches: &ArgMatches) -> Result<()> {
    let tx = output::begin(&a.out, Box::new(|n| FILES.contains(&n)), &a.write)?;
    let (cfg, _) = config_from(a.preset.into(), &a.params, &[])?;
    let model = read_model(&a.model)?;
    let mut ops = Vec::new();
    if let Some(p) = &a.ops {
        let text =
            std::fs::read_to_string(p).with_context(|| format!("cannot read {}", p.display()))?;
        ops = spacewise_edit::parse_ops(&text).with_context(|| p.display().to_string())?;
    }
    ops.extend(flag_ops(matches)?);
    let tol = cfg.regularise.bind_tolerance;
    let edited = spacewise_edit::apply(&model, &ops, tol)?;
    let mut lines: Vec<String> = ops.iter().map(|o| format!("applied {o}")).collect();
    lines.extend(edited.notes.iter().cloned());
    let mut m = edited.model;
    if a.regularise {
        let r = spacewise_edit::regularise(&m, &cfg.regularise)?;
        lines.extend(r.changes.iter().map(|c| format!("regularised: {c}")));
        lines.push(format!(
            "regularised: {} wall types ({}), ends moved ≤ {:.3} m",
            r.types.len(),
            r.types
                .iter()
                .map(|t| format!("{t:.3}"))
                .collect::<Vec<_>>()
                .join(", "),
            r.max_moved
        ));
        m = r.model;
    }
    let (_, repairs) = output::model_files(&tx, &m, None, &a.crs)?;
    tx.commit()?;
    for l in &lines {
        outln!("  {l}");
    }
    for v in &edited.given {
        outln!("  note: the model as given: {}", v.message);
    }
    for r in &repairs {
        outln!("  warning: {r}");
    }
    // `out/` as given prints once: `out/{model.json,...}`, not `out//{...}`.
    let dir = a.out.display().to_string();
    outln!(
        "  wrote {}/{{{}}}",
        dir.trim_end_matches(['/', '\\']),
        FILES.join(",")
    );
    Ok(())
}
