//! PCD (Point Cloud Library) clouds: `ascii`, `binary` and `binary_compressed` (LZF) data, with
//! a class field (`label`, `class`, `classification`, `semantic`) and a space field (`space`,
//! `room`, `space_id`, `room_id`); and a binary writer.
//!
//! The file streams: header lines are bounded, `POINTS` times the record size is checked
//! against the file's size (with overflow checks) before anything is allocated, and past
//! `max_points` every k-th point is kept.

use crate::guard;
use crate::{ClassMap, CloudError, PointCloud, ReadOptions, Role, NO_SPACE};
use std::io::{BufRead, Read, Write};
use std::path::Path;

const CLASS_NAMES: &[&str] = &["class", "label", "classification", "semantic"];
const SPACE_NAMES: &[&str] = &["space", "room", "space_id", "room_id"];

#[derive(Debug, Clone)]
struct Field {
    name: String,
    size: usize,
    kind: u8,
    count: usize,
}

impl Field {
    fn decode(&self, b: &[u8]) -> f64 {
        macro_rules! g {
            ($t:ty, $n:expr) => {
                <$t>::from_le_bytes(b[..$n].try_into().unwrap()) as f64
            };
        }
        match (self.kind, self.size) {
            (b'F', 4) => g!(f32, 4),
            (b'F', 8) => g!(f64, 8),
            (b'U', 1) => b[0] as f64,
            (b'U', 2) => g!(u16, 2),
            (b'U', 4) => g!(u32, 4),
            (b'U', 8) => g!(u64, 8),
            (b'I', 1) => b[0] as i8 as f64,
            (b'I', 2) => g!(i16, 2),
            (b'I', 4) => g!(i32, 4),
            (b'I', 8) => g!(i64, 8),
            _ => f64::NAN,
        }
    }
}

/// LZF decompression (the format PCL's `binary_compressed` uses).
pub fn lzf_decompress(input: &[u8], out_len: usize) -> Result<Vec<u8>, String> {
    let mut out: Vec<u8> = Vec::with_capacity(out_len);
    let mut ip = 0;
    while ip < input.len() {
        let ctrl = input[ip] as usize;
        ip += 1;
        if ctrl < 32 {
            let n = ctrl + 1;
            if ip + n > input.len() || out.len() + n > out_len {
                return Err("compressed data ends inside a literal run".into());
            }
            out.extend_from_slice(&input[ip..ip + n]);
            ip += n;
        } else {
            let mut len = ctrl >> 5;
            if len == 7 {
                len += *input
                    .get(ip)
                    .ok_or("compressed data ends inside a back reference")?
                    as usize;
                ip += 1;
            }
            let low = *input
                .get(ip)
                .ok_or("compressed data ends inside a back reference")?
                as usize;
            ip += 1;
            let back = ((ctrl & 0x1f) << 8) + low + 1;
            if back > out.len() || out.len() + len + 2 > out_len {
                return Err("a back reference points outside the data".into());
            }
            let start = out.len() - back;
            for k in 0..len + 2 {
                let b = out[start + k];
                out.push(b);
            }
        }
    }
    if out.len() != out_len {
        return Err(format!(
            "decompressed {} bytes, the header says {out_len}",
            out.len()
        ));
    }
    Ok(out)
}

/// Largest ratio of decompressed to compressed bytes LZF can reach (a 3-byte back reference
/// copies at most 264 bytes): a header claiming more is damaged.
const LZF_MAX_RATIO: u64 = 88;

/// The header's fields and counts, checked.
struct Header {
    fields: Vec<Field>,
    points: u64,
    data: String,
    lines: usize,
    bytes: u64,
}

fn numbers<T: std::str::FromStr>(
    rest: &[String],
    key: &str,
    at: &dyn Fn(String) -> CloudError,
) -> Result<Vec<T>, CloudError> {
    rest.iter()
        .map(|v| {
            v.parse()
                .map_err(|_| at(format!("{key} value {v:?} is not a whole number")))
        })
        .collect()
}

