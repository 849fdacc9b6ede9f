//! Segmentation of an unlabelled indoor scan: every point's class (wall, floor, ceiling,
//! clutter) and, for floor and ceiling points, its space (room), found from geometry alone, so
//! that a raw cloud from a scanner or a registration tool goes through the thesis's pipeline
//! as a labelled one does.
//!
//! [`segment`] fills `class` and `space` of a [`PointCloud`] in place and returns the rooms'
//! adjacency; nothing else in the cloud changes, so `spacewise_pipeline::reconstruct` runs on it
//! unchanged. No file I/O; deterministic (same cloud and parameters, same labels).
//!
//! # Algorithm
//! Four stages, each a module with its own description, on maps built from at most
//! [`Params::max_points`] points (every k-th), against which every point is then classified:
//!
//! 1. [`levels`]: floor and ceiling levels per region, as sharp peaks of local height
//!    histograms (several ceiling heights and false ceilings allowed); points within a measured
//!    tolerance of a level seen at their place are floor or ceiling.
//! 2. [`walls`]: the rest is projected onto a plan raster; columns that stand from the floor to
//!    the ceiling above them are walls (with hysteresis for columns hidden below by furniture,
//!    doors and windows); everything else is clutter.
//! 3. [`rooms`]: the free space (under the seen ceiling, or floor) minus the walls, split at door-width
//!    necks, falls into rooms; scan stations, when known, seed them (pieces without a station
//!    join the room they open into); tiny rooms join their neighbour; adjacency from the walls
//!    between rooms.
//! 4. Labelling: each floor and ceiling point takes the room of its plan cell.
//!
//! Stations come from E57 scan poses, a stations file, or are estimated, one per scan, where a
//! scan's ceiling points are densest (right above the scanner; [`Seeds::Scans`]).
//!
//! Nothing assumes walls to be axis-aligned or a storey to have a dominant direction: every map
//! is a raster over the plan, and every operation on it (distance transforms, discs, 4- and
//! 8-connectivity) treats all directions alike.
//!
//! ```
//! use spacewise_cloud::{Class, PointCloud, NO_SPACE};
//! use spacewise_segment::{segment, Params, Seeds};
//! // Two 4 x 3 m rooms with a 2.6 m ceiling, separated by a wall at x = 4 with a door.
//! let mut c = PointCloud::default();
//! let mut push = |p: [f64; 3]| c.push(p, Class::Other, NO_SPACE);
//! for i in 0..160 { for j in 0..60 {
//!     let (x, y) = (i as f64 * 0.05 + 0.025, j as f64 * 0.05 + 0.025);
//!     if (x - 4.0).abs() > 0.06 { push([x, y, 0.0]); push([x, y, 2.6]); }
//! } }
//! for k in 0..260 {
//!     let z = k as f64 * 0.01;
//!     for s in 0..160 { let x = s as f64 * 0.05; push([x, 0.0, z]); push([x, 3.0, z]); }
//!     for s in 0..60 {
//!         let y = s as f64 * 0.05;
//!         push([0.0, y, z]);
//!         push([8.0, y, z]);
//!         if !((1.0..1.9).contains(&y) && z < 2.1) { push([3.95, y, z]); push([4.05, y, z]); }
//!     }
//! }
//! let seg = segment(&mut c, &Seeds::None, &Params::default()).unwrap();
//! assert_eq!(seg.rooms, 2);
//! assert_eq!(seg.adjacency.pairs.len(), 1);
//! // The floor point at (2.025, 1.525) is floor, in a room; the ceiling above it too.
//! let i = 2 * (40 * 60 + 30);
//! assert_eq!((c.x[i], c.y[i], c.class[i]), (2.025, 1.525, Class::Floor));
//! assert_eq!(c.class[i + 1], Class::Ceiling);
//! assert_ne!(c.space[i], NO_SPACE);
//! assert_eq!(c.space[i], c.space[i + 1]);
//! ```

pub mod grid;
pub mod levels;
pub mod params;
pub mod rooms;
pub mod walls;

