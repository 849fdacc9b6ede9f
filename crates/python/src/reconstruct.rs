//! `spacewise.reconstruct`: arrays (or a read `Cloud`) through
//! `spacewise_pipeline::reconstruct_building_with`, as `spacewise reconstruct` runs it (an
//! unlabelled cloud through `reconstruct_raw`, segmented first), with the GIL released.

use crate::arrays;
use crate::cloud::Cloud;
use crate::errors::{self, ConfigError, ReconstructError};
use crate::model::Model;
use crate::points;
use numpy::ndarray::Ix2;
use numpy::PyUntypedArrayMethods;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyString};
use spacewise_cloud::Points;
use spacewise_pipeline::{Config, Input, PipelineError, Preset};
use std::path::PathBuf;

/// One value of a configuration mapping as the text of `section.key=value`.
fn value_text(v: &Bound<'_, PyAny>, key: &str) -> PyResult<String> {
    if v.is_instance_of::<PyBool>() {
        Ok(if v.extract::<bool>()? {
            "true"
        } else {
            "false"
        }
        .into())
    } else if v.is_instance_of::<PyInt>() || v.is_instance_of::<PyFloat>() {
        Ok(v.repr()?.to_string())
    } else if let Ok(s) = v.cast::<PyString>() {
        Ok(format!("\"{s}\""))
    } else {
        Err(ConfigError::new_err(format!(
            "{key}: a value must be a bool, a number or a string, not {}",
            v.get_type().name()?
        )))
    }
}

/// The configuration of `preset` with `config` over it: a mapping of sections to mappings of
/// keys (`{"placement": {"d1": 0.3}}`, as the TOML file of `--config`) or of `"section.key"` to
/// values (as `--set`), validated.
pub fn build_config(preset: &str, config: Option<&Bound<'_, PyAny>>) -> PyResult<Config> {
    let p: Preset = preset
        .parse()
        .map_err(|e: String| ConfigError::new_err(e))?;
    let mut cfg = Config::preset(p);
    if let Some(c) = config.filter(|c| !c.is_none()) {
        let d = c.cast::<PyDict>().map_err(|_| {
            ConfigError::new_err("config must be a dict: {\"section\": {\"key\": value}} or {\"section.key\": value}")
        })?;
        let set = |cfg: &mut Config, key: String, v: &Bound<'_, PyAny>| {
            let text = value_text(v, &key)?;
            cfg.set(&format!("{key}={text}"))
                .map_err(ConfigError::new_err)
        };
        for (k, v) in d.iter() {
            let k: String = k
                .extract()
                .map_err(|_| ConfigError::new_err("config keys must be strings"))?;
            match v.cast::<PyDict>() {
                Ok(section) => {
                    for (key, v) in section.iter() {
                        set(&mut cfg, format!("{k}.{key}"), &v)?;
                    }
                }
                Err(_) => set(&mut cfg, k, &v)?,
            }
        }
    }
    cfg.validate().map_err(ConfigError::new_err)?;
    Ok(cfg)
}

/// The exception of a pipeline error, the input file named first when there is one.
fn pipeline_error(e: PipelineError, file: Option<&PathBuf>) -> PyErr {
    let message = match file {
        Some(f) => format!("{}: {e}", f.display()),
        None => e.to_string(),
    };
    match e {
        PipelineError::Config(_) => ConfigError::new_err(message),
        _ => ReconstructError::new_err(message),
    }
}

/// Stations as an (n, 3) float64 array.
fn stations(obj: &Bound<'_, PyAny>) -> PyResult<Vec<[f64; 3]>> {
    let shape_error = || errors::input("stations must be an array of shape (n, 3)");
    let a = arrays::float64::<Ix2>(obj).ok_or_else(shape_error)?;
    if a.shape()[1] != 3 {
        return Err(shape_error());
    }
    Ok(a.as_array()
        .rows()
        .into_iter()
        .map(|r| [r[0], r[1], r[2]])
        .collect())
}

