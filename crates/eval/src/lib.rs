//! `spacewise eval`: how close a model is to a reference model.
//!
//! - The thesis's Table 4.3: mean |Δ length|, |Δ thickness| and |Δ height| over matched walls.
//!   A model wall matches the reference wall that is parallel (within 5°), close (its midpoint
//!   within 0.5 m of the reference axis) and overlaps it most (at least 30 % of its length).
//!   Several model walls matched to one reference wall (a wall split into pieces) count as one:
//!   their length is the extent they cover along the reference axis, their thickness and height
//!   the length-weighted means.
//! - Completeness and correctness of wall axes within 5, 10 and 20 cm (the ISPRS indoor
//!   modelling benchmark's and the scan-to-BIM challenge's figures): the share of reference
//!   (model) axis length within that distance of a parallel model (reference) axis, sampled every
//!   2 cm; accuracy is the mean distance of the model samples within 20 cm.
//! - Endpoint precision and recall within 10 cm.
//! - Room IoU per space (matched by label; a missing room scores 0), room counts, adjacency
//!   precision and recall; openings matched one to one (same type, plan centres within 0.3 m,
//!   closest first): precision, recall, F1 and mean width, height and sill errors.
//!
//! Every search goes through a spatial index ([`SegmentIndex`]), so that scoring costs
//! O(n log n) in the walls, rooms and openings and memory linear in the models: a model wall is
//! compared only with the reference walls that can pass the rules (within the offset plus half
//! its length), a run of axis samples only with the walls within 20 cm of it (no figure looks
//! farther), an endpoint only with those within its tolerance. The index only leaves out what
//! could not match, and the rest is looked at in the same order as a search over all of them
//! would, so the figures are the same to the last bit.
//!
//! For a segmentation of a raw cloud (whose room labels are arbitrary), [`relabel_by_overlap`]
//! gives each model room the label of the reference room it overlaps most (one to one, by
//! IoU), so that [`evaluate`] then scores rooms and adjacency as for a labelled run, and
//! [`class_scores`] compares the classes point by point with the truth.

pub mod annotated;
pub mod check;

use geo::{Area, BooleanOps};
use serde::Serialize;
use spacewise_cloud::Class;
use spacewise_model::index::{Segment, SegmentIndex};
use spacewise_model::{Label, Model, Opening, Wall};
use std::collections::{BTreeMap, BTreeSet};

/// Matching tolerances.
#[derive(Debug, Clone, Copy)]
pub struct EvalOptions {
    pub max_angle_deg: f64,
    pub max_offset: f64,
    pub min_overlap: f64,
    /// Openings match when of the same type with plan centres this close (m).
    pub opening_distance: f64,
}

impl Default for EvalOptions {
    fn default() -> Self {
        EvalOptions {
            max_angle_deg: 5.0,
            max_offset: 0.5,
            min_overlap: 0.3,
            opening_distance: 0.3,
        }
    }
}

/// One reference wall and what matched it.
#[derive(Debug, Clone, Serialize)]
pub struct WallMatch {
    pub reference: String,
    pub model: Vec<String>,
    pub length_error: f64,
    pub thickness_error: f64,
    pub height_error: f64,
}

/// One reference opening and the model opening matched to it.
#[derive(Debug, Clone, Serialize)]
pub struct OpeningMatch {
    pub reference: String,
    pub model: Option<String>,
    /// Plan distance of the centres (m).
    pub distance: f64,
    pub width_error: f64,
    pub height_error: f64,
    pub sill_error: f64,
}

/// One reference room.
#[derive(Debug, Clone, Serialize)]
pub struct RoomScore {
    pub label: Label,
    pub iou: f64,
}

/// All figures; distances in metres, shares in 0..1.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    pub length_error: f64,
    pub thickness_error: f64,
    pub height_error: f64,
    pub walls_matched: usize,
    pub walls_reference: usize,
    pub walls_model: usize,
    pub completeness_5cm: f64,
    pub completeness_10cm: f64,
    pub completeness_20cm: f64,
    pub correctness_5cm: f64,
    pub correctness_10cm: f64,
    pub correctness_20cm: f64,
    pub accuracy: f64,
    pub endpoint_precision_10cm: f64,
    pub endpoint_recall_10cm: f64,
    pub room_iou_mean: f64,
    pub rooms_reference: usize,
    pub rooms_model: usize,
    pub rooms_matched: usize,
    pub adjacency_precision: f64,
    pub adjacency_recall: f64,
    pub opening_precision: Option<f64>,
    pub opening_recall: Option<f64>,
    pub opening_f1: Option<f64>,
    pub openings_reference: usize,
    pub openings_model: usize,
    pub openings_matched: usize,
    /// Mean |Δ width|, |Δ height| and |Δ sill| (m) over matched openings.
    pub opening_width_error: Option<f64>,
    pub opening_height_error: Option<f64>,
    pub opening_sill_error: Option<f64>,
    pub openings: Vec<OpeningMatch>,
    pub walls: Vec<WallMatch>,
    pub rooms: Vec<RoomScore>,
}

fn dir(w: &Wall) -> [f64; 2] {
    let (p, q) = (w.axis[0], w.axis[1]);
    let l = spacewise_model::geom::dist(p, q).max(1e-12);
    [(q[0] - p[0]) / l, (q[1] - p[1]) / l]
}

fn parallel(a: &Wall, b: &Wall, max_deg: f64) -> bool {
    let (u, v) = (dir(a), dir(b));
    (u[0] * v[0] + u[1] * v[1]).abs() >= max_deg.to_radians().cos()
}

/// `p` in the frame of wall `w`: (along from its start, signed distance across).
fn local(w: &Wall, p: [f64; 2]) -> (f64, f64) {
    let u = dir(w);
    let d = [p[0] - w.axis[0][0], p[1] - w.axis[0][1]];
    (d[0] * u[0] + d[1] * u[1], -d[0] * u[1] + d[1] * u[0])
}

fn seg_dist(w: &Wall, p: [f64; 2]) -> f64 {
    let (a, c) = local(w, p);
    let len = w.length();
    let da = if a < 0.0 {
        -a
    } else if a > len {
        a - len
    } else {
        0.0
    };
    da.hypot(c)
}

/// Spacing of the samples along a wall axis (m).
const STEP: f64 = 0.02;
/// The farthest distance any axis figure looks at (m): completeness and correctness within 5,
/// 10 and 20 cm, accuracy over the samples within 20 cm.
const FARTHEST: f64 = 0.2;
/// Samples looked up in the index together (a run of 0.64 m).
const RUN: usize = 32;
/// At most this many samples a wall (335 km at 2 cm): no building comes near it.
const MAX_SAMPLES: usize = 1 << 24;

fn segments(ws: &[Wall]) -> Vec<Segment> {
    ws.iter().map(|w| w.axis).collect()
}

