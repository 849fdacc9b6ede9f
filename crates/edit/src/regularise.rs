//! Regularisation of a measured model: wall thicknesses clustered into a short catalogue of
//! types, nearly parallel and nearly perpendicular walls squared to their dominant
//! directions, and nearly collinear pieces of one wall across rooms joined into one wall; the
//! rooms follow their walls (through [`crate::apply`]'s derivation). Nothing moves farther
//! than the configured tolerances from where it was measured.
//!
//! # Algorithm
//!
//! 1. *Types*: interior and exterior walls apart, the thicknesses, sorted, are cut into the
//!    fewest runs no wider than `thickness_tolerance` (`exterior_tolerance` for exterior
//!    walls; greedy from the thinnest, which is optimal for covering points by intervals); a
//!    run of two walls or more is a type, its thickness the mean weighted by the points each
//!    was measured from (to the millimetre when that stays in the run), and its walls take it.
//!    A wall alone keeps its own thickness: the data does not support a type.
//! 2. *Directions*: wall directions modulo 90° are grouped, longest wall first, within
//!    `angle_tolerance` of a group's length-weighted mean (taken on the angle times four, so
//!    that walls at right angles agree); each wall is turned about its midpoint onto its
//!    group's direction (or that plus a multiple of 90°) when neither end moves more than
//!    `max_shift` (nor less than 0.1 mm, a file's rounding).
//! 3. *Collinear pieces*: two walls of one storey, parallel, whose lines are within
//!    `collinear_offset`, whose thicknesses are within `collinear_thickness` and whose ends
//!    are at most `collinear_gap` apart (or overlap by at most that plus a thickness: each
//!    piece runs to the axis of the wall it meets) become one wall (the first's id, the
//!    better-measured piece's thickness) on their length-weighted line, when no measured end
//!    is farther than `max_shift` from it; interior when it has rooms on both sides.
//! 4. *Pieces not joined*: two pieces that step 3 could not join (their lines farther apart
//!    than `collinear_offset`, or a join would move an end farther than `max_shift`) are still
//!    one wall when their bodies overlap across the line (the lines closer than half their
//!    thicknesses together: two walls cannot stand in one another) and they meet along it as
//!    in step 3. Their lines stay as measured; each piece takes the best-supported piece's
//!    thickness (a measured value, so no new type), within `collinear_thickness` of its own
//!    measurement: a short, poorly seen piece (a room edge snapped to the wall's far face
//!    puts its axis half a thickness off and its face gap wrong) joins the type of the wall it
//!    belongs to instead of making one of its own.
//!
//! Each change is made and checked on its own like an edit ([`crate::check`], on the rooms,
//! walls and openings it touched): a change that would break an invariant the model kept is
//! left out, with a line saying why.

use crate::check::{violations, violations_in, Touched};
use crate::line::{cross, dot, Line, P};
use crate::ops::{opening_centres as centres, rederive, set_line, Edited};
use crate::topology::{axis_line, Side, Topology};
use crate::EditError;
use serde::{Deserialize, Serialize};
use spacewise_model::{geom, within, Model, Wall, WallKind};
use std::collections::{BTreeMap, BTreeSet};

/// The tolerances of regularisation (the `[regularise]` section of the configuration).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Regularise {
    /// Regularise the reconstructed model (`--regularise`); off in both presets, so that the
    /// model is as measured unless asked.
    pub enabled: bool,
    /// Widest run of measured thicknesses (m) of interior walls that is one wall type: no
    /// wall's thickness changes by more than this. Below the default preset's 1 cm measuring
    /// step, so that only walls measured alike become a type. 0 to 0.2.
    pub thickness_tolerance: f64,
    /// The same for exterior walls, wider: a storey's envelope is mostly one wall type, seen
    /// from inside only. 0 to 0.2.
    pub exterior_tolerance: f64,
    /// Largest angle (degrees) from a dominant direction, or from a right angle to it, that a
    /// wall is squared by. 0 to 10.
    pub angle_tolerance: f64,
    /// Farthest (m) a measured wall end may move (squaring, joining). 0 to 0.5.
    pub max_shift: f64,
    /// Largest distance (m) between the lines of two pieces that are one wall. 0 to 0.5.
    pub collinear_offset: f64,
    /// Largest gap (m) along the line between the ends of two pieces that are one wall. 0 to 2.
    pub collinear_gap: f64,
    /// Largest difference (m) between the measured thicknesses of two pieces that are one
    /// wall: pieces on one line are one wall measured twice, so more may differ than between
    /// walls of one type. 0 to 0.2.
    pub collinear_thickness: f64,
    /// Distance (m) within which a room edge is on a wall's face, and a wall end on another
    /// wall's axis, for the rooms to follow their walls. 0.001 to 0.5.
    pub bind_tolerance: f64,
}

