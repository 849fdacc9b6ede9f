//! The pipeline as a named list of stages, as PDAL's pipelines read: each stage reads what the
//! stages before it left in a [`Run`], leaves its own result there, and returns the one-line
//! note it is logged and reported with. ARCHITECTURE.md's stage table is [`stages`].

use crate::config::{AdjustMode, Config};
use crate::geometry::{LinePoly, Rect, RectPoly};
use crate::scene::{ClassPoints, Scene};
use crate::stages::characteristics::RoomStats;
use crate::stages::merge::WallFaces;
use crate::stages::params::{Elevation, FrameWall};
use crate::stages::placement::Placed;
use crate::stages::*;
use crate::{CharacteristicsRow, Diagnostics, Input, PipelineError};
use rayon::prelude::*;
use spacewise_model::{Column, Label, Model, Opening, Space, Wall, WallKind};
use std::borrow::Cow;
use std::collections::BTreeSet;

/// What a run has found so far.
pub(crate) struct Run<'a> {
    pub input: &'a Input<'a>,
    pub cfg: &'a Config,
    pub diag: Diagnostics,
    pub scene: Scene,
    /// Adjacent rooms, as index pairs into the scene's rooms.
    pub pairs: Vec<(usize, usize)>,
    /// The storey's frames (angles from the main frame, radians; the main frame first) and
    /// each room's frame.
    pub frames: Vec<f64>,
    pub room_frame: Vec<usize>,
    /// The wall points in each frame (`frame_walls[0]` is empty: the scene's walls are).
    pub frame_walls: Vec<ClassPoints>,
    /// Table 3.4, each room in its own frame.
    pub stats: Vec<RoomStats>,
    pub primaries: Vec<usize>,
    pub placed: Vec<Placed>,
    /// Each room's box in its frame, and the refined outlines before snapping (default mode).
    pub rects: Vec<Rect>,
    pub candidates: Vec<Option<RectPoly>>,
    /// Each room's outline in the main frame, and for a refined room its snapped box too.
    pub outlines: Vec<LinePoly>,
    pub boxes: Vec<Option<LinePoly>>,
    /// Each room's points indexed, in its frame (made by "adjust", which moves them out of
    /// `stats`; "cuts" takes them, as they are for the rooms in the main frame).
    pub room_points: Vec<face::RoomPoints>,
    pub faces: Vec<WallFaces>,
    pub shared: BTreeSet<(usize, usize)>,
    pub elev: Vec<Elevation>,
    pub walls: Vec<FrameWall>,
    pub openings: Vec<openings::FrameOpening>,
    pub columns: Vec<columns::FrameColumn>,
}

