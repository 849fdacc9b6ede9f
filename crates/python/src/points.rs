//! The points between numpy and the library's [`PointCloud`], both ways, each column in one
//! tight pass.
//!
//! `PointCloud` holds `x`, `y`, `z` (`f64`), `class` and `space` (an interned label id) in
//! columns of its own, so both directions copy once:
//!
//! - into the library: an `(n, 3)` float64 array is read in place through numpy's buffer and
//!   laid into the three columns (one de-interleaving pass over a C-ordered array, three
//!   `memcpy`s of a Fortran-ordered one such as `Cloud.xyz`); contiguous integer arrays of
//!   classes and spaces are read in place, a class looked up in a 256-entry table per point, a
//!   space label in a dense table when it is a small integer (the hash table only for the
//!   others). Other dtypes, strided arrays and lists are converted by numpy first. The GIL is
//!   held meanwhile: the arrays are the caller's, and another thread could write them.
//! - out of the library: `Cloud.xyz` is the three columns one after the other in one new
//!   buffer, handed to numpy without a further copy and shaped `(n, 3)` in Fortran order (each
//!   column contiguous); `classes` and `spaces` are new vectors handed over the same way. The
//!   GIL is released while they are filled (a `Cloud` never changes).

use crate::arrays::{float64, OTHER};
use crate::errors::input;
use numpy::ndarray::{Ix1, Ix2};
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use spacewise_cloud::{Class, ClassMap, Labels, PointCloud, NO_SPACE};
use spacewise_model::Label;
use std::collections::BTreeMap;

/// An empty vector with room for `n` values, its pages populated at once when it is large
/// (`madvise(MADV_POPULATE_WRITE)`, Linux 5.14 and later; elsewhere, or on an older kernel,
/// the pages come one fault at a time as they are written). Filling new memory is what the
/// copies here cost (a 24 MB column is six thousand pages, each a fault and a zeroed page);
/// populating them in one call measured about a quarter less. Huge pages
/// (`MADV_HUGEPAGE`) halved the cost in a warm process but cost up to a second in a new one
/// on this machine (a virtual machine whose host backs new memory lazily), so they are not
/// asked for.
fn room<T>(n: usize) -> Vec<T> {
    let v = Vec::with_capacity(n);
    #[cfg(target_os = "linux")]
    {
        const PAGE: usize = 4096;
        let start = v.as_ptr() as usize;
        let end = start + v.capacity() * std::mem::size_of::<T>();
        let (a, b) = (start.next_multiple_of(PAGE), end / PAGE * PAGE);
        if b > a && b - a >= 1 << 20 {
            // SAFETY: whole pages inside the vector's own allocation; populating pages (as a
            // write would fault them in) changes no contents, and the call's result only
            // says whether it did.
            unsafe { libc::madvise(a as *mut libc::c_void, b - a, libc::MADV_POPULATE_WRITE) };
        }
    }
    v
}

/// `n` copies of `value` in memory from [`room`].
fn filled<T: Copy>(n: usize, value: T) -> Vec<T> {
    let mut v = room(n);
    v.resize(n, value);
    v
}

/// The values of `iter` (of known length `n`) in memory from [`room`].
fn collected<T>(n: usize, iter: impl Iterator<Item = T>) -> Vec<T> {
    let mut v = room(n);
    v.extend(iter);
    v
}

/// An integer dtype read in place.
trait Code: Copy {
    fn code(self) -> i64;
}

macro_rules! code {
    ($($t:ty),*) => {$(impl Code for $t { #[inline] fn code(self) -> i64 { self as i64 } })*};
}
code!(i8, i16, i32, i64, u8, u16, u32);

/// What is done with a column of integers, whatever their dtype.
trait Visit {
    type Out;
    fn visit<T: Code>(self, values: &[T]) -> Self::Out;
}

/// `v` over the values of the one-dimensional integer array `obj` (`what` names it in errors),
/// which must have `n` values: contiguous arrays of an integer dtype in place, the rest
/// converted to int64 first (floats must hold whole numbers). The GIL stays held while a
/// caller's array is read, so that no Python thread writes it meanwhile.
fn visit_ints<V: Visit>(obj: &Bound<'_, PyAny>, what: &str, n: usize, v: V) -> PyResult<V::Out> {
    let check = |len: usize| {
        if len == n {
            Ok(())
        } else {
            Err(input(format!("{what} has {len} values for {n} points")))
        }
    };
    macro_rules! in_place {
        ($($t:ty),*) => {$(
            if let Ok(a) = obj.extract::<PyReadonlyArray1<'_, $t>>() {
                check(a.len())?;
                if let Ok(s) = a.as_slice() {
                    return Ok(v.visit(s));
                }
                let s: Vec<$t> = a.as_array().to_vec();
                return Ok(v.visit(&s));
            }
        )*};
    }
    in_place!(i64, i32, u8, i16, u16, u32, i8);
    let not_ints = || {
        input(format!(
            "{what} must be a one-dimensional array of integers"
        ))
    };
    if let Ok(a) = obj.extract::<PyReadonlyArray1<'_, u64>>() {
        check(a.len())?;
        let s = a
            .as_array()
            .iter()
            .map(|&k| i64::try_from(k).map_err(|_| input(format!("{what}: {k} is too large"))))
            .collect::<PyResult<Vec<i64>>>()?;
        return Ok(v.visit(&s));
    }
    let floats = float64::<Ix1>(obj).ok_or_else(not_ints)?;
    check(floats.len())?;
    let s = floats
        .as_array()
        .iter()
        .map(|&k| {
            if k.fract() != 0.0 || !k.is_finite() || k.abs() > 9e15 {
                Err(input(format!("{what}: {k} is not an integer")))
            } else {
                Ok(k as i64)
            }
        })
        .collect::<PyResult<Vec<i64>>>()?;
    Ok(v.visit(&s))
}

/// Class codes into classes through a table of the codes 0 to 255; unknown codes counted.
struct Classes<'a> {
    map: &'a ClassMap,
}

