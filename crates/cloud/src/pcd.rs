//! PCD (Point Cloud Library) clouds: `ascii`, `binary` and `binary_compressed` (LZF) data, with
//! a class field (`label`, `class`, `classification`, `semantic`) and a space field (`space`,
//! `room`, `space_id`, `room_id`); and a binary writer.

use crate::{ClassMap, CloudError, PointCloud, ReadOptions, Role, NO_SPACE};
use std::io::Write;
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

/// Reads a PCD file into `cloud`.
pub fn read_path(
    path: &Path,
    opts: &ReadOptions,
    classes: &ClassMap,
    cloud: &mut PointCloud,
) -> Result<(), CloudError> {
    let bytes = std::fs::read(path).map_err(|e| CloudError::Open {
        path: path.to_path_buf(),
        source: e,
    })?;
    let fmt = |m: String| CloudError::Format {
        path: path.to_path_buf(),
        message: m,
    };
    // Header: lines until DATA.
    let mut fields: Vec<Field> = Vec::new();
    let (mut sizes, mut types, mut counts) = (Vec::new(), Vec::new(), Vec::new());
    let mut points: Option<usize> = None;
    let mut data = None;
    let mut at = 0;
    let mut line_no = 0;
    while at < bytes.len() {
        let end = bytes[at..]
            .iter()
            .position(|&b| b == b'\n')
            .map(|k| at + k + 1)
            .unwrap_or(bytes.len());
        let line = String::from_utf8_lossy(&bytes[at..end]).trim().to_string();
        at = end;
        line_no += 1;
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let mut t = line.split_whitespace();
        let key = t.next().unwrap_or("").to_ascii_uppercase();
        let rest: Vec<String> = t.map(str::to_string).collect();
        match key.as_str() {
            "FIELDS" => {
                fields = rest
                    .iter()
                    .map(|n| Field {
                        name: n.clone(),
                        size: 4,
                        kind: b'F',
                        count: 1,
                    })
                    .collect()
            }
            "SIZE" => {
                sizes = rest
                    .iter()
                    .map(|v| v.parse::<usize>().unwrap_or(0))
                    .collect()
            }
            "TYPE" => {
                types = rest
                    .iter()
                    .map(|v| v.bytes().next().unwrap_or(b'?'))
                    .collect()
            }
            "COUNT" => {
                counts = rest
                    .iter()
                    .map(|v| v.parse::<usize>().unwrap_or(1))
                    .collect()
            }
            "POINTS" => points = rest.first().and_then(|v| v.parse().ok()),
            "DATA" => {
                data = rest.first().cloned();
                break;
            }
            "VERSION" | "WIDTH" | "HEIGHT" | "VIEWPOINT" => {}
            _ => {
                return Err(CloudError::Parse {
                    path: path.to_path_buf(),
                    line: line_no,
                    message: format!("unexpected PCD header line {line:?}"),
                })
            }
        }
    }
    let data = data.ok_or_else(|| fmt("the PCD header has no DATA line".into()))?;
    let n = points.ok_or_else(|| fmt("the PCD header has no POINTS line".into()))?;
    if sizes.len() != fields.len() || types.len() != fields.len() {
        return Err(fmt(format!(
            "FIELDS has {} names but SIZE {} and TYPE {}",
            fields.len(),
            sizes.len(),
            types.len()
        )));
    }
    for (k, f) in fields.iter_mut().enumerate() {
        f.size = sizes[k];
        f.kind = types[k];
        f.count = counts.get(k).copied().unwrap_or(1).max(1);
        if !matches!(
            (f.kind, f.size),
            (b'F', 4 | 8) | (b'U' | b'I', 1 | 2 | 4 | 8)
        ) {
            return Err(fmt(format!(
                "field {} has an unsupported TYPE/SIZE {}{}",
                f.name, f.kind as char, f.size
            )));
        }
    }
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
    let push = |vals: &[f64], k: usize, cloud: &mut PointCloud| -> Result<(), CloudError> {
        let p = [vals[ix[0]], vals[ix[1]], vals[ix[2]]];
        if p.iter().any(|v| !v.is_finite()) {
            return Err(CloudError::Parse {
                path: path.to_path_buf(),
                line: k + 1,
                message: format!("point {}: coordinates {p:?} are not finite", k + 1),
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
    let rec: usize = fields.iter().map(|f| f.size * f.count).sum();
    let body = &bytes[at..];
    let mut vals = vec![0.0; fields.len()];
    match data.as_str() {
        "ascii" => {
            let text = String::from_utf8_lossy(body);
            let mut k = 0;
            for (ln, line) in text.lines().enumerate() {
                if line.trim().is_empty() {
                    continue;
                }
                if k == n {
                    break;
                }
                let toks: Vec<&str> = line.split_whitespace().collect();
                let mut t = 0;
                for (fi, f) in fields.iter().enumerate() {
                    let tok = toks.get(t).ok_or_else(|| CloudError::Parse {
                        path: path.to_path_buf(),
                        line: line_no + ln + 1,
                        message: format!(
                            "expected {} values",
                            fields.iter().map(|f| f.count).sum::<usize>()
                        ),
                    })?;
                    vals[fi] = tok.parse().map_err(|_| CloudError::Parse {
                        path: path.to_path_buf(),
                        line: line_no + ln + 1,
                        message: format!("{} value {tok:?} is not a number", f.name),
                    })?;
                    t += f.count;
                }
                push(&vals, k, cloud)?;
                k += 1;
            }
            if k < n {
                return Err(fmt(format!("the file ends after {k} of {n} points")));
            }
        }
        "binary" => {
            if body.len() < n * rec {
                return Err(CloudError::Parse {
                    path: path.to_path_buf(),
                    line: body.len() / rec.max(1) + 1,
                    message: format!(
                        "the file ends after {} of {n} points",
                        body.len() / rec.max(1)
                    ),
                });
            }
            let offsets: Vec<usize> = fields
                .iter()
                .scan(0, |o, f| {
                    let a = *o;
                    *o += f.size * f.count;
                    Some(a)
                })
                .collect();
            for k in 0..n {
                let r = &body[k * rec..];
                for (fi, f) in fields.iter().enumerate() {
                    vals[fi] = f.decode(&r[offsets[fi]..]);
                }
                push(&vals, k, cloud)?;
            }
        }
        "binary_compressed" => {
            if body.len() < 8 {
                return Err(fmt("the compressed data has no size header".into()));
            }
            let csize = u32::from_le_bytes(body[0..4].try_into().unwrap()) as usize;
            let usize_ = u32::from_le_bytes(body[4..8].try_into().unwrap()) as usize;
            if body.len() < 8 + csize || usize_ != n * rec {
                return Err(fmt(format!(
                    "compressed sizes {csize}/{usize_} do not fit {n} points of {rec} bytes"
                )));
            }
            let raw = lzf_decompress(&body[8..8 + csize], usize_).map_err(fmt)?;
            // Column-major: all values of a field, then the next field.
            let mut starts = Vec::new();
            let mut o = 0;
            for f in &fields {
                starts.push(o);
                o += f.size * f.count * n;
            }
            for k in 0..n {
                for (fi, f) in fields.iter().enumerate() {
                    vals[fi] = f.decode(&raw[starts[fi] + k * f.size * f.count..]);
                }
                push(&vals, k, cloud)?;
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
    crate::points::write_records(&mut w, cloud, classes)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Class;
    use spacewise_model::Label;

    fn tmp(name: &str, bytes: &[u8]) -> std::path::PathBuf {
        let p = std::env::temp_dir().join(format!("spacewise-pcd-{}-{name}", std::process::id()));
        std::fs::write(&p, bytes).unwrap();
        p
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
        assert!(e.to_string().contains("ends after 1 of 2 points"), "{e}");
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