/// The box of a few points.
fn bounds(pts: impl IntoIterator<Item = [f64; 2]>) -> ([f64; 2], [f64; 2]) {
    pts.into_iter().fold(
        ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]),
        |(lo, hi), p| {
            (
                [lo[0].min(p[0]), lo[1].min(p[1])],
                [hi[0].max(p[0]), hi[1].max(p[1])],
            )
        },
    )
}

fn grown((lo, hi): ([f64; 2], [f64; 2]), by: f64) -> ([f64; 2], [f64; 2]) {
    ([lo[0] - by, lo[1] - by], [hi[0] + by, hi[1] + by])
}

/// What the samples of one set of walls say about their distance to another: how many there
/// are, how many lie within 5, 10 and 20 cm of a parallel wall, and the sum of the distances
/// within 20 cm (added in sample order).
#[derive(Debug, Default)]
struct AxisFit {
    samples: usize,
    within: [usize; 3],
    close_sum: f64,
}

impl AxisFit {
    fn share(&self, k: usize) -> f64 {
        if self.samples == 0 {
            0.0
        } else {
            self.within[k] as f64 / self.samples as f64
        }
    }
}

/// Samples every 2 cm along each wall of `from` (at the middle of each 2 cm), each with its
/// distance to the nearest parallel wall of `to`.
///
/// Only distances up to [`FARTHEST`] count, so each run of samples is compared with the walls
/// the index finds within that of it; a sample farther from all of them is farther from every
/// wall too, and the nearest one within it is among them.
fn axis_fit(from: &[Wall], to: &[Wall], max_deg: f64) -> AxisFit {
    let index = SegmentIndex::new(&segments(to), 0.0);
    let mut fit = AxisFit::default();
    let mut near = Vec::new();
    let mut parallel_near: Vec<&Wall> = Vec::new();
    let mut run: Vec<[f64; 2]> = Vec::with_capacity(RUN);
    for w in from {
        let len = w.length();
        let n = ((len / STEP).ceil() as usize).clamp(1, MAX_SAMPLES);
        let u = dir(w);
        let mut k0 = 0;
        while k0 < n {
            let k1 = (k0 + RUN).min(n);
            run.clear();
            run.extend((k0..k1).map(|k| {
                let t = (k as f64 + 0.5) * len / n as f64;
                [w.axis[0][0] + u[0] * t, w.axis[0][1] + u[1] * t]
            }));
            if len.is_finite() {
                let (lo, hi) = grown(bounds(run.iter().copied()), FARTHEST);
                index.near_into(lo, hi, &mut near);
            } else {
                // No wall is parallel to one without a direction.
                near.clear();
            }
            parallel_near.clear();
            parallel_near.extend(
                near.iter()
                    .map(|&v| &to[v])
                    .filter(|v| parallel(w, v, max_deg)),
            );
            for &p in &run {
                let d = parallel_near
                    .iter()
                    .map(|v| seg_dist(v, p))
                    .fold(f64::INFINITY, f64::min);
                fit.samples += 1;
                for (k, t) in [0.05, 0.10, FARTHEST].into_iter().enumerate() {
                    if d <= t {
                        fit.within[k] += 1;
                    }
                }
                if d <= FARTHEST {
                    fit.close_sum += d;
                }
            }
            k0 = k1;
        }
    }
    fit
}

/// The walls' end points, a point within 1 cm of one already listed left out (in wall order).
fn endpoints(ws: &[Wall]) -> Vec<[f64; 2]> {
    const SAME: f64 = 0.01;
    let pts: Vec<[f64; 2]> = ws.iter().flat_map(|w| w.axis).collect();
    let index = SegmentIndex::new(&pts.iter().map(|&p| [p, p]).collect::<Vec<_>>(), SAME);
    let mut kept = vec![false; pts.len()];
    let mut near = Vec::new();
    let mut out = Vec::new();
    for (i, &p) in pts.iter().enumerate() {
        index.near_into(p, p, &mut near);
        let seen = near
            .iter()
            .any(|&j| j < i && kept[j] && spacewise_model::geom::dist(pts[j], p) < SAME);
        if !seen {
            kept[i] = true;
            out.push(p);
        }
    }
    out
}

/// The share of `a`'s points with one of `b`'s within `t`.
fn share_near(a: &[[f64; 2]], b: &[[f64; 2]], t: f64) -> f64 {
    if a.is_empty() {
        return 0.0;
    }
    let index = SegmentIndex::new(&b.iter().map(|&p| [p, p]).collect::<Vec<_>>(), t);
    let mut near = Vec::new();
    a.iter()
        .filter(|&&p| {
            index.near_into(p, p, &mut near);
            near.iter()
                .any(|&j| spacewise_model::geom::dist(p, b[j]) <= t)
        })
        .count() as f64
        / a.len() as f64
}

fn polygon(poly: &[[f64; 2]], o: [f64; 2]) -> geo::Polygon<f64> {
    let ring: Vec<(f64, f64)> = poly.iter().map(|p| (p[0] - o[0], p[1] - o[1])).collect();
    geo::Polygon::new(geo::LineString::from(ring), vec![])
}

/// Largest distance (m) from `a`'s first vertex at which [`iou`] hands coordinates to `geo`:
/// its integer overlay panics on extreme values and loses all precision long before.
const MAX_IOU_REACH: f64 = 1e9;

/// The bounding box `[x0, y0, x1, y1]` of a polygon.
fn bbox(p: &[[f64; 2]]) -> [f64; 4] {
    p.iter().fold(
        [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ],
        |b, q| {
            [
                b[0].min(q[0]),
                b[1].min(q[1]),
                b[2].max(q[0]),
                b[3].max(q[1]),
            ]
        },
    )
}

/// Intersection over union of two polygons.
///
/// Polygons with fewer than three vertices, with a coordinate that is not finite or farther
/// than 1e9 m from `a`'s first vertex, or whose bounding boxes do not overlap score 0, and
/// `geo` never sees them.
///
/// ```
/// use spacewise_eval::iou;
/// let a = [[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]];
/// assert!((iou(&a, &a) - 1.0).abs() < 1e-9);
/// assert_eq!(iou(&a, &[[0.0, 0.0], [f64::NAN, 0.0], [1.0, 1.0]]), 0.0);
/// assert_eq!(iou(&a, &[[0.0, 0.0], [1e300, 0.0], [1e300, 1e300]]), 0.0);
/// ```
pub fn iou(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    if a.len() < 3 || b.len() < 3 {
        return 0.0;
    }
    let o = a[0];
    let sane = |p: &[[f64; 2]]| {
        p.iter().all(|q| {
            q.iter().all(|v| v.is_finite())
                && (q[0] - o[0]).abs() <= MAX_IOU_REACH
                && (q[1] - o[1]).abs() <= MAX_IOU_REACH
        })
    };
    if !sane(a) || !sane(b) {
        return 0.0;
    }
    let (ba, bb) = (bbox(a), bbox(b));
    if ba[2] <= bb[0] || bb[2] <= ba[0] || ba[3] <= bb[1] || bb[3] <= ba[1] {
        return 0.0;
    }
    let (pa, pb) = (polygon(a, o), polygon(b, o));
    let inter = pa.intersection(&pb).unsigned_area();
    let union = pa.union(&pb).unsigned_area();
    if union <= 0.0 {
        0.0
    } else {
        inter / union
    }
}

