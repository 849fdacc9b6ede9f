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
//! - Every wall stands where the scan has points: its support, the share of its length where
//!   points lie on or in it (within `wall_reach` of its faces) between its foot and top.
//!
//! A floor point inside a space of its storey (whose floor is within `storey_band` of it) is
//! in a room. In a raw scan (no classes) a floor point is a point within `floor_band` of a
//! space's floor that has no point more than 0.1 m below it in its `cell` (it is not on top
//! of something) and is neither the foot of a vertical surface (its `cell` holds points over at least
//! `vertical_share` of the heights from 0.2 to 2.0 m above it: a wall, a cupboard, a column)
//! nor under the open sky (no surface within `roof_reach` of it in plan lies `roof_height` or
//! more above it: the ground outside, seen through a window or a door; a surface is a cell's
//! highest point with a neighbouring cell's highest within `roof_flat`, so that the scattered
//! tips of a tree over the ground are no roof).

use geo::{Area, BooleanOps, BoundingRect, Contains, Coord, LineString, Polygon};
use serde::Serialize;
use spacewise_model::{Model, WallKind};
use std::collections::HashMap;

/// The thresholds of the checks.
#[derive(Debug, Clone, Copy)]
pub struct Params {
    /// A floor point lies within this height (m) of a space's floor...
    pub floor_band: f64,
    /// ... and lies in a space whose floor is within this height (m) of it (a space of its
    /// storey, the floor of a step or a ramp in the room included).
    pub storey_band: f64,
    /// Overlaps smaller than this (m²) are rounding, not doubt.
    pub min_overlap: f64,
    /// A space under this area (m²) is a sliver...
    pub min_area: f64,
    /// ... as is one narrower than this (m).
    pub min_width: f64,
    /// An exterior wall shorter than this (m) is a piece.
    pub short_wall: f64,
    /// Plan cell (m) of the raw-scan floor test.
    pub cell: f64,
    /// Cell (m) in which the floor outside every space is listed.
    pub uncovered_cell: f64,
    /// Share of the 0.1 m height bins from 0.2 to 2.0 m above a point that points of its cell
    /// fill for it to be the foot of a vertical surface.
    pub vertical_share: f64,
    /// A floor point has a point at least `roof_height` (m) above it within `roof_reach` (m).
    pub roof_height: f64,
    pub roof_reach: f64,
    /// ... the highest of a cell whose neighbour's highest lies within this height (m) of
    /// it: a surface.
    pub roof_flat: f64,
    /// Points within this distance (m) of a wall's faces support it...
    pub wall_reach: f64,
    /// ... measured in steps of this length (m) along it.
    pub wall_step: f64,
    /// A wall supported over less than this share of its length is doubtful.
    pub min_support: f64,
    /// A storey whose floor the scan shows in less than this share of its rooms' plan (in
    /// `uncovered_cell` cells) is doubtful: its rooms are guessed from walls and ceiling.
    pub min_floor_seen: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            floor_band: 0.15,
            storey_band: 1.0,
            min_overlap: 0.05,
            min_area: 2.0,
            min_width: 0.8,
            short_wall: 1.0,
            cell: 0.1,
            uncovered_cell: 0.25,
            vertical_share: 0.5,
            roof_height: 1.8,
            roof_reach: 0.5,
            roof_flat: 0.05,
            wall_reach: 0.05,
            wall_step: 0.1,
            min_support: 0.5,
            min_floor_seen: 0.3,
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

/// A wall and the share of its length the scan supports.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Support {
    pub wall: String,
    pub support: f64,
}

/// The floor of one storey: its points (those nearest one of its spaces' floors), the share
/// of them in no space, and the share of its rooms' plan where the scan shows floor.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StoreyFloor {
    pub storey: String,
    pub floor_points: usize,
    pub floor_outside: f64,
    pub floor_seen: f64,
}

/// What the scan given to [`check`] is.
#[derive(Debug, Clone, Copy)]
pub enum Scan<'a> {
    /// A labelled scan: its floor points, and all its points.
    Labelled {
        floor: &'a [[f64; 3]],
        all: &'a [[f64; 3]],
    },
    /// A raw scan: every point; the floor points are found (see the module's notes).
    Raw(&'a [[f64; 3]]),
}

