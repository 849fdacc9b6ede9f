//! The points between numpy and the library: arrays read in place as the pipeline's
//! [`Points`], and a `Cloud`'s columns handed to numpy as views.
//!
//! - into the library ([`arrays`]): an `(n, 3)` float64 array whose columns are each
//!   contiguous (Fortran order, as `Cloud.xyz` is) is read in place, not copied; a C-ordered
//!   one is de-interleaved into three columns (one pass), other strides column by column.
//!   Contiguous integer arrays of classes and spaces are read in place too: classes that are
//!   a `Cloud.classes` (its memory, read with the default `CLASS_CODES`) are that cloud's
//!   class column, not copied; other classes are looked up in a 256-entry table per point
//!   into a column of one byte a point (3 MB for 3 M points); spaces are either the cloud's
//!   space column as they are (int32 indices into the `labels` given, -1 for none: what
//!   `Cloud.spaces` gives) or interned into one (a dense table for labels below 65 536, the
//!   hash table for the others; 4 bytes a point). Other
//!   dtypes and lists are converted by numpy first. The arrays are held for the call (kept
//!   alive); the pipeline reads them with the GIL released, so another thread that writes
//!   them meanwhile races with it, as with any numpy function that releases the GIL.
//! - out of the library: `Cloud.xyz` is a read-only `(n, 3)` Fortran-ordered view of the
//!   cloud's coordinates, kept as one buffer of x, then y, then z ([`into_block`], made at the
//!   first access of a read cloud; [`block`] for a cloud of arrays); `spaces` an int32 view
//!   of its space column; `classes` a uint8 view of codes the cloud keeps, made at the first
//!   access ([`class_codes`], through a table: the library's class numbering is not
//!   `CLASS_CODES`').

use crate::arrays::{float64, OTHER};
use crate::cloud::Cloud;
use crate::errors::input;
use numpy::ndarray::{ArrayView, ArrayView2, Axis, Ix1, Ix2};
use numpy::{PyArray, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use spacewise_cloud::{Class, ClassMap, Labels, Points, NO_SPACE};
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
    populate(&v);
    v
}

/// The pages of `v`'s spare capacity populated at once (see [`room`]).
fn populate<T>(v: &Vec<T>) {
    #[cfg(target_os = "linux")]
    {
        const PAGE: usize = 4096;
        let start = v.as_ptr() as usize + v.len() * std::mem::size_of::<T>();
        let end = v.as_ptr() as usize + v.capacity() * std::mem::size_of::<T>();
        let (a, b) = (start.next_multiple_of(PAGE), end / PAGE * PAGE);
        if b > a && b - a >= 1 << 20 {
            // SAFETY: whole pages inside the vector's own allocation; populating pages (as a
            // write would fault them in) changes no contents, and the call's result only
            // says whether it did.
            unsafe { libc::madvise(a as *mut libc::c_void, b - a, libc::MADV_POPULATE_WRITE) };
        }
    }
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

/// `classes` read in place: the class column of the `Cloud` whose `classes` they are (the
/// whole of its codes, its base that cloud), when they are read with `CLASS_CODES` (`map`);
/// with the count of code 255 (`Class::Other`, unknown to that map). The cloud is borrowed
/// for as long as the classes are read. `None` otherwise: then they go through the table.
fn classes_of_cloud<'py>(
    classes: &Bound<'py, PyAny>,
    n: usize,
    map: &ClassMap,
) -> Option<(PyRef<'py, Cloud>, usize)> {
    let a = classes.extract::<PyReadonlyArray1<'py, u8>>().ok()?;
    let s = a.as_slice().ok()?;
    if s.len() != n || *map != crate::arrays::array_codes() {
        return None;
    }
    let cloud = classes.getattr("base").ok()?.cast_into::<Cloud>().ok()?;
    let cloud = cloud.try_borrow().ok()?;
    let other = cloud.classes_of(s)?;
    Some((cloud, other))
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

/// The three columns of an `(n, 3)` array where each is contiguous (Fortran order, as
/// `Cloud.xyz` is, or any array whose rows are 8 bytes apart), in place.
fn columns_in_place<'a>(v: ArrayView2<'a, f64>) -> Option<[&'a [f64]; 3]> {
    let [x, y, z] = [0, 1, 2].map(|i| v.index_axis_move(Axis(1), i).to_slice());
    Some([x?, y?, z?])
}

