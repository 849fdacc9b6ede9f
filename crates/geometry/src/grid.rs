//! A uniform grid over points for fast box queries, and flood fills over grids of cells.

use super::Rect;
use std::collections::{HashMap, HashSet, VecDeque};
use std::hash::BuildHasherDefault;

/// A multiplicative hash (Fx's) for maps and sets keyed by cells and indices: the default
/// SipHash was most of the cost of counting a few hundred thousand points per cell. Nothing
/// depends on the maps' order (their keys are sorted where an order matters).
#[derive(Debug, Default, Clone, Copy)]
pub struct CellHasher(u64);

impl std::hash::Hasher for CellHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(b as u64);
        }
    }
    fn write_u64(&mut self, v: u64) {
        self.0 = (self.0.rotate_left(5) ^ v).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
    fn write_i64(&mut self, v: i64) {
        self.write_u64(v as u64);
    }
    fn write_u32(&mut self, v: u32) {
        self.write_u64(v as u64);
    }
    fn write_usize(&mut self, v: usize) {
        self.write_u64(v as u64);
    }
}

/// A hash map with [`CellHasher`].
pub type CellMap<K, V> = HashMap<K, V, BuildHasherDefault<CellHasher>>;
/// A hash set with [`CellHasher`].
pub type CellSet<K> = HashSet<K, BuildHasherDefault<CellHasher>>;

/// A uniform grid over points for fast box queries.
#[derive(Debug, Clone)]
pub struct Grid {
    cell: f64,
    x0: f64,
    y0: f64,
    nx: usize,
    ny: usize,
    start: Vec<u32>,
    items: Vec<u32>,
}

impl Grid {
    /// Indexes `pts` in cells of `cell` metres.
    pub fn new(pts: &[[f64; 2]], cell: f64) -> Grid {
        let (mut x0, mut y0, mut x1, mut y1) = (
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        );
        for p in pts {
            x0 = x0.min(p[0]);
            y0 = y0.min(p[1]);
            x1 = x1.max(p[0]);
            y1 = y1.max(p[1]);
        }
        if pts.is_empty() {
            (x0, y0, x1, y1) = (0.0, 0.0, 0.0, 0.0);
        }
        let nx = (((x1 - x0) / cell) as usize + 1).min(1 << 14);
        let ny = (((y1 - y0) / cell) as usize + 1).min(1 << 14);
        let cell_of = |p: &[f64; 2]| -> usize {
            let i = (((p[0] - x0) / cell) as usize).min(nx - 1);
            let j = (((p[1] - y0) / cell) as usize).min(ny - 1);
            j * nx + i
        };
        // Each point's cell, once (in parallel for large sets; nx * ny < 2^28).
        let cells: Vec<u32> = if pts.len() >= 1 << 16 {
            use rayon::prelude::*;
            pts.par_iter().map(|p| cell_of(p) as u32).collect()
        } else {
            pts.iter().map(|p| cell_of(p) as u32).collect()
        };
        let mut count = vec![0u32; nx * ny + 1];
        for &c in &cells {
            count[c as usize + 1] += 1;
        }
        for k in 1..count.len() {
            count[k] += count[k - 1];
        }
        let mut fill = count.clone();
        let mut items = vec![0u32; pts.len()];
        for (i, &c) in cells.iter().enumerate() {
            items[fill[c as usize] as usize] = i as u32;
            fill[c as usize] += 1;
        }
        Grid {
            cell,
            x0,
            y0,
            nx,
            ny,
            start: count,
            items,
        }
    }

    /// Whether the cell holding `p` holds points (false outside the grid).
    pub fn occupied(&self, p: [f64; 2]) -> bool {
        let (i, j) = ((p[0] - self.x0) / self.cell, (p[1] - self.y0) / self.cell);
        if !(i >= 0.0 && j >= 0.0 && (i as usize) < self.nx && (j as usize) < self.ny) {
            return false;
        }
        let c = j as usize * self.nx + i as usize;
        self.start[c + 1] > self.start[c]
    }

    /// Calls `f` with the index of every point in cells touching the box (a superset of it).
    pub fn for_each_in(&self, r: &Rect, mut f: impl FnMut(usize)) {
        self.for_each_slot_in(r, |k| f(self.items[k] as usize));
    }

    /// The points' indices in cell order (row by row, each cell's in their order): the
    /// positions [`Grid::for_each_slot_in`] gives index this list.
    pub fn items(&self) -> &[u32] {
        &self.items
    }

    /// [`Grid::for_each_in`] by position: calls `f(k)` for the point `items()[k]` of every
    /// point in cells touching the box, in the same order. For data laid out in cell order,
    /// which a box then reads in runs instead of scattered over the columns.
    pub fn for_each_slot_in(&self, r: &Rect, mut f: impl FnMut(usize)) {
        if self.items.is_empty() {
            return;
        }
        let ci = |v: f64, o: f64, n: usize| -> Option<usize> {
            let k = ((v - o) / self.cell).floor();
            if k < 0.0 {
                Some(0)
            } else if k as usize >= n {
                Some(n - 1)
            } else {
                Some(k as usize)
            }
        };
        if r.x1 < self.x0 || r.y1 < self.y0 {
            return;
        }
        let (i0, i1) = (
            ci(r.x0, self.x0, self.nx).unwrap(),
            ci(r.x1, self.x0, self.nx).unwrap(),
        );
        let (j0, j1) = (
            ci(r.y0, self.y0, self.ny).unwrap(),
            ci(r.y1, self.y0, self.ny).unwrap(),
        );
        for j in j0..=j1 {
            let row = j * self.nx;
            let (s, e) = (
                self.start[row + i0] as usize,
                self.start[row + i1 + 1] as usize,
            );
            for k in s..e {
                f(k);
            }
        }
    }
}

