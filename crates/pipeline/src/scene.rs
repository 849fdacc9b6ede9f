//! Preparation: the input clouds split by class and turned into the building frame.
//!
//! The frame's origin is a whole metre near the data's lower-left corner (so georeferenced
//! coordinates lose nothing) and its axes follow the dominant wall direction (see
//! [`crate::stages::orientation`]). Everything downstream works in this frame; only the final
//! model is turned back into world coordinates.

use crate::geometry::Grid;
use crate::{Config, Diagnostics, Input, PipelineError};
use rayon::prelude::*;
use spacewise_cloud::{Class, Points, NO_SPACE};
use spacewise_model::geom::Frame;
use spacewise_model::Label;
use std::sync::OnceLock;

/// Points of one class in the building frame, indexed.
#[derive(Debug, Clone)]
pub struct ClassPoints {
    pub xy: Vec<[f64; 2]>,
    pub z: Vec<f64>,
    pub grid: Grid,
    /// The points in the grid's cell order, made when first asked for ([`ClassPoints::packed`]).
    packed: OnceLock<Packed>,
}

/// Points in a grid's cell order: `xy[k]` and `z[k]` are those of the point `grid.items()[k]`,
/// so that a scan of a band by [`Grid::for_each_slot_in`] reads them in runs, not scattered
/// over the columns (the face searches visit most wall points many times).
#[derive(Debug, Clone, Default)]
pub struct Packed {
    pub xy: Vec<[f64; 2]>,
    pub z: Vec<f64>,
}

impl ClassPoints {
    /// The points, indexed in 0.5 m cells.
    pub fn new(xy: Vec<[f64; 2]>, z: Vec<f64>) -> Self {
        let grid = Grid::new(&xy, 0.5);
        ClassPoints {
            xy,
            z,
            grid,
            packed: OnceLock::new(),
        }
    }

