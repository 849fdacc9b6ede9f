//! Handing the points a reader has read on, a run at a time, to a [`RunSink`] on a thread of
//! its own while the reader reads on.
//!
//! Reading leaves a core idle: a LAZ file is decompressed in parallel, but its points are
//! converted one after another (beside the next batch's decompression), and a text file's
//! lines are read one after another. Work
//! that needs only the points' own values (a split by class, the bounds of each run) can be
//! done in that time instead of after the read. The sink sees the runs of
//! [`RunSink::run_len`] points in order, in one of two ways:
//!
//! - **In place** (LAS/LAZ, whose header gives the count): the reader writes into columns
//!   made at their final length ([`InPlace`]) and hands each whole run on where it lies; the
//!   sink's thread takes its bounds. The reader copies nothing.
//! - **Copied** (text, whose length is not known before the end): for each run the reader
//!   takes the bounds of its coordinates (one pass without a branch over columns still in
//!   the cache) and copies its classes and spaces (5 bytes a point, not the coordinates) into
//!   one of a few buffers that go back and forth between it and the sink's thread (no new
//!   memory per run).
//!
//! What the sink made describes the cloud only if it saw every point once, in order, and the
//! reader changed none afterwards: a reader that thins what it read already (a text file
//! longer than its `max_points`) calls [`RunSink::invalidate`]. Readers of formats that do not
//! feed a sink never call it, so a sink must check that its runs cover the whole cloud before
//! what it made is used.
//!
//! ```
//! use spacewise_cloud::feed::{Run, RunSink};
//! use spacewise_cloud::{text, ClassMap, PointCloud, Role};
//! #[derive(Default)]
//! struct Count(usize, bool);
//! impl RunSink for Count {
//!     fn run_len(&self) -> usize { 2 }
//!     fn run(&mut self, run: Run<'_>) { assert_eq!(run.start, self.0); self.0 += run.class.len(); }
//!     fn invalidate(&mut self) { self.1 = true; }
//! }
//! let data = "x y z class\n1 2 0 1\n1 2 2.7 0\n1 0 1 2\n";
//! let (mut cloud, mut sink) = (PointCloud::default(), Count::default());
//! let opts = text::TextOptions::new(Role::Semantic);
//! text::read_str_fed(data, "inline.txt", &opts, &ClassMap::thesis(), &mut cloud, Some(&mut sink)).unwrap();
//! assert_eq!((sink.0, sink.1), (3, false));
//! ```

use crate::{Class, PointCloud};
use std::sync::mpsc::{sync_channel, Receiver, SyncSender};

/// Consecutive points of a cloud being read: the points `start..start + class.len()`, their
/// classes and spaces, and the bounds of their coordinates.
#[derive(Debug, Clone, Copy)]
pub struct Run<'a> {
    pub start: usize,
    pub class: &'a [Class],
    /// Space indices into the labels of the cloud being read (whose table may still grow).
    pub space: &'a [u32],
    /// The least and the greatest x, y and z of the points (of those that are not NaN).
    pub lo: [f64; 3],
    pub hi: [f64; 3],
    /// Whether a coordinate of a point is NaN.
    pub nan: bool,
}

/// What a reader hands its points on to, a run at a time, on a thread of its own.
pub trait RunSink: Send {
    /// Points per run; every run but a file's last has this many.
    fn run_len(&self) -> usize;
    /// The next run of points.
    fn run(&mut self, run: Run<'_>);
    /// The runs handed on are not the cloud's points any more (a text reader thinned them).
    fn invalidate(&mut self);
}

/// Buffers going round between the reader and the sink's thread: one filling, one waiting,
/// one being read.
const BUFFERS: usize = 3;

/// A run's copy.
#[derive(Default)]
struct Buf {
    start: usize,
    class: Vec<Class>,
    space: Vec<u32>,
    lo: [f64; 3],
    hi: [f64; 3],
    nan: bool,
}

/// Messages on their way to the sink's thread, at most this many (the copied runs are
/// bounded by their buffers; runs read in place cost no memory).
const QUEUE: usize = 16;

enum Msg<'a> {
    /// A copied run.
    Run(Buf),
    /// A run the reader wrote in place ([`InPlace`]), from the given point: read where it
    /// lies.
    InPlace(usize, Columns<'a>),
    Invalid,
}

/// The columns of consecutive points of a cloud, as far as a reader has written them.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Columns<'c> {
    x: &'c [f64],
    y: &'c [f64],
    z: &'c [f64],
    class: &'c [Class],
    space: &'c [u32],
}