/// The three columns of an `(n, 3)` array, copied.
fn columns(v: ArrayView2<'_, f64>) -> [Vec<f64>; 3] {
    let n = v.nrows();
    match v.as_slice() {
        // C order: the rows one after the other.
        Some(rows) => {
            let (mut x, mut y, mut z) = (filled(n, 0.0), filled(n, 0.0), filled(n, 0.0));
            deinterleave(rows, &mut x, &mut y, &mut z);
            [x, y, z]
        }
        // Any strides.
        None => [0, 1, 2].map(|i| collected(n, v.column(i).iter().copied())),
    }
}

/// `spaces` read in place as the cloud's space column: an int32 array, contiguous, of indices
/// into `labels` (given, each label once, so that index k is label id k) or -1, which is
/// [`NO_SPACE`] read as a `u32` (as `Cloud.spaces` gives them). `None` when they are not
/// (another dtype, another negative value, an index past the labels): then they are interned.
fn spaces_in_place<'py>(
    spaces: &Bound<'py, PyAny>,
    ids: Option<&[u32]>,
    n: usize,
) -> Option<PyReadonlyArray1<'py, i32>> {
    let ids = ids?;
    if ids.iter().enumerate().any(|(k, &i)| i as usize != k) {
        return None;
    }
    let a = spaces.extract::<PyReadonlyArray1<'py, i32>>().ok()?;
    let s = a.as_slice().ok()?;
    let len = ids.len() as u32;
    let ok = s.len() == n
        && s.iter()
            .fold(true, |ok, &k| ok & ((k == -1) | ((k as u32) < len)));
    ok.then_some(a)
}

/// An int32 column as the `u32` it is in memory (-1 is [`NO_SPACE`]).
fn as_u32(s: &[i32]) -> &[u32] {
    // SAFETY: i32 and u32 have one size and alignment, and every bit pattern is a value of both.
    unsafe { std::slice::from_raw_parts(s.as_ptr().cast::<u32>(), s.len()) }
}

/// A cloud of numpy arrays as the pipeline reads it ([`Arrays::view`]): the caller's
/// coordinates in place when each column is contiguous (else copied into columns), the
/// classes in place when they are a `Cloud.classes` (else through a table, one byte a point),
/// the spaces in place when they are `Cloud.spaces` with its labels (else interned into a
/// column). The arrays are held (and kept alive) for as long as this lives.
pub struct Arrays<'py> {
    xyz: PyReadonlyArray2<'py, f64>,
    own_xyz: Option<[Vec<f64>; 3]>,
    /// The cloud whose class column the classes are, borrowed.
    class_of: Option<PyRef<'py, Cloud>>,
    class: Vec<Class>,
    unknown_codes: BTreeMap<String, usize>,
    spaces: Option<PyReadonlyArray1<'py, i32>>,
    own_space: Vec<u32>,
    labels: Labels,
    warnings: Vec<String>,
}

impl Arrays<'_> {
    /// The points, borrowed: what the pipeline reads.
    pub fn view(&self) -> Points<'_> {
        let [x, y, z] = match &self.own_xyz {
            Some([x, y, z]) => [&x[..], &y[..], &z[..]],
            None => columns_in_place(self.xyz.as_array()).expect("checked when made"),
        };
        let space = match &self.spaces {
            Some(s) => as_u32(s.as_slice().expect("checked when made")),
            None => &self.own_space,
        };
        let class = match &self.class_of {
            Some(c) => c.class_column(),
            None => &self.class,
        };
        Points {
            x,
            y,
            z,
            class,
            space,
            labels: &self.labels,
            unknown_codes: &self.unknown_codes,
            warnings: &self.warnings,
        }
    }
}

