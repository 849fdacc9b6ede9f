//! Stage "openings": doors and windows found in the wall points (the thesis's future work, 5.2).
//!
//! # Algorithm
//! Each wall is looked at face by face. A face is the plane at half the wall's thickness from
//! its axis on one side, along the stretches where it bounds a room ([`FrameWall::sides`]), from
//! that room's floor to just below its ceiling (the band above a false ceiling is never seen, so
//! it is not looked at). The face's wall points are binned into an image along the wall × height
//! whose cells are sized to the face's point density (`points_per_cell` points in a typical
//! cell, between `cell_min` and `cell_max`), so that a cell empty of points means something.
//!
//! A cell of a face is *occupied* when it holds a face point, *hidden* when points stand in front
//! of it on the room's side (a cupboard, a door leaf: up to `occluder_depth` from the face, and
//! less than half the room's depth), *unknown* off the face's stretches, and *empty* otherwise.
//! A cell of the wall is *open* when no face has it occupied and at least one face has it empty:
//! an interior door is empty on both faces, while a gap on one face where the other face is seen
//! is a scan shadow, not an opening. Points of the classes `door` and `window`, when the input
//! has them, are not wall.
//!
//! Open cells group into 4-connected regions; each region's rectangle is fitted by trimming
//! rows and columns that are mostly closed. A rectangle is an opening when it is mostly open
//! (`min_fill`), of a door's or window's size, and *framed*: the face is seen at its sides
//! (`min_frame` of the cells beside it occupied, or the wall's end), below it unless it reaches
//! the floor (a door: at least `door_min_height` tall), and above it unless it reaches the
//! ceiling. Its edges are then measured from the points: the jambs, sill and lintel are where
//! the wall points beside it (face and reveal: the points across the wall's thickness) end.
//! Overlapping candidates: the better supported one wins. Evidence kept: the faces it was seen
//! empty on, the open share of its cells, reveal points, and floor points seen through a door.

use super::params::{Elevation, FrameWall};
use crate::config::Openings as Params;
use crate::geometry::{quantile, LinePoly};
use crate::scene::ClassPoints;
use rayon::prelude::*;
use spacewise_model::{OpeningEvidence, OpeningKind};

/// A door or window in the building frame.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameOpening {
    /// Index of its wall in the list given to [`find_openings`].
    pub wall: usize,
    pub kind: OpeningKind,
    /// Centre along the wall (the along coordinate of its direction).
    pub centre: f64,
    pub width: f64,
    /// Bottom above the wall's base.
    pub sill: f64,
    pub height: f64,
    /// Rooms it opens into, sorted.
    pub rooms: Vec<usize>,
    pub evidence: OpeningEvidence,
    support: f64,
}

/// The clouds the stage looks at, in the building frame.
#[derive(Debug, Clone, Copy)]
pub struct Clouds<'a> {
    pub walls: &'a ClassPoints,
    /// What may stand in front of a wall.
    pub clutter: &'a ClassPoints,
    /// Floor points, seen through doors.
    pub floor: &'a ClassPoints,
    /// Points classed door or window.
    pub openings: &'a ClassPoints,
}

/// What the stage found.
#[derive(Debug, Clone, Default)]
pub struct Found {
    pub openings: Vec<FrameOpening>,
    /// Walls whose faces hold too few points for an image (indices).
    pub sparse: Vec<usize>,
}

/// The wall's points of one cloud within `reach` of its axis, as (along the wall, across from
/// its axis, z).
fn gather(w: &FrameWall, pts: &ClassPoints, a0: f64, a1: f64, reach: f64) -> Vec<[f64; 3]> {
    let b = w.dir.band(a0, a1, w.c - reach, w.c + reach);
    let mut out = Vec::new();
    // In the grid's cell order (the same points in the same order as `for_each_in`).
    let packed = pts.packed();
    pts.grid.for_each_slot_in(&b, |k| {
        let p = packed.xy[k];
        if b.contains(p) {
            let (a, c) = (w.dir.along(p), w.dir.across(p) - w.c);
            if a >= a0 && a <= a1 && c.abs() <= reach {
                out.push([a, c, packed.z[k]]);
            }
        }
    });
    out
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum State {
    Unknown,
    Empty,
    Occupied,
}

/// One face's image.
struct FaceImage {
    state: Vec<State>,
    /// Rows (from the bottom) where the face's room has its floor and its ceiling band starts.
    floor_row: Vec<usize>,
    top_row: Vec<usize>,
}

/// The wall's image: cells of `cell` metres from (`a0`, base).
struct Image {
    a0: f64,
    /// Where the wall's axis starts (offsets in the log are from there).
    axis0: f64,
    cell: f64,
    nx: usize,
    nz: usize,
}

impl Image {
    fn row(&self, z: f64) -> Option<usize> {
        index_below(z / self.cell, self.nz)
    }
    /// The column and row of `q`, (along from the image's start `a0`, height): the cells
    /// from `a0` and from the base hold what `q / cell` truncates to. Both quotients are taken
    /// before either is checked, so that the two divisions are one packed instruction (the
    /// face images divide every face point at every scale).
    fn cell_ij(&self, q: [f64; 2]) -> Option<(usize, usize)> {
        let t = [q[0] / self.cell, q[1] / self.cell];
        match (index_below(t[0], self.nx), index_below(t[1], self.nz)) {
            (Some(i), Some(j)) => Some((i, j)),
            _ => None,
        }
    }
}

/// `t.floor()` as an index when it lies in `0..n`: a cast truncates, which for `t >= 0` is the
/// floor (without the call to `floor` the target's baseline instructions make of it). The cast
/// is to `i64`, one instruction where one to `usize` takes five; beyond `i64::MAX` it saturates,
/// which is past `n` all the same.
fn index_below(t: f64, n: usize) -> Option<usize> {
    if t >= 0.0 {
        let i = t as i64 as usize;
        (i < n).then_some(i)
    } else {
        None
    }
}

/// Side `s` (0: low, 1: high) as (the face's across coordinate, the direction into its room).
fn face_of(w: &FrameWall, s: usize) -> (f64, f64) {
    let dir = if s == 0 { -1.0 } else { 1.0 };
    (dir * w.thickness / 2.0, dir)
}

/// How deep the room behind side `s` of the wall reaches, from the face.
fn room_depth(w: &FrameWall, s: usize, poly: &LinePoly) -> f64 {
    let across: Vec<f64> = poly.vertices().iter().map(|&v| w.dir.across(v)).collect();
    let lo = across.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = across.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let (f, dir) = face_of(w, s);
    let face = w.c + f;
    if dir > 0.0 {
        hi - face
    } else {
        face - lo
    }
}

/// Finds the openings of every wall. `rooms` are the rooms' outlines and `elevations` their
/// floors and ceilings, by room index as in [`FrameWall::sides`].
pub fn find_openings(
    walls: &[FrameWall],
    rooms: &[LinePoly],
    elevations: &[Elevation],
    clouds: Clouds,
    p: &Params,
) -> Found {
    let mut found = Found::default();
    if !p.enabled {
        return found;
    }
    // Walls are independent: looked at in parallel, collected in order.
    let per_wall: Vec<Option<Vec<FrameOpening>>> = walls
        .par_iter()
        .enumerate()
        .map(|(k, w)| {
            let _span = tracing::debug_span!("wall", id = format!("W{}", k + 1)).entered();
            wall_openings(k, w, rooms, elevations, clouds, p)
        })
        .collect();
    for (k, r) in per_wall.into_iter().enumerate() {
        match r {
            Some(mut v) => found.openings.append(&mut v),
            None => found.sparse.push(k),
        }
    }
    found
}

/// One wall's points and faces, gathered once for every image scale.
struct View<'a> {
    index: usize,
    w: &'a FrameWall,
    el: &'a [Elevation],
    /// (side, a0, a1, room) of every face stretch, ends trimmed.
    stretches: Vec<(usize, f64, f64, usize)>,
    /// Sides with enough face points for an image.
    sides: Vec<usize>,
    a0: f64,
    a1: f64,
    half: f64,
    tol_in: f64,
    tol_out: f64,
    /// How far in front of each face points hide it.
    depth: [f64; 2],
    wall_pts: Vec<[f64; 3]>,
    /// `wall_pts` by their place along the wall, made when a candidate is first measured: its
    /// jambs, sill, lintel and reveals read only the points along its stretch (quantiles and
    /// counts, which do not depend on the points' order).
    by_along: std::sync::OnceLock<Along>,
    /// Per side, (along from `a0`, height above the base) of the points that occupy its face (wall
    /// points on it, and clutter flat against it) and of those that hide it (standing in
    /// front of it, up to `depth`): sorted out once for every image scale.
    marks: [Vec<[f64; 2]>; 2],
    hides: [Vec<[f64; 2]>; 2],
    /// Per side, the wall points behind its face, up to `recess_depth` into the wall (a
    /// window's reveal, frame and glass set back in its recess).
    recessed: [Vec<[f64; 2]>; 2],
    /// Per side, as `recessed`, the clutter points behind its face (frames and glass that
    /// annotators class clutter, set back in a window's recess).
    set_back: [Vec<[f64; 2]>; 2],
    /// Clutter points on a face (as `wall_pts`): a door leaf's hinge edge, standing open at
    /// the jamb, and what hangs flat on the wall.
    face_clutter: Vec<[f64; 3]>,
    floor_pts: Vec<[f64; 3]>,
    door_window: Vec<[f64; 3]>,
    /// Cell size for the face's typical density.
    cell: f64,
}