impl<'c> Columns<'c> {
    /// The columns of `cloud`.
    pub(crate) fn of(cloud: &'c PointCloud) -> Self {
        Self::new([&cloud.x, &cloud.y, &cloud.z], &cloud.class, &cloud.space)
    }

    /// Columns, which must be as long as each other.
    pub(crate) fn new([x, y, z]: [&'c [f64]; 3], class: &'c [Class], space: &'c [u32]) -> Self {
        same_lengths([x.len(), y.len(), z.len(), class.len(), space.len()]);
        Columns {
            x,
            y,
            z,
            class,
            space,
        }
    }

    fn len(&self) -> usize {
        self.x.len()
    }

    /// The points `r` of the columns.
    fn part(&self, r: std::ops::Range<usize>) -> Columns<'c> {
        Columns {
            x: &self.x[r.clone()],
            y: &self.y[r.clone()],
            z: &self.z[r.clone()],
            class: &self.class[r.clone()],
            space: &self.space[r],
        }
    }

    /// The least and greatest x, y and z (of those that are not NaN), and whether one is NaN.
    fn bounds(&self) -> ([f64; 3], [f64; 3], bool) {
        let (mut lo, mut hi, mut nan) = ([0.0; 3], [0.0; 3], false);
        for (k, col) in [self.x, self.y, self.z].into_iter().enumerate() {
            let b = bounds(col);
            (lo[k], hi[k]) = (b.0, b.1);
            nan |= b.2;
        }
        (lo, hi, nan)
    }
}

/// Panics unless the five columns' lengths are equal.
fn same_lengths(n: [usize; 5]) {
    assert!(n.iter().all(|&k| k == n[0]), "columns of unequal lengths");
}

/// The reader's end: takes each run's bounds, copies its classes and spaces, and sends them
/// to the sink's thread; or sends runs written in place as they are.
pub(crate) struct Feeder<'a> {
    len: usize,
    /// Points of the cloud sent so far (from where the reader began).
    sent: usize,
    made: usize,
    stopped: bool,
    tx: SyncSender<Msg<'a>>,
    back: Receiver<Buf>,
}

impl<'a> Feeder<'a> {
    /// The cloud's length from which [`Feeder::feed`] sends a run (`usize::MAX`: never).
    pub(crate) fn next(&self) -> usize {
        if self.stopped {
            usize::MAX
        } else {
            self.sent + self.len
        }
    }

    /// Sends (copies of) every whole run `cloud` holds beyond those sent.
    pub(crate) fn feed(&mut self, cloud: Columns<'_>) {
        while !self.stopped && cloud.len() >= self.sent + self.len {
            self.send(cloud, self.sent + self.len);
        }
    }

    /// Sends the rest of `cloud` (a shorter last run).
    pub(crate) fn finish(&mut self, cloud: Columns<'_>) {
        self.feed(cloud);
        if !self.stopped && cloud.len() > self.sent {
            self.send(cloud, cloud.len());
        }
    }

    /// Tells the sink its runs are not the cloud's any more, and sends no more.
    pub(crate) fn invalidate(&mut self) {
        if !self.stopped {
            self.stopped = true;
            let _ = self.tx.send(Msg::Invalid);
        }
    }

    /// Sends the next run as it lies in the reader's columns, not copied.
    fn send_in_place(&mut self, run: Columns<'a>) {
        if self.stopped {
            return;
        }
        let start = self.sent;
        self.sent += run.len();
        if self.tx.send(Msg::InPlace(start, run)).is_err() {
            self.stopped = true;
        }
    }

