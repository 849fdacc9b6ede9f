//! Whole buildings: the storeys of a cloud, each reconstructed by [`crate::reconstruct`], and
//! the slabs between them.
//!
//! [`reconstruct_building`] wraps the pipeline without changing its stages:
//!
//! 1. **levels** ([`detect`]): the floor points' heights in a histogram (`storeys.bin`); a
//!    floor level is a peak holding at least `storeys.min_share` of them over at least
//!    `storeys.min_area` m² of plan, its height the median of the points within
//!    `storeys.band` of the peak. Of two levels closer than `storeys.min_height`, a weak one
//!    (under `storeys.dominance` of the other's points: a table top, a podium) is dropped with
//!    a warning; otherwise the levels overlap and [`PipelineError::Storeys`] says so. Each
//!    storey's ceiling is the highest peak of the ceiling points between its floor and the
//!    next (`storeys.ceiling_share`); a floor seen over less than `storeys.warn_coverage` of
//!    its storey's plan (floor, ceiling and wall cells) gives a warning.
//! 2. **split**: the cloud is cut half way between a storey's ceiling and the next floor (or
//!    `storeys.cut_margin` under that floor where the ceiling is not seen); a space label
//!    found on two storeys is prefixed with the storey's name (`Level 1/9`, with a warning)
//!    or is an error (`storeys.label_clash`); the adjacency is split with the labels.
//! 3. **storeys**: each part reconstructed by [`crate::reconstruct`], in parallel (rayon),
//!    then joined: ids numbered on across the storeys (`S1`... of the lowest storey first),
//!    every element naming its storey, warnings prefixed with the storey's name.
//! 4. **slabs**: a floor slab per storey, its outline the union of the storey's rooms and
//!    walls, its top the storey's floor, its thickness the gap from the ceiling of the storey
//!    below (measured) or `storeys.slab_thickness` (assumed); a roof slab over the top
//!    storey where its ceiling is seen (thickness assumed: the roof's top is not scanned).
//!
//! A cloud with one floor level is reconstructed whole, exactly as [`crate::reconstruct`]
//! does it; it gets its storey and slabs.

use crate::config::{LabelClash, Storeys as StoreyConfig};
use crate::geometry::{count_cells, floor_i64};
use crate::scene::Kinds;
use crate::{
    reconstruct_clean, Config, Diagnostics, Input, PipelineError, Reconstruction, StageReport,
};
use rayon::prelude::*;
use spacewise_cloud::{Adjacency, Class, PointCloud, Points, NO_SPACE};
use spacewise_model::{Label, Model, Slab, SlabKind, Source, Storey};
use std::collections::{BTreeMap, BTreeSet};
use std::time::Instant;

/// A storey found in the points.
#[derive(Debug, Clone, PartialEq)]
pub struct Level {
    /// Height of the floor (m, world).
    pub floor: f64,
    /// Floor points within `storeys.band` of it.
    pub floor_points: usize,
    /// Plan area (m²) those points cover.
    pub floor_area: f64,
    /// Height of the storey's (highest) ceiling, where seen.
    pub ceiling: Option<f64>,
    /// Share of the storey's plan its floor points cover.
    pub coverage: f64,
}

/// Most points of a class whose heights a level search histograms and whose plan cells measure
/// a level's area and coverage; more are thinned evenly (at 0.5 m cells, a storey of 10 000 m²
/// still has several points per cell).
const MAX_PLAN_POINTS: usize = 250_000;
/// Most histogram bins; a taller cloud is searched in coarser bins.
const MAX_BINS: usize = 200_000;

/// The name of storey `index` ([`Storey::name_of`]).
pub fn storey_name(index: usize) -> String {
    Storey::name_of(index)
}

/// The class of point `i` as a bit of [`Kinds::split`]'s sets: floor 1, ceiling 2,
/// wall 4 (points with a height that is not finite in none).
fn kind_of(c: Points, i: usize) -> u8 {
    if !c.z[i].is_finite() {
        return 0;
    }
    match c.class[i] {
        Class::Floor => 1,
        Class::Ceiling => 2,
        Class::Wall => 4,
        _ => 0,
    }
}

/// The points of the floor, the ceiling and the walls (in that order), each class thinned
/// evenly to at most [`MAX_PLAN_POINTS`]: their heights and their plan cells (of `cell`), from
/// one parallel pass over the split of the cloud whose kinds `floor`, `ceiling` and `wall` are
/// these. With `area` (the split is [`crate::scene::class_kinds`]'), the same pass gathers the
/// cells `prepare` measures the plan area by ([`crate::scene::AREA_WANTS`]), returned second
/// (else nothing).
fn class_points(
    c: Points,
    kinds: &Kinds,
    [floor, ceiling, wall]: [usize; 3],
    cell: f64,
    area: bool,
) -> ([Plan; 3], Vec<Vec<[i64; 2]>>) {
    let mut wants = vec![
        (floor, MAX_PLAN_POINTS),
        (ceiling, MAX_PLAN_POINTS),
        (wall, MAX_PLAN_POINTS),
    ];
    if area {
        wants.extend(crate::scene::AREA_WANTS);
    }
    let (z, cells) = kinds.gather_pairs(&wants, |w, i| {
        if w < 3 {
            (c.z[i], [floor_i64(c.x[i] / cell), floor_i64(c.y[i] / cell)])
        } else {
            (0.0, crate::scene::area_cell(c, i))
        }
    });
    let mut cells = cells.into_iter();
    let mut each = z.into_iter().map(|z| Plan {
        z,
        cells: cells.next().unwrap_or_default(),
    });
    let plans = std::array::from_fn(|_| each.next().unwrap_or_default());
    drop(each);
    (plans, cells.collect())
}

