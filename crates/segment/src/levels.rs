//! Floor and ceiling levels: where the horizontal surfaces of the storey lie, region by region.
//!
//! # Algorithm
//! Horizontal surfaces are found as modes of point height, as Okorn et al. ("Toward Automated
//! Modeling of Floor Plans", 3DPVT 2010) and Adan and Huber ("3D Reconstruction of Interior
//! Wall Surfaces under Occlusion and Clutter", 3DIMPVT 2011) find floors and ceilings, but per
//! region instead of once per storey, so that rooms with false ceilings keep their own level:
//!
//! 1. The plan is cut into cells of `level_cell` metres. Each cell's height histogram (bins of
//!    `level_bin`), summed with its eight neighbours', is searched for sharp peaks: the points
//!    within two bins of a peak outnumber `peak_contrast` times what the bins 3 to 8 away hold
//!    on average. A wall spreads its points evenly over the height and makes no peak.
//! 2. The cell's floor is its lowest peak of at least `peak_share` of its strongest; its
//!    ceilings are the peaks at least `min_room_height` above the floor and of at least
//!    `peak_share` of the strongest of them. Cells without a floor or ceiling take their
//!    nearest neighbour's.
//! 3. The tolerance of a level is `surface_sigmas` robust standard deviations (1.4826 × the
//!    median absolute deviation) of the points near the floor levels (and, for ceilings, near
//!    the ceiling levels), clamped to `[surface_tolerance_min, surface_tolerance_max]`.
//! 4. In each fine cell (`fine_cell` metres) a level of its coarse cell is used only where it
//!    is seen again as a peak: more points within the tolerance than `peak_contrast / 2` times
//!    those in the bands from one to three tolerances beside it. A wall face crossing a
//!    neighbouring room's lower ceiling height is no ceiling there, and a ceiling seen beyond
//!    a wall is not used on the wall's near side.

use crate::grid::{Raster, NONE};
use crate::Params;
use spacewise_cloud::Class;

/// Most levels a cell keeps (its floor and up to this many minus one ceilings).
const MAX_LEVELS: usize = 6;

/// The levels of one coarse cell: `floor`, then ceilings ascending.
#[derive(Debug, Clone, Default, PartialEq)]
struct CellLevels {
    floor: Option<f64>,
    ceilings: Vec<f64>,
    /// Bit `l`: level `l` (0 the floor) was measured from the cell's own points.
    measured: u8,
}

/// Floor and ceiling levels over the plan.
#[derive(Debug, Clone)]
pub struct Levels {
    fine: Raster,
    /// The coarse cell of each fine cell (that of its centre).
    fine_coarse: Vec<u32>,
    cells: Vec<CellLevels>,
    /// Per fine cell: bit 0 the floor is seen there, bit 1 + k ceiling `k` of its coarse cell.
    active: Vec<u8>,
    /// Per fine cell: whether any sampled point fell in it (else every level counts).
    seen: Vec<bool>,
    /// Half-width (m) of the floor band and of the ceiling band.
    pub floor_tolerance: f64,
    pub ceiling_tolerance: f64,
    /// Robust standard deviation (m) of the points about the floor levels.
    pub floor_sigma: f64,
}

/// Peaks of a histogram: (height of the peak's centre of mass, points within two bins).
fn peaks(h: &[u32], z0: f64, bin: f64, contrast: f64, min_points: u32) -> Vec<(f64, u32)> {
    let n = h.len();
    let sum = |a: usize, b: usize| -> u32 { h[a.min(n)..b.min(n)].iter().sum() };
    let mass: Vec<u32> = (0..n).map(|b| sum(b.saturating_sub(2), b + 3)).collect();
    let mut out = Vec::new();
    let mut b = 0;
    while b < n {
        let m = mass[b];
        let lo = b.saturating_sub(2);
        let is_max = m > 0
            && (lo..(b + 3).min(n)).all(|c| mass[c] < m || (mass[c] == m && c >= b))
            && m >= min_points;
        if !is_max {
            b += 1;
            continue;
        }
        // The bins 3 to 8 away on either side (fewer at the histogram's ends).
        let (b_lo, b_hi) = (b.saturating_sub(8), b.saturating_sub(2));
        let (a_lo, a_hi) = ((b + 3).min(n), (b + 9).min(n));
        let (below, above) = (sum(b_lo, b_hi), sum(a_lo, a_hi));
        let width = (b_hi - b_lo + a_hi - a_lo).max(1);
        let background = (below + above) as f64 / width as f64;
        if m as f64 >= contrast * 5.0 * background {
            // The peak's fullest bin (the window's maximum leans towards a wall's points at
            // the histogram's end), and the centre of mass of it and its two neighbours.
            let top = (lo..(b + 3).min(n))
                .max_by_key(|&c| (h[c], std::cmp::Reverse(c)))
                .unwrap_or(b);
            let first = top.saturating_sub(1);
            let (mut w, mut s) = (0.0, 0.0);
            for (c, &v) in h.iter().enumerate().take((top + 2).min(n)).skip(first) {
                w += v as f64;
                s += v as f64 * (z0 + (c as f64 + 0.5) * bin);
            }
            out.push((s / w, m));
            b += 5;
        } else {
            b += 1;
        }
    }
    out
}

