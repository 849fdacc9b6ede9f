//! Stage "refine" (thesis 3.3.2): rooms that are not rectangles.
//!
//! # Algorithm
//! A room's box is divided into `round(width / cell)` × `round(length / cell)` equal cells. A
//! cell is empty when it holds fewer points than `min_share` of the room's reference cell (the
//! 75 % quantile of the cell counts; the thesis's test), or, with the `coverage` test, when less
//! than `min_coverage` of its 0.2 m sub-cells hold any point (laser scans are dense near the
//! scanner and sparse far away, so counts mislead). Empty cells connected to the outline are cut
//! away (an empty cell in the middle is furniture's shadow, not a notch), unless the empty region
//! is narrower than `min_notch` (a cabinet's shadow along a wall) or ragged (it fills less than
//! three quarters of its bounding box: sparse scanning, not a room's notch). A ragged region
//! whose largest rectangle holds three quarters of it is that rectangle: a notch beside a cell
//! of the room in a cupboard's shadow (which at a lower density falls below the coverage test)
//! keeps its notch. The room becomes the outline of the remaining cells, a rectilinear polygon;
//! its new edges are then snapped to their wall faces like every other edge (default mode).

use crate::config::{CellTest, Refine as Params};
use crate::geometry::{largest_component, neighbours4, outline_cells, quantile, Rect, RectPoly};
use std::collections::VecDeque;

/// The refined outline of a room whose box is `r`, or `None` when the box stays.
pub fn refine(r: &Rect, pts: &[[f64; 2]], p: &Params) -> Option<RectPoly> {
    let cell = p.cell;
    if cell <= 0.0 {
        return None;
    }
    let nx = ((r.w() / cell).round() as usize).max(1);
    let ny = ((r.h() / cell).round() as usize).max(1);
    if nx * ny < 2 || nx > 400 || ny > 400 {
        return None;
    }
    let (cw, ch) = (r.w() / nx as f64, r.h() / ny as f64);
    let mut count = vec![0u32; nx * ny];
    for p in pts {
        if !r.contains(*p) {
            continue;
        }
        let i = (((p[0] - r.x0) / cw) as usize).min(nx - 1);
        let j = (((p[1] - r.y0) / ch) as usize).min(ny - 1);
        count[j * nx + i] += 1;
    }
    // Each cell's fill, as a multiple of the emptiness threshold.
    let level: Vec<f64> = match p.test {
        CellTest::Count => {
            let mut c: Vec<f64> = count.iter().map(|&v| v as f64).collect();
            let reference = quantile(&mut c, 0.75)?;
            count
                .iter()
                .map(|&v| v as f64 / (p.min_share * reference).max(1e-12))
                .collect()
        }
        CellTest::Coverage => {
            let sub = 0.2;
            let (sx, sy) = (
                (cw / sub).round().max(1.0) as usize,
                (ch / sub).round().max(1.0) as usize,
            );
            // The sub-cells that hold a point (row-major, `nx * sx` to a row).
            let wide = nx * sx;
            let mut seen = vec![false; wide * ny * sy];
            for q in pts {
                if r.contains(*q) {
                    let i = (((q[0] - r.x0) / (cw / sx as f64)) as usize).min(nx * sx - 1);
                    let j = (((q[1] - r.y0) / (ch / sy as f64)) as usize).min(ny * sy - 1);
                    seen[j * wide + i] = true;
                }
            }
            let mut cov = vec![0usize; nx * ny];
            for (k, _) in seen.iter().enumerate().filter(|(_, &s)| s) {
                let (i, j) = (k % wide, k / wide);
                cov[(j / sy) * nx + i / sx] += 1;
            }
            cov.iter()
                .map(|&c| c as f64 / (p.min_coverage * (sx * sy) as f64).max(1e-12))
                .collect()
        }
    };
    let empty: Vec<bool> = level.iter().map(|&l| l < 1.0).collect();
    // Cut empty cells reachable from the outline.
    let mut cut = vec![false; nx * ny];
    let mut q = VecDeque::new();
    for j in 0..ny {
        for i in 0..nx {
            if (i == 0 || j == 0 || i == nx - 1 || j == ny - 1) && empty[j * nx + i] {
                cut[j * nx + i] = true;
                q.push_back(j * nx + i);
            }
        }
    }
    while let Some(k) = q.pop_front() {
        for m in neighbours4(k, nx, ny) {
            if empty[m] && !cut[m] {
                cut[m] = true;
                q.push_back(m);
            }
        }
    }
    regularise(&mut cut, &level, nx, ny, cw, ch, p.min_notch);
    if !cut.iter().any(|&v| v) {
        return None;
    }
    let keep: Vec<bool> = cut.iter().map(|&v| !v).collect();
    let keep = largest_component(&keep, nx, ny)?;
    let xs: Vec<f64> = (0..=nx)
        .map(|i| if i == nx { r.x1 } else { r.x0 + i as f64 * cw })
        .collect();
    let ys: Vec<f64> = (0..=ny)
        .map(|j| if j == ny { r.y1 } else { r.y0 + j as f64 * ch })
        .collect();
    outline_cells(&keep, nx, ny, &xs, &ys)
}

