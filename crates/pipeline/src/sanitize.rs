//! Input validation: the coordinates every stage may trust.
//!
//! The stages size grids, histograms and summed-area tables from the data's extent, so one
//! stray point decides their cost: a wall point at x = 1e9 asked for 40 GB, at 1e20 a stage
//! panicked. Before anything is allocated for them, [`Clean::new`] keeps only the points whose
//! coordinates are finite, within `sanitize.max_coordinate` of zero and within
//! `sanitize.extent` of the data's robust centre (the median of x, y and z, over an even
//! sample), and whose space index names a label of their cloud. What it drops it counts in
//! one warning per cause and cloud. A clean input is passed on as it is (its borrowed columns,
//! no copy; a cloud with points dropped is a copy of the rest); columns of
//! different lengths and an input with no acceptable point are errors. Warnings the readers
//! left in the clouds (skipped files, ...) go into the diagnostics here too.
//!
//! ```
//! use spacewise_cloud::{Class, PointCloud, NO_SPACE};
//! use spacewise_pipeline::{sanitize::Clean, Config, Diagnostics, Input};
//! let mut c = PointCloud::default();
//! for i in 0..100 {
//!     c.push([i as f64 * 0.1, 0.0, 1.0], Class::Wall, NO_SPACE);
//! }
//! c.push([1e9, 0.0, 1.0], Class::Wall, NO_SPACE);
//! let mut diag = Diagnostics::default();
//! let input = Input { semantic: c.view(), spaces: None, adjacency: None };
//! let clean = Clean::new(&input, &Config::default(), &mut diag).unwrap();
//! assert_eq!(clean.input().semantic.len(), 100);
//! assert!(diag.warnings[0].contains("1 point"));
//! ```

use crate::prescan::Span;
use crate::{Config, Diagnostics, Input, PipelineError};
use rayon::prelude::*;
use spacewise_cloud::{Adjacency, PointCloud, Points, NO_SPACE};
use std::borrow::Cow;

/// The input with every point the stages cannot trust dropped.
#[derive(Debug, Clone)]
pub struct Clean<'a> {
    semantic: Cloud<'a>,
    spaces: Option<Cloud<'a>>,
    adjacency: Option<Cow<'a, Adjacency>>,
}

/// One cloud of the input: its columns as given, or a copy without the points at fault.
#[derive(Debug, Clone)]
enum Cloud<'a> {
    Borrowed(Points<'a>),
    Owned(PointCloud),
}

impl Cloud<'_> {
    fn view(&self) -> Points<'_> {
        match self {
            Cloud::Borrowed(p) => *p,
            Cloud::Owned(c) => c.view(),
        }
    }
}

/// Why a point was dropped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Fault {
    NotFinite,
    Absurd,
    Far,
    BadSpace,
}

/// Points per fault, in the order of [`Fault`].
type Counts = [usize; 4];

