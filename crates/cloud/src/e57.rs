//! E57 clouds (the `e57` crate): every scan with its pose applied. A scan can become a space
//! (`--space-from-scan`: the thesis's data sets were split into spaces by scanner placement);
//! an integer attribute named `class` (or `classification`, `label`) is the class where present,
//! and one named `space` (or `room`) the space.
//!
//! Before the `e57` crate sees a file, [`check`] reads its 48-byte header and checks the page
//! size (1024 bytes, as the standard fixes it) and the XML section against the file's size, so
//! that no header field sizes an allocation; past `max_points` every k-th point of each scan
//! is kept (from the scans' record counts).

use crate::{Class, ClassMap, CloudError, PointCloud, ReadOptions, Role, NO_SPACE};
use e57::{Extension, Record, RecordDataType, RecordName, RecordValue};
use spacewise_model::Label;
use std::path::Path;

const CLASS_NAMES: &[&str] = &["class", "classification", "label"];
const SPACE_NAMES: &[&str] = &["space", "room", "space_id", "room_id"];

fn value(v: &RecordValue, t: &RecordDataType) -> f64 {
    match (v, t) {
        (RecordValue::Single(x), _) => *x as f64,
        (RecordValue::Double(x), _) => *x,
        (RecordValue::ScaledInteger(i), RecordDataType::ScaledInteger { scale, offset, .. }) => {
            *i as f64 * scale + offset
        }
        (RecordValue::ScaledInteger(i), _) | (RecordValue::Integer(i), _) => *i as f64,
    }
}

fn named(r: &Record) -> Option<String> {
    match &r.name {
        RecordName::Unknown { name, .. } => Some(name.to_ascii_lowercase()),
        _ => None,
    }
}

/// Checks an E57 file's header against its size (see the module docs).
pub fn check(path: &Path) -> Result<(), CloudError> {
    use std::io::Read;
    let bad = |m: String| CloudError::Format {
        path: path.to_path_buf(),
        message: m,
    };
    let len = crate::guard::file_len(path)?;
    let mut h = [0u8; 48];
    std::fs::File::open(path)
        .and_then(|mut f| f.read_exact(&mut h))
        .map_err(|_| bad("not an E57 file: shorter than its 48-byte header".into()))?;
    if &h[0..8] != b"ASTM-E57" {
        return Err(bad("not an E57 file: no ASTM-E57 signature".into()));
    }
    let u64_at = |k: usize| u64::from_le_bytes(h[k..k + 8].try_into().unwrap_or_default());
    let (physical, xml_at, xml_len, page) = (u64_at(16), u64_at(24), u64_at(32), u64_at(40));
    if page != 1024 {
        return Err(bad(format!(
            "the page size is {page} bytes; E57 pages are 1024: the header is damaged"
        )));
    }
    if physical > len || physical % 1024 != 0 {
        return Err(bad(format!(
            "the header gives a length of {physical} bytes, the file has {len}: it is truncated or damaged"
        )));
    }
    // The XML's logical bytes take 1020 of every 1024 physical ones.
    let xml_end = xml_at.saturating_add(xml_len.saturating_mul(1024) / 1020);
    if xml_at >= physical || xml_end > physical {
        return Err(bad(format!(
            "the XML section ({xml_len} bytes at byte {xml_at}) lies outside the file's {physical} bytes"
        )));
    }
    Ok(())
}

/// The scanner positions of an E57 file: each scan's pose translation (where its own
/// coordinates have their origin: the scanner's centre), in scan order; `None` for a scan
/// without a pose. Scans without points are left out, as [`read_path`] leaves them.
pub fn poses(path: &Path) -> Result<Vec<Option<[f64; 3]>>, CloudError> {
    check(path)?;
    let reader = e57::E57Reader::from_file(path).map_err(|e| CloudError::Format {
        path: path.to_path_buf(),
        message: format!("not a readable E57 file: {e}"),
    })?;
    Ok(reader
        .pointclouds()
        .iter()
        .filter(|pc| pc.records > 0)
        .map(|pc| {
            pc.transform
                .as_ref()
                .map(|t| [t.translation.x, t.translation.y, t.translation.z])
        })
        .map(|p| p.filter(|p| p.iter().all(|v| v.is_finite())))
        .collect())
}