/// A class's points in [`class_points`]: each one's height and plan cell.
#[derive(Default)]
struct Plan {
    z: Vec<f64>,
    cells: Vec<[i64; 2]>,
}

impl Plan {
    /// The cells of the points whose heights `keep`.
    fn cells_where<'a>(
        &'a self,
        keep: impl Fn(f64) -> bool + Clone + 'a,
    ) -> impl Iterator<Item = [i64; 2]> + Clone + 'a {
        self.z
            .iter()
            .zip(&self.cells)
            .filter(move |(&z, _)| keep(z))
            .map(|(_, &c)| c)
    }
}

/// The lowest of the wall points' heights.
fn lowest_wall(c: Points, kinds: &Kinds, wall: usize) -> f64 {
    kinds
        .gather(wall, 0, |i| c.z[i])
        .into_iter()
        .fold(f64::INFINITY, f64::min)
}

/// Peaks of the heights `z` in bins of `bin`: (height of the bin's centre, points in it and
/// its two neighbours), strongest first, at least `min` points, no two within `apart`.
fn peaks(z: &[f64], bin: f64, min: usize, apart: f64) -> Vec<(f64, usize)> {
    let (lo, hi) = z
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    if !(lo.is_finite() && hi.is_finite()) {
        return Vec::new();
    }
    let bin = bin.max((hi - lo) / MAX_BINS as f64);
    // Two empty bins at each end, so that a peak in the first or last bin is a peak.
    let n = ((hi - lo) / bin) as usize + 5;
    let mut h = vec![0usize; n];
    for &v in z {
        h[(((v - lo) / bin) as usize + 2).min(n - 3)] += 1;
    }
    let s: Vec<usize> = (0..n)
        .map(|i| h[i] + if i > 0 { h[i - 1] } else { 0 } + h.get(i + 1).copied().unwrap_or(0))
        .collect();
    let mut cand: Vec<(usize, usize)> = (1..n - 1)
        .filter(|&i| s[i] >= min.max(1) && s[i] >= s[i - 1] && s[i] >= s[i + 1])
        .map(|i| {
            // The fullest bin of the three.
            let c = (i - 1..=i + 1)
                .max_by_key(|&j| (h[j], usize::MAX - j))
                .unwrap_or(i);
            (c, s[i])
        })
        .collect();
    cand.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    let mut out: Vec<(f64, usize)> = Vec::new();
    for (i, c) in cand {
        let at = lo + (i as f64 - 1.5) * bin;
        if out.iter().all(|&(z, _)| (z - at).abs() >= apart) {
            out.push((at, c));
        }
    }
    out
}

/// The median of the heights within `band` of `at`, and how many there are.
fn refine(z: &[f64], at: f64, band: f64) -> (f64, usize) {
    let mut near: Vec<f64> = z
        .iter()
        .copied()
        .filter(|v| (v - at).abs() <= band)
        .collect();
    if near.is_empty() {
        return (at, 0);
    }
    let m = near.len() / 2;
    near.select_nth_unstable_by(m, |a, b| a.total_cmp(b));
    (near[m], near.len())
}

/// The storeys of a (sanitized) input, lowest first. An input without floor points is one
/// storey at its lowest point.
pub fn detect(
    input: &Input,
    cfg: &Config,
    diag: &mut Diagnostics,
) -> Result<Vec<Level>, PipelineError> {
    let kinds = Kinds::split(input.semantic.len(), |i| kind_of(input.semantic, i));
    detect_in(input, cfg, diag, &kinds, [0, 1, 2], None)
}