fn pair_set(m: &Model) -> BTreeSet<(Label, Label)> {
    m.adjacency
        .iter()
        .map(|[a, b]| {
            if a <= b {
                (a.clone(), b.clone())
            } else {
                (b.clone(), a.clone())
            }
        })
        .collect()
}

/// The first wall of each id, as a search through the walls would find it.
fn first_wall(m: &Model) -> BTreeMap<&str, &Wall> {
    let mut out = BTreeMap::new();
    for w in &m.walls {
        out.entry(w.id.as_str()).or_insert(w);
    }
    out
}

fn opening_centre(walls: &BTreeMap<&str, &Wall>, o: &Opening) -> Option<[f64; 2]> {
    let w = walls.get(o.wall.as_str())?;
    let u = dir(w);
    Some([
        w.axis[0][0] + u[0] * o.offset,
        w.axis[0][1] + u[1] * o.offset,
    ])
}

/// One-to-one matching of openings: same type, plan centres within `max` metres, closest pairs
/// first. One entry per reference opening.
fn match_openings(reference: &Model, model: &Model, max: f64) -> Vec<OpeningMatch> {
    let (rw, mw) = (first_wall(reference), first_wall(model));
    let rc: Vec<Option<[f64; 2]>> = reference
        .openings
        .iter()
        .map(|o| opening_centre(&rw, o))
        .collect();
    let mc: Vec<Option<[f64; 2]>> = model
        .openings
        .iter()
        .map(|o| opening_centre(&mw, o))
        .collect();
    // The model openings with a centre, indexed when `max` is a distance to look within.
    let placed: Vec<(usize, [f64; 2])> = mc
        .iter()
        .enumerate()
        .filter_map(|(j, c)| c.map(|c| (j, c)))
        .collect();
    let index = (max.is_finite() && max >= 0.0).then(|| {
        SegmentIndex::new(
            &placed.iter().map(|&(_, c)| [c, c]).collect::<Vec<_>>(),
            max,
        )
    });
    let mut near = Vec::new();
    let mut pairs = Vec::new();
    for (i, r) in reference.openings.iter().enumerate() {
        let Some(a) = rc[i] else { continue };
        match &index {
            Some(index) => index.near_into(a, a, &mut near),
            None => {
                near.clear();
                near.extend(0..placed.len());
            }
        }
        for &k in &near {
            let (j, b) = placed[k];
            let d = spacewise_model::geom::dist(a, b);
            if r.kind == model.openings[j].kind && d <= max {
                pairs.push((d, i, j));
            }
        }
    }
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    let mut taken_m = vec![false; model.openings.len()];
    let mut out: Vec<OpeningMatch> = reference
        .openings
        .iter()
        .map(|r| OpeningMatch {
            reference: r.id.clone(),
            model: None,
            distance: f64::INFINITY,
            width_error: 0.0,
            height_error: 0.0,
            sill_error: 0.0,
        })
        .collect();
    for (d, i, j) in pairs {
        if out[i].model.is_some() || taken_m[j] {
            continue;
        }
        taken_m[j] = true;
        let (r, m) = (&reference.openings[i], &model.openings[j]);
        out[i] = OpeningMatch {
            reference: r.id.clone(),
            model: Some(m.id.clone()),
            distance: d,
            width_error: (m.width - r.width).abs(),
            height_error: (m.height - r.height).abs(),
            sill_error: (m.sill - r.sill).abs(),
        };
    }
    out
}

/// The reference wall model wall `m` matches among `candidates` (ascending): parallel, its
/// midpoint within the offset of the reference axis, overlapping it by the share asked and
/// most, the closer of equal overlaps (the first of equal ones).
fn best_reference(
    m: &Wall,
    reference: &Model,
    candidates: impl Iterator<Item = usize>,
    o: &EvalOptions,
) -> Option<usize> {
    let mid = [
        (m.axis[0][0] + m.axis[1][0]) / 2.0,
        (m.axis[0][1] + m.axis[1][1]) / 2.0,
    ];
    let mut best: Option<(f64, f64, usize)> = None;
    for ri in candidates {
        let r = &reference.walls[ri];
        if !parallel(m, r, o.max_angle_deg) || local(r, mid).1.abs() > o.max_offset {
            continue;
        }
        let (a0, a1) = (local(r, m.axis[0]).0, local(r, m.axis[1]).0);
        let overlap = a0.max(a1).min(r.length()) - a0.min(a1).max(0.0);
        if overlap < o.min_overlap * m.length() || overlap <= 0.0 {
            continue;
        }
        let off = local(r, mid).1.abs();
        if best.is_none_or(|b| overlap > b.0 + 1e-9 || ((overlap - b.0).abs() <= 1e-9 && off < b.1))
        {
            best = Some((overlap, off, ri));
        }
    }
    best.map(|b| b.2)
}

/// Each model wall to its reference wall ([`best_reference`]). The reference walls that can pass lie within the offset plus half the model wall's length
/// times the sine of the largest angle of it, which is what the index is asked for.
fn assign_walls(reference: &Model, model: &Model, o: &EvalOptions) -> Vec<Vec<usize>> {
    let index = SegmentIndex::new(&segments(&reference.walls), 0.0);
    let deg = o.max_angle_deg.abs();
    // |sin| of the angle between walls that pass the parallel test (with rounding slack).
    let sine = if deg < 90.0 {
        (deg.to_radians().sin() + 1e-6).min(1.0)
    } else {
        1.0
    };
    let mut assigned: Vec<Vec<usize>> = vec![Vec::new(); reference.walls.len()];
    let mut near = Vec::new();
    for (mi, m) in model.walls.iter().enumerate() {
        let reach = o.max_offset + m.length() / 2.0 * sine;
        let (lo, hi) = grown(bounds(m.axis), reach.max(0.0));
        if reach.is_nan() {
            near.clear();
            near.extend(0..reference.walls.len());
        } else {
            index.near_into(lo, hi, &mut near);
        }
        if let Some(ri) = best_reference(m, reference, near.iter().copied(), o) {
            assigned[ri].push(mi);
        }
    }
    assigned
}

fn ratio(a: usize, b: usize) -> f64 {
    if b == 0 {
        0.0
    } else {
        a as f64 / b as f64
    }
}

