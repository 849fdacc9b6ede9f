//! Finding the inner face of the wall behind a room edge, from the room's labelled points and
//! the wall points. Shared by boundary adjustment and refinement.
//!
//! # Algorithm
//! In a band along the edge (its ends trimmed, so the perpendicular walls stay out) the wall
//! points are histogrammed by their distance across the edge (1 cm bins). A wall face is a peak
//! whose points near the top of the walls (within `adjust.top_band` of the room's ceiling, or of
//! the band's wall points' 98 % height where the room has no ceiling points) cover at least
//! `min_support` of the band's length (in 0.25 m pieces): walls reach the ceiling, cabinets and
//! mislabelled furniture do not. (The room's own ceiling, not the band's points: a tall
//! cupboard's dense front pulls their 98 % height down until its own top reaches the band.) A
//! piece counts only where the wall points end at the face: a wall of another direction crossing
//! the band (at a room's acute corner) holds points in the same piece 10 cm inside the room too,
//! so its points near the edge are no face. Of the peaks whose support is within 0.25 of the
//! best one, the room's own face is the innermost: going outward from the room's interior it is
//! the first wall met, whatever lies beyond (the wall's other face, the next room, labels leaked
//! through a door). A wall that runs along only part of the band (a neighbour's wall reached by
//! stretched extents) loses to one that runs along all of it. The peak is refined by the mean of
//! the points within 15 mm. Without a supported peak the floor's (or ceiling's) edge is taken:
//! the 99.5 % quantile of the room's labelled points in the band.

use crate::geometry::{quantile, Grid, LineEdge, Rect};
use crate::scene::ClassPoints;
use std::borrow::Cow;
use std::sync::OnceLock;

/// Points of one room with an index.
#[derive(Debug, Clone)]
pub struct RoomPoints {
    pub pts: Vec<[f64; 2]>,
    pub grid: Grid,
    /// The points' bounds.
    pub bounds: Rect,
    /// The points in the grid's cell order, made when first asked for
    /// ([`RoomPoints::packed`]).
    packed: OnceLock<Vec<[f64; 2]>>,
}

impl RoomPoints {
    pub fn new(pts: Vec<[f64; 2]>) -> Self {
        let grid = Grid::new(&pts, 0.5);
        let bounds = pts.iter().fold(
            Rect {
                x0: f64::INFINITY,
                y0: f64::INFINITY,
                x1: f64::NEG_INFINITY,
                y1: f64::NEG_INFINITY,
            },
            |r, p| Rect {
                x0: r.x0.min(p[0]),
                y0: r.y0.min(p[1]),
                x1: r.x1.max(p[0]),
                y1: r.y1.max(p[1]),
            },
        );
        RoomPoints {
            pts,
            grid,
            bounds,
            packed: OnceLock::new(),
        }
    }

    /// The points in the grid's cell order (`packed()[k]` is the point `grid.items()[k]`), so
    /// that a band reads them in runs, not scattered over the room's points.
    pub fn packed(&self) -> &[[f64; 2]] {
        self.packed.get_or_init(|| {
            self.grid
                .items()
                .iter()
                .map(|&i| self.pts[i as usize])
                .collect()
        })
    }

    /// Drops the points in cell order (made again when next asked for).
    pub fn unpack(&mut self) {
        self.packed.take();
    }
}

/// Every room's labelled points in one frame: where the next room's floor begins.
#[derive(Debug, Clone)]
pub struct Neighbours<'a> {
    /// By room: its own points where its frame is this one (borrowed, their index built once
    /// for both uses), else a copy turned into this frame.
    pub rooms: Vec<Cow<'a, RoomPoints>>,
}

