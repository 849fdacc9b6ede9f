//! The S3DIS layout: an area folder of rooms, each with `Annotations/<class>_<k>.txt` files of
//! `x y z r g b` lines. Rooms become spaces named after their folders (`office_1`), classes come
//! from the annotation file names (`wall`, `floor`, `ceiling`, `beam`, `column`, `door`,
//! `window`, `table`, `chair`, `sofa`, `bookcase`, `board`, `clutter`, `stairs`).

use crate::{Class, CloudError, PointCloud};
use spacewise_model::Label;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};

fn rooms(area: &Path) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(area)
        .map(|d| {
            d.filter_map(|e| e.ok())
                .map(|e| e.path())
                .filter(|p| p.join("Annotations").is_dir())
                .collect()
        })
        .unwrap_or_default();
    out.sort();
    out
}

/// Whether `path` is an S3DIS area folder.
pub fn is_area(path: &Path) -> bool {
    !rooms(path).is_empty()
}

/// The class of an annotation file (`chair_3.txt` → clutter).
pub fn class_of_file(name: &str) -> Class {
    let stem = name.trim_end_matches(".txt");
    let base = stem.rsplit_once('_').map(|(b, _)| b).unwrap_or(stem);
    Class::from_name(base).unwrap_or(Class::Other)
}

/// Reads every room of an area into `cloud`.
pub fn read_area(area: &Path, cloud: &mut PointCloud) -> Result<(), CloudError> {
    for room in rooms(area) {
        let name = room
            .file_name()
            .map(|n| n.to_string_lossy().to_string())
            .unwrap_or_default();
        let space = cloud.labels.intern(Label::Text(name));
        let ann = room.join("Annotations");
        let mut files: Vec<PathBuf> = std::fs::read_dir(&ann)
            .map_err(|e| CloudError::Open {
                path: ann.clone(),
                source: e,
            })?
            .filter_map(|e| e.ok())
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|x| x == "txt"))
            .collect();
        files.sort();
        for f in files {
            let class = class_of_file(&f.file_name().unwrap().to_string_lossy());
            let file = std::fs::File::open(&f).map_err(|e| CloudError::Open {
                path: f.clone(),
                source: e,
            })?;
            for (k, line) in BufReader::with_capacity(1 << 20, file).lines().enumerate() {
                let line = line.map_err(|e| CloudError::Io {
                    path: f.clone(),
                    source: e,
                })?;
                if line.trim().is_empty() {
                    continue;
                }
                let mut p = [0.0; 3];
                let mut t = line.split_whitespace();
                for (i, axis) in ["x", "y", "z"].iter().enumerate() {
                    let tok = t.next().ok_or_else(|| CloudError::Parse {
                        path: f.clone(),
                        line: k + 1,
                        message: "expected x y z r g b".into(),
                    })?;
                    p[i] = tok
                        .parse()
                        .ok()
                        .filter(|v: &f64| v.is_finite())
                        .ok_or_else(|| CloudError::Parse {
                            path: f.clone(),
                            line: k + 1,
                            message: format!("{axis} coordinate {tok:?} is not a finite number"),
                        })?;
                }
                cloud.push(p, class, space);
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_area_of_two_rooms() {
        let d = std::env::temp_dir().join(format!("spacewise-s3dis-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        for (room, files) in [
            (
                "office_1",
                vec![
                    ("wall_1.txt", "0 0 1 1 2 3\n0 1 1 1 2 3\n"),
                    ("floor_1.txt", "0.5 0.5 0 9 9 9\n"),
                ],
            ),
            ("hallway_2", vec![("chair_3.txt", "3 3 0.5 0 0 0\n")]),
        ] {
            let a = d.join(room).join("Annotations");
            std::fs::create_dir_all(&a).unwrap();
            for (f, t) in files {
                std::fs::write(a.join(f), t).unwrap();
            }
        }
        assert!(is_area(&d));
        let mut c = PointCloud::default();
        read_area(&d, &mut c).unwrap();
        assert_eq!(c.len(), 4);
        assert_eq!(c.labels.get(c.space[0]), &Label::Text("hallway_2".into()));
        assert_eq!(
            c.class,
            vec![Class::Clutter, Class::Floor, Class::Wall, Class::Wall]
        );
        std::fs::write(d.join("office_1/Annotations/door_1.txt"), "1 2 x 0 0 0\n").unwrap();
        let e = read_area(&d, &mut PointCloud::default()).unwrap_err();
        assert!(e.to_string().contains("door_1.txt:1: z coordinate"), "{e}");
    }
}
