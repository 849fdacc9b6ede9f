//! Reading inputs: clouds (with a spinner and a log line), class maps and `model.json` files.

use anyhow::{Context, Result};
use spacewise_cloud::feed::RunSink;
use spacewise_cloud::{ClassMap, PointCloud, ReadOptions};
use spacewise_model::Model;
use std::path::Path;

/// Reads one cloud with its options, showing a spinner while it reads.
pub fn read_cloud(path: &Path, opts: &ReadOptions, classes: &ClassMap) -> Result<PointCloud> {
    read_cloud_fed(path, opts, classes, None)
}

/// [`read_cloud`], its points handed on to `sink` as they are read
/// (`spacewise_cloud::feed`).
pub fn read_cloud_fed(
    path: &Path,
    opts: &ReadOptions,
    classes: &ClassMap,
    sink: Option<&mut dyn RunSink>,
) -> Result<PointCloud> {
    let bar = indicatif::ProgressBar::new_spinner();
    bar.set_message(format!("reading {}", path.display()));
    bar.enable_steady_tick(std::time::Duration::from_millis(200));
    let mut cloud = PointCloud::default();
    let r = match sink {
        Some(s) => spacewise_cloud::read_path_fed(path, opts, classes, &mut cloud, s),
        None => spacewise_cloud::read_path(path, opts, classes, &mut cloud),
    };
    bar.finish_and_clear();
    r?;
    tracing::info!("read {} points from {}", cloud.len(), path.display());
    Ok(cloud)
}

/// The class map of `--classes` (or the config file's `[input] classes`); the thesis's codes
/// without one.
pub fn class_map(spec: Option<&str>) -> Result<ClassMap> {
    Ok(match spec {
        Some(s) => ClassMap::parse(s).map_err(|e| anyhow::anyhow!("class map: {e}"))?,
        None => ClassMap::thesis(),
    })
}

/// Reads a `model.json`.
pub fn read_model(p: &Path) -> Result<Model> {
    let text =
        std::fs::read_to_string(p).with_context(|| format!("cannot read {}", p.display()))?;
    Model::from_json(&text).with_context(|| format!("{} is not a spacewise model", p.display()))
}

/// Reads an IFC model (`spacewise_ifc`) with a spinner: what it read, its warnings logged.
pub fn read_ifc(p: &Path) -> Result<spacewise_ifc::Read> {
    let bar = indicatif::ProgressBar::new_spinner();
    bar.set_message(format!("reading {}", p.display()));
    bar.enable_steady_tick(std::time::Duration::from_millis(200));
    let t = std::time::Instant::now();
    let r = spacewise_ifc::read_path(p);
    bar.finish_and_clear();
    let r = r.with_context(|| format!("cannot read {} as IFC", p.display()))?;
    tracing::info!(
        "read {} ({}): {} elements with triangles, {} walls, {} spaces, {} warnings in {:.2} s",
        p.display(),
        r.schema,
        r.elements.len(),
        r.model.walls.len(),
        r.model.spaces.len(),
        r.warnings.len(),
        t.elapsed().as_secs_f64()
    );
    for w in &r.warnings {
        tracing::debug!("{}: {w}", p.display());
    }
    Ok(r)
}

/// Whether `p` names an IFC file (by its extension, `.ifc` in any case).
pub fn is_ifc(p: &Path) -> bool {
    p.extension().is_some_and(|x| x.eq_ignore_ascii_case("ifc"))
}

/// Reads a `model.json`, or the model an IFC file says ([`read_ifc`]), by the extension.
pub fn read_model_or_ifc(p: &Path) -> Result<Model> {
    if is_ifc(p) {
        Ok(read_ifc(p)?.model)
    } else {
        read_model(p)
    }
}