impl<'a> Neighbours<'a> {
    pub fn new(rooms: Vec<Cow<'a, RoomPoints>>) -> Neighbours<'a> {
        Neighbours { rooms }
    }

    /// How far outward from edge `e` of room `own` another room's floor begins (within
    /// `max`): the nearest distance from which the other rooms' points beyond the edge stand
    /// dense (a 5 cm strip holding a third of its even share), when at least 20 lie there.
    pub fn begins(&self, e: &LineEdge, own: usize, max: f64) -> Option<f64> {
        let len = e.a1 - e.a0;
        let m = 0.3f64.min(0.25 * len);
        let (a0, a1) = (e.a0 + m, e.a1 - m);
        if a1 - a0 < 0.05 {
            return None;
        }
        // Along the stretches where this room's own floor reaches the edge, the next room is
        // what lies beyond them; elsewhere (the box of an L-shaped room around a store, say)
        // another room beyond the line is not behind this room's wall. Where the room reaches
        // the edge nowhere, every room beyond counts.
        let piece = |a: f64| (((a - a0) / 0.25) as usize).min(((a1 - a0) / 0.25) as usize);
        let mut near = vec![false; piece(a1) + 1];
        let mut beyond: Vec<(usize, f64)> = Vec::new();
        // Room by room, each from its own index and only where its points count: the room's
        // own up to 5 cm beyond the edge, the others' beyond it. Nothing below depends on
        // the order the points come in (flags, and distances whose quantiles are taken). The
        // points are tested in the edge's coordinates, which may take in one a rounding error
        // outside its box: the boxes read are that much larger.
        const SLACK: f64 = 1e-6;
        let own_band = band(e, a0 - SLACK, a1 + SLACK, -0.3 - SLACK, 0.05 + SLACK);
        let beyond_band = band(e, a0 - SLACK, a1 + SLACK, -SLACK, max + SLACK);
        // A room whose points lie off the box is passed over (its grid would read its
        // border cells).
        let off = |r: &Rect, b: &Rect| r.x0 > b.x1 || r.x1 < b.x0 || r.y0 > b.y1 || r.y1 < b.y0;
        for (r, room) in self.rooms.iter().enumerate() {
            let b = if r == own { &own_band } else { &beyond_band };
            if off(&room.bounds, b) {
                continue;
            }
            let xy = room.packed();
            if r == own {
                room.grid.for_each_slot_in(b, |i| {
                    let q = along_and_across(e, xy[i]);
                    if in_band(q, a0, a1, -0.3, 0.05) {
                        near[piece(q.0)] = true;
                    }
                });
            } else {
                room.grid.for_each_slot_in(b, |i| {
                    let q = along_and_across(e, xy[i]);
                    if in_band(q, a0, a1, 0.0, max) {
                        beyond.push((piece(q.0), q.1));
                    }
                });
            }
        }
        let reaches = near.iter().any(|&n| n);
        let mut d: Vec<f64> = beyond
            .into_iter()
            .filter(|&(k, _)| !reaches || near[k])
            .map(|(_, s)| s)
            .collect();
        if d.len() < 20 {
            return None;
        }
        // The nearest distance from which the next 5 cm hold at least a third of the points
        // they would if the band were evenly covered: stray points do not count.
        let dense = (d.len() as f64 * 0.05 / max / 3.0).max(5.0);
        nearest_dense(&d, dense).or_else(|| quantile(&mut d, 0.05))
    }
}

/// The least value `v` of `d` (all at least 0) with at least `dense` values in `v..v + 0.05`.
/// The values go into 1 cm buckets first: a bucket whose window (it and the next six, which
/// hold every value within 5 cm of any of its own) holds fewer than `dense` values has no such
/// `v`, and only the windows that may are sorted and searched, in order; the answer is the
/// one a search of all the values sorted gives, without sorting them all.
fn nearest_dense(d: &[f64], dense: f64) -> Option<f64> {
    const W: f64 = 0.01;
    let top = d.iter().fold(0.0f64, |m, &v| m.max(v));
    // Monotone in the value, so buckets hold increasing ranges of values.
    let n = (top / W) as usize + 1;
    let bucket = |v: f64| ((v / W) as usize).min(n - 1);
    let mut start = vec![0usize; n + 1];
    for &v in d {
        start[bucket(v) + 1] += 1;
    }
    for b in 0..n {
        start[b + 1] += start[b];
    }
    let mut fill = start.clone();
    let mut by_bucket = vec![0.0; d.len()];
    for &v in d {
        let b = bucket(v);
        by_bucket[fill[b]] = v;
        fill[b] += 1;
    }
    let mut window = Vec::new();
    for b in 0..n {
        let end = start[(b + 7).min(n)];
        if start[b] == start[b + 1] || ((end - start[b]) as f64) < dense {
            continue;
        }
        window.clear();
        window.extend_from_slice(&by_bucket[start[b]..end]);
        // Unstable: `total_cmp` orders by the bits, so equal values are the same number.
        window.sort_unstable_by(f64::total_cmp);
        let own = start[b + 1] - start[b];
        let mut j = 0;
        for i in 0..own {
            while j < window.len() && window[j] < window[i] + 0.05 {
                j += 1;
            }
            if (j - i) as f64 >= dense {
                return Some(window[i]);
            }
        }
    }
    None
}

/// A measured face.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Face {
    /// The face's offset across the edge's direction.
    pub coord: f64,
    /// Wall points that defined it (0 when the floor's edge was used).
    pub points: usize,
    /// Standard deviation of those points about the face.
    pub residual: f64,
    /// Share of the edge's length along which wall points were found on the face.
    pub support: f64,
    /// The plane passed over for this one (its offset across the edge's direction): the one
    /// the wall points near the top chose, which shows no wall below the sills (a window
    /// recess, the glass, a band or a bulkhead near the ceiling).
    pub passed_over: Option<f64>,
}

/// The frame's box around the band `a0..a1` along the edge, `s0..s1` outward from it.
fn band(e: &LineEdge, a0: f64, a1: f64, s0: f64, s1: f64) -> Rect {
    e.dir
        .band(a0, a1, e.c + e.outward * s0, e.c + e.outward * s1)
}