/// `t.floor() as i64`, without the call to `floor` the target's baseline makes of it: the cast
/// truncates towards zero (saturating, NaN to 0), one less below zero where that moved up.
pub fn floor_i64(t: f64) -> i64 {
    let i = t as i64;
    if (i as f64) > t {
        i.saturating_sub(1)
    } else {
        i
    }
}

/// Most cells of the bit map [`count_cells`] marks; cells spread over more (a cloud kilometres
/// wide) are counted in a hash set.
const COUNT_MAX_BITS: usize = 1 << 24;

/// How many distinct cells `cells` holds: marked in a bit map over their bounds (at most
/// 2^24 cells), else in a [`CellSet`]. A hash set per point was most of the cost of
/// counting a storey's plan.
///
/// ```
/// use spacewise_geometry::count_cells;
/// let cells = [[0, 0], [1, 0], [0, 0], [-5, 3]];
/// assert_eq!(count_cells(cells.iter().copied()), 3);
/// // Cells far apart are counted in a hash set.
/// assert_eq!(count_cells([[0, 0], [1 << 40, 0], [0, 0]].into_iter()), 2);
/// ```
pub fn count_cells(cells: impl Iterator<Item = [i64; 2]> + Clone) -> usize {
    let (lo, hi) = cells
        .clone()
        .fold(([i64::MAX; 2], [i64::MIN; 2]), |(lo, hi), c| {
            (
                [lo[0].min(c[0]), lo[1].min(c[1])],
                [hi[0].max(c[0]), hi[1].max(c[1])],
            )
        });
    if lo[0] > hi[0] {
        return 0;
    }
    let side = |a: usize| usize::try_from(hi[a].abs_diff(lo[a])).map_or(usize::MAX, |d| d + 1);
    let (w, h) = (side(0), side(1));
    if w.saturating_mul(h) > COUNT_MAX_BITS {
        return cells.collect::<CellSet<_>>().len();
    }
    let mut bits = vec![false; w * h];
    let mut n = 0;
    for c in cells {
        let at = (c[1] - lo[1]) as usize * w + (c[0] - lo[0]) as usize;
        n += usize::from(!bits[at]);
        bits[at] = true;
    }
    n
}

/// Runs of equal values, as (value, length).
pub fn runs<T: PartialEq + Copy>(v: impl Iterator<Item = T>) -> impl Iterator<Item = (T, usize)> {
    let mut v = v.peekable();
    std::iter::from_fn(move || {
        let first = v.next()?;
        let mut n = 1;
        while v.next_if(|x| *x == first).is_some() {
            n += 1;
        }
        Some((first, n))
    })
}

/// The 4-neighbours of cell `k` of an `nx` × `ny` row-major grid.
pub fn neighbours4(k: usize, nx: usize, ny: usize) -> impl Iterator<Item = usize> {
    let (i, j) = (k % nx, k / nx);
    [
        (i > 0).then(|| k - 1),
        (i + 1 < nx).then(|| k + 1),
        (j > 0).then(|| k - nx),
        (j + 1 < ny).then(|| k + nx),
    ]
    .into_iter()
    .flatten()
}

/// The largest 4-connected group of `true` cells of an `nx` × `ny` grid (row-major).
pub fn largest_component(keep: &[bool], nx: usize, ny: usize) -> Option<Vec<bool>> {
    let mut label = vec![usize::MAX; nx * ny];
    let mut best: Option<(usize, usize)> = None;
    let mut sizes = Vec::new();
    for s in 0..nx * ny {
        if !keep[s] || label[s] != usize::MAX {
            continue;
        }
        let id = sizes.len();
        let mut q = VecDeque::from([s]);
        label[s] = id;
        let mut n = 0;
        while let Some(k) = q.pop_front() {
            n += 1;
            for m in neighbours4(k, nx, ny) {
                if keep[m] && label[m] == usize::MAX {
                    label[m] = id;
                    q.push_back(m);
                }
            }
        }
        sizes.push(n);
        if best.is_none_or(|b| n > b.1) {
            best = Some((id, n));
        }
    }
    let (id, _) = best?;
    Some(label.iter().map(|&l| l == id).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floor_i64_is_the_floor() {
        for t in [
            0.0,
            -0.0,
            0.5,
            -0.5,
            1.0,
            -1.0,
            -1.5,
            2.999,
            -2.999,
            1e17,
            -1e17,
            1e30,
            -1e30,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ] {
            assert_eq!(floor_i64(t), t.floor() as i64, "{t}");
        }
        let v = [1, 1, 2, 1, 1, 1];
        assert_eq!(
            runs(v.iter().copied()).collect::<Vec<_>>(),
            vec![(1, 2), (2, 1), (1, 3)]
        );
    }

    #[test]
    fn grid_finds_points_in_a_box() {
        let pts: Vec<[f64; 2]> = (0..100).map(|i| [i as f64 * 0.1, (i % 7) as f64]).collect();
        let g = Grid::new(&pts, 0.5);
        let r = Rect {
            x0: 2.0,
            y0: 0.0,
            x1: 3.0,
            y1: 6.0,
        };
        let mut found = Vec::new();
        g.for_each_in(&r, |i| {
            if r.contains(pts[i]) {
                found.push(i)
            }
        });
        found.sort();
        let expect: Vec<usize> = (0..100).filter(|i| r.contains(pts[*i])).collect();
        assert_eq!(found, expect);
    }
}