/// Points bucketed by their place along the wall, in slices of [`Along::SLICE`] metres (a
/// counting sort: two passes over the points, where sorting them was most of a measured
/// candidate's cost). Every consumer takes quantiles or counts, so the order within a slice
/// does not matter.
struct Along {
    a0: f64,
    /// `pts[start[b]..start[b + 1]]` lie in slice `b`.
    start: Vec<usize>,
    pts: Vec<[f64; 3]>,
}

impl Along {
    /// A slice as wide as a jamb's search window: a query reads one or two slices beyond its
    /// own range, and no more than a few thousand slices make a wall.
    const SLICE: f64 = 0.1;

    fn new(pts: &[[f64; 3]], a0: f64, a1: f64) -> Along {
        let n = (((a1 - a0) / Self::SLICE).max(0.0) as usize).clamp(1, 1 << 16);
        let slice = |a: f64| (((a - a0) / Self::SLICE).max(0.0) as usize).min(n - 1);
        let mut start = vec![0usize; n + 1];
        for q in pts {
            start[slice(q[0]) + 1] += 1;
        }
        for b in 0..n {
            start[b + 1] += start[b];
        }
        let mut next = start.clone();
        let mut out = vec![[0.0; 3]; pts.len()];
        for q in pts {
            let b = slice(q[0]);
            out[next[b]] = *q;
            next[b] += 1;
        }
        Along {
            a0,
            start,
            pts: out,
        }
    }

    /// The points of every slice that `lo..=hi` touches (a superset of those within it).
    fn around(&self, lo: f64, hi: f64) -> &[[f64; 3]] {
        let n = self.start.len() - 1;
        let slice = |a: f64| (((a - self.a0) / Self::SLICE).max(0.0) as usize).min(n - 1);
        // (A NaN bound reads slice 0, whose points the caller's own comparisons then refuse.)
        let (b0, b1) = (slice(lo), slice(hi));
        if b0 > b1 {
            return &[];
        }
        &self.pts[self.start[b0]..self.start[b1 + 1]]
    }
}

/// The images of a wall at one cell size.
struct Images {
    img: Image,
    faces: Vec<Option<FaceImage>>,
    occupied: Vec<bool>,
    open: Vec<bool>,
    /// Cells holding wall points set back behind a face (`View::recessed`).
    recessed: Vec<bool>,
    /// Per column, the lowest floor row and the highest top row over the faces.
    floor_row: Vec<usize>,
    top_row: Vec<usize>,
}