/// Scores `model` against `reference`.
pub fn evaluate(reference: &Model, model: &Model, o: &EvalOptions) -> Report {
    let assigned = assign_walls(reference, model, o);
    let mut walls = Vec::new();
    for (ri, ms) in assigned.iter().enumerate() {
        if ms.is_empty() {
            continue;
        }
        let r = &reference.walls[ri];
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        let (mut tw, mut hw, mut len) = (0.0, 0.0, 0.0);
        for &mi in ms {
            let m = &model.walls[mi];
            for p in m.axis {
                let a = local(r, p).0;
                lo = lo.min(a);
                hi = hi.max(a);
            }
            let l = m.length();
            tw += m.thickness * l;
            hw += m.height * l;
            len += l;
        }
        walls.push(WallMatch {
            reference: r.id.clone(),
            model: ms.iter().map(|&mi| model.walls[mi].id.clone()).collect(),
            length_error: ((hi - lo) - r.length()).abs(),
            thickness_error: (tw / len - r.thickness).abs(),
            height_error: (hw / len - r.height).abs(),
        });
    }
    let mean = |f: &dyn Fn(&WallMatch) -> f64| {
        if walls.is_empty() {
            0.0
        } else {
            walls.iter().map(f).sum::<f64>() / walls.len() as f64
        }
    };
    let ref_fit = axis_fit(&reference.walls, &model.walls, o.max_angle_deg);
    let mod_fit = axis_fit(&model.walls, &reference.walls, o.max_angle_deg);
    let (re, me) = (endpoints(&reference.walls), endpoints(&model.walls));

    // Each label's first model room, as a search through the rooms would find it.
    let mut by_label: BTreeMap<&Label, &[[f64; 2]]> = BTreeMap::new();
    for m in &model.spaces {
        by_label.entry(&m.source_label).or_insert(&m.polygon);
    }
    let rooms: Vec<RoomScore> = reference
        .spaces
        .iter()
        .map(|s| RoomScore {
            label: s.source_label.clone(),
            iou: by_label
                .get(&s.source_label)
                .map_or(0.0, |m| iou(&s.polygon, m)),
        })
        .collect();
    let matched_rooms = reference
        .spaces
        .iter()
        .filter(|s| by_label.contains_key(&s.source_label))
        .count();
    let (ra, ma) = (pair_set(reference), pair_set(model));
    let common = ra.intersection(&ma).count();
    let openings = match_openings(reference, model, o.opening_distance);
    let tp = openings.iter().filter(|m| m.model.is_some()).count();
    let (nr, nm) = (reference.openings.len(), model.openings.len());
    let op = (nm > 0).then(|| ratio(tp, nm));
    let orc = (nr > 0).then(|| ratio(tp, nr));
    let f1 = match (op, orc) {
        (Some(p), Some(r)) if p + r > 0.0 => Some(2.0 * p * r / (p + r)),
        (Some(_), Some(_)) => Some(0.0),
        _ => None,
    };
    let matched: Vec<&OpeningMatch> = openings.iter().filter(|m| m.model.is_some()).collect();
    let mean_of = |f: &dyn Fn(&OpeningMatch) -> f64| {
        (!matched.is_empty())
            .then(|| matched.iter().map(|m| f(m)).sum::<f64>() / matched.len() as f64)
    };
    let (ow, oh, os) = (
        mean_of(&|m| m.width_error),
        mean_of(&|m| m.height_error),
        mean_of(&|m| m.sill_error),
    );
    Report {
        length_error: mean(&|w| w.length_error),
        thickness_error: mean(&|w| w.thickness_error),
        height_error: mean(&|w| w.height_error),
        walls_matched: walls.len(),
        walls_reference: reference.walls.len(),
        walls_model: model.walls.len(),
        completeness_5cm: ref_fit.share(0),
        completeness_10cm: ref_fit.share(1),
        completeness_20cm: ref_fit.share(2),
        correctness_5cm: mod_fit.share(0),
        correctness_10cm: mod_fit.share(1),
        correctness_20cm: mod_fit.share(2),
        accuracy: if mod_fit.within[2] == 0 {
            0.0
        } else {
            mod_fit.close_sum / mod_fit.within[2] as f64
        },
        endpoint_precision_10cm: share_near(&me, &re, 0.10),
        endpoint_recall_10cm: share_near(&re, &me, 0.10),
        room_iou_mean: if rooms.is_empty() {
            0.0
        } else {
            rooms.iter().map(|r| r.iou).sum::<f64>() / rooms.len() as f64
        },
        rooms_reference: reference.spaces.len(),
        rooms_model: model.spaces.len(),
        rooms_matched: matched_rooms,
        adjacency_precision: ratio(common, ma.len()),
        adjacency_recall: ratio(common, ra.len()),
        opening_precision: op,
        opening_recall: orc,
        opening_f1: f1,
        openings_reference: nr,
        openings_model: nm,
        openings_matched: tp,
        opening_width_error: ow,
        opening_height_error: oh,
        opening_sill_error: os,
        openings,
        walls,
        rooms,
    }
}

/// Pairs reference and model rooms one to one by overlap: all pairs with a positive IoU, the
/// largest first. Returns `(reference index, model index, IoU)`, by reference index.
///
/// ```
/// use spacewise_model::{Label, Model, Space};
/// let sq = |x: f64| vec![[x, 0.0], [x + 4.0, 0.0], [x + 4.0, 3.0], [x, 3.0]];
/// let mut r = Model::default();
/// r.spaces = vec![Space::new("S1", Label::Int(7), sq(0.0), 0.0, 2.7), Space::new("S2", Label::Int(8), sq(4.2), 0.0, 2.7)];
/// let mut m = Model::default();
/// m.spaces = vec![Space::new("S1", Label::Int(1), sq(4.3), 0.0, 2.7), Space::new("S2", Label::Int(2), sq(0.1), 0.0, 2.7)];
/// let pairs = spacewise_eval::match_rooms(&r, &m);
/// assert_eq!(pairs.iter().map(|p| (p.0, p.1)).collect::<Vec<_>>(), vec![(0, 1), (1, 0)]);
/// ```
pub fn match_rooms(reference: &Model, model: &Model) -> Vec<(usize, usize, f64)> {
    let mut all = Vec::new();
    for (i, r) in reference.spaces.iter().enumerate() {
        for (j, m) in model.spaces.iter().enumerate() {
            let v = iou(&r.polygon, &m.polygon);
            if v > 0.0 {
                all.push((v, i, j));
            }
        }
    }
    all.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    let (mut used_r, mut used_m) = (
        vec![false; reference.spaces.len()],
        vec![false; model.spaces.len()],
    );
    let mut out = Vec::new();
    for (v, i, j) in all {
        if !used_r[i] && !used_m[j] {
            used_r[i] = true;
            used_m[j] = true;
            out.push((i, j, v));
        }
    }
    out.sort_by_key(|p| p.0);
    out
}