fn fill_nearest(r: &Raster, cells: &mut [CellLevels], has: impl Fn(&CellLevels) -> bool) {
    let mut label: Vec<u32> = (0..cells.len())
        .map(|k| if has(&cells[k]) { k as u32 } else { NONE })
        .collect();
    if label.iter().all(|&l| l == NONE) {
        return;
    }
    let pass = vec![true; cells.len()];
    crate::grid::grow(r, &mut label, &pass, u32::MAX);
    let from: Vec<CellLevels> = cells.to_vec();
    for (k, c) in cells.iter_mut().enumerate() {
        let src = &from[label[k] as usize];
        if !has(c) {
            if c.floor.is_none() {
                c.floor = src.floor;
            }
            if c.ceilings.is_empty() {
                c.ceilings = src.ceilings.clone();
            }
        }
    }
}

/// Sub-bins (of [`SUB_BIN`] metres) of the histogram about a level that refines it: ±8 cm.
const SUB: usize = 80;
const SUB_BIN: f64 = 0.002;

/// Where, relative to the centre of `h` (a histogram about a candidate level), the median of
/// the points within 4 cm of it lies, and how many they are, when they show a surface: at
/// least five, and within a centimetre of the median three times as dense as in the 5 cm below
/// or above it (a wall spreads its points evenly, also where it meets the ceiling). `None`
/// otherwise.
fn surface_offset(h: &[u32; SUB]) -> Option<(f64, u32)> {
    let count = |a: usize, z: usize| -> u32 { h[a.min(SUB)..z.min(SUB)].iter().sum() };
    let (lo, hi) = (SUB / 2 - 20, SUB / 2 + 20);
    let total = count(lo, hi);
    if total < 5 {
        return None;
    }
    let mut acc = 0;
    let b = (lo..hi).find(|&b| {
        acc += h[b];
        2 * acc >= total
    })?;
    let near = count(b - 5, b + 6);
    let below = count(b.saturating_sub(30), b - 5);
    let above = count(b + 6, b + 31);
    (25 * near >= 33 * below.max(above))
        .then_some(((b as f64 + 0.5 - (SUB / 2) as f64) * SUB_BIN, total))
}

/// Robust standard deviation: 1.4826 × the median absolute deviation from zero.
fn robust_sigma(mut d: Vec<f64>) -> Option<f64> {
    if d.is_empty() {
        return None;
    }
    let mid = d.len() / 2;
    let (_, m, _) = d.select_nth_unstable_by(mid, |a, b| a.total_cmp(b));
    Some(1.4826 * *m)
}