impl Default for Regularise {
    fn default() -> Self {
        Regularise {
            enabled: false,
            thickness_tolerance: 0.005,
            exterior_tolerance: 0.03,
            angle_tolerance: 2.0,
            max_shift: 0.05,
            collinear_offset: 0.05,
            collinear_gap: 0.1,
            collinear_thickness: 0.03,
            bind_tolerance: 0.05,
        }
    }
}

impl Regularise {
    /// Checks every tolerance's range, naming the key.
    pub fn validate(&self) -> Result<(), String> {
        within(
            "regularise.thickness_tolerance",
            self.thickness_tolerance,
            0.0,
            0.2,
        )?;
        within(
            "regularise.angle_tolerance",
            self.angle_tolerance,
            0.0,
            10.0,
        )?;
        within(
            "regularise.exterior_tolerance",
            self.exterior_tolerance,
            0.0,
            0.2,
        )?;
        within("regularise.max_shift", self.max_shift, 0.0, 0.5)?;
        within(
            "regularise.collinear_offset",
            self.collinear_offset,
            0.0,
            0.5,
        )?;
        within("regularise.collinear_gap", self.collinear_gap, 0.0, 2.0)?;
        within(
            "regularise.collinear_thickness",
            self.collinear_thickness,
            0.0,
            0.2,
        )?;
        within("regularise.bind_tolerance", self.bind_tolerance, 0.001, 0.5)
    }
}

/// A regularised model and what moved.
#[derive(Debug, Clone)]
pub struct Regularised {
    pub model: Model,
    /// One line per change (`W3 thickness 0.2130 → 0.2100 m`, `W5 turned 0.80°, ends moved ≤
    /// 0.031 m`, `W9 joined into W4, ends moved ≤ 0.012 m`), then the rooms that moved.
    pub changes: Vec<String>,
    /// The wall types' thicknesses (m), thinnest first.
    pub types: Vec<f64>,
    /// Largest distance (m) a wall end moved from its measured line.
    pub max_moved: f64,
}

