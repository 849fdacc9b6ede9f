//! Text clouds: `x y z label` lines separated by spaces, tabs, commas or semicolons.
//!
//! A header line is optional; when present its names pick the columns (`x`, `y`, `z`, a class
//! column such as `class`/`label`/`classification`/`segmentation index`, a space column such as
//! `space`/`room`/`space_id`). Without one, the role decides: `x y z class` for a semantic cloud,
//! `x y z space` for a space-wise cloud and `x y z class space` for a combined one. Lines starting
//! with `#`, `//` or `%` are comments. Without a header, a `.pts` or `.xyz` file is a raw scan
//! (no labels) whose columns follow from their count (`x y z`, `x y z intensity`, `x y z r g b`,
//! `x y z intensity r g b`), and in a `.pts` a line of a lone integer is a point count.
//!
//! The file is read in blocks, cut at line ends into chunks that are parsed in parallel into
//! columns (no allocation per line; [`read_fed`]); a line longer than [`crate::guard::MAX_LINE`]
//! or not UTF-8 is an error naming it, the first bad line in the file's order is the one
//! reported, and past `max_points` the points are thinned evenly as the file streams.

use crate::feed::RunSink;
use crate::guard::{self, Thinner};
use crate::{class::Class, ClassMap, CloudError, PointCloud, Role, NO_SPACE};
use rayon::prelude::*;
use spacewise_model::Label;
use std::io::{BufRead, Read};
use std::path::Path;

mod chunk;

/// One column of a text layout.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Column {
    X,
    Y,
    Z,
    Class,
    Space,
    /// A scanner's intensity (PTS, XYZ), read past.
    Intensity,
    /// Colour (PTS, XYZ), read past.
    Red,
    Green,
    Blue,
    /// Any other column, ignored.
    Skip,
}

impl Column {
    /// The column's name as a header writes it.
    pub fn name(self) -> &'static str {
        match self {
            Column::X => "x",
            Column::Y => "y",
            Column::Z => "z",
            Column::Class => "class",
            Column::Space => "space",
            Column::Intensity => "intensity",
            Column::Red => "r",
            Column::Green => "g",
            Column::Blue => "b",
            Column::Skip => "(skipped)",
        }
    }
}

/// Options of the text reader.
#[derive(Debug, Clone)]
pub struct TextOptions {
    pub role: Role,
    /// An explicit layout; overrides the header.
    pub columns: Option<Vec<Column>>,
    pub class_field: Option<String>,
    pub space_field: Option<String>,
    /// Keep at most about this many points (every k-th, as the file streams; see
    /// [`crate::guard::Thinner`]).
    pub max_points: Option<usize>,
}

impl TextOptions {
    pub fn new(role: Role) -> Self {
        TextOptions {
            role,
            columns: None,
            class_field: None,
            space_field: None,
            max_points: None,
        }
    }
}

const CLASS_NAMES: &[&str] = &[
    "class",
    "label",
    "classification",
    "semantic",
    "semantic_index",
    "segmentation_index",
    "class_id",
    "scalar_class",
    "scalar_label",
];
const SPACE_NAMES: &[&str] = &[
    "space",
    "room",
    "space_id",
    "room_id",
    "space_index",
    "room_index",
    "scalar_space",
];

/// Parses a layout such as `x,y,z,r,g,b,class`: `x`, `y`, `z`, `class` (or `label`), `space`
/// (or `room`); any other name is a column to skip.
///
/// ```
/// use spacewise_cloud::text::{parse_columns, Column};
/// assert_eq!(parse_columns("x,y,z,r,g,b,class").unwrap()[6], Column::Class);
/// ```
pub fn parse_columns(spec: &str) -> Result<Vec<Column>, String> {
    let cols: Vec<Column> = spec
        .split(|c: char| c == ',' || c.is_whitespace())
        .filter(|s| !s.is_empty())
        .map(|n| column_of_name(n, None, None))
        .collect();
    check_layout(&cols).map(|_| cols)
}

fn normalise(name: &str) -> String {
    let n = name
        .trim()
        .trim_start_matches("//")
        .trim()
        .to_ascii_lowercase()
        .replace([' ', '-'], "_");
    // CloudCompare writes scalar fields as `scalar_<name>`.
    n.strip_prefix("scalar_").map(str::to_string).unwrap_or(n)
}

fn column_of_name(name: &str, class_field: Option<&str>, space_field: Option<&str>) -> Column {
    let n = normalise(name);
    if let Some(f) = class_field {
        if n == normalise(f) {
            return Column::Class;
        }
    }
    if let Some(f) = space_field {
        if n == normalise(f) {
            return Column::Space;
        }
    }
    match n.as_str() {
        "x" => Column::X,
        "y" => Column::Y,
        "z" => Column::Z,
        "intensity" => Column::Intensity,
        "r" | "red" => Column::Red,
        "g" | "green" => Column::Green,
        "b" | "blue" => Column::Blue,
        _ if class_field.is_none() && CLASS_NAMES.contains(&n.as_str()) => Column::Class,
        _ if space_field.is_none() && SPACE_NAMES.contains(&n.as_str()) => Column::Space,
        _ => Column::Skip,
    }
}

