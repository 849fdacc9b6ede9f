//! Stage "characteristics" (thesis 3.1.4): each room's extents, bottom-left corner and number of
//! adjacent spaces (Table 3.4).
//!
//! # Algorithm
//! Before measuring, labels that leaked into other rooms (scanners see through doors) are
//! dropped, in two steps. First the walls cut the storey into rooms: the wall points, projected
//! on a grid of `wall_cell` metres, close every door and window in plan (their lintels and
//! sills are wall too; even a sparse lintel must count, so any wall point marks its cell), so the free cells fall into one connected region per room. Each region
//! belongs to the space that has the largest share of its own labelled points in it, and a space
//! keeps its points in the regions it owns and in any region holding half of its points. Then, on a
//! grid of `leak_cell` metres, a space keeps only the cells where it holds at least
//! `leak_majority` of the strongest space's count, and of those only the connected groups that
//! carry at least a quarter of its largest group's points. (Leaks into parts of a room its own
//! scanner did not see survive this; the boundary adjustment, which snaps each edge to the
//! innermost wall face, takes care of them.) Extents are the `extent_trim` and
//! `1 - extent_trim` quantiles of x and y, so a few stray points cannot stretch a room.

use crate::config::Characteristics as Params;
use crate::geometry::{floor_i64, quantile, runs, CellMap, CellSet, Rect};
use rayon::prelude::*;
use std::collections::VecDeque;

/// One row of Table 3.4.
#[derive(Debug, Clone, PartialEq)]
pub struct RoomStats {
    /// The cleaned points of the space (leaks removed).
    pub points: Vec<[f64; 2]>,
    /// Points before cleaning.
    pub total: usize,
    pub extent: Rect,
    pub neighbours: Vec<usize>,
}

/// Drops the labelled points that leaked into other rooms; returns the kept points per room.
pub fn remove_leaks(rooms: &[Vec<[f64; 2]>], p: &Params) -> Vec<Vec<[f64; 2]>> {
    if p.leak_cell <= 0.0 || rooms.len() < 2 {
        return rooms.to_vec();
    }
    let cell = |q: &[f64; 2]| (floor_i64(q[0] / p.leak_cell), floor_i64(q[1] / p.leak_cell));
    // Each room's points per cell, the rooms in parallel; a run of points in one cell (a scan
    // line's) is counted at once.
    let counts: Vec<CellMap<(i64, i64), u32>> = rooms
        .par_iter()
        .map(|pts| {
            let mut n: CellMap<(i64, i64), u32> = CellMap::default();
            for (c, run) in runs(pts.iter().map(cell)) {
                *n.entry(c).or_insert(0) += run as u32;
            }
            n
        })
        .collect();
    let mut best: CellMap<(i64, i64), u32> = CellMap::default();
    for n in &counts {
        for (&ij, &c) in n {
            let b = best.entry(ij).or_insert(0);
            *b = (*b).max(c);
        }
    }
    rooms
        .par_iter()
        .zip(&counts)
        .map(|(pts, counts)| {
            let kept: CellMap<(i64, i64), u32> = counts
                .iter()
                .filter(|(ij, &c)| c as f64 >= p.leak_majority * best[ij] as f64)
                .map(|(&ij, &c)| (ij, c))
                .collect();
            // Connected groups (8-neighbourhood) of kept cells, weighed by their points.
            let mut seen: CellSet<(i64, i64)> = CellSet::default();
            let mut groups: Vec<(u64, Vec<(i64, i64)>)> = Vec::new();
            let mut keys: Vec<(i64, i64)> = kept.keys().copied().collect();
            keys.sort_unstable();
            for start in keys {
                if !seen.insert(start) {
                    continue;
                }
                let mut q = VecDeque::from([start]);
                let mut cells = Vec::new();
                let mut weight = 0u64;
                while let Some(c) = q.pop_front() {
                    weight += kept[&c] as u64;
                    cells.push(c);
                    for di in -1..=1 {
                        for dj in -1..=1 {
                            let n = (c.0 + di, c.1 + dj);
                            if kept.contains_key(&n) && seen.insert(n) {
                                q.push_back(n);
                            }
                        }
                    }
                }
                groups.push((weight, cells));
            }
            let top = groups.iter().map(|g| g.0).max().unwrap_or(0);
            let keep: CellSet<(i64, i64)> = groups
                .into_iter()
                .filter(|g| g.0 * 4 >= top)
                .flat_map(|g| g.1)
                .collect();
            let mut last = None;
            // At most all of them: no regrowing on the way.
            let mut out = Vec::with_capacity(pts.len());
            out.extend(pts.iter().copied().filter(|q| {
                let c = cell(q);
                match last {
                    Some((l, k)) if l == c => k,
                    _ => {
                        let k = keep.contains(&c);
                        last = Some((c, k));
                        k
                    }
                }
            }));
            out
        })
        .collect()
}

