//! `Model`: a `spacewise_model::Model` with its elements as typed Python objects, and the
//! library's writers (`model.json`, IFC4, glTF, the SVG plan) as methods.
//!
//! A model made by `reconstruct` is the one the binary writes: sanitized by
//! `spacewise_export::sanitize` and read back from its `model.json` (rounded to 0.1 mm), as
//! `spacewise reconstruct` does before writing its other files; files are written as
//! `spacewise export` writes them (sanitized, through one `outputs` transaction each).

use crate::arrays::{label_py, pair_list};
use crate::cloud::Cloud;
use crate::edit;
use crate::errors::{self, ModelError};
use pyo3::prelude::*;
use pyo3::types::PyList;
use spacewise_edit::Op;
use spacewise_export::ifc::{self, IfcOptions};
use spacewise_export::outputs::{write_files, Options, OutputError};
use spacewise_model as m;
use std::path::{Path, PathBuf};

/// A parametric building model: spaces, walls, openings (and storeys, slabs), as
/// `model.json` has them. World coordinates in metres.
#[pyclass(module = "spacewise")]
pub struct Model {
    pub inner: m::Model,
    /// The pipeline's warnings and the sanitizer's repairs, one sentence each.
    #[pyo3(get)]
    pub warnings: Vec<String>,
    /// What the edit that made this model did besides what it was asked, and what
    /// regularising it changed, one line each (empty for a model not made by an edit).
    #[pyo3(get)]
    pub notes: Vec<String>,
}

impl Model {
    /// The model as the binary writes it (`spacewise_export::sanitize::written`): sanitized and
    /// read back from its `model.json`; the sanitizer's repairs follow `warnings`.
    pub fn written(model: &m::Model, mut warnings: Vec<String>) -> PyResult<Model> {
        let w = spacewise_export::sanitize::written(model)
            .map_err(|e| ModelError::new_err(format!("the model does not read back: {e}")))?;
        warnings.extend(w.repairs);
        Ok(Model {
            inner: w.model,
            warnings,
            notes: Vec::new(),
        })
    }
}

/// Writes `bytes` as the file `path` (beside whatever its folder holds), as the binary's
/// `export` does: staged, then put in place whole.
fn write_file(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    write_files(&[(path, bytes)], &Options::default())
}