/// The points of arrays: `xyz` (n, 3), `classes` (n codes of `classes_map`; None: all
/// [`Class::Other`]), `spaces` (n integers, negative for no space: indices into `labels` when
/// it is given, else the labels themselves).
pub fn arrays<'py>(
    xyz: &Bound<'py, PyAny>,
    classes: Option<&Bound<'py, PyAny>>,
    spaces: Option<&Bound<'py, PyAny>>,
    labels: Option<&[Label]>,
    classes_map: &ClassMap,
) -> PyResult<Arrays<'py>> {
    let a = coordinates(xyz)?;
    let n = a.shape()[0];
    let own_xyz = match columns_in_place(a.as_array()) {
        Some(_) => None,
        None => Some(columns(a.as_array())),
    };
    let class_of = classes.and_then(|c| classes_of_cloud(c, n, classes_map));
    let (class, unknown_codes) = match (classes, &class_of) {
        // As the table would count them: code 255 is unknown to `CLASS_CODES`.
        (_, Some((_, other))) => {
            let unknown = (*other > 0).then(|| (OTHER.to_string(), *other));
            (Vec::new(), unknown.into_iter().collect())
        }
        // No classes: every point is "other" (an unlabelled scan, to be segmented).
        (None, None) => (filled(n, Class::Other), BTreeMap::new()),
        (Some(classes), None) => visit_ints(classes, "classes", n, Classes { map: classes_map })?,
    };
    // Each label's id in the cloud's table (a label given twice is one space).
    let mut table = Labels::default();
    let ids: Option<Vec<u32>> = labels.map(|l| l.iter().map(|l| table.intern(l.clone())).collect());
    let in_place = spaces.and_then(|s| spaces_in_place(s, ids.as_deref(), n));
    let own_space = match (spaces, &in_place) {
        (_, Some(_)) => Vec::new(),
        (None, None) => filled(n, NO_SPACE),
        (Some(s), None) => {
            let v = Spaces {
                labels: &mut table,
                ids: ids.as_deref(),
            };
            visit_ints(s, "spaces", n, v)?.map_err(|k| {
                let len = labels.map_or(0, |l| l.len());
                input(format!("spaces: {k} is not an index into the {len} labels"))
            })?
        }
    };
    Ok(Arrays {
        xyz: a,
        own_xyz,
        class_of: class_of.map(|(c, _)| c),
        class,
        unknown_codes,
        spaces: in_place,
        own_space,
        labels: table,
        warnings: Vec::new(),
    })
}

/// x, y and z of `p` one after the other in one new buffer (3n values): what `Cloud.xyz` is a
/// view of.
pub fn block(p: &Points) -> Vec<f64> {
    let mut v = room(3 * p.len());
    for col in [p.x, p.y, p.z] {
        v.extend_from_slice(col);
    }
    v
}

/// The columns `x`, `y`, `z` of a cloud made one buffer of 3n values (x, then y, then z), for
/// `Cloud.xyz` to be a view of: `x` grown in place to hold the others (a large allocation's
/// pages are moved by the kernel, not copied, where `realloc` can do that: glibc on Linux),
/// `y` and `z` copied after it and freed.
pub fn into_block(x: Vec<f64>, y: Vec<f64>, z: Vec<f64>) -> Vec<f64> {
    let n = x.len();
    let mut v = x;
    v.reserve_exact(2 * n);
    populate(&v);
    v.extend_from_slice(&y);
    drop(y);
    v.extend_from_slice(&z);
    v
}

/// A read-only numpy view of `data` (shape and strides of `view`), whose base is `owner`: the
/// array keeps `owner` alive, and cannot be written.
///
/// # Safety
/// `view` must borrow memory of `owner` that stays where it is, unchanged, as long as `owner`
/// lives.
pub unsafe fn view_of<'py, T: numpy::Element, D: numpy::ndarray::Dimension>(
    view: &ArrayView<'_, T, D>,
    owner: &Bound<'py, PyAny>,
) -> Bound<'py, PyArray<T, D>> {
    // SAFETY: as the caller promises.
    let a = unsafe { PyArray::borrow_from_array(view, owner.clone()) };
    // A new array no one else holds: its writable borrow cannot fail.
    if let Ok(w) = a.try_readwrite() {
        drop(w.make_nonwriteable());
    }
    a
}

/// The code of each class in `Cloud.classes` ([`crate::arrays::CODES`]), by discriminant.
fn code_table() -> [u8; Class::ALL.len()] {
    let mut t = [OTHER; Class::ALL.len()];
    for c in Class::ALL {
        t[c as usize] = crate::arrays::code_of(c);
    }
    t
}

/// `Cloud.classes` and `Synthetic.truth`: each class's code, and how many are [`OTHER`].
pub fn class_codes(classes: &[Class]) -> (Vec<u8>, usize) {
    let t = code_table();
    let v = collected(classes.len(), classes.iter().map(|&c| t[c as usize]));
    let other = v.iter().filter(|&&k| k == OTHER).count();
    (v, other)
}