impl<'a> View<'a> {
    /// `None` when the faces hold too few points; `Some` with no sides when the wall has no
    /// face long enough for an opening.
    fn new(
        index: usize,
        w: &'a FrameWall,
        rooms: &[LinePoly],
        el: &'a [Elevation],
        clouds: Clouds,
        p: &Params,
    ) -> Option<View<'a>> {
        let stretches: Vec<(usize, f64, f64, usize)> = (0..2)
            .flat_map(|s| {
                w.sides[s]
                    .iter()
                    .map(move |&(a0, a1, r)| (s, a0 + p.end_margin, a1 - p.end_margin, r))
            })
            .filter(|st| st.2 - st.1 > p.min_width)
            .collect();
        let a0 = stretches.iter().map(|s| s.1).fold(f64::INFINITY, f64::min);
        let a1 = stretches
            .iter()
            .map(|s| s.2)
            .fold(f64::NEG_INFINITY, f64::max);
        let half = w.thickness / 2.0;
        let mut v = View {
            index,
            w,
            el,
            stretches,
            sides: Vec::new(),
            a0,
            a1,
            half,
            tol_in: p.face_tolerance.min(0.4 * w.thickness),
            tol_out: p.face_tolerance,
            depth: [0.0; 2],
            wall_pts: Vec::new(),
            by_along: std::sync::OnceLock::new(),
            marks: [Vec::new(), Vec::new()],
            hides: [Vec::new(), Vec::new()],
            recessed: [Vec::new(), Vec::new()],
            set_back: [Vec::new(), Vec::new()],
            face_clutter: Vec::new(),
            floor_pts: Vec::new(),
            door_window: Vec::new(),
            cell: p.cell_max,
        };
        if v.stretches.is_empty() || w.height <= 0.0 {
            return Some(v);
        }
        v.depth = [0, 1].map(|s| {
            v.stretches
                .iter()
                .filter(|st| st.0 == s)
                .map(|st| room_depth(w, s, &rooms[st.3]) * 0.45)
                .fold(p.occluder_depth, f64::min)
                .max(0.0)
        });
        let reach = half + v.tol_out + v.depth[0].max(v.depth[1]) + 0.05;
        v.wall_pts = gather(w, clouds.walls, a0, a1, reach);
        let clutter_pts = gather(w, clouds.clutter, a0, a1, reach);
        v.floor_pts = gather(w, clouds.floor, a0, a1, half);
        v.door_window = gather(w, clouds.openings, a0, a1, half + v.tol_out);
        // Density of each face: points per square metre, the 75 % quantile over 0.5 m blocks.
        let mut density = [0.0f64; 2];
        let mut counts = [0usize; 2];
        let nb = (((a1 - a0) / 0.5).ceil() as usize).max(1);
        let nzb = ((w.height / 0.5).ceil() as usize).max(1);
        for (s, dens) in density.iter_mut().enumerate() {
            let mut blocks = vec![0.0f64; nb * nzb];
            for q in &v.wall_pts {
                let (ss, d) = v.side_of(q[1]);
                if ss == s && v.is_face(d) && v.on_stretch(s, q[0]) {
                    let bi = (((q[0] - a0) / 0.5) as usize).min(nb - 1);
                    let bj = (((q[2] - w.base).max(0.0) / 0.5) as usize).min(nzb - 1);
                    blocks[bj * nb + bi] += 1.0;
                    counts[s] += 1;
                }
            }
            let mut filled: Vec<f64> = blocks.into_iter().filter(|&b| b > 0.0).collect();
            *dens = quantile(&mut filled, 0.75).unwrap_or(0.0) / 0.25;
        }
        v.sides = (0..2)
            .filter(|&s| counts[s] >= p.min_face_points && v.stretches.iter().any(|st| st.0 == s))
            .collect();
        if v.sides.is_empty() {
            return None;
        }
        let rho = v
            .sides
            .iter()
            .map(|&s| density[s])
            .fold(f64::INFINITY, f64::min);
        v.cell = (p.points_per_cell / rho.max(1e-9))
            .sqrt()
            .clamp(p.cell_min, p.cell_max);
        // A face image never exceeds 4 M cells, however large the wall (issue 14).
        let area = (a1 - a0).max(0.0) * w.height.max(0.0);
        v.cell = v.cell.max((area / 4e6).sqrt());
        for q in &v.wall_pts {
            let (s, d) = v.side_of(q[1]);
            if v.is_face(d) {
                v.marks[s].push([q[0] - a0, q[2] - w.base]);
            } else if d > v.tol_out + 0.02 && d <= v.depth[s] {
                v.hides[s].push([q[0] - a0, q[2] - w.base]);
            }
            if let Some(r) = v.set_back_on(s, d, w, p) {
                v.recessed[r].push([q[0] - a0, q[2] - w.base]);
            }
        }
        for q in &clutter_pts {
            let (s, d) = v.side_of(q[1]);
            if let Some(r) = v.set_back_on(s, d, w, p) {
                v.set_back[r].push([q[0] - a0, q[2] - w.base]);
            }
            if d <= -v.tol_in || d > v.depth[s] {
                continue;
            }
            // Wall points classed clutter, or something flat against the wall: the face is
            // not open there.
            if v.is_face(d) {
                v.marks[s].push([q[0] - a0, q[2] - w.base]);
                v.face_clutter.push(*q);
            } else {
                v.hides[s].push([q[0] - a0, q[2] - w.base]);
            }
        }
        Some(v)
    }

    /// The side whose face a point `d` from side `s`'s face (outward positive) lies set back
    /// behind, within `recess_depth`: inside the wall behind that face, or, on an exterior
    /// wall, on its far side, which bounds no room (what is seen there from inside is seen
    /// through the room's face: frames and glass set back in their recesses, which its
    /// measured thickness may end at).
    fn set_back_on(&self, s: usize, d: f64, w: &FrameWall, p: &Params) -> Option<usize> {
        if d < -self.tol_in && -d <= p.recess_depth.min(w.thickness - self.tol_out) {
            return Some(s);
        }
        let far = 1 - s;
        (!self.stretches.iter().any(|st| st.0 == s)
            && self.stretches.iter().any(|st| st.0 == far)
            && d <= self.tol_out
            && w.thickness + d <= p.recess_depth)
            .then_some(far)
    }

    /// The wall points with `lo <= along <= hi` (in no particular order).
    fn along_in(&self, lo: f64, hi: f64) -> impl Iterator<Item = &[f64; 3]> {
        let index = self
            .by_along
            .get_or_init(|| Along::new(&self.wall_pts, self.a0, self.a1));
        index
            .around(lo, hi)
            .iter()
            .filter(move |x| x[0] >= lo && x[0] <= hi)
    }

    /// Which side a point at `across` lies on, and its distance from that side's face
    /// (positive into the room, negative into the wall).
    fn side_of(&self, across: f64) -> (usize, f64) {
        if across < 0.0 {
            (0, -across - self.half)
        } else {
            (1, across - self.half)
        }
    }

    fn is_face(&self, d: f64) -> bool {
        d >= -self.tol_in && d <= self.tol_out
    }

    fn on_stretch(&self, s: usize, a: f64) -> bool {
        self.stretches
            .iter()
            .any(|st| st.0 == s && st.1 <= a && a <= st.2)
    }

    /// The faces' images at cell size `cell`.
    fn images(&self, cell: f64, p: &Params) -> Images {
        let w = self.w;
        let base = w.base;
        let img = Image {
            a0: self.a0,
            axis0: w.a0,
            cell,
            nx: (((self.a1 - self.a0) / cell).ceil() as usize).max(1),
            nz: ((w.height / cell).ceil() as usize).max(1),
        };
        let n = img.nx * img.nz;
        let mut faces: Vec<Option<FaceImage>> = vec![None, None];
        for &s in &self.sides {
            let mut occupied = vec![false; n];
            let mut hidden = vec![false; n];
            // What stands in front of the face hides its cell, and below the scanner's height
            // everything under it too (a table's shadow): per column, the rows under the
            // highest such cell.
            let mut shade = vec![0usize; img.nx];
            // (The cell's column and row as found, not divided out of its index again.)
            let mut hide = |q: [f64; 2]| {
                if let Some((i, j)) = img.cell_ij(q) {
                    hidden[j * img.nx + i] = true;
                    if q[1] < p.shadow_height {
                        shade[i] = shade[i].max(j);
                    }
                }
            };
            for &q in &self.marks[s] {
                if let Some((i, j)) = img.cell_ij(q) {
                    occupied[j * img.nx + i] = true;
                }
            }
            for &q in &self.hides[s] {
                hide(q);
            }
            for (i, &rows) in shade.iter().enumerate() {
                for j in 0..rows {
                    hidden[j * img.nx + i] = true;
                }
            }
            let mut floor_row = vec![usize::MAX; img.nx];
            let mut top_row = vec![0usize; img.nx];
            for st in self.stretches.iter().filter(|st| st.0 == s) {
                let e = &self.el[st.3];
                let f = img.row((e.floor - base).max(0.0)).unwrap_or(0);
                let top = ((e.ceiling - base - p.ceiling_margin) / cell)
                    .floor()
                    .max(0.0) as usize;
                let top = top.min(img.nz);
                for (i, (fr, tr)) in floor_row.iter_mut().zip(top_row.iter_mut()).enumerate() {
                    let a = self.a0 + (i as f64 + 0.5) * cell;
                    if st.1 <= a && a <= st.2 && top > f {
                        *fr = (*fr).min(f);
                        *tr = (*tr).max(top);
                    }
                }
            }
            // Row by row, so that no cell's column and row are divided out of its index.
            let mut state = Vec::with_capacity(n);
            for j in 0..img.nz {
                for i in 0..img.nx {
                    let k = j * img.nx + i;
                    state.push(
                        if floor_row[i] == usize::MAX || j < floor_row[i] || j >= top_row[i] {
                            State::Unknown
                        } else if occupied[k] {
                            State::Occupied
                        } else if hidden[k] {
                            State::Unknown
                        } else {
                            State::Empty
                        },
                    );
                }
            }
            faces[s] = Some(FaceImage {
                state,
                floor_row,
                top_row,
            });
        }
        let mut recessed = vec![false; n];
        for &s in &self.sides {
            for &q in &self.recessed[s] {
                if let Some((i, j)) = img.cell_ij(q) {
                    recessed[j * img.nx + i] = true;
                }
            }
        }
        let known: Vec<&FaceImage> = faces.iter().flatten().collect();
        let occupied: Vec<bool> = (0..n)
            .map(|k| known.iter().any(|f| f.state[k] == State::Occupied))
            .collect();
        let open: Vec<bool> = (0..n)
            .map(|k| !occupied[k] && known.iter().any(|f| f.state[k] == State::Empty))
            .collect();
        let floor_row = (0..img.nx)
            .map(|i| {
                known
                    .iter()
                    .map(|f| f.floor_row[i])
                    .min()
                    .unwrap_or(usize::MAX)
            })
            .collect();
        let top_row = (0..img.nx)
            .map(|i| known.iter().map(|f| f.top_row[i]).max().unwrap_or(0))
            .collect();
        if tracing::enabled!(tracing::Level::TRACE) {
            // The image, top row first: '#' occupied, '.' open, '-' unknown on every face.
            let rows: Vec<String> = (0..img.nz)
                .rev()
                .map(|j| {
                    (0..img.nx)
                        .map(|i| {
                            let k = j * img.nx + i;
                            if occupied[k] {
                                '#'
                            } else if open[k] {
                                '.'
                            } else {
                                '-'
                            }
                        })
                        .collect()
                })
                .collect();
            tracing::trace!(
                "image from {:.2} m, cell {cell:.3} m, faces {:?}:\n{}",
                self.a0 - w.a0,
                self.sides,
                rows.join("\n")
            );
        }
        Images {
            img,
            faces,
            occupied,
            open,
            recessed,
            floor_row,
            top_row,
        }
    }

    /// The openings seen at cell size `cell`.
    fn openings_at(&self, cell: f64, p: &Params) -> Vec<FrameOpening> {
        let im = self.images(cell, p);
        let (nx, nz) = (im.img.nx, im.img.nz);
        let mut out = Vec::new();
        // A wall seen empty over most of its face is no wall there (a room's outline went
        // astray): its gaps say nothing about doors. Points set back behind the face (large
        // windows in their recesses) show the wall is there.
        let (o, c) = (0..nx * nz).fold((0, 0), |(o, c), k| {
            let set_back = im.open[k] && im.recessed[k];
            let open = im.open[k] && !set_back;
            (o + open as usize, c + (im.occupied[k] || set_back) as usize)
        });
        if (c as f64) < p.min_wall_seen * (o + c) as f64 {
            tracing::debug!(
                "the face is seen over {c} of {} cells: not looked at",
                o + c
            );
            return out;
        }
        let mut seen = vec![false; nx * nz];
        let min_cells = ((p.min_width * p.min_height / (cell * cell) * 0.5) as usize).max(4);
        for s0 in 0..nx * nz {
            if !im.open[s0] || seen[s0] {
                continue;
            }
            let mut group = vec![s0];
            seen[s0] = true;
            let mut g = 0;
            while g < group.len() {
                for m in crate::geometry::neighbours4(group[g], nx, nz) {
                    if im.open[m] && !seen[m] {
                        seen[m] = true;
                        group.push(m);
                    }
                }
                g += 1;
            }
            if group.len() < min_cells {
                continue;
            }
            match candidate(&group, &im, p) {
                Some(c) => {
                    tracing::trace!("candidate {c:?}");
                    out.extend(measure(self, &im, &c, p));
                }
                None => tracing::trace!(
                    "open region at cell {} of {} cells: no candidate",
                    group[0],
                    group.len()
                ),
            }
        }
        out
    }
}