/// Keeps each space's points in the wall-bounded regions it owns (see the module docs).
pub fn split_by_walls(
    rooms: &[Vec<[f64; 2]>],
    walls: &[[f64; 2]],
    cell: f64,
) -> Vec<Vec<[f64; 2]>> {
    if cell <= 0.0 || walls.is_empty() || rooms.len() < 2 {
        return rooms.to_vec();
    }
    // The bounds of every room's points and the walls', the sets in parallel (minima and
    // maxima do not depend on the order they are taken in).
    let bounds = |pts: &[[f64; 2]]| {
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        for p in pts {
            lo = [lo[0].min(p[0]), lo[1].min(p[1])];
            hi = [hi[0].max(p[0]), hi[1].max(p[1])];
        }
        (lo, hi)
    };
    let (lo, hi) = rooms
        .par_iter()
        .map(|r| r.as_slice())
        .chain(rayon::iter::once(walls))
        .map(bounds)
        .reduce(
            || ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]),
            |a, b| {
                (
                    [a.0[0].min(b.0[0]), a.0[1].min(b.0[1])],
                    [a.1[0].max(b.1[0]), a.1[1].max(b.1[1])],
                )
            },
        );
    let nx = ((hi[0] - lo[0]) / cell) as usize + 3;
    let ny = ((hi[1] - lo[1]) / cell) as usize + 3;
    if nx * ny > 40_000_000 {
        return rooms.to_vec();
    }
    let ij = |p: &[f64; 2]| {
        (
            ((p[0] - lo[0]) / cell) as usize + 1,
            ((p[1] - lo[1]) / cell) as usize + 1,
        )
    };
    // Each wall point closes its cell and the eight around it: the points mark their own
    // cells, and the marks are then widened by a cell along the rows and across them (two
    // passes over the grid instead of nine stores a point). No point's cell lies on the grid's
    // border (the grid has a cell to spare on every side), so a row's widening never reaches
    // into the next row, and the border is reached only from the cells inside it.
    let n = nx * ny;
    let mut hit = vec![false; n];
    for p in walls {
        let (i, j) = ij(p);
        hit[j * nx + i] = true;
    }
    let mut along = vec![false; n];
    for k in 1..n - 1 {
        along[k] = hit[k - 1] | hit[k] | hit[k + 1];
    }
    let mut wall = along.clone();
    for k in 0..n - nx {
        wall[k] |= along[k + nx];
        wall[k + nx] |= along[k];
    }
    // Free regions (4-connected).
    let mut region = vec![u32::MAX; nx * ny];
    let mut count = 0u32;
    for s in 0..nx * ny {
        if wall[s] || region[s] != u32::MAX {
            continue;
        }
        let mut stack = vec![s];
        region[s] = count;
        while let Some(c) = stack.pop() {
            for m in crate::geometry::neighbours4(c, nx, ny) {
                if !wall[m] && region[m] == u32::MAX {
                    region[m] = count;
                    stack.push(m);
                }
            }
        }
        count += 1;
    }
    // A point on a wall cell takes the region of the nearest free cell within two cells.
    let region_of = |p: &[f64; 2]| -> Option<u32> {
        let (i, j) = ij(p);
        if region[j * nx + i] != u32::MAX {
            return Some(region[j * nx + i]);
        }
        for r in 1..=2usize {
            for dj in -(r as i64)..=r as i64 {
                for di in -(r as i64)..=r as i64 {
                    let (a, b) = (i as i64 + di, j as i64 + dj);
                    if a >= 0 && b >= 0 && (a as usize) < nx && (b as usize) < ny {
                        let g = region[b as usize * nx + a as usize];
                        if g != u32::MAX {
                            return Some(g);
                        }
                    }
                }
            }
        }
        None
    };
    let labels: Vec<Vec<Option<u32>>> = rooms
        .par_iter()
        .map(|pts| pts.iter().map(region_of).collect())
        .collect();
    let mut votes: CellMap<u32, Vec<usize>> = CellMap::default();
    for (r, l) in labels.iter().enumerate() {
        for (g, n) in runs(l.iter().flatten().copied()) {
            let v = votes.entry(g).or_insert_with(|| vec![0; rooms.len()]);
            v[r] += n;
        }
    }
    // Owner: the space with the largest share of its own points in the region (a leak is a
    // small share of the leaking space's points, a room's own floor most of them).
    let totals: Vec<f64> = rooms.iter().map(|p| p.len().max(1) as f64).collect();
    let owner: CellMap<u32, usize> = votes
        .iter()
        .map(|(g, v)| {
            (
                *g,
                (0..v.len())
                    .max_by(|&a, &b| {
                        (v[a] as f64 / totals[a])
                            .total_cmp(&(v[b] as f64 / totals[b]))
                            .then(b.cmp(&a))
                    })
                    .unwrap(),
            )
        })
        .collect();
    rooms
        .par_iter()
        .enumerate()
        .map(|(r, pts)| {
            // A space keeps the regions it owns and the one holding at least half its points
            // (a region the walls did not close may be shared by several rooms).
            let keep = |g: u32| owner[&g] == r || votes[&g][r] as f64 >= 0.5 * totals[r];
            let mut last = None;
            let mut out = Vec::with_capacity(pts.len());
            out.extend(
                pts.iter()
                    .zip(&labels[r])
                    .filter(|(_, g)| match (**g, last) {
                        (None, _) => false,
                        (Some(g), Some((l, k))) if l == g => k,
                        (Some(g), _) => {
                            let k = keep(g);
                            last = Some((g, k));
                            k
                        }
                    })
                    .map(|(p, _)| *p),
            );
            out
        })
        .collect()
}

