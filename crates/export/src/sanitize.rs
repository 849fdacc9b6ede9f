//! Models made fit to write: every writer (`model.json`, IFC, glTF, SVG) goes through
//! [`sanitize`], so that no file holds a NaN, an infinity or a `null`, and no element is one a
//! reader would reject.
//!
//! What is dropped or repaired, each with a line in [`Sanitized::repairs`]:
//!
//! - **Walls** are dropped when a number of theirs is not finite, their axis or base lies beyond
//!   [`MAX_COORDINATE`], their axis is shorter than [`MIN_SIZE`], their thickness or height is
//!   below [`MIN_SIZE`] or above [`MAX_SIZE`], or their id repeats an earlier wall's. A wall's
//!   list of spaces loses repeated ids and the ids of spaces dropped here; non-finite evidence is
//!   dropped.
//! - **Spaces** are dropped when a coordinate or their elevation is not finite or beyond
//!   [`MAX_COORDINATE`], when their id repeats, or when their polygon, once repeated vertices and
//!   spikes (an edge that turns straight back) are taken out, has fewer than three vertices, an
//!   area below [`MIN_SIZE`]², or crosses itself. A clockwise polygon is turned round; an area
//!   that does not match the polygon is recomputed; a height that is not positive (a storey whose
//!   ceiling was not seen) is taken from the tallest wall bounding the space, and the space is
//!   dropped when no wall does; a reliability that is not a number becomes 0.
//! - **Openings** are dropped when their wall is not in the model, a number is not finite, their
//!   width or height is below [`MIN_SIZE`], they do not fit inside their wall, or their id
//!   repeats. **Connections** and **adjacency** pairs that name what was dropped go with it.
//!
//! A model that needs none of this comes back unchanged (and its files byte for byte as before).

use spacewise_model::geom::{self, crosses_itself};
use spacewise_model::{Label, Model, ModelError, Space, Wall};
use std::collections::{BTreeMap, BTreeSet};

/// Walls, polygon edges and openings shorter than this (m) are degenerate.
pub const MIN_SIZE: f64 = 1e-3;
/// Thicknesses, heights and spans beyond this (m) are not a building's (the model's own bound,
/// so that a sanitized model always passes [`Model::validate`]).
pub const MAX_SIZE: f64 = spacewise_model::MAX_SIZE;
/// Coordinates beyond this (m) from the origin are in no projected CRS.
pub const MAX_COORDINATE: f64 = 1e8;
/// Vertices closer than this (m, the IFC context's precision) are one vertex.
const SAME_POINT: f64 = 1e-5;
/// An opening may stand out of its wall by this much (m: `model.json` rounds to 0.1 mm, so an
/// opening that ends at its wall's end may come back a few hundredths of a millimetre past it);
/// it is trimmed to the wall.
const OVERHANG: f64 = 1e-3;
/// Polygons with more vertices than this are not checked for crossings edge against edge
/// (quadratic) and are dropped.
const MAX_VERTICES: usize = 20_000;

/// A model fit to write and what was changed to make it so.
#[derive(Debug, Clone, PartialEq)]
pub struct Sanitized {
    pub model: Model,
    /// One line per element dropped or repaired (`wall W3: dropped: its height is 0 m`).
    pub repairs: Vec<String>,
}

/// A model as the writers write it ([`written`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Written {
    /// The sanitized model as its `model.json` holds it (numbers rounded to 0.1 mm), so that
    /// every file written from it agrees with `model.json` to the digit.
    pub model: Model,
    /// Its `model.json`.
    pub json: String,
    /// The sanitizer's lines ([`Sanitized::repairs`]), to be reported as warnings.
    pub repairs: Vec<String>,
}