/// Regularises `m` (see the module's documentation).
///
/// ```
/// use spacewise_edit::{regularise, Regularise};
/// use spacewise_model::{Model, Wall};
/// let wall = |id: &str, y: f64, x0: f64, x1: f64, t: f64| Wall { id: id.into(), axis: [[x0, y], [x1, y]],
///     thickness: t, height: 2.7, base_elevation: 0.0, kind: Default::default(), spaces: vec![],
///     evidence: None, storey: None };
/// let mut m = Model::default();
/// m.walls = vec![wall("W1", 0.0, 0.0, 4.0, 0.20), wall("W2", 0.01, 4.0, 8.0, 0.21), wall("W3", 5.0, 0.0, 8.0, 0.12)];
/// let r = regularise(&m, &Regularise::default()).unwrap();
/// assert_eq!(r.model.walls.len(), 2, "W1 and W2 are one wall");
/// // One wall, with the better-measured piece's thickness (equal lengths: the first's).
/// assert_eq!(r.types, vec![0.12, 0.2]);
/// ```
pub fn regularise(m: &Model, p: &Regularise) -> Result<Regularised, EditError> {
    p.validate().map_err(|reason| EditError::Refused {
        op: "--regularise".into(),
        reason,
    })?;
    let topology = Topology::derive(m, p.bind_tolerance);
    let given = violations(m, &topology);
    let known: BTreeSet<String> = given.iter().map(|v| v.key.clone()).collect();
    let mut e = Edited {
        model: m.clone(),
        topology,
        notes: Vec::new(),
        given,
    };
    let mut changes = Vec::new();
    let attempt = |e: &mut Edited, c: &Change, changes: &mut Vec<String>| -> bool {
        let mut trial = e.clone();
        let done = change(&mut trial, c).and_then(|line| {
            let touched = Touched::between(&e.model, &e.topology, &trial.model, &trial.topology);
            match violations_in(&trial.model, &trial.topology, Some(&touched))
                .into_iter()
                .find(|v| !known.contains(&v.key))
            {
                Some(v) => Err(v.message),
                None => Ok(line),
            }
        });
        match done {
            Ok(line) => {
                changes.push(line);
                *e = trial;
                true
            }
            Err(why) => {
                changes.push(format!("{} left out: {why}", c.wall()));
                false
            }
        }
    };
    for c in type_changes(&e.model, p) {
        attempt(&mut e, &c, &mut changes);
    }
    for c in square_changes(&e.model, p) {
        attempt(&mut e, &c, &mut changes);
    }
    let mut rejected: BTreeSet<(String, String)> = BTreeSet::new();
    let mut into: BTreeMap<String, String> = BTreeMap::new();
    while let Some(c) = pair(&e.model, p, m, &rejected) {
        let made = attempt(&mut e, &c, &mut changes);
        if let Change::Join { a, b, .. } = &c {
            if made {
                into.insert(b.clone(), a.clone());
            } else {
                rejected.insert((a.clone(), b.clone()));
            }
        }
    }
    for c in piece_changes(&e.model, p, m) {
        attempt(&mut e, &c, &mut changes);
    }
    let max_moved = moved(m, &e.model, &into);
    for s in &e.model.spaces {
        if let Some(o) = m
            .space(&s.id)
            .filter(|o| o.polygon.len() == s.polygon.len())
        {
            let d = o
                .polygon
                .iter()
                .zip(&s.polygon)
                .map(|(a, b)| geom::dist(*a, *b))
                .fold(0.0, f64::max);
            if d > 5e-4 {
                changes.push(format!(
                    "{} corners moved ≤ {d:.3} m (area {:.3} → {:.3} m²)",
                    s.id, o.area, s.area
                ));
            }
        }
    }
    let types = wall_types(&e.model);
    Ok(Regularised {
        model: e.model,
        changes,
        types,
        max_moved,
    })
}

/// The distinct wall thicknesses of a model (to 0.1 mm, as `model.json` has them), thinnest
/// first: its catalogue of wall types.
///
/// ```
/// use spacewise_model::{Model, Wall};
/// let wall = |t: f64| Wall { id: "W".into(), axis: [[0.0, 0.0], [1.0, 0.0]], thickness: t, height: 3.0,
///     base_elevation: 0.0, kind: Default::default(), spaces: vec![], evidence: None, storey: None };
/// let m = Model { walls: vec![wall(0.2), wall(0.12), wall(0.20001)], ..Model::default() };
/// assert_eq!(spacewise_edit::regularise::wall_types(&m), vec![0.12, 0.2]);
/// ```
pub fn wall_types(m: &Model) -> Vec<f64> {
    let mut t: Vec<i64> = m
        .walls
        .iter()
        .map(|w| (w.thickness * 1e4).round() as i64)
        .collect();
    t.sort_unstable();
    t.dedup();
    t.into_iter().map(|v| v as f64 / 1e4).collect()
}

/// The farthest any measured wall end of `was` lies from the line of its wall in `now` (or
/// of the wall it was joined into, following `into`).
fn moved(was: &Model, now: &Model, into: &BTreeMap<String, String>) -> f64 {
    let mut worst: f64 = 0.0;
    for w in &was.walls {
        let mut id = &w.id;
        while let Some(n) = into.get(id) {
            id = n;
        }
        if let Some(l) = now.wall(id).and_then(axis_line) {
            for x in w.axis {
                worst = worst.max(l.offset(x).abs());
            }
        }
    }
    worst
}

fn dir(w: &Wall) -> P {
    axis_line(w).map_or([1.0, 0.0], |l| l.d)
}

/// One change regularisation proposes; each is made and checked on its own.
enum Change {
    /// A new thickness: its type's, or (`with`) that of the better-supported piece of the
    /// same wall.
    Thickness {
        wall: String,
        to: f64,
        with: Option<String>,
    },
    Turn {
        wall: String,
        line: Line,
        turn: f64,
        shift: f64,
    },
    Join {
        a: String,
        b: String,
        line: Line,
    },
}

