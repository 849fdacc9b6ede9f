//! Stage "refine" (thesis 3.3.2): rooms that are not rectangles.
//!
//! # Algorithm
//! A room's box is divided into `round(width / cell)` × `round(length / cell)` equal cells. A
//! cell holding fewer points than `min_share` of the room's reference cell (the 75 % quantile
//! of the cell counts) is empty; empty cells connected to the outline are cut away (an empty
//! cell in the middle is furniture's shadow, not a notch). The room becomes the outline of the
//! remaining cells, a rectilinear polygon; its new edges are then snapped to their wall faces
//! like every other edge (default mode).

use crate::geometry::{quantile, Rect, RectPoly};
use std::collections::{BTreeMap, VecDeque};

/// The refined outline of a room whose box is `r`, or `None` when the box stays.
pub fn refine(r: &Rect, pts: &[[f64; 2]], cell: f64, min_share: f64) -> Option<RectPoly> {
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
    let mut c: Vec<f64> = count.iter().map(|&v| v as f64).collect();
    let reference = quantile(&mut c, 0.75)?;
    let empty: Vec<bool> = count.iter().map(|&v| (v as f64) < min_share * reference).collect();
    // Cut empty cells reachable from the outline.
    let mut cut = vec![false; nx * ny];
    let mut q = VecDeque::new();
    for j in 0..ny {
        for i in 0..nx {
            if (i == 0 || j == 0 || i == nx - 1 || j == ny - 1) && empty[j * nx + i] {
                cut[j * nx + i] = true;
                q.push_back((i, j));
            }
        }
    }
    while let Some((i, j)) = q.pop_front() {
        let mut visit = |a: usize, b: usize| {
            let k = b * nx + a;
            if empty[k] && !cut[k] {
                cut[k] = true;
                q.push_back((a, b));
            }
        };
        if i > 0 {
            visit(i - 1, j);
        }
        if j > 0 {
            visit(i, j - 1);
        }
        if i + 1 < nx {
            visit(i + 1, j);
        }
        if j + 1 < ny {
            visit(i, j + 1);
        }
    }
    if !cut.iter().any(|&v| v) {
        return None;
    }
    let keep: Vec<bool> = cut.iter().map(|&v| !v).collect();
    let keep = largest_component(&keep, nx, ny)?;
    let xs: Vec<f64> = (0..=nx).map(|i| if i == nx { r.x1 } else { r.x0 + i as f64 * cw }).collect();
    let ys: Vec<f64> = (0..=ny).map(|j| if j == ny { r.y1 } else { r.y0 + j as f64 * ch }).collect();
    outline(&keep, nx, ny, &xs, &ys)
}

fn largest_component(keep: &[bool], nx: usize, ny: usize) -> Option<Vec<bool>> {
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
            let (i, j) = (k % nx, k / nx);
            let mut nb = Vec::with_capacity(4);
            if i > 0 {
                nb.push(k - 1);
            }
            if i + 1 < nx {
                nb.push(k + 1);
            }
            if j > 0 {
                nb.push(k - nx);
            }
            if j + 1 < ny {
                nb.push(k + nx);
            }
            for m in nb {
                if keep[m] && label[m] == usize::MAX {
                    label[m] = id;
                    q.push_back(m);
                }
            }
        }
        sizes.push(n);
        if best.map_or(true, |b| n > b.1) {
            best = Some((id, n));
        }
    }
    let (id, _) = best?;
    Some(label.iter().map(|&l| l == id).collect())
}

/// Traces the counter-clockwise outline of a 4-connected set of cells.
fn outline(keep: &[bool], nx: usize, ny: usize, xs: &[f64], ys: &[f64]) -> Option<RectPoly> {
    let at = |i: isize, j: isize| -> bool {
        i >= 0 && j >= 0 && (i as usize) < nx && (j as usize) < ny && keep[j as usize * nx + i as usize]
    };
    // Directed boundary edges between grid vertices, interior on the left.
    let mut out: BTreeMap<(usize, usize), Vec<(usize, usize)>> = BTreeMap::new();
    for j in 0..ny as isize {
        for i in 0..nx as isize {
            if !at(i, j) {
                continue;
            }
            let (u, v) = (i as usize, j as usize);
            if !at(i, j - 1) {
                out.entry((u, v)).or_default().push((u + 1, v));
            }
            if !at(i + 1, j) {
                out.entry((u + 1, v)).or_default().push((u + 1, v + 1));
            }
            if !at(i, j + 1) {
                out.entry((u + 1, v + 1)).or_default().push((u, v + 1));
            }
            if !at(i - 1, j) {
                out.entry((u, v + 1)).or_default().push((u, v));
            }
        }
    }
    let start = *out.keys().min_by_key(|k| (k.1, k.0))?;
    let mut path = vec![start];
    let mut cur = start;
    loop {
        let next = {
            let list = out.get_mut(&cur)?;
            if list.is_empty() {
                return None;
            }
            list.remove(0)
        };
        if next == start {
            break;
        }
        path.push(next);
        cur = next;
        if path.len() > 4 * (nx + 1) * (ny + 1) {
            return None;
        }
    }
    // Compress straight runs into alternating horizontal / vertical edges.
    let n = path.len();
    let mut c = Vec::new();
    for k in 0..n {
        let (a, b) = (path[k], path[(k + 1) % n]);
        let horizontal = a.1 == b.1;
        let coord = if horizontal { ys[a.1] } else { xs[a.0] };
        if c.is_empty() || horizontal != (c.len() % 2 == 1) {
            c.push(coord);
        }
    }
    if c.len() % 2 == 1 {
        return None;
    }
    Some(RectPoly { first_horizontal: true, c })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_l_shaped_room_loses_its_empty_corner() {
        let r = Rect { x0: 0.0, y0: 0.0, x1: 8.0, y1: 6.0 };
        let mut pts = Vec::new();
        for i in 0..160 {
            for j in 0..120 {
                let p = [i as f64 * 0.05 + 0.025, j as f64 * 0.05 + 0.025];
                if !(p[0] > 4.0 && p[1] > 4.0) {
                    pts.push(p);
                }
            }
        }
        let poly = refine(&r, &pts, 2.0, 0.1).unwrap();
        assert_eq!(poly.c.len(), 6);
        assert!((poly.area() - 40.0).abs() < 1e-9, "{}", poly.area());
        assert!(poly.area() > 0.0, "counter-clockwise");
        // A full room stays a box.
        let full: Vec<[f64; 2]> = (0..1000).map(|k| [(k % 40) as f64 * 0.2, (k / 40) as f64 * 0.24]).collect();
        assert!(refine(&r, &full, 2.0, 0.1).is_none());
    }
}
