//! Edit operations and the one function that applies them: [`apply`] changes walls, then
//! derives the rest again from the [`Topology`] (wall ends at their junctions, room polygons
//! from their walls' faces, areas, openings' offsets, the walls' spaces, adjacency and door
//! connectivity), and refuses an operation that breaks an invariant ([`crate::check`]).

use crate::check::{gpoly, violations, violations_in, Touched, Violation};
use crate::line::{dot, left, Line, P};
use crate::topology::{axis_line, face_line, space_edges, EdgeRef, Side, Topology};
use crate::EditError;
use geo::BooleanOps;
use spacewise_model::{geom, Label, Model, MAX_SIZE};
use std::collections::{BTreeMap, BTreeSet};
use std::fmt;

/// One edit of a wall, as `spacewise edit` takes it (`--move W3:0.30`, ...).
#[derive(Debug, Clone, PartialEq)]
pub enum Op {
    /// Shift the wall's axis by `by` metres along its left normal (left of the direction from
    /// `axis[0]` to `axis[1]`).
    Move { wall: String, by: f64 },
    /// Set the wall's thickness (its axis stays; both faces move).
    Thickness { wall: String, value: f64 },
    /// Set the wall's height.
    Height { wall: String, value: f64 },
    /// Remove an interior wall: the room on each side of it become one.
    Remove { wall: String },
    /// Split the wall in two at `at` metres from `axis[0]`.
    Split { wall: String, at: f64 },
    /// Put the wall onto the axis line of `onto` (nearly parallel to it).
    Align { wall: String, onto: String },
}

impl fmt::Display for Op {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Op::Move { wall, by } => write!(f, "--move {wall}:{by}"),
            Op::Thickness { wall, value } => write!(f, "--thickness {wall}:{value}"),
            Op::Height { wall, value } => write!(f, "--height {wall}:{value}"),
            Op::Remove { wall } => write!(f, "--remove {wall}"),
            Op::Split { wall, at } => write!(f, "--split {wall}:{at}"),
            Op::Align { wall, onto } => write!(f, "--align {wall}:{onto}"),
        }
    }
}

impl Op {
    /// Parses one operation from its name (`move`, `thickness`, `height`, `remove`, `split`,
    /// `align`, with or without `--`) and its argument.
    ///
    /// ```
    /// use spacewise_edit::Op;
    /// assert_eq!(Op::parse("move", "W3:0.30").unwrap(), Op::Move { wall: "W3".into(), by: 0.3 });
    /// assert!(Op::parse("move", "W3").is_err());
    /// ```
    pub fn parse(name: &str, arg: &str) -> Result<Op, String> {
        let name = name.trim_start_matches("--");
        let (id, rest) = match arg.split_once(':') {
            Some((a, b)) => (a.trim(), Some(b.trim())),
            None => (arg.trim(), None),
        };
        if id.is_empty() {
            return Err("a wall id is missing".into());
        }
        let wall = id.to_string();
        let num = |what: &str| -> Result<f64, String> {
            let t = rest.ok_or_else(|| format!("expected WALL:{what}"))?;
            match t.parse::<f64>() {
                Ok(v) if v.is_finite() && v.abs() <= MAX_SIZE => Ok(v),
                _ => Err(format!("{what} {t:?} is not a number of metres")),
            }
        };
        let none = || match rest {
            Some(_) => Err("expected WALL only".to_string()),
            None => Ok(()),
        };
        Ok(match name {
            "move" => Op::Move {
                wall,
                by: num("DISTANCE")?,
            },
            "thickness" => Op::Thickness {
                wall,
                value: num("THICKNESS")?,
            },
            "height" => Op::Height {
                wall,
                value: num("HEIGHT")?,
            },
            "split" => Op::Split {
                wall,
                at: num("DISTANCE")?,
            },
            "remove" => {
                none()?;
                Op::Remove { wall }
            }
            "align" => Op::Align {
                wall,
                onto: rest
                    .filter(|r| !r.is_empty())
                    .ok_or("expected WALL:WALL")?
                    .to_string(),
            },
            other => {
                return Err(format!(
                    "unknown operation {other:?} (move, thickness, height, remove, split, align)"
                ))
            }
        })
    }