pub use params::Params;

use rayon::prelude::*;
use spacewise_cloud::{Adjacency, Class, Labels, PointCloud, NO_SPACE};
use spacewise_model::Label;
use std::collections::BTreeMap;
use std::time::Instant;

/// What seeds the rooms.
#[derive(Debug, Clone, Copy)]
pub enum Seeds<'a> {
    /// Nothing: rooms from the free space alone, split at door-width necks.
    None,
    /// Scanner positions (x, y, z in the cloud's coordinates), one room each at most.
    Stations(&'a [[f64; 3]]),
    /// The scan (0, 1, ...) each point came from; each scan's station is estimated where its
    /// ceiling points are densest.
    Scans(&'a [u32]),
}

/// Why a cloud could not be segmented; no labels are written then.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SegmentError {
    #[error("the cloud has no points")]
    Empty,
    #[error("the cloud's coordinates are not finite numbers")]
    NotFinite,
    #[error("the cloud spans {span:.1} m in height, more than one storey (segment.max_height_span = {max} m): crop it to one storey")]
    TooTall { span: f64, max: f64 },
    #[error("no floor found: no horizontal surface stands out in the heights of the points (is this an indoor scan of a storey?)")]
    NoFloor,
    #[error("no ceiling found at least {min} m above the floor: a storey needs its ceiling scanned (see segment.min_room_height)")]
    NoCeiling { min: f64 },
    #[error("no walls found: no vertical surface stands from the floor to the ceiling (see segment.wall_height_share and segment.wall_top_gap)")]
    NoWalls,
    #[error("no rooms found: no region of free space is enclosed by walls and at least segment.min_room_width wide")]
    NoRooms,
    #[error("{given} scan numbers for a cloud of {points} points: give one per point")]
    ScanCount { given: usize, points: usize },
    #[error("invalid segmentation parameters: {0}")]
    Params(String),
}

/// Timing and a one-line note of one stage.
#[derive(Debug, Clone)]
pub struct Stage {
    pub name: &'static str,
    pub seconds: f64,
    pub note: String,
}

/// The stages, in the order [`segment_with`] reports them.
pub const STAGES: [&str; 4] = [
    "segment levels",
    "segment walls",
    "segment rooms",
    "segment labels",
];

/// What the segmentation found besides the labels it wrote.
#[derive(Debug, Clone)]
pub struct Segmentation {
    /// Rooms found; the cloud's spaces are labelled 1 to `rooms`.
    pub rooms: usize,
    /// Rooms sharing a wall (or an opening), by their labels.
    pub adjacency: Adjacency,
    /// The stations used (given, or estimated from the scans), and the room each seeded.
    pub stations: Vec<[f64; 3]>,
    pub station_rooms: Vec<Option<Label>>,
    /// Floor area (m²) of each room's free space, by label order.
    pub areas: Vec<f64>,
    /// The distinct floor and ceiling levels found (m).
    pub floor_levels: Vec<f64>,
    pub ceiling_levels: Vec<f64>,
    /// Half-widths (m) of the floor and ceiling bands.
    pub floor_tolerance: f64,
    pub ceiling_tolerance: f64,
    /// Points per class written.
    pub classes: BTreeMap<Class, usize>,
    pub warnings: Vec<String>,
    pub stages: Vec<Stage>,
}