/// The share of the reference's room area that no room of `model` covers (0 when the
/// reference has no rooms): what a lost or shrunk room leaves bare, which `check` sees, without
/// the reference, as floor in no room. Storeys are not told apart: for one-storey models.
///
/// ```
/// let room = |id: &str, x0: f64, x1: f64| {
///     format!(r#"{{"id": "{id}", "source_label": 1, "polygon": [[{x0}, 0], [{x1}, 0], [{x1}, 4], [{x0}, 4]]}}"#)
/// };
/// let model = |rooms: &[String]| {
///     spacewise_model::Model::from_json(&format!(r#"{{"spaces": [{}], "walls": []}}"#, rooms.join(", "))).unwrap()
/// };
/// let reference = model(&[room("S1", 0.0, 4.0), room("S2", 4.0, 8.0)]);
/// let lost = model(&[room("S1", 0.0, 4.0)]);
/// assert!((spacewise_eval::uncovered_share(&reference, &lost) - 0.5).abs() < 1e-9);
/// assert!(spacewise_eval::uncovered_share(&reference, &reference).abs() < 1e-9);
/// ```
pub fn uncovered_share(reference: &Model, model: &Model) -> f64 {
    let Some(o) = reference
        .spaces
        .iter()
        .find_map(|s| s.polygon.first().copied())
    else {
        return 0.0;
    };
    let union = |m: &Model| {
        m.spaces
            .iter()
            .filter(|s| s.polygon.len() >= 3)
            .map(|s| geo::MultiPolygon::new(vec![polygon(&s.polygon, o)]))
            .fold(geo::MultiPolygon::new(vec![]), |a, b| a.union(&b))
    };
    let truth = union(reference);
    let total = truth.unsigned_area();
    if total <= 0.0 {
        return 0.0;
    }
    truth.difference(&union(model)).unsigned_area() / total
}

/// `model` with each room labelled as the reference room [`match_rooms`] pairs it with (and
/// its adjacency likewise); rooms without a partner are labelled `unmatched S<k>` after their
/// id. Scoring the result with [`evaluate`] matches rooms by overlap instead of by label.
pub fn relabel_by_overlap(reference: &Model, model: &Model) -> Model {
    let mut new: Vec<Label> = model
        .spaces
        .iter()
        .map(|s| Label::Text(format!("unmatched {}", s.id)))
        .collect();
    for (i, j, _) in match_rooms(reference, model) {
        new[j] = reference.spaces[i].source_label.clone();
    }
    let old: BTreeMap<&Label, usize> = model
        .spaces
        .iter()
        .enumerate()
        .map(|(j, s)| (&s.source_label, j))
        .collect();
    let mut out = model.clone();
    for (s, l) in out.spaces.iter_mut().zip(&new) {
        s.source_label = l.clone();
    }
    out.adjacency = model
        .adjacency
        .iter()
        .filter_map(|[a, b]| Some([new[*old.get(a)?].clone(), new[*old.get(b)?].clone()]))
        .collect();
    out
}

/// How one class was found, point by point.
#[derive(Debug, Clone, Serialize)]
pub struct ClassScore {
    pub class: &'static str,
    /// Points of this class in the truth, in the segmentation, and in both.
    pub truth: usize,
    pub found: usize,
    pub correct: usize,
    /// `correct / found` and `correct / truth` (1 when there is nothing to find or nothing was
    /// found).
    pub precision: f64,
    pub recall: f64,
}

/// Per-point scores of a segmentation against the truth.
#[derive(Debug, Clone, Serialize)]
pub struct ClassReport {
    pub points: usize,
    /// Share of the points whose truth is wall, floor or ceiling that got their class.
    pub accuracy: f64,
    /// Wall, floor, ceiling and clutter, in that order.
    pub classes: Vec<ClassScore>,
}

impl ClassReport {
    /// The score of one class.
    pub fn of(&self, class: Class) -> Option<&ClassScore> {
        self.classes.iter().find(|c| c.class == class.name())
    }
}

/// Compares the classes of a segmentation with the truth, point by point (`truth[i]` and
/// `found[i]` describe the same point; a shorter slice ends the comparison). Points whose truth
/// is [`Class::Other`] (outliers) count only as false finds.
///
/// ```
/// use spacewise_cloud::Class::*;
/// let r = spacewise_eval::class_scores(&[Wall, Wall, Floor, Ceiling], &[Wall, Clutter, Floor, Ceiling]);
/// let w = r.of(Wall).unwrap();
/// assert_eq!((w.truth, w.found, w.correct), (2, 1, 1));
/// assert_eq!((w.precision, w.recall), (1.0, 0.5));
/// assert_eq!(r.accuracy, 0.75);
/// ```
pub fn class_scores(truth: &[Class], found: &[Class]) -> ClassReport {
    let kinds = [Class::Wall, Class::Floor, Class::Ceiling, Class::Clutter];
    let mut t = [0usize; 4];
    let mut f = [0usize; 4];
    let mut c = [0usize; 4];
    let slot = |k: Class| kinds.iter().position(|&x| x == k);
    let n = truth.len().min(found.len());
    for (a, b) in truth.iter().zip(found) {
        if let Some(i) = slot(*a) {
            t[i] += 1;
        }
        if let Some(j) = slot(*b) {
            f[j] += 1;
            if a == b {
                c[j] += 1;
            }
        }
    }
    let share = |a: usize, b: usize| if b == 0 { 1.0 } else { a as f64 / b as f64 };
    ClassReport {
        points: n,
        accuracy: share(c[..3].iter().sum(), t[..3].iter().sum()),
        classes: (0..4)
            .map(|i| ClassScore {
                class: kinds[i].name(),
                truth: t[i],
                found: f[i],
                correct: c[i],
                precision: share(c[i], f[i]),
                recall: share(c[i], t[i]),
            })
            .collect(),
    }
}

impl Report {
    /// Reference rooms matched by a model room with at least this IoU.
    pub fn rooms_found(&self, min_iou: f64) -> usize {
        self.rooms.iter().filter(|r| r.iou >= min_iou).count()
    }

