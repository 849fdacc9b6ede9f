//! Writing outputs: every file the binary writes goes through [`write_file`].

use anyhow::{Context, Result};
use spacewise_model::Model;
use std::path::Path;

/// Writes `path` whole or not at all (through `spacewise_export::atomic`), naming it on error.
pub fn write_file(
    path: &Path,
    f: impl FnOnce(&mut dyn std::io::Write) -> std::io::Result<()>,
) -> Result<()> {
    spacewise_export::atomic::write(path, f)
        .with_context(|| format!("cannot write {}", path.display()))
}

/// Writes `model` as IFC4 to `path`, georeferenced models with the projected CRS `crs`.
pub fn write_ifc(model: &Model, path: &Path, crs: &str) -> Result<()> {
    let opts = spacewise_export::ifc::IfcOptions {
        crs_name: crs.to_string(),
        file_name: path
            .file_name()
            .map(|n| n.to_string_lossy().to_string())
            .unwrap_or_default(),
        ..Default::default()
    };
    let text = spacewise_export::ifc::write(model, &opts);
    write_file(path, |w| w.write_all(text.as_bytes()))
}