impl Visit for Classes<'_> {
    type Out = (Vec<Class>, BTreeMap<String, usize>);

    fn visit<T: Code>(self, values: &[T]) -> Self::Out {
        let table: Vec<(Class, bool)> = (0..256)
            .map(|k| (self.map.class_of_code(k), self.map.knows(k)))
            .collect();
        let mut small = [0usize; 256];
        let mut large = BTreeMap::<i64, usize>::new();
        let classes = collected(
            values.len(),
            values.iter().map(|&k| {
                let k = k.code();
                if (k as u64) < 256 {
                    let (class, known) = table[k as usize];
                    if !known {
                        small[k as usize] += 1;
                    }
                    class
                } else {
                    if !self.map.knows(k) {
                        *large.entry(k).or_insert(0) += 1;
                    }
                    self.map.class_of_code(k)
                }
            }),
        );
        // Small and large codes are apart: one map of both.
        for (k, &v) in small.iter().enumerate() {
            if v > 0 {
                large.insert(k as i64, v);
            }
        }
        let unknown = large.into_iter().map(|(k, v)| (k.to_string(), v));
        (classes, unknown.collect())
    }
}

/// Space values into the cloud's interned label ids: indices into `ids` (the given labels'
/// ids), or, without them, the labels themselves (small ones through a dense table, interned in
/// order of first appearance, as the readers do).
struct Spaces<'a> {
    labels: &'a mut Labels,
    ids: Option<&'a [u32]>,
}

/// The space values below this are interned through a dense table.
const DENSE: usize = 1 << 16;

impl Visit for Spaces<'_> {
    type Out = Result<Vec<u32>, i64>;

    fn visit<T: Code>(self, values: &[T]) -> Self::Out {
        match self.ids {
            Some(ids) => {
                let mut bad = None;
                let out = collected(
                    values.len(),
                    values.iter().map(|&k| {
                        let k = k.code();
                        if k < 0 {
                            NO_SPACE
                        } else if let Some(&i) = ids.get(k as usize) {
                            i
                        } else {
                            bad = Some(k);
                            NO_SPACE
                        }
                    }),
                );
                bad.map_or(Ok(out), Err)
            }
            None => {
                let labels = self.labels;
                let mut dense = vec![NO_SPACE; DENSE];
                let mut last: Option<(i64, u32)> = None;
                Ok(collected(
                    values.len(),
                    values.iter().map(|&k| {
                        let k = k.code();
                        if k < 0 {
                            NO_SPACE
                        } else if (k as usize) < DENSE {
                            let d = &mut dense[k as usize];
                            if *d == NO_SPACE {
                                *d = labels.intern(Label::Int(k));
                            }
                            *d
                        } else {
                            match last {
                                Some((l, i)) if l == k => i,
                                _ => {
                                    let i = labels.intern(Label::Int(k));
                                    last = Some((k, i));
                                    i
                                }
                            }
                        }
                    }),
                ))
            }
        }
    }
}

/// The `(n, 3)` float64 view of `xyz` (converted by numpy if it has another dtype).
fn coordinates<'py>(xyz: &Bound<'py, PyAny>) -> PyResult<PyReadonlyArray2<'py, f64>> {
    let shape_error = || input("xyz must be an array of shape (n, 3)");
    let a = float64::<Ix2>(xyz).ok_or_else(shape_error)?;
    if a.shape()[1] != 3 {
        return Err(shape_error());
    }
    Ok(a)
}