/// The openings of one wall; `None` when its faces hold too few points for an image.
///
/// The image is looked at with cells of 1, 1.6 and 2.5 times the size its density asks for,
/// so that an opening in a sparsely scanned part of a wall is found too; where candidates of
/// different scales overlap, the best framed and filled one wins.
fn wall_openings(
    index: usize,
    w: &FrameWall,
    rooms: &[LinePoly],
    el: &[Elevation],
    clouds: Clouds,
    p: &Params,
) -> Option<Vec<FrameOpening>> {
    let v = View::new(index, w, rooms, el, clouds, p)?;
    if v.sides.is_empty() {
        return Some(Vec::new());
    }
    let mut kept: Vec<FrameOpening> = Vec::new();
    for k in [1.0, 1.6, 2.5] {
        // Within a scale, the better supported of overlapping candidates wins; a coarser
        // scale only adds what the finer ones did not see.
        let mut found = v.openings_at(v.cell * k, p);
        found.sort_by(|a, b| b.support.total_cmp(&a.support));
        for o in found {
            let overlaps = |k: &FrameOpening| {
                (o.centre - k.centre).abs() < (o.width + k.width) / 2.0
                    && o.sill < k.sill + k.height
                    && k.sill < o.sill + o.height
            };
            if !kept.iter().any(overlaps) {
                kept.push(o);
            }
        }
    }
    kept.sort_by(|a, b| a.centre.total_cmp(&b.centre));
    Some(kept)
}