impl Change {
    fn wall(&self) -> &str {
        match self {
            Change::Thickness { wall, .. } | Change::Turn { wall, .. } => wall,
            Change::Join { b, .. } => b,
        }
    }
}

/// Makes one change and derives the rest again; returns its line for the report.
fn change(e: &mut Edited, c: &Change) -> Result<String, String> {
    let index = |m: &Model, id: &str| m.walls.iter().position(|w| w.id == id).ok_or("no wall");
    let before = e.model.clone();
    let mut cs = centres(&e.model);
    let line = match c {
        Change::Thickness { wall, to, with } => {
            let k = index(&e.model, wall)?;
            let from = e.model.walls[k].thickness;
            e.model.walls[k].thickness = *to;
            match with {
                Some(w) => format!("{wall} thickness {from:.4} → {to:.4} m (one wall with {w})"),
                None => format!("{wall} thickness {from:.4} → {to:.4} m"),
            }
        }
        Change::Turn {
            wall,
            line,
            turn,
            shift,
        } => {
            let k = index(&e.model, wall)?;
            set_line(&mut e.model, k, line, &mut cs);
            format!(
                "{wall} turned {:.3}°, ends moved ≤ {shift:.4} m",
                turn.to_degrees()
            )
        }
        Change::Join { a, b, line } => {
            let (i, j) = (index(&e.model, a)?, index(&e.model, b)?);
            return join(e, i, j, line);
        }
    };
    rederive(&before, &mut e.model, &e.topology, &cs, &[])?;
    Ok(line)
}

/// Step 1: each wall's thickness onto its type: interior and exterior walls apart, each kind
/// with its tolerance.
fn type_changes(m: &Model, p: &Regularise) -> Vec<Change> {
    let ws = &m.walls;
    let mut out = Vec::new();
    for (kind, tol) in [
        (WallKind::Interior, p.thickness_tolerance),
        (WallKind::Exterior, p.exterior_tolerance),
    ] {
        let mut order: Vec<usize> = (0..ws.len()).filter(|&k| ws[k].kind == kind).collect();
        order.sort_by(|&a, &b| ws[a].thickness.total_cmp(&ws[b].thickness));
        let mut start = 0;
        while start < order.len() {
            let t0 = ws[order[start]].thickness;
            let mut end = start;
            while end < order.len() && ws[order[end]].thickness - t0 <= tol + 1e-9 {
                end += 1;
            }
            let run = &order[start..end];
            if run.len() >= 2 {
                let (sw, st) = run.iter().fold((0.0, 0.0), |a, &k| {
                    let w = weight(&ws[k]);
                    (a.0 + w, a.1 + w * ws[k].thickness)
                });
                let mean = st / sw;
                let hi = ws[order[end - 1]].thickness;
                let mm = (mean * 1000.0).round() / 1000.0;
                let to = if (t0..=hi).contains(&mm) { mm } else { mean };
                for &k in run {
                    if (ws[k].thickness - to).abs() > 1e-9 {
                        out.push(Change::Thickness {
                            wall: ws[k].id.clone(),
                            to,
                            with: None,
                        });
                    }
                }
            }
            start = end;
        }
    }
    out
}

/// How much a wall's measured thickness counts in its type's (and a joined wall's): the
/// points it was measured from, or (assumed, or without evidence) its length in centimetres.
fn weight(w: &Wall) -> f64 {
    match &w.evidence {
        Some(e) if e.thickness_source == spacewise_model::Source::Measured && e.points > 0 => {
            e.points as f64
        }
        _ => 100.0 * w.length().max(1e-3),
    }
}

/// The angle of a direction modulo 90°, in [0, 90°).
fn quarter(d: P) -> f64 {
    d[1].atan2(d[0]).rem_euclid(std::f64::consts::FRAC_PI_2)
}

/// The difference of two angles modulo 90°, in [-45°, 45°).
fn quarter_diff(a: f64, b: f64) -> f64 {
    let q = std::f64::consts::FRAC_PI_2;
    (a - b + q / 2.0).rem_euclid(q) - q / 2.0
}

