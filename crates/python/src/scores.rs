//! `spacewise.synth` (a simulated scan of a generated building, `spacewise_synth`) and
//! `spacewise.evaluate` (a model scored against a reference, `spacewise_eval`), as the
//! binary's `synth` and `eval --json` make them.

use crate::arrays::pair_list;
use crate::cloud::Cloud;
use crate::errors;
use crate::model::Model;
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyList;
use spacewise_synth::{Difficulty, LabelsOn, LayoutKind, SynthOptions};

/// A simulated scan and the building it was made of.
#[pyclass(frozen, get_all, module = "spacewise")]
pub struct Synthetic {
    /// The scan: labelled (a class and a space per point), or raw (coordinates only).
    pub cloud: Py<Cloud>,
    /// The generated building's model, as `reference.json` of `spacewise synth` holds it.
    pub reference: Py<Model>,
    /// Adjacent rooms as pairs of their labels.
    pub adjacency: Py<PyList>,
    /// The scanner stations, float64 of shape (k, 3).
    pub stations: Py<PyArray2<f64>>,
    /// The true class of every point (before mislabelling), uint8 in `CLASS_CODES`.
    pub truth: Py<PyArray1<u8>>,
}

/// Simulates a terrestrial laser scan of a generated building (as `spacewise synth`):
/// offices, split plans or an angled wing (`layout`: "auto", "offices", "split", "angled"),
/// `storeys` stacked with slabs and stairs, scanned from stations in every room with range
/// `noise` (m), leaking labels, mislabels and outliers by `difficulty` ("easy", "medium",
/// "hard"). `points` is about the number of points, `rotation` the plan's angle (degrees),
/// `offset` (x, y, z) a georeferenced origin, `labels_on` "floor", "ceiling" or "both".
/// `pilasters` is the share (0 to 1) of neighbouring window pairs with a pier standing out of
/// the wall between them (and beside them), as `--pilasters SHARE`. `features` lists real
/// rooms' features to add (issue 27): "tall_windows", "bands", "open_doors", "columns",
/// "off_plane", or "all" (as `--real-features`). `raw` gives the cloud as a
/// scanner does: coordinates only. Deterministic per seed.
#[pyfunction]
#[pyo3(signature = (seed = 1, difficulty = "medium", *, points = None, layout = None, rooms = None, rotation = None, offset = None, labels_on = None, noise = None, pilasters = None, features = None, storeys = 1, raw = false))]
#[allow(clippy::too_many_arguments)]
pub fn synth(
    py: Python<'_>,
    seed: u64,
    difficulty: &str,
    points: Option<usize>,
    layout: Option<&str>,
    rooms: Option<usize>,
    rotation: Option<f64>,
    offset: Option<(f64, f64, f64)>,
    labels_on: Option<&str>,
    noise: Option<f64>,
    pilasters: Option<f64>,
    features: Option<Vec<String>>,
    storeys: usize,
    raw: bool,
) -> PyResult<Synthetic> {
    let d: Difficulty = difficulty.parse().map_err(|_| {
        errors::input(format!(
            "difficulty {difficulty:?}: use easy, medium or hard"
        ))
    })?;
    let mut o = SynthOptions::for_difficulty(seed, d);
    if let Some(p) = points {
        o.points = p;
    }
    if let Some(l) = layout {
        o.layout = match l {
            "auto" => LayoutKind::Auto,
            "offices" => LayoutKind::Offices,
            "split" => LayoutKind::Split,
            "angled" => LayoutKind::Angled,
            _ => {
                return Err(errors::input(format!(
                    "layout {l:?}: use auto, offices, split or angled"
                )))
            }
        };
    }
    if let Some(r) = rooms {
        o.rooms = r;
    }
    if let Some(r) = rotation {
        o.rotation_deg = r;
    }
    if let Some((x, y, z)) = offset {
        o.offset = [x, y, z];
    }
    if let Some(l) = labels_on {
        o.labels_on = match l {
            "floor" => LabelsOn::Floor,
            "ceiling" => LabelsOn::Ceiling,
            "both" => LabelsOn::Both,
            _ => {
                return Err(errors::input(format!(
                    "labels_on {l:?}: use floor, ceiling or both"
                )))
            }
        };
    }
    if let Some(n) = noise {
        o.noise = n;
    }
    if let Some(p) = pilasters {
        if !(0.0..=1.0).contains(&p) {
            return Err(errors::input(format!(
                "pilasters {p}: takes a share from 0 to 1"
            )));
        }
        o.pilasters = p;
    }
    for f in features.iter().flatten() {
        match f.as_str() {
            "tall_windows" => o.tall_windows = true,
            "bands" => o.bands = true,
            "open_doors" => o.open_doors = true,
            "columns" => o.columns = true,
            "off_plane" => o.off_plane = true,
            "all" => o = o.with_real_features(),
            _ => {
                return Err(errors::input(format!(
                    "features: unknown {f:?}: use tall_windows, bands, open_doors, columns, off_plane or all"
                )))
            }
        }
    }
    if !(1..=20).contains(&storeys) {
        return Err(errors::input(format!("storeys {storeys}: use 1 to 20")));
    }
    let (b, _) = py.detach(|| spacewise_synth::storeys::generate_storeys(&o, storeys));
    let reference = Model::written(&b.reference, Vec::new())?;
    let pairs = pair_list(py, &b.adjacency.label_pairs())?;
    let stations: Vec<f64> = b.stations.iter().flatten().copied().collect();
    let cloud = if raw { b.raw_cloud() } else { b.cloud };
    Ok(Synthetic {
        cloud: Py::new(py, Cloud::of(cloud, None))?,
        reference: Py::new(py, reference)?,
        adjacency: pairs.unbind(),
        stations: PyArray1::from_vec(py, stations)
            .reshape([b.stations.len(), 3])?
            .unbind(),
        truth: PyArray1::from_vec(py, crate::points::class_codes(&b.surface).0).unbind(),
    })
}

/// Scores `model` against `reference` (as `spacewise eval --json`): the thesis's Table 4.3
/// figures (mean |Δ length|, |Δ thickness|, |Δ height| over matched walls), completeness and
/// correctness of wall axes, room IoU, adjacency and opening precision and recall, as a dict;
/// storey by storey when either has several storeys. `raw`: match rooms by overlap first (the
/// labels of a segmented scan are arbitrary).
#[pyfunction]
#[pyo3(signature = (reference, model, *, raw = false))]
pub fn evaluate<'py>(
    py: Python<'py>,
    reference: PyRef<'py, Model>,
    model: PyRef<'py, Model>,
    raw: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let (r, m) = (&reference.inner, &model.inner);
    let json = py.detach(|| {
        let relabelled;
        let m = if raw {
            relabelled = spacewise_eval::relabel_storeys_by_overlap(r, m);
            &relabelled
        } else {
            m
        };
        let o = Default::default();
        if r.storeys.len() > 1 || m.storeys.len() > 1 {
            serde_json::to_string(&spacewise_eval::evaluate_storeys(r, m, &o))
        } else {
            serde_json::to_string(&spacewise_eval::evaluate(r, m, &o))
        }
    });
    let json = json.map_err(|e| errors::SpacewiseError::new_err(e.to_string()))?;
    py.import("json")?.call_method1("loads", (json,))
}
