//! Scoring a model of one real room against its annotators' reference (`reference.json` of
//! `../shared/real/s3dis_room`): each wall's main face against the room's edge on it, the room's
//! height, the doors and windows matched along their walls, and the columns.
//!
//! The reference is what people drew, not a model.json: walls as planes normal to x or y (the
//! room's own frame), openings by the wall's plane and their extent along it, columns as boxes.
//! The model is read in world coordinates, as any writer writes it, so an edge slightly turned
//! against the axis (the reconstruction's frame is found from the points) is measured at the
//! middle of the wall's span.

use serde::{Deserialize, Serialize};
use spacewise_model::{Model, OpeningKind};

/// The axis a reference wall's plane is normal to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Axis {
    X,
    Y,
}

/// One wall as annotated: its main face (a plane `axis = main_face`) along `span` of the other
/// axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AnnotatedWall {
    pub normal_axis: Axis,
    pub main_face: f64,
    pub span: [f64; 2],
}

/// A door or window as annotated: on the wall whose plane is `wall_x` (or `wall_y`), from
/// `along[0]` to `along[1]` on the other axis, from `sill` to `head` above the floor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AnnotatedOpening {
    pub kind: OpeningKind,
    #[serde(default)]
    pub wall_x: Option<f64>,
    #[serde(default)]
    pub wall_y: Option<f64>,
    #[serde(default)]
    pub x: Option<[f64; 2]>,
    #[serde(default)]
    pub y: Option<[f64; 2]>,
    pub width: f64,
    pub sill: f64,
    pub head: f64,
}

/// A column as annotated: the x and y extents of its points.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AnnotatedColumn {
    pub x: [f64; 2],
    pub y: [f64; 2],
}

/// A real room's reference (`reference.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AnnotatedRoom {
    pub walls: Vec<AnnotatedWall>,
    pub floor_z: f64,
    pub ceiling_z: f64,
    pub height: f64,
    #[serde(default)]
    pub openings: Vec<AnnotatedOpening>,
    #[serde(default)]
    pub columns: Vec<AnnotatedColumn>,
}

/// One wall's score: the room edge found on it (its offset from the main face, outward from
/// the room positive), or none.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WallScore {
    pub normal_axis: Axis,
    pub main_face: f64,
    /// Where the model's room edge crosses the middle of the wall's span.
    pub edge: Option<f64>,
    /// `edge - main_face` signed outward from the room's interior.
    pub offset: Option<f64>,
}

/// One annotated opening's score: the model's opening matched to it, if any.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OpeningScore {
    pub kind: OpeningKind,
    pub width: f64,
    pub sill: f64,
    pub head: f64,
    /// The matched model opening: id, kind, width, sill, head.
    pub found: Option<(String, OpeningKind, f64, f64, f64)>,
}

/// The whole room's score.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AnnotatedScore {
    pub walls: Vec<WallScore>,
    /// The model's room height (of the space covering the reference's interior most) and
    /// the reference's.
    pub height: Option<f64>,
    pub reference_height: f64,
    pub openings: Vec<OpeningScore>,
    /// Model openings matched to no annotated one.
    pub extra_openings: usize,
    /// Annotated columns, and those a model column overlaps.
    pub columns: usize,
    pub columns_found: usize,
    /// Model columns overlapping no annotated one.
    pub extra_columns: usize,
}

impl AnnotatedScore {
    /// The largest absolute face offset (infinite where a wall has no edge).
    pub fn worst_face(&self) -> f64 {
        self.walls
            .iter()
            .map(|w| w.offset.map_or(f64::INFINITY, f64::abs))
            .fold(0.0, f64::max)
    }

    /// Annotated openings found (of the right kind).
    pub fn openings_found(&self) -> usize {
        self.openings
            .iter()
            .filter(|o| o.found.as_ref().is_some_and(|f| f.1 == o.kind))
            .count()
    }

    /// The largest width error of the openings found (0 with none).
    pub fn worst_width(&self) -> f64 {
        self.openings
            .iter()
            .filter_map(|o| o.found.as_ref().map(|f| (f.2 - o.width).abs()))
            .fold(0.0, f64::max)
    }
}

/// `p`'s coordinate on `axis`.
fn on(axis: Axis, p: [f64; 2]) -> f64 {
    match axis {
        Axis::X => p[0],
        Axis::Y => p[1],
    }
}

/// The other axis's coordinate.
fn off(axis: Axis, p: [f64; 2]) -> f64 {
    match axis {
        Axis::X => p[1],
        Axis::Y => p[0],
    }
}

