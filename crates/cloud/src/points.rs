//! Columnar point storage: coordinates, class and interned space label per point.

use crate::Class;
use spacewise_model::Label;
use std::collections::{BTreeMap, HashMap};

/// Marks a point that belongs to no space.
pub const NO_SPACE: u32 = u32::MAX;

/// The distinct space labels of a cloud, interned to `u32` indices.
#[derive(Debug, Clone, Default)]
pub struct Labels {
    list: Vec<Label>,
    index: HashMap<Label, u32>,
}

impl Labels {
    /// The index of a label, adding it if new.
    pub fn intern(&mut self, label: Label) -> u32 {
        if let Some(i) = self.index.get(&label) {
            return *i;
        }
        let i = self.list.len() as u32;
        self.index.insert(label.clone(), i);
        self.list.push(label);
        i
    }

    pub fn get(&self, i: u32) -> &Label {
        &self.list[i as usize]
    }

    pub fn find(&self, label: &Label) -> Option<u32> {
        self.index.get(label).copied()
    }

    pub fn len(&self) -> usize {
        self.list.len()
    }

    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    pub fn iter(&self) -> impl Iterator<Item = &Label> {
        self.list.iter()
    }
}

/// A point cloud in columns. Coordinates are `f64` as read (georeferenced values keep full precision).
#[derive(Debug, Clone, Default)]
pub struct PointCloud {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub z: Vec<f64>,
    pub class: Vec<Class>,
    /// Index into [`PointCloud::labels`], or [`NO_SPACE`].
    pub space: Vec<u32>,
    pub labels: Labels,
    /// Class codes found in the input that the class map does not know, with their counts.
    pub unknown_codes: BTreeMap<String, usize>,
    /// What the reader skipped or mended (a file it could not use, ...), one sentence each
    /// naming the file; the pipeline passes them on as warnings.
    pub warnings: Vec<String>,
}

impl PointCloud {
    /// Appends the points of `other`, its space labels interned into this cloud's table (its
    /// unknown codes and warnings added to this cloud's).
    ///
    /// ```
    /// use spacewise_cloud::{Class, PointCloud, NO_SPACE};
    /// use spacewise_model::Label;
    /// let (mut a, mut b) = (PointCloud::default(), PointCloud::default());
    /// let s = b.labels.intern(Label::Int(4));
    /// a.push([0.0, 0.0, 0.0], Class::Wall, NO_SPACE);
    /// b.push([1.0, 0.0, 0.0], Class::Floor, s);
    /// a.append(b);
    /// assert_eq!(a.len(), 2);
    /// assert_eq!(a.labels.get(a.space[1]), &Label::Int(4));
    /// ```
    pub fn append(&mut self, other: PointCloud) {
        let map: Vec<u32> = other
            .labels
            .iter()
            .map(|l| self.labels.intern(l.clone()))
            .collect();
        self.x.extend(other.x);
        self.y.extend(other.y);
        self.z.extend(other.z);
        self.class.extend(other.class);
        self.space.extend(
            other
                .space
                .iter()
                .map(|&s| if s == NO_SPACE { s } else { map[s as usize] }),
        );
        for (k, v) in other.unknown_codes {
            *self.unknown_codes.entry(k).or_insert(0) += v;
        }
        self.warnings.extend(other.warnings);
    }

    pub fn len(&self) -> usize {
        self.x.len()
    }

    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Appends one point.
    pub fn push(&mut self, p: [f64; 3], class: Class, space: u32) {
        self.x.push(p[0]);
        self.y.push(p[1]);
        self.z.push(p[2]);
        self.class.push(class);
        self.space.push(space);
    }

    /// Drops every second point from index `start` on (those at odd offsets from it), for
    /// thinning a stream as it is read ([`crate::guard::Thinner`]).
    pub fn keep_every_other(&mut self, start: usize) {
        fn halve<T: Copy>(v: &mut Vec<T>, start: usize) {
            let mut k = start;
            for i in (start..v.len()).step_by(2) {
                v[k] = v[i];
                k += 1;
            }
            v.truncate(k);
        }
        halve(&mut self.x, start);
        halve(&mut self.y, start);
        halve(&mut self.z, start);
        halve(&mut self.class, start);
        halve(&mut self.space, start);
    }

    /// Number of points per class.
    pub fn class_histogram(&self) -> BTreeMap<Class, usize> {
        self.view().class_histogram()
    }

    /// Number of points per space label index.
    pub fn space_histogram(&self) -> BTreeMap<u32, usize> {
        self.view().space_histogram()
    }

    /// `[min, max]` of x, y and z, or `None` for an empty cloud.
    pub fn bounds(&self) -> Option<[[f64; 3]; 2]> {
        self.view().bounds()
    }

