//! A static spatial index of plane segments (and points, as segments of length 0), for the
//! searches that would otherwise compare every element with every other: which walls come
//! near a point, a wall or a box.
//!
//! # Algorithm
//!
//! A sparse uniform grid kept as one sorted list of `(column, row, item)` entries. Each segment
//! is cut into pieces no longer than a cell, and every cell that a piece's bounding box, grown
//! by the index's `reach`, touches gets an entry; a query takes the cells its box covers (one
//! binary search per column) and returns the items found there, sorted and without repeats.
//! So a query returns every item whose segment lies within `reach` of the box (and some that
//! do not: the callers test their exact rule on what it returns).
//!
//! The cell is the segments' median length, at least four times the reach (with a rounding
//! slack of 1e-9 of the largest coordinate), and at least a sixteenth of the mean length, so that no segment has more than `16 n + 1` pieces and the
//! index stays linear in size however the lengths are spread. Items with a coordinate that is
//! not finite cannot be placed: every query returns them. Everything is deterministic (no
//! hashing); building costs O(n log n), a query O(log n) per column plus what it returns.
//!
//! ```
//! use spacewise_model::index::SegmentIndex;
//! let walls = [[[0.0, 0.0], [10.0, 0.0]], [[10.0, 0.0], [10.0, 6.0]], [[50.0, 50.0], [60.0, 50.0]]];
//! let index = SegmentIndex::new(&walls, 0.01);
//! // The walls that may lie within 1 cm of the point (10, 3): the first two (the grid's cells
//! // are as large as a wall), not the far one.
//! assert_eq!(index.near([10.0, 3.0], [10.0, 3.0]), vec![0, 1]);
//! assert_eq!(index.near([55.0, 50.0], [55.0, 50.0]), vec![2]);
//! ```

/// A segment `[start, end]` in the plane.
pub type Segment = [[f64; 2]; 2];

/// The index; see the module's documentation.
#[derive(Debug, Clone)]
pub struct SegmentIndex {
    cell: f64,
    /// `(column, row, item)`, sorted.
    entries: Vec<(i64, i64, u32)>,
    /// Items that could not be placed (a coordinate not finite): returned by every query.
    everywhere: Vec<u32>,
    len: usize,
}

/// Rounding slack added to the reach: relative to the coordinates' size, so that a distance a
/// caller computes as within its tolerance is never left out by the grid.
fn slack(v: f64) -> f64 {
    1e-6 + 1e-9 * v.abs()
}

impl SegmentIndex {
    /// Indexes `segments` (item `k` is `segments[k]`) for queries about what lies within
    /// `reach` of a box.
    ///
    /// # Panics
    ///
    /// Never; more than `u32::MAX` segments are not indexed beyond that count (no model has
    /// four billion walls).
    pub fn new(segments: &[Segment], reach: f64) -> SegmentIndex {
        let reach = if reach.is_finite() {
            reach.max(0.0)
        } else {
            0.0
        };
        let n = segments.len().min(u32::MAX as usize);
        let finite = |s: &Segment| s.iter().flatten().all(|v| v.is_finite());
        let mut lengths: Vec<f64> = segments[..n]
            .iter()
            .filter(|s| finite(s))
            .map(|s| (s[1][0] - s[0][0]).hypot(s[1][1] - s[0][1]))
            .filter(|l| l.is_finite())
            .collect();
        let total: f64 = lengths.iter().sum();
        let median = if lengths.is_empty() {
            0.0
        } else {
            let k = lengths.len() / 2;
            *lengths.select_nth_unstable_by(k, f64::total_cmp).1
        };
        let size = segments[..n]
            .iter()
            .filter(|s| finite(s))
            .flat_map(|s| s.iter().flatten())
            .fold(0.0f64, |m, v| m.max(v.abs()));
        // Each piece's box grows by this much: the reach and the rounding slack.
        let grow = reach + slack(size);
        let mut cell = median
            .max(4.0 * grow)
            .max(total / (16.0 * lengths.len().max(1) as f64));
        if !cell.is_finite() {
            cell = f64::MAX;
        }
        let mut entries = Vec::new();
        let mut everywhere = Vec::new();
        for (k, s) in segments[..n].iter().enumerate() {
            let item = k as u32;
            if !finite(s) {
                everywhere.push(item);
                continue;
            }
            let [p, q] = *s;
            let len = (q[0] - p[0]).hypot(q[1] - p[1]);
            let pieces = if len.is_finite() {
                ((len / cell).ceil() as usize).clamp(1, 16 * n + 1)
            } else {
                1
            };
            for i in 0..pieces {
                let (t0, t1) = (i as f64 / pieces as f64, (i + 1) as f64 / pieces as f64);
                let a = [p[0] + (q[0] - p[0]) * t0, p[1] + (q[1] - p[1]) * t0];
                let b = [p[0] + (q[0] - p[0]) * t1, p[1] + (q[1] - p[1]) * t1];
                let lo = [a[0].min(b[0]), a[1].min(b[1])];
                let hi = [a[0].max(b[0]), a[1].max(b[1])];
                let (c0, r0) = (col(lo[0] - grow, cell), col(lo[1] - grow, cell));
                let (c1, r1) = (col(hi[0] + grow, cell), col(hi[1] + grow, cell));
                for c in c0..=c1 {
                    for r in r0..=r1 {
                        entries.push((c, r, item));
                    }
                }
            }
        }
        entries.sort_unstable();
        entries.dedup();
        SegmentIndex {
            cell,
            entries,
            everywhere,
            len: n,
        }
    }