/// The rows `p` of a C-ordered `(n, 3)` array into the columns `x`, `y`, `z`.
fn deinterleave(p: &[f64], x: &mut [f64], y: &mut [f64], z: &mut [f64]) {
    for (((p, x), y), z) in p.chunks_exact(3).zip(x).zip(y).zip(z) {
        *x = p[0];
        *y = p[1];
        *z = p[2];
    }
}

/// The three columns of an `(n, 3)` array.
fn columns(v: numpy::ndarray::ArrayView2<'_, f64>) -> [Vec<f64>; 3] {
    let n = v.nrows();
    match v.as_slice() {
        // C order: the rows one after the other.
        Some(rows) => {
            let (mut x, mut y, mut z) = (filled(n, 0.0), filled(n, 0.0), filled(n, 0.0));
            deinterleave(rows, &mut x, &mut y, &mut z);
            [x, y, z]
        }
        // Fortran order (each column contiguous: copied whole), or any strides.
        None => [0, 1, 2].map(|i| {
            let col = v.column(i);
            match col.as_slice() {
                Some(s) => {
                    let mut c = room(n);
                    c.extend_from_slice(s);
                    c
                }
                None => collected(n, col.iter().copied()),
            }
        }),
    }
}

/// The point cloud of arrays: `xyz` (n, 3), `classes` (n codes of `classes_map`; None: all
/// [`Class::Other`]), `spaces` (n integers, negative for no space: indices into `labels` when
/// it is given, else the labels themselves).
pub fn cloud<'py>(
    xyz: &Bound<'py, PyAny>,
    classes: Option<&Bound<'py, PyAny>>,
    spaces: Option<&Bound<'py, PyAny>>,
    labels: Option<&[Label]>,
    classes_map: &ClassMap,
) -> PyResult<PointCloud> {
    let a = coordinates(xyz)?;
    let v = a.as_array();
    let n = v.nrows();
    let [x, y, z] = columns(v);
    let mut c = PointCloud {
        x,
        y,
        z,
        ..Default::default()
    };
    match classes {
        // No classes: every point is "other" (an unlabelled scan, to be segmented).
        None => c.class = filled(n, Class::Other),
        Some(classes) => {
            let v = Classes { map: classes_map };
            (c.class, c.unknown_codes) = visit_ints(classes, "classes", n, v)?;
        }
    }
    // Each label's id in the cloud's table (a label given twice is one space).
    let ids: Option<Vec<u32>> =
        labels.map(|l| l.iter().map(|l| c.labels.intern(l.clone())).collect());
    c.space = match spaces {
        None => filled(n, NO_SPACE),
        Some(s) => {
            let v = Spaces {
                labels: &mut c.labels,
                ids: ids.as_deref(),
            };
            visit_ints(s, "spaces", n, v)?.map_err(|k| {
                let len = labels.map_or(0, |l| l.len());
                input(format!("spaces: {k} is not an index into the {len} labels"))
            })?
        }
    };
    Ok(c)
}

/// `Cloud.xyz`: the columns one after the other in one new buffer, handed to numpy as it is
/// and shaped `(n, 3)` in Fortran order.
pub fn xyz<'py>(py: Python<'py>, c: &PointCloud) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
    let v = py.detach(|| {
        let mut v = room(3 * c.len());
        for col in [&c.x, &c.y, &c.z] {
            v.extend_from_slice(col);
        }
        v
    });
    PyArray1::from_vec(py, v)
        .reshape_with_order([c.len(), 3], numpy::npyffi::NPY_ORDER::NPY_FORTRANORDER)
}

/// The code of each class in `Cloud.classes` ([`crate::arrays::CODES`]), by discriminant.
fn code_table() -> [u8; Class::ALL.len()] {
    let mut t = [OTHER; Class::ALL.len()];
    for c in Class::ALL {
        t[c as usize] = crate::arrays::code_of(c);
    }
    t
}

/// `Cloud.classes` and `Synthetic.truth`: each class's code.
pub fn class_codes<'py>(py: Python<'py>, classes: &[Class]) -> Bound<'py, PyArray1<u8>> {
    let t = code_table();
    let v = py.detach(|| collected(classes.len(), classes.iter().map(|&c| t[c as usize])));
    PyArray1::from_vec(py, v)
}

/// `Cloud.spaces`: each point's label index, -1 for none.
pub fn space_indices<'py>(py: Python<'py>, spaces: &[u32]) -> Bound<'py, PyArray1<i64>> {
    let v = py.detach(|| {
        let s = spaces.iter();
        collected(
            spaces.len(),
            s.map(|&s| if s == NO_SPACE { -1 } else { s as i64 }),
        )
    });
    PyArray1::from_vec(py, v)
}
