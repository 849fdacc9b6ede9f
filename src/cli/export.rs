//! `spacewise export`: write a `model.json` again as IFC, glTF and/or the SVG floor plan,
//! without the cloud. The files go into their folders beside whatever else those hold (see
//! `output::write_files`).

use super::input::read_model;
use super::output::{self, ifc_text, WriteArgs};
use super::print::outln;
use anyhow::{bail, Result};
use clap::Args;
use std::path::{Path, PathBuf};

/// The arguments of `spacewise export`.
#[derive(Args)]
pub struct ExportArgs {
    #[arg(long)]
    model: PathBuf,
    #[arg(long)]
    ifc: Option<PathBuf>,
    #[arg(long)]
    glb: Option<PathBuf>,
    /// The floor plan (SVG), without points.
    #[arg(long)]
    svg: Option<PathBuf>,
    /// Name of the projected CRS for georeferenced models.
    #[arg(long, default_value = "EPSG:25832")]
    crs: String,
    #[command(flatten)]
    write: WriteArgs,
}

/// Runs `spacewise export`.
pub fn run(a: &ExportArgs) -> Result<()> {
    let m = read_model(&a.model)?;
    if a.ifc.is_none() && a.glb.is_none() && a.svg.is_none() {
        bail!("nothing to export: give --ifc FILE, --glb FILE and/or --svg FILE");
    }
    let clean = spacewise_export::sanitize::sanitize(&m);
    let name = |p: &Path| {
        p.file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default()
    };
    let mut files: Vec<(&Path, Vec<u8>)> = Vec::new();
    if let Some(p) = &a.svg {
        files.push((
            p,
            spacewise_export::svg::plan(&clean.model, None, 0).into_bytes(),
        ));
    }
    if let Some(p) = &a.ifc {
        files.push((p, ifc_text(&clean.model, &name(p), &a.crs).into_bytes()));
    }
    if let Some(p) = &a.glb {
        files.push((p, spacewise_export::glb::write(&clean.model)));
    }
    output::write_files(&files, &a.write)?;
    for (p, _) in &files {
        outln!("wrote {}", p.display());
    }
    for r in spacewise_export::sanitize::summarize(&clean.repairs) {
        outln!("  warning: {r}");
    }
    Ok(())
}