/// The model every output is written from: sanitized, as `model.json`, and read back from it
/// (what `spacewise reconstruct` and `edit` write, and what the Python package's `reconstruct`
/// returns). Fails only if the sanitized model does not read back (its error), which would be a
/// bug.
///
/// ```
/// use spacewise_model::{Model, Wall};
/// let mut m = Model::default();
/// m.walls.push(Wall { id: "W1".into(), axis: [[0.0, 0.0], [4.000_04, 0.0]], thickness: 0.2,
///     height: 2.7, base_elevation: 0.0, kind: Default::default(), spaces: vec![], evidence: None, storey: None });
/// let w = spacewise_export::sanitize::written(&m).unwrap();
/// assert_eq!(w.model.walls[0].axis[1][0], 4.0, "rounded as model.json has it");
/// assert_eq!(w.json, w.model.to_json());
/// ```
pub fn written(m: &Model) -> Result<Written, ModelError> {
    let clean = sanitize(m);
    let json = clean.model.to_json();
    let model = Model::from_json(&json)?;
    Ok(Written {
        model,
        json,
        repairs: clean.repairs,
    })
}

/// The model with every degenerate element dropped or repaired (see the module documentation).
///
/// ```
/// use spacewise_model::{Label, Model, ModelError, Space, Wall};
/// let mut m = Model::default();
/// m.spaces.push(Space::new("S1", Label::Int(1), vec![[0.0, 0.0], [4.0, 0.0], [4.0, 3.0], [0.0, 3.0]], 0.0, 0.0));
/// m.walls.push(Wall { id: "W1".into(), axis: [[0.0, 0.0], [4.0, 0.0]], thickness: 0.2, height: 2.6,
///     base_elevation: 0.0, kind: Default::default(), spaces: vec!["S1".into()], evidence: None, storey: None });
/// m.walls.push(Wall { id: "W2".into(), axis: [[4.0, 0.0], [4.0, 0.0]], thickness: 0.2, height: f64::NAN,
///     base_elevation: 0.0, kind: Default::default(), spaces: vec![], evidence: None, storey: None });
/// let s = spacewise_export::sanitize::sanitize(&m);
/// assert_eq!(s.model.walls.len(), 1);
/// assert_eq!(s.model.spaces[0].height, 2.6);
/// assert_eq!(s.repairs.len(), 2);
/// ```
pub fn sanitize(m: &Model) -> Sanitized {
    let mut repairs = Vec::new();
    let mut out = m.clone();

    let mut ids = BTreeSet::new();
    out.walls.retain(|w| match wall_fault(w, &mut ids) {
        Some(why) => {
            repairs.push(format!("wall {}: dropped: {why}", w.id));
            false
        }
        None => true,
    });
    for w in &mut out.walls {
        if w.evidence
            .as_ref()
            .is_some_and(|e| !(e.residual.is_finite() && (0.0..=MAX_SIZE).contains(&e.residual)))
        {
            w.evidence = None;
            repairs.push(format!(
                "wall {}: its evidence had a residual that is not a number; left out",
                w.id
            ));
        }
    }

    let mut ids = BTreeSet::new();
    let mut dropped_labels: Vec<Label> = Vec::new();
    let walls = out.walls.clone();
    out.spaces
        .retain_mut(|s| match repair_space(s, &walls, &mut ids, &mut repairs) {
            Ok(()) => true,
            Err(why) => {
                repairs.push(format!("space {}: dropped: {why}", s.id));
                dropped_labels.push(s.source_label.clone());
                false
            }
        });
    let spaces: BTreeSet<String> = out.spaces.iter().map(|s| s.id.clone()).collect();
    let known: BTreeSet<String> = m.spaces.iter().map(|s| s.id.clone()).collect();
    // Ids of spaces dropped here; references to spaces the model never had are left as they are.
    let gone = |id: &String| known.contains(id) && !spaces.contains(id);
    for w in &mut out.walls {
        prune(
            &mut w.spaces,
            &gone,
            &format!("wall {}", w.id),
            &mut repairs,
        );
    }
    // A label of a dropped space that no kept space shares leaves the adjacency.
    dropped_labels.retain(|l| !out.spaces.iter().any(|s| &s.source_label == l));
    let before = out.adjacency.len();
    out.adjacency
        .retain(|[a, b]| !dropped_labels.contains(a) && !dropped_labels.contains(b));
    if out.adjacency.len() != before {
        repairs.push(format!(
            "adjacency: {} pairs named dropped spaces; left out",
            before - out.adjacency.len()
        ));
    }

    let mut ids = BTreeSet::new();
    // Wall ids are unique by now; a map keeps this O(n log n) on large models.
    let wall_of: BTreeMap<&str, &Wall> = out.walls.iter().map(|w| (w.id.as_str(), w)).collect();
    out.openings.retain(|o| {
        let fault = match wall_of.get(o.wall.as_str()) {
            None => Some(format!("its wall {} is not in the model", o.wall)),
            Some(w) => opening_fault(o, w, &mut ids),
        };
        match fault {
            Some(why) => {
                repairs.push(format!("opening {}: dropped: {why}", o.id));
                false
            }
            None => true,
        }
    });
    for o in &mut out.openings {
        if let Some(w) = wall_of.get(o.wall.as_str()) {
            let (l, h) = (w.length(), w.height);
            let (a0, a1) = (
                (o.offset - o.width / 2.0).max(0.0),
                (o.offset + o.width / 2.0).min(l),
            );
            let top = (o.sill + o.height).min(h);
            if a1 - a0 < o.width - 1e-9 || top < o.sill + o.height - 1e-9 {
                repairs.push(format!(
                    "opening {}: stood out of wall {} by less than {OVERHANG} m; trimmed to it",
                    o.id, w.id
                ));
                o.offset = (a0 + a1) / 2.0;
                o.width = a1 - a0;
                o.height = top - o.sill.max(0.0);
            }
        }
        if o.sill < 0.0 {
            repairs.push(format!(
                "opening {}: its sill {} m was below its wall's foot; set to 0",
                o.id, o.sill
            ));
            o.sill = 0.0;
        }
        if o.evidence
            .as_ref()
            .is_some_and(|e| !(0.0..=1.0).contains(&e.empty_share))
        {
            o.evidence = None;
            repairs.push(format!(
                "opening {}: its evidence had an empty share that is not a share; left out",
                o.id
            ));
        }
        prune(
            &mut o.spaces,
            &gone,
            &format!("opening {}", o.id),
            &mut repairs,
        );
    }
    let openings: BTreeSet<&str> = out.openings.iter().map(|o| o.id.as_str()).collect();
    let before = out.connectivity.len();
    out.connectivity.retain_mut(|c| {
        c.spaces.retain(|id| !gone(id));
        openings.contains(c.door.as_str()) && !c.spaces.is_empty()
    });
    if out.connectivity.len() != before {
        repairs.push(format!(
            "connectivity: {} doors named dropped openings or spaces; left out",
            before - out.connectivity.len()
        ));
    }
    storeys_and_slabs(&mut out, &mut repairs);
    Sanitized {
        model: out,
        repairs,
    }
}

