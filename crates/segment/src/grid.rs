//! A plan raster and the image operations the segmentation needs on it: exact Euclidean
//! distance transforms, morphology (dilation, erosion, closing as thresholds of the distance
//! transform), connected components and breadth-first growth of labels.
//!
//! # Algorithm
//! The distance transform is Felzenszwalb and Huttenlocher's lower envelope of parabolas
//! ("Distance Transforms of Sampled Functions", Theory of Computing 8, 2012), run over the rows
//! and then the columns: exact squared distances in O(cells). A disc of radius r is then
//! `d² ≤ r²`, so dilation, erosion and closing by a disc cost two transforms whatever the
//! radius, and have no preferred direction (walls at any angle are treated alike).

/// A regular grid over the plan: cell `(i, j)` covers `[x0 + i·cell, x0 + (i+1)·cell)` ×
/// `[y0 + j·cell, y0 + (j+1)·cell)`; cells are numbered row by row, `k = j·nx + i`.
///
/// ```
/// use spacewise_segment::grid::Raster;
/// let r = Raster::new([0.0, 0.0], [1.0, 0.5], 0.1);
/// assert_eq!((r.nx, r.ny), (10, 5));
/// assert_eq!(r.index(0.25, 0.05), Some(2));
/// assert_eq!(r.index(1.5, 0.05), None);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Raster {
    pub x0: f64,
    pub y0: f64,
    pub cell: f64,
    pub nx: usize,
    pub ny: usize,
}

impl Raster {
    /// The raster of cells of side `cell` covering `[lo, hi]` (at most 10⁷ cells a side, so
    /// that [`Raster::len`] never overflows: callers coarsen `cell` until the raster is as
    /// small as they need).
    pub fn new(lo: [f64; 2], hi: [f64; 2], cell: f64) -> Raster {
        let n = |a: f64, b: f64| (((b - a) / cell).ceil().min(1e7) as usize).max(1);
        Raster {
            x0: lo[0],
            y0: lo[1],
            cell,
            nx: n(lo[0], hi[0]),
            ny: n(lo[1], hi[1]),
        }
    }

