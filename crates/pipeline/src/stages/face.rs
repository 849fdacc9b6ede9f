//! Finding the inner face of the wall behind a room edge, from the room's labelled points and
//! the wall points. Shared by boundary adjustment and refinement.
//!
//! # Algorithm
//! In a band along the edge (its ends trimmed, so the perpendicular walls stay out), the room's
//! own labelled points give the floor's (or ceiling's) edge: the 99.5 % quantile of their
//! outward distance. The wall points within `window` of that edge are histogrammed at 5 mm; the
//! peak, refined by the mean of the points within 15 mm of it, is the face. Without enough wall
//! points the floor's edge is taken.

use crate::geometry::{quantile, Edge, Grid, Rect};
use crate::scene::ClassPoints;

/// Points of one room with an index.
#[derive(Debug, Clone)]
pub struct RoomPoints {
    pub pts: Vec<[f64; 2]>,
    pub grid: Grid,
}

impl RoomPoints {
    pub fn new(pts: Vec<[f64; 2]>) -> Self {
        let grid = Grid::new(&pts, 0.5);
        RoomPoints { pts, grid }
    }
}

/// A measured face.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Face {
    /// The face's coordinate (y for horizontal edges).
    pub coord: f64,
    /// Wall points that defined it (0 when the floor's edge was used).
    pub points: usize,
    /// Standard deviation of those points about the face.
    pub residual: f64,
}

fn band(e: &Edge, a0: f64, a1: f64, s0: f64, s1: f64) -> Rect {
    let (c0, c1) = (e.c + e.outward * s0, e.c + e.outward * s1);
    let (lo, hi) = (c0.min(c1), c0.max(c1));
    if e.horizontal {
        Rect { x0: a0, x1: a1, y0: lo, y1: hi }
    } else {
        Rect { x0: lo, x1: hi, y0: a0, y1: a1 }
    }
}

fn along_and_across(e: &Edge, p: [f64; 2]) -> (f64, f64) {
    if e.horizontal {
        (p[0], (p[1] - e.c) * e.outward)
    } else {
        (p[1], (p[0] - e.c) * e.outward)
    }
}

/// The face behind edge `e` within `range` of it, or `None` when the room has no points there.
pub fn find_face(e: &Edge, room: &RoomPoints, walls: &ClassPoints, range: f64, window: f64) -> Option<Face> {
    let len = e.a1 - e.a0;
    let m = 0.3f64.min(0.25 * len);
    let (a0, a1) = (e.a0 + m, e.a1 - m);
    if a1 - a0 < 0.05 {
        return None;
    }
    let b = band(e, a0, a1, -range, range);
    let mut s = Vec::new();
    room.grid.for_each_in(&b, |i| {
        let p = room.pts[i];
        if b.contains(p) {
            s.push(along_and_across(e, p).1);
        }
    });
    if s.len() < 10 {
        return None;
    }
    let edge = quantile(&mut s, 0.995)?;
    let (lo, hi) = (edge - window, edge + window);
    let wb = band(e, a0, a1, lo, hi);
    let mut ws = Vec::new();
    walls.grid.for_each_in(&wb, |i| {
        let p = walls.xy[i];
        if wb.contains(p) {
            ws.push(along_and_across(e, p).1);
        }
    });
    let face = if ws.len() >= 15 {
        let bin = 0.005;
        let n = ((hi - lo) / bin).ceil() as usize + 1;
        let mut h = vec![0.0f64; n];
        for v in &ws {
            h[(((v - lo) / bin) as usize).min(n - 1)] += 1.0;
        }
        let smooth: Vec<f64> = (0..n)
            .map(|k| h[k] * 2.0 + if k > 0 { h[k - 1] } else { 0.0 } + if k + 1 < n { h[k + 1] } else { 0.0 })
            .collect();
        let peak = (0..n).max_by(|&a, &b| smooth[a].total_cmp(&smooth[b]).then(b.cmp(&a))).unwrap();
        let centre = lo + (peak as f64 + 0.5) * bin;
        let near: Vec<f64> = ws.iter().copied().filter(|v| (v - centre).abs() <= 0.015).collect();
        let mean = near.iter().sum::<f64>() / near.len().max(1) as f64;
        let var = near.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / near.len().max(1) as f64;
        Face { coord: e.c + e.outward * mean, points: near.len(), residual: var.sqrt() }
    } else {
        Face { coord: e.c + e.outward * edge, points: 0, residual: 0.0 }
    };
    Some(face)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Rect, RectPoly};

    #[test]
    fn snaps_an_edge_to_the_wall_face() {
        // Floor points of a 4 x 3 m room up to x = 4.0; a wall face at x = 4.0 with points
        // spread 3 mm; the far face of a 0.1 m wall at 4.1.
        let mut floor = Vec::new();
        for i in 0..400 {
            for j in 0..300 {
                floor.push([i as f64 * 0.01 + 0.005, j as f64 * 0.01 + 0.005]);
            }
        }
        let mut wxy = Vec::new();
        for j in 0..300 {
            let d = ((j % 7) as f64 - 3.0) * 0.001;
            wxy.push([4.0 + d, j as f64 * 0.01]);
            wxy.push([4.1 + d, j as f64 * 0.01]);
        }
        let n = wxy.len();
        let walls = ClassPoints { grid: Grid::new(&wxy, 0.5), xy: wxy, z: vec![0.0; n] };
        let room = RoomPoints::new(floor);
        let poly = RectPoly::from_rect(&Rect { x0: 0.0, y0: 0.0, x1: 3.8, y1: 3.0 });
        let f = find_face(&poly.edge(1), &room, &walls, 0.35, 0.04).unwrap();
        assert!((f.coord - 4.0).abs() < 0.002, "{f:?}");
        assert!(f.points > 100 && f.residual < 0.003);
    }
}