fn check_layout(cols: &[Column]) -> Result<(), String> {
    for (c, name) in [(Column::X, "x"), (Column::Y, "y"), (Column::Z, "z")] {
        if !cols.contains(&c) {
            return Err(format!("the column layout has no {name} column"));
        }
    }
    Ok(())
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Delim {
    Whitespace,
    Comma,
    Semicolon,
}

fn split(line: &str, d: Delim) -> Vec<&str> {
    match d {
        Delim::Whitespace => line.split_whitespace().collect(),
        Delim::Comma => line.split(',').map(str::trim).collect(),
        Delim::Semicolon => line.split(';').map(str::trim).collect(),
    }
}

fn is_comment(line: &str) -> bool {
    let t = line.trim_start();
    t.is_empty() || t.starts_with('#') || t.starts_with("//") || t.starts_with('%')
}

/// Reads a text cloud file into `cloud`.
pub fn read_path(
    path: &Path,
    opts: &TextOptions,
    classes: &ClassMap,
    cloud: &mut PointCloud,
) -> Result<(), CloudError> {
    read_path_fed(path, opts, classes, cloud, None)
}

/// [`read_path`], each run of points handed on to `sink` once read (see [`crate::feed`]).
pub fn read_path_fed(
    path: &Path,
    opts: &TextOptions,
    classes: &ClassMap,
    cloud: &mut PointCloud,
    sink: Option<&mut dyn RunSink>,
) -> Result<(), CloudError> {
    let (r, _) = guard::open(path)?;
    read_fed(r, path, opts, classes, cloud, sink)
}

/// Reads text held in memory; `name` stands for the file in messages.
pub fn read_str(
    text: &str,
    name: &str,
    opts: &TextOptions,
    classes: &ClassMap,
    cloud: &mut PointCloud,
) -> Result<(), CloudError> {
    read_str_fed(text, name, opts, classes, cloud, None)
}

/// [`read_str`], each run of points handed on to `sink` once read (see [`crate::feed`]).
pub fn read_str_fed(
    text: &str,
    name: &str,
    opts: &TextOptions,
    classes: &ClassMap,
    cloud: &mut PointCloud,
    sink: Option<&mut dyn RunSink>,
) -> Result<(), CloudError> {
    read_fed(text.as_bytes(), Path::new(name), opts, classes, cloud, sink)
}

/// What a file's extension says its columns are when it has no header.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    /// `.txt`, `.csv`, `.asc`, ...: `x y z class` and the like, by the role.
    Labelled,
    /// Leica PTS (`.pts`): lines of a lone integer are point counts; `x y z`, `x y z
    /// intensity`, `x y z r g b` or `x y z intensity r g b`.
    Pts,
    /// `.xyz`: the same columns as PTS, without the counts.
    Xyz,
}

impl Kind {
    fn of(path: &Path) -> Kind {
        match crate::sources::extension(path).as_str() {
            "pts" => Kind::Pts,
            "xyz" => Kind::Xyz,
            _ => Kind::Labelled,
        }
    }
}

/// How a file's lines are read: its columns, their delimiter, and where that was decided.
struct Layout {
    cols: Vec<Column>,
    delim: Delim,
    ix: [usize; 3],
    class: Option<usize>,
    space: Option<usize>,
    /// Columns a line needs (up to the last one read).
    width: usize,
    /// Which of x, y, z, class and space each of the first `width` columns is.
    slots: Vec<u8>,
    /// A layout guessed from the first line's columns: every line must have as many.
    exact: Option<usize>,
    /// Where the columns were taken from ("taken from line 2", ...).
    source: String,
    /// Lines of a lone integer are point counts (PTS).
    counts: bool,
    /// Class codes `0..chunk::CODES`: their class, and whether the map knows them.
    codes: Vec<(Class, bool)>,
}

impl Layout {
    /// The message for a line of `n` columns that does not fit.
    fn count_error(&self, n: usize) -> String {
        let names = |k: usize| -> String {
            self.cols[..k.min(self.cols.len())]
                .iter()
                .map(|c| c.name())
                .collect::<Vec<_>>()
                .join(" ")
        };
        match self.exact {
            Some(e) if n >= self.width => format!(
                "expected {e} columns ({}, {}), found {n}",
                names(e),
                self.source
            ),
            _ => format!(
                "expected at least {} columns ({}, {}), found {n}",
                self.width,
                names(self.width),
                self.source
            ),
        }
    }
}

/// Reads any buffered text source.
pub fn read<R: BufRead>(
    reader: R,
    path: &Path,
    opts: &TextOptions,
    classes: &ClassMap,
    cloud: &mut PointCloud,
) -> Result<(), CloudError> {
    read_fed(reader, path, opts, classes, cloud, None)
}

/// Bytes read at a time: a block's whole lines are cut into chunks parsed in parallel.
const BLOCK: usize = 16 << 20;
/// Bytes of a chunk (about; cut at a line's end). Runs are thinned and handed on after each.
const CHUNK: usize = 1 << 20;

