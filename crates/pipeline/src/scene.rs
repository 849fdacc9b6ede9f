//! Preparation: the input clouds split by class and turned into the building frame.
//!
//! The frame's origin is a whole metre near the data's lower-left corner (so georeferenced
//! coordinates lose nothing) and its axes follow the dominant wall direction (see
//! [`crate::stages::orientation`]). Everything downstream works in this frame; only the final
//! model is turned back into world coordinates.

use crate::geometry::{count_cells, floor_i64, Grid};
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

/// Points per chunk of the parallel passes of [`Kinds`]: at most 2^16, so that an offset in a
/// chunk fits in 16 bits (half the memory of 32, whose first touch is slow on a virtual
/// machine).
pub(crate) const CHUNK: usize = 1 << 16;
const _: () = assert!(CHUNK <= 1 << 16);

/// A want of [`Kinds::gather_each`]: its kind, its step, and per chunk the points to skip
/// and to keep.
type Thinning = (usize, usize, Vec<(usize, usize)>);

/// Each chunk's points of each kind (offsets from the chunk's start), from one parallel pass
/// over a cloud of `n` points: what [`Kinds::gather`] thins, and what storey detection hands
/// on to `prepare` when a cloud is one storey (the same split, made once).
pub(crate) struct Kinds {
    n: usize,
    lists: Vec<[Vec<u16>; 8]>,
    /// The least x and y of the cloud split, when what made the split knew them (a
    /// [`crate::prescan::Prescan`] from its chunks' bounds): `prepare` then does not read the
    /// cloud's columns again for its origin.
    plan_min: Option<[f64; 2]>,
    /// The plan area of [`plan_area`], when storey detection counted it in its own pass over
    /// the same split (a one-storey cloud hands it on with the split).
    plan_area: Option<f64>,
}

impl Kinds {
    /// The split of `0..n`: `kinds(i)` is the bit set of the kinds point `i` belongs to (bit
    /// `k` for kind `k`, at most 8 kinds), its chunks split in parallel by [`chunk_lists`].
    pub(crate) fn split(n: usize, kinds: impl Fn(usize) -> u8 + Sync) -> Kinds {
        let lists = (0..n.div_ceil(CHUNK))
            .into_par_iter()
            .map(|c| {
                let range = c * CHUNK..((c + 1) * CHUNK).min(n);
                let bits: Vec<u8> = range.map(&kinds).collect();
                chunk_lists(&bits)
            })
            .collect();
        Kinds {
            n,
            lists,
            plan_min: None,
            plan_area: None,
        }
    }

    /// The split of `n` points from the lists of each of its chunks of [`CHUNK`] points (the
    /// last may be shorter), as [`chunk_lists`] made them, and the least x and y of the points
    /// (see [`plan_min`]).
    pub(crate) fn from_lists(
        n: usize,
        lists: Vec<[Vec<u16>; 8]>,
        plan_min: Option<[f64; 2]>,
    ) -> Kinds {
        debug_assert_eq!(lists.len(), n.div_ceil(CHUNK));
        Kinds {
            n,
            lists,
            plan_min,
            plan_area: None,
        }
    }

    /// The split with the [`plan_area`] of the cloud it splits, counted from the cells of
    /// [`AREA_WANTS`] (as [`area_cell`] makes them) gathered elsewhere.
    pub(crate) fn with_plan_area(mut self, cells: &[Vec<[i64; 2]>]) -> Kinds {
        self.plan_area = Some(area_of(cells));
        self
    }

    /// The least x and y it was made with, if any (see [`Kinds::from_lists`]).
    #[cfg(test)]
    pub(crate) fn plan_min(&self) -> Option<[f64; 2]> {
        self.plan_min
    }

    /// How many points are of kind `k`.
    pub(crate) fn count(&self, k: usize) -> usize {
        self.lists.iter().map(|l| l[k].len()).sum()
    }

