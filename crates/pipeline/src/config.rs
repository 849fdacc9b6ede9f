//! Every threshold of the method, in one struct, with the thesis's Table 4.2 as a preset.
//!
//! Read from TOML (`spacewise reconstruct --config FILE`), overridden by CLI flags or
//! `--set section.key=value`. Unknown keys are errors so that a typo never goes unnoticed.
//! [`Config::set`] changes one key without judging it, because keys depend on each other
//! (`placement.d2` must not exceed `placement.d1`, so `--d1 0.05 --d2 0.01` is only right once
//! both are set); [`Config::validate`] then checks the whole configuration at once: every
//! number finite and within the range its documentation gives, so that no value can make a
//! stage allocate without bound, loop for ever or panic.

use serde::{Deserialize, Serialize};
use spacewise_model::within;

/// All parameters of the pipeline.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Config {
    /// A tilted cloud levelled by its floor, before anything looks at its heights.
    pub level: Level,
    pub prepare: Prepare,
    pub orientation: Orientation,
    pub directions: Directions,
    pub characteristics: Characteristics,
    pub placement: Placement,
    pub adjust: Adjust,
    pub merge: Merge,
    pub refine: Refine,
    pub cuts: Cuts,
    pub overlaps: Overlaps,
    pub fill: Fill,
    pub walls: Walls,
    pub openings: Openings,
    pub columns: Columns,
    pub sanitize: Sanitize,
    /// Classes and spaces found from an unlabelled cloud (`spacewise segment`; see
    /// `spacewise_segment::Params`), before the pipeline runs.
    pub segment: spacewise_segment::Params,
    pub storeys: Storeys,
    /// Regularisation of the model (`--regularise`; see `spacewise_edit::Regularise`): wall
    /// types, square corners, one wall across rooms, within its tolerances. Off in both
    /// presets.
    pub regularise: spacewise_edit::Regularise,
}

/// What a label used on two storeys becomes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LabelClash {
    /// The label is prefixed with its storey's name (`Level 1/9`), with a warning.
    Prefix,
    /// The reconstruction stops with [`crate::PipelineError::Storeys`].
    Error,
}

/// Whole buildings (see [`crate::storeys`]): the storeys found in the floor points' heights,
/// the cloud split at the slabs between them, each storey reconstructed on its own, and the
/// slabs measured.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Storeys {
    /// Look for several storeys; when false the cloud is one storey (and gets its slabs).
    pub enabled: bool,
    /// Bin (m) of the histogram of floor and ceiling heights. 0.005 to 0.5.
    pub bin: f64,
    /// A floor level needs at least this share of all floor points ... (0 to 1)
    pub min_share: f64,
    /// ... and floor points in at least this plan area (m², in cells of `cell`). 0 to 1e4.
    pub min_area: f64,
    /// Cell (m) in which the plan areas of floors and ceilings are counted. 0.1 to 5.
    pub cell: f64,
    /// Floor levels closer than this (m) cannot be two storeys; a storey's ceiling is looked
    /// for from half of it above its floor up to the next floor. 1 to 20.
    pub min_height: f64,
    /// Of two floor levels closer than `min_height`, the weaker is dropped (with a warning)
    /// when it holds less than this share of the stronger's points (a table top, a podium);
    /// otherwise they are one storey from the lower (a split level, a gallery, a loft; with a
    /// warning) unless they share more than `max_shared_plan` of their plan... 0 to 1.
    pub dominance: f64,
    /// ... (the share of the larger's floor cells that the other's floor lies over), when the
    /// storeys overlap and the reconstruction stops with an error. 0 to 1.
    pub max_shared_plan: f64,
    /// A ceiling level needs at least this share of the storey's ceiling points. 0 to 1.
    pub ceiling_share: f64,
    /// Points within this distance (m) of a level's peak measure its height (their median);
    /// histogram peaks closer than four times it are one level. 0.005 to 0.5.
    pub band: f64,
    /// A storey whose floor is seen over less than this share of its plan (floor, ceiling and
    /// wall cells) is reported in a warning. 0 to 1.
    pub warn_coverage: f64,
    /// Where the ceiling under a floor is not seen, the cloud is cut this far (m) below the
    /// floor. 0.01 to 2.
    pub cut_margin: f64,
    /// Thickness (m) of a slab that cannot be measured (the ground floor, the roof, a slab
    /// whose ceiling below is not seen), marked assumed. 0.01 to 5.
    pub slab_thickness: f64,
    /// A measured slab outside `min_slab` to `max_slab` (m) is taken as not seen (assumed,
    /// with a warning): the ceiling found was not the slab's underside.
    pub min_slab: f64,
    pub max_slab: f64,
    /// The outline of a storey (its rooms and walls, each wall grown by half its thickness
    /// at its ends so that corners close) is closed by this distance (m): grown, then shrunk
    /// back, so that cracks and notches narrower than twice it between rooms and walls go. 0
    /// to 2.
    pub outline_close: f64,
    /// Outline vertices closer than this (m) to the line through their neighbours are
    /// dropped. 0 to 1.
    pub outline_simplify: f64,
    /// What a space label found on two storeys becomes: `prefix` or `error`.
    pub label_clash: LabelClash,
}

/// What input coordinates are accepted, checked before any stage sizes a grid or a histogram
/// from them (see [`crate::sanitize`]). Points outside are dropped with a counted warning.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Sanitize {
    /// Half-width (m) of the box around the data's robust centre (the median of x, y and z)
    /// that is kept: a storey fits well inside, a stray point of a mis-registered scan or a
    /// wrong digit does not. 10 to 5000.
    pub extent: f64,
    /// Largest absolute world coordinate (m) accepted at all; beyond it no projected CRS lies
    /// and `f64` can no longer hold a millimetre. 1 000 to 1e9.
    pub max_coordinate: f64,
}