/// A candidate rectangle, in cells (inclusive bounds).
#[derive(Debug, Clone)]
struct Cand {
    x0: usize,
    x1: usize,
    z0: usize,
    z1: usize,
    door: bool,
    support: f64,
}

/// What a hidden or unknown cell weighs against a rectangle (an open cell weighs 1).
const HIDDEN_WEIGHT: f64 = 0.25;

/// The rectangle within `bbox` (cells, inclusive) of greatest weight, open cells counting 1,
/// occupied ones -3 (a stray point inside an opening is forgiven, a jamb is not) and hidden or
/// unknown ones -[`HIDDEN_WEIGHT`] (they may be open, but the visible part decides). Rows pairs by Kadane's
/// algorithm over the columns: O(rows² × columns).
fn best_rectangle(
    open: &[bool],
    occupied: &[bool],
    nx: usize,
    bbox: (usize, usize, usize, usize),
) -> (usize, usize, usize, usize) {
    let (x0, x1, z0, z1) = bbox;
    let weight = |k: usize| {
        if open[k] {
            1.0
        } else if occupied[k] {
            -3.0
        } else {
            -HIDDEN_WEIGHT
        }
    };
    let mut best = (f64::NEG_INFINITY, bbox);
    let mut col = vec![0.0f64; x1 - x0 + 1];
    for a in z0..=z1 {
        col.iter_mut().for_each(|v| *v = 0.0);
        for b in a..=z1 {
            for (i, v) in col.iter_mut().enumerate() {
                *v += weight(b * nx + x0 + i);
            }
            // Kadane over the column sums.
            let (mut run, mut start) = (0.0, 0);
            for (i, &v) in col.iter().enumerate() {
                if run <= 0.0 {
                    run = v;
                    start = i;
                } else {
                    run += v;
                }
                if run > best.0 {
                    best = (run, (x0 + start, x0 + i, a, b));
                }
            }
        }
    }
    best.1
}

/// Fits a rectangle to a region of open cells and checks that it is framed like an opening.
fn candidate(group: &[usize], im: &Images, p: &Params) -> Option<Cand> {
    let (img, open, occupied) = (&im.img, &im.open, &im.occupied);
    let (floor_row, top_row) = (&im.floor_row, &im.top_row);
    let nx = img.nx;
    let (mut x0, mut x1) = (usize::MAX, 0);
    let (mut z0, mut z1) = (usize::MAX, 0);
    for &k in group {
        x0 = x0.min(k % nx);
        x1 = x1.max(k % nx);
        z0 = z0.min(k / nx);
        z1 = z1.max(k / nx);
    }
    // Open and occupied cells of a block; hidden and unknown cells count for neither, so that
    // a window half behind a cupboard is measured on its visible part.
    let tally = |x0: usize, x1: usize, z0: usize, z1: usize| -> (usize, usize) {
        let (mut o, mut c) = (0, 0);
        for j in z0..=z1 {
            for i in x0..=x1 {
                o += open[j * nx + i] as usize;
                c += occupied[j * nx + i] as usize;
            }
        }
        (o, c)
    };
    (x0, x1, z0, z1) = best_rectangle(open, occupied, nx, (x0, x1, z0, z1));
    let (o, c) = tally(x0, x1, z0, z1);
    let cells = (x1 - x0 + 1) * (z1 - z0 + 1);
    // Open among the seen cells, and seen open over at least 45 % of the rectangle.
    let fill = if 20 * o >= 9 * cells {
        o as f64 / (o + c) as f64
    } else {
        0.0
    };
    let (w, h) = (
        (x1 - x0 + 1) as f64 * img.cell,
        (z1 - z0 + 1) as f64 * img.cell,
    );
    let at = img.a0 - img.axis0 + (x0 + x1 + 1) as f64 * img.cell / 2.0;
    let why = |reason: &str| {
        tracing::debug!(
            "opening candidate at {at:.2} ({w:.2} x {h:.2} m from {:.2} m, cell {:.3}): {reason}",
            z0 as f64 * img.cell,
            img.cell
        );
    };
    if fill < p.min_fill || w < p.min_width || w > p.max_width || h < p.min_height {
        why(&format!("fill {fill:.2} or size out of range"));
        return None;
    }
    // The share of occupied cells in a strip of two cells beside the rectangle.
    // `None` where the strip is hidden (behind a cupboard) or off the face: it cannot tell.
    let strip = |cells: Vec<usize>| -> Option<f64> {
        let seen = cells.iter().filter(|&&k| occupied[k] || open[k]).count();
        if seen < 2.max(cells.len() / 5) {
            return None;
        }
        Some(cells.iter().filter(|&&k| occupied[k]).count() as f64 / seen as f64)
    };
    let column = |i: usize| (z0..=z1).map(move |j| j * nx + i);
    let row = |j: usize| (x0..=x1).map(move |i| j * nx + i);
    // The lowest floor and highest ceiling band over the rectangle's columns.
    let floor = (x0..=x1).map(|i| floor_row[i]).min().unwrap_or(0);
    let top = (x0..=x1).map(|i| top_row[i]).max().unwrap_or(img.nz);
    let reach_floor = z0 as f64 * img.cell <= floor as f64 * img.cell + p.door_floor_gap;
    let reach_top = z1 + 2 >= top;
    let mut frame = Vec::new();
    if x0 >= 1 {
        frame.push(strip(
            column(x0 - 1)
                .chain(x0.checked_sub(2).into_iter().flat_map(column))
                .collect(),
        ));
    }
    if x1 + 1 < nx {
        frame.push(strip(
            column(x1 + 1)
                .chain((x1 + 2 < nx).then_some(x1 + 2).into_iter().flat_map(column))
                .collect(),
        ));
    }
    if !reach_floor {
        if z0 == 0 {
            why("starts below the floor band");
            return None;
        }
        frame.push(strip(
            row(z0 - 1)
                .chain(z0.checked_sub(2).into_iter().flat_map(row))
                .collect(),
        ));
    }
    if !reach_top {
        frame.push(strip(
            row(z1 + 1)
                .chain(
                    (z1 + 2 < img.nz)
                        .then_some(z1 + 2)
                        .into_iter()
                        .flat_map(row),
                )
                .collect(),
        ));
    }
    let sides = frame.len();
    let frame: Vec<f64> = frame.into_iter().flatten().collect();
    // Framed where the wall is seen, and seen on at least half of its sides.
    if frame.iter().any(|&f| f < p.min_frame) || 2 * frame.len() < sides {
        why(&format!(
            "not framed by the wall: {frame:.2?} of {sides} sides seen"
        ));
        return None;
    }
    let door = reach_floor;
    if door && h < p.door_min_height {
        why("reaches the floor but is too low for a door");
        return None;
    }
    let framed = frame.iter().sum::<f64>() / frame.len().max(1) as f64;
    Some(Cand {
        x0,
        x1,
        z0,
        z1,
        door,
        support: fill * framed,
    })
}