impl<'a> Clean<'a> {
    /// Checks `input` against `cfg.sanitize`, noting what was dropped in `diag`.
    pub fn new(
        input: &Input<'a>,
        cfg: &Config,
        diag: &mut Diagnostics,
    ) -> Result<Clean<'a>, PipelineError> {
        Clean::new_spanned(input, cfg, diag, None)
    }

    /// [`Clean::new`], with the bounds of the semantic cloud's chunks of
    /// [`crate::scene::CHUNK`] points when a [`crate::prescan::Prescan`] made them: a chunk
    /// whose bounds pass is not read again.
    pub(crate) fn new_spanned(
        input: &Input<'a>,
        cfg: &Config,
        diag: &mut Diagnostics,
        spans: Option<&[Span]>,
    ) -> Result<Clean<'a>, PipelineError> {
        let s = &cfg.sanitize;
        check_columns(input.semantic, "semantic cloud")?;
        if let Some(sp) = input.spaces {
            check_columns(sp, "space-wise cloud")?;
        }
        for c in std::iter::once(input.semantic).chain(input.spaces) {
            for w in c.warnings {
                diag.warn(w.clone());
            }
        }
        if input.semantic.is_empty() {
            return Ok(Clean {
                semantic: Cloud::Borrowed(input.semantic),
                spaces: input.spaces.map(Cloud::Borrowed),
                adjacency: input.adjacency.map(Cow::Borrowed),
            });
        }
        let centre = centre(input.semantic, s.max_coordinate).ok_or_else(|| {
            PipelineError::Input(format!(
                "the semantic cloud has no point with finite coordinates within {} m of zero (sanitize.max_coordinate)",
                s.max_coordinate
            ))
        })?;
        let fault = |c: &Points, i: usize| -> Option<Fault> {
            let p = [c.x[i], c.y[i], c.z[i]];
            if p.iter().any(|v| !v.is_finite()) {
                Some(Fault::NotFinite)
            } else if p.iter().any(|v| v.abs() > s.max_coordinate) {
                Some(Fault::Absurd)
            } else if (0..3).any(|k| (p[k] - centre[k]).abs() > s.extent) {
                Some(Fault::Far)
            } else if c.space[i] != NO_SPACE && c.space[i] as usize >= c.labels.len() {
                Some(Fault::BadSpace)
            } else {
                None
            }
        };
        let mut clean_cloud = |c: Points<'a>, what: &str, spans: Option<&[Span]>| -> Cloud<'a> {
            // Chunks checked without branches first (no point at fault, as in almost every
            // cloud: nothing to count), by their bounds when they are known, the points of
            // the others classified one by one.
            let chunk = if spans.is_some() {
                crate::scene::CHUNK
            } else {
                1 << 14
            };
            let counts: Counts = (0..c.len().div_ceil(chunk))
                .into_par_iter()
                .map(|k| {
                    let r = k * chunk..((k + 1) * chunk).min(c.len());
                    let good = match spans {
                        Some(sp) => {
                            sp[k].all_good(centre, s.max_coordinate, s.extent, c.labels.len())
                        }
                        None => all_good(&c, r.clone(), centre, s.max_coordinate, s.extent),
                    };
                    if good {
                        return [0; 4];
                    }
                    let mut n: Counts = [0; 4];
                    for i in r {
                        if let Some(f) = fault(&c, i) {
                            n[f as usize] += 1;
                        }
                    }
                    n
                })
                .reduce(|| [0; 4], |a, b| std::array::from_fn(|k| a[k] + b[k]));
            if counts.iter().all(|&n| n == 0) {
                return Cloud::Borrowed(c);
            }
            warn_dropped(diag, what, &counts, centre, cfg);
            let mut out = PointCloud {
                labels: c.labels.clone(),
                unknown_codes: c.unknown_codes.clone(),
                ..PointCloud::default()
            };
            for i in (0..c.len()).filter(|&i| fault(&c, i).is_none()) {
                out.push([c.x[i], c.y[i], c.z[i]], c.class[i], c.space[i]);
            }
            Cloud::Owned(out)
        };
        let spans =
            spans.filter(|sp| sp.len() == input.semantic.len().div_ceil(crate::scene::CHUNK));
        let semantic = clean_cloud(input.semantic, "semantic cloud", spans);
        let spaces = input
            .spaces
            .map(|sp| clean_cloud(sp, "space-wise cloud", None));
        let adjacency = input.adjacency.map(|a| clean_adjacency(a, diag));
        Ok(Clean {
            semantic,
            spaces,
            adjacency,
        })
    }

    /// The clean input, to hand to the stages.
    pub fn input(&self) -> Input<'_> {
        Input {
            semantic: self.semantic.view(),
            spaces: self.spaces.as_ref().map(Cloud::view),
            adjacency: self.adjacency.as_deref(),
        }
    }
}

