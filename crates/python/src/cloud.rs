//! `spacewise.read` and `Cloud`: a cloud file read by `spacewise_cloud::read_path` (every
//! format the binary reads), its columns offered as numpy arrays.

use crate::arrays::{self, code_of, labels_list};
use crate::errors;
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyList;
use spacewise_cloud::{ClassMap, PointCloud, ReadOptions, Role, NO_SPACE};
use std::path::PathBuf;

/// A point cloud read from a file (or made by `synth`): coordinates, a class and a space per
/// point. The arrays are made on each access (copies of the library's columns).
#[pyclass(frozen, module = "spacewise")]
pub struct Cloud {
    pub inner: PointCloud,
    /// The file it was read from.
    pub path: Option<PathBuf>,
}

#[pymethods]
impl Cloud {
    /// The coordinates, float64 of shape (n, 3), in the file's (world) coordinates.
    #[getter]
    fn xyz<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let c = &self.inner;
        let mut v = Vec::with_capacity(3 * c.len());
        for i in 0..c.len() {
            v.extend([c.x[i], c.y[i], c.z[i]]);
        }
        PyArray1::from_vec(py, v).reshape([c.len(), 3])
    }

    /// The class of each point, uint8 in `spacewise.CLASS_CODES` (the thesis's 0 ceiling,
    /// 1 floor, 2 furniture, 3 wall; 4 door, 5 window, 6 beam, 7 column, 255 other).
    #[getter]
    fn classes<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u8>> {
        PyArray1::from_vec(py, self.inner.class.iter().map(|&c| code_of(c)).collect())
    }

    /// The space of each point, int64: an index into `labels`, -1 for no space.
    #[getter]
    fn spaces<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        let s = self.inner.space.iter();
        PyArray1::from_vec(
            py,
            s.map(|&s| if s == NO_SPACE { -1 } else { s as i64 })
                .collect(),
        )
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
