//! Walls as global parameters (thesis 5.2, as Revit has them): moving a wall moves the rooms
//! it bounds.
//!
//! A `model.json` holds rooms and walls side by side. This crate ties them by a
//! [`Topology`] derived from the geometry (each room edge on a wall's face, wall ends at
//! junctions on other walls' axes, openings on walls by offset), applies edits to walls
//! ([`apply`] with [`Op`]s: move, thickness, height, remove, split, align) and derives the
//! rest again, so that every invariant of [`check`] holds after each one; [`regularise`] puts
//! measured walls onto a short catalogue of types, one line per wall and square corners,
//! within named tolerances ([`Regularise`]).
//!
//! No I/O: the binary's `spacewise edit` reads and writes the files.

pub mod check;
pub mod line;
pub mod ops;
pub mod regularise;
pub mod topology;

pub use ops::{apply, parse_ops, Edited, Op};
pub use regularise::{regularise, Regularise, Regularised};
pub use topology::Topology;

/// Why an edit was not made.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum EditError {
    /// A line of an edit file that is not an operation.
    #[error("edit file line {line} ({text:?}): {reason}")]
    Parse {
        line: usize,
        text: String,
        reason: String,
    },
    /// An operation that names an unknown wall, cannot be done, or would break an invariant.
    #[error("{op}: {reason}")]
    Refused { op: String, reason: String },
}