    /// `f` of the points of kind `k`, in order, every s-th of them kept with s chosen so that
    /// at most `max` remain (0: all). Each chunk knows the rank its first point of the kind
    /// has, so that the result is the sequential filter's whatever the threads; the chunks
    /// are gathered in parallel.
    pub(crate) fn gather<T: Send + Sync + Copy + Default>(
        &self,
        k: usize,
        max: usize,
        f: impl Fn(usize) -> T + Sync,
    ) -> Vec<T> {
        self.gather_each(&[(k, max)], f).pop().unwrap_or_default()
    }

    /// [`Kinds::gather`] of several (kind, most points) at once, in one parallel pass over the
    /// chunks (a chunk's points are read for all of them while they are in the cache). Each
    /// chunk writes its points straight into its place in the results: no copy, and the new
    /// memory's first touch (slow on a virtual machine) shared by the threads. The results are
    /// made of `T::default()` first: for numbers and arrays of them zeroed pages that cost
    /// nothing until written; other types are written twice.
    pub(crate) fn gather_each<T: Send + Sync + Copy + Default>(
        &self,
        wants: &[(usize, usize)],
        f: impl Fn(usize) -> T + Sync,
    ) -> Vec<Vec<T>> {
        self.gather_pairs(wants, |_, i| (f(i), ())).0
    }

    /// [`Kinds::gather_each`] of two values per point, `f(want, point)`, into two results per
    /// want: what two passes over the same points would gather, read in one (a point's
    /// columns fetched together, its chunk's lists walked once).
    pub(crate) fn gather_pairs<A, B>(
        &self,
        wants: &[(usize, usize)],
        f: impl Fn(usize, usize) -> (A, B) + Sync,
    ) -> (Vec<Vec<A>>, Vec<Vec<B>>)
    where
        A: Send + Sync + Copy + Default,
        B: Send + Sync + Copy + Default,
    {
        // Per want: its kind, its step, and per chunk the points to skip and to keep.
        let plans: Vec<Thinning> = wants
            .iter()
            .map(|&(k, max)| {
                let total = self.count(k);
                let step = if max == 0 || total <= max {
                    1
                } else {
                    total.div_ceil(max)
                };
                let mut rank = 0;
                let per = self
                    .lists
                    .iter()
                    .map(|l| {
                        let n = l[k].len();
                        // The first of the chunk's points whose rank is a multiple of the step.
                        let skip = (step - rank % step) % step;
                        rank += n;
                        (
                            skip,
                            if skip >= n {
                                0
                            } else {
                                (n - skip - 1) / step + 1
                            },
                        )
                    })
                    .collect();
                (k, step, per)
            })
            .collect();
        let sizes: Vec<usize> = plans
            .iter()
            .map(|(_, _, per)| per.iter().map(|p| p.1).sum())
            .collect();
        let mut out_a: Vec<Vec<A>> = sizes.iter().map(|&n| vec![A::default(); n]).collect();
        let mut out_b: Vec<Vec<B>> = sizes.iter().map(|&n| vec![B::default(); n]).collect();
        // Each chunk's place in each result.
        type Place<'p, A, B> = Vec<(&'p mut [A], &'p mut [B])>;
        let mut places: Vec<Place<A, B>> = (0..self.lists.len())
            .map(|_| Vec::with_capacity(wants.len()))
            .collect();
        for ((a, b), (_, _, per)) in out_a.iter_mut().zip(out_b.iter_mut()).zip(&plans) {
            let (mut rest_a, mut rest_b): (&mut [A], &mut [B]) = (a, b);
            for (place, &(_, n)) in places.iter_mut().zip(per) {
                let (head_a, tail_a) = std::mem::take(&mut rest_a).split_at_mut(n);
                let (head_b, tail_b) = std::mem::take(&mut rest_b).split_at_mut(n);
                place.push((head_a, head_b));
                (rest_a, rest_b) = (tail_a, tail_b);
            }
        }
        places
            .into_par_iter()
            .enumerate()
            .for_each(|(c, mut place)| {
                for (w, ((dst_a, dst_b), (k, step, per))) in
                    place.iter_mut().zip(&plans).enumerate()
                {
                    let from = self.lists[c][*k].iter().skip(per[c].0).step_by(*step);
                    for ((a, b), &o) in dst_a.iter_mut().zip(dst_b.iter_mut()).zip(from) {
                        (*a, *b) = f(w, c * CHUNK + o as usize);
                    }
                }
            });
        (out_a, out_b)
    }
}

