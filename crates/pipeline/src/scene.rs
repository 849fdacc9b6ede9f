//! Preparation: the input clouds split by class and turned into the building frame.
//!
//! The frame's origin is a whole metre near the data's lower-left corner (so georeferenced
//! coordinates lose nothing) and its axes follow the dominant wall direction (see
//! [`crate::stages::orientation`]). Everything downstream works in this frame; only the final
//! model is turned back into world coordinates.

use crate::geometry::Grid;
use crate::{Config, Diagnostics, Input, PipelineError};
use rayon::prelude::*;
use spacewise_cloud::{Class, NO_SPACE};
use spacewise_model::geom::Frame;
use spacewise_model::Label;

/// Points of one class in the building frame, indexed.
#[derive(Debug, Clone)]
pub struct ClassPoints {
    pub xy: Vec<[f64; 2]>,
    pub z: Vec<f64>,
    pub grid: Grid,
}

impl ClassPoints {
    /// The points, indexed in 0.5 m cells.
    pub fn new(xy: Vec<[f64; 2]>, z: Vec<f64>) -> Self {
        let grid = Grid::new(&xy, 0.5);
        ClassPoints { xy, z, grid }
    }

    pub fn len(&self) -> usize {
        self.xy.len()
    }

    pub fn is_empty(&self) -> bool {
        self.xy.is_empty()
    }
}

/// The input in the building frame.
#[derive(Debug, Clone)]
pub struct Scene {
    pub frame: Frame,
    pub walls: ClassPoints,
    pub floor: ClassPoints,
    pub ceiling: ClassPoints,
    /// Furniture and other clutter: what may hide a wall from the scanner.
    pub clutter: ClassPoints,
    /// Points classed door or window (when the segmentation has those classes).
    pub openings: ClassPoints,
    /// Space labels, sorted; `rooms[i]` holds the labelled points of `labels[i]`.
    pub labels: Vec<Label>,
    pub rooms: Vec<Vec<[f64; 2]>>,
}

/// Whether a class belongs to one of the scene's point sets.
type ClassTest = fn(Class) -> bool;

/// Every `k`-th index for which `keep` holds, `k` chosen so that at most `max` remain (0: all).
fn thin(n: usize, keep: impl Fn(usize) -> bool + Sync, max: usize) -> Vec<usize> {
    every_kth((0..n).filter(|&i| keep(i)).collect(), max)
}

/// Every k-th of `all`, so that at most `max` remain (0: all of them).
fn every_kth(all: Vec<usize>, max: usize) -> Vec<usize> {
    if max == 0 || all.len() <= max {
        return all;
    }
    let k = all.len().div_ceil(max);
    all.into_iter().step_by(k).collect()
}