/// A stage: what it is called, and what it does to a run.
pub(crate) type Stage = (&'static str, fn(&mut Run) -> Result<String, PipelineError>);

/// The stages after `prepare`, in order. The thesis (midpoint mode) moves the joint edges of
/// the placed boxes before refining them; the default refines first, so that each edge of an
/// L-shaped room sees only its own wall when it is snapped to its face.
pub(crate) fn stages(cfg: &Config) -> Vec<Stage> {
    let mut v: Vec<Stage> = vec![
        ("adjacency", adjacency),
        ("directions", directions_stage),
        ("characteristics", characteristics_stage),
        ("primary", primary_stage),
        ("placement", placement_stage),
    ];
    match cfg.adjust.mode {
        AdjustMode::Midpoint => v.extend([
            ("adjust", adjust_midpoint as fn(&mut Run) -> _),
            ("refine", refine_boxes),
        ]),
        AdjustMode::Snap => v.extend([
            ("refine", refine_candidates as fn(&mut Run) -> _),
            ("adjust", adjust_snap),
        ]),
    }
    v.extend([
        ("elevation", elevation_stage as fn(&mut Run) -> _),
        ("cuts", cuts_stage),
        ("overlaps", overlaps_stage),
        ("fill", fill_stage),
        ("merge", merge_stage),
        ("params", params_stage),
        ("openings", openings_stage),
        ("columns", columns_stage),
    ]);
    v
}

impl<'a> Run<'a> {
    /// Stage "prepare": the input split by class and moved into the building frame; spaces with
    /// too few points left out.
    pub fn prepare(
        input: &'a Input<'a>,
        cfg: &'a Config,
        mut diag: Diagnostics,
        kinds: Option<crate::scene::Kinds>,
    ) -> Result<(Run<'a>, String), PipelineError> {
        let mut scene = crate::scene::prepare_with(input, cfg, &mut diag, kinds)?;
        diag.angle_deg = scene.frame.angle.to_degrees();
        diag.origin = scene.frame.origin;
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
        let note = format!(
            "{} wall, {} floor, {} ceiling points; {} spaces; frame rotated {:.3} deg",
            scene.walls.len(),
            scene.floor.len(),
            scene.ceiling.len(),
            scene.rooms.len(),
            scene.frame.angle.to_degrees()
        );
        let n = scene.rooms.len();
        Ok((
            Run {
                input,
                cfg,
                diag,
                scene,
                pairs: Vec::new(),
                frames: vec![0.0],
                room_frame: vec![0; n],
                frame_walls: Vec::new(),
                stats: Vec::new(),
                primaries: Vec::new(),
                placed: Vec::new(),
                rects: Vec::new(),
                candidates: Vec::new(),
                outlines: Vec::new(),
                boxes: Vec::new(),
                room_points: Vec::new(),
                faces: Vec::new(),
                shared: BTreeSet::new(),
                elev: Vec::new(),
                walls: Vec::new(),
                openings: Vec::new(),
                columns: Vec::new(),
            },
            note,
        ))
    }

    /// The wall points in frame `f`.
    fn walls_in(&self, f: usize) -> &ClassPoints {
        if f == 0 {
            &self.scene.walls
        } else {
            &self.frame_walls[f]
        }
    }
}

/// `p` turned by `a` radians about the origin.
fn turn(p: [f64; 2], a: f64) -> [f64; 2] {
    if a == 0.0 {
        return p;
    }
    let (s, c) = a.sin_cos();
    [c * p[0] - s * p[1], s * p[0] + c * p[1]]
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

/// Stage "adjacency": the given matrix's labels mapped to the cloud's spaces.
fn adjacency(run: &mut Run) -> Result<String, PipelineError> {
    let Some(adj) = run.input.adjacency else {
        return Ok("none given: derived from the rooms".into());
    };
    let labels = &run.scene.labels;
    for w in &adj.warnings {
        run.diag.warn(w.clone());
    }
    let mut missing = Vec::new();
    let map: Vec<Option<usize>> = adj
        .labels
        .iter()
        .map(|l| {
            let m = match_label(labels, l);
            if m.is_none() {
                missing.push(l.to_string());
            }
            m
        })
        .collect();
    if !missing.is_empty() {
        run.diag.warn(format!(
            "adjacency labels not found among the cloud's spaces: {}",
            missing.join(", ")
        ));
    }
    let absent: Vec<String> = (0..labels.len())
        .filter(|&k| !map.contains(&Some(k)))
        .map(|k| labels[k].to_string())
        .collect();
    if !absent.is_empty() {
        run.diag.warn(format!(
            "spaces of the cloud missing from the adjacency matrix: {}",
            absent.join(", ")
        ));
    }
    let mut pairs = Vec::new();
    for &(a, b) in &adj.pairs {
        if let (Some(x), Some(y)) = (map[a], map[b]) {
            if x != y {
                pairs.push((x.min(y), x.max(y)));
            }
        }
    }
    pairs.sort_unstable();
    pairs.dedup();
    run.pairs = pairs;
    Ok(format!("{} adjacent pairs given", run.pairs.len()))
}

/// Stage "directions": the storey's frames, and the wall points turned into each.
fn directions_stage(run: &mut Run) -> Result<String, PipelineError> {
    run.frames = directions::frames(&run.scene.walls, &run.cfg.directions);
    run.frame_walls = run
        .frames
        .iter()
        .enumerate()
        .map(|(f, &a)| {
            if f == 0 {
                ClassPoints::new(Vec::new(), Vec::new())
            } else {
                let w = &run.scene.walls;
                ClassPoints::new(w.xy.iter().map(|&p| turn(p, -a)).collect(), w.z.clone())
            }
        })
        .collect();
    let list: Vec<String> = run
        .frames
        .iter()
        .skip(1)
        .map(|a| format!("{:.2}°", a.to_degrees()))
        .collect();
    Ok(if list.is_empty() {
        "one frame".into()
    } else {
        format!("frames at 0° and {}", list.join(", "))
    })
}

/// Stage "characteristics" (thesis 3.1.4): leaks dropped, each room's frame, Table 3.4.
fn characteristics_stage(run: &mut Run) -> Result<String, PipelineError> {
    let cfg = run.cfg;
    let mut stats = characteristics::characteristics(
        &run.scene.rooms,
        &run.scene.walls.xy,
        &run.pairs,
        &cfg.characteristics,
    );
    // Each room in its own frame: its points turned there, its extents measured there.
    let cleaned: Vec<&[[f64; 2]]> = stats.iter().map(|s| s.points.as_slice()).collect();
    run.room_frame =
        directions::room_frames(&run.scene.walls, &run.frames, &cleaned, &cfg.directions);
    for (k, s) in stats.iter_mut().enumerate() {
        let f = run.room_frame[k];
        if f != 0 {
            let a = run.frames[f];
            s.points = s.points.iter().map(|&p| turn(p, -a)).collect();
            s.extent = characteristics::extents(&s.points, cfg.characteristics.extent_trim);
        }
    }
    if run.input.adjacency.is_none() {
        // Derived from the extents, so only between rooms of one frame.
        let frame = &run.room_frame;
        run.pairs = characteristics::derive_adjacency(
            &stats,
            cfg.merge.edge_tolerance,
            cfg.merge.min_overlap,
        )
        .into_iter()
        .filter(|&(a, b)| frame[a] == frame[b])
        .collect();
    }
    for s in stats.iter_mut() {
        s.neighbours.clear();
    }
    // Rooms are placed around their neighbours of the same frame only.
    for &(a, b) in &run.pairs {
        if run.room_frame[a] == run.room_frame[b] {
            stats[a].neighbours.push(b);
            stats[b].neighbours.push(a);
        }
    }
    for s in stats.iter_mut() {
        s.neighbours.sort_unstable();
        s.neighbours.dedup();
    }
    let min = cfg.characteristics.min_points;
    for (k, s) in stats.iter().enumerate() {
        if s.points.len() < min.max(1) {
            run.diag.warn(format!(
                "space {}: its labelled points all lie in other rooms (leaked labels?)",
                run.scene.labels[k]
            ));
        }
    }
    let frame = run.scene.frame;
    run.diag.characteristics = stats
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let a = run.frames[run.room_frame[k]];
            let bl = frame.to_world(turn([s.extent.x0, s.extent.y0], a));
            CharacteristicsRow {
                label: run.scene.labels[k].clone(),
                width: s.extent.w(),
                length: s.extent.h(),
                bottom_left: [bl[0], bl[1], 0.0],
                neighbours: s.neighbours.len(),
                points: s.total,
            }
        })
        .collect();
    for r in &run.diag.characteristics {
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
    let turned = run.room_frame.iter().filter(|&&f| f != 0).count();
    run.stats = stats;
    Ok(format!(
        "{} rooms ({turned} in other frames), {} adjacent pairs",
        run.stats.len(),
        run.pairs.len()
    ))
}

/// Stage "primary" (thesis 3.2.1).
fn primary_stage(run: &mut Run) -> Result<String, PipelineError> {
    run.primaries = primary::primary_rooms(&run.stats);
    let names: Vec<String> = run
        .primaries
        .iter()
        .map(|&p| run.scene.labels[p].to_string())
        .collect();
    Ok(format!("primary room {}", names.join(", ")))
}

/// Stage "placement" (thesis 3.2.2, 3.2.3).
///
/// A room whose slid box holds fewer than `placement.reliability` of its labelled points falls
/// back to its own extents (thesis 3.2.3); that is the check doing its work, not a doubt, and
/// the stage's line says which rooms it took. A warning is given only for rooms whose box,
/// slid or their own, still holds fewer than that share: their points do not say where they
/// are.
fn placement_stage(run: &mut Run) -> Result<String, PipelineError> {
    let cfg = run.cfg;
    run.placed = placement::place_rooms(&run.stats, &run.primaries, &cfg.placement);
    let label = |k: usize| run.scene.labels[k].to_string();
    let own: Vec<String> = (0..run.placed.len())
        .filter(|&k| run.placed[k].fallback)
        .map(label)
        .collect();
    let doubtful: Vec<String> = (0..run.placed.len())
        .filter(|&k| run.placed[k].reliability < cfg.placement.reliability)
        .map(|k| format!("{} ({:.1} %)", label(k), run.placed[k].reliability * 100.0))
        .collect();
    if !doubtful.is_empty() {
        run.diag.warn(format!(
            "reliability below {:.0} %: spaces {} have fewer of their labelled points inside their boxes",
            cfg.placement.reliability * 100.0,
            doubtful.join(", ")
        ));
    }
    run.rects = run.placed.iter().map(|p| p.rect).collect();
    let min_rel = run.placed.iter().map(|p| p.reliability).fold(1.0, f64::min);
    let own = if own.is_empty() {
        String::new()
    } else {
        format!(" ({} at their own extents)", own.join(", "))
    };
    Ok(format!(
        "{} rooms placed{own}, lowest reliability {:.3}",
        run.placed.len(),
        min_rel
    ))
}

/// Each room's rectilinear outline (in its frame) as a polygon of the main frame.
fn to_main(run: &Run, k: usize, p: &RectPoly) -> LinePoly {
    LinePoly::from_rectpoly(p, run.frames[run.room_frame[k]])
}

/// Stage "adjust", thesis mode (3.2.4): joint edges of the boxes to the middle of the gaps.
fn adjust_midpoint(run: &mut Run) -> Result<String, PipelineError> {
    let nb: Vec<Vec<usize>> = run.stats.iter().map(|s| s.neighbours.clone()).collect();
    adjust::midpoint(&mut run.rects, &nb, run.cfg.merge.edge_tolerance);
    Ok("mode midpoint".into())
}

/// Stage "refine", thesis mode (3.3.2): the adjusted boxes subdivided.
fn refine_boxes(run: &mut Run) -> Result<String, PipelineError> {
    let mut refined = 0;
    let polys: Vec<RectPoly> = run
        .rects
        .iter()
        .enumerate()
        .map(
            |(k, r)| match refine::refine(r, &run.stats[k].points, &run.cfg.refine) {
                Some(mut p) => {
                    p.simplify();
                    refined += 1;
                    p
                }
                None => RectPoly::from_rect(r),
            },
        )
        .collect();
    run.outlines = polys
        .iter()
        .enumerate()
        .map(|(k, p)| to_main(run, k, p))
        .collect();
    Ok(format!("{refined} rooms are not rectangles"))
}

/// Stage "refine", default mode: the boxes' candidate outlines, before their edges are snapped.
fn refine_candidates(run: &mut Run) -> Result<String, PipelineError> {
    run.candidates = run
        .rects
        .par_iter()
        .enumerate()
        .map(|(k, r)| refine::refine(r, &run.stats[k].points, &run.cfg.refine))
        .collect();
    Ok(format!(
        "{} rooms may not be rectangles",
        run.candidates.iter().filter(|c| c.is_some()).count()
    ))
}

/// Stage "adjust", default mode: every edge snapped to its wall's inner face, in the room's
/// frame; a refined notch stays only where a wall bounds it.
fn adjust_snap(run: &mut Run) -> Result<String, PipelineError> {
    let cfg = run.cfg;
    let mut refined = 0;
    let candidates = std::mem::take(&mut run.candidates);
    let mut outlines = Vec::with_capacity(candidates.len());
    let mut boxes = Vec::with_capacity(candidates.len());
    // The rooms' points move from their stats into their index (nothing after this stage
    // reads them there).
    let mut room_points: Vec<face::RoomPoints> = run
        .stats
        .par_iter_mut()
        .map(|s| face::RoomPoints::new(std::mem::take(&mut s.points)))
        .collect();
    // Every room's points in each frame, for where a room's neighbours begin: a room in this
    // frame as it is, with its own index (`turn` leaves it so), else turned.
    let neighbours: Vec<face::Neighbours> = run
        .frames
        .iter()
        .map(|&fa| {
            face::Neighbours::new(
                room_points
                    .iter()
                    .enumerate()
                    .map(|(k, r)| {
                        let d = run.frames[run.room_frame[k]] - fa;
                        if d == 0.0 {
                            Cow::Borrowed(r)
                        } else {
                            Cow::Owned(face::RoomPoints::new(
                                r.pts.iter().map(|&p| turn(p, d)).collect(),
                            ))
                        }
                    })
                    .collect(),
            )
        })
        .collect();
    // Rooms snapped in parallel, gathered in their order.
    let run_ref: &Run = run;
    let room_points_ref = &room_points;
    let rows: Vec<(LinePoly, Option<LinePoly>, bool, Vec<String>)> = candidates
        .into_par_iter()
        .enumerate()
        .map(|(k, cand)| {
            let run = run_ref;
            let walls = run.walls_in(run.room_frame[k]);
            let others = Some((&neighbours[run.room_frame[k]], k));
            let room = &room_points_ref[k];
            let label = &run.scene.labels[k];
            let b = run.rects[k];
            // The room's ceiling: a face's support is counted near it (a tall cupboard's
            // front along a wall stops short of it).
            let ceiling = adjust::height_over(
                room,
                &run.scene.ceiling,
                &to_main(run, k, &RectPoly::from_rect(&b)).bbox(),
                run.frames[run.room_frame[k]],
            );
            // And its floor: a main face shows wall points low on the wall.
            let floor = adjust::height_over(
                room,
                &run.scene.floor,
                &to_main(run, k, &RectPoly::from_rect(&b)).bbox(),
                run.frames[run.room_frame[k]],
            );
            // The main faces taken over planes the top chose (the last snap of each edge).
            let passed = std::sync::Mutex::new(Vec::new());
            let snap = |p: &mut RectPoly, edges: &[usize]| {
                let faces = adjust::snap(
                    p,
                    edges,
                    room,
                    walls,
                    others,
                    cfg.adjust.snap_range,
                    (floor, ceiling),
                    cfg,
                );
                let mut passed = passed.lock().unwrap_or_else(|e| e.into_inner());
                for (e, f) in faces.iter().enumerate() {
                    if let Some((f, q)) = f.and_then(|f| Some((f.coord, f.passed_over?))) {
                        // In front of the plane (a recess behind the face) when nearer the room.
                        passed.push(((f * 1e3).round() as i64, (f - q) * p.edge(e).outward < 0.0, (f - q).abs()));
                    }
                }
                faces
            };
            let snapped = || {
                cand.and_then(|p| {
                    tracing::debug!(
                        "space {label}: refinement cut the box to {:?}",
                        p.vertices()
                    );
                    let on_box = |c: f64| {
                        [b.x0, b.x1, b.y0, b.y1]
                            .iter()
                            .any(|v| (v - c).abs() < 1e-9)
                    };
                    // The refined outline snapped; a notch is real only where a wall bounds it.
                    let try_snap = |mut p: RectPoly| -> Result<RectPoly, String> {
                        let inner: Vec<usize> =
                            (0..p.c.len()).filter(|&e| !on_box(p.c[e])).collect();
                        let all: Vec<usize> = (0..p.c.len()).collect();
                        let faces = snap(&mut p, &all);
                        match inner
                            .iter()
                            .find(|&&e| faces[e].is_none_or(|f| f.support < cfg.adjust.min_support))
                        {
                            None if !p.is_simple() => {
                                Err("the snapped outline crosses itself".into())
                            }
                            None => {
                                p.simplify();
                                Ok(p)
                            }
                            Some(&e) => Err(format!(
                                "no wall face along notch edge {e} ({:?})",
                                faces[e]
                            )),
                        }
                    };
                    match try_snap(p.clone()) {
                        Ok(p) => Some(p),
                        Err(why) => {
                            // A step of a staircase (a pilaster, a cupboard or a shadow at a notch's
                            // corner) may be what has no wall: the notch without it, either way.
                            let inner: Vec<usize> =
                                (0..p.c.len()).filter(|&e| !on_box(p.c[e])).collect();
                            let found = without_a_step(&p, &inner)
                                .into_iter()
                                .find_map(|v| try_snap(v).ok());
                            if found.is_none() {
                                tracing::debug!("space {label}: {why}; the room stays a box");
                            }
                            found
                        }
                    }
                })
            };
            let snap_box = || {
                let mut p = RectPoly::from_rect(&b);
                let before = p.c.clone();
                let faces = snap(&mut p, &[0, 1, 2, 3]);
                if !p.is_simple() {
                    p = RectPoly::from_rect(&b);
                }
                tracing::debug!(
                    "space {label}: edges {:?} -> {:?} ({:?})",
                    before,
                    p.c,
                    faces
                        .iter()
                        .map(|f| f.map(|f| (f.points, (f.support * 100.0).round())))
                        .collect::<Vec<_>>()
                );
                p
            };
            // The box is snapped either way, beside the refined outline (in parallel).
            let (snapped, snapped_box) = rayon::join(snapped, snap_box);
            let is_refined = snapped.is_some();
            let (p, alternative) = match snapped {
                Some(p) => {
                    // The box too: a wall of another direction may cut it better than the notches
                    // refinement made in its place (see the cuts stage).
                    (p, Some(to_main(run, k, &snapped_box)))
                }
                None => (snapped_box, None),
            };
            // Once per face (the box and the refined outline snap the same edges).
            let mut passed = passed.into_inner().unwrap_or_else(|e| e.into_inner());
            passed.sort_by_key(|p| p.0);
            passed.dedup_by_key(|p| p.0);
            let notes = passed
                .into_iter()
                .map(|(_, front, depth)| {
                    format!(
                        "space {label}: an edge on its wall's main face, {depth:.3} m {} the plane the wall's points near the ceiling show, which holds no wall below the sills (a window recess or a band)",
                        if front { "in front of" } else { "behind" }
                    )
                })
                .collect();
            (to_main(run, k, &p), alternative, is_refined, notes)
        })
        .collect();
    drop(neighbours);
    // The rooms' points in cell order served the neighbour searches only.
    room_points.iter_mut().for_each(face::RoomPoints::unpack);
    for (outline, alternative, is_refined, notes) in rows {
        run.diag.faces.extend(notes);
        outlines.push(outline);
        boxes.push(alternative);
        refined += is_refined as usize;
    }
    run.outlines = outlines;
    run.boxes = boxes;
    run.room_points = room_points;
    Ok(format!(
        "edges snapped to wall faces; {refined} rooms are not rectangles"
    ))
}

/// The outline `p` with one step of its notches left out: two neighbouring edges of `inner`
/// removed, so that the edges before and after them meet. Only where the notches have a step
/// (at least four inner edges); the variants that stay simple, the smaller steps first.
fn without_a_step(p: &RectPoly, inner: &[usize]) -> Vec<RectPoly> {
    let n = p.c.len();
    if inner.len() < 4 || n < 8 {
        return Vec::new();
    }
    let mut out: Vec<(f64, RectPoly)> = Vec::new();
    for &k in inner {
        let j = (k + 1) % n;
        if !inner.contains(&j) {
            continue;
        }
        let (c, first_horizontal) = if j == 0 {
            (p.c[1..n - 1].to_vec(), !p.first_horizontal)
        } else {
            let mut c = p.c.clone();
            c.drain(k..=j);
            (c, p.first_horizontal)
        };
        let v = RectPoly {
            first_horizontal,
            c,
        };
        if v.is_simple() {
            out.push(((v.area() - p.area()).abs(), v));
        }
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out.into_iter().map(|v| v.1).collect()
}

/// Stage "cuts": walls of other directions that cut a room (a diagonal corner, a wing's joint).
fn cuts_stage(run: &mut Run) -> Result<String, PipelineError> {
    // Each room's points in the main frame: those "adjust" indexed where its frame is the main
    // one (`turn` leaves them as they are).
    let mut built: Vec<Option<face::RoomPoints>> = std::mem::take(&mut run.room_points)
        .into_iter()
        .map(Some)
        .collect();
    built.resize_with(run.stats.len(), || None);
    let rooms: Vec<face::RoomPoints> = built
        .into_par_iter()
        .enumerate()
        .map(|(k, own)| {
            let a = run.frames[run.room_frame[k]];
            // (Where "adjust" made them, it took the points out of the room's stats.)
            match own {
                Some(r) if a == 0.0 => r,
                Some(r) => face::RoomPoints::new(r.pts.iter().map(|&p| turn(p, a)).collect()),
                None => {
                    face::RoomPoints::new(run.stats[k].points.iter().map(|&p| turn(p, a)).collect())
                }
            }
        })
        .collect();
    let ceilings: Vec<f64> = run.elev.iter().map(|e| e.ceiling).collect();
    let (outlines, n) = cuts::cut_rooms(
        &run.outlines,
        &run.boxes,
        &rooms,
        &ceilings,
        &run.scene.walls,
        &run.frames,
        &run.room_frame,
        &run.cfg.cuts,
    );
    run.outlines = outlines;
    // Kept for "overlaps", in the main frame now.
    run.room_points = rooms;
    Ok(format!("{n} cuts"))
}

/// Stage "overlaps": no room overlaps another (`stages/overlaps.rs`).
fn overlaps_stage(run: &mut Run) -> Result<String, PipelineError> {
    if !run.cfg.overlaps.enabled {
        return Ok("off".into());
    }
    let rooms = &run.room_points;
    let pts: Vec<&[[f64; 2]]> = rooms.iter().map(|r| &r.pts[..]).collect();
    let r = overlaps::resolve(&mut run.outlines, &pts, &run.cfg.overlaps);
    let labels = &run.scene.labels;
    for c in &r.changes {
        run.diag.overlaps.push(format!(
            "space {} gave up {:.2} m² to space {} ({})",
            labels[c.loser],
            c.area,
            labels[c.winner],
            if c.straight {
                "cut back along its edge"
            } else {
                "notched round it"
            }
        ));
    }
    for &(a, b, area) in &r.left {
        run.diag.warn(format!(
            "spaces {} and {} overlap by {area:.2} m² and neither can give it up without losing its shape (overlaps.min_area)",
            labels[a], labels[b]
        ));
    }
    // (`+ 0.0`: an empty float sum is -0.0, printed "-0.00".)
    let taken: f64 = r.changes.iter().map(|c| c.area).sum::<f64>() + 0.0;
    Ok(format!(
        "{} overlaps taken out ({taken:.2} m²), {} left",
        r.changes.len(),
        r.left.len()
    ))
}

/// Stage "fill": rooms take in their own floor outside every outline (`stages/fill.rs`).
fn fill_stage(run: &mut Run) -> Result<String, PipelineError> {
    let rooms = std::mem::take(&mut run.room_points);
    if !run.cfg.fill.enabled {
        return Ok("off".into());
    }
    let pts: Vec<&[[f64; 2]]> = rooms.iter().map(|r| &r.pts[..]).collect();
    let grown = fill::fill(&mut run.outlines, &pts, &run.cfg.fill);
    let area: f64 = grown.iter().map(|g| g.area).sum::<f64>() + 0.0;
    let labels = &run.scene.labels;
    for g in &grown {
        tracing::debug!(
            "space {} took in {:.2} m² of its floor outside its outline",
            labels[g.room],
            g.area
        );
    }
    Ok(format!(
        "{} rooms grown over their own floor ({area:.2} m²)",
        grown.len()
    ))
}

/// Stage "merge" (thesis 3.3.1).
fn merge_stage(run: &mut Run) -> Result<String, PipelineError> {
    let (faces, shared) = merge::merge_walls_with_adjacency(&run.outlines, &run.cfg.merge);
    let interior = faces
        .iter()
        .filter(|f| f.kind == WallKind::Interior)
        .count();
    run.faces = faces;
    run.shared = shared;
    Ok(format!("{} walls ({interior} interior)", run.faces.len()))
}

/// Stage "elevation": each room's floor and ceiling.
fn elevation_stage(run: &mut Run) -> Result<String, PipelineError> {
    let labels = &run.scene.labels;
    let mut warnings = Vec::new();
    run.elev = elevation::elevations(
        &run.outlines,
        &run.scene.floor,
        &run.scene.ceiling,
        &run.scene.walls,
        |k, w| warnings.push(format!("space {}: {w}", labels[k])),
    );
    for w in warnings {
        run.diag.warn(w);
    }
    Ok(format!("{} rooms", run.elev.len()))
}

/// Stage "params" (thesis 3.3.3): thickness, height and joined axes, walls in the order of
/// their ids.
fn params_stage(run: &mut Run) -> Result<String, PipelineError> {
    let walls = params::wall_parameters(&run.faces, &run.elev, &run.scene.walls, run.cfg);
    run.walls = order_walls(walls);
    Ok(format!(
        "{} walls with thickness and height",
        run.walls.len()
    ))
}

/// Stage "openings": doors and windows in the wall points.
fn openings_stage(run: &mut Run) -> Result<String, PipelineError> {
    let s = &run.scene;
    let found = openings::find_openings(
        &run.walls,
        &run.outlines,
        &run.elev,
        openings::Clouds {
            walls: &s.walls,
            clutter: &s.clutter,
            floor: &s.floor,
            openings: &s.openings,
        },
        &run.cfg.openings,
    );
    if !found.sparse.is_empty() {
        let ids: Vec<String> = found.sparse.iter().map(|k| format!("W{}", k + 1)).collect();
        run.diag.warn(format!(
            "walls with too few points to look for openings: {}",
            ids.join(", ")
        ));
    }
    let doors = found
        .openings
        .iter()
        .filter(|o| o.kind == spacewise_model::OpeningKind::Door)
        .count();
    let windows = found.openings.len() - doors;
    run.openings = found.openings;
    Ok(format!("{doors} doors, {windows} windows"))
}

/// Stage "columns": columns and pilasters standing in the rooms.
fn columns_stage(run: &mut Run) -> Result<String, PipelineError> {
    let s = &run.scene;
    run.columns = columns::find_columns(
        &run.outlines,
        &run.elev,
        &run.walls,
        [&s.walls, &s.clutter],
        &run.cfg.columns,
    );
    let against = run.columns.iter().filter(|c| c.wall.is_some()).count();
    Ok(format!(
        "{} columns ({against} against a wall)",
        run.columns.len()
    ))
}

/// Walls in the order of their ids: by direction (x first), interior before exterior, then by
/// position.
fn order_walls(mut walls: Vec<FrameWall>) -> Vec<FrameWall> {
    walls.sort_by(|a, b| {
        a.dir
            .theta
            .total_cmp(&b.dir.theta)
            .then((a.kind == WallKind::Exterior).cmp(&(b.kind == WallKind::Exterior)))
            .then(a.c.total_cmp(&b.c))
            .then(a.a0.total_cmp(&b.a0))
    });
    walls
}

impl Run<'_> {
    /// The model, in world coordinates.
    pub fn model(&mut self) -> Model {
        let cfg = self.cfg;
        let f = self.scene.frame;
        let sid = |k: usize| format!("S{}", k + 1);
        let spaces: Vec<Space> = self
            .outlines
            .iter()
            .enumerate()
            .map(|(k, p)| {
                let mut poly: Vec<[f64; 2]> =
                    p.vertices().into_iter().map(|v| f.to_world(v)).collect();
                // A vertex within a millimetre of the one before it (a notch step of no depth)
                // is dropped: an edge that short reads as the outline crossing itself.
                let near = |a: &[f64; 2], b: &[f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]) < 1e-3;
                poly.dedup_by(|b, a| near(a, b));
                while poly.len() > 3 && near(&poly[0], &poly[poly.len() - 1]) {
                    poly.pop();
                }
                let e = self.elev[k];
                let h = crate::config::quantise(
                    e.ceiling - e.floor,
                    cfg.walls.height_step,
                    0.0,
                    f64::INFINITY,
                );
                let mut s = Space::new(&sid(k), self.scene.labels[k].clone(), poly, e.floor, h);
                s.reliability = self.placed[k].reliability;
                s
            })
            .collect();
        let walls = &self.walls;
        let openings: Vec<Opening> = std::mem::take(&mut self.openings)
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
                storey: None,
            })
            .collect();
        let walls: Vec<Wall> = walls
            .iter()
            .enumerate()
            .map(|(k, w)| {
                let (p0, p1) = (w.dir.point(w.a0, w.c), w.dir.point(w.a1, w.c));
                Wall {
                    id: format!("W{}", k + 1),
                    axis: [f.to_world(p0), f.to_world(p1)],
                    thickness: w.thickness,
                    height: w.height,
                    base_elevation: w.base,
                    kind: w.kind,
                    spaces: w.rooms.iter().map(|&r| sid(r)).collect(),
                    evidence: Some(w.evidence.clone()),
                    storey: None,
                }
            })
            .collect();
        // The given adjacency, or the pairs found to share a wall.
        let pairs: Vec<(usize, usize)> = if self.input.adjacency.is_some() {
            self.pairs.clone()
        } else {
            self.shared.iter().copied().collect()
        };
        let columns = self
            .columns
            .iter()
            .enumerate()
            .map(|(k, c)| {
                let polygon =
                    spacewise_model::geom::ccw(c.polygon.iter().map(|&v| f.to_world(v)).collect());
                Column {
                    id: format!("C{}", k + 1),
                    polygon,
                    base_elevation: c.base,
                    height: c.height,
                    wall: c.wall.map(|w| format!("W{}", w + 1)),
                    space: Some(sid(c.room)),
                    storey: None,
                }
            })
            .collect();
        let labels = &self.scene.labels;
        let mut model = Model {
            spaces,
            walls,
            columns,
            adjacency: pairs
                .into_iter()
                .map(|(a, b)| [labels[a].clone(), labels[b].clone()])
                .collect(),
            openings,
            ..Model::default()
        };
        model.connectivity = model.derive_connectivity();
        model
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_staircase_notch_loses_one_step_either_way() {
        // A 10 x 8 box whose top-right notch has a step: (10,3) (6,3) (6,4) (5,4) (5,8).
        let p = RectPoly {
            first_horizontal: true,
            c: vec![0.0, 10.0, 3.0, 6.0, 4.0, 5.0, 8.0, 0.0],
        };
        assert!(p.is_simple());
        let inner = [2, 3, 4, 5];
        let v = without_a_step(&p, &inner);
        let areas: Vec<f64> = v.iter().map(|q| q.area()).collect();
        // Without the step's riser and tread: the notch from x = 6 (area 80 - 20) or from
        // x = 5 with its bottom at y = 3 (80 - 25); the other pairs do not stay simple.
        assert!(areas.contains(&60.0) && areas.contains(&55.0), "{areas:?}");
        assert!(v.iter().all(|q| q.is_simple() && q.c.len() == 6));
        // A notch without a step has nothing to leave out.
        let plain = RectPoly {
            first_horizontal: true,
            c: vec![0.0, 10.0, 3.0, 6.0, 8.0, 0.0],
        };
        assert!(without_a_step(&plain, &[2, 3]).is_empty());
    }
}