/// Each kind's points of one chunk of at most [`CHUNK`] points (offsets from its start), from
/// their kinds' bit sets: one chunk of [`Kinds::split`].
///
/// Without a branch per point (a scan's classes follow no order a branch predictor could
/// learn): the chunk's kinds are counted, then each kind's list is filled by writing every
/// offset and moving on only past the kind's points.
pub(crate) fn chunk_lists(bits: &[u8]) -> [Vec<u16>; 8] {
    debug_assert!(bits.len() <= CHUNK);
    let mut values = [0usize; 256];
    for &b in bits {
        values[b as usize] += 1;
    }
    let mut count = [0usize; 8];
    for (v, &m) in values.iter().enumerate() {
        for (k, n) in count.iter_mut().enumerate() {
            *n += m * ((v >> k) & 1);
        }
    }
    std::array::from_fn(|k| {
        if count[k] == 0 {
            return Vec::new();
        }
        // One slot more than the kind's points: the last write of a point of another kind
        // lands there, and is cut off.
        let mut l = vec![0u16; count[k] + 1];
        let mut at = 0;
        for (o, &b) in bits.iter().enumerate() {
            l[at] = o as u16;
            at += usize::from((b >> k) & 1);
        }
        l.truncate(count[k]);
        l
    })
}

/// The least x and y of a (sanitized, so finite) cloud that is not empty: the minima of
/// [`spacewise_cloud::Points::bounds`], without its maxima and z (the frame's origin needs no
/// more), folded in chunks of four lanes without a branch, which the compiler turns into
/// vector minima.
fn plan_min(c: Points) -> [f64; 2] {
    let least = |col: &[f64]| {
        col.par_chunks(1 << 14)
            .map(|chunk| {
                let mut lo = [f64::INFINITY; 4];
                let mut quads = chunk.chunks_exact(4);
                for q in &mut quads {
                    for k in 0..4 {
                        lo[k] = if q[k] < lo[k] { q[k] } else { lo[k] };
                    }
                }
                lo.into_iter()
                    .chain(quads.remainder().iter().copied())
                    .fold(f64::INFINITY, f64::min)
            })
            .reduce(|| f64::INFINITY, f64::min)
    };
    let (x, y) = rayon::join(|| least(c.x), || least(c.y));
    [x, y]
}

/// Side (m) of the cells in which [`plan_area`] counts the plan.
const AREA_CELL: f64 = 0.5;
/// Most points of each of the wall, floor and ceiling classes [`plan_area`] counts cells of
/// (thinned evenly; at 0.5 m cells a storey of 10 000 m² still has five floor points per cell).
const AREA_POINTS: usize = 100_000;
/// The plan area (m²) the wall, floor and ceiling points (`kinds` 0, 1 and 2 of
/// [`class_kinds`]) cover, in cells of [`AREA_CELL`]. What `prepare`'s point budgets per
/// square metre count on: a storey's size, whatever the scanner's density. The walls count
/// too, so that a floor seen only in part (or a stray floor point and no more) does not starve
/// the walls of their points.
fn plan_area(sem: Points, kinds: &Kinds) -> f64 {
    area_of(&kinds.gather_each(&AREA_WANTS, |i| area_cell(sem, i)))
}

/// The (kind, most points) of [`plan_area`]'s cells: the wall, floor and ceiling points.
pub(crate) const AREA_WANTS: [(usize, usize); 3] =
    [(0, AREA_POINTS), (1, AREA_POINTS), (2, AREA_POINTS)];