/// [`detect`] from a split of the semantic cloud (`kinds`, its kinds of floor, ceiling and
/// wall points in `bits`).
fn detect_in(
    input: &Input,
    cfg: &Config,
    diag: &mut Diagnostics,
    kinds: &Kinds,
    bits: [usize; 3],
    area: Option<&mut Vec<Vec<[i64; 2]>>>,
) -> Result<Vec<Level>, PipelineError> {
    let g = &cfg.storeys;
    let sem = input.semantic;
    let ([floor, ceiling, walls], area_cells) =
        class_points(sem, kinds, bits, g.cell, area.is_some());
    if let Some(a) = area {
        *a = area_cells;
    }
    let (fz, ceiling_z) = (&floor.z, &ceiling.z);
    let min = ((g.min_share * fz.len() as f64).ceil() as usize).max(cfg.characteristics.min_points);
    let mut levels: Vec<Level> = Vec::new();
    if g.enabled {
        for (at, _) in peaks(fz, g.bin, min, 4.0 * g.band) {
            let (z, n) = refine(fz, at, g.band);
            tracing::debug!("floor peak at {at:.3}: {n} points at {z:.3} (need {min})");
            let area = count_cells(floor.cells_where(move |h| (h - z).abs() <= g.band)) as f64
                * g.cell
                * g.cell;
            if n >= min && area >= g.min_area {
                levels.push(Level {
                    floor: z,
                    floor_points: n,
                    floor_area: area,
                    ceiling: None,
                    coverage: 1.0,
                });
            }
        }
    }
    if levels.is_empty() {
        // One storey: its floor where most floor points are, else at the lowest wall point.
        let (z, n) = match peaks(fz, g.bin, 1, 4.0 * g.band).first() {
            Some(&(at, _)) => refine(fz, at, g.band),
            None => (lowest_wall(sem, kinds, bits[2]), 0),
        };
        levels.push(Level {
            floor: if z.is_finite() { z } else { 0.0 },
            floor_points: n,
            floor_area: 0.0,
            ceiling: None,
            coverage: 1.0,
        });
    }
    levels.sort_by(|a, b| a.floor.total_cmp(&b.floor));
    // Levels too close to be two storeys: a weak one is dropped, comparable ones overlap.
    while let Some(k) =
        (1..levels.len()).find(|&k| levels[k].floor - levels[k - 1].floor < g.min_height)
    {
        let (a, b) = (&levels[k - 1], &levels[k]);
        let (strong, weak) = if a.floor_points >= b.floor_points {
            (k - 1, k)
        } else {
            (k, k - 1)
        };
        let (s, w) = (&levels[strong], &levels[weak]);
        if (w.floor_points as f64) < g.dominance * s.floor_points as f64 {
            diag.warn(format!(
                "floor points at {:.2} m ({} points over {:.0} m²) lie {:.2} m from the floor at {:.2} m ({} points), closer than storeys.min_height ({} m): taken as part of that storey, not a storey of their own",
                w.floor, w.floor_points, w.floor_area, (w.floor - s.floor).abs(), s.floor, s.floor_points, g.min_height
            ));
            levels.remove(weak);
        } else {
            // Comparable floors closer than a storey's height over the same plan cannot be
            // told apart at one height; beside each other in plan, or one over a small part of
            // the other, they are a split level, a gallery or a loft (its floor seen from a
            // station above it): one storey from the lower, its rooms on their own floors.
            let (za, zb) = (a.floor, b.floor);
            let cells = |z: f64| -> std::collections::BTreeSet<[i64; 2]> {
                floor
                    .cells_where(move |h| (h - z).abs() <= g.band)
                    .collect()
            };
            let (ca, cb) = (cells(za), cells(zb));
            let shared = ca.intersection(&cb).count() as f64 / ca.len().max(cb.len()).max(1) as f64;
            if shared > g.max_shared_plan {
                return Err(PipelineError::Storeys(format!(
                    "floor levels at {:.2} m ({} points) and {:.2} m ({} points) are {:.2} m apart, less than storeys.min_height ({} m), neither is a small part of the other (storeys.dominance {}) and they share {:.0} % of their plan (storeys.max_shared_plan {}): the storeys overlap and cannot be separated at one height",
                    a.floor, a.floor_points, b.floor, b.floor_points, b.floor - a.floor, g.min_height, g.dominance, 100.0 * shared, g.max_shared_plan
                )));
            }
            diag.warn(format!(
                "floor levels at {:.2} m ({} points) and {:.2} m ({} points) are {:.2} m apart, less than storeys.min_height ({} m), and neither is a small part of the other (storeys.dominance {}): taken as one storey from {:.2} m, its rooms on either floor (a split level, a gallery or a loft); split the cloud by hand if they are two storeys",
                a.floor, a.floor_points, b.floor, b.floor_points, b.floor - a.floor, g.min_height, g.dominance, a.floor
            ));
            levels.remove(k);
        }
    }
    // Each storey's ceiling: the highest strong peak of the ceiling points between its floor
    // and the next.
    let n = levels.len();
    for k in 0..n {
        let lo = levels[k].floor + g.min_height / 2.0;
        let hi = levels
            .get(k + 1)
            .map_or(f64::INFINITY, |l| l.floor - g.band);
        let cz: Vec<f64> = ceiling_z
            .iter()
            .copied()
            .filter(|&z| z > lo && z < hi)
            .collect();
        let need = ((g.ceiling_share * cz.len() as f64).ceil() as usize)
            .max(cfg.characteristics.min_points);
        let top = peaks(&cz, g.bin, need, 4.0 * g.band)
            .into_iter()
            .map(|(at, _)| refine(&cz, at, g.band))
            .filter(|&(_, c)| c >= need)
            .map(|(z, _)| z)
            .fold(f64::NEG_INFINITY, f64::max);
        levels[k].ceiling = top.is_finite().then_some(top);
    }
    // How much of each storey's plan its floor covers.
    let cuts = cut_heights(&levels, g);
    for (k, level) in levels.iter_mut().enumerate() {
        let (lo, hi) = range(&cuts, k);
        let at = level.floor;
        let on_floor = move |z: f64| (z - at).abs() <= g.band;
        let inside = move |z: f64| z >= lo && z < hi;
        let fl = count_cells(floor.cells_where(on_floor));
        let plan = count_cells(
            floor
                .cells_where(on_floor)
                .chain(ceiling.cells_where(inside))
                .chain(walls.cells_where(inside)),
        );
        level.coverage = if plan == 0 {
            1.0
        } else {
            fl as f64 / plan as f64
        };
    }
    Ok(levels)
}