/// Splitting the input by class. Dense clouds are thinned evenly (every k-th point of a
/// class) to a budget: the smaller of a count per square metre of the storey's plan (the 0.5 m
/// cells its wall, floor and ceiling points cover) and a count in all. The stages then cost
/// what the building's size asks, not the scanner's density. 0 turns a limit off.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Prepare {
    /// Most wall points (and most clutter and most door or window points each).
    pub max_wall_points: usize,
    /// Floor and ceiling points each (used for elevations).
    pub max_surface_points: usize,
    /// Space-labelled points (used for room extents).
    pub max_space_points: usize,
    /// Wall points (and clutter, door and window points each) per m² of plan kept at most.
    pub wall_points_per_m2: f64,
    /// Floor and ceiling points each per m² of plan kept at most.
    pub surface_points_per_m2: f64,
    /// Space-labelled points per m² of plan kept at most.
    pub space_points_per_m2: f64,
}

impl Prepare {
    /// The budget of a class whose most points in all are `max` and per m² of a plan of
    /// `area` m² are `per_m2` (0 for no limit; [`Kinds::gather`](crate::scene)'s `max`).
    pub fn budget(max: usize, per_m2: f64, area: Option<f64>) -> usize {
        let by_area = match area {
            Some(a) if per_m2 > 0.0 && a > 0.0 => (per_m2 * a).ceil() as usize,
            _ => 0,
        };
        match (max, by_area) {
            (0, b) | (b, 0) => b,
            (m, b) => m.min(b),
        }
    }
}

/// Estimating the building's dominant wall direction.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Orientation {
    /// Estimate the direction from the wall points; when false, use `angle_deg`.
    pub auto: bool,
    /// Fixed rotation of the building's axes from the input's x axis, degrees counter-clockwise.
    pub angle_deg: f64,
}

/// The storey's other wall directions (wings, diagonal walls) and each room's frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Directions {
    /// Look for directions besides the main frame; the thesis preset does not.
    pub enabled: bool,
    /// Cell size (m) in which wall points vote for their line's direction.
    pub cell: f64,
    /// A cell votes when its points' principal axis holds at least this share of their spread
    /// ((λ1 - λ2) / λ1 of their covariance).
    pub linearity: f64,
    /// A direction needs at least this share of all votes ...
    pub min_share: f64,
    /// ... and at least this angle (degrees) from the main frame and stronger directions.
    pub min_angle: f64,
    /// A room takes the frame of the wall cells within this distance (m) of its points.
    pub reach: f64,
}

/// Room initial characteristics (thesis 3.1.4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Characteristics {
    /// A space with fewer labelled points is skipped with a warning.
    pub min_points: usize,
    /// Cell size (m) of the plan grid on which the wall points cut the storey into rooms, so
    /// that labels seen through doors are dropped; 0 disables it.
    pub wall_cell: f64,
    /// Cell size (m) of the grid used to drop labels leaked into other rooms; 0 disables it.
    pub leak_cell: f64,
    /// A space keeps a cell when it holds at least this share of the cell's strongest space.
    pub leak_majority: f64,
    /// Share of points ignored at each end of the x and y ranges (robust extents); 0 = min/max.
    pub extent_trim: f64,
}

/// Iterative placement of adjacent rooms (thesis 3.2.2) and the reliability check (3.2.3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Placement {
    /// Coarse step along the placed room's perimeter (m); thesis: 0.3048 (1 ft).
    pub d1: f64,
    /// Fine step around the best coarse position (m); thesis: 0.0762 (0.25 ft).
    pub d2: f64,
    /// Largest gap (m) tried between a placed room and its neighbour (the wall between them);
    /// the thesis places rooms touching (0).
    pub max_gap: f64,
    /// Allowable reliability ratio: share of a space's points that must fall inside its box,
    /// else the box falls back to the space's bottom-left corner; thesis: 0.95.
    pub reliability: f64,
}

/// How spaces' boundaries are adjusted (thesis 3.2.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum AdjustMode {
    /// The thesis: the joint edge of two adjacent rooms moves to the middle of the gap between them.
    Midpoint,
    /// Each room edge moves to the inner face of its wall, measured from the points; walls then
    /// lie between the faces.
    Snap,
}

/// Columns and pilasters (stage "columns").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Columns {
    /// Look for columns; the thesis preset does not.
    pub enabled: bool,
    /// Plan cell (m) of the standing test.
    pub cell: f64,
    /// Points this near a room's edge (m, inside or out) are its wall's face, not a column.
    pub edge_margin: f64,
    /// A standing cell holds points below this height (m) above the room's floor (desks and
    /// cupboards in front of a real column hide its foot)...
    pub low: f64,
    /// ... and within this depth (m) below its ceiling, which furniture does not reach...
    pub top: f64,
    /// ... and in at least this share of the 0.2 m rows between.
    pub min_fill: f64,
    /// Longest side (m) of a column's box: a longer standing run is a wall or shelving.
    pub max_size: f64,
    /// Fewest standing cells of a column.
    pub min_cells: usize,
}

/// Boundary adjustment (thesis 3.2.4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Adjust {
    pub mode: AdjustMode,
    /// How far (m) an edge may move when snapped to its wall face (labels leaked through doors
    /// can stretch a room's extents by about this much).
    pub snap_range: f64,
    /// Least share of an edge's length that wall points must cover for a wall face.
    pub min_support: f64,
    /// A room's face lies at least this far (m) inside the line where the next room's floor
    /// begins (a wall stands between them), so that an edge never snaps to the next room's
    /// face of their common wall.
    pub neighbour_gap: f64,
    /// A wall face is supported only where wall points reach within this height (m) of the
    /// room's ceiling (median of its ceiling points): walls reach the ceiling, cupboards (up
    /// to about 2.1 m) stop short of it.
    pub top_band: f64,
    /// The main-face rule: wall points within this height (m) above the room's floor show a
    /// wall where it is whole (below the sills of its windows).
    pub low_band: f64,
    /// Least share of an edge's length along which a face must hold such low points to be the
    /// wall's main face. A plane the top chose with less (a window recess or its glass between
    /// sill and head, a band or bulkhead near the ceiling) yields to the face within `recess`
    /// that holds them (along at least twice its share). 0 turns the rule off.
    pub min_low: f64,
    /// How far (m) from the plane the top chose the main face is looked for (a window's recess
    /// depth, a band's projection).
    pub recess: f64,
    /// How far (m) a face's low points may stand off the plane its top shows and still be its
    /// (a real wall leans or bows by a few centimetres between floor and ceiling); keep it
    /// below the depth of a window's recess.
    pub lean: f64,
    /// A window's recess shows its points below this height (m) above the floor (sills stand
    /// lower): the main face is taken nearer the room than the plane the top chose only when
    /// that plane holds points between `low_band` and this height, since a wall hidden by tall
    /// cupboards up to their tops is no recess behind their fronts.
    pub sill_max: f64,
}

