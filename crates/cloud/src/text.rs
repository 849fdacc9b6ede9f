//! Text clouds: `x y z label` lines separated by spaces, tabs, commas or semicolons.
//!
//! A header line is optional; when present its names pick the columns (`x`, `y`, `z`, a class
//! column such as `class`/`label`/`classification`/`segmentation index`, a space column such as
//! `space`/`room`/`space_id`). Without one, the role decides: `x y z class` for a semantic cloud,
//! `x y z space` for a space-wise cloud and `x y z class space` for a combined one. Lines starting
//! with `#`, `//` or `%` are comments. Lines are parsed in parallel, a batch at a time; a line
//! longer than [`crate::guard::MAX_LINE`] or not UTF-8 is an error naming it, and past
//! `max_points` the points are thinned evenly as the file streams.

use crate::feed::RunSink;
use crate::guard::{self, Thinner};
use crate::{class::Class, ClassMap, CloudError, PointCloud, Role, NO_SPACE};
use rayon::prelude::*;
use spacewise_model::Label;
use std::io::BufRead;
use std::path::Path;

/// One column of a text layout.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Column {
    X,
    Y,
    Z,
    Class,
    Space,
    /// Any other column (colour, intensity, ...), ignored.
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

enum SpaceTok {
    None,
    Int(i64),
    Text(String),
}

struct Row {
    p: [f64; 3],
    class: Class,
    unknown_code: bool,
    space: SpaceTok,
}

