//! The reconstruction pipeline of "Parameter-Based Model Reconstruction from Space-wise
//! Segmented Point Cloud" (TUM, 2023), Chapter 3, as a library.
//!
//! [`reconstruct`] runs the stages of the thesis's Figure 3.1 in order, each in its own module
//! under [`stages`]:
//!
//! 1. `prepare` ([`scene`]) and `orientation`: split the clouds by class, find the dominant wall
//!    direction, move into the building frame;
//! 2. `characteristics` (3.1.4): extents, bottom-left corner, neighbour count (Table 3.4);
//! 3. `primary` (3.2.1), `placement` (3.2.2, steps d1 and d2) and `reliability` (3.2.3);
//! 4. `adjust` (3.2.4): boundaries to the middle of gaps, or to the measured wall faces;
//! 5. `refine` (3.3.2): grid subdivision for rooms that are not rectangles;
//! 6. `merge` (3.3.1): common walls, exterior walls, collinear pieces;
//! 7. `elevation` and `params` (3.3.3): thickness, height, axes joined end to end.
//!
//! ```
//! use spacewise_cloud::{Class, PointCloud, NO_SPACE};
//! use spacewise_model::Label;
//! use spacewise_pipeline::{reconstruct, Config, Input};
//! // A 4 x 3 m room: floor points labelled space 1, wall points on its four sides.
//! let mut c = PointCloud::default();
//! let s = c.labels.intern(Label::Int(1));
//! for i in 0..80 { for j in 0..60 { c.push([i as f64 * 0.05 + 0.02, j as f64 * 0.05 + 0.02, 0.0], Class::Floor, s); } }
//! for k in 0..400 {
//!     let t = k as f64 * 0.01;
//!     for z in [0.5, 1.5, 2.5] {
//!         c.push([t, 0.0, z], Class::Wall, NO_SPACE);
//!         c.push([t, 3.0, z], Class::Wall, NO_SPACE);
//!         c.push([0.0, t * 0.75, z], Class::Wall, NO_SPACE);
//!         c.push([4.0, t * 0.75, z], Class::Wall, NO_SPACE);
//!     }
//! }
//! let out = reconstruct(&Input { semantic: &c, spaces: None, adjacency: None }, &Config::default()).unwrap();
//! assert_eq!(out.model.spaces.len(), 1);
//! assert_eq!(out.model.walls.len(), 4);
//! assert!((out.model.spaces[0].area - 12.0).abs() < 0.1);
//! ```

pub mod config;
pub mod geometry;
pub mod sanitize;
pub mod scene;
pub mod stages;

pub use config::{AdjustMode, CellTest, Config, Preset};

use geometry::RectPoly;
use spacewise_cloud::{Adjacency, PointCloud};
use spacewise_model::{Label, Model, Opening, Space, Wall};
use stages::*;
use std::time::Instant;

/// What the pipeline reads.
#[derive(Debug, Clone, Copy)]
pub struct Input<'a> {
    /// The semantic cloud (classes; its space labels are used when `spaces` is `None`).
    pub semantic: &'a PointCloud,
    /// A separate space-wise cloud (floor or ceiling points labelled by space).
    pub spaces: Option<&'a PointCloud>,
    pub adjacency: Option<&'a Adjacency>,
}

/// Why no model could be made.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PipelineError {
    #[error("the cloud has no wall points: check the class codes (--classes wall=N,...)")]
    NoWalls,
    #[error("{0}")]
    Empty(String),
    #[error("no space has enough labelled points (at least {min} are needed; see characteristics.min_points)")]
    NoRooms { min: usize },
    #[error("invalid configuration: {0}")]
    Config(String),
    /// The input itself cannot be used (see [`sanitize`]).
    #[error("{0}")]
    Input(String),
}

/// Timing and a one-line note of one stage.
#[derive(Debug, Clone)]
pub struct StageReport {
    pub name: &'static str,
    pub seconds: f64,
    pub note: String,
}

/// One row of the thesis's Table 3.4.
#[derive(Debug, Clone)]
pub struct CharacteristicsRow {
    pub label: Label,
    pub width: f64,
    pub length: f64,
    pub bottom_left: [f64; 3],
    pub neighbours: usize,
    pub points: usize,
}

