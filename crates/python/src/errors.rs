//! The exceptions: one `SpacewiseError` base, a subclass per kind of failure, each carrying the
//! library's message (which names the file, and the line or record, where there is one).

use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;

create_exception!(
    spacewise,
    SpacewiseError,
    PyException,
    "Every error of spacewise: the library's message, naming the file where there is one."
);
create_exception!(
    spacewise,
    ReadError,
    SpacewiseError,
    "A cloud, adjacency or model file could not be read (the message names the file and the line or record)."
);
create_exception!(
    spacewise,
    InputError,
    SpacewiseError,
    "Arrays or arguments that cannot be used: wrong shape, length or type, unknown class or preset."
);
create_exception!(
    spacewise,
    ConfigError,
    SpacewiseError,
    "A configuration key or value the pipeline does not accept (the message names the key and the range)."
);
create_exception!(
    spacewise,
    ReconstructError,
    SpacewiseError,
    "No model could be made from the points (no wall points, no labelled spaces, storeys not told apart, ...)."
);
create_exception!(
    spacewise,
    ModelError,
    SpacewiseError,
    "A model.json that is not a spacewise model, or holds what no building has (the message names the place)."
);
create_exception!(
    spacewise,
    EditError,
    SpacewiseError,
    "An edit that cannot be made: an operation that is not one, names an unknown wall, cannot be done or would break an invariant of the model (the message names the operation)."
);
create_exception!(
    spacewise,
    WriteError,
    SpacewiseError,
    "An output file could not be written (the message names it)."
);

/// Adds the exception classes to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("SpacewiseError", py.get_type::<SpacewiseError>())?;
    m.add("ReadError", py.get_type::<ReadError>())?;
    m.add("InputError", py.get_type::<InputError>())?;
    m.add("ConfigError", py.get_type::<ConfigError>())?;
    m.add("ReconstructError", py.get_type::<ReconstructError>())?;
    m.add("ModelError", py.get_type::<ModelError>())?;
    m.add("EditError", py.get_type::<EditError>())?;
    m.add("WriteError", py.get_type::<WriteError>())?;
    Ok(())
}

/// An [`InputError`] with `message`.
pub fn input(message: impl std::fmt::Display) -> PyErr {
    InputError::new_err(message.to_string())
}

/// A [`ReadError`] of a library error (its message names the file).
pub fn read(e: impl std::fmt::Display) -> PyErr {
    ReadError::new_err(e.to_string())
}

/// A [`WriteError`] of a library error (its message names the file).
pub fn write(e: impl std::fmt::Display) -> PyErr {
    WriteError::new_err(e.to_string())
}