/// A door leaf's hinge edge on the face: clutter over at least this share of the door's
/// height...
const LEAF_HEIGHT: f64 = 0.6;
/// ... in a strip no wider than this (m) along the wall (a leaf's thickness and its scatter).
const LEAF_EDGE: f64 = 0.12;

/// How far below a window's measured bottom its sill may hide (m).
const SILL_HIDDEN: f64 = 0.5;
/// Rows of the hidden sill's search (m).
const SILL_ROW: f64 = 0.04;

/// A window's sill hidden from the room: desks and screens standing before the wall hide its
/// face below the glass, so the bottom measured from the face is their top. Below `bottom`,
/// over the middle of its width (`al..ah`, along the wall), the points set back behind a face
/// (the frames and glass in their recess, and the sill's top surface), wherever the room sees
/// them, run on down in rows of [`SILL_ROW`] while the face itself shows nothing there and
/// something stands in front of it: the sill is where that run ends (the lower quartile of its
/// last 8 cm), at most [`SILL_HIDDEN`] below.
fn hidden_sill(v: &View, (al, ah): (f64, f64), bottom: f64) -> Option<f64> {
    if ah - al < 0.2 {
        return None;
    }
    let (l, h) = (al - v.a0, ah - v.a0);
    let within = |q: &[f64; 2], z0: f64, z1: f64| q[0] >= l && q[0] <= h && q[1] >= z0 && q[1] < z1;
    let rows = (SILL_HIDDEN / SILL_ROW).round() as usize;
    let row = |z: f64| ((bottom - z) / SILL_ROW) as usize;
    let mut best: Option<f64> = None;
    for &s in &v.sides {
        let back: Vec<f64> = v.recessed[s]
            .iter()
            .chain(&v.set_back[s])
            .filter(|q| within(q, bottom - SILL_HIDDEN, bottom))
            .map(|q| q[1])
            .collect();
        let mut filled = vec![false; rows + 1];
        for &z in &back {
            filled[row(z).min(rows)] = true;
        }
        let run = filled.iter().take_while(|&&f| f).count();
        if run < 3 {
            continue;
        }
        let end = bottom - run as f64 * SILL_ROW;
        let mut last: Vec<f64> = back.iter().copied().filter(|&z| z < end + 0.08).collect();
        let Some(sill) = quantile(&mut last, 0.25) else {
            continue;
        };
        if bottom - sill < 0.1 {
            continue;
        }
        let (z0, z1) = (sill + 0.05, bottom - 0.05);
        let face = v.marks[s].iter().filter(|q| within(q, z0, z1)).count();
        let hidden = v.hides[s].iter().filter(|q| within(q, z0, z1)).count();
        tracing::trace!(
            "hidden sill at {sill:.2} below {bottom:.2}: {} set back, face {face}, hidden {hidden}",
            back.len()
        );
        if face * 20 <= back.len() && hidden >= 5 {
            best = Some(best.map_or(sill, |b: f64| b.min(sill)));
        }
    }
    best
}