    /// The points in the grid's cell order (made once, on the first call).
    pub fn packed(&self) -> &Packed {
        self.packed.get_or_init(|| {
            let items = self.grid.items();
            Packed {
                xy: items.iter().map(|&i| self.xy[i as usize]).collect(),
                z: items.iter().map(|&i| self.z[i as usize]).collect(),
            }
        })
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

/// Points per chunk of the parallel passes of [`thin_kinds`].
const CHUNK: usize = 1 << 16;

/// Each chunk's points of each kind (offsets from the chunk's start), from one parallel pass
/// over a cloud of `n` points: what [`thin_kinds`] thins, and what storey detection hands on
/// to `prepare` when a cloud is one storey (the same split, made once).
pub(crate) struct Kinds {
    n: usize,
    lists: Vec<[Vec<u32>; 8]>,
}

impl Kinds {
    /// The split of `0..n`: `kinds(i)` is the bit set of the kinds point `i` belongs to (bit
    /// `k` for kind `k`, at most 8 kinds).
    pub(crate) fn split(n: usize, kinds: impl Fn(usize) -> u8 + Sync) -> Kinds {
        let lists = (0..n.div_ceil(CHUNK))
            .into_par_iter()
            .map(|c| {
                let mut l: [Vec<u32>; 8] = Default::default();
                for (o, i) in (c * CHUNK..((c + 1) * CHUNK).min(n)).enumerate() {
                    let mut b = kinds(i);
                    while b != 0 {
                        l[b.trailing_zeros() as usize].push(o as u32);
                        b &= b - 1;
                    }
                }
                l
            })
            .collect();
        Kinds { n, lists }
    }

    /// The points of kind `k`, every k-th of them kept with k chosen so that at most `max`
    /// remain (0: all). Each chunk knows the rank its first point of the kind has, so that the
    /// result is the sequential filter's, in order, whatever the threads.
    pub(crate) fn thin(&self, k: usize, max: usize) -> Vec<usize> {
        let total: usize = self.lists.iter().map(|l| l[k].len()).sum();
        let step = if max == 0 || total <= max {
            1
        } else {
            total.div_ceil(max)
        };
        let mut out = Vec::with_capacity(total.div_ceil(step));
        let mut rank = 0;
        for (c, l) in self.lists.iter().enumerate() {
            // The first of the chunk's points whose rank is a multiple of the step.
            let skip = (step - rank % step) % step;
            out.extend(
                l[k].iter()
                    .skip(skip)
                    .step_by(step)
                    .map(|&o| c * CHUNK + o as usize),
            );
            rank += l[k].len();
        }
        out
    }
}

/// The indices `0..n` of each kind, every k-th of them kept with k chosen so that at most
/// `max` remain (0: all), for several `(kind, max)` requests at once ([`Kinds::split`], then
/// [`Kinds::thin`] for each request).
pub(crate) fn thin_kinds(
    n: usize,
    kinds: impl Fn(usize) -> u8 + Sync,
    requests: &[(usize, usize)],
) -> Vec<Vec<usize>> {
    let wanted = requests.iter().fold(0u8, |m, &(k, _)| m | (1 << k));
    let split = Kinds::split(n, |i| kinds(i) & wanted);
    requests
        .iter()
        .map(|&(k, max)| split.thin(k, max))
        .collect()
}

/// The kinds `prepare` splits a semantic cloud into (bits of [`Kinds::split`]): wall 1, floor
/// 2, ceiling 4, clutter 8, door or window 16, and with no space-wise cloud (`own_spaces`) 32
/// for a floor or ceiling point with a space.
pub(crate) fn class_kinds(sem: Points, own_spaces: bool) -> Kinds {
    let kind = |c: Class| -> u8 {
        match c {
            Class::Wall => 1,
            Class::Floor => 2,
            Class::Ceiling => 4,
            Class::Clutter => 8,
            Class::Door | Class::Window => 16,
            _ => 0,
        }
    };
    Kinds::split(sem.len(), |i| {
        let b = kind(sem.class[i]);
        if own_spaces && b & 6 != 0 && sem.space[i] != NO_SPACE {
            b | 32
        } else {
            b
        }
    })
}

/// Splits the input by class and space, estimates the frame and moves everything into it.
pub fn prepare(
    input: &Input,
    cfg: &Config,
    diag: &mut Diagnostics,
) -> Result<Scene, PipelineError> {
    prepare_with(input, cfg, diag, None)
}

/// [`prepare`], with the semantic cloud's [`class_kinds`] when storey detection has made them
/// already (used only when they are of a cloud as long as this one: the same sanitized cloud).
pub(crate) fn prepare_with(
    input: &Input,
    cfg: &Config,
    diag: &mut Diagnostics,
    kinds: Option<Kinds>,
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
    // The classes' point indices (each class thinned on its own), and with no space-wise
    // cloud the labelled floor and ceiling points, from one parallel split.
    let own_spaces = input.spaces.is_none();
    let kinds = kinds
        .filter(|k| k.n == sem.len())
        .unwrap_or_else(|| class_kinds(sem, own_spaces));
    let mut idx: Vec<Vec<usize>> = [
        (0, pc.max_wall_points),
        (1, pc.max_surface_points),
        (2, pc.max_surface_points),
        (3, pc.max_wall_points),
        (4, pc.max_wall_points),
        (5, pc.max_space_points),
    ]
    .iter()
    .map(|&(k, max)| kinds.thin(k, max))
    .collect();
    drop(kinds);
    let own_pick = idx.pop().unwrap();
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
    // `Frame { origin: [0.0, 0.0], angle }.to_local`, its sine and cosine taken once, not per
    // point (the same numbers).
    let (sin, cos) = angle.sin_cos();
    let rot = |p: [f64; 2]| [cos * p[0] + sin * p[1], -sin * p[0] + cos * p[1]];
    let class_points = |k: usize| -> ClassPoints {
        let xy: Vec<[f64; 2]> = if k == 0 {
            wall_shifted.par_iter().map(|&p| rot(p)).collect()
        } else {
            idx[k].par_iter().map(|&i| rot(shifted(i))).collect()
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
    let use_class = own_spaces
        || sp
            .class
            .iter()
            .any(|c| matches!(c, Class::Floor | Class::Ceiling));
    let max = cfg.prepare.max_space_points;
    let only = |test: &(dyn Fn(usize) -> bool + Sync)| {
        thin_kinds(sp.len(), |i| test(i) as u8, &[(0, max)]).remove(0)
    };
    // Every k-th labelled point past `prepare.max_space_points`, as the classes are thinned.
    let mut pick = if own_spaces {
        own_pick
    } else {
        only(&|i| {
            labelled(i) && (!use_class || matches!(sp.class[i], Class::Floor | Class::Ceiling))
        })
    };
    if pick.is_empty() {
        pick = only(&labelled);
        if !pick.is_empty() && own_spaces {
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
        let p = rot([sp.x[i] - origin[0], sp.y[i] - origin[1]]);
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thin_kinds_is_the_sequential_filter_thinned() {
        // Kinds over several chunks, with points in two kinds and in none.
        let n = 3 * CHUNK + 1234;
        let kinds = |i: usize| -> u8 {
            let h = (i as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15) >> 59;
            (h as u8 & 7) | if i.is_multiple_of(7) { 32 } else { 0 }
        };
        let requests = [
            (0, 0),
            (0, 1000),
            (1, 77_777),
            (2, 10),
            (5, 1 << 30),
            (3, 5),
        ];
        let got = thin_kinds(n, kinds, &requests);
        for (r, &(k, max)) in requests.iter().enumerate() {
            let all: Vec<usize> = (0..n).filter(|&i| (kinds(i) >> k) & 1 == 1).collect();
            let want: Vec<usize> = if max == 0 || all.len() <= max {
                all
            } else {
                let step = all.len().div_ceil(max);
                all.into_iter().step_by(step).collect()
            };
            assert_eq!(got[r], want, "request {r}");
            assert!(max == 0 || got[r].len() <= max);
        }
    }
}
