//! LAS 1.2–1.4 and LAZ clouds through the `las` crate (LAZ decoded in parallel).
//!
//! The class comes from the classification field (default) or from a named extra-bytes
//! dimension (`--class-field NAME`); the space from a named extra-bytes dimension (default: the
//! first of `space`, `room`, `space_id`, `room_id`), from `point_source_id` or from `user_data`
//! (`--space-field point_source_id`). A negative extra-bytes value, or 0 in `point_source_id`
//! and `user_data`, means "no space". Points are read a million at a time.

use crate::{ClassMap, CloudError, PointCloud, ReadOptions, Role, NO_SPACE};
use spacewise_model::Label;
use std::path::Path;

const SPACE_NAMES: &[&str] = &["space", "room", "space_id", "room_id"];

/// One extra-bytes dimension (LAS 1.4 Extra Bytes VLR).
#[derive(Debug, Clone)]
struct Extra {
    name: String,
    data_type: u8,
    offset: usize,
    scale: f64,
    add: f64,
}

fn size_of(data_type: u8) -> usize {
    match data_type {
        1 | 2 => 1,
        3 | 4 => 2,
        5 | 6 | 9 => 4,
        7 | 8 | 10 => 8,
        _ => 0,
    }
}

fn extras(header: &las::Header) -> Vec<Extra> {
    let mut out = Vec::new();
    let mut offset = 0;
    for v in header.all_vlrs() {
        if v.user_id.trim_end_matches('\0') == "LASF_Spec" && v.record_id == 4 {
            for d in v.data.chunks_exact(192) {
                let data_type = d[2];
                let options = d[3];
                let name = String::from_utf8_lossy(&d[4..36])
                    .trim_end_matches('\0')
                    .trim()
                    .to_string();
                let f = |k: usize| f64::from_le_bytes(d[k..k + 8].try_into().unwrap());
                let size = if data_type == 0 {
                    options as usize
                } else {
                    size_of(data_type)
                };
                let scale = if options & 0x08 != 0 { f(112) } else { 1.0 };
                let add = if options & 0x10 != 0 { f(136) } else { 0.0 };
                out.push(Extra {
                    name,
                    data_type,
                    offset,
                    scale,
                    add,
                });
                offset += size;
            }
        }
    }
    out
}

fn decode(b: &[u8], t: u8) -> f64 {
    macro_rules! g {
        ($ty:ty, $n:expr) => {
            <$ty>::from_le_bytes(b[..$n].try_into().unwrap()) as f64
        };
    }
    match t {
        1 => b[0] as f64,
        2 => b[0] as i8 as f64,
        3 => g!(u16, 2),
        4 => g!(i16, 2),
        5 => g!(u32, 4),
        6 => g!(i32, 4),
        7 => g!(u64, 8),
        8 => g!(i64, 8),
        9 => g!(f32, 4),
        10 => g!(f64, 8),
        _ => f64::NAN,
    }
}

enum Field {
    Classification,
    UserData,
    PointSourceId,
    Extra(Extra),
}