    /// A plain-text table for people.
    pub fn table(&self) -> String {
        let pct = |v: f64| format!("{:5.1} %", v * 100.0);
        let mut s = String::new();
        s.push_str("wall parameters (thesis Table 4.3)\n");
        s.push_str(&format!(
            "  mean |d length|     {:.3} m\n",
            self.length_error
        ));
        s.push_str(&format!(
            "  mean |d thickness|  {:.3} m\n",
            self.thickness_error
        ));
        s.push_str(&format!(
            "  mean |d height|     {:.3} m\n",
            self.height_error
        ));
        s.push_str(&format!(
            "  walls matched       {} of {} ({} in the model)\n",
            self.walls_matched, self.walls_reference, self.walls_model
        ));
        s.push_str("wall axes            5 cm     10 cm    20 cm\n");
        s.push_str(&format!(
            "  completeness     {}  {}  {}\n",
            pct(self.completeness_5cm),
            pct(self.completeness_10cm),
            pct(self.completeness_20cm)
        ));
        s.push_str(&format!(
            "  correctness      {}  {}  {}\n",
            pct(self.correctness_5cm),
            pct(self.correctness_10cm),
            pct(self.correctness_20cm)
        ));
        s.push_str(&format!("  accuracy         {:.3} m\n", self.accuracy));
        s.push_str(&format!(
            "  endpoints (10 cm) precision {}  recall {}\n",
            pct(self.endpoint_precision_10cm),
            pct(self.endpoint_recall_10cm)
        ));
        s.push_str(&format!(
            "rooms                {} of {} matched, mean IoU {:.3}\n",
            self.rooms_matched, self.rooms_reference, self.room_iou_mean
        ));
        s.push_str(&format!(
            "adjacency            precision {}  recall {}\n",
            pct(self.adjacency_precision),
            pct(self.adjacency_recall)
        ));
        if self.openings_reference + self.openings_model > 0 {
            let opt = |v: Option<f64>| v.map_or("   -   ".to_string(), pct);
            s.push_str(&format!(
                "openings             {} of {} matched ({} in the model): precision {}  recall {}  F1 {}\n",
                self.openings_matched,
                self.openings_reference,
                self.openings_model,
                opt(self.opening_precision),
                opt(self.opening_recall),
                opt(self.opening_f1)
            ));
            if let (Some(w), Some(h), Some(sill)) = (
                self.opening_width_error,
                self.opening_height_error,
                self.opening_sill_error,
            ) {
                s.push_str(&format!(
                    "  mean |d width| {w:.3} m  |d height| {h:.3} m  |d sill| {sill:.3} m\n"
                ));
            }
        }
        s
    }
}

/// One reference storey and the model storey matched to it (nearest elevation within
/// [`STOREY_DISTANCE`]), with the figures of [`evaluate`] on the two storeys' parts.
#[derive(Debug, Clone, Serialize)]
pub struct StoreyScore {
    pub name: String,
    pub model: Option<String>,
    pub elevation_error: Option<f64>,
    pub height_error: Option<f64>,
    pub report: Report,
}

/// A reference floor or roof slab against the model's slab of the matched storey.
#[derive(Debug, Clone, Serialize)]
pub struct SlabScore {
    pub storey: String,
    pub kind: spacewise_model::SlabKind,
    pub reference: f64,
    pub model: Option<f64>,
    /// The reference's thickness was measurable (a storey below); only those are scored.
    pub measurable: bool,
    /// The model measured it (not assumed).
    pub measured: bool,
    pub thickness_error: Option<f64>,
    /// IoU of the two slabs' outlines.
    pub outline_iou: Option<f64>,
}

/// Per-storey figures of a building.
#[derive(Debug, Clone, Serialize)]
pub struct BuildingReport {
    pub storeys_reference: usize,
    pub storeys_model: usize,
    pub storeys_matched: usize,
    /// Mean |Δ elevation| and |Δ height| over matched storeys.
    pub elevation_error: f64,
    pub storey_height_error: f64,
    /// Mean |Δ thickness| over measurable slabs the model measured; how many it measured.
    pub slab_thickness_error: Option<f64>,
    pub slabs_measurable: usize,
    pub slabs_measured: usize,
    /// Mean IoU of the slabs' outlines (over reference slabs with a model slab).
    pub slab_iou: Option<f64>,
    pub storeys: Vec<StoreyScore>,
    pub slabs: Vec<SlabScore>,
}

/// Storeys farther apart than this (m) in elevation do not match.
pub const STOREY_DISTANCE: f64 = 1.0;

/// The model's storey (index into `ms`) each reference storey (of `rs`) is paired with:
/// closest elevations first, within [`STOREY_DISTANCE`].
fn match_storeys(
    rs: &[(String, f64, f64, Model)],
    ms: &[(String, f64, f64, Model)],
) -> Vec<Option<usize>> {
    let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
    for (i, r) in rs.iter().enumerate() {
        for (j, m) in ms.iter().enumerate() {
            let d = (r.1 - m.1).abs();
            if d <= STOREY_DISTANCE {
                pairs.push((d, i, j));
            }
        }
    }
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    let mut of = vec![None; rs.len()];
    let mut used = vec![false; ms.len()];
    for (_, i, j) in pairs {
        if of[i].is_none() && !used[j] {
            of[i] = Some(j);
            used[j] = true;
        }
    }
    of
}

/// [`relabel_by_overlap`] storey by storey: each storey of `model` relabelled against the
/// reference storey [`evaluate_storeys`] pairs it with (rooms of different storeys overlap in
/// plan); rooms of a storey without a partner are labelled `unmatched S<k>`. Models of one
/// storey each are relabelled as [`relabel_by_overlap`] does. Scoring the result
/// with [`evaluate_storeys`] matches each storey's rooms by overlap instead of by label.
pub fn relabel_storeys_by_overlap(reference: &Model, model: &Model) -> Model {
    if reference.storeys.len() <= 1 && model.storeys.len() <= 1 {
        return relabel_by_overlap(reference, model);
    }
    let rs = storey_parts(reference);
    let ms = storey_parts(model);
    let mut new: BTreeMap<&str, Label> = model
        .spaces
        .iter()
        .map(|s| (s.id.as_str(), Label::Text(format!("unmatched {}", s.id))))
        .collect();
    let parts: Vec<Model> = match_storeys(&rs, &ms)
        .into_iter()
        .enumerate()
        .filter_map(|(i, j)| Some(relabel_by_overlap(&rs[i].3, &ms[j?].3)))
        .collect();
    for s in parts.iter().flat_map(|m| &m.spaces) {
        if let Some(l) = new.get_mut(s.id.as_str()) {
            *l = s.source_label.clone();
        }
    }
    let old: BTreeMap<&Label, &str> = model
        .spaces
        .iter()
        .map(|s| (&s.source_label, s.id.as_str()))
        .collect();
    let mut out = model.clone();
    for s in &mut out.spaces {
        s.source_label = new[s.id.as_str()].clone();
    }
    out.adjacency = model
        .adjacency
        .iter()
        .filter_map(|[a, b]| Some([new[old.get(a)?].clone(), new[old.get(b)?].clone()]))
        .collect();
    out
}

/// The storeys of a model, as (name, elevation, height) with the part of the model on each;
/// a model without storeys is one.
fn storey_parts(m: &Model) -> Vec<(String, f64, f64, Model)> {
    if m.storeys.is_empty() {
        let z = m
            .spaces
            .iter()
            .map(|s| s.floor_elevation)
            .fold(f64::INFINITY, f64::min);
        let h = m.spaces.iter().map(|s| s.height).fold(0.0, f64::max);
        return vec![(
            "(one storey)".into(),
            if z.is_finite() { z } else { 0.0 },
            h,
            m.clone(),
        )];
    }
    m.storeys
        .iter()
        .map(|s| {
            (
                s.name.clone(),
                s.elevation,
                s.height,
                m.storey_part(&s.name),
            )
        })
        .collect()
}

