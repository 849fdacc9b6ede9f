//! Writers for a [`spacewise_model::Model`]: IFC4 ([`ifc`], over the small STEP writer
//! [`step`]), binary glTF ([`glb`]), the SVG floor plan ([`svg`]), each through [`sanitize`] so
//! that no file holds a NaN or a degenerate element; and [`outputs`], the transaction every
//! command's files go through, so that an output folder holds a run's whole set or the one
//! before it, never a mixture and never half a file.

pub mod glb;
pub mod ifc;
pub mod outputs;
pub mod sanitize;
#[cfg(test)]
#[path = "../../../tests/scratch/mod.rs"]
pub(crate) mod scratch;
pub mod step;
pub mod svg;