impl Levels {
    /// Finds the levels from the points `pts` (x, y, z; a sample of the cloud) within the plan
    /// rectangle `[lo, hi]` and heights `[z_lo, z_hi]`. `None` when no floor is found anywhere.
    pub fn find(
        pts: &[[f64; 3]],
        lo: [f64; 2],
        hi: [f64; 2],
        z_range: [f64; 2],
        p: &Params,
    ) -> Option<Levels> {
        let bin = p.level_bin;
        let nb = (((z_range[1] - z_range[0]) / bin).ceil() as usize).max(1);
        // Coarser cells if the histograms would not fit in 64 M counters.
        let mut cell = p.level_cell;
        while Raster::new(lo, hi, cell).len() * nb > 64_000_000 {
            cell *= 1.5;
        }
        // Fine cells too, past a quarter of the plan maps' cells.
        let mut fine_cell = p.fine_cell.min(cell);
        while Raster::new(lo, hi, fine_cell).len() > p.max_plan_cells / 4 {
            fine_cell *= 1.5;
        }
        let cell = cell.max(fine_cell);
        let coarse = Raster::new(lo, hi, cell);
        let fine = Raster::new(lo, hi, fine_cell);
        let zbin = |z: f64| -> Option<usize> {
            // Non-negative values truncate to their floor.
            let b = (z - z_range[0]) / bin;
            (b >= 0.0 && b < nb as f64).then_some(b as usize)
        };
        let mut hist = vec![0u32; coarse.len() * nb];
        for q in pts {
            if let (Some(k), Some(b)) = (coarse.index(q[0], q[1]), zbin(q[2])) {
                hist[k * nb + b] += 1;
            }
        }
        let min_points = 8;
        let mut cells = vec![CellLevels::default(); coarse.len()];
        let mut window = vec![0u32; nb];
        for (k, c) in cells.iter_mut().enumerate() {
            window.iter_mut().for_each(|v| *v = 0);
            for m in std::iter::once(k).chain(coarse.neighbours8(k)) {
                for (w, h) in window.iter_mut().zip(&hist[m * nb..(m + 1) * nb]) {
                    *w += h;
                }
            }
            let pk = peaks(&window, z_range[0], bin, p.peak_contrast, min_points);
            let strongest = pk.iter().map(|x| x.1).max().unwrap_or(0);
            let Some(&(floor, _)) = pk
                .iter()
                .find(|x| x.1 as f64 >= p.peak_share * strongest as f64)
            else {
                continue;
            };
            let high: Vec<(f64, u32)> = pk
                .iter()
                .copied()
                .filter(|x| x.0 >= floor + p.min_room_height)
                .collect();
            let top = high.iter().map(|x| x.1).max().unwrap_or(0);
            c.floor = Some(floor);
            c.ceilings = high
                .iter()
                .filter(|x| x.1 as f64 >= p.peak_share * top as f64)
                .map(|x| x.0)
                .take(MAX_LEVELS - 1)
                .collect();
        }
        if cells.iter().all(|c| c.floor.is_none()) {
            return None;
        }
        fill_nearest(&coarse, &mut cells, |c| c.floor.is_some());
        fill_nearest(&coarse, &mut cells, |c| !c.ceilings.is_empty());

        let fine_coarse: Vec<u32> = (0..fine.len())
            .map(|f| {
                let c = fine.centre(f);
                coarse.index(c[0], c[1]).unwrap_or(0) as u32
            })
            .collect();
        // Each point's fine cell, and through it its coarse cell, as classification sees them.
        let fine_of: Vec<u32> = pts
            .iter()
            .map(|q| fine.index(q[0], q[1]).map_or(NONE, |f| f as u32))
            .collect();
        // Each level to the median height of its cell's points near it (the histogram placed
        // it at a bin's centre), where they show a surface.
        let mut fine_hist = vec![[[0u32; SUB]; MAX_LEVELS]; coarse.len()];
        for (q, &f) in pts.iter().zip(&fine_of) {
            if f == NONE {
                continue;
            }
            let k = fine_coarse[f as usize] as usize;
            let c = &cells[k];
            for (l, v) in c.floor.iter().chain(c.ceilings.iter()).enumerate() {
                let b = (q[2] - v) / SUB_BIN + (SUB / 2) as f64;
                if b >= 0.0 && b < SUB as f64 {
                    fine_hist[k][l][b as usize] += 1;
                }
            }
        }
        // A level without a surface of its own takes the best-supported refined level of a
        // neighbour within two bins.
        let refined: Vec<Vec<Option<(f64, u32)>>> = cells
            .iter()
            .zip(&fine_hist)
            .map(|(c, h)| {
                let levels = c.floor.iter().chain(c.ceilings.iter());
                levels
                    .enumerate()
                    .map(|(l, v)| surface_offset(&h[l]).map(|(d, n)| (v + d, n)))
                    .collect()
            })
            .collect();
        for (k, c) in cells.iter_mut().enumerate() {
            let levels = c.floor.iter_mut().chain(c.ceilings.iter_mut());
            for (l, v) in levels.enumerate() {
                *v = match refined[k][l] {
                    Some((r, _)) => {
                        c.measured |= 1 << l;
                        r
                    }
                    None => coarse
                        .neighbours8(k)
                        .flat_map(|m| refined[m].iter().flatten().copied())
                        .filter(|(r, _)| (r - *v).abs() <= 2.0 * bin)
                        .max_by_key(|&(_, n)| n)
                        .map_or(*v, |(r, _)| r),
                };
            }
        }
        // Tolerances from the spread about the levels.
        let near = 0.1;
        let (mut df, mut dc) = (Vec::new(), Vec::new());
        for (q, &f) in pts.iter().zip(&fine_of) {
            if f == NONE {
                continue;
            }
            let c = &cells[fine_coarse[f as usize] as usize];
            if let Some(fl) = c.floor {
                if (q[2] - fl).abs() < near {
                    df.push((q[2] - fl).abs());
                }
            }
            if let Some(d) = c
                .ceilings
                .iter()
                .map(|l| (q[2] - l).abs())
                .min_by(|a, b| a.total_cmp(b))
            {
                if d < near {
                    dc.push(d);
                }
            }
        }
        let clamp =
            |s: f64| (p.surface_sigmas * s).clamp(p.surface_tolerance_min, p.surface_tolerance_max);
        let floor_sigma = robust_sigma(df).unwrap_or(p.surface_tolerance_max);
        let floor_tolerance = clamp(floor_sigma);
        let ceiling_tolerance = robust_sigma(dc).map_or(floor_tolerance, clamp);

        // Which levels each fine cell sees as peaks of its own.
        let mut support = vec![[0u32; 2 * MAX_LEVELS]; fine.len()];
        let mut seen = vec![false; fine.len()];
        for (q, &f) in pts.iter().zip(&fine_of) {
            if f == NONE {
                continue;
            }
            let f = f as usize;
            seen[f] = true;
            let c = &cells[fine_coarse[f] as usize];
            let levels = c.floor.iter().chain(c.ceilings.iter());
            for (k, l) in levels.enumerate() {
                let tol = if k == 0 {
                    floor_tolerance
                } else {
                    ceiling_tolerance
                };
                let d = (q[2] - l).abs();
                if d <= tol {
                    support[f][2 * k] += 1;
                } else if d <= 3.0 * tol {
                    support[f][2 * k + 1] += 1;
                }
            }
        }
        let active = support
            .iter()
            .map(|s| {
                let mut bits = 0u8;
                for k in 0..MAX_LEVELS {
                    let (on, beside) = (s[2 * k] as f64, s[2 * k + 1] as f64);
                    if on > 0.0 && on >= p.peak_contrast / 2.0 * beside {
                        bits |= 1 << k;
                    }
                }
                bits
            })
            .collect();
        Some(Levels {
            fine,
            fine_coarse,
            cells,
            active,
            seen,
            floor_tolerance,
            ceiling_tolerance,
            floor_sigma,
        })
    }