    /// The wall it edits.
    pub fn wall(&self) -> &str {
        match self {
            Op::Move { wall, .. }
            | Op::Thickness { wall, .. }
            | Op::Height { wall, .. }
            | Op::Remove { wall }
            | Op::Split { wall, .. }
            | Op::Align { wall, .. } => wall,
        }
    }
}

/// Reads an edit file: one operation a line (`move W3:0.30`, `--remove W7`), blank lines and
/// lines starting with `#` skipped.
///
/// ```
/// let ops = spacewise_edit::parse_ops("# widen the hall\nmove W3:0.3\n\n--remove W7\n").unwrap();
/// assert_eq!(ops.len(), 2);
/// assert_eq!(ops[1].to_string(), "--remove W7");
/// ```
pub fn parse_ops(text: &str) -> Result<Vec<Op>, EditError> {
    let mut out = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let t = line.trim();
        if t.is_empty() || t.starts_with('#') {
            continue;
        }
        let (name, arg) = t
            .split_once(|c: char| c.is_whitespace() || c == '=')
            .unwrap_or((t, ""));
        out.push(Op::parse(name, arg).map_err(|reason| EditError::Parse {
            line: k + 1,
            text: t.to_string(),
            reason,
        })?);
    }
    Ok(out)
}

/// An edited model, its topology and what the edit did besides (openings removed with their
/// wall, ...).
#[derive(Debug, Clone)]
pub struct Edited {
    pub model: Model,
    pub topology: Topology,
    pub notes: Vec<String>,
    /// Invariants the given model already broke (kept as they were, not introduced).
    pub given: Vec<Violation>,
}

/// Applies `ops` in order to `m` and derives the rest again after each; `tol` (m) is how far
/// a room edge may be from a face, or a wall end from an axis, to be tied to it (see
/// [`Topology::derive`]). Fails on the first operation that names an unknown wall, cannot be
/// done, or would break an invariant the model kept: nothing is changed then.
///
/// ```
/// use spacewise_edit::{apply, Op};
/// use spacewise_model::{Label, Model, Space, Wall, WallKind};
/// // Two rooms of 2 m × 3 m either side of an interior wall at x = 2 (walls 0.2 m thick).
/// let wall = |id: &str, a: [f64; 2], b: [f64; 2], kind| Wall { id: id.into(), axis: [a, b],
///     thickness: 0.2, height: 2.7, base_elevation: 0.0, kind, spaces: vec![], evidence: None, storey: None };
/// let mut m = Model::default();
/// m.walls = vec![wall("W1", [0.0, 0.0], [4.0, 0.0], WallKind::Exterior), wall("W2", [4.0, 0.0], [4.0, 3.0], WallKind::Exterior),
///     wall("W3", [4.0, 3.0], [0.0, 3.0], WallKind::Exterior), wall("W4", [0.0, 3.0], [0.0, 0.0], WallKind::Exterior),
///     wall("W5", [2.0, 0.0], [2.0, 3.0], WallKind::Interior)];
/// m.spaces = vec![Space::new("S1", Label::Int(1), vec![[0.1, 0.1], [1.9, 0.1], [1.9, 2.9], [0.1, 2.9]], 0.0, 2.7),
///     Space::new("S2", Label::Int(2), vec![[2.1, 0.1], [3.9, 0.1], [3.9, 2.9], [2.1, 2.9]], 0.0, 2.7)];
/// // W5 runs up (+y): its left is -x, so moving it by 0.3 shrinks S1.
/// let e = apply(&m, &[Op::Move { wall: "W5".into(), by: 0.3 }], 0.01).unwrap();
/// assert!((e.model.spaces[0].area - (1.5 * 2.8)).abs() < 1e-9);
/// assert!((e.model.spaces[1].area - (2.1 * 2.8)).abs() < 1e-9);
/// // Moving it 2 m would push S1 inside out.
/// assert!(apply(&m, &[Op::Move { wall: "W5".into(), by: 2.0 }], 0.01).is_err());
/// ```
pub fn apply(m: &Model, ops: &[Op], tol: f64) -> Result<Edited, EditError> {
    let topology = Topology::derive(m, tol);
    let given = violations(m, &topology);
    let mut e = Edited {
        model: m.clone(),
        topology,
        notes: Vec::new(),
        given,
    };
    for op in ops {
        let refused = |reason: String| EditError::Refused {
            op: op.to_string(),
            reason,
        };
        let (model, topology) = (e.model.clone(), e.topology.clone());
        step(&mut e, op, tol).map_err(refused)?;
        // Only what the operation touched can break an invariant the model kept.
        let touched = Touched::between(&model, &topology, &e.model, &e.topology);
        let known: BTreeSet<&str> = e.given.iter().map(|v| v.key.as_str()).collect();
        if let Some(v) = violations_in(&e.model, &e.topology, Some(&touched))
            .into_iter()
            .find(|v| !known.contains(v.key.as_str()))
        {
            return Err(refused(v.message));
        }
    }
    Ok(e)
}

