//! `spacewise.read` and `Cloud`: a cloud file read by `spacewise_cloud::read_path` (every
//! format the binary reads), its columns offered as numpy arrays.

use crate::arrays::{self, labels_list};
use crate::errors;
use crate::points;
use numpy::ndarray::{ArrayView1, ArrayView2, ShapeBuilder};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyList;
use spacewise_cloud::{Class, ClassMap, PointCloud, Points, ReadOptions, Role};
use std::path::PathBuf;
use std::sync::OnceLock;

/// A point cloud read from a file or several (or made by `synth`, or of arrays): coordinates,
/// a class and a space per point. `xyz`, `classes`, `spaces` and `scans` are read-only views
/// of the cloud's own memory.
#[pyclass(module = "spacewise")]
pub struct Cloud {
    /// Classes, spaces, labels, warnings; and the coordinates until `block` holds them.
    inner: PointCloud,
    /// x, then y, then z (3n values) once `xyz` was asked for (`inner`'s then empty): never
    /// moved or changed after, as numpy views of it may live.
    block: Option<Vec<f64>>,
    /// Each point's code in `CLASS_CODES` and the number of points of none (255, "other"),
    /// made at the first `classes`: never moved or changed after, as numpy views of it may
    /// live.
    codes: OnceLock<(Vec<u8>, usize)>,
    /// The file it was read from (the folder, for a folder of scans).
    pub path: Option<PathBuf>,
    /// The files read.
    pub files: Vec<PathBuf>,
    /// The file (scan) of each point, an index into `files`, when there are several.
    pub scans: Option<Vec<u32>>,
}

impl Cloud {
    /// A cloud of the library's columns.
    pub fn of(inner: PointCloud, path: Option<PathBuf>) -> Cloud {
        Cloud {
            files: path.iter().cloned().collect(),
            inner,
            block: None,
            codes: OnceLock::new(),
            path,
            scans: None,
        }
    }

    /// The points, borrowed: what the library reads.
    pub fn points(&self) -> Points<'_> {
        let mut p = self.inner.view();
        if let Some(b) = &self.block {
            let n = b.len() / 3;
            (p.x, p.y, p.z) = (&b[..n], &b[n..2 * n], &b[2 * n..]);
        }
        p
    }

    /// The classes' codes (made once, outside the GIL), and how many are 255.
    fn codes(&self, py: Python<'_>) -> &(Vec<u8>, usize) {
        if let Some(c) = self.codes.get() {
            return c;
        }
        let made = py.detach(|| points::class_codes(&self.inner.class));
        // Another thread may have made them meanwhile: theirs are kept (the same values).
        self.codes.get_or_init(|| made)
    }

    /// When `codes` (a one-dimensional uint8 array) is this cloud's `classes` itself (its
    /// memory, whole), the number of its points of code 255: read with `CLASS_CODES`, each
    /// code is then the class [`Cloud::class_column`] holds, 255 (unknown to that map)
    /// `Class::Other`.
    pub fn classes_of(&self, codes: &[u8]) -> Option<usize> {
        let (own, other) = self.codes.get()?;
        let whole = own.as_ptr() == codes.as_ptr() && own.len() == codes.len();
        whole.then_some(*other)
    }

    /// Each point's class.
    pub fn class_column(&self) -> &[Class] {
        &self.inner.class
    }

    /// The coordinates made one buffer (once; after, nothing moves them).
    fn make_block(&mut self) {
        if self.block.is_none() {
            let c = &mut self.inner;
            let (x, y, z) = (
                std::mem::take(&mut c.x),
                std::mem::take(&mut c.y),
                std::mem::take(&mut c.z),
            );
            self.block = Some(points::into_block(x, y, z));
        }
    }
}