/// The doubts found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Doubts {
    /// Floor points looked at (`None` without a cloud), and the share of them inside no space.
    pub floor_points: Option<usize>,
    pub floor_outside: Option<f64>,
    /// Where that floor lies: the centres of the `uncovered_cell` cells holding floor points
    /// in no space, sorted (for a plan to draw).
    pub uncovered: Vec<[f64; 2]>,
    pub uncovered_cell: f64,
    /// Per storey (in the model's order of its spaces' storeys), with a cloud.
    pub storeys: Vec<StoreyFloor>,
    /// Storeys whose floor is seen over less than `min_floor_seen` of their plan.
    pub unseen_storeys: Vec<String>,
    pub overlaps: Vec<Overlap>,
    /// Their sum, and its share of the spaces' total area.
    pub overlap_area: f64,
    pub overlap_share: f64,
    pub slivers: Vec<Sliver>,
    pub exterior_walls: usize,
    pub short_exterior_walls: usize,
    /// Walls supported over less than `min_support` of their length, least first (`None`
    /// without a cloud), and how many have no point at all.
    pub weak_walls: Option<Vec<Support>>,
    pub bare_walls: Option<usize>,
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

/// Points binned in plan cells of `cell` m: each cell's points' indices, by cell key.
struct Cells {
    cell: f64,
    map: HashMap<(i64, i64), Vec<u32>>,
}

impl Cells {
    fn new(pts: &[[f64; 3]], cell: f64) -> Cells {
        let mut map: HashMap<(i64, i64), Vec<u32>> = HashMap::new();
        for (i, q) in pts.iter().enumerate() {
            map.entry(Self::key_of(q, cell)).or_default().push(i as u32);
        }
        Cells { cell, map }
    }

    fn key_of(q: &[f64; 3], cell: f64) -> (i64, i64) {
        ((q[0] / cell).floor() as i64, (q[1] / cell).floor() as i64)
    }

    fn key(&self, q: &[f64; 3]) -> (i64, i64) {
        Self::key_of(q, self.cell)
    }
}

/// The floor points of a raw scan `pts` near `levels` (see the module's notes).
fn raw_floor(pts: &[[f64; 3]], levels: &[f64], p: &Params) -> Vec<[f64; 3]> {
    let cells = Cells::new(pts, p.cell);
    let reach = (p.roof_reach / p.cell).ceil() as i64;
    // The highest point of each cell ...
    let highest: HashMap<(i64, i64), f64> = cells
        .map
        .iter()
        .map(|(k, v)| {
            let t = v
                .iter()
                .map(|&i| pts[i as usize][2])
                .fold(f64::MIN, f64::max);
            (*k, t)
        })
        .collect();
    // ... where it is a surface's, for the roof test: a neighbouring cell's highest lies
    // within `roof_flat` of it (a ceiling, a roof; not the scattered tips of foliage).
    let top: HashMap<(i64, i64), f64> = highest
        .iter()
        .filter(|&(k, &t)| {
            (-1..=1).any(|di| {
                (-1..=1).any(|dj| {
                    (di, dj) != (0, 0)
                        && highest
                            .get(&(k.0 + di, k.1 + dj))
                            .is_some_and(|&u| (u - t).abs() <= p.roof_flat)
                })
            })
        })
        .map(|(k, &t)| (*k, t))
        .collect();
    let bins = 18u32;
    let need = (p.vertical_share * bins as f64).ceil() as u32;
    let mut out = Vec::new();
    for (k, v) in &cells.map {
        for &i in v {
            let q = pts[i as usize];
            if !levels.iter().any(|l| (q[2] - l).abs() <= p.floor_band) {
                continue;
            }
            let mut mask = 0u32;
            let mut below = false;
            for &j in v {
                let h = pts[j as usize][2] - q[2];
                below |= h < -0.1;
                if (0.2..2.0).contains(&h) {
                    mask |= 1 << (((h - 0.2) / 0.1) as u32).min(bins - 1);
                }
            }
            // On top of something with the floor seen under it, or a wall's foot.
            if below || mask.count_ones() >= need {
                continue;
            }
            let roofed = (-reach..=reach).any(|di| {
                (-reach..=reach).any(|dj| {
                    top.get(&(k.0 + di, k.1 + dj))
                        .is_some_and(|&t| t - q[2] >= p.roof_height)
                })
            });
            if roofed {
                out.push(q);
            }
        }
    }
    out
}

