//! Writing outputs. Every command that writes files does it through one transaction of
//! `spacewise_export::outputs`: [`begin`] locks the output folder (saying so on stderr when it
//! waits for another run) and checks what it would replace, the files are staged, and
//! `commit` puts the whole set in place, so that the folder holds the run's set or the one
//! before it, never a mixture, and a failed or interrupted run leaves nothing behind.

use super::print::errln;
use anyhow::{Context, Result};
use clap::Args;
use spacewise_cloud::PointCloud;
use spacewise_export::ifc::IfcOptions;
use spacewise_export::outputs::{Options, OutputDir, Owned};
use spacewise_model::Model;
use std::path::Path;
use std::time::Duration;

/// The flags of every command that writes files.
#[derive(Args, Clone, Default)]
pub struct WriteArgs {
    /// Replace a symbolic link at an output path by the new file (its target is left alone);
    /// without this such a path is an error.
    #[arg(long)]
    pub replace_symlinks: bool,
}

/// Test-only: milliseconds to sleep after creating each output file, so that tests can
/// interrupt a run while it writes.
const SLOW_WRITES: &str = "SPACEWISE_TEST_SLOW_WRITES";

/// The transaction options of the flags (and of `SPACEWISE_TEST_SLOW_WRITES`).
pub fn options(w: &WriteArgs) -> Options {
    Options {
        replace_symlinks: w.replace_symlinks,
        slow_writes: std::env::var(SLOW_WRITES)
            .ok()
            .and_then(|v| v.parse().ok())
            .map(Duration::from_millis),
        on_wait: Some(|p| {
            errln!(
                "spacewise: waiting for another run writing {} to finish",
                p.display()
            )
        }),
    }
}

/// Begins writing into the folder `out`, whose entries `owned` names are this command's.
pub fn begin(out: &Path, owned: Owned, w: &WriteArgs) -> Result<OutputDir> {
    Ok(OutputDir::begin(out, owned, &options(w))?)
}

/// Writes the file `rel` of the folder through `f`.
pub fn write_file(
    tx: &OutputDir,
    rel: impl AsRef<Path>,
    f: impl FnOnce(&mut dyn std::io::Write) -> std::io::Result<()>,
) -> Result<()> {
    Ok(tx.write(rel, f)?)
}

/// Writes the model's files (`model.json`, `plan.svg` over `cloud`, `model.ifc`, `model.glb`)
/// from the sanitized model as `model.json` holds it (rounded to 0.1 mm, so that every file
/// agrees with it to the digit). Returns that model and the sanitizer's repairs, to be reported
/// as warnings.
pub fn model_files(
    tx: &OutputDir,
    model: &Model,
    cloud: Option<&PointCloud>,
    crs: &str,
) -> Result<(Model, Vec<String>)> {
    model_files_and(tx, model, cloud, crs, |_, _| Ok(Vec::new()))
}

/// [`model_files`], and after them the files `more` makes of that model and the repairs (name
/// and bytes). The texts are made on threads of their own, side by side (`more`'s too), and
/// once all are made written side by side too ([`write_all`]: a failure of one is reported, in
/// this order, after the others have been written; the transaction then drops them all).
pub fn model_files_and(
    tx: &OutputDir,
    model: &Model,
    cloud: Option<&PointCloud>,
    crs: &str,
    more: impl FnOnce(&Model, &[String]) -> Result<Vec<(&'static str, Vec<u8>)>> + Send,
) -> Result<(Model, Vec<String>)> {
    let written =
        spacewise_export::sanitize::written(model).context("the model does not read back")?;
    let (m, json, repairs) = (written.model, written.json, written.repairs);
    let (files, extra) = std::thread::scope(|s| {
        let svg = s.spawn(|| spacewise_export::svg::plan(&m, cloud, 40_000).into_bytes());
        let ifc = s.spawn(|| ifc_text(&m, "model.ifc", crs).into_bytes());
        let extra = s.spawn(|| more(&m, &repairs));
        let glb = spacewise_export::glb::write(&m);
        let join = |h: std::thread::ScopedJoinHandle<'_, Vec<u8>>| {
            h.join().unwrap_or_else(|e| std::panic::resume_unwind(e))
        };
        let files = [
            ("plan.svg", join(svg)),
            ("model.ifc", join(ifc)),
            ("model.glb", glb),
        ];
        let extra = extra
            .join()
            .unwrap_or_else(|e| std::panic::resume_unwind(e));
        (files, extra)
    });
    let files: Vec<(&str, Vec<u8>)> = std::iter::once(("model.json", json.into_bytes()))
        .chain(files)
        .chain(extra?)
        .collect();
    write_all(tx, &files)?;
    Ok((m, repairs))
}

/// Writes `files` into `tx` at once, each file on its own thread: each is `fsync`ed before
/// the commit, and the disk's flushes overlap instead of following one another (five in a
/// row were 12-15 ms of a 3 M-point run's wall time). The first error, in the order given.
fn write_all(tx: &OutputDir, files: &[(&str, Vec<u8>)]) -> Result<()> {
    let results: Vec<Result<()>> = std::thread::scope(|s| {
        let handles: Vec<_> = files
            .iter()
            .map(|(name, bytes)| s.spawn(move || write_file(tx, name, |w| w.write_all(bytes))))
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
            .collect()
    });
    results.into_iter().collect()
}

/// Writes single files (`export --ifc`, `eval --report`) beside whatever their folders hold
/// (`spacewise_export::outputs::write_files`).
pub fn write_files(files: &[(&Path, Vec<u8>)], w: &WriteArgs) -> Result<()> {
    Ok(spacewise_export::outputs::write_files(files, &options(w))?)
}

/// Writes `model` (sanitized) as the `model.json` file `rel`; returns the sanitizer's repairs.
pub fn model_json(tx: &OutputDir, rel: impl AsRef<Path>, model: &Model) -> Result<Vec<String>> {
    let clean = spacewise_export::sanitize::sanitize(model);
    write_file(tx, rel, |w| w.write_all(clean.model.to_json().as_bytes()))?;
    Ok(clean.repairs)
}

/// The IFC4 text of `model`, named `file_name` in its header, georeferenced models with the
/// projected CRS `crs`.
pub fn ifc_text(model: &Model, file_name: &str, crs: &str) -> String {
    spacewise_export::ifc::write(model, &IfcOptions::named(file_name, crs))
}
