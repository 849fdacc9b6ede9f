//! Preparation: the input clouds split by class and turned into the building frame.
//!
//! The frame's origin is a whole metre near the data's lower-left corner (so georeferenced
//! coordinates lose nothing) and its axes follow the dominant wall direction (see
//! [`crate::stages::orientation`]). Everything downstream works in this frame; only the final
//! model is turned back into world coordinates.

use crate::geometry::Grid;
use crate::{Config, Diagnostics, Input, PipelineError};
use spacewise_cloud::{Class, PointCloud, NO_SPACE};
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

/// Every `k`-th index for which `keep` holds, `k` chosen so that at most `max` remain (0: all).
fn thin(n: usize, keep: impl Fn(usize) -> bool, max: usize) -> Vec<usize> {
    let all: Vec<usize> = (0..n).filter(|&i| keep(i)).collect();
    if max == 0 || all.len() <= max {
        return all;
    }
    let k = all.len().div_ceil(max);
    all.into_iter().step_by(k).collect()
}

fn world_xy(c: &PointCloud, keep: impl Fn(usize) -> bool, max: usize) -> (Vec<[f64; 2]>, Vec<f64>) {
    let idx = thin(c.len(), keep, max);
    (
        idx.iter().map(|&i| [c.x[i], c.y[i]]).collect(),
        idx.iter().map(|&i| c.z[i]).collect(),
    )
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
    let (wall_xy, wall_z) = world_xy(sem, |i| sem.class[i] == Class::Wall, pc.max_wall_points);
    if wall_xy.is_empty() {
        return Err(PipelineError::NoWalls);
    }
    let shift = |v: Vec<[f64; 2]>| -> Vec<[f64; 2]> {
        v.into_iter()
            .map(|p| [p[0] - origin[0], p[1] - origin[1]])
            .collect()
    };
    let wall_shifted = shift(wall_xy);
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
    let to_frame =
        |v: Vec<[f64; 2]>| -> Vec<[f64; 2]> { v.into_iter().map(|p| rot.to_local(p)).collect() };
    let walls = ClassPoints::new(to_frame(wall_shifted), wall_z);
    let (f_xy, f_z) = world_xy(sem, |i| sem.class[i] == Class::Floor, pc.max_surface_points);
    let floor = ClassPoints::new(to_frame(shift(f_xy)), f_z);
    let (c_xy, c_z) = world_xy(
        sem,
        |i| sem.class[i] == Class::Ceiling,
        pc.max_surface_points,
    );
    let ceiling = ClassPoints::new(to_frame(shift(c_xy)), c_z);
    let (k_xy, k_z) = world_xy(sem, |i| sem.class[i] == Class::Clutter, pc.max_wall_points);
    let clutter = ClassPoints::new(to_frame(shift(k_xy)), k_z);
    let (o_xy, o_z) = world_xy(
        sem,
        |i| matches!(sem.class[i], Class::Door | Class::Window),
        pc.max_wall_points,
    );
    let openings = ClassPoints::new(to_frame(shift(o_xy)), o_z);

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
