//! The geometry of the building frame, one type or algorithm per module.
//!
//! The pipeline works in a frame whose origin sits near the data and whose x axis follows the
//! storey's main wall direction. Rooms whose walls follow that frame (or another dominant frame
//! of the storey) are rectilinear there: [`Rect`] and [`RectPoly`] are their fast, axis-aligned
//! types. Walls in any direction are lines of a [`Dir`], and rooms in general are [`LinePoly`]s,
//! polygons whose edges are lines, so that moving a wall is still changing one number.
//!
//! A crate of its own so that the reconstruction (`spacewise-pipeline`, which re-exports it
//! as `spacewise_pipeline::geometry`) and the scan simulator (`spacewise-synth`) share it
//! without the simulator depending on the code its buildings test.

mod dir;
mod grid;
mod linepoly;
mod quantile;
mod rect;
mod rectpoly;

pub use dir::Dir;
pub use grid::{
    count_cells, floor_i64, largest_component, neighbours4, runs, CellHasher, CellMap, CellSet,
    Grid,
};
pub use linepoly::{Line, LineEdge, LinePoly};
pub use quantile::quantile;
pub use rect::{axis_points, Rect};
pub use rectpoly::{outline_cells, Edge, RectPoly};