struct Layout {
    cols: Vec<Column>,
    delim: Delim,
    ix: [usize; 3],
    class: Option<usize>,
    space: Option<usize>,
    width: usize,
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

/// [`read`], each run of points handed on to `sink` once read: after each batch of lines,
/// while the next is read (see [`crate::feed`]; a thinning of points already handed on
/// invalidates it).
pub fn read_fed<R: BufRead>(
    mut reader: R,
    path: &Path,
    opts: &TextOptions,
    classes: &ClassMap,
    cloud: &mut PointCloud,
    sink: Option<&mut dyn RunSink>,
) -> Result<(), CloudError> {
    const BATCH: usize = 1 << 16;
    const BATCH_BYTES: usize = 16 << 20;
    let mut layout: Option<Layout> = None;
    let mut batch: Vec<(usize, String)> = Vec::with_capacity(BATCH);
    let mut bytes = 0;
    let mut line_no = 0usize;
    let mut buf = Vec::new();
    let mut thin = Thinner::new(opts.max_points);
    let start = cloud.len();
    crate::feed::with_feeder(sink, start, |mut feeder| {
        // After a batch: thinned (which invalidates what was handed on), then handed on.
        let mut after = |cloud: &mut PointCloud, thin: &mut Thinner| {
            let halved = thin.trim(cloud, start);
            if let Some(f) = feeder.as_deref_mut() {
                if halved {
                    f.invalidate();
                }
                f.feed(crate::feed::Columns::of(cloud));
            }
        };
        loop {
            if !guard::read_line(&mut reader, &mut buf, path, line_no + 1)? {
                break;
            }
            line_no += 1;
            let line = guard::text(&buf);
            if is_comment(line) {
                continue;
            }
            if layout.is_none() {
                let (l, header) = detect_layout(line, line_no, path, opts)?;
                layout = Some(l);
                if header {
                    continue;
                }
            }
            let line = line.trim_end().to_string();
            bytes += line.len();
            batch.push((line_no, line));
            if batch.len() == BATCH || bytes >= BATCH_BYTES {
                if let Some(l) = &layout {
                    flush(&mut batch, l, path, classes, cloud, &mut thin)?;
                }
                after(cloud, &mut thin);
                bytes = 0;
            }
        }
        if let Some(l) = &layout {
            flush(&mut batch, l, path, classes, cloud, &mut thin)?;
            after(cloud, &mut thin);
        }
        if let Some(f) = feeder {
            f.finish(crate::feed::Columns::of(cloud));
        }
        Ok(())
    })
}

fn detect_layout(
    line: &str,
    line_no: usize,
    path: &Path,
    opts: &TextOptions,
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
    let cols: Vec<Column> = if let Some(c) = &opts.columns {
        c.clone()
    } else if is_header {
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
        use Column::*;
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
    Ok((
        Layout {
            cols,
            delim,
            ix,
            class,
            space,
            width,
        },
        is_header,
    ))
}

fn parse_row(
    line: &str,
    line_no: usize,
    l: &Layout,
    path: &Path,
    classes: &ClassMap,
) -> Result<Row, CloudError> {
    let err = |message: String| CloudError::Parse {
        path: path.to_path_buf(),
        line: line_no,
        message,
    };
    let toks = split(line, l.delim);
    if toks.len() < l.width {
        let names: Vec<&str> = l.cols[..l.width.min(l.cols.len())]
            .iter()
            .map(|c| c.name())
            .collect();
        return Err(err(format!(
            "expected at least {} columns ({}), found {}",
            l.width,
            names.join(" "),
            toks.len()
        )));
    }
    let mut p = [0.0; 3];
    for (k, name) in ["x", "y", "z"].iter().enumerate() {
        let t = toks[l.ix[k]];
        let v: f64 = t
            .parse()
            .map_err(|_| err(format!("{name} coordinate {t:?} is not a number")))?;
        if !v.is_finite() {
            return Err(err(format!("{name} coordinate {t:?} is not finite")));
        }
        p[k] = v;
    }
    let (class, unknown_code) = match l.class {
        None => (Class::Other, false),
        Some(i) => {
            let t = toks[i];
            let c = classes.class_of_token(t).ok_or_else(|| {
                err(format!(
                    "class {t:?} is neither an integer code nor a class name"
                ))
            })?;
            let unknown = c == Class::Other
                && t.parse::<f64>()
                    .map(|v| !classes.knows(v as i64))
                    .unwrap_or(false);
            (c, unknown)
        }
    };
    let space = match l.space {
        None => SpaceTok::None,
        Some(i) => {
            let t = toks[i].trim();
            if t.is_empty() || t.eq_ignore_ascii_case("nan") || t.eq_ignore_ascii_case("none") {
                SpaceTok::None
            } else {
                match Label::parse(t) {
                    Label::Int(v) if v < 0 => SpaceTok::None,
                    Label::Int(v) => SpaceTok::Int(v),
                    Label::Text(s) => SpaceTok::Text(s),
                }
            }
        }
    };
    Ok(Row {
        p,
        class,
        unknown_code,
        space,
    })
}

fn flush(
    batch: &mut Vec<(usize, String)>,
    l: &Layout,
    path: &Path,
    classes: &ClassMap,
    cloud: &mut PointCloud,
    thin: &mut Thinner,
) -> Result<(), CloudError> {
    let path = path.to_path_buf();
    let rows: Vec<Result<Row, CloudError>> = batch
        .par_iter()
        .map(|(n, line)| parse_row(line, *n, l, &path, classes))
        .collect();
    cloud.x.reserve(rows.len());
    for (row, (_, line)) in rows.into_iter().zip(batch.iter()) {
        let row = row?;
        if !thin.keep() {
            continue;
        }
        if row.unknown_code {
            let tok = split(line, l.delim)[l.class.unwrap()].to_string();
            cloud.note_unknown(&tok);
        }
        let space = match row.space {
            SpaceTok::None => NO_SPACE,
            SpaceTok::Int(v) => cloud.labels.intern(Label::Int(v)),
            SpaceTok::Text(s) => cloud.labels.intern(Label::Text(s)),
        };
        cloud.push(row.p, row.class, space);
    }
    batch.clear();
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str, role: Role) -> Result<PointCloud, CloudError> {
        let mut c = PointCloud::default();
        read_str(
            text,
            "t.txt",
            &TextOptions::new(role),
            &ClassMap::thesis(),
            &mut c,
        )?;
        Ok(c)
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
