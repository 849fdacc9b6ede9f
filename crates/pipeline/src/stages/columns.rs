//! Stage "columns": columns and pilasters, standing free in a room or out of its walls.
//!
//! # Algorithm
//! A column is what stands from a room's floor to its ceiling inside the room's outline. The
//! room's wall and clutter points (annotators class columns as either) inside its outline, more
//! than `edge_margin` from every edge (the walls' own faces and their scatter), fall into plan
//! cells of `cell` metres; a cell is *standing* when its points reach within `top` of the
//! ceiling and fill at least `min_fill` of the 0.2 m rows down to `low` above the floor:
//! furniture, however tall, stops short of the ceiling (the premise of `adjust.top_band`).
//! Standing cells group 8-connected, and a group's points together must reach below `low`
//! (what hangs from the ceiling does not come down; desks in front of a real column hide
//! most of its foot, so no single cell need show it); a group's box in the room's frame of its outline's first
//! edge is a column when neither side exceeds `max_size` (a longer run is a wall the outline
//! missed, or shelving) and it holds `min_cells`. A box within `edge_margin` plus a cell of an
//! edge stands against that wall (a pilaster): it is extended to the edge, and named with it.

use super::params::{Elevation, FrameWall};
use crate::config::Columns as Params;
use crate::geometry::LinePoly;
use crate::scene::ClassPoints;
use rayon::prelude::*;

/// A column in the building frame.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameColumn {
    /// Its footprint, counter-clockwise.
    pub polygon: Vec<[f64; 2]>,
    pub base: f64,
    pub height: f64,
    /// The room it stands in (index), and the wall it stands against (index into the walls).
    pub room: usize,
    pub wall: Option<usize>,
}

/// Height rows of the fill test (m).
const ROW: f64 = 0.2;

/// The columns of every room.
pub fn find_columns(
    outlines: &[LinePoly],
    elev: &[Elevation],
    walls: &[FrameWall],
    clouds: [&ClassPoints; 2],
    p: &Params,
) -> Vec<FrameColumn> {
    if !p.enabled {
        return Vec::new();
    }
    // The rooms in parallel, their columns in the rooms' order.
    let per_room: Vec<Vec<FrameColumn>> = outlines
        .par_iter()
        .enumerate()
        .map(|(r, poly)| match elev.get(r) {
            Some(e) => room_columns(r, poly, e, walls, clouds, p),
            None => Vec::new(),
        })
        .collect();
    per_room.into_iter().flatten().collect()
}