/// Scores `model` against the annotated room.
pub fn score(model: &Model, room: &AnnotatedRoom) -> AnnotatedScore {
    // The interior box between the main faces: which side of each wall the room is on.
    let centre = |axis: Axis| {
        let v: Vec<f64> = room
            .walls
            .iter()
            .filter(|w| w.normal_axis == axis)
            .map(|w| w.main_face)
            .collect();
        if v.is_empty() {
            0.0
        } else {
            v.iter().sum::<f64>() / v.len() as f64
        }
    };
    let mid = [centre(Axis::X), centre(Axis::Y)];
    // The space holding the interior's middle (else the largest).
    let space = model
        .spaces
        .iter()
        .find(|s| spacewise_model::geom::contains(&s.polygon, mid))
        .or_else(|| model.spaces.iter().max_by(|a, b| a.area.total_cmp(&b.area)));
    let walls = room
        .walls
        .iter()
        .map(|w| {
            let a = w.normal_axis;
            let at = 0.5 * (w.span[0] + w.span[1]);
            let inward = if on(a, mid) > w.main_face { 1.0 } else { -1.0 };
            // Edges of the space that cross the line through the span's middle, nearly
            // parallel to the wall; the one nearest the main face.
            let edge = space.and_then(|s| {
                let n = s.polygon.len();
                (0..n)
                    .filter_map(|i| {
                        let (p, q) = (s.polygon[i], s.polygon[(i + 1) % n]);
                        let (dn, da) = (on(a, q) - on(a, p), off(a, q) - off(a, p));
                        if da.abs() < 1e-9 || dn.abs() > 0.2 * da.abs() {
                            return None;
                        }
                        let t = (at - off(a, p)) / da;
                        (0.0..=1.0).contains(&t).then(|| on(a, p) + t * dn)
                    })
                    .min_by(|x, y| (x - w.main_face).abs().total_cmp(&(y - w.main_face).abs()))
            });
            WallScore {
                normal_axis: a,
                main_face: w.main_face,
                edge,
                offset: edge.map(|e| (w.main_face - e) * inward),
            }
        })
        .collect();
    // Openings: a model opening's centre in the plan, from its wall's axis.
    let found: Vec<(usize, [f64; 2])> = model
        .openings
        .iter()
        .enumerate()
        .filter_map(|(i, o)| {
            let w = model.walls.iter().find(|w| w.id == o.wall)?;
            let (p, q) = (w.axis[0], w.axis[1]);
            let len = spacewise_model::geom::dist(p, q).max(1e-12);
            let t = o.offset / len;
            Some((i, [p[0] + (q[0] - p[0]) * t, p[1] + (q[1] - p[1]) * t]))
        })
        .collect();
    let mut used = vec![false; model.openings.len()];
    let openings = room
        .openings
        .iter()
        .map(|r| {
            let (axis, plane, along) = match (r.wall_x, r.wall_y) {
                (Some(x), _) => (Axis::X, x, r.y),
                (None, Some(y)) => (Axis::Y, y, r.x),
                _ => (Axis::X, f64::NAN, None),
            };
            let along = along.unwrap_or([f64::NAN; 2]);
            let c = 0.5 * (along[0] + along[1]);
            // The nearest model opening within half a metre of the wall's plane whose centre
            // lies within the annotated extent.
            let best = found
                .iter()
                .filter(|(i, p)| {
                    !used[*i]
                        && (on(axis, *p) - plane).abs() < 0.5
                        && off(axis, *p) >= along[0]
                        && off(axis, *p) <= along[1]
                })
                .min_by(|a, b| {
                    (off(axis, a.1) - c)
                        .abs()
                        .total_cmp(&(off(axis, b.1) - c).abs())
                })
                .map(|f| f.0);
            OpeningScore {
                kind: r.kind,
                width: r.width,
                sill: r.sill,
                head: r.head,
                found: best.map(|i| {
                    used[i] = true;
                    let o = &model.openings[i];
                    (o.id.clone(), o.kind, o.width, o.sill, o.sill + o.height)
                }),
            }
        })
        .collect();
    let overlaps = |c: &AnnotatedColumn, poly: &[[f64; 2]]| {
        poly.iter().any(|p| {
            p[0] >= c.x[0] - 0.1
                && p[0] <= c.x[1] + 0.1
                && p[1] >= c.y[0] - 0.1
                && p[1] <= c.y[1] + 0.1
        })
    };
    let columns_found = room
        .columns
        .iter()
        .filter(|c| model.columns.iter().any(|m| overlaps(c, &m.polygon)))
        .count();
    let extra_columns = model
        .columns
        .iter()
        .filter(|m| !room.columns.iter().any(|c| overlaps(c, &m.polygon)))
        .count();
    AnnotatedScore {
        walls,
        height: space.map(|s| s.height),
        reference_height: room.height,
        openings,
        extra_openings: used.iter().filter(|u| !**u).count(),
        columns: room.columns.len(),
        columns_found,
        extra_columns,
    }
}
