//! `Model.edit`, its typed shorthands (`move_wall`, ...) and `Model.regularise`: walls as
//! global parameters through `spacewise_edit::apply` and `spacewise_edit::regularise`, as
//! `spacewise edit` runs them (the tolerances of the preset's `[regularise]`), the result
//! written as the binary writes it ([`Model::written`]).

use crate::errors::EditError;
use crate::model::Model;
use crate::reconstruct::build_config;
use pyo3::prelude::*;
use pyo3::types::PyString;
use spacewise_edit::Op;

/// The operations of `ops`: one string of lines as an edit file has them (`move W3:0.30`,
/// `# comments`), or a sequence of such lines, one operation each.
pub fn parse(ops: &Bound<'_, PyAny>) -> PyResult<Vec<Op>> {
    let refused = |e: spacewise_edit::EditError| EditError::new_err(e.to_string());
    if let Ok(text) = ops.cast::<PyString>() {
        return spacewise_edit::parse_ops(&text.to_cow()?).map_err(refused);
    }
    let mut out = Vec::new();
    for (k, line) in ops.try_iter()?.enumerate() {
        let line = line?;
        let line = line.cast::<PyString>().map_err(|_| {
            EditError::new_err(format!(
                "operation {k}: give a string such as \"move W3:0.30\""
            ))
        })?;
        match spacewise_edit::parse_ops(&line.to_cow()?) {
            Ok(ops) => out.extend(ops),
            Err(spacewise_edit::EditError::Parse { text, reason, .. }) => {
                return Err(EditError::new_err(format!(
                    "operation {k} ({text:?}): {reason}"
                )))
            }
            Err(e) => return Err(refused(e)),
        }
    }
    Ok(out)
}

/// `model` with `ops` applied in order (the first that cannot be done raises `EditError`
/// naming it, and nothing is changed); then regularised when `regularise` is set. The new
/// model keeps `model`'s warnings; its `notes` say what the operations did besides (openings
/// removed with their wall, invariants the given model already broke) and what the
/// regularisation changed.
pub fn apply(
    py: Python<'_>,
    model: &Model,
    ops: &[Op],
    regularise: bool,
    preset: &str,
    config: Option<&Bound<'_, PyAny>>,
) -> PyResult<Model> {
    let cfg = build_config(preset, config)?;
    let refused = |e: spacewise_edit::EditError| EditError::new_err(e.to_string());
    let (edited, notes) = py
        .detach(|| {
            let e = spacewise_edit::apply(&model.inner, ops, cfg.regularise.bind_tolerance)?;
            let mut notes = e.notes;
            let given = e.given.iter();
            notes.extend(given.map(|v| format!("the model as given: {}", v.message)));
            let mut m = e.model;
            if regularise {
                let r = spacewise_edit::regularise(&m, &cfg.regularise)?;
                notes.extend(r.changes.iter().map(|c| format!("regularised: {c}")));
                m = r.model;
            }
            Ok((m, notes))
        })
        .map_err(refused)?;
    let mut out = py.detach(|| Model::written(&edited, model.warnings.clone()))?;
    out.notes = notes;
    Ok(out)
}