/// The columns standing in room `r`.
fn room_columns(
    r: usize,
    poly: &LinePoly,
    e: &Elevation,
    walls: &[FrameWall],
    clouds: [&ClassPoints; 2],
    p: &Params,
) -> Vec<FrameColumn> {
    let height = e.ceiling - e.floor;
    if height <= p.low + p.top || poly.lines.len() < 3 {
        return Vec::new();
    }
    let edges = poly.edges();
    // The room's frame: its first edge's direction.
    let dir = edges[0].dir;
    let verts = poly.vertices();
    let (mut a0, mut a1, mut c0, mut c1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &v in &verts {
        let (a, c) = (dir.along(v), dir.across(v));
        a0 = a0.min(a);
        a1 = a1.max(a);
        c0 = c0.min(c);
        c1 = c1.max(c);
    }
    let nx = (((a1 - a0) / p.cell).ceil() as usize).max(1);
    let ny = (((c1 - c0) / p.cell).ceil() as usize).max(1);
    if nx * ny > 4_000_000 {
        return Vec::new();
    }
    let rows = ((height / ROW).ceil() as usize).clamp(1, 64);
    let mut mask = vec![0u64; nx * ny];
    let bbox = poly.bbox();
    let near_edge = |q: [f64; 2]| {
        edges.iter().any(|ed| {
            let (a, s) = (ed.dir.along(q), (ed.dir.across(q) - ed.c) * ed.outward);
            a >= ed.a0 - p.edge_margin && a <= ed.a1 + p.edge_margin && s > -p.edge_margin
        })
    };
    for pts in clouds {
        pts.grid.for_each_in(&bbox, |i| {
            let q = pts.xy[i];
            let z = pts.z[i] - e.floor;
            if z < 0.0 || z > height || !bbox.contains(q) || !poly.contains(q) || near_edge(q) {
                return;
            }
            let (a, c) = (dir.along(q), dir.across(q));
            let (ix, iy) = (
                (((a - a0) / p.cell) as usize).min(nx - 1),
                (((c - c0) / p.cell) as usize).min(ny - 1),
            );
            let row = ((z / ROW) as usize).min(rows - 1);
            mask[iy * nx + ix] |= 1 << row;
        });
    }
    let low_rows = ((p.low / ROW).ceil() as usize).clamp(1, rows);
    let top_from = ((height - p.top) / ROW).floor().max(0.0) as usize;
    let standing: Vec<bool> = mask
        .iter()
        .map(|&m| {
            let top = (top_from..rows).any(|j| m >> j & 1 == 1);
            let fill = (low_rows..rows).filter(|&j| m >> j & 1 == 1).count();
            top && fill as f64 >= p.min_fill * (rows - low_rows).max(1) as f64
        })
        .collect();
    // A group's cells together reach below `low` (each cell's foot is seen too thinly).
    let reaches_low = |group: &[usize]| {
        group
            .iter()
            .any(|&k| (0..low_rows).any(|j| mask[k] >> j & 1 == 1))
    };
    if tracing::enabled!(tracing::Level::TRACE) {
        let (mut lo, mut tp, mut both) = (0, 0, 0);
        for &m in &mask {
            let l = (0..low_rows).any(|j| m >> j & 1 == 1);
            let t = (top_from..rows).any(|j| m >> j & 1 == 1);
            lo += l as usize;
            tp += t as usize;
            both += (l && t) as usize;
        }
        tracing::trace!(
            "room {r}: cells low {lo}, top {tp}, both {both}; rows {rows}, low rows \
             {low_rows}, top from {top_from}"
        );
    }
    tracing::debug!(
        "room {r}: {} standing cells of {} with points",
        standing.iter().filter(|&&s| s).count(),
        mask.iter().filter(|&&m| m != 0).count()
    );
    let mut seen = vec![false; nx * ny];
    let mut out = Vec::new();
    let mut boxes: Vec<[f64; 4]> = Vec::new();
    for s in 0..nx * ny {
        if !standing[s] || seen[s] {
            continue;
        }
        seen[s] = true;
        let mut group = vec![s];
        let mut g = 0;
        while g < group.len() {
            let (x, y) = (group[g] % nx, group[g] / nx);
            for dy in -1i64..=1 {
                for dx in -1i64..=1 {
                    let (xx, yy) = (x as i64 + dx, y as i64 + dy);
                    if xx < 0 || yy < 0 || xx >= nx as i64 || yy >= ny as i64 {
                        continue;
                    }
                    let k = yy as usize * nx + xx as usize;
                    if standing[k] && !seen[k] {
                        seen[k] = true;
                        group.push(k);
                    }
                }
            }
            g += 1;
        }
        if group.len() < p.min_cells || !reaches_low(&group) {
            continue;
        }
        let (mut x0, mut x1, mut y0, mut y1) = (usize::MAX, 0, usize::MAX, 0);
        for &k in &group {
            x0 = x0.min(k % nx);
            x1 = x1.max(k % nx);
            y0 = y0.min(k / nx);
            y1 = y1.max(k / nx);
        }
        boxes.push([
            a0 + x0 as f64 * p.cell,
            a0 + (x1 + 1) as f64 * p.cell,
            c0 + y0 as f64 * p.cell,
            c0 + (y1 + 1) as f64 * p.cell,
        ]);
    }
    // One column's faces seen in pieces (a cell between them too thinly): boxes within two
    // cells of each other are one, while it stays within `max_size`.
    let near = |a: &[f64; 4], b: &[f64; 4]| {
        let gap = 2.0 * p.cell + 1e-9;
        a[0] <= b[1] + gap && b[0] <= a[1] + gap && a[2] <= b[3] + gap && b[2] <= a[3] + gap
    };
    let mut merged = true;
    while merged {
        merged = false;
        'pairs: for i in 0..boxes.len() {
            for j in i + 1..boxes.len() {
                let (a, b) = (boxes[i], boxes[j]);
                let u = [
                    a[0].min(b[0]),
                    a[1].max(b[1]),
                    a[2].min(b[2]),
                    a[3].max(b[3]),
                ];
                if near(&a, &b) && u[1] - u[0] <= p.max_size && u[3] - u[2] <= p.max_size {
                    boxes[i] = u;
                    boxes.swap_remove(j);
                    merged = true;
                    break 'pairs;
                }
            }
        }
    }
    for mut bx in boxes {
        if bx[1] - bx[0] > p.max_size || bx[3] - bx[2] > p.max_size {
            tracing::debug!(
                "room {r}: a standing run of {:.2} x {:.2} m is no column",
                bx[1] - bx[0],
                bx[3] - bx[2]
            );
            continue;
        }
        // Against a wall: a side of the box within reach of an edge along it is moved onto
        // the edge (an edge's ends in the room frame: along-axis when its across is constant).
        let reach = p.edge_margin + 2.0 * p.cell;
        let mut against = None;
        for (k, ed) in edges.iter().enumerate() {
            let (u, v) = (verts[k], verts[(k + 1) % verts.len()]);
            let (ua, uc, va, vc) = (dir.along(u), dir.across(u), dir.along(v), dir.across(v));
            // (index of the box's coordinate across the edge, the edge's line, its extent)
            let (lo_i, line, e0, e1, s0, s1) = if (uc - vc).abs() < 1e-6 {
                (2, uc, ua.min(va), ua.max(va), bx[0], bx[1])
            } else if (ua - va).abs() < 1e-6 {
                (0, ua, uc.min(vc), uc.max(vc), bx[2], bx[3])
            } else {
                continue;
            };
            if s1 < e0 || s0 > e1 {
                continue;
            }
            if line >= bx[lo_i + 1] && line - bx[lo_i + 1] <= reach {
                bx[lo_i + 1] = line;
            } else if line <= bx[lo_i] && bx[lo_i] - line <= reach {
                bx[lo_i] = line;
            } else {
                continue;
            }
            against = against.or(Some(*ed));
        }
        let wall = against.and_then(|ed| {
            let mid = ed.dir.point((ed.a0 + ed.a1) / 2.0, ed.c);
            walls
                .iter()
                .enumerate()
                .filter(|(_, w)| (w.dir.theta - ed.dir.theta).abs() < 1e-6)
                .map(|(k, w)| (k, (w.dir.across(mid) - w.c).abs() - w.thickness / 2.0))
                .filter(|(_, d)| d.abs() < 0.1)
                .min_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
                .map(|(k, _)| k)
        });
        let polygon = vec![
            dir.point(bx[0], bx[2]),
            dir.point(bx[1], bx[2]),
            dir.point(bx[1], bx[3]),
            dir.point(bx[0], bx[3]),
        ];
        tracing::debug!(
            "room {r}: a column of {:.2} x {:.2} m{}",
            bx[1] - bx[0],
            bx[3] - bx[2],
            if wall.is_some() {
                " against a wall"
            } else {
                ""
            }
        );
        out.push(FrameColumn {
            polygon,
            base: e.floor,
            height,
            room: r,
            wall,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Rect, RectPoly};

    /// Points on the faces of the box `x0..x1` x `y0..y1`, every 2 cm, from `z0` to `z1`.
    fn box_faces(b: [f64; 4], z0: f64, z1: f64, xy: &mut Vec<[f64; 2]>, z: &mut Vec<f64>) {
        let [x0, x1, y0, y1] = b;
        let mut h = z0;
        while h <= z1 {
            let mut t = 0.0;
            while t <= 1.0 {
                for p in [
                    [x0 + t * (x1 - x0), y0],
                    [x0 + t * (x1 - x0), y1],
                    [x0, y0 + t * (y1 - y0)],
                    [x1, y0 + t * (y1 - y0)],
                ] {
                    xy.push(p);
                    z.push(h);
                }
                t += 0.02 / (x1 - x0).max(y1 - y0);
            }
            h += 0.05;
        }
    }

    #[test]
    fn a_column_and_a_pilaster_but_no_cupboard() {
        // A 4 x 3 m room, its ceiling at 2.35 m: a column free in it (1.0..1.4 x 1.0..1.3), a
        // pilaster against its right wall (3.8..4.0 x 2.0..2.5) whose foot a desk hides below
        // 0.8 m, and a 2.1 m cupboard (0.5..1.5 x 2.4..3.0), which is no column.
        let (mut xy, mut z) = (Vec::new(), Vec::new());
        box_faces([1.0, 1.4, 1.0, 1.3], 0.0, 2.35, &mut xy, &mut z);
        box_faces([3.8, 4.0, 2.0, 2.5], 0.8, 2.35, &mut xy, &mut z);
        box_faces([0.5, 1.5, 2.4, 3.0], 0.0, 2.1, &mut xy, &mut z);
        let clutter = ClassPoints::new(xy, z);
        let walls = ClassPoints::new(vec![[10.0, 10.0]], vec![0.0]);
        let room = RectPoly::from_rect(&Rect {
            x0: 0.0,
            y0: 0.0,
            x1: 4.0,
            y1: 3.0,
        });
        let outline = LinePoly::from_rectpoly(&room, 0.0);
        let elev = [Elevation {
            floor: 0.0,
            ceiling: 2.35,
        }];
        let found = find_columns(
            &[outline],
            &elev,
            &[],
            [&walls, &clutter],
            &Params::default(),
        );
        assert_eq!(found.len(), 2, "{found:?}");
        let bounds = |c: &FrameColumn| {
            let xs = c.polygon.iter().map(|p| p[0]);
            let ys = c.polygon.iter().map(|p| p[1]);
            [
                xs.clone().fold(f64::INFINITY, f64::min),
                xs.fold(f64::NEG_INFINITY, f64::max),
                ys.clone().fold(f64::INFINITY, f64::min),
                ys.fold(f64::NEG_INFINITY, f64::max),
            ]
        };
        let free = found.iter().find(|c| bounds(c)[0] < 2.0).unwrap();
        let b = bounds(free);
        assert!(
            (b[0] - 1.0).abs() < 0.06 && (b[1] - 1.4).abs() < 0.06,
            "{b:?}"
        );
        assert!(
            (b[2] - 1.0).abs() < 0.06 && (b[3] - 1.3).abs() < 0.06,
            "{b:?}"
        );
        assert!((free.height - 2.35).abs() < 1e-9);
        // The pilaster reaches the wall's face.
        let pilaster = found.iter().find(|c| bounds(c)[0] > 2.0).unwrap();
        let b = bounds(pilaster);
        assert!(
            (b[1] - 4.0).abs() < 1e-9 && (b[0] - 3.8).abs() < 0.06,
            "{b:?}"
        );
        // Turned off, nothing.
        let off = Params {
            enabled: false,
            ..Params::default()
        };
        let elev = [elev[0]];
        let outline = LinePoly::from_rectpoly(&room, 0.0);
        assert!(find_columns(&[outline], &elev, &[], [&walls, &clutter], &off).is_empty());
    }
}
