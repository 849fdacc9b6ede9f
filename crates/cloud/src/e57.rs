//! E57 clouds (the `e57` crate): every scan with its pose applied. A scan can become a space
//! (`--space-from-scan`: the thesis's data sets were split into spaces by scanner placement);
//! an integer attribute named `class` (or `classification`, `label`) is the class where present,
//! and one named `space` (or `room`) the space.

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
    let mut reader = e57::E57Reader::from_file(path)
        .map_err(|e| fmt(format!("not a readable E57 file: {e}")))?;
    for (scan, pc) in reader.pointclouds().iter().enumerate() {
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
    mut w: W,
    cloud: &PointCloud,
    classes: &ClassMap,
    scan_of: &[u32],
    names: &[String],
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
            let origin = [
                cloud.x[idx[0]].floor(),
                cloud.y[idx[0]].floor(),
                cloud.z[idx[0]].floor(),
            ];
            let proto = vec![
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
                pc.add_point(vec![
                    RecordValue::Double(cloud.x[i] - origin[0]),
                    RecordValue::Double(cloud.y[i] - origin[1]),
                    RecordValue::Double(cloud.z[i] - origin[2]),
                    RecordValue::Integer(classes.code_of(cloud.class[i]).unwrap_or(-1)),
                    RecordValue::Integer(cloud.space_code(i) as i64),
                ])
                .map_err(io)?;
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
        let p = std::env::temp_dir().join(format!("spacewise-e57-{}.e57", std::process::id()));
        std::fs::write(&p, &bytes).unwrap();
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
        std::fs::write(&p, &bytes[..bytes.len() / 2]).unwrap();
        assert!(read_path(
            &p,
            &ReadOptions::new(Role::Combined),
            &ClassMap::thesis(),
            &mut PointCloud::default()
        )
        .is_err());
    }
}