/// The heights at which the cloud is cut between storeys `k` and `k + 1`.
fn cut_heights(levels: &[Level], g: &StoreyConfig) -> Vec<f64> {
    levels
        .windows(2)
        .map(|w| match w[0].ceiling {
            Some(c) if c < w[1].floor => (c + w[1].floor) / 2.0,
            _ => w[1].floor - g.cut_margin,
        })
        .collect()
}

/// Storey `k`'s height range between the cuts.
fn range(cuts: &[f64], k: usize) -> (f64, f64) {
    (
        if k == 0 {
            f64::NEG_INFINITY
        } else {
            cuts[k - 1]
        },
        cuts.get(k).copied().unwrap_or(f64::INFINITY),
    )
}

/// Which storey a height belongs to (non-finite heights: the lowest).
fn storey_at(cuts: &[f64], z: f64) -> usize {
    if !z.is_finite() {
        return 0;
    }
    cuts.iter().take_while(|&&c| z >= c).count()
}

/// The points of one storey, with the labels a clash renamed.
fn split(c: Points, cuts: &[f64], parts: usize) -> Vec<PointCloud> {
    let mut out: Vec<PointCloud> = (0..parts)
        .map(|_| PointCloud {
            labels: c.labels.clone(),
            ..PointCloud::default()
        })
        .collect();
    for i in 0..c.len() {
        out[storey_at(cuts, c.z[i])].push([c.x[i], c.y[i], c.z[i]], c.class[i], c.space[i]);
    }
    out
}

/// Labelled points per label index of each storey's clouds (the space-wise cloud if given).
fn label_counts(parts: &[(PointCloud, Option<PointCloud>)]) -> Vec<BTreeMap<u32, usize>> {
    parts
        .iter()
        .map(|(sem, sp)| {
            let c = sp.as_ref().unwrap_or(sem);
            let mut m = BTreeMap::new();
            for &s in &c.space {
                if s != NO_SPACE {
                    *m.entry(s).or_insert(0) += 1;
                }
            }
            m
        })
        .collect()
}

/// Renames `from` to `to` in a cloud.
fn rename(c: &mut PointCloud, from: u32, to: Label) {
    let k = c.labels.intern(to);
    for s in &mut c.space {
        if *s == from {
            *s = k;
        }
    }
}

/// The adjacency among the labels of one storey (`present`, with their names on it).
fn adjacency_of(adj: &Adjacency, present: &BTreeMap<Label, Label>) -> Adjacency {
    let find = |l: &Label| -> Option<Label> {
        if let Some(v) = present.get(l) {
            return Some(v.clone());
        }
        let n = l.trailing_number()?;
        let hits: Vec<&Label> = present
            .keys()
            .filter(|k| k.trailing_number() == Some(n))
            .collect();
        (hits.len() == 1).then(|| present[hits[0]].clone())
    };
    let mut out = Adjacency::default();
    let mut map = vec![None; adj.labels.len()];
    for (i, l) in adj.labels.iter().enumerate() {
        if let Some(to) = find(l) {
            map[i] = Some(out.labels.len());
            out.labels.push(to);
        }
    }
    for &(a, b) in &adj.pairs {
        if let (Some(x), Some(y)) = (map[a], map[b]) {
            if x != y {
                out.pairs.insert((x.min(y), x.max(y)));
            }
        }
    }
    out
}

/// [`reconstruct_building_with`] without progress.
pub fn reconstruct_building(input: &Input, cfg: &Config) -> Result<Reconstruction, PipelineError> {
    reconstruct_building_with(input, cfg, &mut |_| {})
}