/// Whether no point of `r` is at fault: each coordinate within `max` of zero and `extent` of
/// the centre (a coordinate that is not finite is neither), and the space index a label's or
/// none. The same test as the faults', without a branch per point.
fn all_good(
    c: &Points,
    r: std::ops::Range<usize>,
    centre: [f64; 3],
    max: f64,
    extent: f64,
) -> bool {
    let labels = c.labels.len();
    let near = |col: &[f64], m: f64| {
        col[r.clone()].iter().fold(true, |ok, &v| {
            ok & (v.abs() <= max) & ((v - m).abs() <= extent)
        })
    };
    let spaces = c.space[r.clone()].iter().fold(true, |ok, &s| {
        ok & ((s == NO_SPACE) | ((s as usize) < labels))
    });
    near(c.x, centre[0]) && near(c.y, centre[1]) && near(c.z, centre[2]) && spaces
}

fn check_columns(c: Points, what: &str) -> Result<(), PipelineError> {
    let n = [
        c.x.len(),
        c.y.len(),
        c.z.len(),
        c.class.len(),
        c.space.len(),
    ];
    if n.iter().any(|&k| k != n[0]) {
        return Err(PipelineError::Input(format!(
            "the {what}'s columns differ in length (x {}, y {}, z {}, class {}, space {}): fill every column for every point",
            n[0], n[1], n[2], n[3], n[4]
        )));
    }
    Ok(())
}

/// The median of x, y and z over an even sample of at most 65 536 points whose coordinates
/// are finite and within `max` of zero; `None` when there is no such point.
fn centre(c: Points, max: f64) -> Option<[f64; 3]> {
    let stride = c.len() / 65_536 + 1;
    let ok = |v: f64| v.is_finite() && v.abs() <= max;
    // The sample's coordinates read once, in parallel (scattered reads, one cache line each).
    let sample: Vec<[f64; 3]> = (0..c.len().div_ceil(stride))
        .into_par_iter()
        .with_min_len(1 << 12)
        .filter_map(|k| {
            let i = k * stride;
            let p = [c.x[i], c.y[i], c.z[i]];
            p.iter().all(|&v| ok(v)).then_some(p)
        })
        .collect();
    if sample.is_empty() {
        return None;
    }
    let median = |axis: usize| {
        let mut v: Vec<f64> = sample.iter().map(|p| p[axis]).collect();
        let k = v.len() / 2;
        *v.select_nth_unstable_by(k, f64::total_cmp).1
    };
    let (x, (y, z)) = rayon::join(|| median(0), || rayon::join(|| median(1), || median(2)));
    Some([x, y, z])
}

fn warn_dropped(diag: &mut Diagnostics, what: &str, n: &Counts, centre: [f64; 3], cfg: &Config) {
    let points = |k: usize| {
        if k == 1 {
            "1 point".to_string()
        } else {
            format!("{k} points")
        }
    };
    let s = &cfg.sanitize;
    let causes = [
        (
            Fault::NotFinite,
            "with coordinates that are not finite".to_string(),
        ),
        (
            Fault::Absurd,
            format!(
                "with a coordinate beyond {} m of zero (sanitize.max_coordinate)",
                s.max_coordinate
            ),
        ),
        (
            Fault::Far,
            format!(
                "farther than {} m from the data's median ({:.2}, {:.2}, {:.2}) (sanitize.extent)",
                s.extent, centre[0], centre[1], centre[2]
            ),
        ),
        (
            Fault::BadSpace,
            "with a space index that names no label".to_string(),
        ),
    ];
    for (f, cause) in causes {
        let k = n[f as usize];
        if k > 0 {
            diag.warn(format!("{what}: {} {cause} were dropped", points(k)));
        }
    }
}

