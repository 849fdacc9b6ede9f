//! Several clouds as one: files as given, folders as the cloud files in them, each read by
//! [`crate::read_path`] and appended in order, one scan per file. What the binary's `--cloud`
//! takes (repeated, or a folder) and `spacewise.read` in Python, through the same calls.
//!
//! ```
//! use spacewise_cloud::{sources, ClassMap, ReadOptions, Role};
//! let dir = std::env::temp_dir().join(format!("spacewise-sources-doc-{}", std::process::id()));
//! std::fs::create_dir_all(&dir).unwrap();
//! std::fs::write(dir.join("a.txt"), "0 0 0\n1 0 0\n").unwrap();
//! std::fs::write(dir.join("b.xyz"), "2 0 0\n").unwrap();
//! std::fs::write(dir.join("notes.md"), "not a cloud").unwrap();
//! let opts = ReadOptions::new(Role::Points);
//! let s = sources::read_many(&[&dir], &opts, &ClassMap::thesis()).unwrap();
//! assert_eq!(s.files.len(), 2);
//! assert_eq!(s.cloud.len(), 3);
//! assert_eq!(s.scans.as_deref(), Some(&[0, 0, 1][..]));
//! std::fs::remove_dir_all(&dir).unwrap();
//! ```

use crate::{ClassMap, CloudError, PointCloud, ReadOptions};
use std::path::{Path, PathBuf};

/// File extensions of clouds in a folder of scans.
pub const CLOUD_EXTENSIONS: [&str; 10] = [
    "e57", "las", "laz", "ply", "pcd", "txt", "xyz", "pts", "csv", "asc",
];

/// The lower-case extension of `p` (empty without one).
pub fn extension(p: &Path) -> String {
    p.extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default()
}

/// The cloud files of `paths`: files as given, folders (but S3DIS areas, which are one cloud)
/// as their files with a cloud's extension ([`CLOUD_EXTENSIONS`]) in name order. A folder
/// without one is an error naming it.
pub fn cloud_files<P: AsRef<Path>>(paths: &[P]) -> Result<Vec<PathBuf>, CloudError> {
    let mut out = Vec::new();
    for p in paths {
        let p = p.as_ref();
        if p.is_dir() && !crate::s3dis::is_area(p) {
            let mut files: Vec<PathBuf> = std::fs::read_dir(p)
                .map_err(|e| CloudError::Format {
                    path: p.to_path_buf(),
                    message: format!("cannot list the folder: {e}"),
                })?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| f.is_file() && CLOUD_EXTENSIONS.contains(&extension(f).as_str()))
                .collect();
            if files.is_empty() {
                return Err(CloudError::Format {
                    path: p.to_path_buf(),
                    message: format!(
                        "the folder holds no cloud files ({})",
                        CLOUD_EXTENSIONS.join(", ")
                    ),
                });
            }
            files.sort();
            out.extend(files);
        } else {
            out.push(p.to_path_buf());
        }
    }
    Ok(out)
}

/// Several files read as one cloud.
#[derive(Debug, Clone, Default)]
pub struct Sources {
    /// Every file's points, in the order of `files`, their space labels interned into one
    /// table; the readers' warnings and unknown class codes of them all.
    pub cloud: PointCloud,
    /// The files read ([`cloud_files`] of the paths given).
    pub files: Vec<PathBuf>,
    /// The file (scan) of each point, an index into `files`, when there are several.
    pub scans: Option<Vec<u32>>,
}

/// Reads the clouds of `paths` ([`cloud_files`]: folders as their files) with
/// [`crate::read_path`] and appends them in order. A single file's cloud is kept as read (no
/// copy, no scan numbers).
pub fn read_many<P: AsRef<Path>>(
    paths: &[P],
    opts: &ReadOptions,
    classes: &ClassMap,
) -> Result<Sources, CloudError> {
    read_many_with(paths, |f| {
        let mut c = PointCloud::default();
        crate::read_path(f, opts, classes, &mut c).map(|_| c)
    })
}

/// [`read_many`], each file read by `read` (the binary's shows a spinner meanwhile).
pub fn read_many_with<P: AsRef<Path>, E: From<CloudError>>(
    paths: &[P],
    mut read: impl FnMut(&Path) -> Result<PointCloud, E>,
) -> Result<Sources, E> {
    let files = cloud_files(paths)?;
    if files.is_empty() {
        return Err(CloudError::Format {
            path: PathBuf::new(),
            message: "no cloud file given".into(),
        }
        .into());
    }
    let mut cloud = PointCloud::default();
    let mut scans = Vec::new();
    for (k, f) in files.iter().enumerate() {
        let c = read(f)?;
        if files.len() == 1 {
            cloud = c;
            break;
        }
        scans.resize(scans.len() + c.len(), k as u32);
        cloud.append(c);
    }
    let several = files.len() > 1;
    Ok(Sources {
        cloud,
        files,
        scans: several.then_some(scans),
    })
}

/// Where the scanner stood for each scan of `files` when they are one E57 file whose scan
/// poses say it (poses all at one place, or the identity, say nothing): what seeds the rooms
/// of a raw scan when no stations are given.
pub fn e57_stations(files: &[PathBuf]) -> Result<Option<Vec<[f64; 3]>>, CloudError> {
    let [f] = files else { return Ok(None) };
    if extension(f) != "e57" {
        return Ok(None);
    }
    let poses: Option<Vec<[f64; 3]>> = crate::e57::poses(f)?.into_iter().collect();
    Ok(poses.filter(|p| p.iter().any(|q| q != &p[0]) || p.len() == 1 && p[0] != [0.0; 3]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Role;

    fn dir(name: &str) -> crate::scratch::Scratch {
        crate::scratch::Scratch::new(&format!("sources-{name}"))
    }

    #[test]
    fn several_files_are_one_cloud_with_their_scans_labels_and_warnings() {
        let d = dir("several");
        std::fs::write(d.join("a.txt"), "x y z space\n0 0 0 1\n1 0 0 2\n").unwrap();
        std::fs::write(d.join("b.txt"), "x y z space\n2 0 0 2\n3 0 0 7\n4 0 0 -1\n").unwrap();
        let opts = ReadOptions::new(Role::Points);
        let paths = [d.join("b.txt"), d.join("a.txt")];
        let s = read_many(&paths, &opts, &ClassMap::thesis()).unwrap();
        assert_eq!(s.files, paths);
        assert_eq!(s.scans.as_deref(), Some(&[0, 0, 0, 1, 1][..]));
        assert_eq!(s.cloud.x, [2.0, 3.0, 4.0, 0.0, 1.0]);
        // Label 2 is one space across the files.
        assert_eq!(s.cloud.labels.len(), 3);
        assert_eq!(s.cloud.space[0], s.cloud.space[4]);
        let one = read_many(&paths[..1], &opts, &ClassMap::thesis()).unwrap();
        assert_eq!((one.cloud.len(), one.scans), (3, None));
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn an_empty_folder_is_an_error_naming_it() {
        let d = dir("empty");
        std::fs::write(d.join("readme.md"), "no clouds").unwrap();
        let e = read_many(&[&d], &ReadOptions::new(Role::Points), &ClassMap::thesis())
            .unwrap_err()
            .to_string();
        assert!(e.starts_with(&d.display().to_string()), "{e}");
        assert!(
            e.contains("the folder holds no cloud files (e57, las"),
            "{e}"
        );
        std::fs::remove_dir_all(&d).unwrap();
    }
}