/// Un-cuts the groups of cut cells whose bounding box is narrower than `min` metres or that fill
/// less than three quarters of their bounding box; a group that stays also takes the weakly
/// filled cells (below three times the threshold) of its bounding box, so that a notch whose
/// edge runs through a row of cells comes out straight. A ragged group whose largest rectangle
/// of cut cells holds three quarters of it is that rectangle (a notch with a shadowed cell of
/// the room beside it: one sparse cell must not cost the notch), the rest un-cut.
fn regularise(cut: &mut [bool], level: &[f64], nx: usize, ny: usize, cw: f64, ch: f64, min: f64) {
    if min <= 0.0 {
        return;
    }
    let mut extra = Vec::new();
    let mut seen = vec![false; nx * ny];
    for s in 0..nx * ny {
        if !cut[s] || seen[s] {
            continue;
        }
        let mut group = vec![s];
        seen[s] = true;
        let mut k = 0;
        while k < group.len() {
            for m in neighbours4(group[k], nx, ny) {
                if cut[m] && !seen[m] {
                    seen[m] = true;
                    group.push(m);
                }
            }
            k += 1;
        }
        let (i0, i1) = (
            group.iter().map(|c| c % nx).min().unwrap(),
            group.iter().map(|c| c % nx).max().unwrap(),
        );
        let (j0, j1) = (
            group.iter().map(|c| c / nx).min().unwrap(),
            group.iter().map(|c| c / nx).max().unwrap(),
        );
        let fill = group.len() as f64 / ((i1 - i0 + 1) * (j1 - j0 + 1)) as f64;
        let (mut i0, mut i1, mut j0, mut j1) = (i0, i1, j0, j1);
        if fill < 0.75 {
            let mut own = vec![false; nx * ny];
            for &c in &group {
                own[c] = true;
            }
            let [a0, a1, b0, b1] = largest_rectangle(&own, nx, [i0, i1, j0, j1]);
            if (((a1 - a0 + 1) * (b1 - b0 + 1)) as f64) >= 0.75 * group.len() as f64 {
                for &c in &group {
                    if !(a0..=a1).contains(&(c % nx)) || !(b0..=b1).contains(&(c / nx)) {
                        cut[c] = false;
                    }
                }
                group.retain(|&c| cut[c]);
                (i0, i1, j0, j1) = (a0, a1, b0, b1);
            }
        }
        let (w, h) = ((i1 - i0 + 1) as f64 * cw, (j1 - j0 + 1) as f64 * ch);
        // A notch is a rectangle of another room; a ragged group is sparse scanning.
        let fill = group.len() as f64 / ((i1 - i0 + 1) * (j1 - j0 + 1)) as f64;
        if w.min(h) < min - 1e-9 || fill < 0.75 {
            for c in group {
                cut[c] = false;
            }
        } else {
            for j in j0..=j1 {
                for i in i0..=i1 {
                    if level[j * nx + i] < 3.0 {
                        extra.push(j * nx + i);
                    }
                }
            }
        }
    }
    for c in extra {
        cut[c] = true;
    }
}