fn read_header<R: BufRead>(r: &mut R, path: &Path) -> Result<Header, CloudError> {
    let fmt = |m: String| CloudError::Format {
        path: path.to_path_buf(),
        message: m,
    };
    let mut names: Vec<String> = Vec::new();
    let (mut sizes, mut types, mut counts): (Vec<usize>, Vec<u8>, Vec<usize>) =
        (Vec::new(), Vec::new(), Vec::new());
    let mut points: Option<u64> = None;
    let mut data = None;
    let mut buf = Vec::new();
    let (mut lines, mut bytes) = (0, 0u64);
    while guard::read_line(r, &mut buf, path, lines + 1)? {
        lines += 1;
        bytes += buf.len() as u64;
        let line = guard::text(&buf).trim();
        let at = |m: String| CloudError::Parse {
            path: path.to_path_buf(),
            line: lines,
            message: m,
        };
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let mut t = line.split_whitespace();
        let key = t.next().unwrap_or("").to_ascii_uppercase();
        let rest: Vec<String> = t.map(str::to_string).collect();
        match key.as_str() {
            "FIELDS" => names = rest,
            "SIZE" => sizes = numbers(&rest, "SIZE", &at)?,
            "TYPE" => {
                types = rest
                    .iter()
                    .map(|v| v.bytes().next().unwrap_or(b'?'))
                    .collect()
            }
            "COUNT" => counts = numbers(&rest, "COUNT", &at)?,
            "POINTS" => {
                let v = rest.first().map(String::as_str).unwrap_or("");
                points = Some(
                    v.parse()
                        .map_err(|_| at(format!("POINTS value {v:?} is not a whole number")))?,
                )
            }
            "DATA" => {
                data = rest.first().cloned();
                break;
            }
            "VERSION" | "WIDTH" | "HEIGHT" | "VIEWPOINT" => {}
            _ => return Err(at(format!("unexpected PCD header line {line:?}"))),
        }
    }
    let data = data.ok_or_else(|| fmt("the PCD header has no DATA line".into()))?;
    let points = points.ok_or_else(|| fmt("the PCD header has no POINTS line".into()))?;
    if sizes.len() != names.len() || types.len() != names.len() {
        return Err(fmt(format!(
            "FIELDS has {} names but SIZE {} and TYPE {}",
            names.len(),
            sizes.len(),
            types.len()
        )));
    }
    let mut fields = Vec::new();
    for (k, name) in names.into_iter().enumerate() {
        let f = Field {
            name,
            size: sizes[k],
            kind: types[k],
            count: counts.get(k).copied().unwrap_or(1),
        };
        if !matches!(
            (f.kind, f.size),
            (b'F', 4 | 8) | (b'U' | b'I', 1 | 2 | 4 | 8)
        ) {
            return Err(fmt(format!(
                "field {} has an unsupported TYPE/SIZE {}{}",
                f.name, f.kind as char, f.size
            )));
        }
        if f.count == 0 || f.count > 1 << 20 {
            return Err(fmt(format!(
                "field {} has COUNT {}: it must be from 1 to 1048576",
                f.name, f.count
            )));
        }
        fields.push(f);
    }
    Ok(Header {
        fields,
        points,
        data,
        lines,
        bytes,
    })
}

