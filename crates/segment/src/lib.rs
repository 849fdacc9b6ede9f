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
//! A cloud of several storeys is first cut at its slabs ([`storeys`]: bands of heights that
//! no point fills between a ceiling and the next floor); stages 1 to 3 run storey by storey on
//! each storey's points (its own sample of at most `max_points`), the rooms numbered on from the
//! lowest storey, and stage 4 labels every point against its storey's maps.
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
pub mod storeys;
pub mod strays;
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
    #[error("the cloud spans {span:.1} m in height, more than one storey (segment.max_height_span = {max} m): crop it to one storey, or, if its up axis is y, turn it (`--up y`)")]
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
    /// One storey of a cloud of several could not be segmented.
    #[error("{name}: {source}")]
    Storey {
        name: String,
        source: Box<SegmentError>,
    },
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
    /// Heights (m) at which the cloud was cut into storeys, lowest first (empty: one storey).
    pub cuts: Vec<f64>,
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
pub fn unlabelled<'a>(cloud: impl Into<spacewise_cloud::Points<'a>>) -> Option<&'static str> {
    let cloud = cloud.into();
    // The classes present, as bits; the scan stops once walls and another class are seen
    // (a labelled cloud: the answer then rests on the spaces), not counting every point.
    let wall = 1u16 << Class::Wall as u8;
    let mut seen = 0u16;
    for &c in cloud.class {
        seen |= 1 << c as u8;
        if seen & wall != 0 && seen.count_ones() > 1 {
            break;
        }
    }
    if seen & !(1 << Class::Other as u8) == 0 {
        Some("no point has a class")
    } else if seen.count_ones() == 1 {
        Some("every point has the same class")
    } else if seen & wall == 0 {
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

/// Every k-th point is sampled so that at most about `max` of `n` are (0: all).
fn sample_step(n: usize, max: usize) -> usize {
    if max == 0 {
        1
    } else {
        n.div_ceil(max).max(1)
    }
}

/// Stage reports of the storeys: one per stage, times summed, notes joined (prefixed with the
/// storey's name when there are several); `progress` is called when a stage's last storey is
/// done.
struct Stages<'a> {
    list: Vec<Stage>,
    parts: usize,
    progress: &'a mut dyn FnMut(&'static str),
}

impl Stages<'_> {
    fn end(&mut self, part: usize, name: &'static str, t: Instant, note: String) {
        let seconds = t.elapsed().as_secs_f64();
        let note = if self.parts > 1 {
            format!("{}: {note}", storey_name(part))
        } else {
            note
        };
        tracing::info!(stage = name, ms = seconds * 1e3, "{note}");
        match self.list.iter_mut().find(|s| s.name == name) {
            Some(s) => {
                s.seconds += seconds;
                s.note = format!("{}; {note}", s.note);
            }
            None => self.list.push(Stage {
                name,
                seconds,
                note,
            }),
        }
        if part + 1 == self.parts {
            (self.progress)(name);
        }
    }
}

/// The name of storey `k` (as the pipeline's storeys name them).
fn storey_name(k: usize) -> String {
    format!("Level {k}")
}

/// The maps of one storey (or of the whole cloud), against which its points are labelled.
struct PartMaps {
    levels: levels::Levels,
    raster: grid::Raster,
    wall: Vec<bool>,
    map: rooms::RoomMap,
    stations: Vec<[f64; 3]>,
    floor_levels: Vec<f64>,
    ceiling_levels: Vec<f64>,
    warnings: Vec<String>,
}

/// [`segment`], calling `progress` with each stage's name as it ends (for progress bars).
///
/// A cloud of several storeys (bands of heights no point fills between them: the slabs, see
/// [`storeys`]) is segmented storey by storey; its rooms are numbered on from the lowest
/// storey, and the notes and warnings name each storey (`Level 0`, ...).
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
    if let Some(keep) = strays::keep(&cloud.x, &cloud.y, &cloud.z, p) {
        return segment_kept(cloud, &keep, seeds, p, progress);
    }
    segment_storeys(cloud, seeds, p, progress)
}