/// The candidate's edges measured from the points around it, and its evidence.
fn measure(v: &View, im: &Images, c: &Cand, p: &Params) -> Option<FrameOpening> {
    let (index, w, img, faces, el, half) = (v.index, v.w, &im.img, &im.faces, v.el, v.half);
    let (floor_pts, door_window) = (&v.floor_pts, &v.door_window);
    let stretches = &v.stretches;
    let cell = img.cell;
    let base = w.base;
    let mut left = img.a0 + c.x0 as f64 * cell;
    let mut right = img.a0 + (c.x1 + 1) as f64 * cell;
    let mut bottom = c.z0 as f64 * cell;
    let mut top = (c.z1 + 1) as f64 * cell;
    let body = |q: &[f64; 3]| q[1].abs() <= half + p.face_tolerance;
    let win = (2.0 * cell).max(0.1);
    // Jambs: where the wall points beside the gap end, at heights well inside it.
    let (zl, zh) = (bottom + win, top - win);
    let edge = |lo: f64, hi: f64, q: f64| -> Option<f64> {
        let mut v: Vec<f64> = v
            .along_in(lo, hi)
            .filter(|x| {
                body(x) && x[0] >= lo && x[0] <= hi && x[2] - base >= zl && x[2] - base <= zh
            })
            .map(|x| x[0])
            .collect();
        (v.len() >= 3).then(|| quantile(&mut v, q)).flatten()
    };
    if let Some(e) = edge(left - win, left + win.min(0.4 * (right - left)), 0.97) {
        left = e;
    }
    if let Some(e) = edge(right - win.min(0.4 * (right - left)), right + win, 0.03) {
        right = e;
    }
    // A door's leaf standing open is hinged at a jamb, and hides it from most of the room:
    // the clutter on the face there, a narrow strip over most of the door's height, is its
    // hinge edge, and the jamb is its outer side. Only ever wider: the leaf stands in the
    // opening.
    if c.door {
        let hinge = |lo: f64, hi: f64| -> Option<(f64, f64)> {
            let mut a: Vec<f64> = Vec::new();
            let bins = (((zh - zl) / 0.1).ceil() as usize).max(1);
            let mut rows = vec![false; bins];
            for x in &v.face_clutter {
                let z = x[2] - base;
                if x[0] >= lo && x[0] <= hi && z >= zl && z <= zh {
                    a.push(x[0]);
                    rows[(((z - zl) / 0.1) as usize).min(bins - 1)] = true;
                }
            }
            let tall = rows.iter().filter(|&&r| r).count() as f64 >= LEAF_HEIGHT * bins as f64;
            if a.len() < 20 || !tall {
                return None;
            }
            let (a0, a1) = (quantile(&mut a, 0.03)?, quantile(&mut a, 0.97)?);
            (a1 - a0 <= LEAF_EDGE).then_some((a0, a1))
        };
        if let Some((a0, _)) = hinge(left - win, left + win) {
            left = left.min(a0);
        }
        if let Some((_, a1)) = hinge(right - win, right + win) {
            right = right.max(a1);
        }
    }
    // Sill and lintel, likewise, over the middle of the opening's width.
    let (al, ah) = (left + win, right - win);
    let level = |lo: f64, hi: f64, q: f64| -> Option<f64> {
        let mut v: Vec<f64> = v
            .along_in(al, ah)
            .filter(|x| {
                body(x) && x[0] >= al && x[0] <= ah && x[2] - base >= lo && x[2] - base <= hi
            })
            .map(|x| x[2] - base)
            .collect();
        (v.len() >= 3).then(|| quantile(&mut v, q)).flatten()
    };
    let door = c.door;
    let centre = (left + right) / 2.0;
    // The floor under it: the highest floor of the rooms it opens into.
    let rooms_at = |a: f64| -> Vec<usize> {
        let mut r: Vec<usize> = stretches
            .iter()
            .filter(|st| st.1 - p.end_margin <= a && a <= st.2 + p.end_margin)
            .map(|st| st.3)
            .collect();
        r.sort_unstable();
        r.dedup();
        r
    };
    let rooms = rooms_at(centre);
    let floor = rooms
        .iter()
        .map(|&r| el[r].floor - base)
        .fold(0.0f64, f64::max);
    if door {
        bottom = floor;
    } else if let Some(s) = level(bottom - win, bottom + win.min(0.3 * (top - bottom)), 0.97) {
        bottom = s;
    }
    if !door {
        if let Some(s) = hidden_sill(v, (al, ah), bottom) {
            tracing::debug!(
                "opening at {:.2}: its sill at {s:.2}, under a face hidden from {bottom:.2} down",
                centre - w.a0
            );
            bottom = s;
        }
    }
    let ceiling = rooms
        .iter()
        .map(|&r| el[r].ceiling - base)
        .fold(f64::INFINITY, f64::min);
    if let Some(t) = level(top - win.min(0.3 * (top - bottom)), top + win, 0.03) {
        top = t;
    } else if top > ceiling {
        top = ceiling;
    }
    // Never past the wall: its axis runs from a0 to a1, its height from its base.
    let (lo, hi) = (w.a0.min(w.a1), w.a0.max(w.a1));
    let (left, right) = (left.max(lo), right.min(hi));
    let top = top.min(w.height);
    let width = right - left;
    let height = top - bottom;
    if width < p.min_width || height < p.min_height || width > p.max_width {
        tracing::debug!(
            "opening at {:.2}: measured {width:.2} x {height:.2} m, out of range",
            (left + right) / 2.0 - w.a0
        );
        return None;
    }
    let in_rect =
        |x: &[f64; 3]| x[0] >= left && x[0] <= right && x[2] - base >= bottom && x[2] - base <= top;
    // Reveals: points inside the wall's thickness on the opening's own jambs, sill and lintel.
    let j = (0.5 * cell).max(0.03);
    let near = |v: f64, at: f64| (v - at).abs() <= j;
    // (Only points within `j` of its sides can be; a micrometre more for the rounding of `near`.)
    let reveal_points = v
        .along_in(left - j - 1e-6, right + j + 1e-6)
        .filter(|x| {
            let (a, z) = (x[0], x[2] - base);
            let inside_a = a >= left && a <= right;
            let inside_z = z >= bottom && z <= top;
            x[1].abs() < half - 0.01
                && (((near(a, left) || near(a, right)) && inside_z)
                    || ((near(z, top) || (!door && near(z, bottom))) && inside_a))
        })
        .count();
    // Floor seen under the wall (2 cm inside its faces, beyond the faces' scatter).
    let through_points = floor_pts
        .iter()
        .filter(|x| x[1].abs() < half - 0.02 && x[0] >= left && x[0] <= right)
        .count()
        + door_window.iter().filter(|x| in_rect(x)).count();
    let n_cells = (c.x1 - c.x0 + 1) * (c.z1 - c.z0 + 1);
    let face_empty = |f: &FaceImage| {
        let mut e = 0;
        for j in c.z0..=c.z1 {
            for i in c.x0..=c.x1 {
                e += (f.state[j * img.nx + i] == State::Empty) as usize;
            }
        }
        e as f64 / n_cells as f64
    };
    let shares: Vec<f64> = faces.iter().flatten().map(face_empty).collect();
    let faces_seen = shares.iter().filter(|&&s| s >= 0.5).count() as u8;
    let empty_share = shares.iter().copied().fold(0.0, f64::max);
    // A shadow looks like an opening on the face it falls on; an opening shows the wall's
    // thickness at its sides (reveals), or the floor running on through it. Seen on both faces,
    // half the evidence will do.
    let enough = if faces_seen >= 2 {
        reveal_points + through_points >= p.min_reveal_points / 2
    } else {
        reveal_points >= p.min_reveal_points || through_points >= p.min_through_points
    };
    if !enough {
        tracing::debug!(
            "opening at {:.2}: {faces_seen} faces, {reveal_points} reveal and {through_points} floor points: a shadow",
            (left + right) / 2.0 - w.a0
        );
        return None;
    }
    Some(FrameOpening {
        wall: index,
        kind: if door {
            OpeningKind::Door
        } else {
            OpeningKind::Window
        },
        centre: (left + right) / 2.0,
        width,
        sill: bottom.max(0.0),
        height,
        rooms,
        evidence: OpeningEvidence {
            faces: faces_seen.max(1),
            empty_share: (empty_share * 1000.0).round() / 1000.0,
            reveal_points,
            through_points,
        },
        support: c.support,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Dir, Rect, RectPoly};
    use spacewise_model::{Evidence, Source, WallKind};

    /// A horizontal wall along y = 0 from x = 0 to `len`, `t` thick, 2.7 m high.
    fn wall(len: f64, t: f64, kind: WallKind) -> FrameWall {
        let sides = match kind {
            WallKind::Interior => [vec![(0.0, len, 0)], vec![(0.0, len, 1)]],
            WallKind::Exterior => [vec![(0.0, len, 0)], vec![]],
        };
        FrameWall {
            dir: Dir::H,
            c: 0.0,
            a0: 0.0,
            a1: len,
            thickness: t,
            height: 2.7,
            base: 0.0,
            kind,
            rooms: vec![0, 1],
            evidence: Evidence {
                thickness_source: Source::Measured,
                height_source: Source::Measured,
                points: 0,
                residual: 0.0,
            },
            sides,
        }
    }

    fn cloud(pts: Vec<[f64; 3]>) -> ClassPoints {
        let xy: Vec<[f64; 2]> = pts.iter().map(|p| [p[0], p[1]]).collect();
        ClassPoints::new(xy, pts.iter().map(|p| p[2]).collect())
    }

    /// A hole in a face: (x0, x1, z0, z1).
    type Hole = (f64, f64, f64, f64);

    /// Points every 4 cm on the face at y = `y` from x = 0 to `len`, except in `holes`, with a
    /// few millimetres of scatter; reveals (points across the thickness) at openings' sides.
    fn face(y: f64, len: f64, holes: &[Hole], t: f64, out: &mut Vec<[f64; 3]>) {
        let inside = |x: f64, z: f64| {
            holes
                .iter()
                .any(|h| x > h.0 && x < h.1 && z > h.2 && z < h.3)
        };
        let mut k = 0u32;
        let mut x = 0.01;
        while x < len {
            let mut z = 0.01;
            while z < 2.7 {
                k = k.wrapping_mul(1_103_515_245).wrapping_add(12_345);
                let jitter = ((k >> 16) % 7) as f64 * 0.001 - 0.003;
                if !inside(x, z) {
                    out.push([x, y + jitter, z]);
                }
                z += 0.04;
            }
            x += 0.04;
        }
        for h in holes {
            let mut s = -t / 2.0 + 0.02;
            while s < t / 2.0 - 0.01 {
                let mut z = h.2;
                while z < h.3 {
                    out.push([h.0, s, z]);
                    out.push([h.1, s, z]);
                    z += 0.05;
                }
                s += 0.03;
            }
        }
    }

    fn rooms() -> Vec<LinePoly> {
        [(-4.0, -0.1), (0.1, 4.0)]
            .iter()
            .map(|&(y0, y1)| {
                LinePoly::from_rectpoly(
                    &RectPoly::from_rect(&Rect {
                        x0: 0.0,
                        y0,
                        x1: 6.0,
                        y1,
                    }),
                    0.0,
                )
            })
            .collect()
    }

    fn run(
        w: &FrameWall,
        walls: Vec<[f64; 3]>,
        clutter: Vec<[f64; 3]>,
        floor: Vec<[f64; 3]>,
    ) -> Found {
        let el = [Elevation {
            floor: 0.0,
            ceiling: 2.7,
        }; 2];
        let (walls, clutter, floor, none) =
            (cloud(walls), cloud(clutter), cloud(floor), cloud(vec![]));
        find_openings(
            std::slice::from_ref(w),
            &rooms(),
            &el,
            Clouds {
                walls: &walls,
                clutter: &clutter,
                floor: &floor,
                openings: &none,
            },
            &crate::Config::default().openings,
        )
    }

    /// Floor points under a door: the floor runs on through it.
    fn floor_through(x0: f64, x1: f64) -> Vec<[f64; 3]> {
        let mut v = Vec::new();
        let mut x = x0 + 0.02;
        while x < x1 {
            for y in [-0.03, 0.0, 0.03] {
                v.push([x, y, 0.0]);
            }
            x += 0.05;
        }
        v
    }

    #[test]
    fn a_wall_with_a_door_and_a_window() {
        let t = 0.15;
        let w = wall(6.0, t, WallKind::Interior);
        let holes = [(1.55, 2.45, 0.0, 2.1), (3.9, 5.1, 0.9, 2.1)];
        let mut pts = Vec::new();
        face(-t / 2.0, 6.0, &holes, t, &mut pts);
        face(t / 2.0, 6.0, &holes, t, &mut pts);
        let f = run(&w, pts, vec![], floor_through(1.55, 2.45));
        assert_eq!(f.openings.len(), 2, "{:#?}", f.openings);
        let (d, win) = (&f.openings[0], &f.openings[1]);
        assert_eq!((d.kind, win.kind), (OpeningKind::Door, OpeningKind::Window));
        assert!(
            (d.centre - 2.0).abs() < 0.03 && (d.width - 0.9).abs() < 0.04,
            "{d:?}"
        );
        assert!((d.height - 2.1).abs() < 0.05 && d.sill == 0.0, "{d:?}");
        assert!(
            (win.centre - 4.5).abs() < 0.03 && (win.width - 1.2).abs() < 0.04,
            "{win:?}"
        );
        assert!(
            (win.sill - 0.9).abs() < 0.05 && (win.height - 1.2).abs() < 0.06,
            "{win:?}"
        );
        assert_eq!(d.rooms, vec![0, 1]);
        assert_eq!(d.evidence.faces, 2);
        assert!(d.evidence.reveal_points > 10 && d.evidence.through_points > 0);
    }

    #[test]
    fn a_gap_behind_a_cupboard_is_no_opening() {
        // An exterior wall seen from its low side; a cupboard 0.5 m deep stands 3 cm in front of
        // it from x = 2 to 3.2, 2 m high: the face behind it is not seen.
        let t = 0.3;
        let w = wall(6.0, t, WallKind::Exterior);
        let mut pts = Vec::new();
        // Reveal-like points at its sides, and a floor seen through it, as a door would have:
        // only the cupboard tells the difference.
        face(-t / 2.0, 6.0, &[(2.0, 3.2, 0.0, 2.0)], t, &mut pts);
        let floor = floor_through(2.0, 3.2);
        let open = run(&w, pts.clone(), vec![], floor.clone());
        assert_eq!(open.openings.len(), 1, "without the cupboard: a door");
        let mut cupboard = Vec::new();
        let mut x = 2.0;
        while x < 3.2 {
            let mut z = 0.0;
            while z < 2.0 {
                cupboard.push([x, -t / 2.0 - 0.53, z]);
                z += 0.05;
            }
            x += 0.05;
        }
        let f = run(&w, pts, cupboard, floor);
        assert!(f.openings.is_empty(), "{:#?}", f.openings);
    }

    #[test]
    fn a_one_face_scan_shadow_is_no_opening() {
        // Face A misses a door-sized patch that face B shows: a shadow on A.
        let t = 0.12;
        let w = wall(6.0, t, WallKind::Interior);
        let hole = [(2.0, 3.0, 0.0, 2.1)];
        let mut a = Vec::new();
        face(-t / 2.0, 6.0, &hole, t, &mut a);
        let mut both = a.clone();
        face(t / 2.0, 6.0, &hole, 0.0, &mut both);
        let f = run(&w, both, vec![], floor_through(2.0, 3.0));
        assert_eq!(f.openings.len(), 1, "empty on both faces: a door");
        face(t / 2.0, 6.0, &[], 0.0, &mut a);
        let f = run(&w, a, vec![], floor_through(2.0, 3.0));
        assert!(f.openings.is_empty(), "{:#?}", f.openings);
    }

    #[test]
    fn a_door_at_a_wall_end_beside_a_junction() {
        // The door starts 5 cm from where the wall meets the next one.
        let t = 0.15;
        let w = wall(6.0, t, WallKind::Interior);
        let holes = [(0.05, 0.95, 0.0, 2.1)];
        let mut pts = Vec::new();
        face(-t / 2.0, 6.0, &holes, t, &mut pts);
        face(t / 2.0, 6.0, &holes, t, &mut pts);
        let f = run(&w, pts, vec![], floor_through(0.05, 0.95));
        assert_eq!(f.openings.len(), 1, "{:#?}", f.openings);
        let d = &f.openings[0];
        assert_eq!(d.kind, OpeningKind::Door);
        assert!(
            (d.centre - 0.5).abs() < 0.05 && (d.width - 0.9).abs() < 0.08,
            "{d:?}"
        );
        // The opening never reaches past the wall's start.
        assert!(d.centre - d.width / 2.0 >= 0.0);
    }

    #[test]
    fn too_few_points_give_no_image() {
        let w = wall(6.0, 0.15, WallKind::Interior);
        let f = run(&w, vec![[1.0, -0.075, 1.0]; 20], vec![], vec![]);
        assert!(f.openings.is_empty());
        assert_eq!(f.sparse, vec![0]);
    }
}