/// Storeys with an elevation or height that is not a size dropped, the rest ordered by
/// elevation and numbered 0, 1, ..., a repeated name dropped; elements naming no storey of
/// the model name none; slabs dropped when their storey, outline or thickness cannot be.
fn storeys_and_slabs(out: &mut Model, repairs: &mut Vec<String>) {
    let mut names = BTreeSet::new();
    out.storeys.retain(|s| {
        let why = if !(s.elevation.is_finite() && s.elevation.abs() <= MAX_COORDINATE) {
            Some("its elevation is not a number".to_string())
        } else if !(s.height.is_finite() && (0.0..=MAX_SIZE).contains(&s.height)) {
            Some(format!("its height is {} m", s.height))
        } else if !names.insert(s.name.clone()) {
            Some("a second storey of that name".to_string())
        } else {
            None
        };
        if let Some(why) = &why {
            repairs.push(format!("storey {:?}: dropped: {why}", s.name));
        }
        why.is_none()
    });
    let before: Vec<String> = out.storeys.iter().map(|s| s.name.clone()).collect();
    out.storeys.sort_by(|a, b| {
        a.elevation
            .total_cmp(&b.elevation)
            .then(a.index.cmp(&b.index))
    });
    let after: Vec<String> = out.storeys.iter().map(|s| s.name.clone()).collect();
    let renumbered = out.storeys.iter().enumerate().any(|(k, s)| s.index != k);
    if before != after || renumbered {
        repairs.push("storeys: put in order of elevation and numbered 0, 1, ...".into());
    }
    for (k, s) in out.storeys.iter_mut().enumerate() {
        s.index = k;
    }
    let known: BTreeSet<String> = out.storeys.iter().map(|s| s.name.clone()).collect();
    let mut unknown = 0;
    let mut fix = |st: &mut Option<String>| {
        if st.as_ref().is_some_and(|n| !known.contains(n)) {
            *st = None;
            unknown += 1;
        }
    };
    out.spaces.iter_mut().for_each(|s| fix(&mut s.storey));
    out.walls.iter_mut().for_each(|w| fix(&mut w.storey));
    out.openings.iter_mut().for_each(|o| fix(&mut o.storey));
    if unknown > 0 {
        repairs.push(format!(
            "{unknown} elements named a storey the model does not have; they name none"
        ));
    }
    let mut ids = BTreeSet::new();
    out.slabs.retain_mut(|sl| {
        let poly = simplify(&sl.polygon);
        let why = if !known.contains(&sl.storey) {
            Some(format!("its storey {:?} is not in the model", sl.storey))
        } else if !sl.polygon.iter().all(|&p| finite_point(p)) {
            Some(format!(
                "its outline is not finite or lies beyond {MAX_COORDINATE} m"
            ))
        } else if !(sl.top.is_finite() && sl.top.abs() <= MAX_COORDINATE) {
            Some("its top is not a number".into())
        } else if let Some(why) = bad_size(sl.thickness) {
            Some(format!("its thickness {why}"))
        } else if poly.len() < 3 || area_about_first(&poly).abs() < MIN_SIZE {
            Some("its outline has no area".into())
        } else if crosses_itself(&poly) {
            Some("its outline crosses itself".into())
        } else if !ids.insert(sl.id.clone()) {
            Some(format!("a second slab with id {}", sl.id))
        } else {
            None
        };
        match why {
            Some(why) => {
                repairs.push(format!("slab {}: dropped: {why}", sl.id));
                false
            }
            None => {
                if area_about_first(&poly) < 0.0 {
                    sl.polygon = poly.into_iter().rev().collect();
                } else {
                    sl.polygon = poly;
                }
                true
            }
        }
    });
}