    /// Number of indexed items.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether nothing is indexed.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The items (ascending, each once) that may lie within the index's reach of the box
    /// `[lo, hi]`: every one that does, and possibly others. A box with a coordinate that is not
    /// finite returns every item.
    pub fn near(&self, lo: [f64; 2], hi: [f64; 2]) -> Vec<usize> {
        let mut out = Vec::new();
        self.near_into(lo, hi, &mut out);
        out
    }

    /// [`SegmentIndex::near`] into a buffer (cleared first), to query without allocating.
    pub fn near_into(&self, lo: [f64; 2], hi: [f64; 2], out: &mut Vec<usize>) {
        out.clear();
        if !lo.iter().chain(hi.iter()).all(|v| v.is_finite()) {
            out.extend(0..self.len);
            return;
        }
        let (c0, r0) = (
            col(lo[0].min(hi[0]), self.cell),
            col(lo[1].min(hi[1]), self.cell),
        );
        let (c1, r1) = (
            col(lo[0].max(hi[0]), self.cell),
            col(lo[1].max(hi[1]), self.cell),
        );
        let columns = (c1 as i128 - c0 as i128 + 1) as u128;
        if columns > self.entries.len() as u128 {
            // A box wider than the index has entries: one pass over them.
            out.extend(
                self.entries
                    .iter()
                    .filter(|e| (c0..=c1).contains(&e.0) && (r0..=r1).contains(&e.1))
                    .map(|e| e.2 as usize),
            );
        } else {
            for c in c0..=c1 {
                let from = self.entries.partition_point(|e| (e.0, e.1) < (c, r0));
                out.extend(
                    self.entries[from..]
                        .iter()
                        .take_while(|e| e.0 == c && e.1 <= r1)
                        .map(|e| e.2 as usize),
                );
            }
        }
        out.extend(self.everywhere.iter().map(|&k| k as usize));
        out.sort_unstable();
        out.dedup();
    }
}

/// The grid column (or row) of a coordinate; saturates far out, which only merges cells.
fn col(v: f64, cell: f64) -> i64 {
    (v / cell).floor() as i64
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic generator (SplitMix64) for the random layouts below.
    struct Mix(u64);
    impl Mix {
        fn f64(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// Distance from a point to a segment.
    fn dist(s: &Segment, p: [f64; 2]) -> f64 {
        let [a, b] = *s;
        let d = [b[0] - a[0], b[1] - a[1]];
        let l2 = d[0] * d[0] + d[1] * d[1];
        let t = if l2 > 0.0 {
            (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (p[0] - a[0] - t * d[0]).hypot(p[1] - a[1] - t * d[1])
    }

    #[test]
    fn queries_find_everything_within_reach() {
        let mut r = Mix(7);
        for (case, origin) in [[0.0, 0.0], [691_000.0, 5_334_000.0]].iter().enumerate() {
            // Short and long walls in all directions, points (length 0) among them.
            let segs: Vec<Segment> = (0..400)
                .map(|k| {
                    let p = [origin[0] + r.f64() * 80.0, origin[1] + r.f64() * 60.0];
                    let (len, a) = match k % 4 {
                        0 => (0.0, 0.0),
                        1 => (r.f64() * 40.0, r.f64() * 6.3),
                        _ => (r.f64() * 3.0, r.f64() * 6.3),
                    };
                    [p, [p[0] + len * a.cos(), p[1] + len * a.sin()]]
                })
                .collect();
            for reach in [0.0, 0.01, 0.3] {
                let index = SegmentIndex::new(&segs, reach);
                for _ in 0..300 {
                    let p = [origin[0] + r.f64() * 80.0, origin[1] + r.f64() * 60.0];
                    let got = index.near(p, p);
                    assert!(got.windows(2).all(|w| w[0] < w[1]), "sorted, each once");
                    for (k, s) in segs.iter().enumerate() {
                        if dist(s, p) <= reach {
                            assert!(got.contains(&k), "case {case}, reach {reach}: {k} missing");
                        }
                    }
                    // Boxes: every segment with an end inside is found.
                    let hi = [p[0] + 5.0 * r.f64(), p[1] + 5.0 * r.f64()];
                    let got = index.near(p, hi);
                    for (k, s) in segs.iter().enumerate() {
                        let inside = s.iter().any(|q| {
                            (p[0]..=hi[0]).contains(&q[0]) && (p[1]..=hi[1]).contains(&q[1])
                        });
                        assert!(!inside || got.contains(&k), "box misses {k}");
                    }
                }
                // The index prunes: a point far from everything finds nothing.
                let far = [origin[0] - 1000.0, origin[1]];
                assert!(index.near(far, far).is_empty());
            }
        }
    }

    #[test]
    fn odd_input_is_returned_everywhere() {
        let segs = [
            [[0.0, 0.0], [1.0, 0.0]],
            [[f64::NAN, 0.0], [1.0, 0.0]],
            [[0.0, 0.0], [f64::INFINITY, 0.0]],
            [[1e300, 1e300], [-1e300, -1e300]],
        ];
        let index = SegmentIndex::new(&segs, 0.01);
        // (The last one is finite but spans everything: the cell grows, nothing is lost.)
        let got = index.near([500.0, 500.0], [500.0, 500.0]);
        assert!([1, 2, 3].iter().all(|k| got.contains(k)), "{got:?}");
        assert_eq!(index.near([0.5, 0.0], [0.5, 0.0]), vec![0, 1, 2, 3]);
        let plain = SegmentIndex::new(&segs[..3], 0.01);
        assert_eq!(plain.near([500.0, 500.0], [500.0, 500.0]), vec![1, 2]);
        assert_eq!(index.near([f64::NAN, 0.0], [0.0, 0.0]).len(), 4);
        let empty = SegmentIndex::new(&[], 0.5);
        assert!(empty.is_empty() && empty.near([0.0; 2], [1.0; 2]).is_empty());
    }
}