/// Merging common walls (thesis 3.3.1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Merge {
    /// Common edge tolerance width (m): parallel edges of two rooms closer than this share a
    /// wall; thesis: 0.5.
    pub edge_tolerance: f64,
    /// Shortest shared stretch (m) that makes a common wall.
    pub min_overlap: f64,
    /// Collinear wall pieces whose faces differ by less than this (m) become one wall.
    pub collinear_tolerance: f64,
    /// ... when the gap between them is at most this (m).
    pub max_join_gap: f64,
    /// A wall end within this distance (m) of a perpendicular wall's face is joined to that
    /// wall's axis, as Revit and IFC join walls.
    pub join_tolerance: f64,
}

/// What makes a refinement cell empty.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CellTest {
    /// The thesis: fewer points than `min_share` of the room's reference cell.
    Count,
    /// Less than `min_coverage` of the cell's 0.2 m sub-cells hold a point: independent of the
    /// scanner's range, whose density falls with distance squared.
    Coverage,
}

/// Refining the boundaries of spaces (thesis 3.3.2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Refine {
    /// Initial cell size (m) of the grid a room is divided into; thesis: 2.0. 0 disables refinement.
    pub cell: f64,
    pub test: CellTest,
    /// `count` test: a cell holding fewer points than this share of the room's reference cell
    /// (the 75 % quantile of its cells) is empty.
    pub min_share: f64,
    /// `coverage` test: a cell with less than this share of its sub-cells occupied is empty.
    pub min_coverage: f64,
    /// Empty regions narrower than this (m) in either direction stay (furniture's shadow).
    pub min_notch: f64,
}

/// How a value is rounded: to the nearest step, clamped to `[min, max]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Walls {
    /// Measure each interior wall's thickness as the gap between its two faces (true), or as
    /// twice the mean distance of its wall points to the axis, as the thesis does (false).
    pub thickness_from_faces: bool,
    pub interior_min: f64,
    pub interior_max: f64,
    pub thickness_step: f64,
    /// Thickness of walls bounding one room only (m) when it cannot be measured; thesis: 0.30.
    pub exterior_thickness: f64,
    /// Measure exterior thickness from the wall points in window and door reveals.
    pub measure_exterior: bool,
    /// Heights from the rooms' floor and ceiling points (true) or from the wall points' z range
    /// in the wall's box, as the thesis does (false).
    pub height_from_rooms: bool,
    pub height_min: f64,
    pub height_step: f64,
}

/// Walls of other directions cutting a room's outline (see `stages/cuts.rs`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Cuts {
    /// Look for them; the thesis preset does not.
    pub enabled: bool,
    /// Wall points this far (m) inside an outline's edges are not its own walls'.
    pub margin: f64,
    /// Only wall points within this height (m) below the room's ceiling count: walls reach it,
    /// cupboards (up to about 2.1 m) stop short of it.
    pub top_band: f64,
    /// Fewest such points for a cut.
    pub min_points: usize,
    /// A direction within this angle (degrees) of a storey direction takes it.
    pub snap_angle: f64,
    /// Least length (m) along the cut that its face's points cover.
    pub min_length: f64,
    /// Largest share of the room's labelled points a cut may leave outside.
    pub max_loss: f64,
    /// Least area (m²) a cut takes off.
    pub min_area: f64,
    /// Most cuts per room.
    pub max_cuts: usize,
    /// How far (m) an edge with no wall behind it is pushed out before cutting.
    pub extend: f64,
}

/// Levelling a tilted cloud by its floor (see `level.rs`): a mobile-mapping map or a tripod
/// not levelled.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Level {
    /// Level tilted clouds; the thesis preset takes z as it comes.
    pub enabled: bool,
    /// Plan cell (m) in which the floor's height is taken...
    pub cell: f64,
    /// ... as this quantile of its points' heights (the lowest surface seen there) ...
    pub low_quantile: f64,
    /// ... in cells of at least this many points.
    pub min_cell_points: usize,
    /// Cells within this height (m) of a plane are on it.
    pub tolerance: f64,
    /// Planes tried (through three cells each, in a fixed order).
    pub tries: usize,
    /// Least share of the cells on the floor's plane.
    pub min_inliers: f64,
    /// Tilts (degrees) below this are left: a floor's own unevenness.
    pub min_tilt: f64,
    /// Tilts (degrees) above this are no tilt but a ramp or a slope, and are left.
    pub max_tilt: f64,
    /// At most about this many points are looked at (every k-th).
    pub max_points: usize,
}

/// No room overlaps another (see `stages/overlaps.rs`): where two outlines intersect, the room
/// whose own points fill the intersection less gives it up.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Overlaps {
    /// Take overlaps out; the thesis preset keeps its boxes as placed.
    pub enabled: bool,
    /// Overlaps smaller than this (m²) are left as rounding: a corner of one box over its
    /// neighbour's, within the wall between them (`spacewise check` still lists those from
    /// 0.05 m²).
    pub min_area: f64,
    /// A straight cut along the other room's edge is taken over the exact difference when it
    /// loses at most this much more area (m²): a room is cut back to a wall, not notched by a
    /// neighbour's corner.
    pub clip_loss: f64,
    /// An edge the room was cut back or notched along lies on its neighbour's face; it is
    /// pulled back into the room to where the room's own points begin: their `pull_quantile`
    /// distance from it...
    pub pull_quantile: f64,
    /// ... within this distance (m) of it ...
    pub pull_max: f64,
    /// ... when at least this many of them lie there.
    pub pull_min_points: usize,
}