/// Why `cloud` needs segmenting before the pipeline can use it, or `None` when it is labelled
/// (some wall points, and some points with a space). A raw scan has no classes at all (every
/// point [`Class::Other`]), or one code for every point (LAS "never classified").
///
/// ```
/// use spacewise_cloud::{Class, PointCloud, NO_SPACE};
/// let mut c = PointCloud::default();
/// c.push([0.0, 0.0, 0.0], Class::Other, NO_SPACE);
/// assert_eq!(spacewise_segment::unlabelled(&c).unwrap(), "no point has a class");
/// c.class[0] = Class::Wall;
/// assert_eq!(spacewise_segment::unlabelled(&c).unwrap(), "every point has the same class");
/// c.push([1.0, 0.0, 0.0], Class::Floor, NO_SPACE);
/// assert_eq!(spacewise_segment::unlabelled(&c).unwrap(), "no point has a space");
/// ```
pub fn unlabelled(cloud: &PointCloud) -> Option<&'static str> {
    let classes = cloud.class_histogram();
    if classes.keys().all(|c| *c == Class::Other) {
        Some("no point has a class")
    } else if classes.len() == 1 {
        Some("every point has the same class")
    } else if !classes.contains_key(&Class::Wall) {
        Some("no point is classed wall")
    } else if cloud.space.iter().all(|&s| s == NO_SPACE) {
        Some("no point has a space")
    } else {
        None
    }
}

/// Runs the segmentation, writing `class` and `space` of every point of `cloud`.
pub fn segment(
    cloud: &mut PointCloud,
    seeds: &Seeds,
    p: &Params,
) -> Result<Segmentation, SegmentError> {
    segment_with(cloud, seeds, p, &mut |_| {})
}

/// The `q` quantile of `v` (reordered).
fn quantile(v: &mut [f64], q: f64) -> f64 {
    let k = ((v.len() - 1) as f64 * q).round() as usize;
    *v.select_nth_unstable_by(k, |a, b| a.total_cmp(b)).1
}

