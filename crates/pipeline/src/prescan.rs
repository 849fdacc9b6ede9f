//! The first passes over the semantic cloud, made while it is read.
//!
//! Sanitizing and `prepare`'s split by class each read every point once, after the read.
//! Both need only each point's own values, so a [`Prescan`] makes them run by run as a
//! reader hands the points on ([`spacewise_cloud::feed`]), on the core the reader leaves
//! idle: per chunk of [`crate::scene`]'s split its kinds' lists (what [`Kinds::split`] makes)
//! and the bounds of its coordinates and space indices (what the sanitizer checks a chunk
//! by). [`crate::reconstruct_building_prescanned`] uses them in place of the two passes
//! when they are of the cloud it is given (every point seen once, in order, none changed
//! since), and makes the passes itself when they are not. Either way the model is the same.
//!
//! ```
//! use spacewise_cloud::{text, ClassMap, PointCloud, Role};
//! use spacewise_pipeline::{prescan::Prescan, reconstruct_building, reconstruct_building_prescanned, Config, Input};
//! // A 4 x 3 m room: floor points in space 1 (class 1), wall points (class 3) on its sides.
//! let mut data = String::from("x y z class space\n");
//! for i in 0..80 { for j in 0..60 { data += &format!("{} {} 0 1 1\n", i as f64 * 0.05 + 0.02, j as f64 * 0.05 + 0.02); } }
//! for k in 0..400 {
//!     let t = k as f64 * 0.01;
//!     for z in [0.5, 1.5, 2.5] {
//!         for (x, y) in [(t, 0.0), (t, 3.0), (0.0, t * 0.75), (4.0, t * 0.75)] {
//!             data += &format!("{x} {y} {z} 3 0\n");
//!         }
//!     }
//! }
//! let (mut cloud, mut pre) = (PointCloud::default(), Prescan::new(true));
//! let opts = text::TextOptions::new(Role::Combined);
//! text::read_str_fed(&data, "room.txt", &opts, &ClassMap::thesis(), &mut cloud, Some(&mut pre)).unwrap();
//! assert!(pre.covers(cloud.len()));
//! let input = Input { semantic: cloud.view(), spaces: None, adjacency: None };
//! let fed = reconstruct_building_prescanned(&input, &Config::default(), &mut |_| {}, Some(pre)).unwrap();
//! assert_eq!(fed.model.walls.len(), 4);
//! assert_eq!(fed.model, reconstruct_building(&input, &Config::default()).unwrap().model);
//! ```

use crate::scene::{chunk_lists, class_bits, Kinds, CHUNK};
use spacewise_cloud::feed::{Run, RunSink};
use spacewise_cloud::NO_SPACE;

/// The bounds of one chunk's points, as the sanitizer checks them.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Span {
    /// The least and greatest x, y and z of the chunk's points (of those that are not NaN).
    pub lo: [f64; 3],
    pub hi: [f64; 3],
    /// Whether no coordinate is NaN.
    pub finite: bool,
    /// The greatest space index other than [`NO_SPACE`], if any.
    pub top_space: Option<u32>,
}

impl Span {
    fn of(run: &Run) -> Span {
        Span {
            lo: run.lo,
            hi: run.hi,
            finite: !run.nan,
            top_space: run.space.iter().filter(|&&s| s != NO_SPACE).max().copied(),
        }
    }

    /// Whether every point of the chunk passes the sanitizer: every coordinate within `max`
    /// of zero and `extent` of `centre`, every space index below `labels` (or none). The
    /// bounds decide it: a difference from the centre grows with the coordinate, also when
    /// rounded, so the greatest deviations are at the least and greatest values.
    pub(crate) fn all_good(&self, centre: [f64; 3], max: f64, extent: f64, labels: usize) -> bool {
        self.finite
            && (0..3).all(|k| {
                [self.lo[k], self.hi[k]]
                    .iter()
                    .all(|&v| v.abs() <= max && (v - centre[k]).abs() <= extent)
            })
            && self.top_space.is_none_or(|s| (s as usize) < labels)
    }
}

/// The split by class and the chunks' bounds of a semantic cloud, made run by run as it is
/// read (see the module's documentation).
#[derive(Debug, Clone)]
pub struct Prescan {
    own: u8,
    covered: usize,
    /// A run came that does not follow the last, or the reader thinned what it handed on.
    broken: bool,
    lists: Vec<[Vec<u16>; 8]>,
    spans: Vec<Span>,
    bits: Vec<u8>,
}

impl Prescan {
    /// A prescan for a semantic cloud whose own space labels are the rooms' (`own_spaces`:
    /// no space-wise cloud is given, as with `--cloud`).
    pub fn new(own_spaces: bool) -> Prescan {
        Prescan {
            own: u8::from(own_spaces),
            covered: 0,
            broken: false,
            lists: Vec::new(),
            spans: Vec::new(),
            bits: Vec::new(),
        }
    }

    /// Whether it was made of every point of a cloud of `n` points, in order, and of nothing
    /// else.
    pub fn covers(&self, n: usize) -> bool {
        !self.broken && self.covered == n
    }

    /// The split and the spans, when they are of the cloud `n` points long whose spaces are
    /// its own as `own_spaces` says.
    pub(crate) fn take(self, n: usize, own_spaces: bool) -> Option<(Kinds, Vec<Span>)> {
        (self.covers(n) && self.own == u8::from(own_spaces)).then(|| {
            // The least x and y: the chunks' (for a sanitizer that drops nothing, which is
            // when the split is used, those of the clean cloud).
            let lo = self.spans.iter().fold([f64::INFINITY; 2], |m, s| {
                [m[0].min(s.lo[0]), m[1].min(s.lo[1])]
            });
            let plan_min = (n > 0).then_some(lo);
            (Kinds::from_lists(n, self.lists, plan_min), self.spans)
        })
    }
}