/// Robust extents of a point set.
pub fn extents(pts: &[[f64; 2]], trim: f64) -> Rect {
    let n = pts.len();
    // The ranks `quantile` takes for `trim` and `1 - trim`.
    let rank = |q: f64| ((n.max(1) - 1) as f64 * q.clamp(0.0, 1.0)).round() as usize;
    let (k0, k1) = (rank(trim), rank(1.0 - trim));
    if n > 0 && k0 < n / 16 && n - 1 - k1 < n / 16 {
        // A thin trim: the few smallest and largest coordinates kept in heaps over one pass,
        // instead of copying the columns and selecting in them. The values at the ranks are
        // those `quantile` finds (the same order, `total_cmp`).
        let [x0, y0] = extreme::<false>(pts, k0 + 1);
        let [x1, y1] = extreme::<true>(pts, n - k1);
        return Rect { x0, x1, y0, y1 };
    }
    let mut xs: Vec<f64> = pts.iter().map(|p| p[0]).collect();
    let mut ys: Vec<f64> = pts.iter().map(|p| p[1]).collect();
    Rect {
        x0: quantile(&mut xs, trim).unwrap_or(0.0),
        x1: quantile(&mut xs, 1.0 - trim).unwrap_or(0.0),
        y0: quantile(&mut ys, trim).unwrap_or(0.0),
        y1: quantile(&mut ys, 1.0 - trim).unwrap_or(0.0),
    }
}

/// An `f64` ordered by `total_cmp`, largest first when `LARGE` (so that a max-heap of them
/// keeps its least extreme value on top).
#[derive(Clone, Copy, PartialEq)]
struct Ranked<const LARGE: bool>(f64);

impl<const LARGE: bool> Eq for Ranked<LARGE> {}

impl<const LARGE: bool> PartialOrd for Ranked<LARGE> {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl<const LARGE: bool> Ord for Ranked<LARGE> {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        let o = self.0.total_cmp(&other.0);
        if LARGE {
            o.reverse()
        } else {
            o
        }
    }
}

/// Per coordinate, the `m`-th smallest (or with `LARGE` the `m`-th largest) of `pts` by
/// `total_cmp`, for `1 <= m <= pts.len()`: the top of a heap of the `m` most extreme seen.
fn extreme<const LARGE: bool>(pts: &[[f64; 2]], m: usize) -> [f64; 2] {
    [0, 1].map(|c| {
        let mut heap = std::collections::BinaryHeap::with_capacity(m + 1);
        for p in pts {
            let v = Ranked::<LARGE>(p[c]);
            if heap.len() < m {
                heap.push(v);
            } else if v < *heap.peek().unwrap() {
                heap.pop();
                heap.push(v);
            }
        }
        heap.peek().map_or(0.0, |v| v.0)
    })
}

/// Table 3.4 for every room; `adjacency` holds index pairs into `rooms`, `walls` the wall
/// points in plan.
pub fn characteristics(
    rooms: &[Vec<[f64; 2]>],
    walls: &[[f64; 2]],
    adjacency: &[(usize, usize)],
    p: &Params,
) -> Vec<RoomStats> {
    let cleaned = remove_leaks(&split_by_walls(rooms, walls, p.wall_cell), p);
    cleaned
        .into_par_iter()
        .enumerate()
        .map(|(r, pts)| {
            let mut neighbours: Vec<usize> = adjacency
                .iter()
                .filter_map(|&(a, b)| {
                    if a == r {
                        Some(b)
                    } else if b == r {
                        Some(a)
                    } else {
                        None
                    }
                })
                .collect();
            neighbours.sort_unstable();
            neighbours.dedup();
            RoomStats {
                extent: extents(&pts, p.extent_trim),
                total: rooms[r].len(),
                points: pts,
                neighbours,
            }
        })
        .collect()
}

