//! Python values into the library's types: numpy arrays into a [`PointCloud`], labels,
//! adjacency (pairs or a square matrix) and class maps.
//!
//! Arrays of a dtype the library stores (`float64` coordinates; any integer dtype for classes
//! and spaces) are read in place through numpy's buffer, without an intermediate copy; other
//! dtypes and lists are converted once by `numpy.asarray`. The points are then laid into the
//! cloud's columns (`PointCloud` holds `x`, `y`, `z` apart; an `(n, 3)` array holds them
//! interleaved), which is the one copy the pipeline's input needs.

use crate::errors::input;
use numpy::{PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString, PyTuple};
use spacewise_cloud::{Adjacency, Class, ClassMap, PointCloud, NO_SPACE};
use spacewise_model::Label;

/// The class codes of `Cloud.classes` and the default of `reconstruct`: the thesis's four
/// (Table 3.1: 0 ceiling, 1 floor, 2 furniture, 3 wall), then the classes it does not name.
pub const CODES: [(Class, u8); 8] = [
    (Class::Ceiling, 0),
    (Class::Floor, 1),
    (Class::Clutter, 2),
    (Class::Wall, 3),
    (Class::Door, 4),
    (Class::Window, 5),
    (Class::Beam, 6),
    (Class::Column, 7),
];

/// The code of [`Class::Other`] (a code no map knows) in `Cloud.classes`.
pub const OTHER: u8 = 255;

/// The code of `class` in `Cloud.classes`.
pub fn code_of(class: Class) -> u8 {
    CODES
        .iter()
        .find(|(c, _)| *c == class)
        .map_or(OTHER, |(_, k)| *k)
}

/// [`CODES`] as a class map.
fn codes_map() -> ClassMap {
    let spec: Vec<String> = CODES
        .iter()
        .map(|(c, k)| format!("{}={k}", c.name()))
        .collect();
    ClassMap::parse(&spec.join(",")).expect("the codes name a wall")
}

/// `spacewise.CLASS_CODES`: class name to code.
pub fn class_codes(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    for (c, k) in CODES {
        d.set_item(c.name(), k)?;
    }
    d.set_item(Class::Other.name(), OTHER)?;
    Ok(d)
}

/// A class map: `None` is `default`; a string as the binary's `--classes`
/// (`wall=3,floor=1,...`); a mapping of class names to a code or a list of codes.
pub fn class_map(spec: Option<&Bound<'_, PyAny>>, default: fn() -> ClassMap) -> PyResult<ClassMap> {
    let Some(spec) = spec.filter(|s| !s.is_none()) else {
        return Ok(default());
    };
    let text = if let Ok(s) = spec.cast::<PyString>() {
        s.to_string()
    } else if let Ok(d) = spec.cast::<PyDict>() {
        let mut parts = Vec::new();
        for (name, codes) in d.iter() {
            let name: String = name
                .extract()
                .map_err(|_| input("class map: class names must be strings"))?;
            let codes: Vec<i64> = match codes.extract::<i64>() {
                Ok(c) => vec![c],
                Err(_) => codes.extract().map_err(|_| {
                    input(format!(
                        "class map: the code of {name} must be an integer or a list of integers"
                    ))
                })?,
            };
            parts.extend(codes.iter().map(|c| format!("{name}={c}")));
        }
        parts.join(",")
    } else {
        return Err(input(
            "class map: give a string (wall=3,floor=1,ceiling=0,clutter=2) or a dict of class names to codes",
        ));
    };
    ClassMap::parse(&text).map_err(|e| input(format!("class map: {e}")))
}

/// The class map of `reconstruct`'s arrays by default: [`CODES`].
pub fn array_codes() -> ClassMap {
    codes_map()
}

/// A space label from Python: an `int` or a `str`.
pub fn label(obj: &Bound<'_, PyAny>) -> PyResult<Label> {
    if let Ok(s) = obj.cast::<PyString>() {
        return Ok(Label::Text(s.to_string()));
    }
    obj.extract::<i64>()
        .map(Label::Int)
        .map_err(|_| input(format!("a space label must be an int or a str, not {obj}")))
}

/// A space label as Python: an `int` or a `str`.
pub fn label_py<'py>(py: Python<'py>, l: &Label) -> PyResult<Bound<'py, PyAny>> {
    Ok(match l {
        Label::Int(v) => v.into_pyobject(py)?.into_any(),
        Label::Text(s) => PyString::new(py, s).into_any(),
    })
}

/// `numpy.asarray(obj, dtype)`.
fn asarray<'py>(obj: &Bound<'py, PyAny>, dtype: &str) -> PyResult<Bound<'py, PyAny>> {
    obj.py()
        .import("numpy")?
        .call_method1("asarray", (obj, dtype))
}

