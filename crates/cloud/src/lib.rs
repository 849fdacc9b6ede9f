//! Reading labelled point clouds and space adjacency matrices.
//!
//! Every reader streams its file in chunks into a [`PointCloud`], a columnar store (`x`, `y`, `z`
//! as `f64`, a [`Class`] and an interned space label per point), so that a later reader or a
//! downsampling store can be added without reshaping the pipeline. Formats:
//!
//! - [`text`]: whitespace-, comma- or tab-separated `x y z label` files with an optional header;
//! - [`ply`]: ASCII and binary (little and big endian) PLY with named class and space properties;
//! - [`adjacency`]: the thesis's adjacency matrix as CSV (Table 3.3) or JSON pairs.
//!
//! ```
//! use spacewise_cloud::{text, ClassMap, PointCloud, Role};
//! let data = "x y z class\n1.0 2.0 0.0 1\n1.5 2.0 2.7 0\n";
//! let mut cloud = PointCloud::default();
//! text::read_str(data, "inline.txt", &text::TextOptions::new(Role::Semantic), &ClassMap::thesis(), &mut cloud).unwrap();
//! assert_eq!(cloud.len(), 2);
//! assert_eq!(cloud.class[0], spacewise_cloud::Class::Floor);
//! ```

pub mod adjacency;
pub mod class;
pub mod e57;
pub mod error;
pub mod feed;
pub mod guard;
#[cfg(feature = "laz")]
pub mod las;
pub mod pcd;
pub mod ply;
pub mod points;
pub mod s3dis;
#[cfg(test)]
#[path = "../../../tests/scratch/mod.rs"]
pub(crate) mod scratch;
pub mod sources;
pub mod stations;
pub mod text;

pub use adjacency::Adjacency;
pub use class::{Class, ClassMap};
pub use error::CloudError;
pub use points::{Labels, PointCloud, Points, NO_SPACE};

use std::path::Path;

/// What a file carries: semantic classes, space labels, or both.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// A semantic cloud: `x y z class` (thesis Table 3.1).
    Semantic,
    /// A space-wise cloud: `x y z space` (thesis Table 3.2).
    Spaces,
    /// One cloud with both: `x y z class space`.
    Combined,
    /// Coordinates, with a class and a space where the file has them (an unlabelled scan, for
    /// `spacewise segment`): nothing is required but `x y z`.
    Points,
}

/// Options shared by all readers.
#[derive(Debug, Clone)]
pub struct ReadOptions {
    pub role: Role,
    /// Column layout for text files, e.g. `x,y,z,r,g,b,class` (see [`text::parse_columns`]).
    pub columns: Option<String>,
    /// Name of the class property/column, when it is not one of the usual names.
    pub class_field: Option<String>,
    /// Name of the space property/column, when it is not one of the usual names.
    pub space_field: Option<String>,
    /// Keep at most about this many points, every k-th one as the file streams (every reader:
    /// from the header's count where it has one, else by halving as it goes, see
    /// [`guard::Thinner`]), so that a huge file never has to fit in memory whole.
    pub max_points: Option<usize>,
    /// E57: each scan is a space (named after the scan).
    pub space_from_scan: bool,
}

impl ReadOptions {
    pub fn new(role: Role) -> Self {
        ReadOptions {
            max_points: None,
            space_from_scan: false,
            role,
            columns: None,
            class_field: None,
            space_field: None,
        }
    }
}

/// Reads a cloud file, choosing the format by magic bytes and extension.
///
/// No input makes it panic: header counts are checked against the file's size before
/// anything is allocated for them, lines are bounded, and a panic inside a decoder crate
/// (`las`, `laz`, `e57`) is caught here and returned as an error naming the file. After an
/// error `cloud` may hold part of the file.
pub fn read_path(
    path: &Path,
    opts: &ReadOptions,
    classes: &ClassMap,
    cloud: &mut PointCloud,
) -> Result<(), CloudError> {
    guard::catch(path, || read_any(path, opts, classes, cloud, None))
}

/// [`read_path`], handing each run of points on to `sink` on a thread of its own as it is
/// read (see [`feed`]). LAS, LAZ and text files are fed; other formats never call the sink.
pub fn read_path_fed(
    path: &Path,
    opts: &ReadOptions,
    classes: &ClassMap,
    cloud: &mut PointCloud,
    sink: &mut dyn feed::RunSink,
) -> Result<(), CloudError> {
    guard::catch(path, || read_any(path, opts, classes, cloud, Some(sink)))
}

fn read_any(
    path: &Path,
    opts: &ReadOptions,
    classes: &ClassMap,
    cloud: &mut PointCloud,
    sink: Option<&mut dyn feed::RunSink>,
) -> Result<(), CloudError> {
    if !path.exists() {
        return Err(CloudError::Open {
            path: path.to_path_buf(),
            source: std::io::Error::new(std::io::ErrorKind::NotFound, "no such file"),
        });
    }
    if path.is_dir() {
        if s3dis::is_area(path) {
            return s3dis::read_area(path, opts.max_points, cloud);
        }
        return Err(CloudError::Format {
            path: path.to_path_buf(),
            message: "is a folder but not an S3DIS area (<room>/Annotations/<class>_<k>.txt); pass a point cloud file".into(),
        });
    }
    if ply::is_ply(path)? {
        ply::read_path(path, opts, classes, cloud)
    } else {
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_lowercase())
            .unwrap_or_default();
        let mut magic = [0u8; 4];
        if let Ok(mut f) = std::fs::File::open(path) {
            use std::io::Read;
            let _ = f.read(&mut magic);
        }
        if &magic == b"LASF" || ext == "las" || ext == "laz" {
            #[cfg(feature = "laz")]
            return las::read_path_fed(path, opts, classes, cloud, sink);
            #[cfg(not(feature = "laz"))]
            return Err(CloudError::Format {
                path: path.to_path_buf(),
                message:
                    "LAS/LAZ support is not built in: enable the `laz` feature of spacewise-cloud"
                        .into(),
            });
        }
        if ext == "pcd" || magic.starts_with(b"# .P") || magic.starts_with(b"VERS") {
            return pcd::read_path(path, opts, classes, cloud);
        }
        // E57 files start with the signature "ASTM-E57".
        if ext == "e57" || &magic == b"ASTM" {
            return e57::read_path(path, opts, classes, cloud);
        }
        let mut t = text::TextOptions::new(opts.role);
        if let Some(c) = &opts.columns {
            t.columns = Some(text::parse_columns(c).map_err(|m| CloudError::Format {
                path: path.to_path_buf(),
                message: m,
            })?);
        }
        t.class_field = opts.class_field.clone();
        t.space_field = opts.space_field.clone();
        t.max_points = opts.max_points;
        text::read_path_fed(path, &t, classes, cloud, sink)
    }
}