/// Step 2: walls turned onto their dominant directions (turns that move an end less than a
/// file's rounding, 0.1 mm, are not made).
fn square_changes(m: &Model, p: &Regularise) -> Vec<Change> {
    let tol = p.angle_tolerance.to_radians();
    let ws = &m.walls;
    let mut order: Vec<usize> = (0..ws.len()).collect();
    order.sort_by(|&a, &b| ws[b].length().total_cmp(&ws[a].length()));
    // Groups: (sum of length · (cos 4θ, sin 4θ)), members.
    let mut groups: Vec<([f64; 2], Vec<usize>)> = Vec::new();
    let mean = |g: &[f64; 2]| g[1].atan2(g[0]).rem_euclid(std::f64::consts::TAU) / 4.0;
    for &k in &order {
        let q = quarter(dir(&ws[k]));
        let l = ws[k].length();
        let v = [l * (4.0 * q).cos(), l * (4.0 * q).sin()];
        match groups
            .iter()
            .position(|g| quarter_diff(q, mean(&g.0)).abs() <= tol)
        {
            Some(i) => {
                groups[i].0 = [groups[i].0[0] + v[0], groups[i].0[1] + v[1]];
                groups[i].1.push(k);
            }
            None => groups.push((v, vec![k])),
        }
    }
    let mut out = Vec::new();
    for (g, members) in &groups {
        let target = mean(g);
        for &k in members {
            let w = &ws[k];
            let Some(a) = axis_line(w) else { continue };
            let turn = -quarter_diff(quarter(a.d), target);
            let shift = (w.length() / 2.0) * turn.sin().abs();
            if shift < 1e-4 || shift > p.max_shift {
                continue;
            }
            let (s, c) = turn.sin_cos();
            let d = [c * a.d[0] - s * a.d[1], s * a.d[0] + c * a.d[1]];
            out.push(Change::Turn {
                wall: w.id.clone(),
                line: Line {
                    p: a.at(w.length() / 2.0),
                    d,
                },
                turn,
                shift,
            });
        }
    }
    out
}

/// Whether wall `b` is a piece of the same wall as `a`: same storey, parallel (within
/// `angle_tolerance`), thicknesses within `collinear_thickness`, heights within 0.1 m, both of
/// `b`'s axis ends within `across` of `a`'s line, and their ends at most `collinear_gap` apart
/// along it (or overlapping by at most that plus a thickness: each piece runs to the axis of
/// the wall it meets).
fn pieces(a: &Wall, b: &Wall, p: &Regularise, across: f64) -> bool {
    let (Some(la), Some(lb)) = (axis_line(a), axis_line(b)) else {
        return false;
    };
    if a.storey != b.storey
        || cross(la.d, lb.d).abs() > p.angle_tolerance.to_radians().sin()
        || (a.thickness - b.thickness).abs() > p.collinear_thickness + 1e-9
        || (a.height - b.height).abs() > 0.1
        || b.axis.iter().any(|x| la.offset(*x).abs() > across)
    {
        return false;
    }
    let (u0, u1) = (la.along(b.axis[0]), la.along(b.axis[1]));
    let (lo, hi) = (u0.min(u1), u0.max(u1));
    let gap = (lo - a.length()).max(-hi);
    let overlap = hi.min(a.length()) - lo.max(0.0);
    gap <= p.collinear_gap && overlap <= p.collinear_gap + a.thickness.max(b.thickness)
}

/// Step 3: the first pair of walls (not `rejected`) that are pieces of one wall, and their
/// common line. Pieces of one wall meeting at a junction may overlap by a thickness (each
/// runs to the axis of the wall it meets); an interior piece may continue an exterior one.
fn pair(
    m: &Model,
    p: &Regularise,
    measured: &Model,
    rejected: &BTreeSet<(String, String)>,
) -> Option<Change> {
    let ws = &m.walls;
    for i in 0..ws.len() {
        let Some(a) = axis_line(&ws[i]) else { continue };
        for wj in &ws[i + 1..] {
            let wi = &ws[i];
            if rejected.contains(&(wi.id.clone(), wj.id.clone()))
                || !pieces(wi, wj, p, p.collinear_offset)
            {
                continue;
            }
            let (li, lj) = (wi.length(), wj.length());
            let off = (a.offset(wj.axis[0]) + a.offset(wj.axis[1])) / 2.0 * lj / (li + lj);
            let line = a.shifted(off);
            let far = [wi, wj]
                .iter()
                .filter_map(|w| measured.wall(&w.id))
                .flat_map(|w| w.axis)
                .map(|x| line.offset(x).abs())
                .fold(0.0, f64::max);
            if far <= p.max_shift {
                return Some(Change::Join {
                    a: wi.id.clone(),
                    b: wj.id.clone(),
                    line,
                });
            }
        }
    }
    None
}