/// A room takes in its own floor that its outline leaves out (see `stages/fill.rs`): where
/// its points fill cells no outline covers, next to it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Fill {
    /// Grow rooms over their own floor; the thesis preset keeps its boxes.
    pub enabled: bool,
    /// Plan cells (m) in which a room's points are counted.
    pub cell: f64,
    /// A cell is a room's floor when at least this many of its points lie in it (and more
    /// than any other room's).
    pub min_cell_points: usize,
    /// Floor outside the outlines smaller than this (m²) is left (a corner, a door's reveal).
    pub min_area: f64,
    /// The room grows by the box of its points there only when that box is at most this many
    /// times the floor they fill (an L-shaped stretch whose box would take in what the scan
    /// did not see stays out).
    pub max_spread: f64,
    /// ... and when it is at least this wide (m) both ways: a window's recess, the bays
    /// between pilasters and a door's reveal are no floor the room lacks.
    pub min_width: f64,
    /// ... and when the room's points there are at least this share of its points' density
    /// inside its outline (labels leaked through a door, thinly, are not its floor).
    pub min_density: f64,
}

/// Finding doors and windows in the wall points (see `stages/openings.rs`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Openings {
    /// Look for openings; the thesis preset does not.
    pub enabled: bool,
    /// A face's image cells are sized so that a typical cell holds this many points...
    pub points_per_cell: f64,
    /// ... but no smaller than this (m) ...
    pub cell_min: f64,
    /// ... and no larger (m).
    pub cell_max: f64,
    /// Wall points within this distance (m) of a face belong to it (into the wall, at most 40 %
    /// of its thickness).
    pub face_tolerance: f64,
    /// Points up to this far (m) in front of a face (and within half the room's depth) hide it:
    /// a cupboard or a door leaf, not an opening.
    pub occluder_depth: f64,
    /// What stands in front of a face below this height (m) also hides the face beneath it:
    /// scanners stand higher, so a table shadows the wall under it.
    pub shadow_height: f64,
    /// The ends of each face's stretch left out (m): where the next wall meets it.
    pub end_margin: f64,
    /// The band below a room's ceiling left out (m): too close to the ceiling to tell.
    pub ceiling_margin: f64,
    /// A face with fewer points gets no image (a warning names such walls).
    pub min_face_points: usize,
    /// Narrowest and widest opening (m).
    pub min_width: f64,
    pub max_width: f64,
    /// Lowest opening (m).
    pub min_height: f64,
    /// A gap reaching the floor is a door when at least this tall (m); shorter ones are
    /// furniture's shadows.
    pub door_min_height: f64,
    /// A gap whose bottom is within this of the floor (m) reaches the floor.
    pub door_floor_gap: f64,
    /// An opening seen on one face only (exterior walls, or where the other face is hidden)
    /// needs this many reveal points (wall points across the wall's thickness at its sides)...
    pub min_reveal_points: usize,
    /// ... or this many floor points seen through it (a door); else it is a scan shadow.
    pub min_through_points: usize,
    /// Least share of a wall's seen face cells that hold points: a "wall" mostly seen through
    /// is a room outline gone astray, and its gaps are not looked at.
    pub min_wall_seen: f64,
    /// Wall points up to this far (m) behind a face, within the wall's thickness, are a window
    /// set back in its recess (its reveal, frame, mullions and glass): they count as the wall
    /// seen for `min_wall_seen`, and leave the face open for an opening.
    pub recess_depth: f64,
    /// Least share of an opening's cells that must be open.
    pub min_fill: f64,
    /// Least share of the cells beside an opening (sides, below a window, above unless it reaches
    /// the ceiling) that must hold face points: the wall is seen around it.
    pub min_frame: f64,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            level: Level {
                enabled: true,
                cell: 0.5,
                low_quantile: 0.05,
                min_cell_points: 10,
                tolerance: 0.03,
                tries: 300,
                min_inliers: 0.3,
                // floor_a's floor, level, fits 0.14° (steps of 0.1 m between its rooms).
                min_tilt: 0.3,
                max_tilt: 5.0,
                max_points: 500_000,
            },
            prepare: Prepare {
                max_wall_points: 600_000,
                max_surface_points: 300_000,
                max_space_points: 800_000,
                wall_points_per_m2: 1500.0,
                surface_points_per_m2: 750.0,
                space_points_per_m2: 1000.0,
            },
            orientation: Orientation {
                auto: true,
                angle_deg: 0.0,
            },
            directions: Directions {
                enabled: true,
                cell: 0.25,
                linearity: 0.9,
                min_share: 0.03,
                min_angle: 5.0,
                reach: 0.5,
            },
            characteristics: Characteristics {
                min_points: 50,
                wall_cell: 0.05,
                leak_cell: 0.25,
                leak_majority: 0.5,
                extent_trim: 0.001,
            },
            placement: Placement {
                d1: 0.3048,
                d2: 0.0762,
                max_gap: 0.6,
                reliability: 0.95,
            },
            adjust: Adjust {
                mode: AdjustMode::Snap,
                snap_range: 2.5,
                min_support: 0.3,
                neighbour_gap: 0.05,
                top_band: 0.3,
                // Sills stand 0.6-1.0 m high: a 0.5 m band sees the wall under them, over
                // skirting and the cables along the floor.
                low_band: 0.5,
                min_low: 0.1,
                recess: 0.25,
                lean: 0.05,
                sill_max: 1.2,
            },
            merge: Merge {
                edge_tolerance: 0.5,
                min_overlap: 0.2,
                collinear_tolerance: 0.05,
                max_join_gap: 0.6,
                join_tolerance: 0.15,
            },
            refine: Refine {
                cell: 1.0,
                test: CellTest::Coverage,
                min_share: 0.1,
                min_coverage: 0.15,
                min_notch: 1.5,
            },
            cuts: Cuts {
                enabled: true,
                margin: 0.15,
                // Tall cupboards stand 1.7-2.1 m high: in a 2.3 m room 0.5 took their fronts for
                // walls (angled b311); 0.25 and less lose walls whose top is barely seen (b306).
                top_band: 0.3,
                min_points: 30,
                snap_angle: 2.0,
                min_length: 0.8,
                max_loss: 0.03,
                min_area: 0.3,
                max_cuts: 3,
                extend: 1.5,
            },
            overlaps: Overlaps {
                enabled: true,
                // The wing's joint of angled plans: boxes overlapping by 0.05-0.12 m² at a
                // corner, where cutting one leaves a wall of no thickness and loses its door.
                min_area: 0.25,
                clip_loss: 1.0,
                pull_quantile: 0.02,
                pull_max: 0.6,
                pull_min_points: 20,
            },
            fill: Fill {
                enabled: true,
                // floor_a (about 200 points per m², a third of them floor and ceiling): cells of
                // 0.4 m with one point are its floor; 0.25 m cells of 3 points left 9 % of the
                // floor bare where 0.4 m of 1 left 7 %.
                cell: 0.4,
                min_cell_points: 1,
                min_area: 1.0,
                max_spread: 1.6,
                min_width: 0.8,
                min_density: 0.5,
            },
            walls: Walls {
                thickness_from_faces: true,
                interior_min: 0.0,
                interior_max: 1.0,
                thickness_step: 0.01,
                exterior_thickness: 0.30,
                measure_exterior: true,
                height_from_rooms: true,
                height_min: 0.0,
                height_step: 0.01,
            },
            openings: Openings {
                enabled: true,
                points_per_cell: 4.0,
                cell_min: 0.03,
                cell_max: 0.15,
                face_tolerance: 0.04,
                occluder_depth: 1.2,
                shadow_height: 1.3,
                end_margin: 0.03,
                ceiling_margin: 0.08,
                min_face_points: 100,
                min_width: 0.5,
                max_width: 3.0,
                min_height: 0.4,
                door_min_height: 1.7,
                door_floor_gap: 0.15,
                min_reveal_points: 10,
                min_through_points: 2,
                min_wall_seen: 0.4,
                // Real windows stand 0.05-0.15 m behind the face (S3DIS: about 0.1 m).
                recess_depth: 0.2,
                min_fill: 0.75,
                min_frame: 0.5,
            },
            columns: Columns {
                enabled: true,
                cell: 0.05,
                edge_margin: 0.08,
                // Desks, cupboards and open door leaves in front of a real column hide its
                // lower part (S3DIS: seen from 0.4-1.6 m up).
                low: 1.7,
                // 2.1 m cupboards in a 2.35 m room come within 0.25 m of its ceiling.
                top: 0.15,
                min_fill: 0.6,
                max_size: 1.5,
                min_cells: 6,
            },
            sanitize: Sanitize {
                extent: 1000.0,
                max_coordinate: 1e8,
            },
            segment: spacewise_segment::Params::default(),
            regularise: spacewise_edit::Regularise::default(),
            storeys: Storeys {
                enabled: true,
                bin: 0.02,
                min_share: 0.02,
                min_area: 4.0,
                cell: 0.5,
                min_height: 1.8,
                dominance: 0.25,
                // fzk-haus's attic (2.70 m) and the loft level over it (4.05 m) share under 60 % of
                // their plan; a storey copied 1.2 m higher (tests/storeys.rs) all of it.
                max_shared_plan: 0.8,
                ceiling_share: 0.1,
                band: 0.05,
                warn_coverage: 0.5,
                cut_margin: 0.05,
                slab_thickness: 0.25,
                min_slab: 0.05,
                max_slab: 1.5,
                outline_close: 0.15,
                outline_simplify: 0.02,
                label_clash: LabelClash::Prefix,
            },
        }
    }
}