/// The building of `input`: its storeys found, each reconstructed, the slabs measured (see
/// the module's documentation). `progress` is called as [`crate::reconstruct_with`] calls it (once
/// per stage of a one-storey cloud; with several storeys, once per stage when all are done).
pub fn reconstruct_building_with(
    input: &Input,
    cfg: &Config,
    progress: &mut dyn FnMut(&'static str),
) -> Result<Reconstruction, PipelineError> {
    reconstruct_building_prescanned(input, cfg, progress, None)
}

/// [`reconstruct_building_with`], with the first passes over the semantic cloud made while it
/// was read ([`crate::prescan`]); they are used only when they are of this cloud, and the
/// model is the same either way.
pub fn reconstruct_building_prescanned(
    input: &Input,
    cfg: &Config,
    progress: &mut dyn FnMut(&'static str),
    prescan: Option<crate::prescan::Prescan>,
) -> Result<Reconstruction, PipelineError> {
    cfg.validate().map_err(PipelineError::Config)?;
    let t = Instant::now();
    let own_spaces = input.spaces.is_none();
    let (mut pre_kinds, spans) =
        match prescan.and_then(|p| p.take(input.semantic.len(), own_spaces)) {
            Some((k, s)) => (Some(k), Some(s)),
            None => (None, None),
        };
    // Sanitized once: the stages of each storey read the clean points (and one storey the
    // clean input itself), with its warnings first.
    let mut scratch = Diagnostics::default();
    let clean = crate::sanitize::Clean::new_spanned(input, cfg, &mut scratch, spans.as_deref())?;
    let ci = clean.input();
    let mut found = Diagnostics::default();
    // `prepare`'s split of the (sanitized, so finite) cloud: its wall, floor and ceiling kinds
    // (bits 0, 1, 2) are detection's, and a one-storey cloud hands it on to `prepare`. The
    // prescan's is that split when the sanitizer dropped nothing.
    if ci.semantic.len() != input.semantic.len() {
        pre_kinds = None;
    }
    let kinds = match pre_kinds {
        Some(k) => k,
        None => crate::scene::class_kinds(ci.semantic, own_spaces),
    };
    // The cells `prepare` measures the plan area by, gathered in detection's pass.
    let pc = &cfg.prepare;
    let by_area = [
        pc.wall_points_per_m2,
        pc.surface_points_per_m2,
        pc.space_points_per_m2,
    ]
    .iter()
    .any(|&d| d > 0.0);
    let mut area = Vec::new();
    let levels = if ci.semantic.is_empty() {
        Vec::new()
    } else {
        detect_in(
            &ci,
            cfg,
            &mut found,
            &kinds,
            [1, 2, 0],
            by_area.then_some(&mut area),
        )?
    };
    if levels.len() <= 1 {
        let kinds = if by_area && !ci.semantic.is_empty() {
            kinds.with_plan_area(&area)
        } else {
            kinds
        };
        // One storey: the clean input as it is, through the pipeline unchanged.
        let found_s = t.elapsed().as_secs_f64();
        let mut r = reconstruct_clean(&ci, cfg, scratch, progress, Some(kinds))?;
        for w in found.warnings {
            r.diagnostics.warn(w);
        }
        finish(&mut r, &levels, cfg, found_s, Vec::new());
        return Ok(r);
    }
    drop(kinds);
    let g = &cfg.storeys;
    let cuts = cut_heights(&levels, g);
    let n = levels.len();
    let sems = split(ci.semantic, &cuts, n);
    let sps: Vec<Option<PointCloud>> = match ci.spaces {
        Some(sp) => split(sp, &cuts, n).into_iter().map(Some).collect(),
        None => vec![None; n],
    };
    let mut parts: Vec<(PointCloud, Option<PointCloud>)> = sems.into_iter().zip(sps).collect();
    // Labels on two storeys.
    let counts = label_counts(&parts);
    let min = cfg.characteristics.min_points.max(1);
    let labels = &ci.spaces.unwrap_or(ci.semantic).labels;
    let mut clashes: BTreeMap<u32, Vec<usize>> = BTreeMap::new();
    for (k, c) in counts.iter().enumerate() {
        for (&s, &m) in c {
            if m >= min {
                clashes.entry(s).or_default().push(k);
            }
        }
    }
    clashes.retain(|_, v| v.len() > 1);
    if !clashes.is_empty() {
        let list: Vec<String> = clashes
            .iter()
            .map(|(&s, ks)| {
                let names: Vec<String> = ks.iter().map(|&k| storey_name(k)).collect();
                format!("{} ({})", labels.get(s), names.join(", "))
            })
            .collect();
        match g.label_clash {
            LabelClash::Error => {
                return Err(PipelineError::Storeys(format!(
                    "space labels used on more than one storey: {} (storeys.label_clash = \"error\"; \"prefix\" names them after their storeys)",
                    list.join("; ")
                )))
            }
            LabelClash::Prefix => {
                found.warn(format!(
                    "space labels used on more than one storey are prefixed with their storey's name (Level k/label): {}",
                    list.join("; ")
                ));
                for (&s, ks) in &clashes {
                    for &k in ks {
                        let to = Label::Text(format!("{}/{}", storey_name(k), labels.get(s)));
                        let (sem, sp) = &mut parts[k];
                        match sp {
                            Some(sp) => rename(sp, s, to),
                            None => rename(sem, s, to),
                        }
                    }
                }
            }
        }
    }
    // Reader warnings and unknown class codes once, on the lowest storey.
    parts[0].0.unknown_codes = ci.semantic.unknown_codes.clone();
    let adjacencies: Vec<Option<Adjacency>> = parts
        .iter()
        .map(|(sem, sp)| {
            let adj = ci.adjacency?;
            let c = sp.as_ref().unwrap_or(sem);
            let mut present = BTreeMap::new();
            let mut seen = BTreeSet::new();
            for &s in &c.space {
                if s != NO_SPACE && seen.insert(s) {
                    let name = c.labels.get(s).clone();
                    // A prefixed label answers to the matrix's plain one.
                    let plain = match &name {
                        Label::Text(t) => t
                            .split_once('/')
                            .filter(|(p, _)| p.starts_with("Level "))
                            .map(|(_, l)| Label::parse(l))
                            .unwrap_or_else(|| name.clone()),
                        _ => name.clone(),
                    };
                    present.insert(plain, name);
                }
            }
            Some(adjacency_of(adj, &present))
        })
        .collect();
    let found_s = t.elapsed().as_secs_f64();
    // Regularised once, when the storeys are joined (their final ids in its report).
    let mut each = cfg.clone();
    each.regularise.enabled = false;
    let runs: Vec<Result<Reconstruction, PipelineError>> = parts
        .par_iter()
        .zip(adjacencies.par_iter())
        .map(|((sem, sp), adj)| {
            // The storey's points are the clean input's: not sanitized again.
            reconstruct_clean(
                &Input {
                    semantic: sem.view(),
                    spaces: sp.as_ref().map(PointCloud::view),
                    adjacency: adj.as_ref(),
                },
                &each,
                Diagnostics::default(),
                &mut |_| {},
                None,
            )
        })
        .collect();
    let mut diag = Diagnostics::default();
    for w in scratch.warnings.into_iter().chain(found.warnings) {
        diag.warn(w);
    }
    let mut kept_levels = Vec::new();
    let mut models = Vec::new();
    let mut first_error = None;
    for (k, r) in runs.into_iter().enumerate() {
        let name = storey_name(k);
        match r {
            Ok(r) => {
                let d = r.diagnostics;
                for w in d.warnings {
                    diag.warnings.push(format!("{name}: {w}"));
                }
                for s in d.stages {
                    match diag.stages.iter_mut().find(|x| x.name == s.name) {
                        Some(x) => {
                            x.seconds += s.seconds;
                            x.note = format!("{}; {name}: {}", x.note, s.note);
                        }
                        None => diag.stages.push(StageReport {
                            note: format!("{name}: {}", s.note),
                            ..s
                        }),
                    }
                }
                diag.characteristics.extend(d.characteristics);
                for f in d.faces {
                    diag.faces.push(format!("{name}: {f}"));
                }
                for o in d.overlaps {
                    diag.overlaps.push(format!("{name}: {o}"));
                }
                if models.is_empty() {
                    diag.angle_deg = d.angle_deg;
                    diag.origin = d.origin;
                }
                kept_levels.push((k, levels[k].clone()));
                models.push(r.model);
            }
            Err(e) => {
                diag.warnings.push(format!(
                    "{name} (floor at {:.2} m): no model: {e}; left out",
                    levels[k].floor
                ));
                first_error.get_or_insert(e);
            }
        }
    }
    if models.is_empty() {
        return Err(first_error.unwrap_or(PipelineError::NoRooms { min }));
    }
    for s in crate::STAGES {
        progress(s);
    }
    let model = crate::regularised(join(models, &kept_levels), cfg, &mut diag)?;
    let mut r = Reconstruction {
        model,
        diagnostics: diag,
    };
    let indices: Vec<usize> = kept_levels.iter().map(|(k, _)| *k).collect();
    let lv: Vec<Level> = kept_levels.into_iter().map(|(_, l)| l).collect();
    finish(&mut r, &lv, cfg, found_s, indices);
    Ok(r)
}

/// The storeys' models as one: ids numbered on, every element naming its storey.
fn join(models: Vec<Model>, levels: &[(usize, Level)]) -> Model {
    let mut out = Model::default();
    for (m, (k, _)) in models.into_iter().zip(levels) {
        let name = storey_name(*k);
        let (ns, nw, no) = (out.spaces.len(), out.walls.len(), out.openings.len());
        let ren = |prefix: &str, map: &BTreeMap<String, String>, id: &str| {
            map.get(id)
                .cloned()
                .unwrap_or_else(|| format!("{prefix}?{id}"))
        };
        let smap: BTreeMap<String, String> = m
            .spaces
            .iter()
            .enumerate()
            .map(|(i, s)| (s.id.clone(), format!("S{}", ns + i + 1)))
            .collect();
        let wmap: BTreeMap<String, String> = m
            .walls
            .iter()
            .enumerate()
            .map(|(i, w)| (w.id.clone(), format!("W{}", nw + i + 1)))
            .collect();
        let omap: BTreeMap<String, String> = m
            .openings
            .iter()
            .enumerate()
            .map(|(i, o)| (o.id.clone(), format!("O{}", no + i + 1)))
            .collect();
        for mut s in m.spaces {
            s.id = ren("S", &smap, &s.id);
            s.storey = Some(name.clone());
            out.spaces.push(s);
        }
        for mut w in m.walls {
            w.id = ren("W", &wmap, &w.id);
            w.spaces = w.spaces.iter().map(|s| ren("S", &smap, s)).collect();
            w.storey = Some(name.clone());
            out.walls.push(w);
        }
        for mut o in m.openings {
            o.id = ren("O", &omap, &o.id);
            o.wall = ren("W", &wmap, &o.wall);
            o.spaces = o.spaces.iter().map(|s| ren("S", &smap, s)).collect();
            o.storey = Some(name.clone());
            out.openings.push(o);
        }
        out.adjacency.extend(m.adjacency);
        for mut c in m.connectivity {
            c.door = ren("O", &omap, &c.door);
            c.spaces = c.spaces.iter().map(|s| ren("S", &smap, s)).collect();
            out.connectivity.push(c);
        }
    }
    out
}

/// The storeys and slabs of a reconstruction whose storeys are `levels` (by `indices`, or
/// 0, 1, ... when empty), and the `storeys` stage's report (its time: `found_s`, what finding
/// and splitting the storeys took, and the slabs').
fn finish(
    r: &mut Reconstruction,
    levels: &[Level],
    cfg: &Config,
    found_s: f64,
    indices: Vec<usize>,
) {
    let t = Instant::now();
    let g = &cfg.storeys;
    let m = &mut r.model;
    let single = indices.is_empty();
    let levels: Vec<Level> = if levels.is_empty() {
        let z = m
            .spaces
            .iter()
            .map(|s| s.floor_elevation)
            .fold(f64::INFINITY, f64::min);
        vec![Level {
            floor: if z.is_finite() { z } else { 0.0 },
            floor_points: 0,
            floor_area: 0.0,
            ceiling: None,
            coverage: 1.0,
        }]
    } else {
        levels.to_vec()
    };
    let index = |k: usize| if single { k } else { indices[k] };
    let mut storeys = Vec::new();
    for (k, l) in levels.iter().enumerate() {
        let name = storey_name(index(k));
        if single {
            for s in &mut m.spaces {
                s.storey = Some(name.clone());
            }
            for w in &mut m.walls {
                w.storey = Some(name.clone());
            }
            for o in &mut m.openings {
                o.storey = Some(name.clone());
            }
        }
        let tallest = m
            .spaces
            .iter()
            .filter(|s| s.storey.as_deref() == Some(name.as_str()))
            .map(|s| s.floor_elevation + s.height)
            .fold(f64::NEG_INFINITY, f64::max);
        let top = l.ceiling.or(tallest.is_finite().then_some(tallest));
        storeys.push(Storey {
            index: storeys.len(),
            name,
            elevation: l.floor,
            height: top.map_or(0.0, |c| round4((c - l.floor).max(0.0))),
        });
    }
    m.storeys = storeys.clone();
    let mut warnings = Vec::new();
    for (k, l) in levels.iter().enumerate() {
        if l.floor_points > 0 && l.coverage < g.warn_coverage {
            warnings.push(format!(
                "{}: its floor is seen over only {:.0} % of its plan ({:.0} m² of floor points; storeys.warn_coverage {:.0} %): a half-scanned floor; the storey's floor is taken at {:.2} m from what is seen",
                storeys[k].name,
                l.coverage * 100.0,
                l.floor_area,
                g.warn_coverage * 100.0,
                l.floor
            ));
        }
    }
    // Slabs.
    let mut slabs = Vec::new();
    for (k, l) in levels.iter().enumerate() {
        let part = m.storey_part(&storeys[k].name);
        let outlines = outline(&part, g);
        if outlines.is_empty() {
            continue;
        }
        let below = k.checked_sub(1).and_then(|b| levels[b].ceiling);
        let (thickness, source) = match below {
            Some(c) => {
                let t = l.floor - c;
                if (g.min_slab..=g.max_slab).contains(&t) {
                    (round4(t), Source::Measured)
                } else {
                    warnings.push(format!(
                        "{}: the gap of {:.2} m from the ceiling below to its floor is outside storeys.min_slab to storeys.max_slab ({} to {} m); its floor slab is taken {} m thick (assumed)",
                        storeys[k].name, t, g.min_slab, g.max_slab, g.slab_thickness
                    ));
                    (g.slab_thickness, Source::Assumed)
                }
            }
            None => (g.slab_thickness, Source::Assumed),
        };
        for poly in &outlines {
            slabs.push(Slab {
                id: String::new(),
                kind: SlabKind::Floor,
                storey: storeys[k].name.clone(),
                polygon: poly.clone(),
                top: l.floor,
                thickness,
                thickness_source: source,
            });
        }
        if k + 1 == levels.len() {
            if let Some(c) = l.ceiling {
                for poly in &outlines {
                    slabs.push(Slab {
                        id: String::new(),
                        kind: SlabKind::Roof,
                        storey: storeys[k].name.clone(),
                        polygon: poly.clone(),
                        top: c + g.slab_thickness,
                        thickness: g.slab_thickness,
                        thickness_source: Source::Assumed,
                    });
                }
            }
        }
    }
    for (i, s) in slabs.iter_mut().enumerate() {
        s.id = format!("F{}", i + 1);
    }
    let note = format!(
        "{} storeys ({}), {} slabs ({} measured)",
        storeys.len(),
        storeys
            .iter()
            .map(|s| format!("{:.2} m", s.elevation + 0.0).replace("-0.00", "0.00"))
            .collect::<Vec<_>>()
            .join(", "),
        slabs.len(),
        slabs
            .iter()
            .filter(|s| s.thickness_source == Source::Measured)
            .count()
    );
    m.storeys = storeys;
    m.slabs = slabs;
    for w in warnings {
        r.diagnostics.warn(w);
    }
    let seconds = found_s + t.elapsed().as_secs_f64();
    tracing::info!(stage = "storeys", ms = seconds * 1e3, "{note}");
    r.diagnostics.stages.insert(
        0,
        StageReport {
            name: "storeys",
            seconds,
            note,
        },
    );
}

fn round4(v: f64) -> f64 {
    (v * 1e4).round() / 1e4
}

/// The outline of a storey: the union of its spaces and its walls (grown at their ends by
/// half their thickness, so corners close), closed by `storeys.outline_close` (mitred, so
/// right angles stay right angles), simplified; one polygon per part of at least 1 m²,
/// counter-clockwise, in the model's coordinates, largest first.
pub fn outline(m: &Model, g: &StoreyConfig) -> Vec<Vec<[f64; 2]>> {
    use geo::{Area, BooleanOps, Buffer, Simplify};
    let pts = m
        .spaces
        .iter()
        .flat_map(|s| s.polygon.iter().copied())
        .chain(m.walls.iter().flat_map(|w| w.axis));
    let o = pts.fold([f64::INFINITY; 2], |a, p| [a[0].min(p[0]), a[1].min(p[1])]);
    if !o[0].is_finite() {
        return Vec::new();
    }
    let o = [o[0].floor(), o[1].floor()];
    let poly = |v: Vec<[f64; 2]>| {
        geo::Polygon::new(
            geo::LineString::from(
                v.iter()
                    .map(|p| (p[0] - o[0], p[1] - o[1]))
                    .collect::<Vec<_>>(),
            ),
            vec![],
        )
    };
    let mut parts: Vec<geo::Polygon<f64>> = Vec::new();
    for s in &m.spaces {
        if s.polygon.len() >= 3 && s.polygon.iter().flatten().all(|v| v.is_finite()) {
            parts.push(poly(s.polygon.clone()));
        }
    }
    for w in &m.walls {
        let (p, q) = (w.axis[0], w.axis[1]);
        let len = spacewise_model::geom::dist(p, q);
        if !(len > 1e-6 && len.is_finite() && w.thickness.is_finite() && w.thickness > 0.0) {
            continue;
        }
        let u = [(q[0] - p[0]) / len, (q[1] - p[1]) / len];
        let e = w.thickness / 2.0;
        let n = [-u[1] * w.thickness / 2.0, u[0] * w.thickness / 2.0];
        let (a, b) = (
            [p[0] - u[0] * e, p[1] - u[1] * e],
            [q[0] + u[0] * e, q[1] + u[1] * e],
        );
        parts.push(poly(vec![
            [a[0] - n[0], a[1] - n[1]],
            [b[0] - n[0], b[1] - n[1]],
            [b[0] + n[0], b[1] + n[1]],
            [a[0] + n[0], a[1] + n[1]],
        ]));
    }
    let mut union = geo::MultiPolygon::<f64>::new(Vec::new());
    for p in parts {
        union = union.union(&geo::MultiPolygon::new(vec![p]));
    }
    if g.outline_close > 0.0 {
        use geo::algorithm::buffer::{BufferStyle, LineJoin};
        let style = |d: f64| BufferStyle::new(d).line_join(LineJoin::Miter(4.0));
        let grown = union.buffer_with_style(style(g.outline_close));
        // Holes go before shrinking back: the outline is the outer ring.
        let filled = geo::MultiPolygon::new(
            grown
                .0
                .iter()
                .map(|p| geo::Polygon::new(p.exterior().clone(), vec![]))
                .collect(),
        );
        union = filled.buffer_with_style(style(-g.outline_close));
    }
    let mut out: Vec<(f64, Vec<[f64; 2]>)> = union
        .0
        .iter()
        .filter(|p| p.unsigned_area() >= 1.0)
        .map(|p| {
            let ring = geo::Polygon::new(p.exterior().clone(), vec![]).simplify(g.outline_simplify);
            let mut v: Vec<[f64; 2]> = ring
                .exterior()
                .points()
                .map(|c| [c.x() + o[0], c.y() + o[1]])
                .collect();
            if v.len() > 1 && v.first() == v.last() {
                v.pop();
            }
            (p.unsigned_area(), spacewise_model::geom::ccw(v))
        })
        .filter(|(_, v)| v.len() >= 3)
        .collect();
    out.sort_by(|a, b| b.0.total_cmp(&a.0));
    out.into_iter().map(|(_, v)| v).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn peaks_of_two_floors() {
        let mut z = Vec::new();
        for i in 0..10_000 {
            z.push((i % 7) as f64 * 0.002);
            z.push(3.3 + (i % 5) as f64 * 0.002);
        }
        let p = peaks(&z, 0.02, 100, 0.2);
        assert_eq!(p.len(), 2, "{p:?}");
        assert!(p.iter().any(|&(z, _)| (z - 0.01).abs() < 0.02), "{p:?}");
        assert!(p.iter().any(|&(z, _)| (z - 3.31).abs() < 0.02), "{p:?}");
        assert!(peaks(&[], 0.02, 1, 0.2).is_empty());
        assert_eq!(peaks(&[1e300, -1e300], 0.02, 1, 0.2).len(), 2);
    }
}