/// Reads a LAS or LAZ file into `cloud`.
pub fn read_path(
    path: &Path,
    opts: &ReadOptions,
    classes: &ClassMap,
    cloud: &mut PointCloud,
) -> Result<(), CloudError> {
    let fmt = |m: String| CloudError::Format {
        path: path.to_path_buf(),
        message: m,
    };
    let mut reader = las::Reader::from_path(path)
        .map_err(|e| fmt(format!("not a readable LAS/LAZ file: {e}")))?;
    let header = reader.header().clone();
    let ex = extras(&header);
    let base_extra = header.point_format().extra_bytes as usize;
    let names = || {
        let mut n = vec![
            "classification".to_string(),
            "user_data".into(),
            "point_source_id".into(),
        ];
        n.extend(ex.iter().map(|e| e.name.clone()));
        n.join(", ")
    };
    let field = |wanted: &str| -> Option<Field> {
        match wanted.to_ascii_lowercase().as_str() {
            "classification" | "class" => Some(Field::Classification),
            "user_data" => Some(Field::UserData),
            "point_source_id" => Some(Field::PointSourceId),
            w => ex
                .iter()
                .find(|e| e.name.eq_ignore_ascii_case(w))
                .cloned()
                .map(Field::Extra),
        }
    };
    let class = match &opts.class_field {
        Some(w) => Some(field(w).ok_or_else(|| CloudError::MissingField {
            path: path.to_path_buf(),
            what: "class",
            wanted: w.clone(),
            available: names(),
        })?),
        None => Some(Field::Classification),
    };
    let space = match &opts.space_field {
        Some(w) => Some(field(w).ok_or_else(|| CloudError::MissingField {
            path: path.to_path_buf(),
            what: "space",
            wanted: w.clone(),
            available: names(),
        })?),
        None => SPACE_NAMES.iter().find_map(|n| field(n)),
    };
    if matches!(opts.role, Role::Spaces | Role::Combined) && space.is_none() {
        return Err(CloudError::MissingField {
            path: path.to_path_buf(),
            what: "space",
            wanted: format!(
                "{} (or --space-field point_source_id / user_data)",
                SPACE_NAMES.join("/")
            ),
            available: names(),
        });
    }
    let total = header.number_of_points();
    let stride = opts
        .max_points
        .map_or(1, |m| total.div_ceil(m.max(1) as u64).max(1)) as usize;
    cloud.x.reserve((total as usize / stride).min(1 << 28));
    let mut pd = las::PointDataBuilder::new().for_header(&header).build();
    let mut done: u64 = 0;
    loop {
        let n = reader
            .fill_points(1 << 20, &mut pd)
            .map_err(|e| CloudError::Parse {
                path: path.to_path_buf(),
                line: done as usize + 1,
                message: format!("cannot read points after point {done} of {total}: {e}"),
            })?;
        if n == 0 {
            break;
        }
        let rec = pd.record_len();
        let raw = pd.raw_bytes();
        let extra_at = |i: usize, e: &Extra| -> f64 {
            let start = i * rec + rec - base_extra + e.offset;
            decode(&raw[start..], e.data_type) * e.scale + e.add
        };
        let cls: Vec<u8> = pd.classification().collect();
        let ud: Vec<u8> =
            if matches!(space, Some(Field::UserData)) || matches!(class, Some(Field::UserData)) {
                pd.user_data().collect()
            } else {
                Vec::new()
            };
        let ps: Vec<u16> = if matches!(space, Some(Field::PointSourceId))
            || matches!(class, Some(Field::PointSourceId))
        {
            pd.point_source_id().collect()
        } else {
            Vec::new()
        };
        let value = |i: usize, f: &Field| -> f64 {
            match f {
                Field::Classification => cls[i] as f64,
                Field::UserData => ud[i] as f64,
                Field::PointSourceId => ps[i] as f64,
                Field::Extra(e) => extra_at(i, e),
            }
        };
        for (i, ((x, y), z)) in pd.x().zip(pd.y()).zip(pd.z()).enumerate() {
            if !(done as usize + i).is_multiple_of(stride) {
                continue;
            }
            let c = match &class {
                Some(f) => cloud.class_of_code(classes, value(i, f) as i64),
                None => crate::Class::Other,
            };
            let s = match &space {
                Some(f) => {
                    let v = value(i, f);
                    let none = match f {
                        Field::Extra(_) => v < 0.0 || !v.is_finite(),
                        _ => v == 0.0,
                    };
                    if none {
                        NO_SPACE
                    } else {
                        cloud.labels.intern(Label::Int(v as i64))
                    }
                }
                None => NO_SPACE,
            };
            cloud.push([x, y, z], c, s);
        }
        done += n;
    }
    Ok(())
}

