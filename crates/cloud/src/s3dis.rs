//! The S3DIS layout: an area folder of rooms, each with `Annotations/<class>_<k>.txt` files of
//! `x y z r g b` lines. Rooms become spaces named after their folders (`office_1`), classes come
//! from the annotation file names (`wall`, `floor`, `ceiling`, `beam`, `column`, `door`,
//! `window`, `table`, `chair`, `sofa`, `bookcase`, `board`, `clutter`, `stairs`).
//!
//! The extension is matched without regard to case (`wall_1.TXT`); every entry of an
//! `Annotations` folder that is not read (another extension, a folder), every room folder
//! without `Annotations` and every file whose class name is unknown (read as `other`) is a
//! warning in [`PointCloud::warnings`]. Lines are bounded and checked for UTF-8 like text
//! clouds, and past `max_points` the area is thinned evenly as it streams.

use crate::guard::{self, Thinner};
use crate::{Class, CloudError, PointCloud};
use spacewise_model::Label;
use std::path::{Path, PathBuf};

fn entries(dir: &Path) -> Result<Vec<PathBuf>, CloudError> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| CloudError::Open {
            path: dir.to_path_buf(),
            source: e,
        })?
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .collect();
    out.sort();
    Ok(out)
}

fn rooms(area: &Path) -> Vec<PathBuf> {
    entries(area)
        .unwrap_or_default()
        .into_iter()
        .filter(|p| p.join("Annotations").is_dir())
        .collect()
}

/// Whether `path` is an S3DIS area folder.
pub fn is_area(path: &Path) -> bool {
    !rooms(path).is_empty()
}

/// The class of an annotation file (`chair_3.txt` → clutter), `None` for an unknown name.
///
/// ```
/// use spacewise_cloud::{s3dis::class_of_file, Class};
/// assert_eq!(class_of_file("wall_1.TXT"), Some(Class::Wall));
/// assert_eq!(class_of_file("chair_3.txt"), Some(Class::Clutter));
/// assert_eq!(class_of_file("banana_1.txt"), None);
/// ```
pub fn class_of_file(name: &str) -> Option<Class> {
    let stem = Path::new(name)
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_default();
    let base = stem.rsplit_once('_').map(|(b, _)| b).unwrap_or(&stem);
    Class::from_name(base)
}

fn is_txt(p: &Path) -> bool {
    p.is_file() && p.extension().is_some_and(|x| x.eq_ignore_ascii_case("txt"))
}

/// Reads every room of an area into `cloud`, keeping at most about `max_points` points.
pub fn read_area(
    area: &Path,
    max_points: Option<usize>,
    cloud: &mut PointCloud,
) -> Result<(), CloudError> {
    let mut thin = Thinner::new(max_points);
    let start = cloud.len();
    for room in entries(area)? {
        if !room.join("Annotations").is_dir() {
            cloud.warnings.push(format!(
                "{}: not a room of the S3DIS area (no Annotations folder); skipped",
                room.display()
            ));
            continue;
        }
        let name = room
            .file_name()
            .map(|n| n.to_string_lossy().to_string())
            .unwrap_or_default();
        let space = cloud.labels.intern(Label::Text(name));
        for f in entries(&room.join("Annotations"))? {
            if !is_txt(&f) {
                cloud.warnings.push(format!(
                    "{}: not an annotation file (<class>_<k>.txt); skipped",
                    f.display()
                ));
                continue;
            }
            let file_name = f.file_name().unwrap_or_default().to_string_lossy();
            let class = class_of_file(&file_name).unwrap_or_else(|| {
                cloud.warnings.push(format!(
                    "{}: unknown class name in the file name; its points are read as other",
                    f.display()
                ));
                Class::Other
            });
            read_file(&f, class, space, cloud, &mut thin, start)?;
        }
    }
    Ok(())
}