/// Adjacency from the rooms' extents: boxes closer than `tolerance` that share at least
/// `min_overlap` metres of a side.
pub fn derive_adjacency(
    stats: &[RoomStats],
    tolerance: f64,
    min_overlap: f64,
) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    for a in 0..stats.len() {
        for b in (a + 1)..stats.len() {
            let (p, q) = (&stats[a].extent, &stats[b].extent);
            let gap_x = (q.x0 - p.x1).max(p.x0 - q.x1);
            let gap_y = (q.y0 - p.y1).max(p.y0 - q.y1);
            let over_x = p.x1.min(q.x1) - p.x0.max(q.x0);
            let over_y = p.y1.min(q.y1) - p.y0.max(q.y0);
            let side_by_side = gap_x <= tolerance && over_y >= min_overlap;
            let above = gap_y <= tolerance && over_x >= min_overlap;
            if side_by_side || above {
                out.push((a, b));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fill(r: Rect, step: f64) -> Vec<[f64; 2]> {
        let mut v = Vec::new();
        let mut x = r.x0;
        while x <= r.x1 {
            let mut y = r.y0;
            while y <= r.y1 {
                v.push([x, y]);
                y += step;
            }
            x += step;
        }
        v
    }

    #[test]
    fn walls_cut_off_what_was_seen_through_a_door() {
        // Rooms A (x < 4) and B (x > 4.2), a wall at 4.0..4.2 with a door whose lintel closes
        // it in plan; A's scanner saw a cone of B's floor, denser than B's own points there.
        let mut wall = Vec::new();
        for j in 0..300 {
            for x in [4.0, 4.1, 4.2] {
                wall.push([x, j as f64 * 0.01]);
            }
        }
        // The exterior walls close the storey.
        for k in 0..=840 {
            let t = k as f64 * 0.01 - 0.1;
            wall.extend([[t, -0.1], [t, 3.1]]);
            if k <= 320 {
                wall.extend([[-0.1, t], [8.2, t]]);
            }
        }
        let mut ra = fill(
            Rect {
                x0: 0.0,
                y0: 0.0,
                x1: 3.95,
                y1: 3.0,
            },
            0.05,
        );
        ra.extend(fill(
            Rect {
                x0: 4.25,
                y0: 0.5,
                x1: 6.0,
                y1: 2.5,
            },
            0.05,
        ));
        let rb = fill(
            Rect {
                x0: 4.25,
                y0: 0.0,
                x1: 8.0,
                y1: 3.0,
            },
            0.1,
        );
        let p = Params {
            min_points: 1,
            wall_cell: 0.05,
            leak_cell: 0.0,
            leak_majority: 0.5,
            extent_trim: 0.0,
        };
        let s = characteristics(&[ra, rb], &wall, &[], &p);
        assert!((s[0].extent.x1 - 3.95).abs() < 1e-9, "{:?}", s[0].extent);
        assert!((s[1].extent.x0 - 4.25).abs() < 0.01 && s[1].extent.x1 > 7.9);
    }

    #[test]
    fn leaked_points_do_not_stretch_a_room() {
        let a = Rect {
            x0: 0.0,
            y0: 0.0,
            x1: 4.0,
            y1: 3.0,
        };
        let b = Rect {
            x0: 4.3,
            y0: 0.0,
            x1: 8.0,
            y1: 3.0,
        };
        let mut ra = fill(a, 0.05);
        // Room A's scanner saw 1.5 m into room B through a door.
        ra.extend(fill(
            Rect {
                x0: 4.3,
                y0: 1.0,
                x1: 5.8,
                y1: 2.0,
            },
            0.1,
        ));
        let rb = fill(b, 0.05);
        let p = Params {
            min_points: 1,
            wall_cell: 0.0,
            leak_cell: 0.25,
            leak_majority: 0.5,
            extent_trim: 0.0,
        };
        let s = characteristics(&[ra.clone(), rb], &[], &[(0, 1)], &p);
        assert!((s[0].extent.x1 - 4.0).abs() < 0.06, "{:?}", s[0].extent);
        assert_eq!(s[0].neighbours, vec![1]);
        assert_eq!(s[0].total, ra.len());
        let p0 = Params {
            leak_cell: 0.0,
            ..p
        };
        let s = characteristics(&[ra, fill(b, 0.05)], &[], &[], &p0);
        assert!(
            s[0].extent.x1 > 5.6,
            "without cleaning the leak stretches the room"
        );
        assert_eq!(derive_adjacency(&s, 0.5, 0.2), vec![(0, 1)]);
    }
}
