//! Large parameter models without a scan, to measure `eval` and the writers at scale: a grid of
//! rooms ([`grid`]) and a campus of such buildings ([`campus`]).
//!
//! A grid building has `nx × ny` rectangular rooms in rows. Walls sit on the lines between rows
//! and between the rooms of a row, axis to axis, so that they join end to end at the corners and,
//! where a row's partitions do not line up with the next row's (`stagger`), end on the path of
//! the wall between the rows. With `module` > 0 every room side is split into pieces of about
//! that length, as a model assembled from prefabricated panels is, with a 1.2 m panel in the
//! middle of each side for a door or window: with 0.5 m this gives about 19 walls a room, the
//! ratio of the campus of issue 16 (2 000 rooms, 38 000 walls; [`CampusOptions::default`] has
//! 37 464). Every room has a door to its
//! left neighbour (the first of a row, to the room below), the outer walls have windows and the
//! first room a door to the outside. Models follow the contract: polygons on the walls' inner
//! faces, counter-clockwise, each wall naming the spaces it bounds, adjacency and connectivity
//! filled. Deterministic per options.
//!
//! ```
//! use spacewise_synth::large::{grid, GridOptions};
//! let m = grid(&GridOptions { nx: 30, ny: 30, ..GridOptions::default() });
//! assert_eq!((m.spaces.len(), m.walls.len()), (900, 1860));
//! ```

use crate::rng::Rng;
use spacewise_model::geom::Frame;
use spacewise_model::{Label, Model, Opening, OpeningKind, Space, Wall, WallKind};

/// Shape of one grid building.
#[derive(Debug, Clone)]
pub struct GridOptions {
    pub seed: u64,
    /// Rooms along x and rows along y.
    pub nx: usize,
    pub ny: usize,
    /// Length (m) of the pieces each room side is split into; 0 keeps one wall a side.
    pub module: f64,
    /// Each row gets its own partitions, so that they end on the path of the walls between rows.
    pub stagger: bool,
    /// Doors and windows.
    pub openings: bool,
    /// Rotation of the building about its lower left corner (degrees, counter-clockwise).
    pub rotation_deg: f64,
    /// Where the lower left corner goes (x, y) and the floor's elevation (z).
    pub origin: [f64; 3],
}

impl Default for GridOptions {
    fn default() -> Self {
        GridOptions {
            seed: 1,
            nx: 10,
            ny: 10,
            module: 0.0,
            stagger: false,
            openings: true,
            rotation_deg: 0.0,
            origin: [0.0; 3],
        }
    }
}

/// A campus: `buildings[0] × buildings[1]` grid buildings on a site, each turned its own way.
#[derive(Debug, Clone)]
pub struct CampusOptions {
    pub seed: u64,
    pub buildings: [usize; 2],
    /// Each building's rooms, piece length, staggered partitions and openings (its `seed`,
    /// `rotation_deg` and `origin` are chosen per building).
    pub building: GridOptions,
    /// The site's lower left corner and elevation.
    pub origin: [f64; 3],
}

impl Default for CampusOptions {
    /// The campus of issue 16: 20 buildings of 10 × 10 rooms (2 000 rooms) in 0.5 m panels,
    /// staggered, 37 464 walls and 2 780 doors and windows, georeferenced.
    fn default() -> Self {
        CampusOptions {
            seed: 1,
            buildings: [5, 4],
            building: GridOptions {
                module: 0.5,
                stagger: true,
                ..GridOptions::default()
            },
            origin: [690_000.0, 5_330_000.0, 500.0],
        }
    }
}

impl CampusOptions {
    /// A small campus for tests: 2 × 2 buildings of 4 × 3 rooms in 0.5 m panels, staggered,
    /// each turned its own way, georeferenced (48 rooms, about 900 walls).
    pub fn small() -> CampusOptions {
        CampusOptions {
            buildings: [2, 2],
            building: GridOptions {
                nx: 4,
                ny: 3,
                module: 0.5,
                stagger: true,
                ..GridOptions::default()
            },
            ..CampusOptions::default()
        }
    }
}

/// Width of the middle panel of a split room side, which takes its door or window (m).
const PANEL: f64 = 1.2;
const EXTERIOR: f64 = 0.3;

/// Splits `[a, b]` into pieces of about `module` with a [`PANEL`] in the middle (when there is
/// room for it); returns the breakpoints and the index of the middle piece.
fn split(a: f64, b: f64, module: f64) -> (Vec<f64>, usize) {
    let len = b - a;
    if module <= 0.0 || len < PANEL + 2.0 * module {
        let n = if module <= 0.0 {
            1
        } else {
            ((len / module).round() as usize).max(1)
        };
        let pts = (0..=n).map(|k| a + len * k as f64 / n as f64).collect();
        return (pts, n / 2);
    }
    let side = (len - PANEL) / 2.0;
    let n = ((side / module).round() as usize).max(1);
    let mut pts: Vec<f64> = (0..=n).map(|k| a + side * k as f64 / n as f64).collect();
    pts.extend((0..=n).map(|k| b - side + side * k as f64 / n as f64));
    (pts, n)
}