/// [`read`], each run of points handed on to `sink` once read: after each chunk of lines,
/// while the next are read (see [`crate::feed`]; a thinning of points already handed on
/// invalidates it).
///
/// The source is read in blocks of 16 MiB; a block's whole lines are cut into chunks of about
/// 1 MiB, parsed in parallel into columns (no allocation per line), then appended in order.
/// An error is the first bad line's in the file's order, whatever the chunks' timing.
pub fn read_fed<R: BufRead>(
    mut reader: R,
    path: &Path,
    opts: &TextOptions,
    classes: &ClassMap,
    cloud: &mut PointCloud,
    sink: Option<&mut dyn RunSink>,
) -> Result<(), CloudError> {
    let kind = Kind::of(path);
    let mut r = Reader {
        path,
        opts,
        classes,
        kind,
        layout: None,
        thin: Thinner::new(opts.max_points),
        start: cloud.len(),
        cache: None,
        pool: Vec::new(),
    };
    let mut buf: Vec<u8> = Vec::new();
    // Lines before `buf[0]`.
    let mut line_no = 0usize;
    crate::feed::with_feeder(sink, r.start, |mut feeder| {
        loop {
            let want = BLOCK.saturating_sub(buf.len());
            buf.reserve(want);
            let got = std::io::Read::by_ref(&mut reader)
                .take(want as u64)
                .read_to_end(&mut buf)
                .map_err(|e| CloudError::Io {
                    path: path.to_path_buf(),
                    source: e,
                })?;
            let eof = got < want;
            let end = if eof {
                buf.len()
            } else {
                memchr::memrchr(b'\n', &buf).map_or(0, |i| i + 1)
            };
            line_no += r.block(&buf[..end], line_no, cloud, feeder.as_deref_mut())?;
            buf.drain(..end);
            if eof {
                break;
            }
            if buf.len() > guard::MAX_LINE {
                return Err(r.parse_err(line_no + 1, chunk::check_line(&buf, false).unwrap_err()));
            }
        }
        if let Some(f) = feeder {
            f.finish(crate::feed::Columns::of(cloud));
        }
        Ok(())
    })
}

/// The text reader's state between blocks.
struct Reader<'o> {
    path: &'o Path,
    opts: &'o TextOptions,
    classes: &'o ClassMap,
    kind: Kind,
    layout: Option<Layout>,
    thin: Thinner,
    /// The cloud's length before the read.
    start: usize,
    /// The last space label interned, and its index.
    cache: Option<(Label, u32)>,
    /// The chunks' columns, used again block after block.
    pool: Vec<chunk::Chunk>,
}

impl Reader<'_> {
    fn parse_err(&self, line: usize, message: String) -> CloudError {
        CloudError::Parse {
            path: self.path.to_path_buf(),
            line,
            message,
        }
    }

    /// Reads whole lines (the last one's `\n` may be missing at the file's end), the first of
    /// which is line `base + 1`; returns how many there were.
    fn block(
        &mut self,
        text: &[u8],
        base: usize,
        cloud: &mut PointCloud,
        mut feeder: Option<&mut crate::feed::Feeder<'_>>,
    ) -> Result<usize, CloudError> {
        let mut pos = 0;
        let mut line_no = base;
        // The layout from the first line that is not a comment (nor a PTS count).
        while self.layout.is_none() && pos < text.len() {
            let (end, next, nl) = chunk::line_at(text, pos);
            let line = chunk::check_line(&text[pos..end], nl)
                .map_err(|m| self.parse_err(line_no + 1, m))?;
            if is_comment(line) || (self.kind == Kind::Pts && chunk::is_count(line)) {
                pos = next;
                line_no += 1;
                continue;
            }
            let (l, header) = detect_layout(
                line,
                line_no + 1,
                self.path,
                self.opts,
                self.kind,
                self.classes,
            )?;
            self.layout = Some(l);
            if header {
                pos = next;
                line_no += 1;
            }
        }
        let Some(l) = &self.layout else {
            return Ok(line_no - base);
        };
        let rest = &text[pos..];
        let mut cuts = vec![0];
        while let Some(&at) = cuts.last() {
            if at + CHUNK >= rest.len() {
                break;
            }
            let (_, next, _) = chunk::line_at(rest, at + CHUNK);
            cuts.push(next);
        }
        cuts.push(rest.len());
        cuts.dedup();
        let classes = self.classes;
        let mut pool = std::mem::take(&mut self.pool);
        pool.resize_with(pool.len().max(cuts.len() - 1), Default::default);
        pool.par_iter_mut()
            .zip(cuts.par_windows(2))
            .for_each(|(c, w)| chunk::parse(&rest[w[0]..w[1]], l, classes, c));
        for (c, w) in pool.iter().zip(cuts.windows(2)) {
            if let Some((k, m)) = &c.err {
                let e = self.parse_err(line_no + k, m.clone());
                self.pool = pool;
                return Err(e);
            }
            line_no += c.lines;
            self.append(c, &rest[w[0]..w[1]], cloud);
            // Thinned (which invalidates what was handed on), then handed on.
            let halved = self.thin.trim(cloud, self.start);
            if let Some(f) = feeder.as_deref_mut() {
                if halved {
                    f.invalidate();
                }
                f.feed(crate::feed::Columns::of(cloud));
            }
        }
        self.pool = pool;
        Ok(line_no - base)
    }

    /// Appends a chunk's points that the thinner keeps.
    fn append(&mut self, c: &chunk::Chunk, text: &[u8], cloud: &mut PointCloud) {
        let n = c.x.len();
        let mut unknown = c.unknown.iter().peekable();
        if self.thin.keep_run(n) {
            cloud.x.extend_from_slice(&c.x);
            cloud.y.extend_from_slice(&c.y);
            cloud.z.extend_from_slice(&c.z);
            cloud.class.extend_from_slice(&c.class);
            if c.space.is_empty() {
                cloud.space.resize(cloud.space.len() + n, NO_SPACE);
            } else {
                cloud.space.reserve(n);
                for t in &c.space {
                    let s = self.space(*t, text, cloud);
                    cloud.space.push(s);
                }
            }
            for (_, tok) in unknown {
                cloud.note_unknown(tok.get(text));
            }
            return;
        }
        for i in 0..n {
            let keep = self.thin.keep();
            let noted = unknown.next_if(|u| u.0 == i);
            if !keep {
                continue;
            }
            if let Some((_, tok)) = noted {
                cloud.note_unknown(tok.get(text));
            }
            let s = match c.space.get(i) {
                Some(t) => self.space(*t, text, cloud),
                None => NO_SPACE,
            };
            cloud.push([c.x[i], c.y[i], c.z[i]], c.class[i], s);
        }
    }

    /// A space token's index in the cloud's labels.
    fn space(&mut self, t: chunk::SpaceTok, text: &[u8], cloud: &mut PointCloud) -> u32 {
        let label = match t {
            chunk::SpaceTok::None => return NO_SPACE,
            chunk::SpaceTok::Int(v) => {
                if let Some((Label::Int(c), i)) = &self.cache {
                    if *c == v {
                        return *i;
                    }
                }
                Label::Int(v)
            }
            chunk::SpaceTok::Text(s) => {
                let s = s.get(text);
                if let Some((Label::Text(c), i)) = &self.cache {
                    if c == s {
                        return *i;
                    }
                }
                Label::Text(s.to_string())
            }
        };
        let i = cloud.labels.intern(label.clone());
        self.cache = Some((label, i));
        i
    }
}