/// How far inside a face a crossing wall is looked for (m).
const INWARD: f64 = 0.1;

/// A point as (along the edge, distance outward from it).
fn along_and_across(e: &LineEdge, p: [f64; 2]) -> (f64, f64) {
    (e.dir.along(p), (e.dir.across(p) - e.c) * e.outward)
}

/// Whether a point at (along, outward) lies in the band.
fn in_band(q: (f64, f64), a0: f64, a1: f64, lo: f64, hi: f64) -> bool {
    q.0 >= a0 && q.0 <= a1 && q.1 >= lo && q.1 <= hi
}

/// How far a face search may go.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Search {
    /// Outward from the edge (m).
    pub outward: f64,
    /// Inward from the edge (m); keep it below half the room's width.
    pub inward: f64,
    /// Least share of the edge's length a wall face must cover.
    pub min_support: f64,
    /// The room's ceiling height, when its ceiling points tell it: a face's support counts
    /// the wall points within `top_band` below it. Without it, below the 98 % height of the
    /// band's wall points (which tall cupboards along the band pull down).
    pub ceiling: Option<f64>,
    /// See `ceiling` (`adjust.top_band`).
    pub top_band: f64,
    /// The room's floor height, when its floor points tell it: with it, a face is the wall's
    /// main face only where it shows wall points low on the wall (below the sills, within
    /// `low_band` above the floor) along at least `min_low` of the edge. A plane that the top
    /// chose but that holds no such points (a window recess, a band near the ceiling) yields
    /// to the face within `recess` of it that does. Without it, the top decides alone.
    pub floor: Option<f64>,
    /// See `floor` (`adjust.low_band`, `adjust.min_low`, `adjust.recess`); `lean`
    /// (`adjust.lean`): how far low points may stand off a face and still be its.
    pub low_band: f64,
    pub min_low: f64,
    pub recess: f64,
    pub lean: f64,
    /// (`adjust.sill_max`) A window's recess shows its points below this height above the
    /// floor.
    pub sill_max: f64,
}

impl Search {
    /// A search `reach` each way whose faces the top alone tells (the floor unknown), with
    /// the default preset's thresholds: whether a wall face is there, not which of two.
    pub fn top_only(reach: f64, ceiling: Option<f64>) -> Search {
        Search {
            outward: reach,
            inward: reach,
            min_support: 0.3,
            ceiling,
            top_band: 0.3,
            floor: None,
            low_band: 0.5,
            min_low: 0.1,
            recess: 0.25,
            lean: 0.05,
            sill_max: 1.2,
        }
    }
}