/// Calls `f` with each value of the one-dimensional integer array `obj` (`what` names it in
/// errors), which must have `n` values. Integer dtypes are read in place; floats must hold
/// whole numbers; lists go through numpy.
fn for_each_int<'py, F: FnMut(i64) -> PyResult<()>>(
    obj: &Bound<'py, PyAny>,
    what: &str,
    n: usize,
    f: &mut F,
) -> PyResult<()> {
    let check = |len: usize| {
        if len == n {
            Ok(())
        } else {
            Err(input(format!("{what} has {len} values for {n} points")))
        }
    };
    macro_rules! in_place {
        ($($t:ty),*) => {$(
            if let Ok(a) = obj.extract::<PyReadonlyArray1<'py, $t>>() {
                check(a.len())?;
                match a.as_slice() {
                    Ok(s) => s.iter().try_for_each(|&v| f(v as i64))?,
                    Err(_) => a.as_array().iter().try_for_each(|&v| f(v as i64))?,
                }
                return Ok(());
            }
        )*};
    }
    in_place!(i64, i32, i16, i8, u8, u16, u32);
    if let Ok(a) = obj.extract::<PyReadonlyArray1<'py, u64>>() {
        check(a.len())?;
        for &v in a.as_array().iter() {
            f(i64::try_from(v).map_err(|_| input(format!("{what}: {v} is too large")))?)?;
        }
        return Ok(());
    }
    if let Ok(a) = obj.extract::<PyReadonlyArray1<'py, f64>>() {
        check(a.len())?;
        for &v in a.as_array().iter() {
            if v.fract() != 0.0 || !v.is_finite() || v.abs() > 9e15 {
                return Err(input(format!("{what}: {v} is not an integer")));
            }
            f(v as i64)?;
        }
        return Ok(());
    }
    let a = asarray(obj, "float64").map_err(|_| {
        input(format!(
            "{what} must be a one-dimensional array of integers"
        ))
    })?;
    match a.extract::<PyReadonlyArray1<'py, f64>>() {
        Ok(_) => for_each_int(&a, what, n, f),
        Err(_) => Err(input(format!(
            "{what} must be a one-dimensional array of integers"
        ))),
    }
}

/// The `(n, 3)` float64 view of `xyz` (converted by numpy if it has another dtype).
fn coordinates<'py>(xyz: &Bound<'py, PyAny>) -> PyResult<PyReadonlyArray2<'py, f64>> {
    let shape_error = || input("xyz must be an array of shape (n, 3)");
    let a = match xyz.extract::<PyReadonlyArray2<'py, f64>>() {
        Ok(a) => a,
        Err(_) => asarray(xyz, "float64")
            .map_err(|_| shape_error())?
            .extract::<PyReadonlyArray2<'py, f64>>()
            .map_err(|_| shape_error())?,
    };
    if a.shape()[1] != 3 {
        return Err(shape_error());
    }
    Ok(a)
}

/// The point cloud of arrays: `xyz` (n, 3), `classes` (n codes of `classes_map`; None: all
/// [`Class::Other`]), `spaces` (n
/// integers, negative for no space: indices into `labels` when it is given, else the labels
/// themselves).
pub fn cloud<'py>(
    xyz: &Bound<'py, PyAny>,
    classes: Option<&Bound<'py, PyAny>>,
    spaces: Option<&Bound<'py, PyAny>>,
    labels: Option<&Bound<'py, PyAny>>,
    classes_map: &ClassMap,
) -> PyResult<PointCloud> {
    let a = coordinates(xyz)?;
    let v = a.as_array();
    let n = v.shape()[0];
    let mut c = PointCloud::default();
    c.x.reserve_exact(n);
    c.y.reserve_exact(n);
    c.z.reserve_exact(n);
    match v.as_slice() {
        // C order, the usual layout: the rows one after the other.
        Some(flat) => {
            for p in flat.chunks_exact(3) {
                c.x.push(p[0]);
                c.y.push(p[1]);
                c.z.push(p[2]);
            }
        }
        None => {
            c.x.extend(v.column(0).iter());
            c.y.extend(v.column(1).iter());
            c.z.extend(v.column(2).iter());
        }
    }
    c.class.reserve_exact(n);
    let mut unknown = std::collections::BTreeMap::<i64, usize>::new();
    match classes {
        // No classes: every point is "other" (an unlabelled scan, to be segmented).
        None => c.class.resize(n, Class::Other),
        Some(classes) => {
            // The class of each small code looked up once (a segmentation's codes are few).
            let small: Vec<(Class, bool)> = (0..256)
                .map(|k| (classes_map.class_of_code(k), classes_map.knows(k)))
                .collect();
            for_each_int(classes, "classes", n, &mut |k| {
                let (class, known) = match small.get(k as usize) {
                    Some(&v) if k >= 0 => v,
                    _ => (classes_map.class_of_code(k), classes_map.knows(k)),
                };
                if !known {
                    *unknown.entry(k).or_insert(0) += 1;
                }
                c.class.push(class);
                Ok(())
            })?
        }
    }
    c.unknown_codes = unknown
        .into_iter()
        .map(|(k, v)| (k.to_string(), v))
        .collect();
    let given: Option<Vec<Label>> = labels
        .filter(|l| !l.is_none())
        .map(|l| l.try_iter()?.map(|x| label(&x?)).collect::<PyResult<_>>())
        .transpose()?;
    // Each label's id in the cloud's table (a label given twice is one space).
    let ids: Vec<u32> = given
        .iter()
        .flatten()
        .map(|l| c.labels.intern(l.clone()))
        .collect();
    c.space.reserve_exact(n);
    match spaces.filter(|s| !s.is_none()) {
        None => c.space.resize(n, NO_SPACE),
        Some(s) => {
            // The label of the previous point again is the usual case (points come by room).
            let mut last: Option<(i64, u32)> = None;
            for_each_int(s, "spaces", n, &mut |k| {
                let i = match (&given, k) {
                    (_, k) if k < 0 => NO_SPACE,
                    (Some(list), k) => {
                        if k as usize >= list.len() {
                            return Err(input(format!(
                                "spaces: {k} is not an index into the {} labels",
                                list.len()
                            )));
                        }
                        ids[k as usize]
                    }
                    (None, k) => match last {
                        Some((l, i)) if l == k => i,
                        _ => {
                            let i = c.labels.intern(Label::Int(k));
                            last = Some((k, i));
                            i
                        }
                    },
                };
                c.space.push(i);
                Ok(())
            })?
        }
    }
    Ok(c)
}

