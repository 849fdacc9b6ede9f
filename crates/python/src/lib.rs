//! `import spacewise`: the library crates as a Python extension module (PyO3, abi3).
//!
//! No logic of its own: each function converts Python values (numpy arrays, lists, mappings)
//! into the library's types, calls the same functions the `spacewise` binary calls
//! (`spacewise_cloud::sources::read_many`, `spacewise_pipeline::reconstruct_building_with`,
//! `spacewise_export`'s writers, `spacewise_synth`, `spacewise_eval`), and converts the results
//! back, so a model made here is the binary's byte for byte. The GIL is released while the
//! library works. Errors are the library's messages as exceptions of the `SpacewiseError`
//! hierarchy ([`errors`]).
//!
//! - [`cloud`]: `read` (a file, several, or a folder) and `Cloud` (its columns as numpy views);
//! - [`points`]: numpy arrays read in place as the library's `Points`, a cloud's columns as views;
//! - [`arrays`]: labels, adjacency and class maps into the library's types;
//! - [`reconstruct`]: `reconstruct` and its configuration;
//! - [`model`]: `Model` and its typed elements, `model.json`, IFC, glTF, SVG;
//! - [`edit`]: `Model.edit`, its typed shorthands and `Model.regularise` (`spacewise_edit`);
//! - [`scores`]: `synth` and `evaluate`.

mod arrays;
mod cloud;
mod edit;
mod errors;
mod model;
mod points;
mod reconstruct;
mod scores;

use pyo3::prelude::*;

/// The native module `spacewise._spacewise`, re-exported by `spacewise/__init__.py`.
#[pymodule]
fn _spacewise(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    m.add_function(wrap_pyfunction!(cloud::read, m)?)?;
    m.add_function(wrap_pyfunction!(cloud::read_adjacency, m)?)?;
    m.add_function(wrap_pyfunction!(reconstruct::reconstruct, m)?)?;
    m.add_function(wrap_pyfunction!(reconstruct::config_toml, m)?)?;
    m.add_function(wrap_pyfunction!(scores::synth, m)?)?;
    m.add_function(wrap_pyfunction!(scores::evaluate, m)?)?;
    m.add_class::<cloud::Cloud>()?;
    m.add_class::<model::Model>()?;
    m.add_class::<model::Space>()?;
    m.add_class::<model::Wall>()?;
    m.add_class::<model::Opening>()?;
    m.add_class::<model::Storey>()?;
    m.add_class::<model::Slab>()?;
    m.add_class::<scores::Synthetic>()?;
    m.add("CLASS_CODES", arrays::class_codes(m.py())?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