/// The share of each wall's length where points of `pts` lie within `wall_reach` of its
/// faces (or between them), from 0.2 m above its foot to 0.1 m below its top.
fn supports(model: &Model, pts: &[[f64; 3]], p: &Params) -> Vec<Support> {
    let cells = Cells::new(pts, 0.5);
    model
        .walls
        .iter()
        .map(|w| {
            let [a, b] = w.axis;
            let len = (b[0] - a[0]).hypot(b[1] - a[1]);
            let steps = ((len / p.wall_step).ceil() as usize).max(1);
            if len <= 0.0 {
                return Support {
                    wall: w.id.clone(),
                    support: 0.0,
                };
            }
            let u = [(b[0] - a[0]) / len, (b[1] - a[1]) / len];
            let half = w.thickness / 2.0 + p.wall_reach;
            let (z0, z1) = (w.base_elevation + 0.2, w.base_elevation + w.height - 0.1);
            let mut hit = vec![false; steps];
            let lo = [a[0].min(b[0]) - half, a[1].min(b[1]) - half];
            let hi = [a[0].max(b[0]) + half, a[1].max(b[1]) + half];
            let (k0, k1) = (
                cells.key(&[lo[0], lo[1], 0.0]),
                cells.key(&[hi[0], hi[1], 0.0]),
            );
            for i in k0.0..=k1.0 {
                for j in k0.1..=k1.1 {
                    for &n in cells.map.get(&(i, j)).map(|v| &v[..]).unwrap_or(&[]) {
                        let q = pts[n as usize];
                        if !(z0..=z1).contains(&q[2]) {
                            continue;
                        }
                        let d = [q[0] - a[0], q[1] - a[1]];
                        let along = d[0] * u[0] + d[1] * u[1];
                        let across = -d[0] * u[1] + d[1] * u[0];
                        if across.abs() <= half && (0.0..len).contains(&along) {
                            hit[((along / p.wall_step) as usize).min(steps - 1)] = true;
                        }
                    }
                }
            }
            Support {
                wall: w.id.clone(),
                support: hit.iter().filter(|&&h| h).count() as f64 / steps as f64,
            }
        })
        .collect()
}