/// One building in its own frame (lower left corner at 0, floor at 0), ids from `first`
/// (walls, spaces, openings, labels).
fn building(o: &GridOptions, first: [usize; 4]) -> Model {
    let mut rng = Rng::new(o.seed ^ 0x6A1D);
    let (nx, ny) = (o.nx.max(1), o.ny.max(1));
    let shared: Vec<f64> = (0..nx).map(|_| rng.range(3.5, 6.0)).collect();
    let width: f64 = shared.iter().sum();
    // Each row's partitions (x), the same for every row unless staggered.
    let xs: Vec<Vec<f64>> = (0..ny)
        .map(|_| {
            let w: Vec<f64> = if o.stagger {
                let w: Vec<f64> = (0..nx).map(|_| rng.range(3.5, 6.0)).collect();
                let s: f64 = w.iter().sum();
                w.iter().map(|v| v * width / s).collect()
            } else {
                shared.clone()
            };
            let mut x = vec![0.0];
            for v in w {
                x.push(x.last().copied().unwrap_or(0.0) + v);
            }
            x[nx] = width;
            x
        })
        .collect();
    let mut ys = vec![0.0];
    for _ in 0..ny {
        ys.push(ys.last().copied().unwrap_or(0.0) + rng.range(4.0, 6.5));
    }
    let t_line: Vec<f64> = (0..=ny)
        .map(|j| {
            if j == 0 || j == ny {
                EXTERIOR
            } else {
                rng.range(0.1, 0.2)
            }
        })
        .collect();
    let t_part: Vec<Vec<f64>> = (0..ny)
        .map(|_| {
            (0..=nx)
                .map(|i| {
                    if i == 0 || i == nx {
                        EXTERIOR
                    } else {
                        rng.range(0.1, 0.2)
                    }
                })
                .collect()
        })
        .collect();
    let room = |j: usize, i: usize| j * nx + i;
    let sid = |k: usize| format!("S{}", first[1] + k + 1);
    let mut m = Model::default();
    for j in 0..ny {
        for i in 0..nx {
            let poly = vec![
                [xs[j][i] + t_part[j][i] / 2.0, ys[j] + t_line[j] / 2.0],
                [
                    xs[j][i + 1] - t_part[j][i + 1] / 2.0,
                    ys[j] + t_line[j] / 2.0,
                ],
                [
                    xs[j][i + 1] - t_part[j][i + 1] / 2.0,
                    ys[j + 1] - t_line[j + 1] / 2.0,
                ],
                [
                    xs[j][i] + t_part[j][i] / 2.0,
                    ys[j + 1] - t_line[j + 1] / 2.0,
                ],
            ];
            let height = (rng.range(2.6, 3.0) * 100.0).round() / 100.0;
            m.spaces.push(Space::new(
                &sid(room(j, i)),
                Label::Int((first[3] + room(j, i) + 1) as i64),
                poly,
                0.0,
                height,
            ));
        }
    }
    // The rooms of row `j` over `[a, b]` (open overlap).
    let rooms_over = |j: usize, a: f64, b: f64| -> Vec<usize> {
        (0..nx)
            .filter(|&i| xs[j][i] < b - 1e-9 && xs[j][i + 1] > a + 1e-9)
            .map(|i| room(j, i))
            .collect()
    };
    let mut walls: Vec<Wall> = Vec::new();
    let mut openings: Vec<(usize, Opening)> = Vec::new();
    let mut add_wall = |axis: [[f64; 2]; 2], t: f64, spaces: Vec<usize>, ext: bool| {
        walls.push(Wall {
            id: format!("W{}", first[0] + walls.len() + 1),
            axis,
            thickness: t,
            height: 3.0,
            base_elevation: 0.0,
            kind: if ext {
                WallKind::Exterior
            } else {
                WallKind::Interior
            },
            spaces: spaces.into_iter().map(sid).collect(),
            evidence: None,
            storey: None,
        });
        walls.len() - 1
    };
    let mut opening = |wall: usize, len: f64, door: bool, spaces: Vec<usize>| {
        let width = f64::min(if door { 0.9 } else { 1.0 }, 0.8 * len);
        openings.push((
            wall,
            Opening {
                id: String::new(),
                wall: String::new(),
                kind: if door {
                    OpeningKind::Door
                } else {
                    OpeningKind::Window
                },
                offset: len / 2.0,
                width,
                height: if door { 2.1 } else { 1.4 },
                sill: if door { 0.0 } else { 0.9 },
                spaces: spaces.into_iter().map(sid).collect(),
                evidence: None,
                storey: None,
            },
        ));
    };
    // The lines between rows, split where the row below (the first row, for the bottom line)
    // has its partitions.
    for j in 0..=ny {
        let row = j.saturating_sub(1).min(ny - 1);
        let ext = j == 0 || j == ny;
        for i in 0..nx {
            let (pts, mid) = split(xs[row][i], xs[row][i + 1], o.module);
            for k in 0..pts.len() - 1 {
                let (a, b) = (pts[k], pts[k + 1]);
                let mut spaces = Vec::new();
                if j > 0 {
                    spaces.extend(rooms_over(j - 1, a, b));
                }
                if j < ny {
                    spaces.extend(rooms_over(j, a, b));
                }
                let w = add_wall([[a, ys[j]], [b, ys[j]]], t_line[j], spaces, ext);
                if o.openings && k == mid {
                    let c = (a + b) / 2.0;
                    let at = |jj: usize| rooms_over(jj, c, c);
                    if ext {
                        let r = if j == 0 { at(0) } else { at(ny - 1) };
                        opening(w, b - a, j == 0 && i == 0, r);
                    } else if i == 0 {
                        let mut r = at(j - 1);
                        r.extend(at(j));
                        opening(w, b - a, true, r);
                    }
                }
            }
        }
    }
    // The partitions of each row, with the outer walls at its ends.
    for j in 0..ny {
        for i in 0..=nx {
            let ext = i == 0 || i == nx;
            let x = xs[j][i];
            let mut spaces = Vec::new();
            if i > 0 {
                spaces.push(room(j, i - 1));
            }
            if i < nx {
                spaces.push(room(j, i));
            }
            let (pts, mid) = split(ys[j], ys[j + 1], o.module);
            for k in 0..pts.len() - 1 {
                let w = add_wall(
                    [[x, pts[k]], [x, pts[k + 1]]],
                    t_part[j][i],
                    spaces.clone(),
                    ext,
                );
                if o.openings && k == mid {
                    opening(w, pts[k + 1] - pts[k], !ext, spaces.clone());
                }
            }
        }
    }
    m.openings = openings
        .into_iter()
        .enumerate()
        .map(|(k, (w, mut op))| {
            op.id = format!("O{}", first[2] + k + 1);
            op.wall = walls[w].id.clone();
            op
        })
        .collect();
    m.walls = walls;
    // Adjacency: neighbours in a row, and rooms of consecutive rows sharing 0.5 m or more.
    let label = |k: usize| Label::Int((first[3] + k + 1) as i64);
    for j in 0..ny {
        for i in 1..nx {
            m.adjacency.push([label(room(j, i - 1)), label(room(j, i))]);
        }
        if j + 1 < ny {
            let (mut a, mut b) = (0, 0);
            while a < nx && b < nx {
                let lo = xs[j][a].max(xs[j + 1][b]);
                let hi = xs[j][a + 1].min(xs[j + 1][b + 1]);
                if hi - lo >= 0.5 {
                    m.adjacency.push([label(room(j, a)), label(room(j + 1, b))]);
                }
                if xs[j][a + 1] < xs[j + 1][b + 1] {
                    a += 1;
                } else {
                    b += 1;
                }
            }
        }
    }
    m
}

