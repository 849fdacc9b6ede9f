//! The segmentation's thresholds: the `[segment]` section of the pipeline's configuration
//! (`spacewise_pipeline::Config::segment`, `--set segment.key=value`).
//!
//! Every length is in metres. The defaults suit terrestrial laser scans of office storeys
//! (millimetre to centimetre noise, a few hundred points per square metre and more); the
//! comments say what each one trades.

use serde::{Deserialize, Serialize};
use spacewise_model::within;

/// Parameters of [`crate::segment`].
///
/// ```
/// let p = spacewise_segment::Params::default();
/// assert!(p.validate().is_ok());
/// assert!(spacewise_segment::Params { wall_cell: 0.0, ..p }.validate().is_err());
/// assert!(spacewise_segment::Params { min_room_area: f64::NAN, ..p }.validate().is_err());
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    /// The maps (heights, wall columns, free space) are built from at most about this many
    /// points, every k-th one; every point is then classified against the maps. 0: all points.
    pub max_points: usize,
    /// At most this many points per m² of a storey's plan (the robust bounding box of its
    /// points) are sampled; a denser sample is thinned further (every k-th point). The wall
    /// and room maps' thresholds suit the densities of terrestrial scans thinned to a few
    /// thousand points per m²; at ten thousand and more, furniture and clutter columns fill
    /// up like walls and rooms fall apart into pieces. 0: no limit.
    pub max_density: f64,
    /// Side of the plan cells (m) whose height histograms (summed over the cell and its eight
    /// neighbours) give the candidate floor and ceiling levels.
    pub level_cell: f64,
    /// Bin width (m) of those height histograms.
    pub level_bin: f64,
    /// A level is a horizontal surface when the points within two bins of it outnumber, by
    /// this factor, what the bins around it (from 3 to 8 bins away) hold on average: walls fill
    /// a histogram evenly, floors and ceilings make sharp peaks.
    pub peak_contrast: f64,
    /// A candidate level needs at least this share of the strongest level of its kind (floor or
    /// ceiling) in its cell: door lintels and table tops are weaker than the ceiling and floor
    /// around them.
    pub peak_share: f64,
    /// Least height (m) of a ceiling above the floor below it.
    pub min_room_height: f64,
    /// Side of the fine plan cells (m) in which each candidate level must be seen again to be
    /// used there: where a lower (false) ceiling meets a higher one at a wall, each room keeps
    /// its own.
    pub fine_cell: f64,
    /// A point is on a floor or ceiling level when within this many standard deviations of
    /// it; the deviation is measured from the floor's points...
    pub surface_sigmas: f64,
    /// ... but the tolerance is at least this (m) ...
    pub surface_tolerance_min: f64,
    /// ... and at most this (m).
    pub surface_tolerance_max: f64,
    /// Side of the plan cells (m) of the wall and room maps (a wall face shows as a line of
    /// these cells; doors must be several cells wide).
    pub wall_cell: f64,
    /// A column of points is a wall seed when its points cover at least this share of the
    /// height from the floor to the ceiling above it (in 32 bands) and reach the ceiling;
    /// columns that only reach the ceiling (above windows, doors and cupboards) are wall where
    /// they join a seed.
    pub wall_height_share: f64,
    /// A column's bands are counted together with those of the columns within this distance
    /// (m, a square window), so that a sparsely seen wall still covers its height; its top is
    /// the highest within one cell.
    pub wall_neighbourhood: f64,
    /// A column reaches the ceiling when its highest point is within this distance (m) of it.
    /// Cupboards, door leaves and tables stop lower.
    pub wall_top_gap: f64,
    /// Wall pieces shorter than this in plan (m, in cells times cell size) are clutter.
    pub min_wall_length: f64,
    /// Gaps in the wall map up to twice this (m) are closed before the rooms are cut out of the
    /// free space: a sparsely seen lintel still closes its door.
    pub wall_closing: f64,
    /// Gaps in the ceiling (and floor) coverage up to twice this (m) are closed: the free space
    /// of a room is whole although a scan is sparse far from its station.
    pub free_closing: f64,
    /// Without stations, free space narrower than this (m) separates rooms (a door without a
    /// lintel, an opening): regions wider on both sides become rooms of their own.
    pub door_width: f64,
    /// Floor and ceiling points in gaps of the walls up to this wide (doorways, where the
    /// walls close when such gaps are bridged) take no room's label: given to the room on
    /// either side, they would widen it into the wall. 0 turns it off.
    pub doorway_width: f64,
    /// Rooms smaller than this (m²) join the neighbour they share most boundary with.
    pub min_room_area: f64,
    /// Regions of free space narrower than this (m) everywhere are no rooms (the inside of a
    /// thick wall, a door's reveal).
    pub min_room_width: f64,
    /// A region of free space is a room only when at least this share of its cells lie under
    /// the seen ceiling (the outside, seen through windows and doors, has none).
    pub min_ceiling_share: f64,
    /// Two rooms are adjacent when their free spaces come within this distance (m) of each
    /// other (through a wall at most this thick) ...
    pub adjacency_max_gap: f64,
    /// ... along at least this length (m).
    pub adjacency_min_contact: f64,
    /// A station farther than this (m) from any free space seeds nothing (it lies outside).
    pub station_snap: f64,
    /// A storey whose points (but for 0.2 % at each end) span more than this height (m) is
    /// refused (it is not one storey, and no slab between storeys was found to cut it at).
    pub max_height_span: f64,
    /// A cloud of several storeys is cut in the middle of each band of heights at least this
    /// high (m) that is (nearly) empty, with at least `min_room_height` of points on each side:
    /// the slab between a ceiling and the next floor, which no scanner sees into. 0: never cut.
    pub storey_gap: f64,
    /// A height bin (`level_bin`) is empty when it holds less than this share of the median of
    /// the bins holding points (stairs through the slab and stray points leave a few).
    pub storey_gap_share: f64,
    /// The plan maps hold at most this many cells; a larger storey is mapped with coarser
    /// cells (with a warning).
    pub max_plan_cells: usize,
    /// Strays, clearly not the building, are dropped (with a counted warning) before anything
    /// else: points in plan groups of `stray_cell` (m) cells that hold less than `stray_share`
    /// of the cloud (not the largest group), and points above or below the building's heights
    /// by a gap of more than `stray_gap` (m) that no point fills (see `strays`). 0 turns it off.
    pub stray_cell: f64,
    /// See `stray_cell`.
    pub stray_share: f64,
    /// See `stray_cell`.
    pub stray_gap: f64,
}

