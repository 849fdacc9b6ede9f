//! PLY clouds, ASCII and binary (little and big endian), read in chunks; and a binary writer.
//!
//! The class comes from a named vertex property (default: the first of `class`, `label`,
//! `classification`, `semantic`, `scalar_class`, `scalar_label`), the space from another
//! (`space`, `room`, `space_id`, `room_id`, `scalar_space`); a negative space means "no space".

use crate::guard;
use crate::{ClassMap, CloudError, PointCloud, ReadOptions, Role, NO_SPACE};
use rayon::prelude::*;
use std::io::{BufRead, Read, Write};
use std::path::Path;

const CLASS_NAMES: &[&str] = &[
    "class",
    "label",
    "classification",
    "semantic",
    "scalar_class",
    "scalar_label",
];
const SPACE_NAMES: &[&str] = &["space", "room", "space_id", "room_id", "scalar_space"];

/// Whether the file starts with the PLY magic line.
pub fn is_ply(path: &Path) -> Result<bool, CloudError> {
    let mut f = std::fs::File::open(path).map_err(|e| CloudError::Open {
        path: path.to_path_buf(),
        source: e,
    })?;
    let mut magic = [0u8; 4];
    let n = f.read(&mut magic).map_err(|e| CloudError::Io {
        path: path.to_path_buf(),
        source: e,
    })?;
    Ok(n >= 3 && &magic[..3] == b"ply" && (n == 3 || magic[3] == b'\n' || magic[3] == b'\r'))
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Encoding {
    Ascii,
    Little,
    Big,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(s: &str) -> Option<Scalar> {
        Some(match s {
            "char" | "int8" => Scalar::I8,
            "uchar" | "uint8" => Scalar::U8,
            "short" | "int16" => Scalar::I16,
            "ushort" | "uint16" => Scalar::U16,
            "int" | "int32" => Scalar::I32,
            "uint" | "uint32" => Scalar::U32,
            "float" | "float32" => Scalar::F32,
            "double" | "float64" => Scalar::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }

    fn decode(self, b: &[u8], enc: Encoding) -> f64 {
        macro_rules! get {
            ($t:ty, $n:expr) => {{
                let mut a = [0u8; $n];
                a.copy_from_slice(&b[..$n]);
                if enc == Encoding::Big {
                    <$t>::from_be_bytes(a) as f64
                } else {
                    <$t>::from_le_bytes(a) as f64
                }
            }};
        }
        match self {
            Scalar::I8 => b[0] as i8 as f64,
            Scalar::U8 => b[0] as f64,
            Scalar::I16 => get!(i16, 2),
            Scalar::U16 => get!(u16, 2),
            Scalar::I32 => get!(i32, 4),
            Scalar::U32 => get!(u32, 4),
            Scalar::F32 => get!(f32, 4),
            Scalar::F64 => get!(f64, 8),
        }
    }
}

/// An element of the header: name, count, properties (`None` for list properties).
type Element = (String, u64, Vec<(String, Option<Scalar>)>);

struct Header {
    encoding: Encoding,
    vertices: u64,
    props: Vec<(String, Scalar)>,
    /// Bytes of fixed-size elements before the vertex element (binary only).
    skip_bytes: u64,
    /// Lines of elements before the vertex element (ASCII only).
    skip_lines: u64,
    /// Lines and bytes of the header itself.
    lines: usize,
    bytes: u64,
}

fn read_header<R: BufRead>(r: &mut R, path: &Path) -> Result<Header, CloudError> {
    let fmt = |m: String| CloudError::Format {
        path: path.to_path_buf(),
        message: m,
    };
    let mut buf = Vec::new();
    let mut encoding = None;
    let mut elements: Vec<Element> = Vec::new();
    let mut lines = 0;
    let mut bytes = 0u64;
    loop {
        if lines >= 10_000 {
            return Err(fmt("the PLY header is longer than 10 000 lines".into()));
        }
        if !guard::read_line(r, &mut buf, path, lines + 1)? {
            return Err(fmt("the PLY header has no end_header line".into()));
        }
        lines += 1;
        bytes += buf.len() as u64;
        let line = guard::text(&buf);
        let toks: Vec<&str> = line.split_whitespace().collect();
        let at = |m: String| CloudError::Parse {
            path: path.to_path_buf(),
            line: lines,
            message: m,
        };
        match toks.as_slice() {
            ["ply"] | [] => {}
            ["comment", ..] | ["obj_info", ..] => {}
            ["format", f, _] => {
                encoding = Some(match *f {
                    "ascii" => Encoding::Ascii,
                    "binary_little_endian" => Encoding::Little,
                    "binary_big_endian" => Encoding::Big,
                    other => return Err(at(format!("unknown PLY format {other:?}"))),
                })
            }
            ["element", name, count] => {
                let c: u64 = count
                    .parse()
                    .map_err(|_| at(format!("element count {count:?} is not a number")))?;
                elements.push((name.to_string(), c, Vec::new()));
            }
            ["property", "list", _, _, name] => {
                let e = elements
                    .last_mut()
                    .ok_or_else(|| at("a property before any element".into()))?;
                e.2.push((name.to_string(), None));
            }
            ["property", ty, name] => {
                let e = elements
                    .last_mut()
                    .ok_or_else(|| at("a property before any element".into()))?;
                let s = Scalar::parse(ty)
                    .ok_or_else(|| at(format!("unknown property type {ty:?} of {name}")))?;
                e.2.push((name.to_string(), Some(s)));
            }
            ["end_header"] => break,
            _ => return Err(at(format!("unexpected header line {:?}", line.trim()))),
        }
    }
    let encoding = encoding.ok_or_else(|| fmt("the PLY header has no format line".into()))?;
    let mut skip_bytes = 0u64;
    let mut skip_lines = 0u64;
    for (name, count, props) in elements {
        if name == "vertex" {
            let mut out = Vec::new();
            for (n, s) in props {
                let s =
                    s.ok_or_else(|| fmt(format!("vertex list property {n:?} is not supported")))?;
                out.push((n, s));
            }
            return Ok(Header {
                encoding,
                vertices: count,
                props: out,
                skip_bytes,
                skip_lines,
                lines,
                bytes,
            });
        }
        if props.iter().any(|p| p.1.is_none()) && encoding != Encoding::Ascii {
            return Err(fmt(format!(
                "element {name:?} with list properties comes before the vertices"
            )));
        }
        let size: u64 = props
            .iter()
            .map(|p| p.1.map_or(0, |s| s.size() as u64))
            .sum();
        let b = guard::mul(count, size, path, &format!("size of element {name:?}"))?;
        skip_bytes = skip_bytes
            .checked_add(b)
            .ok_or_else(|| fmt("the elements before the vertices overflow in size".into()))?;
        skip_lines = skip_lines.saturating_add(count);
    }
    Err(fmt("the PLY file has no vertex element".into()))
}

/// A property by name; the defaults also match CloudCompare's `scalar_` prefix
/// (`scalar_Classification`).
fn find(props: &[(String, Scalar)], wanted: Option<&str>, defaults: &[&str]) -> Option<usize> {
    let bare = |n: &str| n.strip_prefix("scalar_").unwrap_or(n).to_ascii_lowercase();
    match wanted {
        Some(w) => props.iter().position(|p| p.0.eq_ignore_ascii_case(w)),
        None => defaults
            .iter()
            .find_map(|d| props.iter().position(|p| bare(&p.0) == bare(d))),
    }
}

/// Reads a PLY file into `cloud`.
pub fn read_path(
    path: &Path,
    opts: &ReadOptions,
    classes: &ClassMap,
    cloud: &mut PointCloud,
) -> Result<(), CloudError> {
    let (mut r, file_len) = guard::open(path)?;
    let h = read_header(&mut r, path)?;
    let names = || {
        h.props
            .iter()
            .map(|p| p.0.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let pos = |n: &str| {
        h.props
            .iter()
            .position(|p| p.0 == n)
            .ok_or_else(|| CloudError::MissingField {
                path: path.to_path_buf(),
                what: "coordinate",
                wanted: n.into(),
                available: names(),
            })
    };
    let ix = [pos("x")?, pos("y")?, pos("z")?];
    let mut class = find(&h.props, opts.class_field.as_deref(), CLASS_NAMES);
    let mut space = find(&h.props, opts.space_field.as_deref(), SPACE_NAMES);
    // In a space-wise cloud, a lone `label` (or `class`) property is the space.
    if opts.role == Role::Spaces && space.is_none() && opts.space_field.is_none() {
        space = class.take();
    }
    if matches!(opts.role, Role::Semantic | Role::Combined) && class.is_none() {
        return Err(CloudError::MissingField {
            path: path.to_path_buf(),
            what: "class",
            wanted: opts
                .class_field
                .clone()
                .unwrap_or_else(|| CLASS_NAMES.join("/")),
            available: names(),
        });
    }
    if matches!(opts.role, Role::Spaces | Role::Combined) && space.is_none() {
        return Err(CloudError::MissingField {
            path: path.to_path_buf(),
            what: "space",
            wanted: opts
                .space_field
                .clone()
                .unwrap_or_else(|| SPACE_NAMES.join("/")),
            available: names(),
        });
    }
    let fields = Fields { ix, class, space };
    let stride = guard::stride(h.vertices, opts.max_points);
    let body = file_len.saturating_sub(h.bytes);
    match h.encoding {
        Encoding::Ascii => {
            // Every element line holds at least one value and its line end.
            if h.vertices.saturating_add(h.skip_lines) > body / 2 {
                return Err(guard::short(
                    path,
                    format!("{} vertex lines", h.vertices),
                    body,
                ));
            }
            read_ascii(r, path, &h, &fields, classes, cloud, stride)
        }
        enc => {
            let rec: u64 = h.props.iter().map(|p| p.1.size() as u64).sum();
            let need = guard::mul(h.vertices, rec, path, "size of the vertex data")?
                .saturating_add(h.skip_bytes);
            if need > body {
                return Err(guard::short(
                    path,
                    format!("{} vertices of {rec} bytes", h.vertices),
                    body,
                ));
            }
            read_binary(r, path, &h, enc, &fields, classes, cloud, stride)
        }
    }
}

struct Fields {
    ix: [usize; 3],
    class: Option<usize>,
    space: Option<usize>,
}

impl Fields {
    /// The property indices a record is decoded for: x, y, z, then class and space if any.
    fn wanted(&self) -> Vec<usize> {
        self.ix
            .iter()
            .copied()
            .chain(self.class)
            .chain(self.space)
            .collect()
    }
}

/// Pushes one record: `vals` holds x, y, z, then the class and the space where `f` has them.
fn push_record(
    vals: &[f64],
    f: &Fields,
    classes: &ClassMap,
    cloud: &mut PointCloud,
) -> Result<(), String> {
    let p = [vals[0], vals[1], vals[2]];
    if p.iter().any(|v| !v.is_finite()) {
        return Err(format!(
            "coordinates ({}, {}, {}) are not finite",
            p[0], p[1], p[2]
        ));
    }
    let class = match f.class {
        Some(_) => cloud.class_of_code(classes, vals[3] as i64),
        None => crate::Class::Other,
    };
    let k = 3 + f.class.is_some() as usize;
    let space = f.space.map_or(NO_SPACE, |_| cloud.space_of_value(vals[k]));
    cloud.push(p, class, space);
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn read_binary<R: Read>(
    mut r: R,
    path: &Path,
    h: &Header,
    enc: Encoding,
    f: &Fields,
    classes: &ClassMap,
    cloud: &mut PointCloud,
    stride: u64,
) -> Result<(), CloudError> {
    let io = |e| CloudError::Io {
        path: path.to_path_buf(),
        source: e,
    };
    std::io::copy(&mut r.by_ref().take(h.skip_bytes), &mut std::io::sink()).map_err(io)?;
    let offsets: Vec<usize> = h
        .props
        .iter()
        .scan(0, |o, p| {
            let at = *o;
            *o += p.1.size();
            Some(at)
        })
        .collect();
    let rec = h.props.iter().map(|p| p.1.size()).sum::<usize>();
    if rec == 0 {
        return Ok(());
    }
    let wanted = f.wanted();
    // Chunks of about 4 MiB, whatever the record size.
    let chunk = ((4usize << 20) / rec).max(1) as u64;
    let mut buf = vec![0u8; chunk as usize * rec];
    let mut done = 0u64;
    cloud.x.reserve((h.vertices / stride).min(1 << 26) as usize);
    while done < h.vertices {
        let n = (h.vertices - done).min(chunk);
        let bytes = &mut buf[..n as usize * rec];
        guard::read_records(&mut r, bytes, rec, done, h.vertices, "vertices", path)?;
        let (offsets, wanted) = (&offsets, &wanted);
        let decoded: Vec<f64> = bytes
            .par_chunks(rec)
            .flat_map_iter(|b| {
                wanted
                    .iter()
                    .map(move |&i| h.props[i].1.decode(&b[offsets[i]..], enc))
            })
            .collect();
        for (k, vals) in decoded.chunks(wanted.len()).enumerate() {
            let at = done + k as u64;
            if !at.is_multiple_of(stride) {
                continue;
            }
            push_record(vals, f, classes, cloud).map_err(|m| CloudError::Parse {
                path: path.to_path_buf(),
                line: at as usize + 1,
                message: format!("vertex {}: {m}", at + 1),
            })?;
        }
        done += n;
    }
    Ok(())
}

fn read_ascii<R: BufRead>(
    mut r: R,
    path: &Path,
    h: &Header,
    f: &Fields,
    classes: &ClassMap,
    cloud: &mut PointCloud,
    stride: u64,
) -> Result<(), CloudError> {
    let mut line_no = h.lines;
    let mut buf = Vec::new();
    for _ in 0..h.skip_lines {
        if !guard::read_line(&mut r, &mut buf, path, line_no + 1)? {
            return Err(CloudError::Parse {
                path: path.to_path_buf(),
                line: line_no + 1,
                message: "the file ends inside the elements before the vertices".into(),
            });
        }
        line_no += 1;
    }
    let wanted = f.wanted();
    let mut vals = vec![0.0; h.props.len()];
    let mut picked = vec![0.0; wanted.len()];
    for k in 0..h.vertices {
        line_no += 1;
        let err = |m: String| CloudError::Parse {
            path: path.to_path_buf(),
            line: line_no,
            message: m,
        };
        if !guard::read_line(&mut r, &mut buf, path, line_no)? {
            return Err(err(format!(
                "the file ends after {k} of {} vertices",
                h.vertices
            )));
        }
        let mut toks = guard::text(&buf).split_whitespace();
        for (i, v) in vals.iter_mut().enumerate() {
            let t = toks
                .next()
                .ok_or_else(|| err(format!("expected {} values, found {i}", h.props.len())))?;
            *v = t
                .parse()
                .map_err(|_| err(format!("{} value {t:?} is not a number", h.props[i].0)))?;
        }
        if !k.is_multiple_of(stride) {
            continue;
        }
        for (slot, &i) in picked.iter_mut().zip(&wanted) {
            *slot = vals[i];
        }
        push_record(&picked, f, classes, cloud).map_err(err)?;
    }
    Ok(())
}

/// Writes `cloud` as binary little-endian PLY with `x y z` (double), `class` and `space` (int;
/// -1 for none, and the class as its code in `classes`). Space labels must be integers.
pub fn write<W: Write>(mut w: W, cloud: &PointCloud, classes: &ClassMap) -> std::io::Result<()> {
    write!(
        w,
        "ply\nformat binary_little_endian 1.0\ncomment written by spacewise\nelement vertex {}\nproperty double x\nproperty double y\nproperty double z\nproperty int class\nproperty int space\nend_header\n",
        cloud.len()
    )?;
    crate::points::write_records(&mut w, cloud, Some(classes))
}

/// Writes `cloud` as binary PLY with coordinates only (`x y z` as doubles): a raw scan.
pub fn write_points<W: Write>(mut w: W, cloud: &PointCloud) -> std::io::Result<()> {
    write!(
        w,
        "ply\nformat binary_little_endian 1.0\ncomment written by spacewise\nelement vertex {}\nproperty double x\nproperty double y\nproperty double z\nend_header\n",
        cloud.len()
    )?;
    crate::points::write_records(&mut w, cloud, None)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Class;
    use spacewise_model::Label;

    fn tmp(name: &str, bytes: &[u8]) -> crate::scratch::Scratch {
        crate::scratch::Scratch::file(&format!("ply-{name}"), name, bytes)
    }

    #[test]
    fn a_raw_scan_has_coordinates_only() {
        let mut c = PointCloud::default();
        c.push([700_000.125, 5_300_000.5, 1.0], Class::Other, NO_SPACE);
        let mut bytes = Vec::new();
        write_points(&mut bytes, &c).unwrap();
        let p = tmp("raw.ply", &bytes);
        let mut back = PointCloud::default();
        let o = ReadOptions::new(crate::Role::Points);
        read_path(&p, &o, &ClassMap::thesis(), &mut back).unwrap();
        std::fs::remove_file(&p).ok();
        assert_eq!(
            (back.x[0], back.class[0], back.space[0]),
            (700_000.125, Class::Other, NO_SPACE)
        );
        let o = ReadOptions::new(crate::Role::Combined);
        assert!(read_path(&tmp("raw2.ply", &bytes), &o, &ClassMap::thesis(), &mut back).is_err());
    }

    #[test]
    fn binary_round_trip() {
        let mut c = PointCloud::default();
        let s = c.labels.intern(Label::Int(9));
        c.push([700_000.125, 5_300_000.5, 1.0], Class::Wall, NO_SPACE);
        c.push([1.0, 2.0, 0.0], Class::Floor, s);
        let mut bytes = Vec::new();
        write(&mut bytes, &c, &ClassMap::thesis()).unwrap();
        let p = tmp("rt.ply", &bytes);
        assert!(is_ply(&p).unwrap());
        let mut back = PointCloud::default();
        read_path(
            &p,
            &ReadOptions::new(Role::Combined),
            &ClassMap::thesis(),
            &mut back,
        )
        .unwrap();
        assert_eq!(back.x, c.x);
        assert_eq!(back.class, c.class);
        assert_eq!(back.space[0], NO_SPACE);
        assert_eq!(back.labels.get(back.space[1]), &Label::Int(9));
        // Truncated: an error naming the vertex, not a panic.
        let p = tmp("cut.ply", &bytes[..bytes.len() - 5]);
        let e = read_path(
            &p,
            &ReadOptions::new(Role::Combined),
            &ClassMap::thesis(),
            &mut PointCloud::default(),
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("announces 2 vertices of 32 bytes"),
            "{e}"
        );
    }

    fn read_bytes(name: &str, b: &[u8]) -> Result<PointCloud, CloudError> {
        let mut c = PointCloud::default();
        read_path(
            &tmp(name, b),
            &ReadOptions::new(Role::Semantic),
            &ClassMap::thesis(),
            &mut c,
        )?;
        Ok(c)
    }

    /// Issue 14: an ASCII element before `vertex` with a huge count skipped lines past the end
    /// of the file for ever.
    #[test]
    fn a_huge_element_before_the_vertices_is_an_error_not_a_hang() {
        let a = b"ply\nformat ascii 1.0\nelement camera 1000000000000\nproperty float f\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nproperty uchar class\nend_header\n1\n0 0 0 3\n";
        let e = read_bytes("skip.ply", a).unwrap_err();
        assert!(e.to_string().contains("announces"), "{e}");
        let a = b"ply\nformat ascii 1.0\nelement camera 3\nproperty float f\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nproperty uchar class\nend_header\n1 2 3 4 5 6 7\n";
        let e = read_bytes("skip2.ply", a).unwrap_err();
        assert!(e.to_string().contains("ends inside the elements"), "{e}");
    }

    /// Issue 14: ~10 000 properties made a 5 GB buffer from a 250 KB header; a huge vertex
    /// count was trusted.
    #[test]
    fn many_properties_and_huge_counts_stay_bounded() {
        let mut h = String::from("ply\nformat binary_little_endian 1.0\nelement vertex 2\n");
        for k in 0..9000 {
            h.push_str(&format!("property double p{k}\n"));
        }
        h.push_str("property double x\nproperty double y\nproperty double z\nproperty int class\nend_header\n");
        let mut b = h.into_bytes();
        b.extend(std::iter::repeat_n(0u8, 2 * (9003 * 8 + 4)));
        assert_eq!(read_bytes("props.ply", &b).unwrap().len(), 2);
        let big = b"ply\nformat binary_little_endian 1.0\nelement vertex 18446744073709551615\nproperty double x\nproperty double y\nproperty double z\nproperty int class\nend_header\n";
        let e = read_bytes("count.ply", big).unwrap_err();
        assert!(e.to_string().contains("overflows"), "{e}");
    }

    #[test]
    fn ascii_and_big_endian_with_other_names() {
        let a = b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nproperty uchar label\nproperty int room_id\nend_header\n0 0 0 3 -1\n1 1 0 1 4\n";
        let p = tmp("a.ply", a);
        let mut c = PointCloud::default();
        read_path(
            &p,
            &ReadOptions::new(Role::Combined),
            &ClassMap::thesis(),
            &mut c,
        )
        .unwrap();
        assert_eq!(c.class, vec![Class::Wall, Class::Floor]);
        assert_eq!(c.labels.get(c.space[1]), &Label::Int(4));

        let mut b = b"ply\nformat binary_big_endian 1.0\nelement vertex 1\nproperty double x\nproperty double y\nproperty double z\nproperty short scalar_Classification\nend_header\n".to_vec();
        for v in [1.5f64, 2.5, 3.5] {
            b.extend_from_slice(&v.to_be_bytes());
        }
        b.extend_from_slice(&3i16.to_be_bytes());
        let p = tmp("b.ply", &b);
        let mut c = PointCloud::default();
        read_path(
            &p,
            &ReadOptions::new(Role::Semantic),
            &ClassMap::thesis(),
            &mut c,
        )
        .unwrap();
        assert_eq!((c.x[0], c.z[0], c.class[0]), (1.5, 3.5, Class::Wall));
        let e = read_path(
            &p,
            &ReadOptions::new(Role::Combined),
            &ClassMap::thesis(),
            &mut PointCloud::default(),
        )
        .unwrap_err();
        assert!(matches!(e, CloudError::MissingField { what: "space", .. }));
    }
}
