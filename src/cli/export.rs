//! `spacewise export`: write a `model.json` again as IFC and/or glTF, without the cloud. The
//! files go into their folders beside whatever else those hold, as one transaction per folder
//! (see `spacewise_export::outputs`).

use super::input::read_model;
use super::output::{self, ifc_text, write_file, WriteArgs};
use super::print::outln;
use anyhow::{bail, Result};
use clap::Args;
use spacewise_export::outputs::OutputDir;
use std::collections::BTreeMap;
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
    /// Name of the projected CRS for georeferenced models.
    #[arg(long, default_value = "EPSG:25832")]
    crs: String,
    #[command(flatten)]
    write: WriteArgs,
}

/// One file to write: its folder, its name, and its bytes.
struct Target<'a> {
    path: &'a Path,
    dir: PathBuf,
    name: String,
    bytes: Vec<u8>,
}

/// Runs `spacewise export`.
pub fn run(a: &ExportArgs) -> Result<()> {
    let m = read_model(&a.model)?;
    if a.ifc.is_none() && a.glb.is_none() {
        bail!("nothing to export: give --ifc FILE and/or --glb FILE");
    }
    let clean = spacewise_export::sanitize::sanitize(&m);
    let mut targets = Vec::new();
    for (path, kind) in [(&a.ifc, "ifc"), (&a.glb, "glb")] {
        let Some(path) = path else { continue };
        let Some(name) = path.file_name().map(|n| n.to_string_lossy().into_owned()) else {
            bail!("{}: is not a file name", path.display());
        };
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let bytes = match kind {
            "ifc" => ifc_text(&clean.model, &name, &a.crs).into_bytes(),
            _ => spacewise_export::glb::write(&clean.model),
        };
        targets.push(Target {
            path,
            dir,
            name,
            bytes,
        });
    }
    if let [x, y] = &targets[..] {
        if std::path::absolute(x.path)? == std::path::absolute(y.path)? {
            bail!("{}: given as both --ifc and --glb", x.path.display());
        }
    }
    // One transaction per folder, begun in the folders' order (two exports never wait on each
    // other crosswise), committed together at the end.
    let mut by_dir: BTreeMap<PathBuf, Vec<&Target>> = BTreeMap::new();
    for t in &targets {
        by_dir
            .entry(std::path::absolute(&t.dir)?)
            .or_default()
            .push(t);
    }
    let mut txs: Vec<(OutputDir, Vec<&Target>)> = Vec::new();
    for (dir, ts) in by_dir {
        let names: Vec<String> = ts.iter().map(|t| t.name.clone()).collect();
        let tx = OutputDir::files(&dir, &names, &output::options(&a.write))?;
        for t in &ts {
            write_file(&tx, &t.name, |w| w.write_all(&t.bytes))?;
        }
        txs.push((tx, ts));
    }
    for (tx, _) in txs {
        tx.commit()?;
    }
    for t in &targets {
        outln!("wrote {}", t.path.display());
    }
    for r in &clean.repairs {
        outln!("  warning: {r}");
    }
    Ok(())
}