/// Reads every scan of an E57 file into `cloud`.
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
    check(path)?;
    let mut reader = e57::E57Reader::from_file(path)
        .map_err(|e| fmt(format!("not a readable E57 file: {e}")))?;
    let clouds = reader.pointclouds();
    let total = clouds.iter().fold(0u64, |a, p| a.saturating_add(p.records));
    let stride = crate::guard::stride(total, opts.max_points) as usize;
    let mut seen = 0usize;
    for (scan, pc) in clouds.iter().enumerate() {
        let proto = &pc.prototype;
        let pos = |n: RecordName| proto.iter().position(|r| r.name == n);
        let (ix, iy, iz) = match (
            pos(RecordName::CartesianX),
            pos(RecordName::CartesianY),
            pos(RecordName::CartesianZ),
        ) {
            (Some(x), Some(y), Some(z)) => (x, y, z),
            _ => {
                return Err(fmt(format!(
                    "scan {} has no Cartesian coordinates",
                    scan + 1
                )))
            }
        };
        let find = |wanted: &Option<String>, d: &[&str]| -> Option<usize> {
            match wanted {
                Some(w) => proto
                    .iter()
                    .position(|r| named(r).as_deref() == Some(&w.to_ascii_lowercase())),
                None => d
                    .iter()
                    .find_map(|n| proto.iter().position(|r| named(r).as_deref() == Some(*n))),
            }
        };
        let class = find(&opts.class_field, CLASS_NAMES);
        let space = if opts.space_from_scan {
            None
        } else {
            find(&opts.space_field, SPACE_NAMES)
        };
        if matches!(opts.role, Role::Spaces | Role::Combined)
            && space.is_none()
            && !opts.space_from_scan
        {
            return Err(CloudError::MissingField {
                path: path.to_path_buf(),
                what: "space",
                wanted: format!("{} (or --space-from-scan)", SPACE_NAMES.join("/")),
                available: proto
                    .iter()
                    .filter_map(named)
                    .collect::<Vec<_>>()
                    .join(", "),
            });
        }
        let scan_label = opts.space_from_scan.then(|| {
            cloud.labels.intern(Label::Text(
                pc.name
                    .clone()
                    .unwrap_or_else(|| format!("scan_{}", scan + 1)),
            ))
        });
        let pose = pc.transform.clone();
        let iter = reader
            .pointcloud_raw(pc)
            .map_err(|e| fmt(format!("scan {}: {e}", scan + 1)))?;
        for (k, p) in iter.enumerate() {
            let p = p.map_err(|e| CloudError::Parse {
                path: path.to_path_buf(),
                line: k + 1,
                message: format!("scan {}, point {}: {e}", scan + 1, k + 1),
            })?;
            seen += 1;
            if !(seen - 1).is_multiple_of(stride) {
                continue;
            }
            let mut q = [
                value(&p[ix], &proto[ix].data_type),
                value(&p[iy], &proto[iy].data_type),
                value(&p[iz], &proto[iz].data_type),
            ];
            if let Some(t) = &pose {
                // Rotate by the unit quaternion, then translate.
                let (w, x, y, z) = (t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z);
                let v = q;
                let c = [
                    y * v[2] - z * v[1],
                    z * v[0] - x * v[2],
                    x * v[1] - y * v[0],
                ];
                let c2 = [
                    y * c[2] - z * c[1],
                    z * c[0] - x * c[2],
                    x * c[1] - y * c[0],
                ];
                q = [
                    v[0] + 2.0 * (w * c[0] + c2[0]) + t.translation.x,
                    v[1] + 2.0 * (w * c[1] + c2[1]) + t.translation.y,
                    v[2] + 2.0 * (w * c[2] + c2[2]) + t.translation.z,
                ];
            }
            if q.iter().any(|v| !v.is_finite()) {
                return Err(CloudError::Parse {
                    path: path.to_path_buf(),
                    line: k + 1,
                    message: format!(
                        "scan {}, point {}: coordinates are not finite",
                        scan + 1,
                        k + 1
                    ),
                });
            }
            let c = match class {
                Some(i) => cloud.class_of_code(classes, value(&p[i], &proto[i].data_type) as i64),
                None => Class::Other,
            };
            let s = match (scan_label, space) {
                (Some(l), _) => l,
                (None, Some(i)) => cloud.space_of_value(value(&p[i], &proto[i].data_type)),
                (None, None) => NO_SPACE,
            };
            cloud.push(q, c, s);
        }
    }
    Ok(())
}