macro_rules! impl_default_from_config {
    ($($t:ident => $f:ident),*) => {$(
        impl Default for $t {
            fn default() -> Self {
                Config::default().$f
            }
        }
    )*};
}
impl_default_from_config!(Prepare => prepare, Orientation => orientation,
    Directions => directions, Characteristics => characteristics,
    Placement => placement, Adjust => adjust, Merge => merge, Refine => refine, Cuts => cuts,
    Overlaps => overlaps, Fill => fill, Level => level, Walls => walls,
    Openings => openings, Columns => columns, Sanitize => sanitize, Storeys => storeys);

/// Named parameter sets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Preset {
    /// Measures instead of clamping; robust to leaks and stray points.
    Default,
    /// The thesis's Table 4.2 and its choices in Chapter 3, exactly.
    Thesis,
}

impl std::str::FromStr for Preset {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "default" => Ok(Preset::Default),
            "thesis" => Ok(Preset::Thesis),
            _ => Err(format!("unknown preset {s:?}: use default or thesis")),
        }
    }
}

impl Config {
    pub fn preset(p: Preset) -> Config {
        match p {
            Preset::Default => Config::default(),
            Preset::Thesis => Config::thesis(),
        }
    }

    /// Table 4.2: d1 0.3048 m, d2 0.0762 m, reliability 95 %, common-edge tolerance 0.5 m,
    /// refinement cell 2 m, interior thickness 0.30–0.60 m in 0.05 m steps, exterior 0.30 m,
    /// height at least 3.0 m in 0.1 m steps; boxes placed touching, joint edges to the middle.
    pub fn thesis() -> Config {
        let d = Config::default();
        Config {
            prepare: Prepare {
                max_wall_points: 0,
                max_surface_points: 0,
                max_space_points: 0,
                wall_points_per_m2: 0.0,
                surface_points_per_m2: 0.0,
                space_points_per_m2: 0.0,
            },
            orientation: Orientation {
                auto: false,
                angle_deg: 0.0,
            },
            directions: Directions {
                enabled: false,
                ..d.directions
            },
            characteristics: Characteristics {
                min_points: 1,
                wall_cell: 0.0,
                leak_cell: 0.0,
                leak_majority: 0.5,
                extent_trim: 0.0,
            },
            placement: Placement {
                max_gap: 0.0,
                ..d.placement
            },
            adjust: Adjust {
                mode: AdjustMode::Midpoint,
                ..d.adjust
            },
            merge: Merge {
                edge_tolerance: 0.5,
                ..d.merge
            },
            refine: Refine {
                cell: 2.0,
                test: CellTest::Count,
                min_share: 0.1,
                min_coverage: 0.3,
                min_notch: 0.0,
            },
            cuts: Cuts {
                enabled: false,
                ..d.cuts
            },
            overlaps: Overlaps {
                enabled: false,
                ..d.overlaps
            },
            fill: Fill {
                enabled: false,
                ..d.fill
            },
            level: Level {
                enabled: false,
                ..d.level
            },
            walls: Walls {
                thickness_from_faces: false,
                interior_min: 0.30,
                interior_max: 0.60,
                thickness_step: 0.05,
                exterior_thickness: 0.30,
                measure_exterior: false,
                height_from_rooms: false,
                height_min: 3.0,
                height_step: 0.1,
            },
            openings: Openings {
                enabled: false,
                ..d.openings
            },
            columns: Columns {
                enabled: false,
                ..d.columns
            },
            sanitize: d.sanitize,
            segment: d.segment,
            regularise: d.regularise,
            // The thesis reconstructs one storey; a one-storey cloud is one storey here too.
            storeys: d.storeys,
        }
    }