    fn at(&self, x: f64, y: f64) -> Option<(usize, &CellLevels)> {
        let f = self.fine.index(x, y)?;
        Some((f, &self.cells[self.fine_coarse[f] as usize]))
    }

    fn is_active(&self, f: usize, level: usize) -> bool {
        !self.seen[f] || self.active[f] & (1 << level) != 0
    }

    /// The floor level under a plan point (of its region, whether or not seen right there).
    pub fn floor_at(&self, x: f64, y: f64) -> Option<f64> {
        self.at(x, y)?.1.floor
    }

    /// The lowest ceiling seen right above a plan point, else the lowest of its region: the
    /// height a wall standing there must reach.
    pub fn ceiling_at(&self, x: f64, y: f64) -> Option<f64> {
        self.column_at(x, y).map(|c| c.1)
    }

    /// [`Levels::floor_at`] and [`Levels::ceiling_at`] together.
    pub fn column_at(&self, x: f64, y: f64) -> Option<(f64, f64)> {
        let (f, c) = self.at(x, y)?;
        let ceiling = c
            .ceilings
            .iter()
            .enumerate()
            .find(|(k, _)| self.is_active(f, k + 1))
            .or_else(|| c.ceilings.iter().enumerate().next())
            .map(|(_, l)| *l)?;
        Some((c.floor?, ceiling))
    }