/// Moves a model by a rigid frame (local to world) and lifts it by `z`.
fn place(m: &mut Model, f: &Frame, z: f64) {
    for s in &mut m.spaces {
        for p in &mut s.polygon {
            *p = f.to_world(*p);
        }
        s.floor_elevation += z;
    }
    for w in &mut m.walls {
        w.axis = [f.to_world(w.axis[0]), f.to_world(w.axis[1])];
        w.base_elevation += z;
    }
}

/// A grid building (see the module's documentation).
pub fn grid(o: &GridOptions) -> Model {
    let mut m = building(o, [0; 4]);
    let f = Frame {
        origin: [o.origin[0], o.origin[1]],
        angle: o.rotation_deg.to_radians(),
    };
    place(&mut m, &f, o.origin[2]);
    m.connectivity = m.derive_connectivity();
    m
}

/// A campus of grid buildings, each turned by up to 30° about its centre, 20 m apart; one model
/// with ids numbered through.
///
/// ```
/// use spacewise_synth::large::{campus, CampusOptions, GridOptions};
/// let o = CampusOptions {
///     buildings: [2, 1],
///     building: GridOptions { nx: 3, ny: 2, module: 0.6, stagger: true, ..GridOptions::default() },
///     ..CampusOptions::default()
/// };
/// let m = campus(&o);
/// assert_eq!(m.spaces.len(), 12);
/// assert!(m.walls.len() > 100);
/// ```
pub fn campus(o: &CampusOptions) -> Model {
    let mut rng = Rng::new(o.seed ^ 0xCA3B);
    let mut out = Model::default();
    // Room for the largest building the options can make, turned any way.
    let b = &o.building;
    let cell = (6.0 * b.nx.max(1) as f64).hypot(6.5 * b.ny.max(1) as f64) + 20.0;
    for by in 0..o.buildings[1] {
        for bx in 0..o.buildings[0] {
            let opts = GridOptions {
                seed: rng.next_u64(),
                ..b.clone()
            };
            let first = [
                out.walls.len(),
                out.spaces.len(),
                out.openings.len(),
                out.spaces.len(),
            ];
            let mut m = building(&opts, first);
            let (mut hi_x, mut hi_y) = (0.0f64, 0.0f64);
            for w in &m.walls {
                for p in w.axis {
                    hi_x = hi_x.max(p[0]);
                    hi_y = hi_y.max(p[1]);
                }
            }
            let angle = rng.range(-30.0, 30.0).to_radians();
            let centre = [
                o.origin[0] + (bx as f64 + 0.5) * cell,
                o.origin[1] + (by as f64 + 0.5) * cell,
            ];
            // Turn about the building's centre: the corner goes to centre - R·(half size).
            let (s, c) = angle.sin_cos();
            let (hx, hy) = (hi_x / 2.0, hi_y / 2.0);
            let f = Frame {
                origin: [centre[0] - (c * hx - s * hy), centre[1] - (s * hx + c * hy)],
                angle,
            };
            place(&mut m, &f, o.origin[2]);
            out.spaces.append(&mut m.spaces);
            out.walls.append(&mut m.walls);
            out.openings.append(&mut m.openings);
            out.adjacency.append(&mut m.adjacency);
        }
    }
    out.connectivity = out.derive_connectivity();
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use spacewise_model::geom;
    use std::collections::BTreeSet;

    #[test]
    fn the_issue_sizes() {
        let g = grid(&GridOptions {
            nx: 30,
            ny: 30,
            ..GridOptions::default()
        });
        assert_eq!((g.spaces.len(), g.walls.len()), (900, 1860));
        let c = campus(&CampusOptions::default());
        assert_eq!(c.spaces.len(), 2000);
        assert_eq!((c.walls.len(), c.openings.len()), (37_464, 2_780));
    }

    #[test]
    fn models_follow_the_contract() {
        let o = CampusOptions::small();
        let m = campus(&o);
        assert_eq!(m, campus(&o), "deterministic");
        let back = Model::from_json(&m.to_json()).unwrap();
        assert_eq!(back.walls.len(), m.walls.len());
        let ids: BTreeSet<&str> = m.spaces.iter().map(|s| s.id.as_str()).collect();
        assert_eq!(ids.len(), m.spaces.len());
        let walls: BTreeSet<&str> = m.walls.iter().map(|w| w.id.as_str()).collect();
        assert_eq!(walls.len(), m.walls.len());
        for s in &m.spaces {
            assert!(geom::area(&s.polygon) > 10.0, "{} counter-clockwise", s.id);
        }
        let space_at = |p: [f64; 2]| m.spaces.iter().find(|s| geom::contains(&s.polygon, p));
        for w in &m.walls {
            let n = w.spaces.len();
            match w.kind {
                WallKind::Exterior => assert_eq!(n, 1, "{}", w.id),
                WallKind::Interior => assert!((2..=3).contains(&n), "{}", w.id),
            }
            // Beside the wall, on either side, lie the spaces it names (or the outside).
            let (p, q) = (w.axis[0], w.axis[1]);
            let len = w.length();
            let (u, v) = ((q[0] - p[0]) / len, (q[1] - p[1]) / len);
            let mut sides = 0;
            for side in [-1.0, 1.0] {
                let d = side * (w.thickness / 2.0 + 0.05);
                let probe = [p[0] + u * len / 2.0 - v * d, p[1] + v * len / 2.0 + u * d];
                if let Some(s) = space_at(probe) {
                    sides += 1;
                    assert!(w.spaces.contains(&s.id), "{} beside {}", s.id, w.id);
                }
            }
            // (A probe beside an interior wall may fall into a partition ending on it.)
            assert!(sides >= 1, "{}", w.id);
            if w.kind == WallKind::Exterior {
                assert_eq!(sides, 1, "{} has the outside on one side", w.id);
            }
        }
        for op in &m.openings {
            let w = m.wall(&op.wall).unwrap();
            assert!(op.offset - op.width / 2.0 >= 0.0 && op.offset + op.width / 2.0 <= w.length());
            assert!(!op.spaces.is_empty() && op.spaces.len() <= 2, "{}", op.id);
        }
        assert!(m.openings.iter().any(|o| o.kind == OpeningKind::Window));
        assert!(m.connectivity.iter().any(|c| c.exterior));
        assert!(!m.adjacency.is_empty());
    }
}
