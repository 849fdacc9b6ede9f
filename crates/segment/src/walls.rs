//! Walls in plan: the columns of points that stand from the floor to the ceiling.
//!
//! # Algorithm
//! What is neither floor nor ceiling is projected onto a plan raster of `wall_cell` metres.
//! Each cell records which of 32 height bands between the floor and the ceiling above it hold a
//! point (a bit mask, so that a dense patch counts no more than a sparse one) and how close its
//! highest point comes to the ceiling. Okorn et al. (2010) project what lies between floor and
//! ceiling onto such a plan histogram and keep the dense cells; here a cell must instead stand
//! up the storey's height (a vertical surface reaching a share of it), which needs no line or
//! plane fitting and no dominant direction (a raster has no preferred angle), and survives
//! occlusion:
//!
//! - a **seed** is a column whose points, together with those of the columns within
//!   `wall_neighbourhood` (so that a wall seen sparsely from afar still fills its bands),
//!   cover at least `wall_height_share` of the inner 30 bands, and whose highest point (within
//!   one cell) comes within `wall_top_gap` of the ceiling;
//! - a column that only reaches the ceiling (above a window, a door's lintel, above a cupboard
//!   that hides the wall below: points in the upper half of its bands; not the face of a step
//!   between two ceiling levels, a bulkhead or a coffer, whose points all lie above the
//!   ceiling seen over it), or that stands where no ceiling was seen above it (the
//!   ceiling's coverage closed over `free_closing`: the reveals of doors and windows, their
//!   sills and lintels, inside the wall's thickness) is wall where it joins a seed,
//!   8-connected (hysteresis, as in Canny's edge linking);
//! - pieces whose extent is shorter than `min_wall_length` are clutter.
//!
//! Cupboards, door leaves, tables and chairs stop short of the ceiling, so they stay clutter
//! however tall their faces are; a column is measured against the lowest ceiling seen right
//! above it, so the face of a wall below a false ceiling is as tall as the room it bounds.

use crate::grid::{close, long_components, Raster};
use crate::levels::Levels;
use crate::Params;

/// Height bands of a column.
const BANDS: u32 = 32;
/// The bands counted for coverage: all but the lowest and highest (floor and ceiling).
const INNER: u32 = 0x7FFF_FFFE;
/// The upper half of the bands, where a lintel's points lie (and a wall's above a cupboard).
const UPPER: u32 = 0xFFFF_0000;

/// What [`find`] maps.
#[derive(Debug, Clone)]
pub struct WallMap {
    /// The wall cells.
    pub wall: Vec<bool>,
    /// The cells under a seen ceiling: where points of the ceiling lie, with gaps up to twice
    /// `free_closing` closed (the free space of the rooms, walls included).
    pub covered: Vec<bool>,
}