/// Reads a PCD file into `cloud`, streaming it (`binary_compressed` data, column-major, is
/// decompressed whole, within [`LZF_MAX_RATIO`] of its compressed size).
pub fn read_path(
    path: &Path,
    opts: &ReadOptions,
    classes: &ClassMap,
    cloud: &mut PointCloud,
) -> Result<(), CloudError> {
    let (mut r, file_len) = guard::open(path)?;
    let fmt = |m: String| CloudError::Format {
        path: path.to_path_buf(),
        message: m,
    };
    let h = read_header(&mut r, path)?;
    let fields = &h.fields;
    let n = h.points;
    let names = fields
        .iter()
        .map(|f| f.name.as_str())
        .collect::<Vec<_>>()
        .join(", ");
    let find = |w: Option<&String>, d: &[&str]| -> Option<usize> {
        match w {
            Some(w) => fields.iter().position(|f| f.name.eq_ignore_ascii_case(w)),
            None => d
                .iter()
                .find_map(|n| fields.iter().position(|f| f.name.eq_ignore_ascii_case(n))),
        }
    };
    let pos = |n: &str| {
        fields
            .iter()
            .position(|f| f.name == n)
            .ok_or_else(|| CloudError::MissingField {
                path: path.to_path_buf(),
                what: "coordinate",
                wanted: n.into(),
                available: names.clone(),
            })
    };
    let ix = [pos("x")?, pos("y")?, pos("z")?];
    let mut class = find(opts.class_field.as_ref(), CLASS_NAMES);
    let mut space = find(opts.space_field.as_ref(), SPACE_NAMES);
    if opts.role == Role::Spaces && space.is_none() && opts.space_field.is_none() {
        space = class.take();
    }
    for (want, got, what, d) in [
        (
            matches!(opts.role, Role::Semantic | Role::Combined),
            class,
            "class",
            CLASS_NAMES,
        ),
        (
            matches!(opts.role, Role::Spaces | Role::Combined),
            space,
            "space",
            SPACE_NAMES,
        ),
    ] {
        if want && got.is_none() {
            return Err(CloudError::MissingField {
                path: path.to_path_buf(),
                what,
                wanted: d.join("/"),
                available: names.clone(),
            });
        }
    }
    // Each point's values, field by field (first element of each field).
    let push =
        |vals: &[f64], k: u64, line: usize, cloud: &mut PointCloud| -> Result<(), CloudError> {
            let p = [vals[ix[0]], vals[ix[1]], vals[ix[2]]];
            if p.iter().any(|v| !v.is_finite()) {
                return Err(CloudError::Parse {
                    path: path.to_path_buf(),
                    line,
                    message: format!(
                        "point {}: coordinates ({}, {}, {}) are not finite",
                        k + 1,
                        p[0],
                        p[1],
                        p[2]
                    ),
                });
            }
            let c = match class {
                Some(i) => cloud.class_of_code(classes, vals[i] as i64),
                None => crate::Class::Other,
            };
            let s = space.map_or(NO_SPACE, |i| cloud.space_of_value(vals[i]));
            cloud.push(p, c, s);
            Ok(())
        };
    // Every field's size times its count, in bytes per point.
    let rec = fields.iter().try_fold(0u64, |acc, f| {
        guard::mul(f.size as u64, f.count as u64, path, "field size").map(|b| acc.saturating_add(b))
    })?;
    let body = file_len.saturating_sub(h.bytes);
    let data_bytes = guard::mul(n, rec, path, "point data size")?;
    let stride = guard::stride(n, opts.max_points);
    let mut vals = vec![0.0; fields.len()];
    match h.data.as_str() {
        "ascii" => {
            if n > body / 2 {
                return Err(guard::short(path, format!("{n} point lines"), body));
            }
            let values: usize = fields.iter().map(|f| f.count).sum();
            let mut k = 0;
            let mut line = h.lines;
            let mut buf = Vec::new();
            while k < n {
                if !guard::read_line(&mut r, &mut buf, path, line + 1)? {
                    return Err(fmt(format!("the file ends after {k} of {n} points")));
                }
                line += 1;
                let text = guard::text(&buf);
                if text.trim().is_empty() {
                    continue;
                }
                let toks: Vec<&str> = text.split_whitespace().collect();
                let at = |message: String| CloudError::Parse {
                    path: path.to_path_buf(),
                    line,
                    message,
                };
                let mut t = 0;
                for (fi, f) in fields.iter().enumerate() {
                    let tok = toks.get(t).ok_or_else(|| {
                        at(format!("expected {values} values, found {}", toks.len()))
                    })?;
                    vals[fi] = tok
                        .parse()
                        .map_err(|_| at(format!("{} value {tok:?} is not a number", f.name)))?;
                    t += f.count;
                }
                if k.is_multiple_of(stride) {
                    push(&vals, k, line, cloud)?;
                }
                k += 1;
            }
        }
        "binary" => {
            if data_bytes > body {
                return Err(guard::short(
                    path,
                    format!("{n} points of {rec} bytes"),
                    body,
                ));
            }
            let rec = rec as usize;
            let offsets: Vec<usize> = fields
                .iter()
                .scan(0, |o, f| {
                    let a = *o;
                    *o += f.size * f.count;
                    Some(a)
                })
                .collect();
            let chunk = ((4usize << 20) / rec.max(1)).max(1) as u64;
            let mut buf = vec![0u8; chunk as usize * rec];
            let mut done = 0u64;
            while done < n {
                let m = (n - done).min(chunk);
                let bytes = &mut buf[..m as usize * rec];
                guard::read_records(&mut r, bytes, rec, done, n, "points", path)?;
                for (j, b) in bytes.chunks_exact(rec.max(1)).enumerate() {
                    let k = done + j as u64;
                    if !k.is_multiple_of(stride) {
                        continue;
                    }
                    for (fi, f) in fields.iter().enumerate() {
                        vals[fi] = f.decode(&b[offsets[fi]..]);
                    }
                    push(&vals, k, k as usize + 1, cloud)?;
                }
                done += m;
            }
        }
        "binary_compressed" => {
            let mut sizes = [0u8; 8];
            r.read_exact(&mut sizes)
                .map_err(|_| fmt("the compressed data has no size header".into()))?;
            let csize = u32::from_le_bytes(sizes[0..4].try_into().unwrap_or_default()) as u64;
            let usize_ = u32::from_le_bytes(sizes[4..8].try_into().unwrap_or_default()) as u64;
            if csize > body.saturating_sub(8)
                || usize_ != data_bytes
                || usize_ > csize.saturating_mul(LZF_MAX_RATIO)
            {
                return Err(fmt(format!(
                    "compressed sizes {csize}/{usize_} do not fit {n} points of {rec} bytes in {body} bytes of data"
                )));
            }
            let mut packed = vec![0u8; csize as usize];
            r.read_exact(&mut packed).map_err(|_| {
                guard::short(path, format!("{csize} bytes of compressed data"), body)
            })?;
            let raw = lzf_decompress(&packed, usize_ as usize).map_err(fmt)?;
            drop(packed);
            // Column-major: all values of a field, then the next field.
            let mut starts = Vec::new();
            let mut o = 0;
            for f in fields {
                starts.push(o);
                o += f.size * f.count * n as usize;
            }
            for k in (0..n).step_by(stride as usize) {
                for (fi, f) in fields.iter().enumerate() {
                    vals[fi] = f.decode(&raw[starts[fi] + k as usize * f.size * f.count..]);
                }
                push(&vals, k, k as usize + 1, cloud)?;
            }
        }
        other => {
            return Err(fmt(format!(
                "unknown PCD DATA {other:?}: use ascii, binary or binary_compressed"
            )))
        }
    }
    Ok(())
}

