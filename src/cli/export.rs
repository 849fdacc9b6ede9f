//! `spacewise export`: write a `model.json` again as IFC and/or glTF, without the cloud.

use super::input::read_model;
use super::output::{write_file, write_ifc};
use super::print::outln;
use anyhow::{bail, Result};
use clap::Args;
use std::path::PathBuf;

/// The arguments of `spacewise export`.
#[derive(Args)]
pub struct ExportArgs {
    #[arg(long)]
    model: PathBuf,
    #[arg(long)]
    ifc: Option<PathBuf>,
    #[arg(long)]
    glb: Option<PathBuf>,
    /// Name of the projected CRS for georeferenced models.
    #[arg(long, default_value = "EPSG:25832")]
    crs: String,
}

/// Runs `spacewise export`.
pub fn run(a: &ExportArgs) -> Result<()> {
    let m = read_model(&a.model)?;
    if a.ifc.is_none() && a.glb.is_none() {
        bail!("nothing to export: give --ifc FILE and/or --glb FILE");
    }
    if let Some(ifc) = &a.ifc {
        write_ifc(&m, ifc, &a.crs)?;
        outln!("wrote {}", ifc.display());
    }
    if let Some(glb) = &a.glb {
        let bytes = spacewise_export::glb::write(&m);
        write_file(glb, |w| w.write_all(&bytes))?;
        outln!("wrote {}", glb.display());
    }
    Ok(())
}