fn read_file(
    f: &Path,
    class: Class,
    space: u32,
    cloud: &mut PointCloud,
    thin: &mut Thinner,
    start: usize,
) -> Result<(), CloudError> {
    let (mut r, _) = guard::open(f)?;
    let mut buf = Vec::new();
    let mut line = 0;
    while guard::read_line(&mut r, &mut buf, f, line + 1)? {
        line += 1;
        let text = guard::text(&buf);
        if text.trim().is_empty() {
            continue;
        }
        let err = |message: String| CloudError::Parse {
            path: f.to_path_buf(),
            line,
            message,
        };
        let mut p = [0.0; 3];
        let mut t = text.split_whitespace();
        for (i, axis) in ["x", "y", "z"].iter().enumerate() {
            let tok = t.next().ok_or_else(|| err("expected x y z r g b".into()))?;
            p[i] = tok
                .parse()
                .ok()
                .filter(|v: &f64| v.is_finite())
                .ok_or_else(|| err(format!("{axis} coordinate {tok:?} is not a finite number")))?;
        }
        if thin.keep() {
            cloud.push(p, class, space);
            thin.trim(cloud, start);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn area(name: &str, rooms: &[(&str, Vec<(&str, &str)>)]) -> crate::scratch::Scratch {
        let d = crate::scratch::Scratch::new(&format!("s3dis-{name}"));
        for (room, files) in rooms {
            let a = d.join(room).join("Annotations");
            std::fs::create_dir_all(&a).unwrap();
            for (f, t) in files {
                std::fs::write(a.join(f), t).unwrap();
            }
        }
        d
    }

    #[test]
    fn an_area_of_two_rooms() {
        let d = area(
            "two",
            &[
                (
                    "office_1",
                    vec![
                        ("wall_1.txt", "0 0 1 1 2 3\n0 1 1 1 2 3\n"),
                        ("floor_1.txt", "0.5 0.5 0 9 9 9\n"),
                    ],
                ),
                ("hallway_2", vec![("chair_3.txt", "3 3 0.5 0 0 0\n")]),
            ],
        );
        assert!(is_area(&d));
        let mut c = PointCloud::default();
        read_area(&d, None, &mut c).unwrap();
        assert_eq!(c.len(), 4);
        assert_eq!(c.labels.get(c.space[0]), &Label::Text("hallway_2".into()));
        assert_eq!(
            c.class,
            vec![Class::Clutter, Class::Floor, Class::Wall, Class::Wall]
        );
        assert!(c.warnings.is_empty(), "{:?}", c.warnings);
        std::fs::write(d.join("office_1/Annotations/door_1.txt"), "1 2 x 0 0 0\n").unwrap();
        let e = read_area(&d, None, &mut PointCloud::default()).unwrap_err();
        assert!(e.to_string().contains("door_1.txt:1: z coordinate"), "{e}");
    }

    /// Issue 14: `wall_1.TXT` and unknown class files were dropped without a word.
    #[test]
    fn skipped_and_unknown_files_are_warnings() {
        let d = area(
            "skipped",
            &[(
                "office_1",
                vec![
                    ("wall_1.TXT", "0 0 1 1 2 3\n"),
                    ("banana_1.txt", "0 0 1 1 2 3\n"),
                    ("notes.md", "hello\n"),
                ],
            )],
        );
        std::fs::create_dir_all(d.join("stray")).unwrap();
        let mut c = PointCloud::default();
        read_area(&d, None, &mut c).unwrap();
        assert_eq!(c.class, vec![Class::Other, Class::Wall]);
        let w = c.warnings.join("\n");
        assert_eq!(c.warnings.len(), 3, "{w}");
        assert!(w.contains("banana_1.txt: unknown class"), "{w}");
        assert!(w.contains("notes.md: not an annotation file"), "{w}");
        assert!(w.contains("stray: not a room"), "{w}");
    }

    #[test]
    fn max_points_thins_an_area() {
        let text: String = (0..5000).map(|i| format!("{i} 0 0 1 1 1\n")).collect();
        let d = area("thin", &[("office_1", vec![("wall_1.txt", text.as_str())])]);
        let mut c = PointCloud::default();
        read_area(&d, Some(100), &mut c).unwrap();
        assert!((50..=100).contains(&c.len()), "{}", c.len());
    }
}