/// Writes `cloud` as E57, one scan per group (`scan_of[i]` names point `i`'s scan), each
/// stored relative to its own pose (a translation), with `spacewise:class` and
/// `spacewise:space` integer attributes (-1: no space).
pub fn write<W: std::io::Write>(
    w: W,
    cloud: &PointCloud,
    classes: &ClassMap,
    scan_of: &[u32],
    names: &[String],
) -> std::io::Result<()> {
    write_scans(w, cloud, Some(classes), scan_of, names, None)
}

/// [`write`], with the class and space attributes only when `classes` is given (a raw scan
/// has none), and each scan's pose at its station (`stations[scan]`, the scanner's centre, as
/// a scanner or a registration tool writes it; [`poses`] reads it back) when given, else at
/// a whole-metre corner near its first point.
pub fn write_scans<W: std::io::Write>(
    mut w: W,
    cloud: &PointCloud,
    classes: Option<&ClassMap>,
    scan_of: &[u32],
    names: &[String],
    stations: Option<&[[f64; 3]]>,
) -> std::io::Result<()> {
    let io = |e: e57::Error| std::io::Error::other(e.to_string());
    let mut buf = std::io::Cursor::new(Vec::new());
    {
        let mut writer = e57::E57Writer::new(&mut buf, "spacewise-e57").map_err(io)?;
        writer
            .register_extension(Extension {
                namespace: "spacewise".into(),
                url: "urn:spacewise:e57".into(),
            })
            .map_err(io)?;
        let ext = |n: &str| RecordName::Unknown {
            namespace: "spacewise".into(),
            name: n.into(),
        };
        for (scan, name) in names.iter().enumerate() {
            let idx: Vec<usize> = (0..cloud.len())
                .filter(|&i| scan_of[i] as usize == scan)
                .collect();
            if idx.is_empty() {
                continue;
            }
            let origin = match stations.and_then(|st| st.get(scan)) {
                Some(p) => *p,
                None => [
                    cloud.x[idx[0]].floor(),
                    cloud.y[idx[0]].floor(),
                    cloud.z[idx[0]].floor(),
                ],
            };
            let mut proto = vec![
                Record {
                    name: RecordName::CartesianX,
                    data_type: RecordDataType::Double {
                        min: None,
                        max: None,
                    },
                },
                Record {
                    name: RecordName::CartesianY,
                    data_type: RecordDataType::Double {
                        min: None,
                        max: None,
                    },
                },
                Record {
                    name: RecordName::CartesianZ,
                    data_type: RecordDataType::Double {
                        min: None,
                        max: None,
                    },
                },
                Record {
                    name: ext("class"),
                    data_type: RecordDataType::Integer { min: -1, max: 255 },
                },
                Record {
                    name: ext("space"),
                    data_type: RecordDataType::Integer {
                        min: -1,
                        max: i32::MAX as i64,
                    },
                },
            ];
            if classes.is_none() {
                proto.truncate(3);
            }
            let guid = format!("spacewise-scan-{scan}");
            let mut pc = writer.add_pointcloud(&guid, proto).map_err(io)?;
            pc.set_name(Some(name.clone()));
            pc.set_transform(Some(e57::Transform {
                rotation: e57::Quaternion {
                    w: 1.0,
                    x: 0.0,
                    y: 0.0,
                    z: 0.0,
                },
                translation: e57::Translation {
                    x: origin[0],
                    y: origin[1],
                    z: origin[2],
                },
            }));
            for &i in &idx {
                let mut values = vec![
                    RecordValue::Double(cloud.x[i] - origin[0]),
                    RecordValue::Double(cloud.y[i] - origin[1]),
                    RecordValue::Double(cloud.z[i] - origin[2]),
                ];
                if let Some(classes) = classes {
                    values.push(RecordValue::Integer(
                        classes.code_of(cloud.class[i]).unwrap_or(-1),
                    ));
                    values.push(RecordValue::Integer(cloud.space_code(i) as i64));
                }
                pc.add_point(values).map_err(io)?;
            }
            pc.finalize().map_err(io)?;
        }
        writer.finalize().map_err(io)?;
    }
    w.write_all(&buf.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scans_with_poses_round_trip() {
        let mut c = PointCloud::default();
        let s = c.labels.intern(Label::Int(4));
        c.push([691_000.25, 5_334_000.5, 480.125], Class::Wall, NO_SPACE);
        c.push([691_003.0, 5_334_001.0, 480.0], Class::Floor, s);
        c.push([691_010.5, 5_334_002.0, 480.0], Class::Ceiling, s);
        let mut bytes = Vec::new();
        write(
            &mut bytes,
            &c,
            &ClassMap::thesis(),
            &[0, 0, 1],
            &["room_a".into(), "room_b".into()],
        )
        .unwrap();
        let p = crate::scratch::Scratch::file("e57", "t.e57", &bytes);
        let mut back = PointCloud::default();
        read_path(
            &p,
            &ReadOptions::new(Role::Combined),
            &ClassMap::thesis(),
            &mut back,
        )
        .unwrap();
        assert_eq!(back.x, c.x);
        assert_eq!(back.z, c.z);
        assert_eq!(back.class, c.class);
        assert_eq!(back.labels.get(back.space[1]), &Label::Int(4));
        let mut o = ReadOptions::new(Role::Combined);
        o.space_from_scan = true;
        let mut scans = PointCloud::default();
        read_path(&p, &o, &ClassMap::thesis(), &mut scans).unwrap();
        assert_eq!(
            scans.labels.get(scans.space[0]),
            &Label::Text("room_a".into())
        );
        assert_eq!(
            scans.labels.get(scans.space[2]),
            &Label::Text("room_b".into())
        );
        // Issue 14: header fields sized allocations (the page buffer).
        let mut bad = bytes.clone();
        bad[40..48].copy_from_slice(&(1u64 << 40).to_le_bytes());
        std::fs::write(&p, &bad).unwrap();
        let e = read_path(
            &p,
            &ReadOptions::new(Role::Combined),
            &ClassMap::thesis(),
            &mut PointCloud::default(),
        )
        .unwrap_err();
        assert!(e.to_string().contains("page size"), "{e}");
        let mut thin = ReadOptions::new(Role::Combined);
        thin.max_points = Some(1);
        std::fs::write(&p, &bytes).unwrap();
        let mut one = PointCloud::default();
        read_path(&p, &thin, &ClassMap::thesis(), &mut one).unwrap();
        assert_eq!(one.len(), 1, "max_points thins E57 too");
        std::fs::write(&p, &bytes[..bytes.len() / 2]).unwrap();
        assert!(read_path(
            &p,
            &ReadOptions::new(Role::Combined),
            &ClassMap::thesis(),
            &mut PointCloud::default()
        )
        .is_err());
    }

    #[test]
    fn raw_scans_carry_coordinates_and_their_stations() {
        let mut c = PointCloud::default();
        c.push([10.5, 20.25, 1.0], Class::Other, NO_SPACE);
        c.push([12.0, 21.0, 0.0], Class::Other, NO_SPACE);
        c.push([30.0, 20.0, 2.5], Class::Other, NO_SPACE);
        let stations = [[11.0, 20.0, 1.5], [29.0, 21.0, 1.6]];
        let mut bytes = Vec::new();
        let names = ["scan_1".to_string(), "scan_2".to_string()];
        write_scans(&mut bytes, &c, None, &[0, 0, 1], &names, Some(&stations)).unwrap();
        let p = crate::scratch::Scratch::file("e57-raw", "t.e57", &bytes);
        assert_eq!(
            poses(&p).unwrap(),
            vec![Some(stations[0]), Some(stations[1])]
        );
        let mut back = PointCloud::default();
        read_path(
            &p,
            &ReadOptions::new(Role::Points),
            &ClassMap::thesis(),
            &mut back,
        )
        .unwrap();
        std::fs::remove_file(&p).ok();
        assert_eq!(back.x, c.x);
        assert_eq!(back.z, c.z);
        assert_eq!(back.class, vec![Class::Other; 3]);
        assert_eq!(back.space, vec![NO_SPACE; 3]);
    }
}