    fn send(&mut self, cloud: Columns<'_>, to: usize) {
        let mut b = if self.made < BUFFERS {
            self.made += 1;
            Buf::default()
        } else {
            match self.back.recv() {
                Ok(b) => b,
                // The sink's thread is gone (it panicked): the scope reports it.
                Err(_) => {
                    self.stopped = true;
                    return;
                }
            }
        };
        let run = cloud.part(self.sent..to);
        b.start = self.sent;
        (b.lo, b.hi, b.nan) = run.bounds();
        b.class.clear();
        b.class.extend_from_slice(run.class);
        b.space.clear();
        b.space.extend_from_slice(run.space);
        self.sent = to;
        if self.tx.send(Msg::Run(b)).is_err() {
            self.stopped = true;
        }
    }
}

/// Runs `read` with a [`Feeder`] whose runs go to `sink` on a thread of its own (with no
/// sink, `read` gets `None` and runs alone). `start` is the cloud's length before the read,
/// so that runs are numbered in the whole cloud. The sink has seen every run sent when this
/// returns.
pub(crate) fn with_feeder<'a, T>(
    sink: Option<&mut dyn RunSink>,
    start: usize,
    read: impl FnOnce(Option<&mut Feeder<'a>>) -> T,
) -> T {
    let Some(sink) = sink else {
        return read(None);
    };
    let len = sink.run_len().max(1);
    let (tx, rx) = sync_channel::<Msg<'a>>(QUEUE);
    let (back_tx, back) = sync_channel::<Buf>(BUFFERS);
    std::thread::scope(|s| {
        s.spawn(move || {
            for m in rx {
                match m {
                    Msg::Run(b) => {
                        sink.run(Run {
                            start: b.start,
                            class: &b.class,
                            space: &b.space,
                            lo: b.lo,
                            hi: b.hi,
                            nan: b.nan,
                        });
                        let _ = back_tx.send(b);
                    }
                    Msg::InPlace(start, c) => {
                        // The bounds taken here, off the reader's thread.
                        let (lo, hi, nan) = c.bounds();
                        sink.run(Run {
                            start,
                            class: c.class,
                            space: c.space,
                            lo,
                            hi,
                            nan,
                        });
                    }
                    Msg::Invalid => sink.invalidate(),
                }
            }
        });
        let mut f = Feeder {
            len,
            sent: start,
            made: 0,
            stopped: false,
            tx,
            back,
        };
        read(Some(&mut f))
        // `f` (the sender) is dropped here: the sink's thread ends and the scope joins it.
    })
}

/// Columns of a known number of points that a reader writes in order, in place: each run of
/// the feeder's length is handed to its sink as soon as it is whole, where it lies (no copy,
/// and its bounds are taken on the sink's thread). Without a feeder the points are only
/// written.
pub(crate) struct InPlace<'a, 'f> {
    /// The columns from the first point not handed on.
    x: &'a mut [f64],
    y: &'a mut [f64],
    z: &'a mut [f64],
    class: &'a mut [Class],
    space: &'a mut [u32],
    /// Points written at the columns' start.
    at: usize,
    /// Points handed on.
    done: usize,
    run: usize,
    feeder: Option<&'f mut Feeder<'a>>,
}

