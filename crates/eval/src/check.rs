//! What a model says of itself and its scan without a reference (issue 28): where it is
//! doubtful. A surveyor scanning a real building has no reference model; these are the
//! properties every right model has, measured.
//!
//! - Every stretch of floor the scan saw lies inside a room: the share of floor points (near
//!   a space's floor height) inside no space of their storey.
//! - Rooms do not overlap: each pair of spaces of a storey whose outlines intersect, and by
//!   how much.
//! - No room is a sliver: spaces smaller than `min_area` or narrower than `min_width` (the
//!   least width of the box around them in their own main direction).
//! - Exterior walls are the building's outline: how many, and how many shorter than
//!   `short_wall`.

use geo::{Area, BooleanOps, Contains, Coord, LineString, Polygon};
use serde::Serialize;
use spacewise_model::{Model, WallKind};

/// The thresholds of the checks.
#[derive(Debug, Clone, Copy)]
pub struct Params {
    /// A floor point lies within this height (m) of a space's floor.
    pub floor_band: f64,
    /// Overlaps smaller than this (m²) are rounding, not doubt.
    pub min_overlap: f64,
    /// A space under this area (m²) is a sliver...
    pub min_area: f64,
    /// ... as is one narrower than this (m).
    pub min_width: f64,
    /// An exterior wall shorter than this (m) is a piece.
    pub short_wall: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            floor_band: 0.15,
            min_overlap: 0.05,
            min_area: 2.0,
            min_width: 0.8,
            short_wall: 1.0,
        }
    }
}

/// Two spaces that overlap.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Overlap {
    pub a: String,
    pub b: String,
    /// m².
    pub area: f64,
}

/// A space too small or too narrow to be a room.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sliver {
    pub space: String,
    pub area: f64,
    pub width: f64,
}

/// The doubts found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Doubts {
    /// Floor points looked at (`None` without a cloud), and the share of them inside no space.
    pub floor_points: Option<usize>,
    pub floor_outside: Option<f64>,
    pub overlaps: Vec<Overlap>,
    /// Their sum, and its share of the spaces' total area.
    pub overlap_area: f64,
    pub overlap_share: f64,
    pub slivers: Vec<Sliver>,
    pub exterior_walls: usize,
    pub short_exterior_walls: usize,
    pub walls: usize,
    pub spaces: usize,
}

fn polygon(p: &[[f64; 2]]) -> Polygon<f64> {
    Polygon::new(
        LineString::from(
            p.iter()
                .map(|q| Coord { x: q[0], y: q[1] })
                .collect::<Vec<_>>(),
        ),
        vec![],
    )
}

/// The least width of the box around `p` in the direction of its longest edge.
fn width(p: &[[f64; 2]]) -> f64 {
    let n = p.len();
    let Some(k) = (0..n).max_by(|&i, &j| {
        let l = |i: usize| (p[(i + 1) % n][0] - p[i][0]).hypot(p[(i + 1) % n][1] - p[i][1]);
        l(i).total_cmp(&l(j))
    }) else {
        return 0.0;
    };
    let (dx, dy) = (p[(k + 1) % n][0] - p[k][0], p[(k + 1) % n][1] - p[k][1]);
    let len = dx.hypot(dy).max(1e-12);
    let (ux, uy) = (dx / len, dy / len);
    let span = |f: &dyn Fn(&[f64; 2]) -> f64| {
        let (lo, hi) = p
            .iter()
            .map(f)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        hi - lo
    };
    span(&|q| q[0] * ux + q[1] * uy).min(span(&|q| -q[0] * uy + q[1] * ux))
}