/// Each opening's centre in the plan, to keep it where it is (or move it with its wall).
pub(crate) fn opening_centres(m: &Model) -> BTreeMap<String, P> {
    let mut out = BTreeMap::new();
    let walls: BTreeMap<&str, &spacewise_model::Wall> =
        m.walls.iter().map(|w| (w.id.as_str(), w)).collect();
    for o in &m.openings {
        if let Some(l) = walls.get(o.wall.as_str()).and_then(|w| axis_line(w)) {
            out.insert(o.id.clone(), l.at(o.offset));
        }
    }
    out
}

fn wall_index(m: &Model, id: &str) -> Result<usize, String> {
    m.walls
        .iter()
        .position(|w| w.id == id)
        .ok_or_else(|| format!("no wall {id:?} in the model"))
}

fn positive(what: &str, v: f64) -> Result<(), String> {
    if v.is_finite() && v > 0.0 && v <= MAX_SIZE {
        Ok(())
    } else {
        Err(format!("a {what} must be above 0 and at most 10000 m"))
    }
}

/// One operation on `e` (the invariants are checked by [`apply`]).
pub(crate) fn step(e: &mut Edited, op: &Op, tol: f64) -> Result<(), String> {
    let mut centres = opening_centres(&e.model);
    let k = wall_index(&e.model, op.wall())?;
    match op {
        Op::Remove { wall } => remove(e, wall, tol)?,
        Op::Split { at, .. } => split(e, k, *at, &centres)?,
        _ => {}
    }
    let before = e.model.clone();
    let m = &mut e.model;
    match op {
        Op::Move { wall, by } => {
            let n = left(axis_line(&m.walls[k]).ok_or("the wall has no length")?.d);
            let d = [n[0] * by, n[1] * by];
            shift_wall(m, k, d, &mut centres, wall);
        }
        Op::Thickness { value, .. } => {
            positive("thickness", *value)?;
            m.walls[k].thickness = *value;
        }
        Op::Height { value, .. } => {
            positive("height", *value)?;
            m.walls[k].height = *value;
        }
        Op::Align { wall, onto } => {
            let j = wall_index(m, onto)?;
            let a = axis_line(&m.walls[k]).ok_or("the wall has no length")?;
            let mut b = axis_line(&m.walls[j]).ok_or("the wall it aligns onto has no length")?;
            if j == k {
                return Err("a wall cannot be aligned onto itself".into());
            }
            if crate::line::cross(a.d, b.d).abs() > (10f64).to_radians().sin() {
                return Err(format!("{wall} and {onto} are not parallel (within 10°)"));
            }
            if dot(a.d, b.d) < 0.0 {
                b.d = [-b.d[0], -b.d[1]];
            }
            set_line(m, k, &b, &mut centres);
        }
        Op::Remove { .. } | Op::Split { .. } => {}
    }
    rederive(&before, m, &e.topology, &centres, &[])?;
    Ok(())
}

/// Moves wall `k` (and its openings) by the vector `d`.
pub(crate) fn shift_wall(
    m: &mut Model,
    k: usize,
    d: P,
    centres: &mut BTreeMap<String, P>,
    id: &str,
) {
    for p in &mut m.walls[k].axis {
        *p = [p[0] + d[0], p[1] + d[1]];
    }
    for o in m.openings.iter().filter(|o| o.wall == id) {
        if let Some(c) = centres.get_mut(&o.id) {
            *c = [c[0] + d[0], c[1] + d[1]];
        }
    }
}