/// The file name written into an IFC header: the file's own name.
fn file_name(path: &Path) -> String {
    path.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

impl Model {
    /// A new model with the one operation `op` applied (the default tolerances).
    fn one(&self, py: Python<'_>, op: Op) -> PyResult<Model> {
        edit::apply(py, self, &[op], false, "default", None)
    }
}

#[pymethods]
impl Model {
    /// The spaces (rooms), in model order.
    #[getter]
    fn spaces(&self, py: Python<'_>) -> PyResult<Vec<Space>> {
        self.inner.spaces.iter().map(|s| Space::of(py, s)).collect()
    }

    /// The walls, in model order.
    #[getter]
    fn walls(&self) -> Vec<Wall> {
        self.inner.walls.iter().map(Wall::of).collect()
    }

    /// The doors and windows, in model order.
    #[getter]
    fn openings(&self) -> Vec<Opening> {
        self.inner.openings.iter().map(Opening::of).collect()
    }

    /// The storeys, lowest first (empty for a model of one storey written before storeys).
    #[getter]
    fn storeys(&self) -> Vec<Storey> {
        self.inner.storeys.iter().map(Storey::of).collect()
    }

    /// The floor and roof slabs.
    #[getter]
    fn slabs(&self) -> Vec<Slab> {
        self.inner.slabs.iter().map(Slab::of).collect()
    }

    /// Adjacent spaces as pairs of their source labels.
    #[getter]
    fn adjacency<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        pair_list(py, &self.inner.adjacency)
    }

    /// Door connectivity: (door id, space ids, exterior) per door.
    #[getter]
    fn connectivity(&self) -> Vec<(String, Vec<String>, bool)> {
        let c = self.inner.connectivity.iter();
        c.map(|c| (c.door.clone(), c.spaces.clone(), c.exterior))
            .collect()
    }

    /// `model.json` (schema `spacewise.model/1`), byte for byte what the binary writes.
    fn to_json(&self) -> String {
        self.inner.to_json()
    }

    /// Reads a model from `model.json` text; raises ModelError naming the value it refuses.
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Model> {
        let inner = m::Model::from_json(text).map_err(|e| ModelError::new_err(e.to_string()))?;
        Ok(Model {
            inner,
            warnings: Vec::new(),
            notes: Vec::new(),
        })
    }

    /// Reads a `model.json` file; raises ReadError or ModelError naming the file.
    #[staticmethod]
    fn read(path: PathBuf) -> PyResult<Model> {
        let text = std::fs::read_to_string(&path)
            .map_err(|e| errors::read(format!("cannot read {}: {e}", path.display())))?;
        let inner = m::Model::from_json(&text).map_err(|e| {
            ModelError::new_err(format!("{} is not a spacewise model: {e}", path.display()))
        })?;
        Ok(Model {
            inner,
            warnings: Vec::new(),
            notes: Vec::new(),
        })
    }

    /// The IFC4 (STEP) text, `file_name` in its header; georeferenced models get the
    /// projected CRS `crs`.
    #[pyo3(signature = (file_name = "model.ifc", crs = "EPSG:25832"))]
    fn ifc(&self, py: Python<'_>, file_name: &str, crs: &str) -> String {
        // The writers sanitize the model themselves.
        py.detach(|| ifc::write(&self.inner, &IfcOptions::named(file_name, crs)))
    }

    /// Writes the model as IFC4 to `path` (as `spacewise export --ifc PATH`).
    #[pyo3(signature = (path, crs = "EPSG:25832"))]
    fn write_ifc(&self, py: Python<'_>, path: PathBuf, crs: &str) -> PyResult<()> {
        let text = self.ifc(py, &file_name(&path), crs);
        py.detach(|| write_file(&path, text.as_bytes()))
            .map_err(errors::write)
    }

    /// The binary glTF (`.glb`) bytes.
    fn glb<'py>(&self, py: Python<'py>) -> Bound<'py, pyo3::types::PyBytes> {
        let bytes = py.detach(|| spacewise_export::glb::write(&self.inner));
        pyo3::types::PyBytes::new(py, &bytes)
    }

    /// Writes the model as binary glTF to `path` (as `spacewise export --glb PATH`).
    fn write_glb(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        py.detach(|| write_file(&path, &spacewise_export::glb::write(&self.inner)))
            .map_err(errors::write)
    }

    /// The SVG floor plan; with `points`, drawn over at most `max_points` of them (as
    /// `plan.svg` of `spacewise reconstruct`, which draws 40 000).
    #[pyo3(signature = (points = None, max_points = 40_000))]
    fn plan_svg(
        &self,
        py: Python<'_>,
        points: Option<PyRef<'_, Cloud>>,
        max_points: usize,
    ) -> String {
        let cloud = points.as_ref().map(|c| c.points());
        py.detach(|| spacewise_export::svg::plan_of(&self.inner, cloud, max_points))
    }

    /// A new model with the edit operations `ops` applied in order, as `spacewise edit` does:
    /// a list of operations, or a string of lines as its --ops file has them (`#` comments):
    /// "move W3:0.30" (shift the wall's axis along its left normal, m; the rooms it bounds
    /// follow), "thickness W3:0.2", "height W3:2.9", "remove W3" (an interior wall with one
    /// room on each side: they become one), "split W3:1.5" (at this distance from axis[0]; the
    /// second piece gets a new id), "align W3:W5" (onto another's axis line). `regularise`
    /// regularises after them (wall types, square corners, one wall across rooms), with the
    /// `[regularise]` tolerances of `preset` and `config` (as `reconstruct` takes them).
    ///
    /// Raises EditError naming the operation when one is not an operation, names an unknown
    /// wall, cannot be done or would break an invariant; the model is not changed.
    #[pyo3(signature = (ops, *, regularise = false, preset = "default", config = None))]
    fn edit(
        &self,
        py: Python<'_>,
        ops: &Bound<'_, PyAny>,
        regularise: bool,
        preset: &str,
        config: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Model> {
        let ops = edit::parse(ops)?;
        edit::apply(py, self, &ops, regularise, preset, config)
    }

    /// A new model with the wall's axis moved by `by` metres along its left normal (left of
    /// axis[0] → axis[1]), the rooms it bounds following it (`edit(["move WALL:BY"])`).
    fn move_wall(&self, py: Python<'_>, wall: String, by: f64) -> PyResult<Model> {
        self.one(py, Op::Move { wall, by })
    }

    /// A new model with the wall `thickness` metres thick, its axis where it is.
    fn set_wall_thickness(&self, py: Python<'_>, wall: String, thickness: f64) -> PyResult<Model> {
        self.one(
            py,
            Op::Thickness {
                wall,
                value: thickness,
            },
        )
    }

    /// A new model with the wall `height` metres high.
    fn set_wall_height(&self, py: Python<'_>, wall: String, height: f64) -> PyResult<Model> {
        self.one(
            py,
            Op::Height {
                wall,
                value: height,
            },
        )
    }

    /// A new model without the interior wall, the room on each side of it made one.
    fn remove_wall(&self, py: Python<'_>, wall: String) -> PyResult<Model> {
        self.one(py, Op::Remove { wall })
    }

    /// A new model with the wall split in two at `at` metres from axis[0] (the second piece
    /// gets a new id).
    fn split_wall(&self, py: Python<'_>, wall: String, at: f64) -> PyResult<Model> {
        self.one(py, Op::Split { wall, at })
    }

    /// A new model with the wall put onto the axis line of `onto` (parallel within 10°).
    fn align_wall(&self, py: Python<'_>, wall: String, onto: String) -> PyResult<Model> {
        self.one(py, Op::Align { wall, onto })
    }

    /// A new model regularised as `spacewise edit --regularise` does it: measured walls put
    /// onto a short catalogue of wall types, square corners, collinear pieces joined, rooms
    /// following their walls, within the `[regularise]` tolerances of `preset` and `config`.
    /// Its `notes` list each change.
    #[pyo3(signature = (*, preset = "default", config = None))]
    fn regularise(
        &self,
        py: Python<'_>,
        preset: &str,
        config: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Model> {
        edit::apply(py, self, &[], true, preset, config)
    }

    fn __repr__(&self) -> String {
        format!(
            "<spacewise.Model: {} spaces, {} walls, {} openings, {} storeys>",
            self.inner.spaces.len(),
            self.inner.walls.len(),
            self.inner.openings.len(),
            self.inner.storeys.len().max(1)
        )
    }

    fn __eq__(&self, other: PyRef<'_, Model>) -> bool {
        self.inner == other.inner
    }
}

/// A space (room): its outline, floor elevation and clear height.
#[pyclass(frozen, get_all, module = "spacewise")]
pub struct Space {
    pub id: String,
    /// The input's space label (int or str).
    pub source_label: Py<PyAny>,
    /// Counter-clockwise outline, (x, y) in metres.
    pub polygon: Vec<(f64, f64)>,
    pub floor_elevation: f64,
    pub height: f64,
    pub area: f64,
    /// Share of the space's labelled points inside its placed outline (thesis 3.2.3).
    pub reliability: f64,
    pub storey: Option<String>,
}

impl Space {
    fn of(py: Python<'_>, s: &m::Space) -> PyResult<Space> {
        Ok(Space {
            id: s.id.clone(),
            source_label: label_py(py, &s.source_label)?.unbind(),
            polygon: s.polygon.iter().map(|p| (p[0], p[1])).collect(),
            floor_elevation: s.floor_elevation,
            height: s.height,
            area: s.area,
            reliability: s.reliability,
            storey: s.storey.clone(),
        })
    }
}

#[pymethods]
impl Space {
    fn __repr__(&self) -> String {
        format!(
            "<spacewise.Space {} ({:.2} m², {:.2} m high)>",
            self.id, self.area, self.height
        )
    }
}

/// A wall: its axis (joined to its neighbours' axes), thickness and height.
#[pyclass(frozen, get_all, module = "spacewise")]
pub struct Wall {
    pub id: String,
    /// The axis ((x0, y0), (x1, y1)) in metres.
    pub axis: ((f64, f64), (f64, f64)),
    pub thickness: f64,
    pub height: f64,
    pub base_elevation: f64,
    /// "interior" (between two spaces) or "exterior".
    pub kind: String,
    /// The ids of the spaces it bounds.
    pub spaces: Vec<String>,
    pub length: f64,
    /// "measured" or "assumed" (None without evidence).
    pub thickness_source: Option<String>,
    pub height_source: Option<String>,
    pub storey: Option<String>,
}

/// A source's name in `model.json`.
fn source_name(s: m::Source) -> String {
    match s {
        m::Source::Measured => "measured",
        m::Source::Assumed => "assumed",
    }
    .to_string()
}

impl Wall {
    fn of(w: &m::Wall) -> Wall {
        let [a, b] = w.axis;
        Wall {
            id: w.id.clone(),
            axis: ((a[0], a[1]), (b[0], b[1])),
            thickness: w.thickness,
            height: w.height,
            base_elevation: w.base_elevation,
            kind: match w.kind {
                m::WallKind::Interior => "interior",
                m::WallKind::Exterior => "exterior",
            }
            .to_string(),
            spaces: w.spaces.clone(),
            length: w.length(),
            thickness_source: w.evidence.as_ref().map(|e| source_name(e.thickness_source)),
            height_source: w.evidence.as_ref().map(|e| source_name(e.height_source)),
            storey: w.storey.clone(),
        }
    }
}

#[pymethods]
impl Wall {
    fn __repr__(&self) -> String {
        format!(
            "<spacewise.Wall {} ({}, {:.2} m long, {:.2} m thick)>",
            self.id, self.kind, self.length, self.thickness
        )
    }
}

/// A door or a window in a wall.
#[pyclass(frozen, get_all, module = "spacewise")]
pub struct Opening {
    pub id: String,
    /// The id of its wall.
    pub wall: String,
    /// "door" or "window".
    pub kind: String,
    /// The centre's distance along the wall axis from its first point (m).
    pub offset: f64,
    pub width: f64,
    pub height: f64,
    /// The bottom's height above the wall's base (0 for doors).
    pub sill: f64,
    /// The ids of the one or two spaces it opens into.
    pub spaces: Vec<String>,
    pub storey: Option<String>,
}

impl Opening {
    fn of(o: &m::Opening) -> Opening {
        Opening {
            id: o.id.clone(),
            wall: o.wall.clone(),
            kind: match o.kind {
                m::OpeningKind::Door => "door",
                m::OpeningKind::Window => "window",
            }
            .to_string(),
            offset: o.offset,
            width: o.width,
            height: o.height,
            sill: o.sill,
            spaces: o.spaces.clone(),
            storey: o.storey.clone(),
        }
    }
}

#[pymethods]
impl Opening {
    fn __repr__(&self) -> String {
        format!(
            "<spacewise.Opening {} ({} in {}, {:.2} x {:.2} m)>",
            self.id, self.kind, self.wall, self.width, self.height
        )
    }
}

/// A storey: its floor's elevation and clear height.
#[pyclass(frozen, get_all, module = "spacewise")]
pub struct Storey {
    pub index: usize,
    pub name: String,
    pub elevation: f64,
    pub height: f64,
}

impl Storey {
    fn of(s: &m::Storey) -> Storey {
        Storey {
            index: s.index,
            name: s.name.clone(),
            elevation: s.elevation,
            height: s.height,
        }
    }
}

/// A floor or roof slab.
#[pyclass(frozen, get_all, module = "spacewise")]
pub struct Slab {
    pub id: String,
    /// "floor" or "roof".
    pub kind: String,
    pub storey: String,
    pub polygon: Vec<(f64, f64)>,
    pub top: f64,
    pub thickness: f64,
    /// "measured" or "assumed".
    pub thickness_source: String,
}

impl Slab {
    fn of(s: &m::Slab) -> Slab {
        Slab {
            id: s.id.clone(),
            kind: match s.kind {
                m::SlabKind::Floor => "floor",
                m::SlabKind::Roof => "roof",
            }
            .to_string(),
            storey: s.storey.clone(),
            polygon: s.polygon.iter().map(|p| (p[0], p[1])).collect(),
            top: s.top,
            thickness: s.thickness,
            thickness_source: source_name(s.thickness_source),
        }
    }
}