/// The columns a headerless raw scan's line of `n` columns holds (PTS and XYZ), named.
fn scan_columns(n: usize) -> Vec<Column> {
    use Column::*;
    let mut cols = vec![X, Y, Z];
    match n {
        4 => cols.push(Intensity),
        6 => cols.extend([Red, Green, Blue]),
        7 => cols.extend([Intensity, Red, Green, Blue]),
        _ => cols.resize(n.max(3), Skip),
    }
    cols
}

fn detect_layout(
    line: &str,
    line_no: usize,
    path: &Path,
    opts: &TextOptions,
    kind: Kind,
    classes: &ClassMap,
) -> Result<(Layout, bool), CloudError> {
    let delim = if line.contains(',') {
        Delim::Comma
    } else if line.contains(';') {
        Delim::Semicolon
    } else {
        Delim::Whitespace
    };
    let first = split(line, delim);
    let is_header = first
        .first()
        .map(|t| t.parse::<f64>().is_err())
        .unwrap_or(false);
    let fmt_err = |message: String| CloudError::Format {
        path: path.to_path_buf(),
        message,
    };
    let mut exact = None;
    let source;
    let cols: Vec<Column> = if let Some(c) = &opts.columns {
        source = "as given".to_string();
        c.clone()
    } else if is_header {
        source = format!("named by the header on line {line_no}");
        // Tab-separated headers may hold names with spaces ("Segmentation Index").
        let names: Vec<&str> = if delim == Delim::Whitespace && line.contains('\t') {
            line.split('\t')
                .map(str::trim)
                .filter(|s| !s.is_empty())
                .collect()
        } else {
            first.clone()
        };
        let mut cols: Vec<Column> = names
            .iter()
            .map(|n| column_of_name(n, opts.class_field.as_deref(), opts.space_field.as_deref()))
            .collect();
        // In a space-wise cloud, a lone `label` (or `class`) column is the space.
        if opts.role == Role::Spaces && !cols.contains(&Column::Space) {
            if let Some(k) = cols.iter().position(|c| *c == Column::Class) {
                cols[k] = Column::Space;
            }
        }
        let wanted_class = matches!(opts.role, Role::Semantic | Role::Combined);
        let wanted_space = matches!(opts.role, Role::Spaces | Role::Combined);
        let available = names.join(", ");
        if wanted_class && !cols.contains(&Column::Class) {
            return Err(CloudError::MissingField {
                path: path.to_path_buf(),
                what: "class",
                wanted: opts
                    .class_field
                    .clone()
                    .unwrap_or_else(|| CLASS_NAMES.join("/")),
                available,
            });
        }
        if wanted_space && !cols.contains(&Column::Space) {
            return Err(CloudError::MissingField {
                path: path.to_path_buf(),
                what: "space",
                wanted: opts
                    .space_field
                    .clone()
                    .unwrap_or_else(|| SPACE_NAMES.join("/")),
                available,
            });
        }
        check_layout(&cols).map_err(|m| fmt_err(format!("header on line {line_no}: {m}")))?;
        cols
    } else {
        let n = first.len();
        exact = Some(n);
        source = format!("taken from line {line_no}");
        use Column::*;
        let mut cols = if kind != Kind::Labelled {
            let ext = if kind == Kind::Pts { "pts" } else { "xyz" };
            if n < 3 {
                return Err(CloudError::Parse {
                    path: path.to_path_buf(),
                    line: line_no,
                    message: format!("expected x y z (a .{ext} line is x y z, x y z intensity, x y z r g b or x y z intensity r g b), found {n} columns"),
                });
            }
            let cols = scan_columns(n);
            if opts.role != Role::Points {
                let what = if opts.role == Role::Spaces {
                    "space"
                } else {
                    "class"
                };
                let names: Vec<&str> = cols.iter().map(|c| c.name()).collect();
                return Err(fmt_err(format!(
                    "a .{ext} file without a header holds a raw scan: its {n} columns were taken to be {} (from line {line_no}), with no {what}; read it as a scan to be segmented (--cloud), or name its columns with --columns",
                    names.join(" ")
                )));
            }
            cols
        } else {
            match (opts.role, n) {
                (Role::Points, 3) => vec![X, Y, Z],
                (Role::Points, 4) => vec![X, Y, Z, Class],
                (_, 0..=3) => {
                    return Err(CloudError::Parse {
                        path: path.to_path_buf(),
                        line: line_no,
                        message: format!("expected x y z and a label, found {n} columns"),
                    })
                }
                // x y z class space as written; more columns without a header are attributes
                // (colour, intensity) of a raw scan.
                (Role::Points, 5) => vec![X, Y, Z, Class, Space],
                (Role::Points, _) => vec![X, Y, Z],
                (Role::Semantic, _) => vec![X, Y, Z, Class],
                (Role::Spaces, _) => vec![X, Y, Z, Space],
                (Role::Combined, 4) => {
                    return Err(fmt_err(
                        "4 columns but a combined cloud needs x y z class space: pass --columns x,y,z,class,space (or another layout), or use --semantic and --spaces".into(),
                    ))
                }
                (Role::Combined, _) => vec![X, Y, Z, Class, Space],
            }
        };
        // Every column named, those not read too.
        cols.resize(n, Skip);
        cols
    };
    let pos = |c: Column| cols.iter().position(|k| *k == c);
    let ix = [
        pos(Column::X).unwrap(),
        pos(Column::Y).unwrap(),
        pos(Column::Z).unwrap(),
    ];
    let class = pos(Column::Class);
    let space = pos(Column::Space);
    if matches!(opts.role, Role::Semantic | Role::Combined) && class.is_none() {
        return Err(fmt_err("the column layout has no class column".into()));
    }
    if matches!(opts.role, Role::Spaces | Role::Combined) && space.is_none() {
        return Err(fmt_err("the column layout has no space column".into()));
    }
    let width = ix.iter().copied().chain(class).chain(space).max().unwrap() + 1;
    let mut l = Layout {
        cols,
        delim,
        ix,
        class,
        space,
        width,
        slots: Vec::new(),
        exact,
        source,
        counts: kind == Kind::Pts,
        codes: chunk::code_table(classes),
    };
    l.slots = chunk::slots(&l);
    Ok((l, is_header))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str, role: Role) -> Result<PointCloud, CloudError> {
        read_as(text, "t.txt", role)
    }

    #[test]
    fn thesis_table_3_1_with_tab_header_and_names() {
        let t = "X\tY\tZ\tSegmentation Index\tClass\n19.57049942\t5.06750011\t2.73000002\t0\tceiling\n13.51636947\t3.98419843\t2.83166155\t3\twalls\n";
        let c = read(t, Role::Semantic).unwrap();
        assert_eq!(c.len(), 2);
        assert_eq!(c.class, vec![Class::Ceiling, Class::Wall]);
        assert!((c.x[0] - 19.57049942).abs() < 1e-12);
    }

    #[test]
    fn spaces_and_combined_without_header() {
        let c = read("1 2 0 4\n3,4,0,-1\n", Role::Spaces);
        assert!(c.is_err(), "mixed delimiters are a parse error");
        let c = read("1 2 0 4\n3 4 0 -1\n5 6 0 Room_2\n", Role::Spaces).unwrap();
        assert_eq!(c.space[1], NO_SPACE);
        assert_eq!(c.labels.len(), 2);
        let c = read("1,2,0,1,7\n", Role::Combined).unwrap();
        assert_eq!(c.class[0], Class::Floor);
        assert_eq!(c.labels.get(c.space[0]), &Label::Int(7));
    }

    #[test]
    fn an_unlabelled_cloud_needs_only_coordinates() {
        let c = read("1 2 0\n3 4 0.5\n", Role::Points).unwrap();
        assert_eq!(c.len(), 2);
        assert_eq!(c.class, vec![Class::Other; 2]);
        assert_eq!(c.space, vec![NO_SPACE; 2]);
        let c = read("x y z intensity\n1 2 0 17\n", Role::Points).unwrap();
        assert_eq!(c.class[0], Class::Other);
        let c = read("1 2 0 3\n", Role::Points).unwrap();
        assert_eq!(c.class[0], Class::Wall, "a fourth column is the class");
        assert!(read("1 2\n", Role::Points).is_err());
        let c = read("1 2 0 200 100 50\n", Role::Points).unwrap();
        assert_eq!(c.class[0], Class::Other, "colours are no class");
        let mut out = Vec::new();
        write(&mut out, &c, &ClassMap::thesis(), WriteLayout::Points).unwrap();
        assert_eq!(
            String::from_utf8(out).unwrap(),
            "x y z\n1.0000 2.0000 0.0000\n"
        );
    }

    #[test]
    fn a_space_wise_cloud_may_call_its_space_label() {
        let c = read("x y z label\n1 2 0 9\n", Role::Spaces).unwrap();
        assert_eq!(c.labels.get(c.space[0]), &Label::Int(9));
    }

    #[test]
    fn errors_name_the_line() {
        let e = read("x y z class\n1 2 3 3\n1 2 nan 3\n", Role::Semantic).unwrap_err();
        assert_eq!(e.to_string(), "t.txt:3: z coordinate \"nan\" is not finite");
        let e = read("1 2 3 3\n1 2\n", Role::Semantic).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("t.txt:2: expected at least 4 columns"),
            "{e}"
        );
        let e = read("x y z r g b\n1 2 3 0 0 0\n", Role::Semantic).unwrap_err();
        assert!(
            matches!(e, CloudError::MissingField { what: "class", .. }),
            "{e}"
        );
        let e = read("1 2 3 banana\n", Role::Semantic).unwrap_err();
        assert!(e.to_string().contains("banana"));
    }

    /// Issue 14: non-UTF-8 text gave no line number; a 2 GB line asked for 4 GB.
    #[test]
    fn non_utf8_and_huge_lines_name_their_line() {
        let mut c = PointCloud::default();
        let o = TextOptions::new(Role::Semantic);
        let e = super::read(
            &b"1 2 3 3\n1 2 3 \xe9\n"[..],
            Path::new("t.txt"),
            &o,
            &ClassMap::thesis(),
            &mut c,
        )
        .unwrap_err();
        assert!(
            e.to_string()
                .starts_with("t.txt:2: byte 7 of the line is not UTF-8"),
            "{e}"
        );
        let mut big = b"1 2 3 3\n".to_vec();
        big.extend(std::iter::repeat_n(b' ', crate::guard::MAX_LINE + 1));
        let e = super::read(
            &big[..],
            Path::new("t.txt"),
            &o,
            &ClassMap::thesis(),
            &mut c,
        )
        .unwrap_err();
        assert!(
            e.to_string().starts_with("t.txt:2: the line is longer"),
            "{e}"
        );
    }

    /// Issue 14: a sparse 2 GB file (one line of zeros) asked for 4 GB.
    #[test]
    fn a_sparse_2_gb_file_is_refused_at_its_first_line() {
        let p = std::env::temp_dir().join(format!("spacewise-sparse-{}.txt", std::process::id()));
        let f = std::fs::File::create(&p).unwrap();
        f.set_len(2 << 30).unwrap();
        let mut c = PointCloud::default();
        let e = read_path(
            &p,
            &TextOptions::new(Role::Semantic),
            &ClassMap::thesis(),
            &mut c,
        )
        .unwrap_err();
        let _ = std::fs::remove_file(&p);
        assert!(e.to_string().ends_with(":1: the line is longer than 1048576 bytes: the file is damaged or not a text cloud"), "{e}");
    }

    /// Issue 14: the text reader loaded every point whatever `--max-points` said.
    #[test]
    fn max_points_thins_while_streaming() {
        let text: String = (0..10_000).map(|i| format!("{i} 0 0 3\n")).collect();
        let mut o = TextOptions::new(Role::Semantic);
        o.max_points = Some(1000);
        let mut c = PointCloud::default();
        read_str(&text, "t.txt", &o, &ClassMap::thesis(), &mut c).unwrap();
        assert!((500..=1000).contains(&c.len()), "{}", c.len());
        let k = c.x[1] - c.x[0];
        assert!(k >= 10.0 && c.x.windows(2).all(|w| w[1] - w[0] == k));
    }

    fn read_as(text: &str, name: &str, role: Role) -> Result<PointCloud, CloudError> {
        let mut c = PointCloud::default();
        read_str(
            text,
            name,
            &TextOptions::new(role),
            &ClassMap::thesis(),
            &mut c,
        )?;
        Ok(c)
    }

    /// Issue 31: a Leica PTS export, its count line first, was refused.
    #[test]
    fn pts_files_are_raw_scans_with_their_counts_skipped() {
        let t = "3\n12.5 3.25 1.5 -1024 200 180 160\n12.75 3.25 1.5 -998 201 181 161\n13 3.5 2 -1001 10 20 30\n";
        let c = read_as(t, "scan.pts", Role::Points).unwrap();
        assert_eq!(c.len(), 3);
        assert_eq!((c.x[0], c.y[0], c.z[0]), (12.5, 3.25, 1.5));
        assert_eq!(c.class, vec![Class::Other; 3], "the intensity is no class");
        assert_eq!(c.space, vec![NO_SPACE; 3]);
        assert!(c.unknown_codes.is_empty());
        // Several scans in one file, each after its count; x y z intensity; x y z; x y z r g b.
        let t = "2\n0 0 0 -5\n1 0 0 7\n1\n2 0 0 9\n";
        let c = read_as(t, "two.pts", Role::Points).unwrap();
        assert_eq!(c.x, vec![0.0, 1.0, 2.0]);
        assert_eq!(c.class, vec![Class::Other; 3]);
        let c = read_as("2\n0 0 0\n1 1 1\n", "xyz.pts", Role::Points).unwrap();
        assert_eq!(c.len(), 2);
        let c = read_as("1\n0 0 0 255 128 0\n", "rgb.pts", Role::Points).unwrap();
        assert_eq!((c.len(), c.class[0]), (1, Class::Other));
        // A line of other columns than the first point's says what they were taken to be.
        let e = read_as("2\n0 0 0 -5 1 2 3\n1 0 0 -5\n", "bad.pts", Role::Points).unwrap_err();
        assert_eq!(
            e.to_string(),
            "bad.pts:3: expected 7 columns (x y z intensity r g b, taken from line 2), found 4"
        );
        // A labelled role cannot take a raw scan.
        let e = read_as("2\n0 0 0 -5 1 2 3\n", "scan.pts", Role::Semantic).unwrap_err();
        assert_eq!(
            e.to_string(),
            "scan.pts: a .pts file without a header holds a raw scan: its 7 columns were taken to be x y z intensity r g b (from line 2), with no class; read it as a scan to be segmented (--cloud), or name its columns with --columns"
        );
        let e = read_as("5\n0 0\n", "short.pts", Role::Points).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("short.pts:2: expected x y z (a .pts line is"),
            "{e}"
        );
    }

    /// Issue 31: XYZ files with intensity and colour had the intensity read as a class.
    #[test]
    fn xyz_files_with_intensity_and_colour_are_raw_scans() {
        for (t, n) in [
            ("0 0 0 3\n1 0 0 3\n", 2),
            ("0 0 0 255 0 0\n1 0 0 255 0 0\n", 2),
            ("0,0,0,0.5,255,0,0\n1,0,0,0.25,255,0,0\n", 2),
        ] {
            let c = read_as(t, "scan.xyz", Role::Points).unwrap();
            assert_eq!(c.len(), n);
            assert_eq!(c.class, vec![Class::Other; n], "{t:?}");
            assert!(c.unknown_codes.is_empty());
        }
        let e = read_as("0 0 0 3\n1 0 0\n", "scan.xyz", Role::Points).unwrap_err();
        assert_eq!(
            e.to_string(),
            "scan.xyz:2: expected 4 columns (x y z intensity, taken from line 1), found 3"
        );
        // The same lines in a .txt are labelled, as S3DIS-like exports are.
        let c = read_as("0 0 0 3\n1 0 0 3\n", "scan.txt", Role::Points).unwrap();
        assert_eq!(c.class, vec![Class::Wall; 2]);
        // A header names the columns whatever the extension.
        let c = read_as("x y z class\n0 0 0 3\n", "labelled.xyz", Role::Semantic).unwrap();
        assert_eq!(c.class, vec![Class::Wall]);
    }

    /// The error names what the columns were taken from: the first line, a header, or the
    /// caller's layout.
    #[test]
    fn column_errors_say_where_the_columns_came_from() {
        let e = read("# scan\n1 2 3 3\n0 0 0 3\n1 2 3 4 5 6 7\n", Role::Semantic).unwrap_err();
        assert_eq!(
            e.to_string(),
            "t.txt:4: expected 4 columns (x y z class, taken from line 2), found 7"
        );
        let e = read("x y z class\n1 2 3 3\n1 2\n", Role::Semantic).unwrap_err();
        assert_eq!(
            e.to_string(),
            "t.txt:3: expected at least 4 columns (x y z class, named by the header on line 1), found 2"
        );
        // With a header, more columns than it names are read past, as always.
        let c = read("x y z class\n1 2 3 3 9\n", Role::Semantic).unwrap();
        assert_eq!(c.len(), 1);
    }

    /// Lines with other Unicode spaces split and trim as `str` does; comments, blank lines and
    /// CRLF anywhere.
    #[test]
    fn unicode_spaces_comments_and_crlf() {
        let t = "x y z class\r\n\r\n  # a comment\r\n1\u{a0}2 3 3\u{2003}\r\n// another\n% and\n\t\n4 5 6 1\n7 8 9 0";
        let c = read(t, Role::Semantic).unwrap();
        assert_eq!(c.x, vec![1.0, 4.0, 7.0]);
        assert_eq!(c.class, vec![Class::Wall, Class::Floor, Class::Ceiling]);
        let t = "1;2;3;3\n4 ; 5;6 ;\u{a0}1\n";
        let c = read(t, Role::Semantic).unwrap();
        assert_eq!(c.class, vec![Class::Wall, Class::Floor]);
    }

    /// Many blocks and chunks: every point in order, the first error by line order, the same
    /// cloud with a sink and with thinning as points come.
    #[test]
    fn large_files_read_in_order_with_the_first_error_by_line() {
        let n = 1_500_000;
        let mut t = String::from("x y z class space\n");
        for i in 0..n {
            use std::fmt::Write as _;
            let _ = write!(
                t,
                "{}.25 {} {:.3} {} {}",
                i,
                i % 7,
                i as f64 / 3.0,
                i % 4,
                i / 100_000
            );
            t.push_str(if i % 3 == 0 { "\r\n" } else { "\n" });
            if i % 250_000 == 0 {
                t.push_str("# a comment\n\n");
            }
        }
        assert!(t.len() > 2 * BLOCK, "{}", t.len());
        let c = read(&t, Role::Combined).unwrap();
        assert_eq!(c.len(), n);
        assert!(c.x.iter().enumerate().all(|(i, x)| *x == i as f64 + 0.25));
        assert!(c
            .class
            .iter()
            .enumerate()
            .all(|(i, k)| *k == ClassMap::thesis().class_of_code((i % 4) as i64)));
        assert_eq!(c.labels.len(), 15);
        assert_eq!(c.labels.get(c.space[n - 1]), &Label::Int(14));
        // Errors late in the file, the earlier one in a later chunk's text reported first.
        let lines: Vec<&str> = t.split_inclusive('\n').collect();
        let mut bad = lines.clone();
        bad[1_200_000] = "1 2 oops 3 1\n";
        bad[1_300_000] = "1 2\n";
        let e = read(&bad.concat(), Role::Combined).unwrap_err();
        assert_eq!(
            e.to_string(),
            "t.txt:1200001: z coordinate \"oops\" is not a number"
        );
        // Thinned as it streams: every k-th point, as before.
        let mut o = TextOptions::new(Role::Combined);
        o.max_points = Some(100_000);
        let mut thin = PointCloud::default();
        read_str(&t, "t.txt", &o, &ClassMap::thesis(), &mut thin).unwrap();
        let k = (thin.x[1] - thin.x[0]) as usize;
        assert!(k.is_power_of_two() && thin.len() == n.div_ceil(k) && thin.len() <= 100_000);
        assert!(thin.x.iter().enumerate().all(|(i, x)| *x == c.x[i * k]));
        assert!(thin
            .space
            .iter()
            .enumerate()
            .all(|(i, s)| thin.labels.get(*s) == c.labels.get(c.space[i * k])));
    }

    #[test]
    fn explicit_columns_and_unknown_codes() {
        let mut c = PointCloud::default();
        let mut o = TextOptions::new(Role::Semantic);
        o.columns = Some(parse_columns("x,y,z,r,g,b,class").unwrap());
        read_str(
            "1,2,3,9,9,9,3\n1,2,3,9,9,9,42\n",
            "c.csv",
            &o,
            &ClassMap::thesis(),
            &mut c,
        )
        .unwrap();
        assert_eq!(c.class, vec![Class::Wall, Class::Other]);
        assert_eq!(c.unknown_codes.get("42"), Some(&1));
    }
}