/// The checks of `model`, with the scan's floor points (x, y, z) when given.
pub fn check(model: &Model, floor: Option<&[[f64; 3]]>, p: &Params) -> Doubts {
    let polys: Vec<Polygon<f64>> = model.spaces.iter().map(|s| polygon(&s.polygon)).collect();
    let storey = |k: usize| model.spaces[k].storey.clone();
    let mut overlaps = Vec::new();
    for i in 0..polys.len() {
        for j in i + 1..polys.len() {
            if storey(i) != storey(j) {
                continue;
            }
            let area = polys[i].intersection(&polys[j]).unsigned_area();
            if area >= p.min_overlap {
                overlaps.push(Overlap {
                    a: model.spaces[i].id.clone(),
                    b: model.spaces[j].id.clone(),
                    area,
                });
            }
        }
    }
    let total: f64 = polys.iter().map(|q| q.unsigned_area()).sum();
    // (`+ 0.0`: an empty float sum is -0.0.)
    let overlap_area: f64 = overlaps.iter().map(|o| o.area).sum::<f64>() + 0.0;
    let slivers = model
        .spaces
        .iter()
        .zip(&polys)
        .map(|(s, q)| (s, q.unsigned_area(), width(&s.polygon)))
        .filter(|&(_, a, w)| a < p.min_area || w < p.min_width)
        .map(|(s, area, width)| Sliver {
            space: s.id.clone(),
            area,
            width,
        })
        .collect();
    let (floor_points, floor_outside) = match floor {
        Some(pts) => {
            let mut seen = 0usize;
            let mut outside = 0usize;
            let levels: Vec<f64> = model.spaces.iter().map(|s| s.floor_elevation).collect();
            for q in pts {
                let near: Vec<usize> = (0..levels.len())
                    .filter(|&k| (q[2] - levels[k]).abs() <= p.floor_band)
                    .collect();
                if near.is_empty() {
                    continue;
                }
                seen += 1;
                let c = Coord { x: q[0], y: q[1] };
                if !near.iter().any(|&k| polys[k].contains(&c)) {
                    outside += 1;
                }
            }
            (Some(seen), (seen > 0).then(|| outside as f64 / seen as f64))
        }
        None => (None, None),
    };
    let exterior: Vec<_> = model
        .walls
        .iter()
        .filter(|w| w.kind == WallKind::Exterior)
        .collect();
    let short = exterior
        .iter()
        .filter(|w| {
            let [a, b] = w.axis;
            (b[0] - a[0]).hypot(b[1] - a[1]) < p.short_wall
        })
        .count();
    Doubts {
        floor_points,
        floor_outside,
        overlaps,
        overlap_area,
        overlap_share: if total > 0.0 {
            overlap_area / total
        } else {
            0.0
        },
        slivers,
        exterior_walls: exterior.len(),
        short_exterior_walls: short,
        walls: model.walls.len(),
        spaces: model.spaces.len(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use spacewise_model::{Label, Space};

    fn space(id: &str, p: Vec<[f64; 2]>) -> Space {
        Space {
            id: id.into(),
            source_label: Label::Int(1),
            polygon: p,
            floor_elevation: 0.0,
            height: 2.5,
            area: 0.0,
            reliability: 1.0,
            storey: None,
        }
    }

    #[test]
    fn overlaps_slivers_and_floor_outside() {
        let mut m = Model::default();
        m.spaces.push(space(
            "S1",
            vec![[0.0, 0.0], [4.0, 0.0], [4.0, 3.0], [0.0, 3.0]],
        ));
        // 1 m² inside S1.
        m.spaces.push(space(
            "S2",
            vec![[3.0, 2.0], [6.0, 2.0], [6.0, 5.0], [3.0, 5.0]],
        ));
        // A 0.5 m sliver.
        m.spaces.push(space(
            "S3",
            vec![[7.0, 0.0], [7.5, 0.0], [7.5, 3.0], [7.0, 3.0]],
        ));
        // Floor points every 0.5 m over 0..8 x 0..5 at z 0 (and one at z 1, not floor).
        let mut pts: Vec<[f64; 3]> = (0..16)
            .flat_map(|i| (0..10).map(move |j| [i as f64 * 0.5 + 0.25, j as f64 * 0.5 + 0.25, 0.0]))
            .collect();
        pts.push([20.0, 20.0, 1.0]);
        let d = check(&m, Some(&pts), &Params::default());
        assert_eq!(d.overlaps.len(), 1);
        assert!((d.overlaps[0].area - 1.0).abs() < 1e-9, "{d:?}");
        assert_eq!(d.slivers.len(), 1);
        assert_eq!(d.slivers[0].space, "S3");
        assert!((d.slivers[0].width - 0.5).abs() < 1e-9);
        assert_eq!(d.floor_points, Some(160));
        // Inside: S1 48, S2 36 of which 4 in S1 too, S3 6 -> 86 distinct; 74 outside.
        assert!(
            (d.floor_outside.unwrap() - 74.0 / 160.0).abs() < 1e-9,
            "{d:?}"
        );
    }
}
