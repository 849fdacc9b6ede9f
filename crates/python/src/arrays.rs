//! Python values into the library's types: labels, adjacency (pairs or a square matrix) and
//! class maps (the points themselves are [`crate::points`]).

use crate::errors::input;
use numpy::ndarray::{Dimension, Ix2};
use numpy::{PyReadonlyArray, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString, PyTuple};
use spacewise_cloud::{Adjacency, Class, ClassMap, Labels};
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

/// The space labels of `reconstruct(labels=...)`: None, or a sequence of `int` and `str`.
pub fn labels(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Option<Vec<Label>>> {
    obj.filter(|l| !l.is_none())
        .map(|l| l.try_iter()?.map(|x| label(&x?)).collect())
        .transpose()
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

/// `obj` as a float64 array of `D` dimensions: read in place when it is one, else converted
/// by `numpy.asarray`; None when it cannot be.
pub fn float64<'py, D: Dimension>(obj: &Bound<'py, PyAny>) -> Option<PyReadonlyArray<'py, f64, D>> {
    obj.extract()
        .ok()
        .or_else(|| asarray(obj, "float64").ok()?.extract().ok())
}

/// The adjacency of `reconstruct`: a list of label pairs, or a square matrix (nonzero entries
/// adjacent) whose rows and columns are `labels` (those of the spaces array when `None`:
/// its distinct non-negative values, ascending).
pub fn adjacency(
    obj: &Bound<'_, PyAny>,
    labels: Option<&[Label]>,
    cloud_labels: &Labels,
) -> PyResult<Adjacency> {
    let mut adj = Adjacency::default();
    let pairs = obj.extract::<Vec<(Bound<'_, PyAny>, Bound<'_, PyAny>)>>();
    let square = float64::<Ix2>(obj);
    let is_matrix = square
        .as_ref()
        .is_some_and(|m| m.shape()[0] == m.shape()[1] && m.shape()[0] != 2);
    match (pairs, square) {
        (Ok(pairs), _) if !is_matrix => {
            for (a, b) in pairs {
                adj.add(label(&a)?, label(&b)?);
            }
        }
        (_, Some(m)) => {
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
                    let mut l: Vec<Label> = cloud_labels.iter().cloned().collect();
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