/// The adjacency with pairs that name no label (or the same one twice) dropped.
fn clean_adjacency<'a>(a: &'a Adjacency, diag: &mut Diagnostics) -> Cow<'a, Adjacency> {
    let n = a.labels.len();
    let bad = |&(i, j): &(usize, usize)| i >= n || j >= n || i == j;
    let k = a.pairs.iter().filter(|p| bad(p)).count();
    if k == 0 {
        return Cow::Borrowed(a);
    }
    diag.warn(format!(
        "adjacency: {k} pairs that name no label or the same space twice were dropped"
    ));
    let mut out = a.clone();
    out.pairs.retain(|p| !bad(p));
    Cow::Owned(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use spacewise_cloud::Class;
    use spacewise_model::Label;

    fn room() -> PointCloud {
        let mut c = PointCloud::default();
        let s = c.labels.intern(Label::Int(1));
        for i in 0..200 {
            let t = i as f64 * 0.02;
            c.push([t, 0.0, 1.0], Class::Wall, NO_SPACE);
            c.push([t, 2.0, 0.0], Class::Floor, s);
        }
        c
    }

    fn clean(c: &PointCloud) -> (Option<usize>, Vec<String>) {
        let mut d = Diagnostics::default();
        let input = Input {
            semantic: c.view(),
            spaces: None,
            adjacency: None,
        };
        let r = Clean::new(&input, &Config::default(), &mut d)
            .ok()
            .map(|k| k.input().semantic.len());
        (r, d.warnings)
    }

    #[test]
    fn a_clean_cloud_is_not_copied() {
        let c = room();
        let mut d = Diagnostics::default();
        let input = Input {
            semantic: c.view(),
            spaces: None,
            adjacency: None,
        };
        let k = Clean::new(&input, &Config::default(), &mut d).unwrap();
        assert!(matches!(k.semantic, Cloud::Borrowed(_)));
        assert!(d.warnings.is_empty());
    }

    /// Issue 14: one wall point at 1e6 to 1e20 made the stages hang, ask for petabytes or
    /// panic; one floor point at 1e9 built a 2^28-cell grid.
    #[test]
    fn far_and_absurd_points_are_dropped_with_a_count() {
        for v in [1e6, 1e7, 1e9, 1e15, 1e18, 1e20, 1e300] {
            for class in [Class::Wall, Class::Floor] {
                let mut c = room();
                c.push([v, 0.5, 1.0], class, NO_SPACE);
                c.push([0.5, -v, 1.0], class, NO_SPACE);
                let (n, w) = clean(&c);
                assert_eq!(n, Some(400), "{v}");
                assert_eq!(w.len(), 1, "{w:?}");
                assert!(w[0].starts_with("semantic cloud: 2 points "), "{w:?}");
            }
        }
    }

    /// The lib's 4 x 3 m room, with `extra` points added.
    fn room_4x3(extra: &[([f64; 3], Class)]) -> PointCloud {
        let mut c = PointCloud::default();
        let s = c.labels.intern(Label::Int(1));
        for i in 0..80 {
            for j in 0..60 {
                c.push(
                    [i as f64 * 0.05 + 0.02, j as f64 * 0.05 + 0.02, 0.0],
                    Class::Floor,
                    s,
                );
            }
        }
        for k in 0..400 {
            let t = k as f64 * 0.01;
            for z in [0.5, 1.5, 2.5] {
                c.push([t, 0.0, z], Class::Wall, NO_SPACE);
                c.push([t, 3.0, z], Class::Wall, NO_SPACE);
                c.push([0.0, t * 0.75, z], Class::Wall, NO_SPACE);
                c.push([4.0, t * 0.75, z], Class::Wall, NO_SPACE);
            }
        }
        for (p, class) in extra {
            let space = if *class == Class::Floor { s } else { NO_SPACE };
            c.push(*p, *class, space);
        }
        c
    }

    /// Issue 14, end to end: one wall point at 1e6 made a 0.1 s run take 11 s, 1e7 hung in
    /// `orientation::score`, 1e9 to 1e18 asked for gigabytes to petabytes, 1e20 panicked at
    /// `orientation.rs:163`; one floor point at 1e9 built a 2^28-cell grid and 1e20 panicked at
    /// `geometry.rs:299`.
    #[test]
    fn one_far_point_neither_hangs_nor_panics_the_pipeline() {
        for v in [1e6, 1e7, 1e9, 1e15, 1e18, 1e20, 1e300] {
            for class in [Class::Wall, Class::Floor, Class::Ceiling] {
                let c = room_4x3(&[([v, 1.0, 1.0], class), ([1.0, -v, 1.0], class)]);
                let t = std::time::Instant::now();
                let input = Input {
                    semantic: c.view(),
                    spaces: None,
                    adjacency: None,
                };
                let out = crate::reconstruct(&input, &Config::default()).unwrap();
                assert!(t.elapsed().as_secs_f64() < 5.0, "{v} {class:?}");
                assert_eq!(out.model.walls.len(), 4, "{v} {class:?}");
                assert!(
                    out.diagnostics
                        .warnings
                        .iter()
                        .any(|w| w.contains("2 points")),
                    "{v} {class:?}: {:?}",
                    out.diagnostics.warnings
                );
            }
        }
    }

    /// The building's run sanitizes once: each warning of the input (a reader's, points
    /// dropped) is in its diagnostics once, not once per pass.
    #[test]
    fn a_building_warns_of_its_input_once() {
        let mut c = room_4x3(&[
            ([1e9, 1.0, 1.0], Class::Wall),
            ([f64::NAN, 1.0, 1.0], Class::Wall),
        ]);
        c.warnings.push("reader: a.txt: 3 lines skipped".into());
        let input = Input {
            semantic: c.view(),
            spaces: None,
            adjacency: None,
        };
        let out = crate::reconstruct_building(&input, &Config::default()).unwrap();
        let w = &out.diagnostics.warnings;
        let count = |s: &str| w.iter().filter(|w| w.contains(s)).count();
        assert_eq!(count("3 lines skipped"), 1, "{w:?}");
        assert_eq!(
            count("1 point with coordinates that are not finite"),
            1,
            "{w:?}"
        );
        assert_eq!(count("1 point with a coordinate beyond"), 1, "{w:?}");
        // As the one-storey pipeline gives them, in the same order.
        let one = crate::reconstruct(&input, &Config::default()).unwrap();
        assert_eq!(w[..3], one.diagnostics.warnings[..3]);
        assert_eq!(out.model.walls.len(), 4);
    }

    #[test]
    fn non_finite_points_and_bad_space_indices_are_dropped() {
        let mut c = room();
        c.push([f64::NAN, 0.0, 0.0], Class::Wall, NO_SPACE);
        c.push([0.0, f64::INFINITY, 0.0], Class::Wall, NO_SPACE);
        c.push([0.0, 0.0, 0.0], Class::Floor, 7);
        let (n, w) = clean(&c);
        assert_eq!(n, Some(400));
        assert_eq!(w.len(), 2, "{w:?}");
        assert!(w[0].contains("2 points with coordinates that are not finite"));
        assert!(w[1].contains("1 point with a space index"));
    }

    #[test]
    fn ragged_columns_and_hopeless_clouds_are_errors() {
        let mut c = room();
        c.x.pop();
        assert!(clean(&c).0.is_none());
        let mut c = PointCloud::default();
        c.push([1e12, 0.0, 0.0], Class::Wall, NO_SPACE);
        assert!(clean(&c).0.is_none());
    }

    #[test]
    fn adjacency_pairs_naming_no_label_are_dropped() {
        let c = room();
        let mut a = Adjacency::default();
        a.add(Label::Int(1), Label::Int(2));
        a.pairs.insert((0, 9));
        let mut d = Diagnostics::default();
        let input = Input {
            semantic: c.view(),
            spaces: None,
            adjacency: Some(&a),
        };
        let k = Clean::new(&input, &Config::default(), &mut d).unwrap();
        assert_eq!(k.input().adjacency.unwrap().pairs.len(), 1);
        assert_eq!(d.warnings.len(), 1);
    }
}