    pub fn len(&self) -> usize {
        self.nx * self.ny
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Column and row of a plan point, or `None` outside.
    pub fn cell_of(&self, x: f64, y: f64) -> Option<(usize, usize)> {
        // Non-negative values truncate to their floor; NaN fails every comparison.
        let i = (x - self.x0) / self.cell;
        let j = (y - self.y0) / self.cell;
        if i >= 0.0 && j >= 0.0 && i < self.nx as f64 && j < self.ny as f64 {
            Some((i as usize, j as usize))
        } else {
            None
        }
    }

    /// The cell number of a plan point, or `None` outside.
    pub fn index(&self, x: f64, y: f64) -> Option<usize> {
        self.cell_of(x, y).map(|(i, j)| j * self.nx + i)
    }

    /// The centre of cell `k`.
    pub fn centre(&self, k: usize) -> [f64; 2] {
        let (i, j) = (k % self.nx, k / self.nx);
        [
            self.x0 + (i as f64 + 0.5) * self.cell,
            self.y0 + (j as f64 + 0.5) * self.cell,
        ]
    }

    /// The 4-neighbours of cell `k`.
    pub fn neighbours4(&self, k: usize) -> impl Iterator<Item = usize> {
        spacewise_geometry::neighbours4(k, self.nx, self.ny)
    }

    /// The 8-neighbours of cell `k`.
    pub fn neighbours8(&self, k: usize) -> impl Iterator<Item = usize> {
        let (nx, ny) = (self.nx as i64, self.ny as i64);
        let (i, j) = ((k as i64) % nx, (k as i64) / nx);
        (-1i64..=1)
            .flat_map(move |dj| (-1i64..=1).map(move |di| (di, dj)))
            .filter(|&(di, dj)| di != 0 || dj != 0)
            .filter_map(move |(di, dj)| {
                let (a, b) = (i + di, j + dj);
                (a >= 0 && b >= 0 && a < nx && b < ny).then_some((b * nx + a) as usize)
            })
    }
}

/// The cells of the 8-connected groups of `mask` whose bounding box's diagonal is at least
/// `min_length` (m): walls, not the pieces of furniture or noise a map also holds.
pub fn long_components(r: &Raster, mask: &[bool], min_length: f64) -> Vec<bool> {
    let (label, n) = components(r, mask, true);
    let mut bbox = vec![[usize::MAX, usize::MAX, 0, 0]; n];
    for (k, &l) in label.iter().enumerate() {
        if l == NONE {
            continue;
        }
        let (i, j) = (k % r.nx, k / r.nx);
        let b = &mut bbox[l as usize];
        *b = [b[0].min(i), b[1].min(j), b[2].max(i), b[3].max(j)];
    }
    let long: Vec<bool> = bbox
        .iter()
        .map(|b| {
            let (w, h) = ((b[2] - b[0] + 1) as f64, (b[3] - b[1] + 1) as f64);
            w.hypot(h) * r.cell >= min_length
        })
        .collect();
    label
        .iter()
        .map(|&l| l != NONE && long[l as usize])
        .collect()
}

/// One row or column of the transform: `d[q] = min_p (q - p)² + f[p]` over the `p` where `f`
/// is finite (infinite everywhere when none is).
fn envelope(f: &[f64], d: &mut [f64], v: &mut Vec<usize>, z: &mut Vec<f64>) {
    v.clear();
    z.clear();
    for (q, &fq) in f.iter().enumerate() {
        if !fq.is_finite() {
            continue;
        }
        let qf = q as f64;
        loop {
            match v.last() {
                None => {
                    v.push(q);
                    z.push(f64::NEG_INFINITY);
                    break;
                }
                Some(&p) => {
                    let pf = p as f64;
                    let s = ((fq + qf * qf) - (f[p] + pf * pf)) / (2.0 * (qf - pf));
                    if s <= *z.last().unwrap() {
                        v.pop();
                        z.pop();
                        continue;
                    }
                    v.push(q);
                    z.push(s);
                    break;
                }
            }
        }
    }
    if v.is_empty() {
        d.iter_mut().for_each(|x| *x = f64::INFINITY);
        return;
    }
    let mut k = 0;
    for (q, out) in d.iter_mut().enumerate() {
        let qf = q as f64;
        while k + 1 < v.len() && z[k + 1] < qf {
            k += 1;
        }
        let p = v[k] as f64;
        *out = (qf - p) * (qf - p) + f[v[k]];
    }
}

/// Squared Euclidean distance (in cells) from every cell to the nearest cell where `mask` is
/// true; infinite when there is none.
///
/// ```
/// use spacewise_segment::grid::{distance2, Raster};
/// let r = Raster::new([0.0, 0.0], [5.0, 1.0], 1.0);
/// let d = distance2(&r, &[true, false, false, false, false]);
/// assert_eq!(d, vec![0.0, 1.0, 4.0, 9.0, 16.0]);
/// ```
pub fn distance2(r: &Raster, mask: &[bool]) -> Vec<f64> {
    let (nx, ny) = (r.nx, r.ny);
    let mut g: Vec<f64> = mask
        .iter()
        .map(|&m| if m { 0.0 } else { f64::INFINITY })
        .collect();
    let (mut v, mut z) = (Vec::new(), Vec::new());
    let mut row = vec![0.0; nx];
    for j in 0..ny {
        let s = &mut g[j * nx..(j + 1) * nx];
        envelope(s, &mut row, &mut v, &mut z);
        s.copy_from_slice(&row);
    }
    let mut col = vec![0.0; ny];
    let mut out = vec![0.0; ny];
    for i in 0..nx {
        for j in 0..ny {
            col[j] = g[j * nx + i];
        }
        envelope(&col, &mut out, &mut v, &mut z);
        for j in 0..ny {
            g[j * nx + i] = out[j];
        }
    }
    g
}

/// Cells within `radius` (in cells) of a true cell.
pub fn dilate(r: &Raster, mask: &[bool], radius: f64) -> Vec<bool> {
    let r2 = radius * radius;
    distance2(r, mask).into_iter().map(|d| d <= r2).collect()
}

/// Cells farther than `radius` (in cells) from every false cell.
pub fn erode(r: &Raster, mask: &[bool], radius: f64) -> Vec<bool> {
    let inv: Vec<bool> = mask.iter().map(|m| !m).collect();
    dilate(r, &inv, radius).into_iter().map(|m| !m).collect()
}

/// Dilation then erosion by a disc: gaps narrower than twice `radius` are filled.
///
/// ```
/// use spacewise_segment::grid::{close, Raster};
/// let r = Raster::new([0.0, 0.0], [9.0, 1.0], 1.0);
/// let line = [true, true, true, false, false, true, true, true, true];
/// assert!(close(&r, &line, 1.5).iter().all(|&c| c), "a gap of two cells closes");
/// ```
pub fn close(r: &Raster, mask: &[bool], radius: f64) -> Vec<bool> {
    if radius <= 0.0 {
        return mask.to_vec();
    }
    erode(r, &dilate(r, mask, radius), radius)
}

/// No label.
pub const NONE: u32 = u32::MAX;

/// Connected components of the true cells (4- or 8-connected), numbered in the order their
/// first cell comes in the raster (row by row); other cells get [`NONE`].
///
/// ```
/// use spacewise_segment::grid::{components, Raster, NONE};
/// let r = Raster::new([0.0, 0.0], [3.0, 2.0], 1.0);
/// let m = [true, false, true, false, true, false];
/// let (c, n) = components(&r, &m, false);
/// assert_eq!(n, 3);
/// assert_eq!(c, vec![0, NONE, 1, NONE, 2, NONE]);
/// assert_eq!(components(&r, &m, true).1, 1);
/// ```
pub fn components(r: &Raster, mask: &[bool], eight: bool) -> (Vec<u32>, usize) {
    let mut label = vec![NONE; mask.len()];
    let mut n = 0u32;
    let mut stack = Vec::new();
    for start in 0..mask.len() {
        if !mask[start] || label[start] != NONE {
            continue;
        }
        label[start] = n;
        stack.push(start);
        while let Some(k) = stack.pop() {
            let mut visit = |m: usize| {
                if mask[m] && label[m] == NONE {
                    label[m] = n;
                    stack.push(m);
                }
            };
            if eight {
                r.neighbours8(k).for_each(&mut visit);
            } else {
                r.neighbours4(k).for_each(&mut visit);
            }
        }
        n += 1;
    }
    (label, n as usize)
}

/// Grows labels breadth first (4-connected) into unlabelled cells where `passable` holds, at
/// most `max_steps` cells far; a cell goes to the label that reaches it first, ties to the
/// label whose front came from the lower-numbered cell. Returns each cell's step count (0 for
/// the seeds, `u32::MAX` where nothing came).
pub fn grow(r: &Raster, label: &mut [u32], passable: &[bool], max_steps: u32) -> Vec<u32> {
    let mut steps = vec![u32::MAX; label.len()];
    let mut front: Vec<usize> = (0..label.len()).filter(|&k| label[k] != NONE).collect();
    for &k in &front {
        steps[k] = 0;
    }
    let mut s = 0;
    while !front.is_empty() && s < max_steps {
        s += 1;
        let mut next = Vec::new();
        for &k in &front {
            for m in r.neighbours4(k) {
                if label[m] == NONE && passable[m] {
                    label[m] = label[k];
                    steps[m] = s;
                    next.push(m);
                }
            }
        }
        front = next;
    }
    steps
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distance_transform_is_exact() {
        let r = Raster::new([0.0, 0.0], [7.0, 5.0], 1.0);
        let mut m = vec![false; r.len()];
        m[2 * 7 + 3] = true;
        m[0] = true;
        let d = distance2(&r, &m);
        for (k, v) in d.iter().enumerate() {
            let (i, j) = ((k % 7) as f64, (k / 7) as f64);
            let want = ((i - 3.0).powi(2) + (j - 2.0).powi(2)).min(i * i + j * j);
            assert_eq!(*v, want, "cell {k}");
        }
        assert!(distance2(&r, &vec![false; r.len()])
            .iter()
            .all(|v| v.is_infinite()));
    }

    #[test]
    fn closing_keeps_the_raster_border() {
        let r = Raster::new([0.0, 0.0], [6.0, 6.0], 1.0);
        let all = vec![true; r.len()];
        assert_eq!(close(&r, &all, 2.0), all);
        let mut m = all.clone();
        m[0] = false;
        assert!(
            close(&r, &m, 1.0)[0],
            "a one-cell hole at the border closes"
        );
    }

    #[test]
    fn growth_stops_at_walls_and_steps() {
        let r = Raster::new([0.0, 0.0], [6.0, 1.0], 1.0);
        let mut l = vec![0, NONE, NONE, NONE, NONE, 1];
        let pass = [true, true, false, true, true, true];
        let s = grow(&r, &mut l, &pass, 1);
        assert_eq!(l, vec![0, 0, NONE, NONE, 1, 1]);
        assert_eq!(s[1], 1);
        assert_eq!(s[3], u32::MAX);
    }
}