/// Takes repeated ids and those `gone` out of an element's list of spaces.
fn prune(
    spaces: &mut Vec<String>,
    gone: &dyn Fn(&String) -> bool,
    element: &str,
    repairs: &mut Vec<String>,
) {
    let before = spaces.len();
    let mut seen = BTreeSet::new();
    spaces.retain(|id| !gone(id) && seen.insert(id.clone()));
    if spaces.len() != before {
        repairs.push(format!(
            "{element}: its spaces list named dropped or repeated spaces; left out"
        ));
    }
}

fn finite_point(p: [f64; 2]) -> bool {
    p.iter().all(|c| c.is_finite() && c.abs() <= MAX_COORDINATE)
}

fn bad_size(v: f64) -> Option<String> {
    if !v.is_finite() {
        Some("is not a number".into())
    } else if v < MIN_SIZE {
        Some(format!("is {v} m"))
    } else if v > MAX_SIZE {
        Some(format!("is {v} m, more than {MAX_SIZE} m"))
    } else {
        None
    }
}

/// Why a wall cannot be written, if it cannot; `ids` collects the ids seen so far.
fn wall_fault(w: &Wall, ids: &mut BTreeSet<String>) -> Option<String> {
    if !w.axis.iter().all(|&p| finite_point(p)) {
        return Some(format!(
            "its axis is not finite or lies beyond {MAX_COORDINATE} m"
        ));
    }
    if !(w.base_elevation.is_finite() && w.base_elevation.abs() <= MAX_COORDINATE) {
        return Some("its base elevation is not a number".into());
    }
    if w.length() < MIN_SIZE {
        return Some(format!("its axis is {} m long", w.length()));
    }
    if w.length() > MAX_SIZE {
        return Some(format!(
            "its axis is {} m long, more than {MAX_SIZE} m",
            w.length()
        ));
    }
    if let Some(why) = bad_size(w.thickness) {
        return Some(format!("its thickness {why}"));
    }
    if let Some(why) = bad_size(w.height) {
        return Some(format!("its height {why}"));
    }
    if !ids.insert(w.id.clone()) {
        return Some(format!("a second wall with id {}", w.id));
    }
    None
}