/// [`evaluate`] storey by storey: storeys matched one to one by elevation (closest pairs
/// first, within [`STOREY_DISTANCE`]), their elevations, heights and slabs compared.
pub fn evaluate_storeys(reference: &Model, model: &Model, o: &EvalOptions) -> BuildingReport {
    let rs = storey_parts(reference);
    let ms = storey_parts(model);
    let of = match_storeys(&rs, &ms);
    let empty = Model::default();
    let mut storeys = Vec::new();
    let mut slabs = Vec::new();
    for (i, r) in rs.iter().enumerate() {
        let m = of[i].map(|j| &ms[j]);
        let part = m.map_or(&empty, |m| &m.3);
        storeys.push(StoreyScore {
            name: r.0.clone(),
            model: m.map(|m| m.0.clone()),
            elevation_error: m.map(|m| (m.1 - r.1).abs()),
            height_error: m.map(|m| (m.2 - r.2).abs()),
            report: evaluate(&r.3, part, o),
        });
        for kind in [
            spacewise_model::SlabKind::Floor,
            spacewise_model::SlabKind::Roof,
        ] {
            let largest = |m: &Model| {
                m.slabs
                    .iter()
                    .filter(|s| s.kind == kind)
                    .max_by(|a, b| {
                        spacewise_model::geom::area(&a.polygon)
                            .abs()
                            .total_cmp(&spacewise_model::geom::area(&b.polygon).abs())
                    })
                    .cloned()
            };
            let Some(rsl) = largest(&r.3) else { continue };
            let msl = largest(part);
            let measurable = rsl.thickness_source == spacewise_model::Source::Measured;
            let measured = msl
                .as_ref()
                .is_some_and(|s| s.thickness_source == spacewise_model::Source::Measured);
            slabs.push(SlabScore {
                storey: r.0.clone(),
                kind,
                reference: rsl.thickness,
                model: msl.as_ref().map(|s| s.thickness),
                measurable,
                measured,
                thickness_error: msl
                    .as_ref()
                    .filter(|_| measurable && measured)
                    .map(|s| (s.thickness - rsl.thickness).abs()),
                outline_iou: msl.as_ref().map(|s| iou(&rsl.polygon, &s.polygon)),
            });
        }
    }
    let mean = |v: Vec<f64>| {
        if v.is_empty() {
            0.0
        } else {
            v.iter().sum::<f64>() / v.len() as f64
        }
    };
    let errs: Vec<f64> = slabs.iter().filter_map(|s| s.thickness_error).collect();
    BuildingReport {
        storeys_reference: rs.len(),
        storeys_model: ms.len(),
        storeys_matched: of.iter().flatten().count(),
        elevation_error: mean(storeys.iter().filter_map(|s| s.elevation_error).collect()),
        storey_height_error: mean(storeys.iter().filter_map(|s| s.height_error).collect()),
        slab_thickness_error: (!errs.is_empty()).then(|| mean(errs.clone())),
        slabs_measurable: slabs.iter().filter(|s| s.measurable).count(),
        slabs_measured: slabs.iter().filter(|s| s.measurable && s.measured).count(),
        slab_iou: {
            let v: Vec<f64> = slabs.iter().filter_map(|s| s.outline_iou).collect();
            (!v.is_empty()).then(|| mean(v))
        },
        storeys,
        slabs,
    }
}