/// Warnings and stage timings of one run.
#[derive(Debug, Clone, Default)]
pub struct Diagnostics {
    pub warnings: Vec<String>,
    pub stages: Vec<StageReport>,
    pub characteristics: Vec<CharacteristicsRow>,
    /// Rotation of the building frame (degrees) and its origin.
    pub angle_deg: f64,
    pub origin: [f64; 2],
}

impl Diagnostics {
    pub fn warn(&mut self, w: String) {
        tracing::warn!("{w}");
        self.warnings.push(w);
    }

    fn stage(&mut self, name: &'static str, t: Instant, note: String) {
        let seconds = t.elapsed().as_secs_f64();
        tracing::info!(stage = name, ms = seconds * 1e3, "{note}");
        self.stages.push(StageReport {
            name,
            seconds,
            note,
        });
    }
}

/// The model and what happened on the way.
#[derive(Debug, Clone)]
pub struct Reconstruction {
    pub model: Model,
    pub diagnostics: Diagnostics,
}

fn report(
    diag: &mut Diagnostics,
    progress: &mut dyn FnMut(&'static str),
    name: &'static str,
    t: Instant,
    note: String,
) {
    diag.stage(name, t, note);
    progress(name);
}

fn match_label(labels: &[Label], l: &Label) -> Option<usize> {
    labels.iter().position(|k| k == l).or_else(|| {
        let n = l.trailing_number()?;
        let hits: Vec<usize> = (0..labels.len())
            .filter(|&i| labels[i].trailing_number() == Some(n))
            .collect();
        (hits.len() == 1).then(|| hits[0])
    })
}

/// Runs the whole pipeline.
pub fn reconstruct(input: &Input, cfg: &Config) -> Result<Reconstruction, PipelineError> {
    reconstruct_with(input, cfg, &mut |_| {})
}

/// The stages, in the order [`reconstruct_with`] reports them.
pub const STAGES: [&str; 9] = [
    "prepare",
    "characteristics",
    "primary",
    "placement",
    "refine",
    "adjust",
    "merge",
    "params",
    "openings",
];

/// [`reconstruct`], calling `progress` with each stage's name as it ends (for progress bars).
pub fn reconstruct_with(
    input: &Input,
    cfg: &Config,
    progress: &mut dyn FnMut(&'static str),
) -> Result<Reconstruction, PipelineError> {
    cfg.validate().map_err(PipelineError::Config)?;
    let mut diag = Diagnostics::default();
    let clean = sanitize::Clean::new(input, cfg, &mut diag)?;
    let input = &clean.input();

    let t = Instant::now();
    let mut scene = scene::prepare(input, cfg, &mut diag)?;
    diag.angle_deg = scene.frame.angle.to_degrees();
    diag.origin = scene.frame.origin;
    // Spaces with too few points are left out.
    let min = cfg.characteristics.min_points;
    let mut keep = Vec::new();
    for (k, pts) in scene.rooms.iter().enumerate() {
        if pts.len() < min {
            diag.warn(format!(
                "space {} has only {} labelled points (fewer than {min}); it is left out",
                scene.labels[k],
                pts.len()
            ));
        } else {
            keep.push(k);
        }
    }
    scene.labels = keep.iter().map(|&k| scene.labels[k].clone()).collect();
    scene.rooms = keep
        .iter()
        .map(|&k| std::mem::take(&mut scene.rooms[k]))
        .collect();
    if scene.rooms.is_empty() {
        return Err(PipelineError::NoRooms { min });
    }
    report(
        &mut diag,
        progress,
        "prepare",
        t,
        format!(
            "{} wall, {} floor, {} ceiling points; {} spaces; frame rotated {:.3} deg",
            scene.walls.len(),
            scene.floor.len(),
            scene.ceiling.len(),
            scene.rooms.len(),
            scene.frame.angle.to_degrees()
        ),
    );

    // Adjacency given: map its labels to the cloud's.
    let mut pairs = Vec::new();
    if let Some(adj) = input.adjacency {
        for w in &adj.warnings {
            diag.warn(w.clone());
        }
        let mut missing = Vec::new();
        let map: Vec<Option<usize>> = adj
            .labels
            .iter()
            .map(|l| {
                let m = match_label(&scene.labels, l);
                if m.is_none() {
                    missing.push(l.to_string());
                }
                m
            })
            .collect();
        if !missing.is_empty() {
            diag.warn(format!(
                "adjacency labels not found among the cloud's spaces: {}",
                missing.join(", ")
            ));
        }
        let known: Vec<bool> = (0..scene.labels.len())
            .map(|k| map.contains(&Some(k)))
            .collect();
        let absent: Vec<String> = (0..scene.labels.len())
            .filter(|&k| !known[k])
            .map(|k| scene.labels[k].to_string())
            .collect();
        if !absent.is_empty() {
            diag.warn(format!(
                "spaces of the cloud missing from the adjacency matrix: {}",
                absent.join(", ")
            ));
        }
        for &(a, b) in &adj.pairs {
            if let (Some(x), Some(y)) = (map[a], map[b]) {
                if x != y {
                    pairs.push((x.min(y), x.max(y)));
                }
            }
        }
        pairs.sort_unstable();
        pairs.dedup();
    }

    let t = Instant::now();
    let mut stats = characteristics::characteristics(
        &scene.rooms,
        &scene.walls.xy,
        &pairs,
        &cfg.characteristics,
    );
    if input.adjacency.is_none() {
        pairs = characteristics::derive_adjacency(
            &stats,
            cfg.merge.edge_tolerance,
            cfg.merge.min_overlap,
        );
        for s in stats.iter_mut() {
            s.neighbours.clear();
        }
        for &(a, b) in &pairs {
            stats[a].neighbours.push(b);
            stats[b].neighbours.push(a);
        }
    }
    for (k, s) in stats.iter().enumerate() {
        if s.points.len() < min.max(1) {
            diag.warn(format!(
                "space {}: its labelled points all lie in other rooms (leaked labels?)",
                scene.labels[k]
            ));
        }
    }
    let frame = scene.frame;
    diag.characteristics = stats
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let bl = frame.to_world([s.extent.x0, s.extent.y0]);
            CharacteristicsRow {
                label: scene.labels[k].clone(),
                width: s.extent.w(),
                length: s.extent.h(),
                bottom_left: [bl[0], bl[1], 0.0],
                neighbours: s.neighbours.len(),
                points: s.total,
            }
        })
        .collect();
    for r in &diag.characteristics {
        tracing::debug!(
            "room {}: width {:.2} length {:.2} bottom-left ({:.2}, {:.2}) neighbours {} points {}",
            r.label,
            r.width,
            r.length,
            r.bottom_left[0],
            r.bottom_left[1],
            r.neighbours,
            r.points
        );
    }
    report(
        &mut diag,
        progress,
        "characteristics",
        t,
        format!("{} rooms, {} adjacent pairs", stats.len(), pairs.len()),
    );

    let t = Instant::now();
    let primaries = primary::primary_rooms(&stats);
    let names: Vec<String> = primaries
        .iter()
        .map(|&p| scene.labels[p].to_string())
        .collect();
    report(
        &mut diag,
        progress,
        "primary",
        t,
        format!("primary room {}", names.join(", ")),
    );

    let t = Instant::now();
    let placed = placement::place_rooms(&stats, &primaries, &cfg.placement);
    let fallbacks: Vec<String> = placed
        .iter()
        .enumerate()
        .filter(|(_, p)| p.fallback)
        .map(|(k, _)| scene.labels[k].to_string())
        .collect();
    if !fallbacks.is_empty() {
        diag.warn(format!(
            "reliability below {:.0} %: spaces {} fell back to their own extents",
            cfg.placement.reliability * 100.0,
            fallbacks.join(", ")
        ));
    }
    let min_rel = placed.iter().map(|p| p.reliability).fold(1.0, f64::min);
    report(
        &mut diag,
        progress,
        "placement",
        t,
        format!(
            "{} rooms placed, lowest reliability {:.3}",
            placed.len(),
            min_rel
        ),
    );

    let room_pts: Vec<face::RoomPoints> = stats
        .iter()
        .map(|s| face::RoomPoints::new(s.points.clone()))
        .collect();
    let mut rects: Vec<geometry::Rect> = placed.iter().map(|p| p.rect).collect();
    let polys: Vec<RectPoly> = match cfg.adjust.mode {
        AdjustMode::Midpoint => {
            // The thesis's order: joint edges to the middle of the gaps, then refinement.
            let t = Instant::now();
            let nb: Vec<Vec<usize>> = stats.iter().map(|s| s.neighbours.clone()).collect();
            adjust::midpoint(&mut rects, &nb, cfg.merge.edge_tolerance);
            report(&mut diag, progress, "adjust", t, "mode midpoint".into());
            let t = Instant::now();
            let mut refined = 0;
            let polys = rects
                .iter()
                .enumerate()
                .map(
                    |(k, r)| match refine::refine(r, &stats[k].points, &cfg.refine) {
                        Some(mut p) => {
                            p.simplify();
                            refined += 1;
                            p
                        }
                        None => RectPoly::from_rect(r),
                    },
                )
                .collect();
            report(
                &mut diag,
                progress,
                "refine",
                t,
                format!("{refined} rooms are not rectangles"),
            );
            polys
        }
        AdjustMode::Snap => {
            // Refinement first, so that each edge of an L-shaped room sees only its own wall
            // when it is snapped to its face.
            let t = Instant::now();
            let candidates: Vec<Option<RectPoly>> = rects
                .iter()
                .enumerate()
                .map(|(k, r)| refine::refine(r, &stats[k].points, &cfg.refine))
                .collect();
            report(
                &mut diag,
                progress,
                "refine",
                t,
                format!(
                    "{} rooms may not be rectangles",
                    candidates.iter().filter(|c| c.is_some()).count()
                ),
            );
            let t = Instant::now();
            let mut refined = 0;
            let polys = candidates
                .into_iter()
                .enumerate()
                .map(|(k, cand)| {
                    let b = rects[k];
                    if let Some(mut p) = cand {
                        tracing::debug!("space {}: refinement cut the box to {:?}", scene.labels[k], p.vertices());
                        let on_box = |c: f64| [b.x0, b.x1, b.y0, b.y1].iter().any(|v| (v - c).abs() < 1e-9);
                        let inner: Vec<usize> = (0..p.c.len()).filter(|&e| !on_box(p.c[e])).collect();
                        let all: Vec<usize> = (0..p.c.len()).collect();
                        let faces = adjust::snap(&mut p, &all, &room_pts[k], &scene.walls, cfg.adjust.snap_range, cfg);
                        // A notch is real only where a wall bounds it.
                        match inner.iter().find(|&&e| faces[e].is_none_or(|f| f.support < cfg.adjust.min_support)) {
                            None if !p.is_simple() => tracing::debug!("space {}: the snapped outline crosses itself; the room stays a box", scene.labels[k]),
                            None => {
                                p.simplify();
                                refined += 1;
                                return p;
                            }
                            Some(&e) => tracing::debug!("space {}: no wall face along notch edge {e} ({:?}); the room stays a box", scene.labels[k], faces[e]),
                        }
                    }
                    let mut p = RectPoly::from_rect(&b);
                    let before = p.c.clone();
                    let faces = adjust::snap(&mut p, &[0, 1, 2, 3], &room_pts[k], &scene.walls, cfg.adjust.snap_range, cfg);
                    if !p.is_simple() {
                        p = RectPoly::from_rect(&b);
                    }
                    tracing::debug!("space {}: edges {:?} -> {:?} ({:?})", scene.labels[k], before, p.c, faces.iter().map(|f| f.map(|f| (f.points, (f.support * 100.0).round()))).collect::<Vec<_>>());
                    p
                })
                .collect();
            report(
                &mut diag,
                progress,
                "adjust",
                t,
                format!("edges snapped to wall faces; {refined} rooms are not rectangles"),
            );
            polys
        }
    };

    let t = Instant::now();
    let (faces, shared) = merge::merge_walls_with_adjacency(&polys, &cfg.merge);
    report(
        &mut diag,
        progress,
        "merge",
        t,
        format!(
            "{} walls ({} interior)",
            faces.len(),
            faces
                .iter()
                .filter(|f| f.kind == spacewise_model::WallKind::Interior)
                .count()
        ),
    );

    let t = Instant::now();
    let labels = scene.labels.clone();
    let mut elev_warn = Vec::new();
    let elev = elevation::elevations(
        &polys,
        &scene.floor,
        &scene.ceiling,
        &scene.walls,
        |k, w| elev_warn.push(format!("space {}: {w}", labels[k])),
    );
    for w in elev_warn {
        diag.warn(w);
    }
    let walls = order_walls(params::wall_parameters(&faces, &elev, &scene.walls, cfg));
    report(
        &mut diag,
        progress,
        "params",
        t,
        format!("{} walls with thickness and height", walls.len()),
    );

    let t = Instant::now();
    let found = openings::find_openings(
        &walls,
        &polys,
        &elev,
        openings::Clouds {
            walls: &scene.walls,
            clutter: &scene.clutter,
            floor: &scene.floor,
            openings: &scene.openings,
        },
        &cfg.openings,
    );
    if !found.sparse.is_empty() {
        let ids: Vec<String> = found.sparse.iter().map(|k| format!("W{}", k + 1)).collect();
        diag.warn(format!(
            "walls with too few points to look for openings: {}",
            ids.join(", ")
        ));
    }
    let doors = found
        .openings
        .iter()
        .filter(|o| o.kind == spacewise_model::OpeningKind::Door)
        .count();
    report(
        &mut diag,
        progress,
        "openings",
        t,
        format!("{doors} doors, {} windows", found.openings.len() - doors),
    );

    let model = build_model(
        &scene,
        &polys,
        &placed,
        &elev,
        walls,
        found.openings,
        if input.adjacency.is_some() {
            pairs
        } else {
            shared.into_iter().collect()
        },
        cfg,
    );
    Ok(Reconstruction {
        model,
        diagnostics: diag,
    })
}