/// Repairs a space in place (saying what it did in `repairs`), or says why it must be dropped.
fn repair_space(
    s: &mut Space,
    walls: &[Wall],
    ids: &mut BTreeSet<String>,
    repairs: &mut Vec<String>,
) -> Result<(), String> {
    let mut done = Vec::new();
    repair_space_geometry(s, walls, &mut done)?;
    if !ids.insert(s.id.clone()) {
        return Err(format!("a second space with id {}", s.id));
    }
    repairs.append(&mut done);
    Ok(())
}

fn repair_space_geometry(
    s: &mut Space,
    walls: &[Wall],
    repairs: &mut Vec<String>,
) -> Result<(), String> {
    if !s.polygon.iter().all(|&p| finite_point(p)) {
        return Err(format!(
            "its polygon is not finite or lies beyond {MAX_COORDINATE} m"
        ));
    }
    if !(s.floor_elevation.is_finite() && s.floor_elevation.abs() <= MAX_COORDINATE) {
        return Err("its floor elevation is not a number".into());
    }
    if s.polygon.len() > MAX_VERTICES {
        return Err(format!(
            "its polygon has {} vertices, more than {MAX_VERTICES}",
            s.polygon.len()
        ));
    }
    let mut poly = simplify(&s.polygon);
    let span = |c: usize| {
        let (lo, hi) = poly
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p[c]), hi.max(p[c]))
            });
        hi - lo
    };
    if !poly.is_empty() && span(0).max(span(1)) > MAX_SIZE {
        return Err(format!("its polygon spans more than {MAX_SIZE} m"));
    }
    if poly.len() < 3 {
        return Err("its polygon has fewer than three distinct vertices".into());
    }
    if crosses_itself(&poly) {
        return Err("its polygon crosses itself".into());
    }
    let a = area_about_first(&poly);
    if a.abs() < MIN_SIZE * MIN_SIZE {
        return Err(format!("its polygon is empty (area {} m²)", a.abs()));
    }
    if a < 0.0 {
        poly.reverse();
        repairs.push(format!(
            "space {}: its polygon was clockwise; turned round",
            s.id
        ));
    }
    if poly.len() != s.polygon.len() {
        repairs.push(format!(
            "space {}: {} repeated or spike vertices taken out of its polygon",
            s.id,
            s.polygon.len() - poly.len()
        ));
    }
    s.polygon = poly;
    let a = a.abs();
    if !(s.area.is_finite() && (s.area - a).abs() <= 1e-3 * a.max(1.0)) {
        repairs.push(format!(
            "space {}: its area {} m² did not match its polygon's; set to {a:.4} m²",
            s.id, s.area
        ));
        s.area = a;
    }
    if let Some(why) = bad_size(s.height) {
        let tallest = walls
            .iter()
            .filter(|w| w.spaces.contains(&s.id))
            .map(|w| w.height)
            .fold(f64::NAN, f64::max);
        if !tallest.is_finite() {
            return Err(format!("its height {why} and no wall bounds it"));
        }
        repairs.push(format!(
            "space {}: its height {why}; set to its tallest wall's, {tallest} m",
            s.id
        ));
        s.height = tallest;
    }
    if !s.reliability.is_finite() {
        repairs.push(format!(
            "space {}: its reliability was not a number; set to 0",
            s.id
        ));
        s.reliability = 0.0;
    } else if !(0.0..=1.0).contains(&s.reliability) {
        let r = s.reliability.clamp(0.0, 1.0);
        repairs.push(format!(
            "space {}: its reliability {} is not a share; set to {r}",
            s.id, s.reliability
        ));
        s.reliability = r;
    }
    Ok(())
}

/// Why an opening cannot be written in its wall, if it cannot.
fn opening_fault(
    o: &spacewise_model::Opening,
    w: &Wall,
    ids: &mut BTreeSet<String>,
) -> Option<String> {
    if ![o.offset, o.sill].iter().all(|v| v.is_finite()) {
        return Some("its offset or sill is not a number".into());
    }
    if let Some(why) = bad_size(o.width) {
        return Some(format!("its width {why}"));
    }
    if let Some(why) = bad_size(o.height) {
        return Some(format!("its height {why}"));
    }
    let fits = o.offset - o.width / 2.0 >= -OVERHANG
        && o.offset + o.width / 2.0 <= w.length() + OVERHANG
        && o.sill >= -OVERHANG
        && o.sill + o.height <= w.height + OVERHANG;
    if !fits {
        return Some(format!("it does not fit inside wall {}", w.id));
    }
    if !ids.insert(o.id.clone()) {
        return Some(format!("a second opening with id {}", o.id));
    }
    None
}

