//! Stage "elevation": each room's floor and ceiling heights.
//!
//! The median z of the floor (ceiling) points inside the room's polygon; without such points,
//! the 1 % (99 %) quantile of the wall points around the room; without those, the storey's
//! median floor and a 2.7 m ceiling, with a warning.

use super::params::Elevation;
use crate::geometry::{quantile, LinePoly, Rect};
use crate::scene::ClassPoints;

fn inside_z(pts: &ClassPoints, poly: &[[f64; 2]], r: &Rect) -> Vec<f64> {
    let mut z = Vec::new();
    pts.grid.for_each_in(r, |i| {
        let p = pts.xy[i];
        if r.contains(p) && spacewise_model::geom::contains(poly, p) {
            z.push(pts.z[i]);
        }
    });
    z
}

/// Elevations of every room; `warn` receives what had to be assumed.
pub fn elevations(
    polys: &[LinePoly],
    floor: &ClassPoints,
    ceiling: &ClassPoints,
    walls: &ClassPoints,
    mut warn: impl FnMut(usize, String),
) -> Vec<Elevation> {
    let mut all_floor = floor.z.clone();
    let storey_floor = quantile(&mut all_floor, 0.5);
    polys
        .iter()
        .enumerate()
        .map(|(k, poly)| {
            let v = poly.vertices();
            let b = poly.bbox();
            let grown = Rect { x0: b.x0 - 0.3, y0: b.y0 - 0.3, x1: b.x1 + 0.3, y1: b.y1 + 0.3 };
            let mut wz = Vec::new();
            walls.grid.for_each_in(&grown, |i| {
                if grown.contains(walls.xy[i]) {
                    wz.push(walls.z[i]);
                }
            });
            let f = quantile(&mut inside_z(floor, &v, &b), 0.5)
                .or_else(|| quantile(&mut wz, 0.01))
                .or(storey_floor)
                .unwrap_or(0.0);
            let c = match quantile(&mut inside_z(ceiling, &v, &b), 0.5) {
                Some(c) => c,
                None => match quantile(&mut wz, 0.99) {
                    Some(c) if c > f + 1.0 => c,
                    _ => {
                        warn(k, "no ceiling or wall points above the room; assuming a 2.7 m ceiling".into());
                        f + 2.7
                    }
                },
            };
            Elevation { floor: f, ceiling: c }
        })
        .collect()
}