/// Splits the input by class and space, estimates the frame and moves everything into it.
pub fn prepare(
    input: &Input,
    cfg: &Config,
    diag: &mut Diagnostics,
) -> Result<Scene, PipelineError> {
    let sem = input.semantic;
    if sem.is_empty() {
        return Err(PipelineError::Empty(
            "the semantic cloud has no points".into(),
        ));
    }
    if !sem.unknown_codes.is_empty() {
        let list: Vec<String> = sem
            .unknown_codes
            .iter()
            .map(|(k, v)| format!("{k} ({v} points)"))
            .collect();
        diag.warn(format!(
            "class codes not in the class map were ignored: {}; map them with --classes",
            list.join(", ")
        ));
    }
    let bounds = sem.bounds().unwrap();
    let origin = [bounds[0][0].floor(), bounds[0][1].floor()];
    let pc = &cfg.prepare;
    // The classes' point indices (each class thinned on its own), found in parallel.
    let kinds: [(ClassTest, usize); 5] = [
        (|c| c == Class::Wall, pc.max_wall_points),
        (|c| c == Class::Floor, pc.max_surface_points),
        (|c| c == Class::Ceiling, pc.max_surface_points),
        (|c| c == Class::Clutter, pc.max_wall_points),
        (
            |c| matches!(c, Class::Door | Class::Window),
            pc.max_wall_points,
        ),
    ];
    let idx: Vec<Vec<usize>> = kinds
        .par_iter()
        .map(|(keep, max)| thin(sem.len(), |i| keep(sem.class[i]), *max))
        .collect();
    if idx[0].is_empty() {
        return Err(PipelineError::NoWalls);
    }
    let shifted = |i: usize| [sem.x[i] - origin[0], sem.y[i] - origin[1]];
    let wall_shifted: Vec<[f64; 2]> = idx[0].par_iter().map(|&i| shifted(i)).collect();
    let angle = if cfg.orientation.auto {
        crate::stages::orientation::dominant_angle(&wall_shifted)
    } else {
        cfg.orientation.angle_deg.to_radians()
    };
    let frame = Frame { origin, angle };
    let rot = Frame {
        origin: [0.0, 0.0],
        angle,
    };
    let class_points = |k: usize| -> ClassPoints {
        let xy: Vec<[f64; 2]> = if k == 0 {
            wall_shifted.par_iter().map(|&p| rot.to_local(p)).collect()
        } else {
            idx[k]
                .par_iter()
                .map(|&i| rot.to_local(shifted(i)))
                .collect()
        };
        let z: Vec<f64> = idx[k].par_iter().map(|&i| sem.z[i]).collect();
        ClassPoints::new(xy, z)
    };
    let mut classes: Vec<ClassPoints> = (0..5).into_par_iter().map(class_points).collect();
    let openings = classes.pop().unwrap();
    let clutter = classes.pop().unwrap();
    let ceiling = classes.pop().unwrap();
    let floor = classes.pop().unwrap();
    let walls = classes.pop().unwrap();

    // Space-labelled points: the space-wise cloud, or the floor/ceiling points of a combined one.
    let sp = input.spaces.unwrap_or(sem);
    let labelled = |i: usize| sp.space[i] != NO_SPACE;
    let use_class = input.spaces.is_none()
        || sp
            .class
            .iter()
            .any(|c| matches!(c, Class::Floor | Class::Ceiling));
    let mut pick: Vec<usize> = (0..sp.len())
        .filter(|&i| {
            labelled(i) && (!use_class || matches!(sp.class[i], Class::Floor | Class::Ceiling))
        })
        .collect();
    if pick.is_empty() {
        pick = (0..sp.len()).filter(|&i| labelled(i)).collect();
        if !pick.is_empty() && input.spaces.is_none() {
            diag.warn("no floor or ceiling point carries a space label; using every labelled point for the rooms".into());
        }
    }
    if pick.is_empty() {
        return Err(PipelineError::Empty(
            "no point carries a space label: give --spaces FILE, or a cloud with a space field"
                .into(),
        ));
    }
    // Every k-th labelled point past `prepare.max_space_points`, as the classes are thinned.
    let pick = every_kth(pick, cfg.prepare.max_space_points);
    let mut order: Vec<u32> = pick.iter().map(|&i| sp.space[i]).collect();
    order.sort_unstable();
    order.dedup();
    let mut labels: Vec<(Label, u32)> = order
        .iter()
        .map(|&s| (sp.labels.get(s).clone(), s))
        .collect();
    labels.sort();
    let mut slot = vec![usize::MAX; sp.labels.len()];
    for (k, (_, s)) in labels.iter().enumerate() {
        slot[*s as usize] = k;
    }
    let mut rooms = vec![Vec::new(); labels.len()];
    for &i in &pick {
        let p = rot.to_local([sp.x[i] - origin[0], sp.y[i] - origin[1]]);
        rooms[slot[sp.space[i] as usize]].push(p);
    }
    Ok(Scene {
        frame,
        walls,
        floor,
        ceiling,
        clutter,
        openings,
        labels: labels.into_iter().map(|(l, _)| l).collect(),
        rooms,
    })
}