impl<'a, 'f> InPlace<'a, 'f> {
    /// Writes into the columns, which must be as long as each other.
    pub(crate) fn new(
        [x, y, z]: [&'a mut [f64]; 3],
        class: &'a mut [Class],
        space: &'a mut [u32],
        feeder: Option<&'f mut Feeder<'a>>,
    ) -> Self {
        same_lengths([x.len(), y.len(), z.len(), class.len(), space.len()]);
        InPlace {
            x,
            y,
            z,
            class,
            space,
            at: 0,
            done: 0,
            run: feeder.as_ref().map_or(usize::MAX, |f| f.len),
            feeder,
        }
    }

    /// Writes the next point; `false` (and nothing written) when the columns are full.
    #[inline]
    pub(crate) fn put(&mut self, p: [f64; 3], c: Class, s: u32) -> bool {
        let k = self.at;
        if k >= self.x.len() {
            return false;
        }
        (self.x[k], self.y[k], self.z[k]) = (p[0], p[1], p[2]);
        (self.class[k], self.space[k]) = (c, s);
        self.at = k + 1;
        if self.at == self.run {
            self.hand_on();
        }
        true
    }

    fn hand_on(&mut self) {
        let n = self.at;
        let (x, rest) = std::mem::take(&mut self.x).split_at_mut(n);
        self.x = rest;
        let (y, rest) = std::mem::take(&mut self.y).split_at_mut(n);
        self.y = rest;
        let (z, rest) = std::mem::take(&mut self.z).split_at_mut(n);
        self.z = rest;
        let (class, rest) = std::mem::take(&mut self.class).split_at_mut(n);
        self.class = rest;
        let (space, rest) = std::mem::take(&mut self.space).split_at_mut(n);
        self.space = rest;
        (self.done, self.at) = (self.done + n, 0);
        if let Some(f) = self.feeder.as_deref_mut() {
            f.send_in_place(Columns::new([x, y, z], class, space));
        }
    }

    /// Hands on the last run, shorter; how many points were written.
    pub(crate) fn finish(mut self) -> usize {
        if self.at > 0 {
            self.hand_on();
        }
        self.done
    }
}

/// The least and greatest of `v` (of its values that are not NaN), and whether one is NaN: in
/// four lanes without a branch, which the compiler turns into vector minima and maxima.
fn bounds(v: &[f64]) -> (f64, f64, bool) {
    let mut lo = [f64::INFINITY; 4];
    let mut hi = [f64::NEG_INFINITY; 4];
    let mut nan = [false; 4];
    let mut quads = v.chunks_exact(4);
    for q in &mut quads {
        for k in 0..4 {
            lo[k] = if q[k] < lo[k] { q[k] } else { lo[k] };
            hi[k] = if q[k] > hi[k] { q[k] } else { hi[k] };
            nan[k] |= q[k].is_nan();
        }
    }
    let rest = quads.remainder();
    let lo = lo
        .into_iter()
        .chain(rest.iter().copied())
        .fold(f64::INFINITY, |a, b| if b < a { b } else { a });
    let hi = hi
        .into_iter()
        .chain(rest.iter().copied())
        .fold(f64::NEG_INFINITY, |a, b| if b > a { b } else { a });
    (
        lo,
        hi,
        nan.iter().any(|&n| n) || rest.iter().any(|v| v.is_nan()),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::NO_SPACE;

    #[derive(Default)]
    struct Seen {
        runs: Vec<(usize, Vec<f64>)>,
        invalid: bool,
    }
    impl RunSink for Seen {
        fn run_len(&self) -> usize {
            3
        }
        fn run(&mut self, run: Run<'_>) {
            assert_eq!(run.class.len(), run.space.len());
            assert!(!run.nan);
            // The test's points are (i, 0, 0): the run's x bounds are its first and last.
            let n = run.class.len();
            assert_eq!((run.lo[1], run.hi[2]), (0.0, 0.0));
            self.runs
                .push((run.start, vec![run.lo[0], run.hi[0], n as f64]));
        }
        fn invalidate(&mut self) {
            self.invalid = true;
        }
    }

    #[test]
    fn runs_come_in_order_with_a_short_last_one() {
        let mut sink = Seen::default();
        let mut cloud = PointCloud::default();
        with_feeder(Some(&mut sink), 0, |f| {
            let f = f.unwrap();
            for i in 0..8 {
                cloud.push([i as f64, 0.0, 0.0], Class::Wall, NO_SPACE);
                f.feed(Columns::of(&cloud));
            }
            f.finish(Columns::of(&cloud));
        });
        let starts: Vec<usize> = sink.runs.iter().map(|r| r.0).collect();
        assert_eq!(starts, [0, 3, 6]);
        let xs: Vec<Vec<f64>> = sink.runs.iter().map(|r| r.1.clone()).collect();
        assert_eq!(xs, [[0.0, 2.0, 3.0], [3.0, 5.0, 3.0], [6.0, 7.0, 2.0]]);
        assert!(!sink.invalid);
    }

    #[test]
    fn runs_written_in_place_come_as_they_lie() {
        // Eight points written into columns of nine (one point written before): runs of three
        // from point 1, the last of two, the bounds taken on the sink's thread.
        let mut sink = Seen::default();
        let mut cloud = PointCloud::default();
        assert!(cloud.zeroed_columns(9));
        assert!(!cloud.zeroed_columns(9), "only a cloud without points");
        let PointCloud {
            x,
            y,
            z,
            class,
            space,
            ..
        } = &mut cloud;
        (x[0], class[0]) = (-1.0, Class::Floor);
        let n = with_feeder(Some(&mut sink), 1, |f| {
            let mut w = InPlace::new(
                [&mut x[1..], &mut y[1..], &mut z[1..]],
                &mut class[1..],
                &mut space[1..],
                f,
            );
            for i in 0..8 {
                assert!(w.put([i as f64, 0.0, 0.0], Class::Wall, 7));
            }
            assert!(
                !w.put([9.0, 0.0, 0.0], Class::Wall, 7),
                "the columns are full"
            );
            w.finish()
        });
        assert_eq!(n, 8);
        let runs: Vec<(usize, Vec<f64>)> = sink.runs.clone();
        assert_eq!(
            runs,
            [
                (1, vec![0.0, 2.0, 3.0]),
                (4, vec![3.0, 5.0, 3.0]),
                (7, vec![6.0, 7.0, 2.0])
            ]
        );
        assert_eq!(cloud.x, [-1.0, 0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0]);
        assert_eq!(cloud.class[0], Class::Floor);
        assert!(cloud.class[1..].iter().all(|&c| c == Class::Wall));
        assert_eq!(cloud.space[1..], [7; 8]);
        // Without a feeder the points are only written.
        let mut c = PointCloud::default();
        assert!(c.zeroed_columns(2));
        let PointCloud {
            x,
            y,
            z,
            class,
            space,
            ..
        } = &mut c;
        let mut w = InPlace::new([x, y, z], class, space, None);
        assert!(w.put([1.0, 2.0, 3.0], Class::Ceiling, NO_SPACE));
        assert_eq!(w.finish(), 1);
        assert_eq!(
            (c.x[0], c.y[0], c.z[0], c.class[0]),
            (1.0, 2.0, 3.0, Class::Ceiling)
        );
    }

    #[test]
    fn bounds_are_the_least_and_greatest_and_see_nans() {
        let v: Vec<f64> = (0..23).map(|i| ((i * 7) % 23) as f64 - 5.0).collect();
        assert_eq!(bounds(&v), (-5.0, 17.0, false));
        assert_eq!(bounds(&v[..3]), (-5.0, 9.0, false));
        let mut w = v.clone();
        w[21] = f64::NAN;
        assert!(bounds(&w).2);
        w[21] = 0.0;
        w[5] = f64::NAN;
        let (lo, hi, nan) = bounds(&w);
        assert!(nan && lo == -5.0 && hi == 17.0);
        assert_eq!(bounds(&[]), (f64::INFINITY, f64::NEG_INFINITY, false));
    }

    #[test]
    fn an_invalidated_feed_sends_nothing_more() {
        let mut sink = Seen::default();
        let mut cloud = PointCloud::default();
        with_feeder(Some(&mut sink), 0, |f| {
            let f = f.unwrap();
            for i in 0..4 {
                cloud.push([i as f64, 0.0, 0.0], Class::Wall, NO_SPACE);
            }
            f.feed(Columns::of(&cloud));
            f.invalidate();
            f.finish(Columns::of(&cloud));
        });
        assert_eq!(sink.runs.len(), 1);
        assert!(sink.invalid);
    }
}