/// The cell of [`AREA_CELL`] of point `i` of `sem`.
pub(crate) fn area_cell(sem: Points, i: usize) -> [i64; 2] {
    [
        floor_i64(sem.x[i] / AREA_CELL),
        floor_i64(sem.y[i] / AREA_CELL),
    ]
}

/// The plan area (m²) of the cells of [`AREA_WANTS`].
fn area_of(cells: &[Vec<[i64; 2]>]) -> f64 {
    let n = count_cells(cells.iter().flatten().copied());
    n as f64 * AREA_CELL * AREA_CELL
}

/// The kinds `prepare` splits a semantic cloud into (bits of [`Kinds::split`]): wall 1, floor
/// 2, ceiling 4, clutter 8, door or window 16, and with no space-wise cloud (`own_spaces`) 32
/// for a floor or ceiling point with a space.
pub(crate) fn class_kinds(sem: Points, own_spaces: bool) -> Kinds {
    let own = u8::from(own_spaces);
    Kinds::split(sem.len(), |i| class_bits(sem.class[i], sem.space[i], own))
}

/// The kinds of [`class_kinds`] of one point of class `c` and space `space`; `own` is 1 when
/// the cloud's spaces are its own (no space-wise cloud).
pub(crate) fn class_bits(c: Class, space: u32, own: u8) -> u8 {
    let b = match c {
        Class::Wall => 1,
        Class::Floor => 2,
        Class::Ceiling => 4,
        Class::Clutter => 8,
        Class::Door | Class::Window => 16,
        _ => 0,
    };
    // Without a branch: a scan's classes and spaces follow no order to predict.
    let labelled = u8::from(b & 6 != 0) & u8::from(space != NO_SPACE) & own;
    b | (labelled << 5)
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
    // The classes' points (each class thinned on its own to its budget), and with no space-wise
    // cloud the labelled floor and ceiling points, from one parallel split.
    let own_spaces = input.spaces.is_none();
    let kinds = kinds
        .filter(|k| k.n == sem.len())
        .unwrap_or_else(|| class_kinds(sem, own_spaces));
    // Whole metres below the points; a zero without its sign, whichever of the two minima came.
    let origin = kinds
        .plan_min
        .unwrap_or_else(|| plan_min(sem))
        .map(|v| v.floor() + 0.0);
    let pc = &cfg.prepare;
    let per_m2 = [
        pc.wall_points_per_m2,
        pc.surface_points_per_m2,
        pc.space_points_per_m2,
    ];
    let plan_area = per_m2
        .iter()
        .any(|&d| d > 0.0)
        .then(|| kinds.plan_area.unwrap_or_else(|| plan_area(sem, &kinds)));
    let budget = |max, per_m2| crate::config::Prepare::budget(max, per_m2, plan_area);
    let max = |k: usize| match k {
        0 | 3 | 4 => budget(pc.max_wall_points, pc.wall_points_per_m2),
        1 | 2 => budget(pc.max_surface_points, pc.surface_points_per_m2),
        _ => budget(pc.max_space_points, pc.space_points_per_m2),
    };
    if kinds.count(0) == 0 {
        return Err(PipelineError::NoWalls);
    }
    let shifted = |i: usize| [sem.x[i] - origin[0], sem.y[i] - origin[1]];
    // The five classes' points, and with no space-wise cloud the labelled floor and ceiling
    // points (kind 5), in one pass over the cloud: positions from the origin and heights (not
    // of kind 5); then the spaces (only of kind 5).
    let mut wants: Vec<(usize, usize)> = (0..5).map(|k| (k, max(k))).collect();
    if own_spaces {
        wants.push((5, max(5)));
    }
    let (mut xy, mut z) = kinds.gather_pairs(&wants, |w, i| {
        (shifted(i), if w < 5 { sem.z[i] } else { 0.0 })
    });
    z.truncate(5);
    let own_space = own_spaces.then(|| kinds.gather(5, max(5), |i| sem.space[i]));
    let angle = if cfg.orientation.auto {
        crate::stages::orientation::dominant_angle(&xy[0])
    } else {
        cfg.orientation.angle_deg.to_radians()
    };
    let frame = Frame { origin, angle };
    // `Frame { origin: [0.0, 0.0], angle }.to_local`, its sine and cosine taken once, not per
    // point (the same numbers).
    let (sin, cos) = angle.sin_cos();
    let rot = |p: [f64; 2]| [cos * p[0] + sin * p[1], -sin * p[0] + cos * p[1]];
    xy.par_iter_mut()
        .for_each(|v| v.par_iter_mut().for_each(|p| *p = rot(*p)));
    // With no space-wise cloud, kind 5's positions (the last) and spaces.
    let own_rooms = own_space.map(|space| (space, xy.pop().unwrap_or_default()));
    let mut classes: Vec<ClassPoints> = xy
        .into_par_iter()
        .zip(z)
        .map(|(xy, z)| ClassPoints::new(xy, z))
        .collect();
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
    let budget = max(5);
    // A labelled point: its space and its position in the frame.
    let room_point = |i: usize| (sp.space[i], rot([sp.x[i] - origin[0], sp.y[i] - origin[1]]));
    let only = |test: &(dyn Fn(usize) -> bool + Sync)| {
        Kinds::split(sp.len(), |i| test(i) as u8).gather(0, budget, room_point)
    };
    // Every k-th labelled point past the space budget, as the classes are thinned.
    let mut pick = match own_rooms {
        Some((space, xy)) => space.into_iter().zip(xy).collect(),
        None => only(&|i| {
            labelled(i) && (!use_class || matches!(sp.class[i], Class::Floor | Class::Ceiling))
        }),
    };
    drop(kinds);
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
    // The spaces present (each point's space is a label's: the input is sanitized), counted
    // by label rather than sorted point by point.
    let mut count = vec![0usize; sp.labels.len()];
    for &(s, _) in &pick {
        count[s as usize] += 1;
    }
    let mut labels: Vec<(Label, u32)> = (0u32..)
        .zip(&count)
        .filter(|&(_, &n)| n > 0)
        .map(|(s, _)| (sp.labels.get(s).clone(), s))
        .collect();
    labels.sort();
    let mut slot = vec![usize::MAX; sp.labels.len()];
    for (k, (_, s)) in labels.iter().enumerate() {
        slot[*s as usize] = k;
    }
    let mut rooms: Vec<Vec<[f64; 2]>> = labels
        .iter()
        .map(|&(_, s)| Vec::with_capacity(count[s as usize]))
        .collect();
    for (s, p) in pick {
        rooms[slot[s as usize]].push(p);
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

    /// A cloud of floor points on a 0.1 m lattice over `w` x `h` m from (10, 20), `per`
    /// points at each site, and as many wall points along its edge.
    fn floor_and_walls(w: f64, h: f64, per: usize) -> spacewise_cloud::PointCloud {
        let mut c = spacewise_cloud::PointCloud::default();
        let s = c.labels.intern(Label::Int(1));
        let (nx, ny) = ((w * 10.0) as usize, (h * 10.0) as usize);
        for i in 0..nx {
            for j in 0..ny {
                for k in 0..per {
                    let p = [10.0 + 0.05 + i as f64 * 0.1, 20.05 + j as f64 * 0.1];
                    c.push([p[0], p[1], 0.0], Class::Floor, s);
                    c.push([10.0, p[1], 0.1 + k as f64 * 0.01], Class::Wall, NO_SPACE);
                }
            }
        }
        c
    }

    #[test]
    fn the_plan_area_is_the_floors_whatever_the_density() {
        for per in [1, 4] {
            let c = floor_and_walls(6.0, 4.0, per);
            let kinds = class_kinds(c.view(), true);
            let area = plan_area(c.view(), &kinds);
            assert!((area - 24.0).abs() < 1e-9, "{per} per site: {area} m²");
        }
        // A ceiling and a wall beyond the floor count too (two cells each), and a point far
        // away is counted in a hash set, not a bit map of the whole extent (one cell more).
        let mut c = floor_and_walls(6.0, 4.0, 1);
        c.push([30.2, 20.2, 3.0], Class::Ceiling, NO_SPACE);
        c.push([30.7, 20.2, 3.0], Class::Ceiling, NO_SPACE);
        c.push([40.2, 20.2, 1.0], Class::Wall, NO_SPACE);
        c.push([40.2, 20.7, 1.0], Class::Wall, NO_SPACE);
        let area = plan_area(c.view(), &class_kinds(c.view(), true));
        assert!((area - 25.0).abs() < 1e-9, "{area} m²");
        c.push([1e7, 20.2, 0.0], Class::Floor, NO_SPACE);
        let area = plan_area(c.view(), &class_kinds(c.view(), true));
        assert!((area - 25.25).abs() < 1e-9, "{area} m²");
    }

    #[test]
    fn plan_minima_are_the_clouds_at_any_length() {
        for n in [1, 3, 5, 4 * 4096 + 3, (1 << 14) + 3] {
            let mut c = spacewise_cloud::PointCloud::default();
            for i in 0..n {
                let t = (i as f64 * 0.37).sin();
                c.push([t, -t, 0.0], Class::Wall, NO_SPACE);
            }
            // The minima among the last chunk's last values (y's in its unpaired one).
            c.push([-2.0, 3.0, 0.0], Class::Wall, NO_SPACE);
            c.push([5.0, -4.0, 0.0], Class::Wall, NO_SPACE);
            let want = c.bounds().unwrap();
            assert_eq!(plan_min(c.view()), [want[0][0], want[0][1]], "{n}");
        }
    }

    #[test]
    fn dense_clouds_are_thinned_to_the_budget_per_square_metre() {
        // 24 m² at 4 floor and 4 wall points per 0.01 m²: 9 600 of each.
        let c = floor_and_walls(6.0, 4.0, 4);
        let mut cfg = Config::default();
        let input = Input {
            semantic: c.view(),
            spaces: None,
            adjacency: None,
        };
        let scene = prepare(&input, &cfg, &mut Diagnostics::default()).unwrap();
        assert_eq!((scene.walls.len(), scene.floor.len()), (9_600, 9_600));
        cfg.prepare.wall_points_per_m2 = 100.0;
        cfg.prepare.surface_points_per_m2 = 50.0;
        cfg.prepare.space_points_per_m2 = 200.0;
        let scene = prepare(&input, &cfg, &mut Diagnostics::default()).unwrap();
        // Every 4th wall point (2 400), every 8th floor point (1 200), every 2nd labelled
        // point (4 800).
        assert_eq!((scene.walls.len(), scene.floor.len()), (2_400, 1_200));
        assert_eq!(scene.rooms[0].len(), 4_800);
    }

    #[test]
    fn a_gather_is_the_sequential_filter_thinned() {
        // Kinds over several chunks, with points in two kinds and in none, and a kind (6) in
        // the first and third chunks only (a rank carried over an empty chunk).
        let n = 3 * CHUNK + 1234;
        let kinds = |i: usize| -> u8 {
            let h = (i as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15) >> 59;
            let sparse = i / CHUNK != 1 && i.is_multiple_of(3);
            (h as u8 & 7) | if i.is_multiple_of(7) { 32 } else { 0 } | if sparse { 64 } else { 0 }
        };
        let requests = [
            (0, 0),
            (0, 1000),
            (1, 77_777),
            (2, 10),
            (5, 1 << 30),
            (3, 5),
            (6, 1000),
            (6, 30_001),
        ];
        let split = Kinds::split(n, kinds);
        let got: Vec<Vec<usize>> = requests
            .iter()
            .map(|&(k, max)| split.gather(k, max, |i| i))
            .collect();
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