impl RunSink for Prescan {
    fn run_len(&self) -> usize {
        CHUNK
    }

    fn run(&mut self, run: Run<'_>) {
        let n = run.class.len();
        // Every run but the last is a whole chunk, each follows the one before.
        if self.broken || run.start != self.covered || !self.covered.is_multiple_of(CHUNK) {
            self.broken = true;
            return;
        }
        if n == 0 || n > CHUNK || run.space.len() != n {
            self.broken = true;
            return;
        }
        self.bits.clear();
        self.bits.extend(
            run.class
                .iter()
                .zip(run.space)
                .map(|(&c, &s)| class_bits(c, s, self.own)),
        );
        self.lists.push(chunk_lists(&self.bits));
        self.spans.push(Span::of(&run));
        self.covered += n;
    }

    fn invalidate(&mut self) {
        self.broken = true;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use spacewise_cloud::{Class, PointCloud};

    fn cloud(n: usize) -> PointCloud {
        let mut c = PointCloud::default();
        let s = c.labels.intern(spacewise_model::Label::Int(3));
        let classes = [
            Class::Wall,
            Class::Floor,
            Class::Ceiling,
            Class::Clutter,
            Class::Door,
            Class::Other,
        ];
        for i in 0..n {
            // A sequence without a period a chunk could hide a bug in.
            let k = (i * 7919 + i / 13) % 11;
            let space = if k % 3 == 0 { NO_SPACE } else { s };
            c.push(
                [i as f64 * 0.001, -(k as f64), 2.0 + k as f64 * 0.1],
                classes[k % 6],
                space,
            );
        }
        c
    }

    /// The run of the points `r` of `c`, as a reader hands it on.
    fn run_of(c: &PointCloud, r: std::ops::Range<usize>) -> Run<'_> {
        let cols = [&c.x[r.clone()], &c.y[r.clone()], &c.z[r.clone()]];
        let lo = cols.map(|v| {
            v.iter()
                .copied()
                .filter(|v| !v.is_nan())
                .fold(f64::INFINITY, f64::min)
        });
        let hi = cols.map(|v| {
            v.iter()
                .copied()
                .filter(|v| !v.is_nan())
                .fold(f64::NEG_INFINITY, f64::max)
        });
        Run {
            start: r.start,
            class: &c.class[r.clone()],
            space: &c.space[r.clone()],
            lo,
            hi,
            nan: cols.iter().any(|v| v.iter().any(|v| v.is_nan())),
        }
    }

    fn fed(c: &PointCloud, own: bool) -> Prescan {
        let mut p = Prescan::new(own);
        let mut start = 0;
        while start < c.len() {
            let r = start..(start + CHUNK).min(c.len());
            p.run(run_of(c, r.clone()));
            start = r.end;
        }
        p
    }

    #[test]
    fn the_split_is_class_kinds_and_the_spans_the_bounds() {
        let c = cloud(2 * CHUNK + 1234);
        for own in [true, false] {
            let (kinds, spans) = fed(&c, own).take(c.len(), own).unwrap();
            let direct = crate::scene::class_kinds(c.view(), own);
            for k in 0..8 {
                let a: Vec<usize> = kinds.gather(k, 0, |i| i);
                assert_eq!(a, direct.gather(k, 0, |i| i), "kind {k}");
            }
            assert_eq!(spans.len(), 3);
            // The least x and y, `prepare`'s origin, are the cloud's (from the spans).
            let b = c.bounds().unwrap();
            assert_eq!(kinds.plan_min(), Some([b[0][0], b[0][1]]));
            assert_eq!(
                direct.plan_min(),
                None,
                "a split of its own reads the cloud"
            );
            let last = &spans[2];
            assert_eq!(last.lo[0], c.x[2 * CHUNK]);
            assert_eq!(last.hi[0], *c.x.last().unwrap());
            assert_eq!(last.top_space, Some(0));
            assert!(last.all_good([0.0; 3], 1e6, 1e4, 1));
            assert!(
                !last.all_good([0.0; 3], 1e6, 1e4, 0),
                "space 0 names no label"
            );
            assert!(!last.all_good([0.0; 3], 100.0, 1e4, 1), "x reaches 132 m");
        }
    }

    #[test]
    fn runs_out_of_order_or_short_or_thinned_are_not_used() {
        let c = cloud(CHUNK + 10);
        assert!(fed(&c, true).take(c.len(), false).is_none(), "other spaces");
        assert!(
            fed(&c, true).take(c.len() + 1, true).is_none(),
            "another cloud"
        );
        let mut p = fed(&c, true);
        p.invalidate();
        assert!(!p.covers(c.len()));
        // A short run then another.
        let mut p = Prescan::new(true);
        let run = |start: usize, n: usize| run_of(&c, start..start + n);
        p.run(run(0, 5));
        p.run(run(5, 5));
        assert!(!p.covers(10));
        let mut p = Prescan::new(true);
        p.run(run(5, 5));
        assert!(!p.covers(5), "not from the start");
    }

    #[test]
    fn a_nan_makes_its_chunk_checked_point_by_point() {
        let mut c = cloud(100);
        c.z[40] = f64::NAN;
        let (_, spans) = fed(&c, true).take(100, true).unwrap();
        assert!(!spans[0].finite);
        assert!(!spans[0].all_good([0.0; 3], 1e9, 1e9, 1));
    }
}