    /// Parses TOML; keys left out keep their default values.
    pub fn from_toml(text: &str) -> Result<Config, String> {
        let c: Config = toml::from_str(text).map_err(|e| e.to_string())?;
        c.validate()?;
        Ok(c)
    }

    pub fn to_toml(&self) -> String {
        toml::to_string_pretty(self).expect("config serialises")
    }

    /// Sets one key, `section.key=value`, as TOML would. The value is parsed and type-checked
    /// but not judged: call [`Config::validate`] once every key is set, since keys depend on
    /// each other.
    ///
    /// ```
    /// let mut c = spacewise_pipeline::Config::default();
    /// // d2 may not exceed d1: right only once both are set, in either order.
    /// c.set("placement.d2=0.01").unwrap();
    /// c.set("placement.d1=0.05").unwrap();
    /// c.validate().unwrap();
    /// assert_eq!(c.placement.d1, 0.05);
    /// assert!(c.set("placement.dd1=0.5").is_err());
    /// c.set("placement.d1=nan").unwrap();
    /// assert!(c.validate().unwrap_err().contains("placement.d1"));
    /// ```
    pub fn set(&mut self, assignment: &str) -> Result<(), String> {
        let (key, value) = assignment
            .split_once('=')
            .ok_or_else(|| format!("--set {assignment:?}: expected section.key=value"))?;
        let (section, field) = key
            .trim()
            .split_once('.')
            .ok_or_else(|| format!("--set {assignment:?}: the key must be section.key"))?;
        let mut doc: toml::Table = toml::from_str(&self.to_toml()).expect("own toml parses");
        let sec = doc
            .get_mut(section)
            .and_then(|s| s.as_table_mut())
            .ok_or_else(|| format!("--set: no section {section:?} (sections: prepare, orientation, directions, characteristics, placement, adjust, merge, refine, cuts, walls, openings, sanitize, segment, storeys, regularise)"))?;
        let old = sec
            .get(field)
            .ok_or_else(|| format!("--set: section {section} has no key {field:?}"))?
            .clone();
        let v = value.trim();
        let parsed: toml::Value = match old {
            toml::Value::String(_) => toml::Value::String(v.trim_matches('"').to_string()),
            toml::Value::Float(_) => toml::Value::Float(
                v.parse()
                    .map_err(|_| format!("--set {key}: {v:?} is not a number"))?,
            ),
            _ => toml::from_str::<toml::Table>(&format!("v = {v}"))
                .map_err(|_| format!("--set {key}: {v:?} is not a valid value"))?
                .remove("v")
                .unwrap(),
        };
        sec.insert(field.to_string(), parsed);
        let c: Config = toml::Value::Table(doc)
            .try_into()
            .map_err(|e: toml::de::Error| format!("--set {key}: {}", e.message()))?;
        *self = c;
        Ok(())
    }