/// Writes `cloud` as LAS 1.4 (LAZ when `compress`), point format 0 with the class in the
/// classification field and the space in an `i32` extra-bytes dimension named `space` (-1:
/// none). Coordinates are stored to 0.1 mm.
pub fn write<W: std::io::Write>(
    w: W,
    cloud: &PointCloud,
    classes: &ClassMap,
    compress: bool,
) -> std::io::Result<()> {
    let io = |e: las::Error| std::io::Error::other(e.to_string());
    let b = cloud.bounds().unwrap_or([[0.0; 3]; 2]);
    let mut builder = las::Builder::from((1, 4));
    builder.point_format = las::point::Format::new(0).map_err(io)?;
    builder.point_format.extra_bytes = 4;
    builder.point_format.is_compressed = compress;
    builder.generating_software = "spacewise".into();
    let t = |o: f64| las::Transform {
        scale: 0.0001,
        offset: o.floor(),
    };
    builder.transforms = las::Vector {
        x: t(b[0][0]),
        y: t(b[0][1]),
        z: t(b[0][2]),
    };
    let mut d = vec![0u8; 192];
    d[2] = 6; // i32
    d[3] = 0x01; // no_data is set
    d[4..9].copy_from_slice(b"space");
    d[40..48].copy_from_slice(&(-1i64).to_le_bytes());
    let desc = b"space label (-1: none)";
    d[160..160 + desc.len()].copy_from_slice(desc);
    builder.vlrs.push(las::Vlr {
        user_id: "LASF_Spec".into(),
        record_id: 4,
        description: "Extra Bytes Record".into(),
        data: d,
    });
    let header = builder.into_header().map_err(io)?;
    let mut out = las::Writer::new(std::io::Cursor::new(Vec::new()), header).map_err(io)?;
    for i in 0..cloud.len() {
        let code = classes.code_of(cloud.class[i]).unwrap_or(1).clamp(0, 31) as u8;
        let s = cloud.space_code(i);
        let p = las::Point {
            x: cloud.x[i],
            y: cloud.y[i],
            z: cloud.z[i],
            classification: las::point::Classification::new(code).map_err(io)?,
            extra_bytes: s.to_le_bytes().to_vec(),
            ..Default::default()
        };
        out.write_point(p).map_err(io)?;
    }
    out.close().map_err(io)?;
    let bytes = out.into_inner().map_err(io)?.into_inner();
    let mut w = w;
    w.write_all(&bytes)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Class;

    fn sample() -> PointCloud {
        let mut c = PointCloud::default();
        let s = c.labels.intern(Label::Int(7));
        c.push([691_000.123_45, 5_334_000.5, 480.25], Class::Wall, NO_SPACE);
        c.push([691_001.0, 5_334_001.0, 480.0], Class::Floor, s);
        c
    }

    #[test]
    fn las_and_laz_round_trip() {
        for (name, compress) in [("t.las", false), ("t.laz", true)] {
            let mut bytes = Vec::new();
            write(&mut bytes, &sample(), &ClassMap::thesis(), compress).unwrap();
            let p =
                std::env::temp_dir().join(format!("spacewise-las-{}-{name}", std::process::id()));
            std::fs::write(&p, &bytes).unwrap();
            let mut back = PointCloud::default();
            read_path(
                &p,
                &ReadOptions::new(Role::Combined),
                &ClassMap::thesis(),
                &mut back,
            )
            .unwrap();
            assert_eq!(back.len(), 2);
            assert!((back.x[0] - 691_000.123_45).abs() < 1e-4, "{}", back.x[0]);
            assert_eq!(back.class, vec![Class::Wall, Class::Floor]);
            assert_eq!(back.space[0], NO_SPACE);
            assert_eq!(back.labels.get(back.space[1]), &Label::Int(7));
            let mut thin = ReadOptions::new(Role::Combined);
            thin.max_points = Some(1);
            let mut one = PointCloud::default();
            read_path(&p, &thin, &ClassMap::thesis(), &mut one).unwrap();
            assert_eq!(one.len(), 1, "every second point of two");
            let mut o = ReadOptions::new(Role::Combined);
            o.space_field = Some("nope".into());
            let e = read_path(&p, &o, &ClassMap::thesis(), &mut PointCloud::default()).unwrap_err();
            assert!(e.to_string().contains("space"), "{e}");
        }
    }
}