/// Writes `cloud` as binary PCD: `x y z` (F8), `class` and `space` (I4; -1: none).
pub fn write<W: Write>(mut w: W, cloud: &PointCloud, classes: &ClassMap) -> std::io::Result<()> {
    let n = cloud.len();
    write!(w, "# .PCD v0.7 - written by spacewise\nVERSION 0.7\nFIELDS x y z class space\nSIZE 8 8 8 4 4\nTYPE F F F I I\nCOUNT 1 1 1 1 1\nWIDTH {n}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {n}\nDATA binary\n")?;
    crate::points::write_records(&mut w, cloud, Some(classes))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Class;
    use spacewise_model::Label;

    fn tmp(name: &str, bytes: &[u8]) -> crate::scratch::Scratch {
        crate::scratch::Scratch::file(&format!("pcd-{name}"), name, bytes)
    }

    #[test]
    fn binary_round_trip_and_ascii() {
        let mut c = PointCloud::default();
        let s = c.labels.intern(Label::Int(3));
        c.push([691_000.25, 5_334_000.5, 1.0], Class::Wall, NO_SPACE);
        c.push([1.0, 2.0, 0.0], Class::Floor, s);
        let mut bytes = Vec::new();
        write(&mut bytes, &c, &ClassMap::thesis()).unwrap();
        let mut back = PointCloud::default();
        read_path(
            &tmp("b.pcd", &bytes),
            &ReadOptions::new(Role::Combined),
            &ClassMap::thesis(),
            &mut back,
        )
        .unwrap();
        assert_eq!(
            (back.x.clone(), back.class.clone()),
            (c.x.clone(), c.class.clone())
        );
        assert_eq!(back.labels.get(back.space[1]), &Label::Int(3));
        let a = b"VERSION 0.7\nFIELDS x y z rgb label\nSIZE 4 4 4 4 4\nTYPE F F F F U\nCOUNT 1 1 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n0 0 0 0 3\n1 1 0 0 1\n";
        let mut back = PointCloud::default();
        read_path(
            &tmp("a.pcd", a),
            &ReadOptions::new(Role::Semantic),
            &ClassMap::thesis(),
            &mut back,
        )
        .unwrap();
        assert_eq!(back.class, vec![Class::Wall, Class::Floor]);
        let e = read_path(
            &tmp("a.pcd", a),
            &ReadOptions::new(Role::Combined),
            &ClassMap::thesis(),
            &mut PointCloud::default(),
        )
        .unwrap_err();
        assert!(matches!(e, CloudError::MissingField { what: "space", .. }));
        let cut = &bytes[..bytes.len() - 3];
        let e = read_path(
            &tmp("c.pcd", cut),
            &ReadOptions::new(Role::Combined),
            &ClassMap::thesis(),
            &mut PointCloud::default(),
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("announces 2 points of 32 bytes"),
            "{e}"
        );
    }

    fn read_bytes(name: &str, b: &[u8], max: Option<usize>) -> Result<PointCloud, CloudError> {
        let mut o = ReadOptions::new(Role::Semantic);
        o.max_points = max;
        let mut c = PointCloud::default();
        read_path(&tmp(name, b), &o, &ClassMap::thesis(), &mut c)?;
        Ok(c)
    }

    /// Issue 14: `POINTS` and `COUNT` arithmetic overflowed; binary_compressed sizes drove a
    /// 4 GB allocation.
    #[test]
    fn absurd_header_counts_are_errors_before_any_allocation() {
        let head = |points: &str, count: &str, data: &str| {
            format!("FIELDS x y z label\nSIZE 8 8 8 4\nTYPE F F F U\nCOUNT 1 1 {count} 1\nPOINTS {points}\nDATA {data}\n").into_bytes()
        };
        let e =
            read_bytes("o1.pcd", &head("18446744073709551615", "1", "binary"), None).unwrap_err();
        assert!(e.to_string().contains("overflows"), "{e}");
        let e = read_bytes(
            "o2.pcd",
            &head("1000", "18446744073709551615", "binary"),
            None,
        )
        .unwrap_err();
        assert!(e.to_string().contains("COUNT"), "{e}");
        let e = read_bytes("o3.pcd", &head("100000000", "1", "binary"), None).unwrap_err();
        assert!(
            e.to_string()
                .contains("announces 100000000 points of 28 bytes"),
            "{e}"
        );
        let mut z = head("100000", "1", "binary_compressed");
        z.extend_from_slice(&16u32.to_le_bytes());
        z.extend_from_slice(&2_800_000u32.to_le_bytes());
        z.extend_from_slice(&[0u8; 16]);
        let e = read_bytes("o4.pcd", &z, None).unwrap_err();
        assert!(e.to_string().contains("compressed sizes"), "{e}");
        let e = read_bytes("o5.pcd", &head("nan", "1", "ascii"), None).unwrap_err();
        assert!(e.to_string().contains("POINTS value \"nan\""), "{e}");
    }

    /// Issue 14: the whole PCD file was loaded whatever `--max-points` said.
    #[test]
    fn max_points_thins_while_streaming() {
        let mut c = PointCloud::default();
        for i in 0..1000 {
            c.push([i as f64, 0.0, 0.0], Class::Wall, NO_SPACE);
        }
        let mut bytes = Vec::new();
        write(&mut bytes, &c, &ClassMap::thesis()).unwrap();
        let back = read_bytes("thin.pcd", &bytes, Some(100)).unwrap();
        assert_eq!(back.len(), 100);
        assert_eq!(back.x[1], 10.0);
    }

    #[test]
    fn binary_compressed_with_lzf() {
        // Two points, fields x y z (F4) and label (U4), column-major, as LZF literal runs with
        // one back reference.
        let mut raw = Vec::new();
        for v in [0.0f32, 1.0] {
            raw.extend_from_slice(&v.to_le_bytes());
        }
        for v in [0.0f32, 1.0] {
            raw.extend_from_slice(&v.to_le_bytes());
        }
        for v in [0.0f32, 1.0] {
            raw.extend_from_slice(&v.to_le_bytes());
        }
        for v in [3u32, 1] {
            raw.extend_from_slice(&v.to_le_bytes());
        }
        // Literal 16 bytes (x and y), then a back reference copying 8 bytes (z repeats x),
        // then a literal of the 8 label bytes.
        let mut lzf = vec![15u8];
        lzf.extend_from_slice(&raw[..16]);
        lzf.push((6 << 5) as u8); // len 6 + 2 = 8
        lzf.push(15); // back 16: to offset 0
        lzf.push(7u8);
        lzf.extend_from_slice(&raw[24..32]);
        assert_eq!(lzf_decompress(&lzf, 32).unwrap(), raw);
        let mut f = b"FIELDS x y z label\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary_compressed\n".to_vec();
        f.extend_from_slice(&(lzf.len() as u32).to_le_bytes());
        f.extend_from_slice(&32u32.to_le_bytes());
        f.extend_from_slice(&lzf);
        let mut back = PointCloud::default();
        read_path(
            &tmp("z.pcd", &f),
            &ReadOptions::new(Role::Semantic),
            &ClassMap::thesis(),
            &mut back,
        )
        .unwrap();
        assert_eq!(back.x, vec![0.0, 1.0]);
        assert_eq!(back.class, vec![Class::Wall, Class::Floor]);
        assert!(
            lzf_decompress(&[200, 1], 10).is_err(),
            "a hostile back reference is an error"
        );
    }
}