    /// Checks every value for finiteness and range, and the values that depend on each other
    /// together; the message names the key and the range.
    ///
    /// ```
    /// let mut c = spacewise_pipeline::Config::default();
    /// c.placement.max_gap = 1e300;
    /// assert_eq!(c.validate().unwrap_err(), "placement.max_gap must be a number from 0 to 2, not 1e300");
    /// ```
    pub fn validate(&self) -> Result<(), String> {
        let (c, p, a, m, r, w, s) = (
            &self.characteristics,
            &self.placement,
            &self.adjust,
            &self.merge,
            &self.refine,
            &self.walls,
            &self.sanitize,
        );
        let pr = &self.prepare;
        off_or_within(
            "prepare.wall_points_per_m2",
            pr.wall_points_per_m2,
            10.0,
            1e7,
        )?;
        off_or_within(
            "prepare.surface_points_per_m2",
            pr.surface_points_per_m2,
            10.0,
            1e7,
        )?;
        off_or_within(
            "prepare.space_points_per_m2",
            pr.space_points_per_m2,
            10.0,
            1e7,
        )?;
        within(
            "orientation.angle_deg",
            self.orientation.angle_deg,
            -360.0,
            360.0,
        )?;
        off_or_within("characteristics.wall_cell", c.wall_cell, 0.01, 1.0)?;
        off_or_within("characteristics.leak_cell", c.leak_cell, 0.01, 5.0)?;
        within("characteristics.leak_majority", c.leak_majority, 0.0, 1.0)?;
        within("characteristics.extent_trim", c.extent_trim, 0.0, 0.49)?;
        within("placement.d1", p.d1, 0.01, 10.0)?;
        within("placement.d2", p.d2, 0.005, 10.0)?;
        if p.d2 > p.d1 {
            return Err(format!(
                "placement.d2 ({}) must not exceed placement.d1 ({})",
                p.d2, p.d1
            ));
        }
        within("placement.max_gap", p.max_gap, 0.0, 2.0)?;
        within("placement.reliability", p.reliability, 0.0, 1.0)?;
        within("adjust.snap_range", a.snap_range, 0.01, 10.0)?;
        within("adjust.min_support", a.min_support, 0.0, 1.0)?;
        within("adjust.neighbour_gap", a.neighbour_gap, 0.0, 1.0)?;
        within("adjust.top_band", a.top_band, 0.0, 10.0)?;
        within("adjust.low_band", a.low_band, 0.06, 10.0)?;
        within("adjust.min_low", a.min_low, 0.0, 1.0)?;
        within("adjust.recess", a.recess, 0.0, 2.0)?;
        within("adjust.lean", a.lean, 0.0, 0.5)?;
        within("adjust.sill_max", a.sill_max, 0.0, 10.0)?;
        within("merge.edge_tolerance", m.edge_tolerance, 0.01, 5.0)?;
        within("merge.min_overlap", m.min_overlap, 0.0, 100.0)?;
        within("merge.collinear_tolerance", m.collinear_tolerance, 0.0, 1.0)?;
        within("merge.max_join_gap", m.max_join_gap, 0.0, 10.0)?;
        within("merge.join_tolerance", m.join_tolerance, 0.0, 2.0)?;
        off_or_within("refine.cell", r.cell, 0.1, 20.0)?;
        within("refine.min_share", r.min_share, 0.0, 1.0)?;
        within("refine.min_coverage", r.min_coverage, 0.0, 1.0)?;
        within("refine.min_notch", r.min_notch, 0.0, 100.0)?;
        within("walls.interior_min", w.interior_min, 0.0, 5.0)?;
        within("walls.interior_max", w.interior_max, 0.0, 5.0)?;
        if w.interior_min > w.interior_max {
            return Err(format!(
                "walls.interior_min ({}) exceeds walls.interior_max ({})",
                w.interior_min, w.interior_max
            ));
        }
        within("walls.thickness_step", w.thickness_step, 0.001, 1.0)?;
        within("walls.exterior_thickness", w.exterior_thickness, 0.01, 5.0)?;
        within("walls.height_min", w.height_min, 0.0, 100.0)?;
        within("walls.height_step", w.height_step, 0.001, 10.0)?;
        let d = &self.directions;
        within("directions.cell", d.cell, 0.05, 5.0)?;
        within("directions.linearity", d.linearity, 0.0, 1.0)?;
        within("directions.min_share", d.min_share, 0.0, 1.0)?;
        within("directions.min_angle", d.min_angle, 0.0, 45.0)?;
        within("directions.reach", d.reach, 0.0, 10.0)?;
        let k = &self.cuts;
        within("cuts.margin", k.margin, 0.0, 5.0)?;
        within("cuts.top_band", k.top_band, 0.0, 10.0)?;
        within("cuts.snap_angle", k.snap_angle, 0.0, 45.0)?;
        within("cuts.min_length", k.min_length, 0.0, 100.0)?;
        within("cuts.max_loss", k.max_loss, 0.0, 1.0)?;
        within("cuts.min_area", k.min_area, 0.0, 1e4)?;
        within("cuts.max_cuts", k.max_cuts as f64, 0.0, 100.0)?;
        within("cuts.extend", k.extend, 0.0, 10.0)?;
        let l = &self.level;
        within("level.cell", l.cell, 0.05, 10.0)?;
        within("level.low_quantile", l.low_quantile, 0.0, 1.0)?;
        within("level.tolerance", l.tolerance, 0.001, 1.0)?;
        within("level.min_inliers", l.min_inliers, 0.0, 1.0)?;
        within("level.min_tilt", l.min_tilt, 0.0, 45.0)?;
        within("level.max_tilt", l.max_tilt, l.min_tilt, 45.0)?;
        within("overlaps.min_area", self.overlaps.min_area, 1e-6, 1e4)?;
        within("overlaps.clip_loss", self.overlaps.clip_loss, 0.0, 1e4)?;
        within(
            "overlaps.pull_quantile",
            self.overlaps.pull_quantile,
            0.0,
            1.0,
        )?;
        within("overlaps.pull_max", self.overlaps.pull_max, 0.0, 10.0)?;
        within("fill.cell", self.fill.cell, 0.02, 5.0)?;
        within("fill.min_area", self.fill.min_area, 0.0, 1e4)?;
        within("fill.max_spread", self.fill.max_spread, 1.0, 100.0)?;
        within("fill.min_width", self.fill.min_width, 0.0, 100.0)?;
        within("fill.min_density", self.fill.min_density, 0.0, 100.0)?;
        let o = &self.openings;
        within("openings.points_per_cell", o.points_per_cell, 0.5, 1000.0)?;
        within("openings.cell_min", o.cell_min, 0.01, 1.0)?;
        within("openings.cell_max", o.cell_max, o.cell_min, 2.0)?;
        within("openings.face_tolerance", o.face_tolerance, 0.0, 1.0)?;
        within("openings.occluder_depth", o.occluder_depth, 0.0, 10.0)?;
        within("openings.shadow_height", o.shadow_height, 0.0, 10.0)?;
        within("openings.end_margin", o.end_margin, 0.0, 5.0)?;
        within("openings.ceiling_margin", o.ceiling_margin, 0.0, 5.0)?;
        within("openings.min_width", o.min_width, 0.01, 100.0)?;
        within("openings.max_width", o.max_width, o.min_width, 100.0)?;
        within("openings.min_height", o.min_height, 0.01, 100.0)?;
        within("openings.door_min_height", o.door_min_height, 0.0, 100.0)?;
        within("openings.door_floor_gap", o.door_floor_gap, 0.0, 10.0)?;
        within("openings.min_wall_seen", o.min_wall_seen, 0.0, 1.0)?;
        within("openings.recess_depth", o.recess_depth, 0.0, 1.0)?;
        within("openings.min_fill", o.min_fill, 0.0, 1.0)?;
        within("openings.min_frame", o.min_frame, 0.0, 1.0)?;
        let c = &self.columns;
        within("columns.cell", c.cell, 0.01, 1.0)?;
        within("columns.edge_margin", c.edge_margin, 0.0, 1.0)?;
        within("columns.low", c.low, 0.0, 10.0)?;
        within("columns.top", c.top, 0.0, 10.0)?;
        within("columns.min_fill", c.min_fill, 0.0, 1.0)?;
        within("columns.max_size", c.max_size, 0.0, 100.0)?;
        within("sanitize.extent", s.extent, 10.0, 5000.0)?;
        within("sanitize.max_coordinate", s.max_coordinate, 1e3, 1e9)?;
        let g = &self.storeys;
        within("storeys.bin", g.bin, 0.005, 0.5)?;
        within("storeys.min_share", g.min_share, 0.0, 1.0)?;
        within("storeys.min_area", g.min_area, 0.0, 1e4)?;
        within("storeys.cell", g.cell, 0.1, 5.0)?;
        within("storeys.min_height", g.min_height, 1.0, 20.0)?;
        within("storeys.dominance", g.dominance, 0.0, 1.0)?;
        within("storeys.max_shared_plan", g.max_shared_plan, 0.0, 1.0)?;
        within("storeys.ceiling_share", g.ceiling_share, 0.0, 1.0)?;
        within("storeys.band", g.band, 0.005, 0.5)?;
        within("storeys.warn_coverage", g.warn_coverage, 0.0, 1.0)?;
        within("storeys.cut_margin", g.cut_margin, 0.01, 2.0)?;
        within("storeys.slab_thickness", g.slab_thickness, 0.01, 5.0)?;
        within("storeys.min_slab", g.min_slab, 0.0, 5.0)?;
        within("storeys.max_slab", g.max_slab, g.min_slab, 5.0)?;
        within("storeys.outline_close", g.outline_close, 0.0, 2.0)?;
        within("storeys.outline_simplify", g.outline_simplify, 0.0, 1.0)?;
        self.regularise.validate()?;
        self.segment.validate()
    }
}

