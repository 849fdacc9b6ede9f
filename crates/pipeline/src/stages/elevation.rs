//! Stage "elevation": each room's floor and ceiling heights.
//!
//! The median z of the floor (ceiling) points inside the room's polygon; without such points,
//! the 1 % (99 %) quantile of the wall points around the room; without those, the storey's
//! median floor and a 2.7 m ceiling, with a warning.

use super::params::Elevation;
use crate::geometry::{quantile, LinePoly, Rect};
use crate::scene::ClassPoints;
use rayon::prelude::*;

fn inside_z(pts: &ClassPoints, poly: &[[f64; 2]], r: &Rect) -> Vec<f64> {
    let mut z = Vec::new();
    // In the grid's cell order (the same points in the same order as `for_each_in`).
    let packed = pts.packed();
    pts.grid.for_each_slot_in(r, |k| {
        let p = packed.xy[k];
        if r.contains(p) && spacewise_model::geom::contains(poly, p) {
            z.push(packed.z[k]);
        }
    });
    z
}

/// The heights of the wall points in `r`, gathered into `wz` the first time they are asked for.
fn around<'a>(wz: &'a mut Option<Vec<f64>>, walls: &ClassPoints, r: &Rect) -> &'a mut Vec<f64> {
    wz.get_or_insert_with(|| {
        let mut z = Vec::new();
        let packed = walls.packed();
        walls.grid.for_each_slot_in(r, |k| {
            if r.contains(packed.xy[k]) {
                z.push(packed.z[k]);
            }
        });
        z
    })
}

/// Elevations of every room; `warn` receives what had to be assumed.
pub fn elevations(
    polys: &[LinePoly],
    floor: &ClassPoints,
    ceiling: &ClassPoints,
    walls: &ClassPoints,
    mut warn: impl FnMut(usize, String),
) -> Vec<Elevation> {
    // The storey's median floor, only when a room has neither floor nor wall points.
    let storey_floor = std::sync::OnceLock::new();
    let rows: Vec<(Elevation, Option<String>)> = polys
        .par_iter()
        .map(|poly| {
            let v = poly.vertices();
            let b = poly.bbox();
            let grown = Rect { x0: b.x0 - 0.3, y0: b.y0 - 0.3, x1: b.x1 + 0.3, y1: b.y1 + 0.3 };
            // The wall points' heights around the room, gathered only where a room has no
            // floor or no ceiling points (a quantile does not depend on their order).
            let mut wz: Option<Vec<f64>> = None;
            let f = quantile(&mut inside_z(floor, &v, &b), 0.5)
                .or_else(|| quantile(around(&mut wz, walls, &grown), 0.01))
                .or_else(|| *storey_floor.get_or_init(|| quantile(&mut floor.z.clone(), 0.5)))
                .unwrap_or(0.0);
            let mut warning = None;
            let c = match quantile(&mut inside_z(ceiling, &v, &b), 0.5) {
                Some(c) => c,
                None => match quantile(around(&mut wz, walls, &grown), 0.99) {
                    Some(c) if c > f + 1.0 => c,
                    _ => {
                        warning = Some("no ceiling or wall points above the room; assuming a 2.7 m ceiling".into());
                        f + 2.7
                    }
                },
            };
            (Elevation { floor: f, ceiling: c }, warning)
        })
        .collect();
    rows.into_iter()
        .enumerate()
        .map(|(k, (e, w))| {
            if let Some(w) = w {
                warn(k, w);
            }
            e
        })
        .collect()
}