/// The face behind edge `e`, or `None` when neither wall points nor the room's points tell.
pub fn find_face(
    e: &LineEdge,
    room: &RoomPoints,
    walls: &ClassPoints,
    search: &Search,
) -> Option<Face> {
    let len = e.a1 - e.a0;
    let m = 0.3f64.min(0.25 * len);
    let (a0, a1) = (e.a0 + m, e.a1 - m);
    if a1 - a0 < 0.05 {
        return None;
    }
    let (lo, hi) = (-search.inward, search.outward);
    // The wall points up to `INWARD` beyond the search's inner end tell the crossing walls
    // (below), whatever the search's width.
    let bin = 0.01;
    let inward = (INWARD / bin).round() as usize;
    let lo_x = lo - inward as f64 * bin;
    // And up to `INWARD` beyond the band's ends: a crossing wall near an end runs out of the
    // band within `INWARD` of where it met the edge.
    let wb = band(e, a0 - INWARD, a1 + INWARD, lo_x, hi);
    let mut ws: Vec<(f64, f64)> = Vec::new();
    let mut zs: Vec<f64> = Vec::new();
    let mut inner: Vec<((f64, f64), f64)> = Vec::new();
    // In the grid's cell order, the same points in the same order as `for_each_in`.
    let packed = walls.packed();
    walls.grid.for_each_slot_in(&wb, |k| {
        let p = packed.xy[k];
        if wb.contains(p) {
            let q = along_and_across(e, p);
            if in_band(q, a0, a1, lo, hi) {
                ws.push(q);
                zs.push(packed.z[k]);
            } else if in_band(q, a0 - INWARD, a1 + INWARD, lo_x, hi) {
                inner.push((q, packed.z[k]));
            }
        }
    });
    let top = search
        .ceiling
        .or_else(|| quantile(&mut zs.clone(), 0.98))
        .unwrap_or(0.0)
        - search.top_band;
    let n = ((hi - lo) / bin).ceil() as usize + 1;
    let pieces = (((a1 - a0) / 0.25).ceil() as usize).max(1);
    let piece = |a: f64| (((a - a0) / 0.25) as usize).min(pieces - 1);
    let mut count = vec![0.0f64; n];
    // Bins from `lo_x`: the first `inward` of them lie inside the search's inner end. `hit`
    // holds the band's points near the top; `cross` those and the ones beyond its inner end
    // and its two ends (in the end pieces), which only tell crossing walls.
    let mut hit = vec![false; (n + inward) * pieces];
    // The band's points low on the wall, between 5 cm above the floor (its own points and
    // skirting strays) and `low_band`.
    let low_range = search.floor.map(|f| f + 0.05..=f + search.low_band);
    let mid_range = search
        .floor
        .map(|f| f + search.low_band..=f + search.sill_max);
    let mut low = vec![false; (n + inward) * pieces];
    let mut mid = vec![false; (n + inward) * pieces];
    for (&(a, s), &z) in ws.iter().zip(&zs) {
        let k = (((s - lo) / bin) as usize).min(n - 1);
        count[k] += 1.0;
        let slot = (k + inward) * pieces + piece(a.clamp(a0, a1));
        if z >= top {
            hit[slot] = true;
        }
        if low_range.as_ref().is_some_and(|r| r.contains(&z)) {
            low[slot] = true;
        }
        if mid_range.as_ref().is_some_and(|r| r.contains(&z)) {
            mid[slot] = true;
        }
    }
    let mut cross = hit.clone();
    for &((a, s), z) in &inner {
        let k = (((s - lo_x) / bin) as usize).min(n + inward - 1);
        if z >= top {
            cross[k * pieces + piece(a.clamp(a0, a1))] = true;
        }
    }
    let smooth: Vec<f64> = (0..n)
        .map(|k| {
            count[k] * 2.0
                + if k > 0 { count[k - 1] } else { 0.0 }
                + if k + 1 < n { count[k + 1] } else { 0.0 }
        })
        .collect();
    // Whether wall points near the top (of `hit` or `cross`) hit piece `p` within a bin of
    // the bin `j` bins inward of bin `k` (the search's bins count from `lo`).
    let near = |hit: &[bool], k: usize, j: usize, p: usize| -> bool {
        let k = k + inward - j;
        (k.saturating_sub(1)..=(k + 1).min(n + inward - 1)).any(|q| hit[q * pieces + p])
    };
    // A piece is a face's only where the wall points end there: a wall of another direction
    // crossing the band (at a room's acute corner, say) hits the same piece `INWARD` inside
    // the room too, and its points there are no face.
    let support = |k: usize| -> f64 {
        let covered = (0..pieces)
            .filter(|&p| near(&hit, k, 0, p) && !near(&cross, k, inward, p))
            .count();
        covered as f64 / pieces as f64
    };
    // The share of the edge along which a face holds points low on the wall, within `lean`
    // of it (a real wall leans or bows by a few centimetres between floor and ceiling).
    let lean = (search.lean / bin).round() as usize;
    let share_within = |marks: &[bool], k: usize, reach: usize| -> f64 {
        let k = k + inward;
        let (q0, q1) = (k.saturating_sub(reach), (k + reach).min(n + inward - 1));
        let covered = (0..pieces)
            .filter(|&p| (q0..=q1).any(|q| marks[q * pieces + p]))
            .count();
        covered as f64 / pieces as f64
    };
    let low_support = |k: usize| share_within(&low, k, lean);
    let maxima: Vec<usize> = (0..n)
        .filter(|&k| {
            smooth[k] > 0.0
                && (k == 0 || smooth[k] >= smooth[k - 1])
                && (k + 1 == n || smooth[k] > smooth[k + 1])
        })
        .collect();
    let peaks: Vec<(usize, f64)> = maxima
        .iter()
        .map(|&k| (k, support(k)))
        .filter(|&(_, s)| s >= search.min_support)
        .collect();
    // A face stands out of its surroundings on at least one side (the room's side is empty):
    // a wall of another direction crossing the band makes a plateau instead, high on both.
    let prominent = |k: usize| -> bool {
        let mean = |r: std::ops::Range<usize>| {
            let v: Vec<f64> = r.filter(|&j| j < n).map(|j| smooth[j]).collect();
            v.iter().sum::<f64>() / v.len().max(1) as f64
        };
        let left = if k >= 8 { mean(k - 8..k - 4) } else { 0.0 };
        let right = mean(k + 5..k + 9);
        2.0 * left.min(right) <= smooth[k]
    };
    let peaks: Vec<(usize, f64)> = peaks.into_iter().filter(|p| prominent(p.0)).collect();
    tracing::trace!(
        "face search from {:.3}: {} wall points, peaks (offset, support) {:?}",
        e.c,
        ws.len(),
        peaks
            .iter()
            .map(|&(k, s)| ((lo + (k as f64 + 0.5) * bin) * e.outward + e.c, s))
            .collect::<Vec<_>>()
    );
    let best = peaks.iter().map(|p| p.1).fold(0.0, f64::max);
    let mut peak = peaks.iter().find(|p| p.1 >= best - 0.25).map(|p| p.0);
    // The main face: the chosen plane shows no wall below the sills. The face within
    // `recess` nearer the room that does (a window's recess lies behind the main face), that
    // reaches the top somewhere too (a cupboard's front does not), most supported low on the
    // wall; its support low at least twice the chosen one's; and only when the chosen plane
    // shows itself below `sill_max` (a window's recess, from its sill up): a wall that tall
    // cupboards hide up to their tops is not a recess behind their fronts. Further out only
    // behind a band (below): beyond a wall that cupboards hide low down lies its other face,
    // seen whole from the next room (measured on generated buildings: without the floor's
    // test every such step was onto it).
    let mut passed_over = None;
    // The share of the edge along which wall points lie between bins `k` and `j` (`k < j`),
    // 15 mm clear of both, within 0.1 m of the height where the points of bin `k` end below
    // (their 5 % quantile): a band's soffit.
    let soffit = |k: usize, j: usize| -> f64 {
        let at = |k: usize| lo + (k as f64 + 0.5) * bin;
        let (near, far) = (at(k), at(j));
        let mut zk: Vec<f64> = ws
            .iter()
            .zip(&zs)
            .filter(|(q, _)| (q.1 - near).abs() <= 0.015)
            .map(|(_, &z)| z)
            .collect();
        let Some(bottom) = quantile(&mut zk, 0.05) else {
            return 0.0;
        };
        let mut hit = vec![0u32; pieces];
        for (q, &z) in ws.iter().zip(&zs) {
            if q.1 > near + 0.015 && q.1 < far - 0.015 && (z - bottom).abs() <= 0.1 {
                hit[piece(q.0.clamp(a0, a1))] += 1;
            }
        }
        hit.iter().filter(|&&c| c >= 2).count() as f64 / pieces as f64
    };
    if let (Some(k), Some(_)) = (peak, search.floor) {
        let own = low_support(k);
        if own < search.min_low {
            let reach = (search.recess / bin).round() as usize;
            let whole = maxima
                .iter()
                .filter(|&&j| j != k && j.abs_diff(k) <= reach && prominent(j))
                .filter(|&&j| j < k && share_within(&mid, k, lean) >= search.min_low)
                .map(|&j| (j, low_support(j), support(j)))
                .filter(|&(_, l, t)| l >= search.min_low.max(2.0 * own) && t > 0.0)
                .max_by(|a, b| a.1.total_cmp(&b.1).then(b.0.cmp(&a.0)));
            // A band or bulkhead standing out of the face near the ceiling: the chosen plane
            // shows itself only near the top, and behind it, within `recess`, the main face
            // shows the wall low and between the sills and heads. Only where the band's
            // underside (its soffit, seen from below) joins the two along most of the edge:
            // behind a wall's face lies the solid wall, which holds no points at the height
            // where the face's points end, and then the plane beyond is its other face, seen
            // from the next room.
            let whole = whole.or_else(|| {
                if share_within(&mid, k, lean) >= search.min_low {
                    return None;
                }
                maxima
                    .iter()
                    .filter(|&&j| j > k && j - k <= reach && prominent(j))
                    .filter(|&&j| share_within(&mid, j, lean) >= search.min_low)
                    .map(|&j| (j, low_support(j), support(j)))
                    .filter(|&(j, l, _)| {
                        l >= search.min_low.max(2.0 * own)
                            && soffit(k, j) >= search.min_low.max(0.5)
                    })
                    .max_by(|a, b| a.1.total_cmp(&b.1).then(b.0.cmp(&a.0)))
            });
            if let Some((j, l, t)) = whole {
                tracing::debug!(
                    "face search from {:.3}: the plane at {:.3} shows no wall below the sills \
                     (low support {own:.2}, top {:.2}); the main face at {:.3} (low support \
                     {l:.2}, top {t:.2})",
                    e.c,
                    (lo + (k as f64 + 0.5) * bin) * e.outward + e.c,
                    support(k),
                    (lo + (j as f64 + 0.5) * bin) * e.outward + e.c,
                );
                passed_over = Some(k);
                peak = Some(j);
            }
        }
    }
    if let Some(k) = peak {
        // Climb to the top of this peak (a plateau or a shoulder on its way up).
        let mut top = k;
        while top + 1 < n && smooth[top + 1] >= smooth[top] && (top + 1 - k) as f64 * bin < 0.03 {
            top += 1;
        }
        let centre = lo + (top as f64 + 0.5) * bin;
        let near: Vec<f64> = ws
            .iter()
            .map(|w| w.1)
            .filter(|v| (v - centre).abs() <= 0.015)
            .collect();
        let mean = near.iter().sum::<f64>() / near.len().max(1) as f64;
        let var = near.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / near.len().max(1) as f64;
        return Some(Face {
            coord: e.c + e.outward * mean,
            points: near.len(),
            residual: var.sqrt(),
            support: support(top),
            passed_over: passed_over.map(|j| e.c + e.outward * (lo + (j as f64 + 0.5) * bin)),
        });
    }
    // No wall face: the floor's edge.
    let b = band(e, a0, a1, lo, hi);
    let mut s = Vec::new();
    room.grid.for_each_in(&b, |i| {
        let p = room.pts[i];
        if b.contains(p) {
            let q = along_and_across(e, p);
            if in_band(q, a0, a1, lo, hi) {
                s.push(q.1);
            }
        }
    });
    if s.len() < 10 {
        return None;
    }
    let edge = quantile(&mut s, 0.995)?;
    Some(Face {
        coord: e.c + e.outward * edge,
        points: 0,
        residual: 0.0,
        support: 0.0,
        passed_over: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Rect, RectPoly};

    #[test]
    fn nearest_dense_is_the_search_of_all_values_sorted() {
        // Clusters and strays, ties and a zero; against the plain search of the sorted values.
        let mut seed = 7u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for case in 0..200 {
            let n = 20 + case * 7;
            let mut d: Vec<f64> = (0..n)
                .map(|k| match k % 4 {
                    0 => next() * 2.5,
                    1 => 0.8 + next() * 0.03,
                    2 => ((next() * 250.0).round() * 0.01).min(2.5),
                    _ => 1.7 + next() * 0.2,
                })
                .collect();
            d.push(0.0);
            for dense in [5.0, 10.0, n as f64 / 20.0, n as f64 / 4.0] {
                let mut s = d.clone();
                s.sort_by(f64::total_cmp);
                let mut j = 0;
                let mut want = None;
                for i in 0..s.len() {
                    while j < s.len() && s[j] < s[i] + 0.05 {
                        j += 1;
                    }
                    if (j - i) as f64 >= dense {
                        want = Some(s[i]);
                        break;
                    }
                }
                assert_eq!(nearest_dense(&d, dense), want, "case {case}, dense {dense}");
            }
        }
    }

    /// Floor points every centimetre, `nx` by `ny` of them from the origin.
    fn floor_grid(nx: usize, ny: usize) -> Vec<[f64; 2]> {
        (0..nx)
            .flat_map(|i| (0..ny).map(move |j| [i as f64 * 0.01 + 0.005, j as f64 * 0.01 + 0.005]))
            .collect()
    }

    #[test]
    fn walls_crossing_an_edge_are_no_face() {
        // A room's acute corner: the box's bottom edge (y = 0, x 0..2.4) lies across two walls
        // that meet 0.25 m below it at 20° to the edge, each a line of points from the floor to the
        // ceiling. Near the edge their points spread along it, but they cross it: 10 cm inside
        // the room the same pieces hold wall points.
        let floor = floor_grid(240, 200);
        let (mut wxy, mut wz) = (Vec::new(), Vec::new());
        let t = 20f64.to_radians().tan();
        for k in 0..2000 {
            let y = -0.25 + k as f64 * 0.0003;
            for x in [1.2 - (y + 0.25) / t, 1.2 + (y + 0.25) / t] {
                for h in 0..10 {
                    wxy.push([x, y]);
                    wz.push(h as f64 * 0.3);
                }
            }
        }
        let walls = ClassPoints::new(wxy, wz);
        let room = RoomPoints::new(floor);
        let poly = RectPoly::from_rect(&Rect {
            x0: 0.0,
            y0: 0.0,
            x1: 2.4,
            y1: 2.0,
        });
        // A narrow search (the last round of adjustment's): without seeing inside the room, the
        // walls' points near the edge would make a face.
        assert_no_wall_face_narrowly(&poly, &room, &walls);
    }

    /// That a narrow search (0.05 m each way, the last round of adjustment's) finds no wall
    /// face behind the bottom edge of `poly`.
    fn assert_no_wall_face_narrowly(poly: &RectPoly, room: &RoomPoints, walls: &ClassPoints) {
        let search = Search::top_only(0.05, None);
        let f = find_face(&poly.edge(0).into(), room, walls, &search);
        assert!(f.is_none_or(|f| f.points == 0), "{f:?}");
    }

    #[test]
    fn a_wall_crossing_near_the_bands_end_is_no_face() {
        // A short edge (y = 0, x 0..1.35; its band 0.3..1.05 after the trimmed ends, three
        // pieces) crossed at 45° by a wall that meets it at x = 1.03: 10 cm inside the room the
        // wall lies 10 cm further along, beyond the band's end.
        let floor = floor_grid(135, 200);
        let (mut wxy, mut wz) = (Vec::new(), Vec::new());
        for k in 0..1000 {
            let t = -0.2 + k as f64 * 0.0005;
            for h in 0..10 {
                wxy.push([1.03 + t, t]);
                wz.push(h as f64 * 0.3);
            }
        }
        let (walls, room) = (ClassPoints::new(wxy, wz), RoomPoints::new(floor));
        let poly = RectPoly::from_rect(&Rect {
            x0: 0.0,
            y0: 0.0,
            x1: 1.35,
            y1: 2.0,
        });
        assert_no_wall_face_narrowly(&poly, &room, &walls);
    }

    #[test]
    fn snaps_an_edge_to_the_wall_face() {
        // Floor points of a 4 x 3 m room up to x = 4.0; a wall face at x = 4.0 with points
        // spread 3 mm; the far face of a 0.1 m wall at 4.1.
        let floor = floor_grid(400, 300);
        let mut wxy = Vec::new();
        for j in 0..300 {
            let d = ((j % 7) as f64 - 3.0) * 0.001;
            wxy.push([4.0 + d, j as f64 * 0.01]);
            wxy.push([4.1 + d, j as f64 * 0.01]);
        }
        let n = wxy.len();
        let walls = ClassPoints::new(wxy, vec![0.0; n]);
        let room = RoomPoints::new(floor);
        let poly = RectPoly::from_rect(&Rect {
            x0: 0.0,
            y0: 0.0,
            x1: 3.8,
            y1: 3.0,
        });
        let search = Search::top_only(1.2, None);
        let f = find_face(&poly.edge(1).into(), &room, &walls, &search).unwrap();
        assert!((f.coord - 4.0).abs() < 0.002, "{f:?}");
        assert!(f.points > 100 && f.residual < 0.003 && f.support > 0.9);
        // From an edge stretched 1 m too far (a leak), the innermost face is still found.
        let wide = RectPoly::from_rect(&Rect {
            x0: 0.0,
            y0: 0.0,
            x1: 5.0,
            y1: 3.0,
        });
        let f = find_face(&wide.edge(1).into(), &room, &walls, &search).unwrap();
        assert!((f.coord - 4.0).abs() < 0.002, "{f:?}");
        // A short mislabelled cabinet front at x = 3.5 covers a third of the edge: not a wall.
        // A mislabelled cabinet front at x = 3.5, 2 m high, along the whole edge: walls reach
        // 2.7 m, so the cabinet is no wall.
        let mut wxy = walls.xy.clone();
        let mut wz: Vec<f64> = (0..wxy.len()).map(|k| (k % 28) as f64 * 0.1).collect();
        for j in 0..300 {
            for k in 0..4 {
                wxy.push([3.5, j as f64 * 0.01]);
                wz.push(k as f64 * 0.5);
            }
        }
        let cab = ClassPoints::new(wxy, wz);
        let f = find_face(&wide.edge(1).into(), &room, &cab, &search).unwrap();
        assert!((f.coord - 4.0).abs() < 0.002, "{f:?}");
    }

    #[test]
    fn a_tall_cupboard_in_front_of_the_wall_is_no_face() {
        // A 4 x 3 m room, its ceiling at 2.46 m; its wall face at x = 4.0. A 2.07 m cupboard
        // stands 0.55 m in front of it over half the edge (y 0.9..2.1), its front densely
        // mislabelled as wall, and hides the wall behind it from the scanner entirely.
        let floor = floor_grid(400, 300);
        let (mut wxy, mut wz) = (Vec::new(), Vec::new());
        for j in 0..300 {
            let y = j as f64 * 0.01;
            let hidden = (0.9..2.1).contains(&y);
            for h in 0..50 {
                if hidden {
                    wxy.push([3.45, y]);
                    wz.push(h as f64 * 0.0414);
                } else if h % 2 == 0 {
                    wxy.push([4.0, y]);
                    wz.push(h as f64 * 0.0492);
                }
            }
        }
        let (walls, room) = (ClassPoints::new(wxy, wz), RoomPoints::new(floor));
        let poly = RectPoly::from_rect(&Rect {
            x0: 0.0,
            y0: 0.0,
            x1: 3.9,
            y1: 3.0,
        });
        let search = |ceiling| Search::top_only(1.2, ceiling);
        // The cupboard's points pull the band's 98 % height down to where its top reaches the
        // band: measured from the room's ceiling, the cupboard stops short of it.
        let f = find_face(&poly.edge(1).into(), &room, &walls, &search(Some(2.46))).unwrap();
        assert!((f.coord - 4.0).abs() < 0.002, "{f:?}");
    }
    #[test]
    fn the_main_face_not_the_recess_of_tall_windows() {
        // A 4 x 3 m room, its ceiling at 3.0 m, its wall's main face at x = 4.0. Two windows
        // (y 0.35..1.45 and 1.55..2.65, sill 0.8 m) reach the ceiling, their frames and glass set
        // 0.1 m back: between sill and ceiling the wall's points lie at x = 4.1, densely, and
        // along more of the top than the piers do.
        let floor = floor_grid(400, 300);
        let (mut wxy, mut wz) = (Vec::new(), Vec::new());
        for j in 0..300 {
            let y = j as f64 * 0.01 + 0.005;
            let window = (0.35..1.45).contains(&y) || (1.55..2.65).contains(&y);
            for h in 0..60 {
                let z = h as f64 * 0.05;
                if window && z >= 0.8 {
                    for d in [0.0, 0.004, -0.004] {
                        wxy.push([4.1 + d, y]);
                        wz.push(z);
                    }
                } else {
                    wxy.push([4.0, y]);
                    wz.push(z);
                }
            }
        }
        let (walls, room) = (ClassPoints::new(wxy, wz), RoomPoints::new(floor));
        let poly = RectPoly::from_rect(&Rect {
            x0: 0.0,
            y0: 0.0,
            x1: 3.8,
            y1: 3.0,
        });
        let search = |floor| Search {
            floor,
            ..Search::top_only(1.2, Some(3.0))
        };
        // The top alone takes the recess.
        let f = find_face(&poly.edge(1).into(), &room, &walls, &search(None)).unwrap();
        assert!((f.coord - 4.1).abs() < 0.005, "{f:?}");
        // With the floor known, the plane with no wall below the sills yields to the main face.
        let f = find_face(&poly.edge(1).into(), &room, &walls, &search(Some(0.0))).unwrap();
        assert!((f.coord - 4.0).abs() < 0.005, "{f:?}");
        assert!(
            f.passed_over.is_some_and(|p| (p - 4.1).abs() < 0.01),
            "{f:?}"
        );
    }

    /// The 3.8 x 3 m box of a room whose ceiling is at 3.0 m and floor at 0, and a search
    /// that knows both.
    fn room_4x3() -> (RectPoly, Search) {
        let poly = RectPoly::from_rect(&Rect {
            x0: 0.0,
            y0: 0.0,
            x1: 3.8,
            y1: 3.0,
        });
        let search = Search {
            floor: Some(0.0),
            ..Search::top_only(1.2, Some(3.0))
        };
        (poly, search)
    }

    #[test]
    fn the_main_face_not_a_band_under_the_ceiling() {
        // A 4 x 3 m room, its ceiling at 3.0 m, its wall's main face at x = 4.0; in the top
        // 0.3 m a band stands 0.12 m out of it (its front at x = 3.88), and the band's
        // underside at z = 2.7 is seen from below. The top alone takes the band's front.
        let floor = floor_grid(388, 300);
        let wall = |soffit: bool, other: bool| {
            let (mut wxy, mut wz) = (Vec::new(), Vec::new());
            for j in 0..300 {
                let y = j as f64 * 0.01 + 0.005;
                for h in 0..60 {
                    let z = h as f64 * 0.05;
                    wxy.push([if z >= 2.7 { 3.88 } else { 4.0 }, y]);
                    wz.push(z);
                    if other {
                        // The wall's other face, 0.12 m behind, seen whole from the next room.
                        wxy.push([4.12, y]);
                        wz.push(z);
                    }
                }
                if soffit {
                    for d in 1..12 {
                        wxy.push([3.88 + d as f64 * 0.01, y]);
                        wz.push(2.7);
                    }
                }
            }
            ClassPoints::new(wxy, wz)
        };
        let room = RoomPoints::new(floor);
        let (poly, search) = room_4x3();
        let edge = poly.edge(1).into();
        let f = find_face(&edge, &room, &wall(true, false), &search).unwrap();
        assert!((f.coord - 4.0).abs() < 0.005, "{f:?}");
        assert!(
            f.passed_over.is_some_and(|p| (p - 3.88).abs() < 0.01),
            "{f:?}"
        );
        // No soffit: what lies behind a face seen only near the top is not taken (a cupboard
        // hides the wall below; the plane behind is the wall's other face).
        let mut low = wall(false, true);
        // The "face" at 4.0 hidden below 2.7 (as if by cupboards): only the other face and the
        // top remain.
        let keep: Vec<usize> = (0..low.xy.len()).filter(|&i| low.xy[i][0] != 4.0).collect();
        low = ClassPoints::new(
            keep.iter().map(|&i| low.xy[i]).collect(),
            keep.iter().map(|&i| low.z[i]).collect(),
        );
        let f = find_face(&edge, &room, &low, &search).unwrap();
        assert!((f.coord - 3.88).abs() < 0.005, "{f:?}");
    }

    #[test]
    fn a_leaning_wall_keeps_its_face() {
        // A wall leaning 4 cm over its 3 m height (x = 4.04 at the floor, 4.0 at the ceiling),
        // as the real room's south wall does: its low points stand off the plane its top
        // shows, but they are its own, and nothing else is taken for the face.
        let floor = floor_grid(400, 300);
        let (mut wxy, mut wz) = (Vec::new(), Vec::new());
        for j in 0..300 {
            for h in 0..60 {
                let z = h as f64 * 0.05;
                wxy.push([4.04 - 0.04 * z / 3.0, j as f64 * 0.01]);
                wz.push(z);
            }
        }
        let (walls, room) = (ClassPoints::new(wxy, wz), RoomPoints::new(floor));
        let (poly, search) = room_4x3();
        let f = find_face(&poly.edge(1).into(), &room, &walls, &search).unwrap();
        assert!(f.passed_over.is_none() && f.coord < 4.02, "{f:?}");
    }
}