/// `v` zero (the step is off) or finite and in `[lo, hi]`.
fn off_or_within(key: &str, v: f64, lo: f64, hi: f64) -> Result<(), String> {
    if v == 0.0 {
        return Ok(());
    }
    within(key, v, lo, hi).map_err(|e| format!("{e} (0 turns it off)"))
}

/// Rounds to the nearest multiple of `step`, then clamps.
pub fn quantise(v: f64, step: f64, min: f64, max: f64) -> f64 {
    let r = (v / step).round() * step;
    let r = (r * 1e6).round() / 1e6;
    r.clamp(min, max.max(min))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_budget_is_the_smaller_of_its_limits() {
        let b = Prepare::budget;
        assert_eq!(b(600_000, 1500.0, Some(100.0)), 150_000);
        assert_eq!(b(100_000, 1500.0, Some(100.0)), 100_000);
        assert_eq!(b(0, 1500.0, Some(100.0)), 150_000);
        assert_eq!(b(600_000, 0.0, Some(100.0)), 600_000);
        // No area measured (no floor or ceiling point): only the count in all.
        assert_eq!(b(600_000, 1500.0, None), 600_000);
        assert_eq!(b(600_000, 1500.0, Some(0.0)), 600_000);
        assert_eq!(b(0, 0.0, Some(100.0)), 0);
        // A tiny plan still keeps a point.
        assert_eq!(b(0, 10.0, Some(0.01)), 1);
    }

    #[test]
    fn thesis_preset_is_table_4_2() {
        let t = Config::thesis();
        assert_eq!(t.placement.d1, 0.3048);
        assert_eq!(t.placement.d2, 0.0762);
        assert_eq!(t.placement.reliability, 0.95);
        assert_eq!(t.merge.edge_tolerance, 0.5);
        assert_eq!(t.refine.cell, 2.0);
        assert_eq!(
            (
                t.walls.interior_min,
                t.walls.interior_max,
                t.walls.thickness_step
            ),
            (0.30, 0.60, 0.05)
        );
        assert_eq!(t.walls.exterior_thickness, 0.30);
        assert_eq!((t.walls.height_min, t.walls.height_step), (3.0, 0.1));
    }

    #[test]
    fn toml_round_trip_and_errors() {
        let c = Config::thesis();
        assert_eq!(Config::from_toml(&c.to_toml()).unwrap(), c);
        let partial = Config::from_toml("[placement]\nd1 = 0.5\n").unwrap();
        assert_eq!(partial.placement.d1, 0.5);
        assert_eq!(partial.placement.d2, 0.0762);
        assert!(Config::from_toml("[placement]\nd3 = 1\n").is_err());
        assert!(Config::from_toml("[placement]\nd1 = -1.0\n").is_err());
        let mut c = Config::default();
        c.set("adjust.mode=midpoint").unwrap();
        assert_eq!(c.adjust.mode, AdjustMode::Midpoint);
        c.set("refine.cell=2").unwrap();
        assert_eq!(c.refine.cell, 2.0);
        assert!(c.set("adjust.mode=sideways").is_err());
    }

    /// Issue 14: values that passed validation and then broke a stage.
    #[test]
    fn values_that_broke_stages_are_refused() {
        for (key, value) in [
            ("walls.interior_min", "nan"),
            ("placement.max_gap", "1e300"),
            ("placement.max_gap", "1e6"),
            ("placement.d2", "1e-9"),
            ("adjust.snap_range", "1e300"),
            ("walls.height_min", "1e300"),
            ("placement.d1", "inf"),
            ("characteristics.wall_cell", "1e-12"),
            ("refine.cell", "-1"),
            ("sanitize.extent", "1e30"),
        ] {
            let mut c = Config::default();
            c.set(&format!("{key}={value}")).unwrap();
            let e = c.validate().unwrap_err();
            assert!(e.starts_with(key), "{key}={value}: {e}");
        }
        assert!(Config::from_toml("[walls]\ninterior_min = nan\n").is_err());
    }

    /// Issue 14: `--d1 0.05 --d2 0.01` was refused whatever the order, because each
    /// assignment was validated alone.
    #[test]
    fn d1_and_d2_set_in_either_order() {
        for order in [
            ["placement.d1=0.05", "placement.d2=0.01"],
            ["placement.d2=0.01", "placement.d1=0.05"],
        ] {
            let mut c = Config::default();
            for a in order {
                c.set(a).unwrap();
            }
            c.validate().unwrap();
            assert_eq!((c.placement.d1, c.placement.d2), (0.05, 0.01));
        }
        let mut c = Config::default();
        c.set("placement.d2=0.5").unwrap();
        assert!(c
            .validate()
            .unwrap_err()
            .contains("must not exceed placement.d1"));
    }

    #[test]
    fn every_preset_is_valid() {
        Config::default().validate().unwrap();
        Config::thesis().validate().unwrap();
    }

    #[test]
    fn quantise_rounds_and_clamps() {
        assert_eq!(quantise(0.37, 0.05, 0.30, 0.60), 0.35);
        assert_eq!(quantise(0.12, 0.05, 0.30, 0.60), 0.30);
        assert_eq!(quantise(2.71, 0.1, 3.0, f64::INFINITY), 3.0);
        assert_eq!(quantise(0.1234, 0.01, 0.0, 1.0), 0.12);
    }
}