/// The polygon without repeated vertices (the closing one included) and without spikes, where
/// an edge turns straight back along the one before.
fn simplify(poly: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut p: Vec<[f64; 2]> = Vec::with_capacity(poly.len());
    for &v in poly {
        if p.last().is_none_or(|&l| geom::dist(l, v) > SAME_POINT) {
            p.push(v);
        }
    }
    loop {
        while p.len() > 1 && geom::dist(p[0], p[p.len() - 1]) <= SAME_POINT {
            p.pop();
        }
        let n = p.len();
        if n < 3 {
            return p;
        }
        let spike = (0..n).find(|&k| {
            let (a, b, c) = (p[(k + n - 1) % n], p[k], p[(k + 1) % n]);
            let (u, v) = ([b[0] - a[0], b[1] - a[1]], [c[0] - b[0], c[1] - b[1]]);
            let cross = u[0] * v[1] - u[1] * v[0];
            let dot = u[0] * v[0] + u[1] * v[1];
            dot < 0.0 && cross.abs() <= SAME_POINT * geom::dist(a, b).max(geom::dist(b, c))
        });
        match spike {
            Some(k) => {
                p.remove(k);
                // Taking a spike out can bring two equal vertices together.
                let mut q: Vec<[f64; 2]> = Vec::with_capacity(p.len());
                for &v in &p {
                    if q.last().is_none_or(|&l| geom::dist(l, v) > SAME_POINT) {
                        q.push(v);
                    }
                }
                p = q;
            }
            None => return p,
        }
    }
}

/// Signed area, computed about the first vertex so that georeferenced coordinates keep their
/// precision.
fn area_about_first(poly: &[[f64; 2]]) -> f64 {
    let o = poly[0];
    let local: Vec<[f64; 2]> = poly.iter().map(|p| [p[0] - o[0], p[1] - o[1]]).collect();
    geom::area(&local)
}