#[pymethods]
impl Cloud {
    /// A cloud of arrays, as `reconstruct` takes them: `xyz` (n, 3), `classes` (n codes of
    /// `class_map`, `CLASS_CODES` by default; None: no point has a class), `spaces` (n
    /// integers, negative for no space: the labels themselves, or indices into `labels`).
    /// The points are copied once into the cloud's own memory.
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
        let a = points::arrays(xyz, classes, spaces, labels.as_deref(), &map)?;
        let p = a.view();
        let inner = PointCloud {
            class: p.class.to_vec(),
            space: p.space.to_vec(),
            labels: p.labels.clone(),
            unknown_codes: p.unknown_codes.clone(),
            ..PointCloud::default()
        };
        Ok(Cloud {
            block: Some(points::block(&p)),
            ..Cloud::of(inner, None)
        })
    }

    /// The coordinates, float64 of shape (n, 3), in the file's (world) coordinates: a
    /// read-only view of the cloud's memory in Fortran order (each column contiguous), which
    /// `reconstruct` reads in place. The first access of a read cloud lays its three columns
    /// into one buffer (y and z copied after x); later ones cost nothing.
    #[getter]
    fn xyz<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        if slf.borrow().block.is_none() {
            // Fails (an exception, not a wait) while another thread's `reconstruct` reads
            // this cloud, before its first `xyz`.
            slf.try_borrow_mut()?.make_block();
        }
        let c = slf.borrow();
        let b = c.block.as_deref().expect("made above");
        let v = ArrayView2::from_shape((b.len() / 3, 3).f(), b).expect("3n values");
        // SAFETY: `block` is never moved or changed once made, and lives as long as the cloud.
        Ok(unsafe { points::view_of(&v, slf.as_any()) })
    }

    /// The class of each point, uint8 in `spacewise.CLASS_CODES` (the thesis's 0 ceiling,
    /// 1 floor, 2 furniture, 3 wall; 4 door, 5 window, 6 beam, 7 column, 255 other): a
    /// read-only view of codes the cloud keeps (made at the first access, one byte a point;
    /// later ones cost nothing), which `reconstruct` reads as the cloud's own classes, not
    /// through the code table.
    #[getter]
    fn classes<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray1<u8>> {
        let c = slf.borrow();
        let (codes, _) = c.codes(slf.py());
        // SAFETY: the codes are never changed or moved once made, and live as long as the
        // cloud.
        unsafe { points::view_of(&ArrayView1::from(&codes[..]), slf.as_any()) }
    }

    /// The space of each point, int32: an index into `labels`, -1 for no space (a read-only
    /// view of the cloud's memory).
    #[getter]
    fn spaces<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray1<i32>> {
        let c = slf.borrow();
        let s = &c.inner.space;
        // SAFETY: u32 and i32 have one layout; NO_SPACE (u32::MAX) reads -1.
        let s = unsafe { std::slice::from_raw_parts(s.as_ptr().cast::<i32>(), s.len()) };
        // SAFETY: the space column is never changed or moved while the cloud lives.
        unsafe { points::view_of(&ArrayView1::from(s), slf.as_any()) }
    }

    /// The file (scan) of each point, uint32 indices into `files`, for a cloud of several
    /// files (None for one): a read-only view.
    #[getter]
    fn scans<'py>(slf: &Bound<'py, Self>) -> Option<Bound<'py, PyArray1<u32>>> {
        let c = slf.borrow();
        let s = c.scans.as_deref()?;
        // SAFETY: `scans` is never changed or moved while the cloud lives.
        Some(unsafe { points::view_of(&ArrayView1::from(s), slf.as_any()) })
    }

    /// The files read, in the order their points are.
    #[getter]
    fn files(&self) -> Vec<String> {
        self.files.iter().map(|p| p.display().to_string()).collect()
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
        self.inner.class.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "<spacewise.Cloud of {} points, {} space labels{}>",
            self.inner.class.len(),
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

/// The paths of `read`: one (a str or os.PathLike) or a sequence of them.
fn paths_of(obj: &Bound<'_, PyAny>) -> PyResult<(Vec<PathBuf>, Option<PathBuf>)> {
    if let Ok(p) = obj.extract::<PathBuf>() {
        return Ok((vec![p.clone()], Some(p)));
    }
    let many: Vec<PathBuf> = obj
        .extract()
        .map_err(|_| errors::input("read: give a path (str or os.PathLike) or a list of paths"))?;
    if many.is_empty() {
        return Err(errors::input("read: the list of paths is empty"));
    }
    let one = (many.len() == 1).then(|| many[0].clone());
    Ok((many, one))
}

/// Reads a point cloud file (text, PLY, LAS/LAZ, PCD, E57, or an S3DIS area folder), or
/// several: a list of files, or a folder of them (its files with a cloud's extension, in
/// name order), one scan per file, appended into one cloud (`scans` says each point's file),
/// as `spacewise reconstruct --cloud` does when given several or a folder. The reader is
/// picked by magic bytes and extension.
///
/// `role` says what the file must carry: "points" (coordinates; class and space where the file
/// has them), "combined" (both required), "semantic" (x y z class) or "spaces" (x y z space).
/// `classes` maps the file's codes (the binary's --classes: "wall=6,floor=2,..." or a dict of
/// class names to codes; the thesis's codes by default). `columns`, `class_field`,
/// `space_field`, `max_points` (of each file) and `space_from_scan` are the binary's flags of
/// those names. Raises ReadError naming the file (and line or record) when it cannot be read,
/// or the folder when it holds no cloud file.
#[pyfunction]
#[pyo3(signature = (path, *, role = "points", classes = None, columns = None, class_field = None, space_field = None, max_points = 25_000_000, space_from_scan = false))]
#[allow(clippy::too_many_arguments)]
pub fn read(
    py: Python<'_>,
    path: &Bound<'_, PyAny>,
    role: &str,
    classes: Option<&Bound<'_, PyAny>>,
    columns: Option<String>,
    class_field: Option<String>,
    space_field: Option<String>,
    max_points: Option<usize>,
    space_from_scan: bool,
) -> PyResult<Cloud> {
    let (paths, path) = paths_of(path)?;
    let map = arrays::class_map(classes, ClassMap::thesis)?;
    let opts = ReadOptions {
        role: role_of(role)?,
        max_points,
        space_from_scan,
        columns,
        class_field,
        space_field,
    };
    let s = py
        .detach(|| spacewise_cloud::sources::read_many(&paths, &opts, &map))
        .map_err(errors::read)?;
    Ok(Cloud {
        files: s.files,
        scans: s.scans,
        ..Cloud::of(s.cloud, path)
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
