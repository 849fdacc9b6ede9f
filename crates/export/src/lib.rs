//! Writers for a [`spacewise_model::Model`]: the SVG floor plan ([`svg`]); and [`atomic`], which
//! every file writer of the project goes through so that no output is ever half written.

pub mod atomic;
pub mod svg;
