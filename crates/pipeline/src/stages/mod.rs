//! The stages of the thesis's Figure 3.1, one module each, in the order they run.

pub mod adjust;
pub mod characteristics;
pub mod columns;
pub mod cuts;
pub mod directions;
pub mod elevation;
pub mod face;
pub mod fill;
pub mod merge;
pub mod openings;
pub mod orientation;
pub mod overlaps;
pub mod params;
pub mod placement;
pub mod primary;
pub mod refine;
pub mod reliability;