/// [`segment_with`] of the points `keep` says are the building's; the strays are left
/// [`Class::Other`] in no space, and counted in a warning.
fn segment_kept(
    cloud: &mut PointCloud,
    keep: &[bool],
    seeds: &Seeds,
    p: &Params,
    progress: &mut dyn FnMut(&'static str),
) -> Result<Segmentation, SegmentError> {
    let kept: Vec<usize> = (0..cloud.len()).filter(|&i| keep[i]).collect();
    if kept.is_empty() {
        return Err(SegmentError::NotFinite);
    }
    let mut sub = PointCloud::default();
    for &i in &kept {
        sub.push(
            [cloud.x[i], cloud.y[i], cloud.z[i]],
            Class::Other,
            spacewise_cloud::NO_SPACE,
        );
    }
    let scans: Vec<u32>;
    let seeds = match seeds {
        Seeds::Scans(s) => {
            scans = kept.iter().map(|&i| s[i]).collect();
            Seeds::Scans(&scans)
        }
        Seeds::Stations(s) => Seeds::Stations(s),
        Seeds::None => Seeds::None,
    };
    let mut out = segment_storeys(&mut sub, &seeds, p, progress)?;
    cloud.class.fill(Class::Other);
    cloud.space.fill(spacewise_cloud::NO_SPACE);
    for (j, &i) in kept.iter().enumerate() {
        cloud.class[i] = sub.class[j];
        cloud.space[i] = sub.space[j];
    }
    cloud.labels = std::mem::take(&mut sub.labels);
    let strays = cloud.len() - kept.len();
    *out.classes.entry(Class::Other).or_insert(0) += strays;
    out.warnings.insert(
        0,
        format!(
            "{strays} points ({:.1} %) dropped as clearly not the building: far from it in plan \
             or above or below its heights (segment.stray_cell, stray_share, stray_gap)",
            100.0 * strays as f64 / cloud.len() as f64
        ),
    );
    Ok(out)
}

/// [`segment_with`] of a cloud without strays: storey by storey.
fn segment_storeys(
    cloud: &mut PointCloud,
    seeds: &Seeds,
    p: &Params,
    progress: &mut dyn FnMut(&'static str),
) -> Result<Segmentation, SegmentError> {
    let n = cloud.len();
    // The storeys: where the sampled heights leave a slab's gap.
    let t = Instant::now();
    let mut z: Vec<f64> = (0..n)
        .step_by(sample_step(n, p.max_points))
        .map(|i| cloud.z[i])
        .filter(|v| v.is_finite())
        .collect();
    if z.is_empty() {
        return Err(SegmentError::NotFinite);
    }
    let cuts = storeys::cuts(&mut z, p);
    drop(z);
    let parts = cuts.len() + 1;
    let counts = if parts == 1 {
        vec![n]
    } else {
        let mut c = vec![0; parts];
        for &v in &cloud.z {
            c[storeys::part_at(&cuts, v)] += 1;
        }
        c
    };
    let mut stages = Stages {
        list: Vec::new(),
        parts,
        progress,
    };
    let mut maps = Vec::with_capacity(parts);
    for (k, &count) in counts.iter().enumerate() {
        let m = part_maps(cloud, &cuts, k, count, seeds, p, &mut stages, t).map_err(
            |e| match parts {
                1 => e,
                _ => SegmentError::Storey {
                    name: storey_name(k),
                    source: Box::new(e),
                },
            },
        )?;
        maps.push(m);
    }

    // Every point's class and space.
    let t = Instant::now();
    let offsets: Vec<u32> = maps
        .iter()
        .scan(0, |o, m| {
            let at = *o;
            *o += m.map.rooms as u32;
            Some(at)
        })
        .collect();
    let rooms: usize = maps.iter().map(|m| m.map.rooms).sum();
    let labels: Vec<Label> = (1..=rooms as i64).map(Label::Int).collect();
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
            let part = storeys::part_at(&cuts, z);
            let m = &maps[part];
            let k = m.raster.index(x, y);
            *class = match m.levels.classify(x, y, z) {
                Some(c) => c,
                None if k.is_some_and(|k| m.wall[k]) => Class::Wall,
                None => Class::Clutter,
            };
            *space = match (*class, k) {
                (Class::Floor | Class::Ceiling, Some(k)) if m.map.label[k] != grid::NONE => {
                    m.map.label[k] + offsets[part]
                }
                _ => NO_SPACE,
            };
        });
    cloud.labels = table;
    cloud.unknown_codes.clear();
    let classes = cloud.class_histogram();
    let pairs = maps
        .iter()
        .zip(&offsets)
        .flat_map(|(m, &o)| {
            let o = o as usize;
            m.map.pairs.iter().map(move |&(a, b)| (a + o, b + o))
        })
        .collect();
    let adjacency = Adjacency {
        labels: labels.clone(),
        pairs,
        warnings: Vec::new(),
    };
    stages.parts = 1;
    stages.end(
        0,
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
    let mut warnings = Vec::new();
    for (k, m) in maps.iter().enumerate() {
        for w in &m.warnings {
            warnings.push(match parts {
                1 => w.clone(),
                _ => format!("{}: {w}", storey_name(k)),
            });
        }
    }
    for w in &warnings {
        tracing::warn!("{w}");
    }
    let sorted = |f: fn(&PartMaps) -> &Vec<f64>| {
        let mut v: Vec<f64> = maps.iter().flat_map(|m| f(m).iter().copied()).collect();
        v.sort_by(f64::total_cmp);
        v
    };
    let tolerance = |f: fn(&levels::Levels) -> f64| {
        maps.iter()
            .map(|m| f(&m.levels))
            .fold(f64::NEG_INFINITY, f64::max)
    };
    Ok(Segmentation {
        rooms,
        adjacency,
        station_rooms: maps
            .iter()
            .zip(&offsets)
            .flat_map(|(m, &o)| {
                m.map
                    .station_room
                    .iter()
                    .map(move |r| r.map(|r| Label::Int(r as i64 + o as i64 + 1)))
            })
            .collect(),
        stations: maps
            .iter()
            .flat_map(|m| m.stations.iter().copied())
            .collect(),
        areas: maps
            .iter()
            .flat_map(|m| m.map.areas.iter().copied())
            .collect(),
        floor_levels: sorted(|m| &m.floor_levels),
        ceiling_levels: sorted(|m| &m.ceiling_levels),
        floor_tolerance: tolerance(|l| l.floor_tolerance),
        ceiling_tolerance: tolerance(|l| l.ceiling_tolerance),
        cuts,
        classes,
        warnings,
        stages: stages.list,
    })
}

/// The maps of storey `part` (the points between `cuts` of it; `count` of them): levels, walls
/// and rooms, built from a sample of at most about `max_points` of its points. The first
/// storey's `segment levels` stage counts from `t0` (when the storeys were found).
#[allow(clippy::too_many_arguments)]
fn part_maps(
    cloud: &PointCloud,
    cuts: &[f64],
    part: usize,
    count: usize,
    seeds: &Seeds,
    p: &Params,
    stages: &mut Stages,
    t0: Instant,
) -> Result<PartMaps, SegmentError> {
    let mut warnings = Vec::new();
    // The sample the maps are built from, and its robust extent.
    let t = if part == 0 { t0 } else { Instant::now() };
    let n = cloud.len();
    let step = sample_step(count, p.max_points);
    let mut sample: Vec<usize> = if cuts.is_empty() {
        (0..n).step_by(step).collect()
    } else {
        (0..n)
            .filter(|&i| storeys::part_at(cuts, cloud.z[i]) == part)
            .step_by(step)
            .collect()
    };
    let mut pts: Vec<[f64; 3]> = sample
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
    // No denser than `max_density` over the plan.
    let most = p.max_density * (bx[1] - bx[0]) * (by[1] - by[0]);
    if p.max_density > 0.0 && (pts.len() as f64) > most.max(1000.0) {
        let k = (pts.len() as f64 / most.max(1000.0)).ceil() as usize;
        sample = sample.into_iter().step_by(k).collect();
        pts = pts.into_iter().step_by(k).collect();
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
    let storeys = match cuts {
        [] => String::new(),
        _ => format!(
            "{} storeys, cut at {:?} m; ",
            cuts.len() + 1,
            cuts.iter()
                .map(|c| (c * 100.0).round() / 100.0)
                .collect::<Vec<_>>()
        ),
    };
    stages.end(
        part,
        "segment levels",
        t,
        format!(
            "{}{} of {count} points sampled; floor at {:?} m, ceilings at {:?} m; bands ±{:.3} m (floor), ±{:.3} m (ceiling)",
            if part == 0 { storeys.as_str() } else { "" },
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
    drop(rest);
    drop(ceiling_xy);
    let wall_cells = wall.iter().filter(|&&w| w).count();
    if wall_cells == 0 {
        return Err(SegmentError::NoWalls);
    }
    stages.end(
        part,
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
        Seeds::Stations(s) => s
            .iter()
            .filter(|s| cuts.is_empty() || storeys::part_at(cuts, s[2]) == part)
            .copied()
            .collect(),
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
    // A storey of a building whose stations all stand on other storeys is split at necks.
    let seeded = !matches!(seeds, Seeds::None) && (cuts.is_empty() || !plan.is_empty());
    let map = rooms::find(
        &raster,
        &wall,
        &covered,
        &floor_xy,
        seeded.then_some(&plan[..]),
        p,
    );
    warnings.extend(map.warnings.iter().cloned());
    if map.rooms == 0 {
        return Err(SegmentError::NoRooms);
    }
    stages.end(
        part,
        "segment rooms",
        t,
        format!(
            "{} rooms ({}), {} adjacent pairs",
            map.rooms,
            if seeded {
                format!("seeded by {} stations", stations.len())
            } else {
                "no stations: split at door-width necks".to_string()
            },
            map.pairs.len()
        ),
    );
    Ok(PartMaps {
        levels,
        raster,
        wall,
        map,
        stations,
        floor_levels,
        ceiling_levels,
        warnings,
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
