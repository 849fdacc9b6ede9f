//! The stages of the thesis's Figure 3.1, one module each, in the order they run.

pub mod orientation;
pub mod characteristics;
pub mod primary;
pub mod placement;
pub mod reliability;
pub mod face;
pub mod adjust;
pub mod refine;
pub mod merge;
pub mod elevation;
pub mod params;