/// Step 4: pieces of one wall that could not be joined (their lines farther apart than
/// `collinear_offset` or a join would move an end by more than `max_shift`, but their bodies
/// overlap across the line: two walls cannot stand in one another, so they are one wall
/// measured twice) take the best-supported piece's thickness ([`weight`]), as a join does;
/// none farther than `collinear_thickness` from its measured thickness (in `measured`), nor so
/// far that a face moves by more than `max_shift`. Chains of pieces are one group.
fn piece_changes(m: &Model, p: &Regularise, measured: &Model) -> Vec<Change> {
    let ws = &m.walls;
    let mut group: Vec<usize> = (0..ws.len()).collect();
    fn root(g: &mut [usize], mut k: usize) -> usize {
        while g[k] != k {
            g[k] = g[g[k]];
            k = g[k];
        }
        k
    }
    for i in 0..ws.len() {
        for j in i + 1..ws.len() {
            let across = (ws[i].thickness + ws[j].thickness) / 2.0;
            if pieces(&ws[i], &ws[j], p, across) {
                let (a, b) = (root(&mut group, i), root(&mut group, j));
                group[a.max(b)] = a.min(b);
            }
        }
    }
    let mut best: BTreeMap<usize, usize> = BTreeMap::new();
    for k in 0..ws.len() {
        let g = root(&mut group, k);
        let b = best.entry(g).or_insert(k);
        if weight(&ws[k]) > weight(&ws[*b]) {
            *b = k;
        }
    }
    let mut out = Vec::new();
    for k in 0..ws.len() {
        let b = best[&root(&mut group, k)];
        let to = ws[b].thickness;
        let was = measured
            .wall(&ws[k].id)
            .map_or(ws[k].thickness, |w| w.thickness);
        if b != k
            && (ws[k].thickness - to).abs() > 1e-9
            && (was - to).abs() <= p.collinear_thickness + 1e-9
            && (ws[k].thickness - to).abs() / 2.0 <= p.max_shift
        {
            out.push(Change::Thickness {
                wall: ws[k].id.clone(),
                to,
                with: Some(ws[b].id.clone()),
            });
        }
    }
    out
}