/// Puts wall `k`'s axis (and its openings) onto `line`, its ends projected (the line's
/// direction is the wall's).
pub(crate) fn set_line(m: &mut Model, k: usize, line: &Line, centres: &mut BTreeMap<String, P>) {
    let id = m.walls[k].id.clone();
    for p in &mut m.walls[k].axis {
        *p = line.project(*p);
    }
    for o in m.openings.iter().filter(|o| o.wall == id) {
        if let Some(c) = centres.get_mut(&o.id) {
            *c = line.project(*c);
        }
    }
}

/// Derives everything from the walls of `m` (their lines, thickness and height changed from
/// `before`'s, whose room polygons are the ones the topology describes).
pub(crate) fn rederive(
    before: &Model,
    m: &mut Model,
    t: &Topology,
    centres: &BTreeMap<String, P>,
    force: &[&str],
) -> Result<(), String> {
    // The walls whose line or thickness changed (and those in `force`): only their ends,
    // their junctions and the room corners on their faces are derived again (the rest keeps
    // its digits, and a measured room stays as measured where its walls did not move).
    let was: BTreeMap<&str, &spacewise_model::Wall> =
        before.walls.iter().map(|w| (w.id.as_str(), w)).collect();
    let changed: BTreeSet<String> = m
        .walls
        .iter()
        .filter(|w| {
            match was
                .get(w.id.as_str())
                .filter(|_| !force.contains(&w.id.as_str()))
            {
                None => true,
                Some(b) => {
                    w.thickness != b.thickness
                        || match (axis_line(w), axis_line(b)) {
                            (Some(l), Some(o)) => {
                                l.offset(o.p).abs() > 1e-12
                                    || crate::line::cross(l.d, o.d).abs() > 1e-12
                            }
                            _ => true,
                        }
                }
            }
        })
        .map(|w| w.id.clone())
        .collect();
    // Wall ends at their junctions, all from the lines before any end moves.
    let index: BTreeMap<&str, usize> = m
        .walls
        .iter()
        .enumerate()
        .map(|(k, w)| (w.id.as_str(), k))
        .collect();
    let lines: Vec<Option<Line>> = m.walls.iter().map(axis_line).collect();
    let mut ends = Vec::new();
    for j in t
        .junctions
        .iter()
        .filter(|j| changed.contains(&j.wall) || changed.contains(&j.on))
    {
        let (Some(&a), Some(&b)) = (index.get(j.wall.as_str()), index.get(j.on.as_str())) else {
            continue;
        };
        if let (Some(la), Some(lb)) = (lines[a], lines[b]) {
            if let Some(x) = la.meet(&lb) {
                ends.push((a, j.end, x));
            }
        }
    }
    for (a, end, x) in ends {
        m.walls[a].axis[end] = x;
    }
    for (k, w) in m.walls.iter().enumerate() {
        let ok = match (axis_line(w), lines[k]) {
            (Some(now), Some(was)) => dot(now.d, was.d) > 0.0,
            _ => false,
        };
        if !ok {
            return Err(format!(
                "wall {} would lose its length or turn round at its junctions",
                w.id
            ));
        }
    }
    // Rooms from the faces of their walls.
    let walls: BTreeMap<&str, &spacewise_model::Wall> =
        m.walls.iter().map(|w| (w.id.as_str(), w)).collect();
    let mut polys = Vec::with_capacity(m.spaces.len());
    for s in &before.spaces {
        let Some(refs) = t.edges.get(&s.id).filter(|r| r.len() == s.polygon.len()) else {
            polys.push(s.polygon.clone());
            continue;
        };
        let old = &s.polygon;
        let n = old.len();
        let line_of = |i: usize| -> Option<Line> {
            refs[i]
                .as_ref()
                .and_then(|r| {
                    walls
                        .get(r.wall.as_str())
                        .and_then(|w| face_line(w, r.side))
                })
                .or_else(|| Line::through(old[i], old[(i + 1) % n]))
        };
        // A corner is derived again when a face it is on moved.
        let stays = |i: usize| -> bool {
            [(i + n - 1) % n, i]
                .iter()
                .all(|&e| refs[e].as_ref().is_none_or(|r| !changed.contains(&r.wall)))
        };
        let mut poly = Vec::with_capacity(n);
        for (i, &corner) in old.iter().enumerate() {
            if stays(i) {
                poly.push(corner);
                continue;
            }
            let prev = line_of((i + n - 1) % n);
            let next = line_of(i);
            let p = match (prev, next) {
                (Some(a), Some(b)) => match a.meet(&b) {
                    Some(x) => x,
                    None if a.offset(b.p).abs() < 1e-6 => b.project(corner),
                    None => {
                        return Err(format!(
                            "room {}'s corner {i} joins two parallel faces that would part",
                            s.id
                        ))
                    }
                },
                (Some(a), None) | (None, Some(a)) => a.project(corner),
                (None, None) => corner,
            };
            poly.push(p);
        }
        for i in 0..n {
            let j = (i + 1) % n;
            let was = [old[j][0] - old[i][0], old[j][1] - old[i][1]];
            let now = [poly[j][0] - poly[i][0], poly[j][1] - poly[i][1]];
            if dot(was, was) > 1e-12 && dot(was, now) <= 1e-9 {
                return Err(format!("room {} would be inverted (edge {i})", s.id));
            }
        }
        polys.push(poly);
    }
    for (s, p) in m.spaces.iter_mut().zip(polys) {
        if s.polygon != p {
            s.area = geom::area(&p).abs();
            s.polygon = p;
        }
    }
    // Openings where they were along their (moved) walls.
    let openings: BTreeMap<&str, &spacewise_model::Opening> =
        before.openings.iter().map(|o| (o.id.as_str(), o)).collect();
    let start_was = |id: &str| was.get(id).map(|w| w.axis[0]);
    let start_now = |id: &str| walls.get(id).map(|w| w.axis[0]);
    let redo: BTreeSet<String> = m
        .openings
        .iter()
        .filter(|o| {
            let was = openings.get(o.id.as_str());
            changed.contains(&o.wall)
                || was.is_none_or(|b| b.wall != o.wall)
                || start_was(&o.wall) != start_now(&o.wall)
        })
        .map(|o| o.id.clone())
        .collect();
    for o in m.openings.iter_mut().filter(|o| redo.contains(&o.id)) {
        if let (Some(c), Some(l)) = (
            centres.get(&o.id),
            walls.get(o.wall.as_str()).and_then(|w| axis_line(w)),
        ) {
            o.offset = l.along(*c);
        }
    }
    if !before.connectivity.is_empty() || !m.connectivity.is_empty() {
        m.connectivity = m.derive_connectivity();
    }
    Ok(())
}