/// The wall cells of the raster `r`, from the points `pts` that are neither floor nor
/// ceiling and the plan positions of the ceiling points.
///
/// ```
/// use spacewise_segment::{levels::Levels, walls, grid::Raster, Params};
/// let p = Params::default();
/// let mut pts = Vec::new();
/// // Floor and ceiling of a 4 x 3 m room, a wall along y = 0 and a 0.7 m table top.
/// for i in 0..80 { for j in 0..60 {
///     let (x, y) = (i as f64 * 0.05, j as f64 * 0.05 + 0.02);
///     pts.push([x, y, 0.0]);
///     pts.push([x, y, 2.6]);
/// } }
/// let mut rest = Vec::new();
/// for i in 0..80 { for k in 0..52 { rest.push([i as f64 * 0.05, 0.01, k as f64 * 0.05]); } }
/// for i in 20..40 { for j in 20..30 { rest.push([i as f64 * 0.05, j as f64 * 0.05, 0.7]); } }
/// pts.extend(rest.iter().copied());
/// let l = Levels::find(&pts, [0.0, 0.0], [4.0, 3.0], [-0.5, 3.1], &p).unwrap();
/// let r = Raster::new([0.0, 0.0], [4.0, 3.0], p.wall_cell);
/// let ceiling: Vec<[f64; 2]> = pts.iter().filter(|q| q[2] > 2.5).map(|q| [q[0], q[1]]).collect();
/// let w = walls::find(&rest, &ceiling, &r, &l, &p);
/// assert!(w.wall[r.index(2.0, 0.01).unwrap()]);
/// assert!(!w.wall[r.index(1.5, 1.2).unwrap()], "a table is no wall");
/// assert!(w.covered[r.index(1.5, 1.2).unwrap()]);
/// ```
pub fn find(
    pts: &[[f64; 3]],
    ceiling: &[[f64; 2]],
    r: &Raster,
    levels: &Levels,
    p: &Params,
) -> WallMap {
    let mut mask = vec![0u32; r.len()];
    let mut top = vec![f64::NEG_INFINITY; r.len()];
    let mut held = vec![false; r.len()];
    for q in pts {
        let Some(k) = r.index(q[0], q[1]) else {
            continue;
        };
        held[k] = true;
        let Some((f, c)) = levels.column_at(q[0], q[1]) else {
            continue;
        };
        if c - f < p.min_room_height {
            continue;
        }
        let h = (q[2] - f) / (c - f);
        if (0.0..1.0).contains(&h) {
            mask[k] |= 1 << ((h * BANDS as f64) as u32).min(BANDS - 1);
        }
        top[k] = top[k].max(q[2] - c);
    }
    // Each column judged with its neighbours: a sparsely seen wall fills its bands from the
    // columns beside it.
    let near = (p.wall_neighbourhood / r.cell).round().max(1.0) as usize;
    let bands = window(r, &mask, near, |a, b| a | b, 0);
    let top = window(r, &top, 1, f64::max, f64::NEG_INFINITY);
    let need = (p.wall_height_share * INNER.count_ones() as f64).ceil() as u32;
    let reaches: Vec<bool> = top.iter().map(|&t| t >= -p.wall_top_gap).collect();
    let seed: Vec<bool> = (0..r.len())
        .map(|k| reaches[k] && (bands[k] & INNER).count_ones() >= need)
        .collect();
    // A lintel hangs under the ceiling: a column that reaches the ceiling only with points
    // above the one seen right over it (the face of a step between two ceiling levels, of a
    // bulkhead or a coffer) is none, though it touches a wall.
    let lintel: Vec<bool> = (0..r.len())
        .map(|k| reaches[k] && mask[k] & UPPER != 0)
        .collect();
    // What stands where no ceiling was seen above (the ceiling's coverage closed over
    // `free_closing`) is inside a wall: a door's or window's reveal, its sill and lintel.
    let mut seen = vec![false; r.len()];
    for q in ceiling {
        if let Some(k) = r.index(q[0], q[1]) {
            seen[k] = true;
        }
    }
    let covered = close(r, &seen, p.free_closing / r.cell);
    let weak: Vec<bool> = (0..r.len())
        .map(|k| lintel[k] || (held[k] && !covered[k]))
        .collect();
    // Hysteresis: weak columns join the seeds they touch.
    let mut wall = seed.clone();
    let mut stack: Vec<usize> = (0..r.len()).filter(|&k| wall[k]).collect();
    while let Some(k) = stack.pop() {
        for m in r.neighbours8(k) {
            if !wall[m] && weak[m] {
                wall[m] = true;
                stack.push(m);
            }
        }
    }
    // Short pieces are clutter.
    let long = long_components(r, &wall, p.min_wall_length);
    for (k, w) in wall.iter_mut().enumerate() {
        if *w && (!long[k] || !held[k]) {
            *w = false;
        }
    }
    WallMap { wall, covered }
}

/// The reduction of `v` over the square window of `radius` cells around each cell, separably
/// (rows, then columns); cells beyond the raster count as `empty`.
fn window<T: Copy>(r: &Raster, v: &[T], radius: usize, f: impl Fn(T, T) -> T, empty: T) -> Vec<T> {
    let rows = along(v, [r.nx, r.ny], [1, r.nx], radius, &f, empty);
    along(&rows, [r.ny, r.nx], [r.nx, 1], radius, &f, empty)
}

/// The reduction over `radius` cells either side along lines of `n[0]` cells `step[0]` apart;
/// `n[1]` such lines, `step[1]` apart.
fn along<T: Copy>(
    v: &[T],
    n: [usize; 2],
    step: [usize; 2],
    radius: usize,
    f: &impl Fn(T, T) -> T,
    empty: T,
) -> Vec<T> {
    let mut out = vec![empty; v.len()];
    for line in 0..n[1] {
        let at = |a: usize| line * step[1] + a * step[0];
        for a in 0..n[0] {
            let lo = a.saturating_sub(radius);
            let hi = (a + radius + 1).min(n[0]);
            out[at(a)] = (lo..hi).fold(empty, |acc, c| f(acc, v[at(c)]));
        }
    }
    out
}
#[cfg(test)]
mod tests {
    use super::*;

    /// Floor and ceiling points of a `w` x `d` room with ceiling `h`.
    fn room(w: f64, d: f64, h: f64) -> Vec<[f64; 3]> {
        let mut pts = Vec::new();
        let (nx, ny) = ((w / 0.05) as usize, (d / 0.05) as usize);
        for i in 0..nx {
            for j in 0..ny {
                let (x, y) = (i as f64 * 0.05 + 0.025, j as f64 * 0.05 + 0.025);
                pts.push([x, y, 0.0]);
                pts.push([x, y, h]);
            }
        }
        pts
    }