impl BuildingReport {
    /// A plain-text table: the storeys, the slabs, then each storey's [`Report::table`].
    pub fn table(&self) -> String {
        let mut s = format!(
            "storeys: {} of {} matched ({} in the model); mean |d elevation| {:.3} m, mean |d height| {:.3} m\n",
            self.storeys_matched,
            self.storeys_reference,
            self.storeys_model,
            self.elevation_error,
            self.storey_height_error
        );
        s.push_str(&format!(
            "slabs: {} of {} measurable slabs measured; mean |d thickness| {}; outline IoU {}\n",
            self.slabs_measured,
            self.slabs_measurable,
            self.slab_thickness_error
                .map_or("-".into(), |v| format!("{v:.3} m")),
            self.slab_iou.map_or("-".into(), |v| format!("{v:.3}"))
        ));
        for sl in &self.slabs {
            s.push_str(&format!(
                "  {} {:?}: reference {:.3} m{}, model {}\n",
                sl.storey,
                sl.kind,
                sl.reference,
                if sl.measurable { "" } else { " (assumed)" },
                sl.model.map_or("-".into(), |v| format!(
                    "{v:.3} m{}",
                    if sl.measured { "" } else { " (assumed)" }
                ))
            ));
        }
        for st in &self.storeys {
            s.push_str(&format!(
                "\n{} (model {}): d elevation {}, d height {}\n",
                st.name,
                st.model.as_deref().unwrap_or("none"),
                st.elevation_error
                    .map_or("-".into(), |v| format!("{v:.3} m")),
                st.height_error.map_or("-".into(), |v| format!("{v:.3} m"))
            ));
            s.push_str(&st.report.table());
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use spacewise_model::{Space, WallKind};

    fn wall(id: &str, a: [f64; 2], b: [f64; 2], t: f64) -> Wall {
        Wall {
            id: id.into(),
            axis: [a, b],
            thickness: t,
            height: 2.7,
            base_elevation: 0.0,
            kind: WallKind::Exterior,
            spaces: vec!["S1".into()],
            evidence: None,
            storey: None,
        }
    }

    fn reference() -> Model {
        Model {
            walls: vec![
                wall("W1", [0.0, 0.0], [10.0, 0.0], 0.3),
                wall("W2", [10.0, 0.0], [10.0, 6.0], 0.3),
                wall("W3", [10.0, 6.0], [0.0, 6.0], 0.3),
                wall("W4", [0.0, 6.0], [0.0, 0.0], 0.3),
            ],
            spaces: vec![Space::new(
                "S1",
                Label::Int(1),
                vec![[0.15, 0.15], [9.85, 0.15], [9.85, 5.85], [0.15, 5.85]],
                0.0,
                2.7,
            )],
            ..Model::default()
        }
    }

    #[test]
    fn identical_models_score_perfectly() {
        let r = reference();
        let e = evaluate(&r, &r, &EvalOptions::default());
        assert!(e.length_error < 1e-12 && e.thickness_error < 1e-12 && e.height_error < 1e-12);
        assert_eq!(e.walls_matched, 4);
        assert_eq!((e.completeness_5cm, e.correctness_5cm), (1.0, 1.0));
        assert!((e.room_iou_mean - 1.0).abs() < 1e-6, "{:?}", e.rooms);
        assert_eq!(
            (e.endpoint_precision_10cm, e.endpoint_recall_10cm),
            (1.0, 1.0)
        );
    }

    #[test]
    fn known_perturbations_give_known_errors() {
        let r = reference();
        let mut m = r.clone();
        // W1 8 cm too short, 5 cm too thick, 10 cm too low; W3 moved 15 cm (outside 10 cm).
        m.walls[0].axis[1][0] = 9.92;
        m.walls[0].thickness = 0.35;
        m.walls[0].height = 2.6;
        m.walls[2].axis = [[10.0, 6.15], [0.0, 6.15]];
        let e = evaluate(&r, &m, &EvalOptions::default());
        assert!((e.length_error - 0.02).abs() < 1e-9, "{}", e.length_error);
        assert!((e.thickness_error - 0.0125).abs() < 1e-9);
        assert!((e.height_error - 0.025).abs() < 1e-9);
        // W3 is 10 m of 32 m of reference axis: completeness at 10 cm loses it, at 20 cm not.
        assert!(
            (e.completeness_10cm - 22.0 / 32.0).abs() < 0.01,
            "{}",
            e.completeness_10cm
        );
        assert!(e.completeness_20cm > 0.99);
        // A wall split in two pieces with a gap still counts as one, by extent.
        let mut s = r.clone();
        s.walls[0] = wall("W1a", [0.0, 0.0], [4.0, 0.0], 0.3);
        s.walls.push(wall("W1b", [4.2, 0.0], [10.0, 0.0], 0.3));
        let e = evaluate(&r, &s, &EvalOptions::default());
        assert_eq!(e.walls_matched, 4);
        assert!(e.length_error.abs() < 1e-9);
        assert!((e.completeness_5cm - 31.8 / 32.0).abs() < 0.01);
    }

    /// The index leaves out no reference wall a model wall could match: walls of every length
    /// and direction, model walls nearly parallel to one of them (up to 6°, the rule allows 5)
    /// with their midpoints up to 0.6 m off its axis (the rule allows 0.5), anywhere along it.
    #[test]
    fn the_index_leaves_out_no_match() {
        let mut seed = 11u64;
        let mut rnd = move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let at = |p: [f64; 2], a: f64, l: f64| [p[0] + l * a.cos(), p[1] + l * a.sin()];
        for origin in [[0.0, 0.0], [691_000.0, 5_334_000.0]] {
            let mut reference = Model::default();
            for k in 0..600 {
                let p = [origin[0] + rnd() * 30.0, origin[1] + rnd() * 30.0];
                let len = if k % 10 == 0 {
                    rnd() * 12.0
                } else {
                    0.05 + rnd() * 0.5
                };
                reference
                    .walls
                    .push(wall("R", p, at(p, rnd() * 6.3, len), 0.2));
            }
            let mut model = Model::default();
            for _ in 0..1500 {
                let r = &reference.walls[(rnd() * 600.0) as usize];
                let a = (r.axis[1][1] - r.axis[0][1]).atan2(r.axis[1][0] - r.axis[0][0]);
                let a = a + (rnd() - 0.5) * 12f64.to_radians();
                let len = 0.05 + rnd() * (2.5 * r.length() + 0.2);
                let along = (rnd() * 1.4 - 0.2) * r.length();
                let off = (rnd() - 0.5) * 1.2;
                let u = dir(r);
                let mid = [
                    r.axis[0][0] + u[0] * along - u[1] * off,
                    r.axis[0][1] + u[1] * along + u[0] * off,
                ];
                let p = at(mid, a, -len / 2.0);
                model.walls.push(wall("M", p, at(p, a, len), 0.2));
            }
            // By hand: a 20 m wall at 4.9° to a reference wall at 45°, its midpoint 0.49 m off
            // that axis and overlapping it by its last centimetre, where it is 1.34 m away: the
            // box around it, grown by the offset alone, misses the reference wall.
            let q = std::f64::consts::FRAC_PI_4;
            let frame = |along: f64, across: f64| {
                let (s, c) = q.sin_cos();
                [
                    origin[0] + 40.0 + c * along - s * across,
                    origin[1] + 40.0 + s * along + c * across,
                ]
            };
            reference
                .walls
                .push(wall("R45", frame(0.0, 0.0), frame(9.9, 0.0), 0.2));
            let phi = 4.9f64.to_radians();
            let mid = [-10.0 * phi.cos() + 0.01, 0.49];
            model.walls.push(wall(
                "M45",
                frame(mid[0] - 10.0 * phi.cos(), mid[1] - 10.0 * phi.sin()),
                frame(mid[0] + 10.0 * phi.cos(), mid[1] + 10.0 * phi.sin()),
                0.2,
            ));
            for o in [
                EvalOptions::default(),
                EvalOptions {
                    min_overlap: 0.0,
                    ..EvalOptions::default()
                },
            ] {
                let assigned = assign_walls(&reference, &model, &o);
                let mut want = vec![Vec::new(); reference.walls.len()];
                for (mi, m) in model.walls.iter().enumerate() {
                    let all = 0..reference.walls.len();
                    if let Some(ri) = best_reference(m, &reference, all, &o) {
                        want[ri].push(mi);
                    }
                }
                let found: usize = want.iter().map(Vec::len).sum();
                assert!(found > 300, "the test matches walls: {found}");
                if o.min_overlap == 0.0 {
                    assert_eq!(want[600], vec![1500], "the hand-made pair matches");
                }
                assert_eq!(assigned, want);
            }
        }
    }

    #[test]
    fn room_iou_of_a_shifted_room() {
        let a = vec![[0.0, 0.0], [4.0, 0.0], [4.0, 3.0], [0.0, 3.0]];
        let b = vec![[1.0, 0.0], [5.0, 0.0], [5.0, 3.0], [1.0, 3.0]];
        assert!((iou(&a, &b) - 9.0 / 15.0).abs() < 1e-9);
        let g: Vec<[f64; 2]> = a
            .iter()
            .map(|p| [p[0] + 691_000.0, p[1] + 5_334_000.0])
            .collect();
        assert!(
            (iou(&g, &g) - 1.0).abs() < 1e-9,
            "georeferenced polygons keep precision"
        );
    }

    /// Issue 14: `geo`'s integer overlay panicked on extreme coordinates.
    #[test]
    fn iou_never_hands_absurd_coordinates_to_geo() {
        let a = vec![[0.0, 0.0], [4.0, 0.0], [4.0, 3.0], [0.0, 3.0]];
        for v in [1e300, f64::INFINITY, f64::NAN, -1e20, f64::MAX] {
            let b = vec![[0.0, 0.0], [v, 0.0], [v, v], [0.0, 3.0]];
            assert_eq!(iou(&a, &b), 0.0, "{v}");
            assert_eq!(iou(&b, &a), 0.0, "{v}");
        }
        let far: Vec<[f64; 2]> = a.iter().map(|p| [p[0] + 100.0, p[1]]).collect();
        assert_eq!(iou(&a, &far), 0.0);
    }
}