/// A wall id not used yet: `W` and the next number.
fn new_wall_id(m: &Model) -> String {
    let n = m
        .walls
        .iter()
        .filter_map(|w| w.id.strip_prefix('W').and_then(|d| d.parse::<u64>().ok()))
        .max()
        .unwrap_or(0);
    let mut k = n.saturating_add(1);
    while m.walls.iter().any(|w| w.id == format!("W{k}")) {
        k = k.wrapping_add(1);
    }
    format!("W{k}")
}

/// The ids of the spaces with an edge on `wall`, in the model's order.
fn spaces_on(m: &Model, t: &Topology, wall: &str) -> Vec<String> {
    let on: BTreeSet<String> = t.spaces_of(wall).into_iter().map(|s| s.0).collect();
    m.spaces
        .iter()
        .filter(|s| on.contains(&s.id))
        .map(|s| s.id.clone())
        .collect()
}

/// Splits wall `k` at `at` from `axis[0]`: the second piece gets a new id, with the openings,
/// junctions and room edges beyond the point (a room edge across it is cut in two).
fn split(e: &mut Edited, k: usize, at: f64, centres: &BTreeMap<String, P>) -> Result<(), String> {
    let m = &mut e.model;
    let w = m.walls[k].clone();
    let line = axis_line(&w).ok_or("the wall has no length")?;
    let len = w.length();
    if !(at > 0.01 && at < len - 0.01) {
        return Err(format!(
            "{} is {len:.3} m long: a split is between 0.01 m from either end",
            w.id
        ));
    }
    let x = line.at(at);
    let id = new_wall_id(m);
    for o in m.openings.iter_mut().filter(|o| o.wall == w.id) {
        let u = centres.get(&o.id).map_or(o.offset, |c| line.along(*c));
        if u - o.width / 2.0 >= at - 1e-9 {
            o.wall = id.clone();
            o.offset = u - at;
        } else if u + o.width / 2.0 > at + 1e-9 {
            return Err(format!("opening {} spans the split point", o.id));
        }
    }
    let mut second = w.clone();
    second.id = id.clone();
    second.axis = [x, w.axis[1]];
    m.walls[k].axis[1] = x;
    m.walls.push(second);
    let t = &mut e.topology;
    for j in &mut t.junctions {
        if j.wall == w.id && j.end == 1 {
            j.wall = id.clone();
        }
    }
    let mut moved = Vec::new();
    for j in &mut t.junctions {
        if j.on == w.id {
            if let Some(o) = m.wall(&j.wall) {
                if line.along(o.axis[j.end]) > at + 1e-9 {
                    moved.push((j.wall.clone(), j.end));
                }
            }
        }
    }
    for j in &mut t.junctions {
        if moved.contains(&(j.wall.clone(), j.end)) {
            j.on = id.clone();
        }
    }
    for s in &mut m.spaces {
        let Some(refs) = t.edges.get_mut(&s.id) else {
            continue;
        };
        let mut i = 0;
        while i < refs.len() && refs.len() == s.polygon.len() {
            let n = s.polygon.len();
            if let Some(r) = refs[i].clone().filter(|r| r.wall == w.id) {
                let (p, q) = (s.polygon[i], s.polygon[(i + 1) % n]);
                let (up, uq) = (line.along(p), line.along(q));
                if up.min(uq) < at - 1e-6 && up.max(uq) > at + 1e-6 {
                    let face = face_line(&w, r.side).ok_or("the wall has no length")?;
                    s.polygon.insert(i + 1, face.at(at));
                    let second = edge_ref(&id, r.side);
                    if up < uq {
                        refs.insert(i + 1, Some(second));
                    } else {
                        refs[i] = Some(second);
                        refs.insert(i + 1, Some(r));
                    }
                    i += 1;
                } else if up.min(uq) >= at - 1e-6 {
                    refs[i] = Some(edge_ref(&id, r.side));
                }
            }
            i += 1;
        }
    }
    let first = spaces_on(m, t, &w.id);
    let next = spaces_on(m, t, &id);
    m.walls[k].spaces = first;
    if let Some(w2) = m.walls.last_mut() {
        w2.spaces = next;
    }
    e.notes.push(format!(
        "{} split at {at} m: {id} is its second piece",
        w.id
    ));
    Ok(())
}