    /// The cloud's columns, borrowed: what the pipeline reads.
    pub fn view(&self) -> Points<'_> {
        Points {
            x: &self.x,
            y: &self.y,
            z: &self.z,
            class: &self.class,
            space: &self.space,
            labels: &self.labels,
            unknown_codes: &self.unknown_codes,
            warnings: &self.warnings,
        }
    }

    /// The class of an integer code, noting codes the class map does not know.
    pub fn class_of_code(&mut self, classes: &crate::ClassMap, code: i64) -> Class {
        class_noting(classes, &mut self.unknown_codes, code)
    }

    /// Makes the columns of a cloud without points `n` points long, to be written in place.
    /// The coordinates and spaces in fresh zeroed memory: no pass over it, pages are zeroed
    /// as they are first written, and those never written cost nothing (a header announcing
    /// more points than its file holds); the classes (a byte a point) are written once.
    /// `false`, and the cloud as it was, when it has points or `n` is beyond [`ZEROED_MAX`].
    pub(crate) fn zeroed_columns(&mut self, n: usize) -> bool {
        if !self.is_empty() || n > ZEROED_MAX {
            return false;
        }
        (self.x, self.y, self.z) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        (self.class, self.space) = (vec![Class::Other; n], vec![0; n]);
        true
    }

    /// Keeps the first `n` points.
    pub(crate) fn truncate(&mut self, n: usize) {
        self.x.truncate(n);
        self.y.truncate(n);
        self.z.truncate(n);
        self.class.truncate(n);
        self.space.truncate(n);
    }

    /// The space of a numeric label as binary formats store it: negative or not finite is no
    /// space.
    pub fn space_of_value(&mut self, v: f64) -> u32 {
        if v >= 0.0 && v.is_finite() {
            self.labels.intern(Label::Int(v as i64))
        } else {
            NO_SPACE
        }
    }

    /// The space of point `i` as an integer code for formats that store integers: the label's
    /// number, or -1 for no space (and for text labels).
    pub fn space_code(&self, i: usize) -> i32 {
        match self.space[i] {
            NO_SPACE => -1,
            k => match self.labels.get(k) {
                Label::Int(v) => *v as i32,
                Label::Text(_) => -1,
            },
        }
    }

    /// Parses a space token: empty, `-1`, `nan` or `none` mean no space.
    pub fn space_of_token(&mut self, token: &str) -> u32 {
        let t = token.trim();
        if t.is_empty()
            || t == "-1"
            || t.eq_ignore_ascii_case("nan")
            || t.eq_ignore_ascii_case("none")
        {
            return NO_SPACE;
        }
        match Label::parse(t) {
            Label::Int(v) if v < 0 => NO_SPACE,
            l => self.labels.intern(l),
        }
    }

    pub(crate) fn note_unknown(&mut self, code: &str) {
        match self.unknown_codes.get_mut(code) {
            Some(n) => *n += 1,
            None => {
                self.unknown_codes.insert(code.to_string(), 1);
            }
        }
    }
}

/// Most points [`PointCloud::zeroed_columns`] makes columns for (29 bytes a point of address
/// space, 2 GB, of which only what is written is memory).
pub(crate) const ZEROED_MAX: usize = 1 << 26;

/// [`PointCloud::class_of_code`] with the cloud's unknown codes borrowed on their own (for a
/// reader writing its columns in place).
pub(crate) fn class_noting(
    classes: &crate::ClassMap,
    unknown: &mut BTreeMap<String, usize>,
    code: i64,
) -> Class {
    if !classes.knows(code) {
        *unknown.entry(code.to_string()).or_insert(0) += 1;
    }
    classes.class_of_code(code)
}

/// [`class_noting`] for a reader of many points: the classes of the byte codes (0 to 255)
/// looked up once each and their unknown ones counted in a table, noted in `unknown` when
/// dropped (the same counts, whatever happens on the way).
pub(crate) struct CodeClasses<'a> {
    classes: &'a crate::ClassMap,
    unknown: &'a mut BTreeMap<String, usize>,
    bytes: [Class; 256],
    known: [bool; 256],
    counts: [usize; 256],
}

impl<'a> CodeClasses<'a> {
    pub(crate) fn new(
        classes: &'a crate::ClassMap,
        unknown: &'a mut BTreeMap<String, usize>,
    ) -> CodeClasses<'a> {
        CodeClasses {
            classes,
            unknown,
            bytes: std::array::from_fn(|b| classes.class_of_code(b as i64)),
            known: std::array::from_fn(|b| classes.knows(b as i64)),
            counts: [0; 256],
        }
    }

    /// The class of byte code `b`.
    #[inline]
    pub(crate) fn of_byte(&mut self, b: u8) -> Class {
        let b = b as usize;
        self.counts[b] += usize::from(!self.known[b]);
        self.bytes[b]
    }

    /// The class of `code`.
    #[inline]
    pub(crate) fn of(&mut self, code: i64) -> Class {
        match u8::try_from(code) {
            Ok(b) => self.of_byte(b),
            Err(_) => class_noting(self.classes, self.unknown, code),
        }
    }
}