    /// Floor or ceiling, for a point on one of the levels seen at its place; `None` otherwise.
    ///
    /// ```
    /// use spacewise_segment::{levels::Levels, Params};
    /// use spacewise_cloud::Class;
    /// // A 4 x 4 m room: floor at 0, ceiling at 2.7, walls around it.
    /// let mut pts = Vec::new();
    /// for i in 0..80 { for j in 0..80 {
    ///     let (x, y) = (i as f64 * 0.05, j as f64 * 0.05);
    ///     pts.push([x, y, 0.001 * ((i * 7 + j) % 5) as f64]);
    ///     pts.push([x, y, 2.7]);
    /// } }
    /// for i in 0..80 { for k in 0..54 { pts.push([i as f64 * 0.05, 0.0, k as f64 * 0.05]); } }
    /// let l = Levels::find(&pts, [0.0, 0.0], [4.0, 4.0], [-0.5, 3.2], &Params::default()).unwrap();
    /// assert_eq!(l.classify(2.0, 2.0, 0.002), Some(Class::Floor));
    /// assert_eq!(l.classify(2.0, 2.0, 2.7), Some(Class::Ceiling));
    /// assert_eq!(l.classify(2.0, 2.0, 1.2), None);
    /// ```
    pub fn classify(&self, x: f64, y: f64, z: f64) -> Option<Class> {
        let (f, c) = self.at(x, y)?;
        if let Some(fl) = c.floor {
            if (z - fl).abs() <= self.floor_tolerance && self.is_active(f, 0) {
                return Some(Class::Floor);
            }
        }
        for (k, l) in c.ceilings.iter().enumerate() {
            if (z - l).abs() <= self.ceiling_tolerance && self.is_active(f, k + 1) {
                return Some(Class::Ceiling);
            }
        }
        None
    }

    /// Every distinct level found (floors first, then ceilings), rounded to the centimetre, for
    /// the log.
    pub fn summary(&self) -> (Vec<f64>, Vec<f64>) {
        let round = |v: f64| (v * 100.0).round() / 100.0;
        let measured = |c: &CellLevels, l: usize| c.measured & (1 << l) != 0;
        let mut f: Vec<f64> = self
            .cells
            .iter()
            .filter(|c| measured(c, 0))
            .filter_map(|c| c.floor)
            .map(round)
            .collect();
        let mut c: Vec<f64> = self
            .cells
            .iter()
            .flat_map(|c| {
                c.ceilings
                    .iter()
                    .enumerate()
                    .filter(|(l, _)| measured(c, l + 1))
                    .map(|(_, v)| *v)
            })
            .map(round)
            .collect();
        for v in [&mut f, &mut c] {
            v.sort_by(|a, b| a.total_cmp(b));
            v.dedup_by(|a, b| (*a - *b).abs() < 0.035);
        }
        (f, c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sharp_peak_over_an_even_spread() {
        let mut h = vec![10u32; 100];
        h[40] += 300;
        h[41] += 200;
        let p = peaks(&h, 0.0, 0.02, 3.0, 8);
        assert_eq!(p.len(), 1);
        assert!((p[0].0 - 0.81).abs() < 0.01, "{p:?}");
        assert!(peaks(&vec![10u32; 100], 0.0, 0.02, 3.0, 8).is_empty());
    }

    #[test]
    fn two_rooms_with_two_ceilings_keep_their_own() {
        // Room A (x < 3) with a ceiling at 2.4, room B (x > 3.2) at 2.9, a wall between them.
        let mut pts = Vec::new();
        for i in 0..130 {
            for j in 0..60 {
                let (x, y) = (i as f64 * 0.05, j as f64 * 0.05);
                if (3.0..3.2).contains(&x) {
                    continue;
                }
                pts.push([x, y, 0.0]);
                pts.push([x, y, if x < 3.0 { 2.4 } else { 2.9 }]);
            }
        }
        for j in 0..60 {
            for k in 0..290 {
                let (y, z) = (j as f64 * 0.05, k as f64 * 0.01);
                if z < 2.4 {
                    pts.push([2.99, y, z]);
                }
                pts.push([3.21, y, z]);
            }
        }
        let l = Levels::find(
            &pts,
            [0.0, 0.0],
            [6.5, 3.0],
            [-0.5, 3.5],
            &Params::default(),
        )
        .unwrap();
        let (f, c) = l.summary();
        assert_eq!(f, vec![0.0]);
        assert_eq!(c, vec![2.4, 2.9]);
        assert_eq!(l.classify(1.0, 1.0, 2.4), Some(Class::Ceiling));
        assert_eq!(l.classify(5.0, 1.0, 2.9), Some(Class::Ceiling));
        // Room B's wall face at room A's ceiling height is wall, not ceiling.
        assert_eq!(l.classify(3.21, 1.5, 2.4), None);
        // Each face must reach its own room's ceiling.
        assert!((l.ceiling_at(3.21, 1.5).unwrap() - 2.9).abs() < 0.01);
        assert!((l.ceiling_at(2.99, 1.5).unwrap() - 2.4).abs() < 0.01);
    }
}