/// The checks of `model`, with its scan when given.
pub fn check(model: &Model, scan: Option<Scan>, p: &Params) -> Doubts {
    let levels: Vec<f64> = model.spaces.iter().map(|s| s.floor_elevation).collect();
    let found: Vec<[f64; 3]>;
    let (floor, all) = match scan {
        Some(Scan::Labelled { floor, all }) => (Some(floor), Some(all)),
        Some(Scan::Raw(all)) => {
            found = raw_floor(all, &levels, p);
            (Some(&found[..]), Some(all))
        }
        None => (None, None),
    };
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
    let mut uncovered = std::collections::BTreeSet::new();
    // Storeys by name, in the order their spaces come.
    let mut names: Vec<String> = Vec::new();
    let of: Vec<usize> = (0..model.spaces.len())
        .map(|k| {
            let n = storey(k).unwrap_or_default();
            names.iter().position(|m| *m == n).unwrap_or_else(|| {
                names.push(n);
                names.len() - 1
            })
        })
        .collect();
    let g = p.uncovered_cell;
    let cell_of = |q: &[f64]| ((q[0] / g).floor() as i64, (q[1] / g).floor() as i64);
    let mut per = vec![(0usize, 0usize, std::collections::BTreeSet::new()); names.len()];
    let (floor_points, floor_outside) = match floor {
        Some(pts) => {
            let mut seen = 0usize;
            let mut outside = 0usize;
            for q in pts {
                let Some(nearest) = (0..levels.len())
                    .filter(|&k| (q[2] - levels[k]).abs() <= p.floor_band)
                    .min_by(|&a, &b| {
                        (q[2] - levels[a])
                            .abs()
                            .total_cmp(&(q[2] - levels[b]).abs())
                    })
                else {
                    continue;
                };
                let near: Vec<usize> = (0..levels.len())
                    .filter(|&k| (q[2] - levels[k]).abs() <= p.storey_band)
                    .collect();
                seen += 1;
                let st = &mut per[of[nearest]];
                st.0 += 1;
                st.2.insert(cell_of(q));
                let c = Coord { x: q[0], y: q[1] };
                if !near.iter().any(|&k| polys[k].contains(&c)) {
                    outside += 1;
                    st.1 += 1;
                    uncovered.insert(cell_of(q));
                }
            }
            (Some(seen), (seen > 0).then(|| outside as f64 / seen as f64))
        }
        None => (None, None),
    };
    // Each storey's plan: the cells whose centres lie in its spaces.
    let mut storeys = Vec::new();
    if floor.is_some() {
        for (n, name) in names.iter().enumerate() {
            let mut plan = std::collections::BTreeSet::new();
            for k in (0..polys.len()).filter(|&k| of[k] == n) {
                let Some(b) = polys[k].bounding_rect() else {
                    continue;
                };
                let (i0, j0) = cell_of(&[b.min().x, b.min().y]);
                let (i1, j1) = cell_of(&[b.max().x, b.max().y]);
                for i in i0..=i1 {
                    for j in j0..=j1 {
                        let c = Coord {
                            x: (i as f64 + 0.5) * g,
                            y: (j as f64 + 0.5) * g,
                        };
                        if polys[k].contains(&c) {
                            plan.insert((i, j));
                        }
                    }
                }
            }
            let (points, out, cells) = &per[n];
            storeys.push(StoreyFloor {
                storey: name.clone(),
                floor_points: *points,
                floor_outside: if *points > 0 {
                    *out as f64 / *points as f64
                } else {
                    0.0
                },
                floor_seen: if plan.is_empty() {
                    0.0
                } else {
                    plan.intersection(cells).count() as f64 / plan.len() as f64
                },
            });
        }
    }
    let unseen_storeys = storeys
        .iter()
        .filter(|s| s.floor_seen < p.min_floor_seen)
        .map(|s| s.storey.clone())
        .collect();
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
    let (weak_walls, bare_walls) = match all {
        Some(all) => {
            let mut s = supports(model, all, p);
            let bare = s.iter().filter(|w| w.support == 0.0).count();
            s.retain(|w| w.support < p.min_support);
            s.sort_by(|a, b| a.support.total_cmp(&b.support).then(a.wall.cmp(&b.wall)));
            (Some(s), Some(bare))
        }
        None => (None, None),
    };
    let uncovered = uncovered
        .into_iter()
        .map(|(i, j)| [(i as f64 + 0.5) * g, (j as f64 + 0.5) * g])
        .collect();
    Doubts {
        uncovered,
        uncovered_cell: g,
        storeys,
        unseen_storeys,
        weak_walls,
        bare_walls,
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
    fn each_storey_has_its_floor_in_no_room_and_how_much_of_its_plan_shows_floor() {
        let mut m = Model::default();
        let mut a = space("S1", vec![[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]]);
        a.storey = Some("Level 0".into());
        let mut b = space("S2", vec![[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]]);
        b.storey = Some("Level 1".into());
        b.floor_elevation = 3.0;
        m.spaces.extend([a, b]);
        // Level 0: floor every 0.25 m over all of S1 and a 1 x 4 m strip beyond it; level 1:
        // floor over 1 x 1 m of S2 only (1/16 of its plan).
        let mut pts: Vec<[f64; 3]> = (0..20)
            .flat_map(|i| {
                (0..16).map(move |j| [i as f64 * 0.25 + 0.125, j as f64 * 0.25 + 0.125, 0.0])
            })
            .collect();
        pts.extend((0..4).flat_map(|i| {
            (0..4).map(move |j| [i as f64 * 0.25 + 0.125, j as f64 * 0.25 + 0.125, 3.0])
        }));
        let d = check(
            &m,
            Some(Scan::Labelled {
                floor: &pts,
                all: &pts,
            }),
            &Params::default(),
        );
        assert_eq!(d.storeys.len(), 2, "{d:?}");
        let (l0, l1) = (&d.storeys[0], &d.storeys[1]);
        assert_eq!((l0.storey.as_str(), l0.floor_points), ("Level 0", 320));
        assert!((l0.floor_outside - 64.0 / 320.0).abs() < 1e-9, "{l0:?}");
        assert!((l0.floor_seen - 1.0).abs() < 1e-9, "{l0:?}");
        assert_eq!((l1.floor_points, l1.floor_outside), (16, 0.0));
        assert!((l1.floor_seen - 1.0 / 16.0).abs() < 1e-9, "{l1:?}");
        assert_eq!(d.unseen_storeys, vec!["Level 1".to_string()]);
    }

    #[test]
    fn foliage_is_no_roof_over_a_raw_scans_floor() {
        let mut m = Model::default();
        m.spaces.push(space(
            "S1",
            vec![[0.0, 0.0], [4.0, 0.0], [4.0, 2.0], [0.0, 2.0]],
        ));
        // Floor every 0.1 m over 0..4 x 0..2; a ceiling at 2.5 m over x < 1, the scattered
        // tips of a tree (no two neighbouring cells within 0.15 m) over x > 2.5.
        let mut pts = Vec::new();
        for i in 0..40 {
            for j in 0..20 {
                let (x, y) = (i as f64 * 0.1 + 0.05, j as f64 * 0.1 + 0.05);
                pts.push([x, y, 0.0]);
                if x < 1.0 {
                    pts.push([x, y, 2.5]);
                } else if x > 2.5 {
                    pts.push([x, y, 2.0 + ((i * 3 + j * 5) % 7) as f64 * 0.15]);
                }
            }
        }
        let d = check(&m, Some(Scan::Raw(&pts)), &Params::default());
        // Under the ceiling and within roof_reach (0.5 m) of it: x < 1.5, 15 columns of 20.
        assert_eq!(d.floor_points, Some(300), "{d:?}");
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
        let d = check(
            &m,
            Some(Scan::Labelled {
                floor: &pts,
                all: &pts,
            }),
            &Params::default(),
        );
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

    #[test]
    fn a_raw_scans_floor_is_neither_a_walls_foot_nor_the_ground_outside() {
        // A 4 x 3 m room (space S1 over 0..4 x 0..3), its ceiling at 2.5 m; a wall along
        // x = 4 seen from 0 to 2.5 m; ground outside at x 6..8 with nothing above it.
        let mut m = Model::default();
        m.spaces.push(space(
            "S1",
            vec![[0.0, 0.0], [3.9, 0.0], [3.9, 3.0], [0.0, 3.0]],
        ));
        let mut pts = Vec::new();
        for i in 0..40 {
            for j in 0..30 {
                let (x, y) = (i as f64 * 0.1 + 0.05, j as f64 * 0.1 + 0.05);
                pts.push([x, y, 0.0]);
                pts.push([x, y, 2.5]);
            }
        }
        for j in 0..30 {
            for k in 0..26 {
                pts.push([3.95, j as f64 * 0.1 + 0.05, k as f64 * 0.1]);
            }
        }
        for i in 0..20 {
            for j in 0..30 {
                pts.push([6.0 + i as f64 * 0.1 + 0.05, j as f64 * 0.1 + 0.05, 0.02]);
            }
        }
        let d = check(&m, Some(Scan::Raw(&pts)), &Params::default());
        // The room's 1170 floor points (the wall's column x 3.9..4.0 is a wall's foot, and
        // its own foot points), not the 600 outside.
        assert_eq!(d.floor_points, Some(1170), "{d:?}");
        assert_eq!(d.floor_outside, Some(0.0));
    }

    #[test]
    fn a_wall_seen_over_half_its_length_is_weak_and_one_never_seen_bare() {
        use spacewise_model::{Wall, WallKind};
        let wall = |id: &str, y: f64| Wall {
            id: id.into(),
            axis: [[0.0, y], [4.0, y]],
            thickness: 0.2,
            height: 2.5,
            base_elevation: 0.0,
            kind: WallKind::Exterior,
            spaces: vec![],
            evidence: None,
            storey: None,
        };
        let m = Model {
            walls: vec![wall("W1", 0.0), wall("W2", 3.0), wall("W3", 6.0)],
            ..Default::default()
        };
        let mut pts = Vec::new();
        for i in 0..40 {
            for k in 0..10 {
                let (x, z) = (i as f64 * 0.1 + 0.05, 0.3 + k as f64 * 0.2);
                pts.push([x, 0.1, z]);
                if x < 1.6 {
                    pts.push([x, 3.05, z]);
                }
            }
        }
        let d = check(
            &m,
            Some(Scan::Labelled {
                floor: &[],
                all: &pts,
            }),
            &Params::default(),
        );
        let weak = d.weak_walls.unwrap();
        assert_eq!(weak.len(), 2, "{weak:?}");
        assert_eq!((weak[0].wall.as_str(), weak[0].support), ("W3", 0.0));
        assert_eq!(weak[1].wall, "W2");
        assert!((weak[1].support - 0.4).abs() < 1e-9, "{weak:?}");
        assert_eq!(d.bare_walls, Some(1));
    }
}