/// The adjacency of `reconstruct`: a list of label pairs, or a square matrix (nonzero entries
/// adjacent) whose rows and columns are `labels` (those of the spaces array when `None`:
/// its distinct non-negative values, ascending).
pub fn adjacency(
    obj: &Bound<'_, PyAny>,
    labels: Option<&[Label]>,
    cloud: &PointCloud,
) -> PyResult<Adjacency> {
    let mut adj = Adjacency::default();
    let pairs = obj.extract::<Vec<(Bound<'_, PyAny>, Bound<'_, PyAny>)>>();
    let square = obj
        .extract::<PyReadonlyArray2<'_, f64>>()
        .or_else(|_| asarray(obj, "float64")?.extract::<PyReadonlyArray2<'_, f64>>());
    let is_matrix = square
        .as_ref()
        .is_ok_and(|m| m.shape()[0] == m.shape()[1] && m.shape()[0] != 2);
    match (pairs, square) {
        (Ok(pairs), _) if !is_matrix => {
            for (a, b) in pairs {
                adj.add(label(&a)?, label(&b)?);
            }
        }
        (_, Ok(m)) => {
            let m = m.as_array();
            let (rows, cols) = (m.shape()[0], m.shape()[1]);
            if rows != cols {
                return Err(input(format!(
                    "adjacency: the matrix is not square ({rows} x {cols})"
                )));
            }
            let names: Vec<Label> = match labels {
                Some(l) => l.to_vec(),
                None => {
                    let mut l: Vec<Label> = cloud.labels.iter().cloned().collect();
                    l.sort();
                    l
                }
            };
            if names.len() != rows {
                return Err(input(format!(
                    "adjacency: the matrix has {rows} rows for {} space labels",
                    names.len()
                )));
            }
            for i in 0..rows {
                for j in i + 1..rows {
                    if m[[i, j]] != 0.0 || m[[j, i]] != 0.0 {
                        adj.add(names[i].clone(), names[j].clone());
                    }
                }
            }
        }
        _ => {
            return Err(input(
                "adjacency must be a list of label pairs or a square matrix",
            ))
        }
    }
    Ok(adj)
}

/// A list of the cloud's space labels as Python values.
pub fn labels_list<'py>(py: Python<'py>, labels: &[Label]) -> PyResult<Bound<'py, PyList>> {
    let items = labels
        .iter()
        .map(|l| label_py(py, l))
        .collect::<PyResult<Vec<_>>>()?;
    PyList::new(py, items)
}

/// Label pairs (adjacency) as a Python list of `(a, b)` tuples.
pub fn pair_list<'py, 'a>(
    py: Python<'py>,
    pairs: impl IntoIterator<Item = &'a [Label; 2]>,
) -> PyResult<Bound<'py, PyList>> {
    let items = pairs
        .into_iter()
        .map(|[a, b]| PyTuple::new(py, [label_py(py, a)?, label_py(py, b)?]))
        .collect::<PyResult<Vec<_>>>()?;
    PyList::new(py, items)
}