/// Warnings as a person reads them: those about one kind of element that say the same thing
/// of each (`wall W7: dropped: a second wall with id W7`, for thousands of walls) as one line
/// with their count and the first few ids; every other line as it is, in the order first met.
///
/// ```
/// let w: Vec<String> = (1..=5)
///     .map(|k| format!("wall W{k}: dropped: a second wall with id W{k}"))
///     .chain(["storeys: put in order".to_string()])
///     .collect();
/// assert_eq!(
///     spacewise_export::sanitize::summarize(&w),
///     ["5 walls (W1, W2, W3, ...): dropped: a second wall with id W1, W2, ...", "storeys: put in order"]
/// );
/// ```
pub fn summarize(lines: &[String]) -> Vec<String> {
    const KINDS: [&str; 6] = ["wall", "space", "opening", "slab", "storey", "column"];
    const SHOWN: usize = 3;
    // (kind, what is said with the id left out) -> ids, in the order first met.
    let mut groups: Vec<((String, String), Vec<String>)> = Vec::new();
    let mut out: Vec<Option<String>> = Vec::new();
    let mut at: BTreeMap<(String, String), usize> = BTreeMap::new();
    for line in lines {
        let parsed = KINDS.iter().find_map(|k| {
            let rest = line.strip_prefix(k)?.strip_prefix(' ')?;
            let (id, said) = rest.split_once(": ")?;
            (!id.is_empty() && !id.contains(' ')).then(|| (k.to_string(), id, said))
        });
        let Some((kind, id, said)) = parsed else {
            out.push(Some(line.clone()));
            continue;
        };
        let key = (kind, said.replace(id, "\u{0}"));
        match at.get(&key) {
            Some(&g) => groups[g].1.push(id.to_string()),
            None => {
                at.insert(key.clone(), groups.len());
                groups.push((key, vec![id.to_string()]));
                out.push(None);
            }
        }
    }
    let mut g = groups.into_iter();
    out.into_iter()
        .map(|line| {
            line.unwrap_or_else(|| {
                let ((kind, said), ids) = g.next().expect("a group per placeholder");
                if ids.len() == 1 {
                    return format!("{kind} {}: {}", ids[0], said.replace('\u{0}', &ids[0]));
                }
                // Each id once (a model whose walls repeat one id repeats it in every line).
                let mut uniq: Vec<&str> = Vec::new();
                for id in &ids {
                    if !uniq.contains(&id.as_str()) {
                        uniq.push(id);
                    }
                }
                let mut shown: Vec<&str> = uniq.iter().take(SHOWN).copied().collect();
                if uniq.len() > SHOWN {
                    shown.push("...");
                }
                let named = match uniq.as_slice() {
                    [one] => one.to_string(),
                    many => format!("{}, ...", many[..2].join(", ")),
                };
                format!(
                    "{} {kind}s ({}): {}",
                    ids.len(),
                    shown.join(", "),
                    said.replace('\u{0}', &named)
                )
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use spacewise_model::{Opening, OpeningKind, WallKind};

    fn wall(id: &str, a: [f64; 2], b: [f64; 2], height: f64) -> Wall {
        Wall {
            id: id.into(),
            axis: [a, b],
            thickness: 0.2,
            height,
            base_elevation: 0.0,
            kind: WallKind::Exterior,
            spaces: vec!["S1".into()],
            evidence: None,
            storey: None,
        }
    }

    fn square() -> Model {
        let mut m = Model::default();
        m.spaces.push(Space::new(
            "S1",
            Label::Int(1),
            vec![[0.0, 0.0], [4.0, 0.0], [4.0, 3.0], [0.0, 3.0]],
            0.0,
            2.5,
        ));
        m.walls.push(wall("W1", [0.0, 0.0], [4.0, 0.0], 2.5));
        m.walls.push(wall("W2", [4.0, 0.0], [4.0, 3.0], 2.5));
        m.adjacency.push([Label::Int(1), Label::Int(2)]);
        m
    }

    #[test]
    fn a_clean_model_comes_back_unchanged() {
        let m = square();
        let s = sanitize(&m);
        assert_eq!(s.model, m);
        assert!(s.repairs.is_empty(), "{:?}", s.repairs);
    }

    #[test]
    fn degenerate_walls_are_dropped() {
        let mut m = square();
        m.walls.push(wall("W3", [1.0, 1.0], [1.0, 1.0], 2.5));
        m.walls.push(wall("W4", [0.0, 0.0], [0.0, 3.0], 0.0));
        m.walls
            .push(wall("W5", [0.0, 0.0], [0.0, f64::INFINITY], 2.5));
        m.walls.push(wall("W6", [0.0, 0.0], [0.0, 3.0], -1.0));
        m.walls.push(wall("W1", [0.0, 3.0], [4.0, 3.0], 2.5));
        let mut thin = wall("W7", [0.0, 3.0], [4.0, 3.0], 2.5);
        thin.thickness = f64::NAN;
        m.walls.push(thin);
        let s = sanitize(&m);
        let ids: Vec<&str> = s.model.walls.iter().map(|w| w.id.as_str()).collect();
        assert_eq!(ids, ["W1", "W2"]);
        assert_eq!(s.repairs.len(), 6, "{:?}", s.repairs);
        assert!(s.repairs[0].starts_with("wall W3: dropped: its axis is 0 m long"));
        assert!(s.repairs[1].starts_with("wall W4: dropped: its height is 0 m"));
    }

    #[test]
    fn spaces_are_repaired_or_dropped() {
        let mut m = square();
        // Clockwise, with a repeated vertex, a closing vertex and a spike.
        m.spaces[0].polygon = vec![
            [0.0, 0.0],
            [0.0, 3.0],
            [0.0, 3.0],
            [4.0, 3.0],
            [6.0, 3.0],
            [4.0, 3.0],
            [4.0, 0.0],
            [0.0, 0.0],
        ];
        m.spaces[0].height = 0.0;
        m.spaces[0].area = f64::NAN;
        let bow = Space::new(
            "S2",
            Label::Int(2),
            vec![[0.0, 0.0], [2.0, 2.0], [2.0, 0.0], [0.0, 2.0]],
            0.0,
            2.5,
        );
        m.spaces.push(bow);
        let mut empty = Space::new("S3", Label::Int(3), vec![], 0.0, 2.5);
        empty.polygon = vec![[1.0, 1.0], [2.0, 2.0], [3.0, 3.0]];
        m.spaces.push(empty);
        let mut lone = Space::new(
            "S4",
            Label::Int(4),
            vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]],
            0.0,
            0.0,
        );
        lone.reliability = f64::NAN;
        m.spaces.push(lone);
        m.walls[1].spaces.push("S2".into());
        let s = sanitize(&m);
        assert_eq!(s.model.spaces.len(), 1, "{:?}", s.repairs);
        let sp = &s.model.spaces[0];
        assert_eq!(
            sp.polygon,
            vec![[4.0, 0.0], [4.0, 3.0], [0.0, 3.0], [0.0, 0.0]]
        );
        assert_eq!(sp.area, 12.0);
        assert_eq!(sp.height, 2.5, "the tallest bounding wall's");
        assert!(s
            .repairs
            .iter()
            .any(|r| r == "space S2: dropped: its polygon crosses itself"));
        assert!(s
            .repairs
            .iter()
            .any(|r| r.starts_with("space S3: dropped: its polygon has fewer than three")));
        assert!(s
            .repairs
            .iter()
            .any(|r| r.starts_with("space S4: dropped: its height is 0 m and no wall")));
        assert_eq!(s.model.walls[1].spaces, ["S1"], "the dropped S2 left W2");
        assert!(s.model.adjacency.is_empty(), "label 2 was dropped");
    }

    #[test]
    fn openings_must_fit_their_walls() {
        let mut m = square();
        let o = |id: &str, wall: &str, offset: f64, width: f64| Opening {
            id: id.into(),
            wall: wall.into(),
            kind: OpeningKind::Door,
            offset,
            width,
            height: 2.0,
            sill: 0.0,
            spaces: vec!["S1".into(), "S1".into()],
            evidence: None,
            storey: None,
        };
        m.openings = vec![
            o("O1", "W1", 2.0, 0.9),
            o("O2", "W1", 3.8, 0.9),
            // Ends 0.04 mm past its 4 m wall (model.json's rounding): kept, trimmed.
            o("O6", "W1", 3.55004, 0.9),
            o("O3", "W9", 1.0, 0.9),
            o("O4", "W2", 1.0, 0.0),
            o("O5", "W2", f64::NAN, 0.9),
        ];
        m.connectivity = m.derive_connectivity();
        let s = sanitize(&m);
        assert_eq!(s.model.openings.len(), 2);
        assert_eq!(s.model.openings[0].spaces, ["S1"]);
        let trimmed = &s.model.openings[1];
        assert!((trimmed.offset + trimmed.width / 2.0 - 4.0).abs() < 1e-12);
        assert!((trimmed.width - 0.89996).abs() < 1e-9, "{}", trimmed.width);
        assert_eq!(s.model.connectivity.len(), 2);
        assert_eq!(s.repairs.len(), 8, "{:?}", s.repairs);
    }

    #[test]
    fn crossings() {
        let sq = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        assert!(!crosses_itself(&sq));
        assert!(crosses_itself(&[
            [0.0, 0.0],
            [1.0, 1.0],
            [1.0, 0.0],
            [0.0, 1.0]
        ]));
        // Two loops touching at one vertex.
        assert!(crosses_itself(&[
            [0.0, 0.0],
            [1.0, 0.0],
            [1.0, 1.0],
            [2.0, 1.0],
            [2.0, 2.0],
            [1.0, 2.0],
            [1.0, 1.0],
            [0.0, 1.0],
        ]));
        let l = [
            [0.0, 0.0],
            [8.0, 0.0],
            [8.0, 4.0],
            [4.0, 4.0],
            [4.0, 6.0],
            [0.0, 6.0],
        ];
        assert!(!crosses_itself(&l));
    }
}