/// Which columns [`write`] puts out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WriteLayout {
    /// `x y z class` for every point.
    Semantic,
    /// `x y z space` for the points that carry a space.
    Spaces,
    /// `x y z class space` for every point (`-1` for no space).
    Combined,
    /// `x y z` for every point: an unlabelled scan.
    Points,
}

/// Writes a text cloud with a header line; coordinates to 0.1 mm, classes as their codes.
pub fn write<W: std::io::Write>(
    mut w: W,
    cloud: &PointCloud,
    classes: &ClassMap,
    layout: WriteLayout,
) -> std::io::Result<()> {
    use std::fmt::Write as _;
    let header = match layout {
        WriteLayout::Semantic => "x y z class\n",
        WriteLayout::Spaces => "x y z space\n",
        WriteLayout::Combined => "x y z class space\n",
        WriteLayout::Points => "x y z\n",
    };
    w.write_all(header.as_bytes())?;
    let mut buf = String::with_capacity(1 << 20);
    for i in 0..cloud.len() {
        let space = cloud.space[i];
        if layout == WriteLayout::Spaces && space == NO_SPACE {
            continue;
        }
        let _ = write!(buf, "{:.4} {:.4} {:.4}", cloud.x[i], cloud.y[i], cloud.z[i]);
        if matches!(layout, WriteLayout::Semantic | WriteLayout::Combined) {
            let _ = write!(buf, " {}", classes.code_of(cloud.class[i]).unwrap_or(-1));
        }
        if matches!(layout, WriteLayout::Spaces | WriteLayout::Combined) {
            if space == NO_SPACE {
                buf.push_str(" -1");
            } else {
                let _ = write!(buf, " {}", cloud.labels.get(space));
            }
        }
        buf.push('\n');
        if buf.len() > (1 << 20) - 256 {
            w.write_all(buf.as_bytes())?;
            buf.clear();
        }
    }
    w.write_all(buf.as_bytes())
}
