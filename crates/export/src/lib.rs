//! Writers for a [`spacewise_model::Model`]: IFC4 ([`ifc`], over the small STEP writer
//! [`step`]), binary glTF ([`glb`]), the SVG floor plan ([`svg`]), each through [`sanitize`] so
//! that no file holds a NaN or a degenerate element; and [`atomic`], which every file writer of
//! the project goes through so that no output is ever half written.

pub mod atomic;
pub mod glb;
pub mod ifc;
pub mod sanitize;
pub mod step;
pub mod svg;