/// The least `stray_gap` (m): the height test's bin.
const BIN_MIN: f64 = 0.1;

impl Default for Params {
    fn default() -> Self {
        Params {
            max_points: 4_000_000,
            max_density: 3000.0,
            level_cell: 1.0,
            level_bin: 0.02,
            peak_contrast: 3.0,
            peak_share: 0.05,
            min_room_height: 1.8,
            fine_cell: 0.25,
            surface_sigmas: 3.0,
            surface_tolerance_min: 0.01,
            surface_tolerance_max: 0.05,
            wall_cell: 0.05,
            wall_height_share: 0.5,
            wall_neighbourhood: 0.1,
            wall_top_gap: 0.25,
            min_wall_length: 0.3,
            wall_closing: 0.1,
            free_closing: 0.3,
            door_width: 1.0,
            doorway_width: 1.0,
            min_room_area: 1.5,
            min_room_width: 0.8,
            min_ceiling_share: 0.5,
            adjacency_max_gap: 0.7,
            adjacency_min_contact: 0.5,
            station_snap: 1.0,
            max_height_span: 12.0,
            storey_gap: 0.1,
            storey_gap_share: 0.05,
            max_plan_cells: 8_000_000,
            stray_cell: 1.0,
            stray_share: 0.005,
            stray_gap: 1.0,
        }
    }
}

impl Params {
    /// Checks every value for finiteness and range (the ranges below keep every map and
    /// histogram bounded); the message names the key (`segment.KEY`) and the range.
    ///
    /// ```
    /// let mut p = spacewise_segment::Params::default();
    /// p.level_bin = 1e-9;
    /// assert_eq!(p.validate().unwrap_err(), "segment.level_bin must be a number from 0.002 to 0.2, not 1e-9");
    /// ```
    pub fn validate(&self) -> Result<(), String> {
        let within = |k: &str, v: f64, lo: f64, hi: f64| within(&format!("segment.{k}"), v, lo, hi);
        if self.max_points != 0 && !(1000..=1_000_000_000).contains(&self.max_points) {
            return Err(format!(
                "segment.max_points must be 0 (every point) or from 1000 to 1e9, not {}",
                self.max_points
            ));
        }
        within("max_density", self.max_density, 0.0, 1e7)?;
        within("level_cell", self.level_cell, 0.1, 10.0)?;
        within("level_bin", self.level_bin, 0.002, 0.2)?;
        within("peak_contrast", self.peak_contrast, 1.0, 100.0)?;
        within("peak_share", self.peak_share, 0.0, 1.0)?;
        within("min_room_height", self.min_room_height, 0.5, 20.0)?;
        within("fine_cell", self.fine_cell, 0.05, self.level_cell)?;
        within("surface_sigmas", self.surface_sigmas, 0.5, 10.0)?;
        within(
            "surface_tolerance_min",
            self.surface_tolerance_min,
            0.001,
            0.5,
        )?;
        within(
            "surface_tolerance_max",
            self.surface_tolerance_max,
            self.surface_tolerance_min,
            0.5,
        )?;
        within("wall_cell", self.wall_cell, 0.01, 0.5)?;
        within("wall_height_share", self.wall_height_share, 0.0, 1.0)?;
        within("wall_neighbourhood", self.wall_neighbourhood, 0.0, 1.0)?;
        within("wall_top_gap", self.wall_top_gap, 0.0, 5.0)?;
        within("min_wall_length", self.min_wall_length, 0.0, 50.0)?;
        within("wall_closing", self.wall_closing, 0.0, 2.0)?;
        within("free_closing", self.free_closing, 0.0, 5.0)?;
        within("door_width", self.door_width, 0.0, 5.0)?;
        within("doorway_width", self.doorway_width, 0.0, 5.0)?;
        within("min_room_area", self.min_room_area, 0.0, 1000.0)?;
        within("min_room_width", self.min_room_width, 0.0, 10.0)?;
        within("min_ceiling_share", self.min_ceiling_share, 0.0, 1.0)?;
        within("adjacency_max_gap", self.adjacency_max_gap, 0.01, 5.0)?;
        within(
            "adjacency_min_contact",
            self.adjacency_min_contact,
            0.0,
            100.0,
        )?;
        within("station_snap", self.station_snap, 0.0, 10.0)?;
        within("max_height_span", self.max_height_span, 1.0, 1000.0)?;
        within("storey_gap", self.storey_gap, 0.0, 10.0)?;
        within("storey_gap_share", self.storey_gap_share, 0.0, 1.0)?;
        within("stray_cell", self.stray_cell, 0.0, 100.0)?;
        within("stray_share", self.stray_share, 0.0, 0.5)?;
        within("stray_gap", self.stray_gap, BIN_MIN, 100.0)?;
        if !(10_000..=100_000_000).contains(&self.max_plan_cells) {
            return Err(format!(
                "segment.max_plan_cells must be from 10000 to 1e8, not {}",
                self.max_plan_cells
            ));
        }
        Ok(())
    }
}