fn edge_ref(wall: &str, side: Side) -> EdgeRef {
    EdgeRef {
        wall: wall.to_string(),
        side,
    }
}

/// Removes an interior wall with one room on each side: the two rooms and the strip of wall
/// between them become one room (the first's id and label), the wall's openings go with it.
fn remove(e: &mut Edited, wall: &str, tol: f64) -> Result<(), String> {
    let m = &mut e.model;
    let t = &mut e.topology;
    let w = m.wall(wall).ok_or("no such wall")?.clone();
    if w.kind == spacewise_model::WallKind::Exterior {
        return Err(format!(
            "{wall} is an exterior wall: removing it would open the building"
        ));
    }
    let sides = t.spaces_of(wall);
    let ids = spaces_on(m, t, wall);
    let left_n = sides.iter().filter(|s| s.1 == Side::Left).count();
    if sides.len() != 2 || left_n != 1 {
        return Err(format!(
            "{wall} bounds {} space(s) ({}): remove needs exactly one on each side; split it first",
            ids.len(),
            ids.join(", ")
        ));
    }
    let (ia, ib) = (
        m.spaces
            .iter()
            .position(|s| s.id == ids[0])
            .ok_or("no space")?,
        m.spaces
            .iter()
            .position(|s| s.id == ids[1])
            .ok_or("no space")?,
    );
    let line = axis_line(&w).ok_or("the wall has no length")?;
    let range = |i: usize| -> (f64, f64) {
        let s = &m.spaces[i];
        let refs = &t.edges[&s.id];
        let n = s.polygon.len();
        let mut r = (f64::INFINITY, f64::NEG_INFINITY);
        for (k, e) in refs.iter().enumerate().take(n) {
            if e.as_ref().is_some_and(|e| e.wall == wall) {
                for p in [s.polygon[k], s.polygon[(k + 1) % n]] {
                    let u = line.along(p);
                    r = (r.0.min(u), r.1.max(u));
                }
            }
        }
        r
    };
    let (ra, rb) = (range(ia), range(ib));
    let (u0, u1) = (ra.0.max(rb.0), ra.1.min(rb.1));
    if u1 - u0 < 0.01 {
        return Err(format!(
            "the rooms either side of {wall} do not face each other"
        ));
    }
    let (l, r) = (
        face_line(&w, Side::Left).ok_or("no length")?,
        face_line(&w, Side::Right).ok_or("no length")?,
    );
    // Grown 1 mm into each room, so that rooms a file's rounding keeps off the face still
    // join it.
    let (r, l) = (r.shifted(-1e-3), l.shifted(1e-3));
    let strip = geom::ccw(vec![r.at(u0), r.at(u1), l.at(u1), l.at(u0)]);
    let union = gpoly(&m.spaces[ia].polygon)
        .union(&gpoly(&strip))
        .union(&geo::MultiPolygon::new(vec![gpoly(&m.spaces[ib].polygon)]));
    let [one] = union.0.as_slice() else {
        return Err(format!(
            "the rooms either side of {wall} would not make one room"
        ));
    };
    if !one.interiors().is_empty() {
        return Err(format!("removing {wall} would leave a room with a hole"));
    }
    let mut poly: Vec<P> = one.exterior().coords().map(|c| [c.x, c.y]).collect();
    poly.pop();
    let poly = geom::ccw(simplify(poly));
    let (a, b) = (m.spaces[ia].clone(), m.spaces[ib].clone());
    let area = geom::area(&poly).abs();
    let merged = &mut m.spaces[ia];
    merged.reliability = if a.area + b.area > 0.0 {
        (a.reliability * a.area + b.reliability * b.area) / (a.area + b.area)
    } else {
        a.reliability
    };
    merged.polygon = poly;
    merged.area = area;
    merged.height = a.height.max(b.height);
    m.spaces.remove(ib);
    let gone: Vec<String> = m
        .openings
        .iter()
        .filter(|o| o.wall == wall)
        .map(|o| o.id.clone())
        .collect();
    m.openings.retain(|o| o.wall != wall);
    for o in &mut m.openings {
        rename(&mut o.spaces, &b.id, &a.id);
    }
    m.walls.retain(|x| x.id != wall);
    for x in &mut m.walls {
        rename(&mut x.spaces, &b.id, &a.id);
    }
    let (la, lb) = (a.source_label.clone(), b.source_label.clone());
    let mut adjacency: Vec<[Label; 2]> = Vec::new();
    for [p, q] in &m.adjacency {
        let f = |x: &Label| if *x == lb { la.clone() } else { x.clone() };
        let pair = [f(p), f(q)];
        let dup = adjacency
            .iter()
            .any(|[x, y]| (*x == pair[0] && *y == pair[1]) || (*x == pair[1] && *y == pair[0]));
        if pair[0] != pair[1] && !dup {
            adjacency.push(pair);
        }
    }
    m.adjacency = adjacency;
    t.edges.remove(&b.id);
    let refs = space_edges(m, &m.spaces[ia].polygon, a.storey.as_deref(), tol);
    t.edges.insert(a.id.clone(), refs);
    t.junctions.retain(|j| j.wall != wall && j.on != wall);
    e.notes.push(format!(
        "{wall} removed: {} and {} are one room {}{}",
        a.id,
        b.id,
        a.id,
        if gone.is_empty() {
            String::new()
        } else {
            format!(" (its openings {} removed with it)", gone.join(", "))
        }
    ));
    Ok(())
}

/// Replaces `from` by `to` in a list of ids, once.
fn rename(ids: &mut Vec<String>, from: &str, to: &str) {
    for x in ids.iter_mut() {
        if x == from {
            *x = to.to_string();
        }
    }
    let mut seen = BTreeSet::new();
    ids.retain(|x| seen.insert(x.clone()));
}

/// A polygon without repeated vertices and without vertices on a straight line between their
/// neighbours (within 0.2 mm, twice a file's rounding).
fn simplify(mut poly: Vec<P>) -> Vec<P> {
    loop {
        let n = poly.len();
        if n < 4 {
            return poly;
        }
        let drop = (0..n).find(|&i| {
            let (a, b, c) = (poly[(i + n - 1) % n], poly[i], poly[(i + 1) % n]);
            match Line::through(a, c) {
                Some(l) => l.offset(b).abs() < 2e-4 && l.along(b) > -2e-4,
                None => true,
            }
        });
        match drop {
            Some(i) => {
                poly.remove(i);
            }
            None => return poly,
        }
    }
}