/// The largest rectangle `[i0, i1, j0, j1]` (cells, inclusive) of cells set in `set` within the
/// box `[i0, i1, j0, j1]` of an `nx`-wide grid (the first of the largest, rows from the
/// bottom; the box's own corner cell when none is set).
fn largest_rectangle(set: &[bool], nx: usize, [i0, i1, j0, j1]: [usize; 4]) -> [usize; 4] {
    let w = i1 - i0 + 1;
    let mut height = vec![0usize; w];
    let (mut best, mut area) = ([i0, i0, j0, j0], 0);
    for j in j0..=j1 {
        for (k, h) in height.iter_mut().enumerate() {
            *h = if set[j * nx + i0 + k] { *h + 1 } else { 0 };
        }
        // Each column's bar, as wide as the bars at least as tall on both sides.
        for k in 0..w {
            let hk = height[k];
            if hk == 0 {
                continue;
            }
            let (mut l, mut r) = (k, k);
            while l > 0 && height[l - 1] >= hk {
                l -= 1;
            }
            while r + 1 < w && height[r + 1] >= hk {
                r += 1;
            }
            if (r - l + 1) * hk > area {
                area = (r - l + 1) * hk;
                best = [i0 + l, i0 + r, j + 1 - hk, j];
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_shadowed_cell_beside_a_notch_does_not_cost_the_notch() {
        // A 6 x 8 m box, its corner x < 2, y > 3 another room's (a notch of 2 x 5 cells); the
        // room's cell beside the notch (x 2..3, y 6..7) is in a cupboard's shadow, two points.
        // With it the empty cells' group fills 11 of its box's 15: ragged, but its largest
        // rectangle is the notch.
        let r = Rect {
            x0: 0.0,
            y0: 0.0,
            x1: 6.0,
            y1: 8.0,
        };
        let mut pts = vec![[2.5, 6.5], [2.6, 6.6]];
        for i in 0..120 {
            for j in 0..160 {
                let p = [i as f64 * 0.05 + 0.025, j as f64 * 0.05 + 0.025];
                let notch = p[0] < 2.0 && p[1] > 3.0;
                let shadow = (2.0..3.0).contains(&p[0]) && (6.0..7.0).contains(&p[1]);
                if !notch && !shadow {
                    pts.push(p);
                }
            }
        }
        let poly = refine(&r, &pts, &crate::Config::default().refine).unwrap();
        assert_eq!(poly.c.len(), 6);
        assert!((poly.area() - 38.0).abs() < 1e-9, "{}", poly.area());
    }

    #[test]
    fn an_l_shaped_room_loses_its_empty_corner() {
        let r = Rect {
            x0: 0.0,
            y0: 0.0,
            x1: 8.0,
            y1: 6.0,
        };
        let mut pts = Vec::new();
        for i in 0..160 {
            for j in 0..120 {
                let p = [i as f64 * 0.05 + 0.025, j as f64 * 0.05 + 0.025];
                if !(p[0] > 4.0 && p[1] > 4.0) {
                    pts.push(p);
                }
            }
        }
        let thesis = crate::Config::thesis().refine;
        let poly = refine(&r, &pts, &thesis).unwrap();
        assert_eq!(poly.c.len(), 6);
        assert!((poly.area() - 40.0).abs() < 1e-9, "{}", poly.area());
        assert!(poly.area() > 0.0, "counter-clockwise");
        // A full room stays a box.
        let full: Vec<[f64; 2]> = (0..1000)
            .map(|k| [(k % 40) as f64 * 0.2, (k / 40) as f64 * 0.24])
            .collect();
        assert!(refine(&r, &full, &thesis).is_none());
        // Coverage: a sparse far corner (a scanner's density falls with range) stays; the
        // notch goes; a cabinet's shadow along a wall (0.6 m deep) stays.
        let d = crate::Config::default().refine;
        let mut sparse = Vec::new();
        for i in 0..160 {
            for j in 0..120 {
                let p = [i as f64 * 0.05 + 0.025, j as f64 * 0.05 + 0.025];
                let far = p[0] < 2.0 && p[1] < 2.0;
                let shadow = p[1] > 5.4 && p[0] < 2.0;
                if (p[0] > 4.0 && p[1] > 4.0) || shadow || (far && (i + j) % 9 != 0) {
                    continue;
                }
                sparse.push(p);
            }
        }
        let poly = refine(&r, &sparse, &d).unwrap();
        assert!((poly.area() - 40.0).abs() < 1e-9, "{}", poly.area());
    }
}