    #[test]
    fn a_wall_behind_a_cupboard_and_a_diagonal_wall_are_walls_and_the_cupboard_is_not() {
        let p = Params::default();
        let mut pts = room(6.0, 6.0, 2.7);
        let mut rest = Vec::new();
        // A wall along y = 0.05 (a cupboard hides it below 2.0 m for 1 <= x < 2)...
        for i in 0..120 {
            let x = i as f64 * 0.05;
            for k in 0..270 {
                let z = k as f64 * 0.01;
                if !((1.0..2.0).contains(&x) && z < 2.0) {
                    rest.push([x, 0.05, z]);
                }
            }
        }
        // ... the cupboard's front at y = 0.6, up to 2.0 m ...
        for i in 20..40 {
            for k in 0..200 {
                rest.push([i as f64 * 0.05, 0.6, k as f64 * 0.01]);
            }
        }
        // ... and a diagonal wall from (3, 2) to (5, 4).
        for s in 0..57 {
            let t = s as f64 * 0.05;
            for k in 0..270 {
                let d = t * std::f64::consts::FRAC_1_SQRT_2;
                rest.push([3.0 + d, 2.0 + d, k as f64 * 0.01]);
            }
        }
        pts.extend(rest.iter().copied());
        let l = Levels::find(&pts, [0.0, 0.0], [6.0, 6.0], [-0.5, 3.2], &p).unwrap();
        let r = Raster::new([0.0, 0.0], [6.0, 6.0], p.wall_cell);
        let ceiling: Vec<[f64; 2]> = pts
            .iter()
            .filter(|q| q[2] > 2.6)
            .map(|q| [q[0], q[1]])
            .collect();
        let w = find(&rest, &ceiling, &r, &l, &p).wall;
        assert!(w[r.index(1.5, 0.05).unwrap()], "wall above the cupboard");
        assert!(w[r.index(4.0, 3.0).unwrap()], "diagonal wall");
        assert!(!w[r.index(1.5, 0.6).unwrap()], "the cupboard's front");
    }

    #[test]
    fn the_face_of_a_ceiling_step_is_no_wall_though_it_meets_one() {
        let p = Params::default();
        // Floor at 0; the ceiling at 2.4 for y < 3 and at 3.0 beyond, the step's face just
        // short of y = 3 from 2.4 to 3.0; a wall along x = 0.05 up to the ceiling, with a door lintel
        // (from 2.1 m up) at 2 <= y < 2.9.
        let mut pts = Vec::new();
        for i in 0..120 {
            for j in 0..120 {
                let (x, y) = (i as f64 * 0.05 + 0.025, j as f64 * 0.05 + 0.025);
                pts.push([x, y, 0.0]);
                pts.push([x, y, if y < 3.0 { 2.4 } else { 3.0 }]);
            }
        }
        let mut rest = Vec::new();
        for j in 0..120 {
            let y = j as f64 * 0.05;
            let (top, from) = (
                if y < 3.0 { 2.4 } else { 3.0 },
                if (2.0..2.9).contains(&y) { 2.1 } else { 0.0 },
            );
            for k in 0..300 {
                let z = k as f64 * 0.01;
                if z >= from && z <= top {
                    rest.push([0.05, y, z]);
                }
            }
        }
        for i in 2..120 {
            for k in 240..300 {
                rest.push([i as f64 * 0.05, 2.99, k as f64 * 0.01]);
            }
        }
        pts.extend(rest.iter().copied());
        let l = Levels::find(&pts, [0.0, 0.0], [6.0, 6.0], [-0.5, 3.4], &p).unwrap();
        let r = Raster::new([0.0, 0.0], [6.0, 6.0], p.wall_cell);
        let ceiling: Vec<[f64; 2]> = pts
            .iter()
            .filter(|q| q[2] > 2.35 && !rest.contains(q))
            .map(|q| [q[0], q[1]])
            .collect();
        let w = find(&rest, &ceiling, &r, &l, &p).wall;
        assert!(w[r.index(0.05, 1.0).unwrap()], "the wall");
        assert!(w[r.index(0.05, 2.5).unwrap()], "the lintel over its door");
        for x in [1.0, 3.0, 5.0] {
            assert!(!w[r.index(x, 2.99).unwrap()], "the step's face at x = {x}");
        }
    }

    #[test]
    fn window_reduces_a_square_around_each_cell() {
        let r = Raster::new([0.0, 0.0], [5.0, 4.0], 1.0);
        let mut v = vec![0u32; r.len()];
        v[2 * 5 + 2] = 1;
        v[0] = 2;
        let w = window(&r, &v, 1, |a, b| a | b, 0);
        let got: Vec<u32> = w.clone();
        for (k, g) in got.iter().enumerate() {
            let (i, j) = ((k % 5) as i64, (k / 5) as i64);
            let near = |a: i64, b: i64| (i - a).abs() <= 1 && (j - b).abs() <= 1;
            let want = if near(2, 2) { 1 } else { 0 } | if near(0, 0) { 2 } else { 0 };
            assert_eq!(*g, want, "cell {k}");
        }
    }
}