/// Walls in the order of their ids: horizontal first, interior before exterior, then by
/// position.
fn order_walls(mut walls: Vec<params::FrameWall>) -> Vec<params::FrameWall> {
    walls.sort_by(|a, b| {
        (b.horizontal, a.kind == spacewise_model::WallKind::Exterior)
            .cmp(&(a.horizontal, b.kind == spacewise_model::WallKind::Exterior))
            .then(a.c.total_cmp(&b.c))
            .then(a.a0.total_cmp(&b.a0))
    });
    walls
}

#[allow(clippy::too_many_arguments)]
fn build_model(
    scene: &scene::Scene,
    polys: &[RectPoly],
    placed: &[placement::Placed],
    elev: &[params::Elevation],
    walls: Vec<params::FrameWall>,
    openings: Vec<openings::FrameOpening>,
    adjacency: Vec<(usize, usize)>,
    cfg: &Config,
) -> Model {
    let f = scene.frame;
    let sid = |k: usize| format!("S{}", k + 1);
    let spaces: Vec<Space> = polys
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let poly: Vec<[f64; 2]> = p.vertices().into_iter().map(|v| f.to_world(v)).collect();
            let h = config::quantise(
                elev[k].ceiling - elev[k].floor,
                cfg.walls.height_step,
                0.0,
                f64::INFINITY,
            );
            let mut s = Space::new(&sid(k), scene.labels[k].clone(), poly, elev[k].floor, h);
            s.reliability = placed[k].reliability;
            s
        })
        .collect();
    let openings: Vec<Opening> = openings
        .into_iter()
        .enumerate()
        .map(|(k, o)| Opening {
            id: format!("O{}", k + 1),
            wall: format!("W{}", o.wall + 1),
            kind: o.kind,
            offset: o.centre - walls[o.wall].a0,
            width: o.width,
            height: o.height,
            sill: o.sill,
            spaces: o.rooms.iter().map(|&r| sid(r)).collect(),
            evidence: Some(o.evidence),
        })
        .collect();
    let walls: Vec<Wall> = walls
        .into_iter()
        .enumerate()
        .map(|(k, w)| {
            let [p0, p1] = geometry::axis_points(w.horizontal, w.c, w.a0, w.a1);
            Wall {
                id: format!("W{}", k + 1),
                axis: [f.to_world(p0), f.to_world(p1)],
                thickness: w.thickness,
                height: w.height,
                base_elevation: w.base,
                kind: w.kind,
                spaces: w.rooms.iter().map(|&r| sid(r)).collect(),
                evidence: Some(w.evidence),
            }
        })
        .collect();
    let mut model = Model {
        spaces,
        walls,
        adjacency: adjacency
            .into_iter()
            .map(|(a, b)| [scene.labels[a].clone(), scene.labels[b].clone()])
            .collect(),
        openings,
        ..Model::default()
    };
    model.connectivity = model.derive_connectivity();
    model
}