/// Joins wall `j` into wall `i` on `line` (wall `i`'s direction): one axis over both, the
/// room edges, junctions and openings of `j` moved to `i`.
fn join(e: &mut Edited, i: usize, j: usize, line: &Line) -> Result<String, String> {
    let mut cs = centres(&e.model);
    let before = e.model.clone();
    let m = &mut e.model;
    let (a, b) = (m.walls[i].clone(), m.walls[j].clone());
    let flip = dot(dir(&a), dir(&b)) < 0.0;
    let ends: Vec<(f64, usize, usize)> = [(&a, 0), (&a, 1), (&b, 0), (&b, 1)]
        .iter()
        .enumerate()
        .map(|(n, (w, e))| (line.along(w.axis[*e]), n / 2, *e))
        .collect();
    let lo = ends
        .iter()
        .min_by(|x, y| x.0.total_cmp(&y.0))
        .copied()
        .ok_or("")?;
    let hi = ends
        .iter()
        .max_by(|x, y| x.0.total_cmp(&y.0))
        .copied()
        .ok_or("")?;
    for o in m.openings.iter_mut().filter(|o| o.wall == b.id) {
        o.wall = a.id.clone();
    }
    set_line(m, j, line, &mut cs);
    let w = &mut m.walls[i];
    w.axis = [line.at(lo.0), line.at(hi.0)];
    // The better-supported piece's thickness: a measured value, so a join adds no type.
    if weight(&b) > weight(&a) {
        w.thickness = b.thickness;
    }
    w.height = a.height.max(b.height);
    for s in &b.spaces {
        if !w.spaces.contains(s) {
            w.spaces.push(s.clone());
        }
    }
    let aid = a.id.clone();
    m.walls.remove(j);
    // Which (wall, end) became which end of the joined wall.
    let outer = |n: usize, end: usize| -> Option<usize> {
        [(lo, 0), (hi, 1)]
            .iter()
            .find(|(x, _)| x.1 == n && x.2 == end)
            .map(|x| x.1)
    };
    let t = &mut e.topology;
    let mut js = Vec::new();
    for jn in &t.junctions {
        let mut jn = jn.clone();
        if jn.wall == a.id || jn.wall == b.id {
            let n = usize::from(jn.wall == b.id);
            match outer(n, jn.end) {
                Some(end) => {
                    jn.wall = aid.clone();
                    jn.end = end;
                }
                None => continue,
            }
        }
        if jn.on == b.id {
            jn.on = aid.clone();
        }
        if jn.on != jn.wall {
            js.push(jn);
        }
    }
    t.junctions = js;
    for refs in t.edges.values_mut() {
        for r in refs.iter_mut().flatten() {
            if r.wall == b.id {
                r.wall = aid.clone();
                if flip {
                    r.side = match r.side {
                        Side::Left => Side::Right,
                        Side::Right => Side::Left,
                    };
                }
            }
        }
    }
    let sides: BTreeSet<Side> = t.spaces_of(&aid).into_iter().map(|s| s.1).collect();
    if let Some(w) = m.walls.iter_mut().find(|w| w.id == aid) {
        w.kind = if sides.len() == 2 {
            WallKind::Interior
        } else {
            WallKind::Exterior
        };
    }
    rederive(&before, m, t, &cs, &[aid.as_str()])?;
    Ok(format!("{} joined into {}", b.id, a.id))
}

#[cfg(test)]
mod tests {
    use super::*;
    use spacewise_model::{Evidence, Source};

    fn wall(id: &str, y: f64, x: [f64; 2], t: f64, points: usize) -> Wall {
        Wall {
            id: id.into(),
            axis: [[x[0], y], [x[1], y]],
            thickness: t,
            height: 2.7,
            base_elevation: 0.0,
            kind: WallKind::Interior,
            spaces: vec![],
            evidence: Some(Evidence {
                thickness_source: Source::Measured,
                height_source: Source::Measured,
                points,
                residual: 0.008,
            }),
            storey: None,
        }
    }

    /// Step 4: a short, poorly seen piece whose axis lies 0.108 m off its wall's (beyond
    /// `collinear_offset` and, joined, more than `max_shift` from its ends) takes the
    /// better-supported piece's thickness; its line stays. Pieces whose bodies do not overlap
    /// across (two thin walls side by side), or whose thicknesses are farther apart than
    /// `collinear_thickness`, keep theirs.
    #[test]
    fn pieces_of_one_wall_that_cannot_be_joined_share_its_thickness() {
        let p = Regularise::default();
        let m = Model {
            walls: vec![
                wall("W1", 0.0, [5.13, 15.74], 0.22, 13_690),
                wall("W2", -0.108, [0.0, 5.13], 0.20, 2_373),
            ],
            ..Model::default()
        };
        let r = regularise(&m, &p).unwrap();
        assert_eq!(r.model.walls.len(), 2, "not joined: {:?}", r.changes);
        assert_eq!(r.model.walls[1].thickness, 0.22);
        assert_eq!(r.model.walls[1].axis, m.walls[1].axis, "its line stays");
        assert_eq!(r.types, vec![0.22]);
        assert!(
            r.changes
                .contains(&"W2 thickness 0.2000 → 0.2200 m (one wall with W1)".to_string()),
            "{:?}",
            r.changes
        );
        // Side by side (0.108 m apart, bodies 0.08 m thick): two walls.
        let mut thin = m.clone();
        thin.walls[0].thickness = 0.09;
        thin.walls[1].thickness = 0.08;
        assert_eq!(regularise(&thin, &p).unwrap().types, vec![0.08, 0.09]);
        // Measured 0.04 m apart: more than one wall measured twice.
        let mut far = m.clone();
        far.walls[1].thickness = 0.18;
        assert_eq!(regularise(&far, &p).unwrap().types, vec![0.18, 0.22]);
    }
}