impl Drop for CodeClasses<'_> {
    fn drop(&mut self) {
        for (b, &n) in self.counts.iter().enumerate() {
            if n > 0 {
                *self.unknown.entry(b.to_string()).or_insert(0) += n;
            }
        }
    }
}

/// A cloud's columns borrowed from wherever they live (a [`PointCloud`], or memory of a
/// caller's, such as numpy arrays), with the field names of [`PointCloud`], so that code
/// indexing `cloud.x[i]` reads either. Copying a `Points` copies no point.
///
/// ```
/// use spacewise_cloud::{Class, PointCloud, Points, NO_SPACE};
/// let mut c = PointCloud::default();
/// c.push([1.0, 2.0, 3.0], Class::Wall, NO_SPACE);
/// let v: Points = c.view();
/// assert_eq!((v.len(), v.x[0], v.class[0]), (1, 1.0, Class::Wall));
/// assert_eq!(v.bounds().unwrap()[1], [1.0, 2.0, 3.0]);
/// ```
#[derive(Debug, Clone, Copy)]
pub struct Points<'a> {
    pub x: &'a [f64],
    pub y: &'a [f64],
    pub z: &'a [f64],
    pub class: &'a [Class],
    /// Index into [`Points::labels`], or [`NO_SPACE`].
    pub space: &'a [u32],
    pub labels: &'a Labels,
    /// As [`PointCloud::unknown_codes`].
    pub unknown_codes: &'a BTreeMap<String, usize>,
    /// As [`PointCloud::warnings`].
    pub warnings: &'a [String],
}

impl<'a> From<&'a PointCloud> for Points<'a> {
    fn from(c: &'a PointCloud) -> Points<'a> {
        c.view()
    }
}

impl Points<'_> {
    pub fn len(&self) -> usize {
        self.x.len()
    }

    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// An owned copy of the columns (labels, unknown codes and warnings too).
    pub fn to_cloud(&self) -> PointCloud {
        PointCloud {
            x: self.x.to_vec(),
            y: self.y.to_vec(),
            z: self.z.to_vec(),
            class: self.class.to_vec(),
            space: self.space.to_vec(),
            labels: self.labels.clone(),
            unknown_codes: self.unknown_codes.clone(),
            warnings: self.warnings.to_vec(),
        }
    }

    /// Number of points per class.
    pub fn class_histogram(&self) -> BTreeMap<Class, usize> {
        let mut h = BTreeMap::new();
        for c in self.class {
            *h.entry(*c).or_insert(0) += 1;
        }
        h
    }

    /// Number of points per space label index.
    pub fn space_histogram(&self) -> BTreeMap<u32, usize> {
        let mut h = BTreeMap::new();
        for s in self.space {
            if *s != NO_SPACE {
                *h.entry(*s).or_insert(0) += 1;
            }
        }
        h
    }

    /// `[min, max]` of x, y and z, or `None` for an empty cloud.
    pub fn bounds(&self) -> Option<[[f64; 3]; 2]> {
        if self.is_empty() {
            return None;
        }
        // Each column's least and greatest value, in parallel (min and max do not depend on
        // the order they are taken in).
        use rayon::prelude::*;
        let range = |col: &[f64]| {
            col.par_iter()
                .fold(
                    || (f64::INFINITY, f64::NEG_INFINITY),
                    |(lo, hi), &v| (lo.min(v), hi.max(v)),
                )
                .reduce(
                    || (f64::INFINITY, f64::NEG_INFINITY),
                    |a, b| (a.0.min(b.0), a.1.max(b.1)),
                )
        };
        let (x, y, z) = (range(self.x), range(self.y), range(self.z));
        Some([[x.0, y.0, z.0], [x.1, y.1, z.1]])
    }
}

/// Writes every point as a little-endian record `x y z` (f64), class code and space code (i32;
/// -1: none or unmapped): the body of the binary PLY and PCD files we write.
pub(crate) fn write_records<W: std::io::Write>(
    w: &mut W,
    cloud: &PointCloud,
    classes: Option<&crate::ClassMap>,
) -> std::io::Result<()> {
    let mut buf = Vec::with_capacity(32 * 4096);
    for i in 0..cloud.len() {
        for v in [cloud.x[i], cloud.y[i], cloud.z[i]] {
            buf.extend_from_slice(&v.to_le_bytes());
        }
        if let Some(classes) = classes {
            let code = classes.code_of(cloud.class[i]).unwrap_or(-1) as i32;
            buf.extend_from_slice(&code.to_le_bytes());
            buf.extend_from_slice(&cloud.space_code(i).to_le_bytes());
        }
        if buf.len() >= 32 * 4096 {
            w.write_all(&buf)?;
            buf.clear();
        }
    }
    w.write_all(&buf)
}