fn stage(
    stages: &mut Vec<Stage>,
    progress: &mut dyn FnMut(&'static str),
    name: &'static str,
    t: Instant,
    note: String,
) {
    let seconds = t.elapsed().as_secs_f64();
    tracing::info!(stage = name, ms = seconds * 1e3, "{note}");
    stages.push(Stage {
        name,
        seconds,
        note,
    });
    progress(name);
}

/// [`segment`], calling `progress` with each stage's name as it ends (for progress bars).
pub fn segment_with(
    cloud: &mut PointCloud,
    seeds: &Seeds,
    p: &Params,
    progress: &mut dyn FnMut(&'static str),
) -> Result<Segmentation, SegmentError> {
    p.validate().map_err(SegmentError::Params)?;
    let n = cloud.len();
    if n == 0 {
        return Err(SegmentError::Empty);
    }
    if let Seeds::Scans(s) = seeds {
        if s.len() != n {
            return Err(SegmentError::ScanCount {
                given: s.len(),
                points: n,
            });
        }
    }
    let mut stages = Vec::new();
    let mut warnings = Vec::new();

    // The sample the maps are built from, and its robust extent.
    let t = Instant::now();
    let step = if p.max_points == 0 {
        1
    } else {
        n.div_ceil(p.max_points)
    };
    let sample: Vec<usize> = (0..n).step_by(step).collect();
    let pts: Vec<[f64; 3]> = sample
        .iter()
        .map(|&i| [cloud.x[i], cloud.y[i], cloud.z[i]])
        .collect();
    let axis = |k: usize, q: f64| -> [f64; 2] {
        let mut v: Vec<f64> = pts.iter().map(|p| p[k]).filter(|v| v.is_finite()).collect();
        if v.is_empty() {
            return [f64::NAN; 2];
        }
        [quantile(&mut v, q), quantile(&mut v, 1.0 - q)]
    };
    let (bx, by, bz) = (axis(0, 0.001), axis(1, 0.001), axis(2, 0.002));
    if [bx, by, bz].iter().flatten().any(|v| !v.is_finite()) {
        return Err(SegmentError::NotFinite);
    }
    if bz[1] - bz[0] > p.max_height_span {
        return Err(SegmentError::TooTall {
            span: bz[1] - bz[0],
            max: p.max_height_span,
        });
    }
    let lo = [bx[0] - 1.0, by[0] - 1.0];
    let hi = [bx[1] + 1.0, by[1] + 1.0];
    let z_range = [bz[0] - 0.5, bz[1] + 0.5];
    let levels = levels::Levels::find(&pts, lo, hi, z_range, p).ok_or(SegmentError::NoFloor)?;
    let (floor_levels, ceiling_levels) = levels.summary();
    if ceiling_levels.is_empty() {
        return Err(SegmentError::NoCeiling {
            min: p.min_room_height,
        });
    }
    let sample_class: Vec<Option<Class>> = pts
        .par_iter()
        .map(|q| levels.classify(q[0], q[1], q[2]))
        .collect();
    stage(
        &mut stages,
        progress,
        "segment levels",
        t,
        format!(
            "{} of {n} points sampled; floor at {:?} m, ceilings at {:?} m; bands ±{:.3} m (floor), ±{:.3} m (ceiling)",
            pts.len(),
            floor_levels,
            ceiling_levels,
            levels.floor_tolerance,
            levels.ceiling_tolerance
        ),
    );

    // Walls.
    let t = Instant::now();
    let mut cell = p.wall_cell;
    while grid::Raster::new(lo, hi, cell).len() > p.max_plan_cells {
        cell *= 1.25;
    }
    if cell > p.wall_cell {
        warnings.push(format!(
            "the storey spans {:.0} x {:.0} m: its plan is mapped in cells of {:.3} m instead of segment.wall_cell = {} m (segment.max_plan_cells)",
            hi[0] - lo[0],
            hi[1] - lo[1],
            cell,
            p.wall_cell
        ));
    }
    let raster = grid::Raster::new(lo, hi, cell);
    let rest: Vec<[f64; 3]> = pts
        .iter()
        .zip(&sample_class)
        .filter(|(_, c)| c.is_none())
        .map(|(q, _)| *q)
        .collect();
    let surface = |want: Class| -> Vec<[f64; 2]> {
        pts.iter()
            .zip(&sample_class)
            .filter(|(_, c)| **c == Some(want))
            .map(|(q, _)| [q[0], q[1]])
            .collect()
    };
    let (ceiling_xy, floor_xy) = (surface(Class::Ceiling), surface(Class::Floor));
    let walls::WallMap { wall, covered } = walls::find(&rest, &ceiling_xy, &raster, &levels, p);
    let wall_cells = wall.iter().filter(|&&w| w).count();
    if wall_cells == 0 {
        return Err(SegmentError::NoWalls);
    }
    stage(
        &mut stages,
        progress,
        "segment walls",
        t,
        format!(
            "{wall_cells} wall cells of {:.2} m ({:.0} m² of plan)",
            cell,
            wall_cells as f64 * cell * cell
        ),
    );

    // Rooms.
    let t = Instant::now();
    let stations: Vec<[f64; 3]> = match seeds {
        Seeds::None => Vec::new(),
        Seeds::Stations(s) => s.to_vec(),
        Seeds::Scans(scan_of) => estimate_stations(
            &pts,
            &sample,
            &sample_class,
            scan_of,
            &levels,
            &mut warnings,
        ),
    };
    let plan: Vec<[f64; 2]> = stations.iter().map(|s| [s[0], s[1]]).collect();
    let map = rooms::find(
        &raster,
        &wall,
        &covered,
        &floor_xy,
        (!matches!(seeds, Seeds::None)).then_some(&plan[..]),
        p,
    );
    warnings.extend(map.warnings.iter().cloned());
    if map.rooms == 0 {
        return Err(SegmentError::NoRooms);
    }
    let labels: Vec<Label> = (1..=map.rooms as i64).map(Label::Int).collect();
    stage(
        &mut stages,
        progress,
        "segment rooms",
        t,
        format!(
            "{} rooms ({}), {} adjacent pairs",
            map.rooms,
            match seeds {
                Seeds::None => "no stations: split at door-width necks".to_string(),
                _ => format!("seeded by {} stations", stations.len()),
            },
            map.pairs.len()
        ),
    );

    // Every point's class and space.
    let t = Instant::now();
    let mut table = Labels::default();
    for l in &labels {
        table.intern(l.clone());
    }
    let (xs, ys, zs) = (&cloud.x, &cloud.y, &cloud.z);
    cloud
        .class
        .par_iter_mut()
        .zip(cloud.space.par_iter_mut())
        .enumerate()
        .for_each(|(i, (class, space))| {
            let (x, y, z) = (xs[i], ys[i], zs[i]);
            let k = raster.index(x, y);
            let level = if i % step == 0 {
                sample_class[i / step]
            } else {
                levels.classify(x, y, z)
            };
            *class = match level {
                Some(c) => c,
                None if k.is_some_and(|k| wall[k]) => Class::Wall,
                None => Class::Clutter,
            };
            *space = match (*class, k) {
                (Class::Floor | Class::Ceiling, Some(k)) if map.label[k] != grid::NONE => {
                    map.label[k]
                }
                _ => NO_SPACE,
            };
        });
    cloud.labels = table;
    cloud.unknown_codes.clear();
    let classes = cloud.class_histogram();
    let adjacency = Adjacency {
        labels: labels.clone(),
        pairs: map.pairs.iter().copied().collect(),
        warnings: Vec::new(),
    };
    stage(
        &mut stages,
        progress,
        "segment labels",
        t,
        format!(
            "{} wall, {} floor, {} ceiling, {} clutter points",
            classes.get(&Class::Wall).unwrap_or(&0),
            classes.get(&Class::Floor).unwrap_or(&0),
            classes.get(&Class::Ceiling).unwrap_or(&0),
            classes.get(&Class::Clutter).unwrap_or(&0)
        ),
    );
    for w in &warnings {
        tracing::warn!("{w}");
    }
    Ok(Segmentation {
        rooms: map.rooms,
        adjacency,
        station_rooms: map
            .station_room
            .iter()
            .map(|r| r.map(|r| labels[r].clone()))
            .collect(),
        stations,
        areas: map.areas,
        floor_levels,
        ceiling_levels,
        floor_tolerance: levels.floor_tolerance,
        ceiling_tolerance: levels.ceiling_tolerance,
        classes,
        warnings,
        stages,
    })
}

/// One station per scan: above the densest 0.75 m square of the scan's ceiling points (a
/// scanner sees the ceiling right above it most densely), at its floor's level plus 1.5 m.
fn estimate_stations(
    pts: &[[f64; 3]],
    sample: &[usize],
    class: &[Option<Class>],
    scan_of: &[u32],
    levels: &levels::Levels,
    warnings: &mut Vec<String>,
) -> Vec<[f64; 3]> {
    let cell = 0.25;
    let key = |q: &[f64; 3]| ((q[0] / cell).floor() as i64, (q[1] / cell).floor() as i64);
    let mut density: BTreeMap<u32, BTreeMap<(i64, i64), u32>> = BTreeMap::new();
    for (s, (q, c)) in sample.iter().zip(pts.iter().zip(class)) {
        if *c == Some(Class::Ceiling) {
            *density
                .entry(scan_of[*s])
                .or_default()
                .entry(key(q))
                .or_insert(0) += 1;
        }
    }
    let present: std::collections::BTreeSet<u32> = sample.iter().map(|&i| scan_of[i]).collect();
    let mut out = Vec::new();
    for s in present {
        let Some(d) = density.get(&s) else {
            warnings.push(format!(
                "scan {}: no ceiling points, so no station could be placed",
                s + 1
            ));
            continue;
        };
        let best = d
            .keys()
            .map(|&(i, j)| {
                let sum: u32 = (-1..=1)
                    .flat_map(|a| (-1..=1).map(move |b| (i + a, j + b)))
                    .filter_map(|k| d.get(&k))
                    .sum();
                (sum, std::cmp::Reverse((i, j)))
            })
            .max()
            .map(|(_, std::cmp::Reverse(k))| k);
        if let Some((i, j)) = best {
            let (x, y) = ((i as f64 + 0.5) * cell, (j as f64 + 0.5) * cell);
            let z = levels.floor_at(x, y).unwrap_or(0.0) + 1.5;
            out.push([x, y, z]);
        }
    }
    out
}