/// Reconstructs the parametric model of a storey or a building from its points.
///
/// `xyz`: coordinates, shape (n, 3), or a `Cloud` from `read` (then `classes`, `spaces` and
/// `labels` stay None; nothing is copied). A float64 `xyz` whose columns are each contiguous
/// (Fortran order, as `Cloud.xyz` is) is read in place, not copied; a C-ordered one is copied
/// once into columns; other dtypes and lists are converted by numpy first. `classes`: n class
/// codes, the thesis's by default (0 ceiling, 1 floor, 2 furniture, 3 wall; see
/// `CLASS_CODES`), or as `class_map` says (the binary's --classes: "wall=6,floor=2,..." or a
/// dict); read through a table into one byte a point (a `Cloud.classes` is read as that
/// cloud's own class column). `spaces`: n integers, negative for no space; they are the space
/// labels themselves, or indices into `labels` (ints or strs) when it is given (int32
/// indices with their labels, as `Cloud.spaces` and `Cloud.labels` are, are read in place;
/// others are interned into a column). `adjacency`: a list of label pairs, or a square matrix
/// over `labels` (over the distinct space values, ascending, without it); derived from the rooms when None. `preset`: "default" or "thesis"; `config`: keys over
/// it, `{"placement": {"d1": 0.3}}` or `{"placement.d1": 0.3}`. `space_cloud`: a separate
/// space-wise Cloud (the thesis's pair of files). A cloud without classes is segmented first
/// (a copy of it), as `spacewise reconstruct` does: its rooms seeded by `stations` (an (n, 3)
/// array), else, for a Cloud, by the scan poses of its E57 file or one station per file of
/// several.
///
/// The arrays are held for the call and read with the GIL released (another thread must not
/// write them meanwhile). Raises ReconstructError (no wall points, no labelled spaces, ...),
/// ConfigError or InputError.
#[pyfunction]
#[pyo3(signature = (xyz, classes = None, spaces = None, adjacency = None, preset = "default", config = None, *, labels = None, class_map = None, space_cloud = None, stations = None))]
#[allow(clippy::too_many_arguments)]
pub fn reconstruct<'py>(
    py: Python<'py>,
    xyz: &Bound<'py, PyAny>,
    classes: Option<&Bound<'py, PyAny>>,
    spaces: Option<&Bound<'py, PyAny>>,
    adjacency: Option<&Bound<'py, PyAny>>,
    preset: &str,
    config: Option<&Bound<'py, PyAny>>,
    labels: Option<&Bound<'py, PyAny>>,
    class_map: Option<&Bound<'py, PyAny>>,
    space_cloud: Option<PyRef<'py, Cloud>>,
    stations: Option<&Bound<'py, PyAny>>,
) -> PyResult<Model> {
    let cfg = build_config(preset, config)?;
    let given_labels = arrays::labels(labels)?;
    // A `Cloud` is borrowed for the call; arrays are held for it (both read in place).
    let given: Option<PyRef<'py, Cloud>> = match xyz.cast::<Cloud>() {
        Ok(c) => {
            if classes.is_some() || spaces.is_some() || labels.is_some() {
                return Err(errors::input(
                    "reconstruct(cloud): the Cloud carries its classes and spaces; give arrays or a Cloud, not both",
                ));
            }
            Some(c.try_borrow()?)
        }
        Err(_) => None,
    };
    let held = match given {
        Some(_) => None,
        None => {
            let map = arrays::class_map(class_map, arrays::array_codes)?;
            let classes = classes.filter(|c| !c.is_none());
            let spaces = spaces.filter(|s| !s.is_none());
            let labels = given_labels.as_deref();
            Some(points::arrays(xyz, classes, spaces, labels, &map)?)
        }
    };
    let cloud: Points<'_> = match (&given, &held) {
        (Some(c), _) => c.points(),
        (None, Some(a)) => a.view(),
        (None, None) => unreachable!("a Cloud or arrays"),
    };
    let file = given.as_ref().and_then(|c| c.path.clone());
    let adj = adjacency
        .filter(|a| !a.is_none())
        .map(|a| arrays::adjacency(a, given_labels.as_deref(), cloud.labels))
        .transpose()?;
    let seeds = stations.map(self::stations).transpose()?;
    let space_points = space_cloud.as_ref().map(|c| c.points());
    let unlabelled = match space_points {
        Some(_) => None,
        None => spacewise_segment::unlabelled(cloud),
    };
    if unlabelled.is_none() && seeds.is_some() {
        return Err(errors::input(
            "stations: the cloud is labelled, so there is nothing to seed",
        ));
    }
    // A Cloud's own seeds, as the binary's: its E57 file's scan poses, else its files.
    let (files, scans) = match &given {
        Some(c) => (&c.files[..], c.scans.as_deref()),
        None => (&[][..], None),
    };
    let poses = match (&unlabelled, &seeds) {
        (Some(_), None) => spacewise_cloud::sources::e57_stations(files).map_err(errors::read)?,
        _ => None,
    };
    let out = py.detach(|| match unlabelled {
        None => spacewise_pipeline::reconstruct_building_with(
            &Input {
                semantic: cloud,
                spaces: space_points,
                adjacency: adj.as_ref(),
            },
            &cfg,
            &mut |_| {},
        ),
        Some(_) => {
            let seeds = match (seeds.as_ref().or(poses.as_ref()), scans) {
                (Some(s), _) => spacewise_segment::Seeds::Stations(s),
                (None, Some(s)) => spacewise_segment::Seeds::Scans(s),
                (None, None) => spacewise_segment::Seeds::None,
            };
            // The segmentation writes each point's class and space: into a copy (the arrays
            // and the Cloud are the caller's).
            let mut raw = cloud.to_cloud();
            spacewise_pipeline::reconstruct_raw(&mut raw, &seeds, &cfg, &mut |_| {})
                .map(|r| r.reconstruction)
        }
    });
    let out = out.map_err(|e| pipeline_error(e, file.as_ref()))?;
    py.detach(|| Model::written(&out.model, out.diagnostics.warnings))
}

/// The configuration as TOML (what `spacewise config` prints): `preset` with `config` over it.
#[pyfunction(name = "config")]
#[pyo3(signature = (preset = "default", config = None))]
pub fn config_toml(preset: &str, config: Option<&Bound<'_, PyAny>>) -> PyResult<String> {
    Ok(build_config(preset, config)?.to_toml())
}
