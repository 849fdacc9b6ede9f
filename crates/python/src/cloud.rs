//! `spacewise.read` and `Cloud`: a cloud file read by `spacewise_cloud::read_path` (every
//! format the binary reads), its columns offered as numpy arrays.

use crate::arrays::{self, labels_list};
use crate::errors;
use crate::points;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyList;
use spacewise_cloud::{ClassMap, PointCloud, ReadOptions, Role};
use std::path::PathBuf;

/// A point cloud read from a file (or made by `synth`, or of arrays): coordinates, a class and
/// a space per point. The arrays are made on each access (copies of the library's columns).
#[pyclass(frozen, module = "spacewise")]
pub struct Cloud {
    pub inner: PointCloud,
    /// The file it was read from.
    pub path: Option<PathBuf>,
}

#[pymethods]
impl Cloud {
    /// A cloud of arrays, as `reconstruct` takes them: `xyz` (n, 3), `classes` (n codes of
    /// `class_map`, `CLASS_CODES` by default; None: no point has a class), `spaces` (n
    /// integers, negative for no space: the labels themselves, or indices into `labels`).
    /// The points are copied once into the library's columns (see `reconstruct`).
    #[new]
    #[pyo3(signature = (xyz, classes = None, spaces = None, *, labels = None, class_map = None))]
    fn new(
        xyz: &Bound<'_, PyAny>,
        classes: Option<&Bound<'_, PyAny>>,
        spaces: Option<&Bound<'_, PyAny>>,
        labels: Option<&Bound<'_, PyAny>>,
        class_map: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Cloud> {
        let map = arrays::class_map(class_map, arrays::array_codes)?;
        let labels = arrays::labels(labels)?;
        let inner = points::cloud(xyz, classes, spaces, labels.as_deref(), &map)?;
        Ok(Cloud { inner, path: None })
    }

    /// The coordinates, float64 of shape (n, 3), in the file's (world) coordinates; in
    /// Fortran order (each column contiguous, as the library stores them), so that giving
    /// them back to `reconstruct` copies whole columns.
    #[getter]
    fn xyz<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        points::xyz(py, &self.inner)
    }

    /// The class of each point, uint8 in `spacewise.CLASS_CODES` (the thesis's 0 ceiling,
    /// 1 floor, 2 furniture, 3 wall; 4 door, 5 window, 6 beam, 7 column, 255 other).
    #[getter]
    fn classes<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u8>> {
        points::class_codes(py, &self.inner.class)
    }

    /// The space of each point, int64: an index into `labels`, -1 for no space.
    #[getter]
    fn spaces<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        points::space_indices(py, &self.inner.space)
    }

    /// The space labels (int or str) that `spaces` indexes.
    #[getter]
    fn labels<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let l: Vec<_> = self.inner.labels.iter().cloned().collect();
        labels_list(py, &l)
    }

    /// What the reader skipped or mended, one sentence each naming the file.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.inner.warnings.clone()
    }

    /// Class codes of the file that the class map did not know, with their point counts.
    #[getter]
    fn unknown_codes(&self) -> Vec<(String, usize)> {
        self.inner
            .unknown_codes
            .iter()
            .map(|(k, v)| (k.clone(), *v))
            .collect()
    }

    /// The file it was read from (None for a synthetic cloud).
    #[getter]
    fn path(&self) -> Option<String> {
        self.path.as_ref().map(|p| p.display().to_string())
    }

    fn __len__(&self) -> usize {
        self.inner.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "<spacewise.Cloud of {} points, {} space labels{}>",
            self.inner.len(),
            self.inner.labels.len(),
            self.path
                .as_ref()
                .map(|p| format!(" from {}", p.display()))
                .unwrap_or_default()
        )
    }
}

/// The reader's role of `role`.
fn role_of(role: &str) -> PyResult<Role> {
    Ok(match role {
        "points" => Role::Points,
        "combined" => Role::Combined,
        "semantic" => Role::Semantic,
        "spaces" => Role::Spaces,
        _ => {
            return Err(errors::input(format!(
                "role {role:?}: use points, combined, semantic or spaces"
            )))
        }
    })
}

/// Reads a point cloud file (text, PLY, LAS/LAZ, PCD, E57, or an S3DIS area folder), picking
/// the reader by magic bytes and extension, as `spacewise reconstruct --cloud FILE` does.
///
/// `role` says what the file must carry: "points" (coordinates; class and space where the file
/// has them), "combined" (both required), "semantic" (x y z class) or "spaces" (x y z space).
/// `classes` maps the file's codes (the binary's --classes: "wall=6,floor=2,..." or a dict of
/// class names to codes; the thesis's codes by default). `columns`, `class_field`,
/// `space_field`, `max_points` and `space_from_scan` are the binary's flags of those names.
/// Raises ReadError naming the file (and line or record) when it cannot be read.
#[pyfunction]
#[pyo3(signature = (path, *, role = "points", classes = None, columns = None, class_field = None, space_field = None, max_points = 25_000_000, space_from_scan = false))]
#[allow(clippy::too_many_arguments)]
pub fn read(
    py: Python<'_>,
    path: PathBuf,
    role: &str,
    classes: Option<&Bound<'_, PyAny>>,
    columns: Option<String>,
    class_field: Option<String>,
    space_field: Option<String>,
    max_points: Option<usize>,
    space_from_scan: bool,
) -> PyResult<Cloud> {
    let map = arrays::class_map(classes, ClassMap::thesis)?;
    let opts = ReadOptions {
        role: role_of(role)?,
        max_points,
        space_from_scan,
        columns,
        class_field,
        space_field,
    };
    let inner = py.detach(|| {
        let mut c = PointCloud::default();
        spacewise_cloud::read_path(&path, &opts, &map, &mut c).map(|_| c)
    });
    Ok(Cloud {
        inner: inner.map_err(errors::read)?,
        path: Some(path),
    })
}

/// Reads an adjacency file (the thesis's CSV matrix, Table 3.3, or JSON pairs) as a list of
/// label pairs, for `reconstruct(..., adjacency=...)`.
#[pyfunction]
pub fn read_adjacency<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyList>> {
    let adj = py
        .detach(|| spacewise_cloud::adjacency::read_path(&path))
        .map_err(errors::read)?;
    arrays::pair_list(py, &adj.label_pairs())
}
