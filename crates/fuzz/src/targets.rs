//! In-process fuzz targets: every reader and parser of the project, fed a mutant and required
//! to return (`Ok` or an error), never to panic.
//!
//! The readers catch panics at their boundary ([`spacewise_cloud::read_path`]), so a target
//! counts panics with a panic hook instead ([`PanicCounter`]): a panic caught and turned into
//! an error is still a finding. Seeds are made in memory from a small generated building
//! ([`seeds`]), so the targets need no binary and no files but the mutant's.
//!
//! ```no_run
//! use spacewise_fuzz::targets::{run, seeds, PanicCounter};
//! let panics = PanicCounter::install();
//! let dir = std::env::temp_dir().join("spacewise-fuzz-doc");
//! for (target, seed) in seeds(&dir) {
//!     run(target, &seed, &dir);
//! }
//! assert_eq!(panics.count(), 0);
//! ```

use spacewise_cloud::{text::WriteLayout, ClassMap, PointCloud, ReadOptions, Role};
use spacewise_model::Model;
use spacewise_pipeline::Config;
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The targets, by name: the file extension their mutant is written with, or a parser.
pub const TARGETS: &[&str] = &[
    "txt",
    "semantic",
    "spaces",
    "ply",
    "ply-ascii",
    "las",
    "laz",
    "pcd",
    "pcd-ascii",
    "pcd-lzf",
    "e57",
    "s3dis",
    "adjacency-csv",
    "adjacency-json",
    "model",
    "config",
];

static PANICS: AtomicUsize = AtomicUsize::new(0);

/// Counts every panic of the process from [`PanicCounter::install`] on, caught or not, and
/// keeps the default hook's message quiet.
#[derive(Debug, Clone, Copy)]
pub struct PanicCounter;

impl PanicCounter {
    pub fn install() -> PanicCounter {
        std::panic::set_hook(Box::new(|info| {
            PANICS.fetch_add(1, Ordering::SeqCst);
            eprintln!("fuzz: panic: {info}");
        }));
        PanicCounter
    }

    pub fn count(&self) -> usize {
        PANICS.load(Ordering::SeqCst)
    }
}

/// What a target did with a mutant.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Outcome {
    Ok,
    /// An error, as the user sees it.
    Error(String),
}

fn read(path: &Path, role: Role) -> Outcome {
    let mut opts = ReadOptions::new(role);
    opts.max_points = Some(200_000);
    let mut c = PointCloud::default();
    match spacewise_cloud::read_path(path, &opts, &ClassMap::thesis(), &mut c) {
        Ok(()) => Outcome::Ok,
        Err(e) => Outcome::Error(e.to_string()),
    }
}

/// Runs `target` on `data`, writing it under `dir` where the parser reads files.
pub fn run(target: &str, data: &[u8], dir: &Path) -> Outcome {
    let _ = std::fs::create_dir_all(dir);
    let file = |ext: &str| {
        let p = dir.join(format!("mutant.{ext}"));
        let _ = std::fs::write(&p, data);
        p
    };
    match target {
        "txt" => read(&file("txt"), Role::Combined),
        "semantic" => read(&file("txt"), Role::Semantic),
        "spaces" => read(&file("txt"), Role::Spaces),
        "ply" | "ply-ascii" => read(&file("ply"), Role::Combined),
        "las" => read(&file("las"), Role::Combined),
        "laz" => read(&file("laz"), Role::Combined),
        "pcd" | "pcd-ascii" | "pcd-lzf" => read(&file("pcd"), Role::Combined),
        "e57" => read(&file("e57"), Role::Combined),
        "s3dis" => {
            let a = dir.join("area").join("office_1").join("Annotations");
            let _ = std::fs::create_dir_all(&a);
            let _ = std::fs::write(a.join("wall_1.txt"), data);
            read(&dir.join("area"), Role::Combined)
        }
        "adjacency-csv" => outcome(spacewise_cloud::adjacency::read_path(&file("csv"))),
        "adjacency-json" => outcome(spacewise_cloud::adjacency::read_path(&file("json"))),
        "model" => {
            let text = String::from_utf8_lossy(data);
            match Model::from_json(&text) {
                Ok(m) => {
                    for s in &m.spaces {
                        spacewise_eval::iou(&s.polygon, &s.polygon);
                    }
                    Outcome::Ok
                }
                Err(e) => Outcome::Error(e.to_string()),
            }
        }
        "config" => {
            let text = String::from_utf8_lossy(data);
            let whole = Config::from_toml(&text);
            // The same text as assignments, one per line, then validated once.
            let mut c = Config::default();
            let mut section = String::new();
            for line in text.lines() {
                let l = line.trim();
                if l.starts_with('[') {
                    section = l.trim_matches(|c| c == '[' || c == ']').to_string();
                } else if let Some((k, v)) = l.split_once('=') {
                    let _ = c.set(&format!("{section}.{}={}", k.trim(), v.trim()));
                }
            }
            let _ = c.validate();
            match whole {
                Ok(_) => Outcome::Ok,
                Err(e) => Outcome::Error(e),
            }
        }
        other => Outcome::Error(format!("no target {other}")),
    }
}

fn outcome<T, E: std::fmt::Display>(r: Result<T, E>) -> Outcome {
    match r {
        Ok(_) => Outcome::Ok,
        Err(e) => Outcome::Error(e.to_string()),
    }
}

/// A PCD `binary_compressed` file of `cloud`, its LZF data one literal run after another.
pub fn pcd_compressed(cloud: &PointCloud) -> Vec<u8> {
    let n = cloud.len();
    let mut raw = Vec::new();
    for col in [&cloud.x, &cloud.y, &cloud.z] {
        for v in col.iter() {
            raw.extend_from_slice(&(*v as f32).to_le_bytes());
        }
    }
    for i in 0..n {
        raw.extend_from_slice(
            &(ClassMap::thesis().code_of(cloud.class[i]).unwrap_or(-1) as i32).to_le_bytes(),
        );
    }
    for i in 0..n {
        raw.extend_from_slice(&cloud.space_code(i).to_le_bytes());
    }
    let mut lzf = Vec::new();
    for chunk in raw.chunks(32) {
        lzf.push(chunk.len() as u8 - 1);
        lzf.extend_from_slice(chunk);
    }
    let mut f = format!("# .PCD v0.7\nVERSION 0.7\nFIELDS x y z class space\nSIZE 4 4 4 4 4\nTYPE F F F I I\nCOUNT 1 1 1 1 1\nWIDTH {n}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {n}\nDATA binary_compressed\n").into_bytes();
    f.extend_from_slice(&(lzf.len() as u32).to_le_bytes());
    f.extend_from_slice(&(raw.len() as u32).to_le_bytes());
    f.extend_from_slice(&lzf);
    f
}

/// The points of `cloud` as ASCII rows `x y z class space`.
fn rows(cloud: &PointCloud) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    for i in 0..cloud.len() {
        let code = ClassMap::thesis().code_of(cloud.class[i]).unwrap_or(-1);
        let _ = writeln!(
            s,
            "{:.4} {:.4} {:.4} {code} {}",
            cloud.x[i],
            cloud.y[i],
            cloud.z[i],
            cloud.space_code(i)
        );
    }
    s
}

/// An ASCII PCD file of `cloud`.
pub fn pcd_ascii(cloud: &PointCloud) -> Vec<u8> {
    let n = cloud.len();
    format!("VERSION 0.7\nFIELDS x y z class space\nSIZE 4 4 4 4 4\nTYPE F F F I I\nCOUNT 1 1 1 1 1\nWIDTH {n}\nHEIGHT 1\nPOINTS {n}\nDATA ascii\n{}", rows(cloud)).into_bytes()
}

/// An ASCII PLY file of `cloud`, with an element before the vertices.
pub fn ply_ascii(cloud: &PointCloud) -> Vec<u8> {
    format!("ply\nformat ascii 1.0\ncomment fuzz seed\nelement camera 1\nproperty float fx\nelement vertex {}\nproperty double x\nproperty double y\nproperty double z\nproperty int class\nproperty int space\nend_header\n1.0\n{}", cloud.len(), rows(cloud)).into_bytes()
}

/// Every target's seed, from one small generated building (files go under `dir`).
pub fn seeds(dir: &Path) -> Vec<(&'static str, Vec<u8>)> {
    let mut o =
        spacewise_synth::SynthOptions::for_difficulty(3, spacewise_synth::Difficulty::Medium);
    o.points = 4000;
    let b = spacewise_synth::generate(&o);
    let classes = ClassMap::thesis();
    let c = &b.cloud;
    let bytes = |f: &dyn Fn(&mut Vec<u8>) -> std::io::Result<()>| {
        let mut v = Vec::new();
        f(&mut v).expect("seed writes");
        v
    };
    let names: Vec<String> = b
        .reference
        .spaces
        .iter()
        .map(|s| format!("room_{}", s.source_label))
        .collect();
    let _ = std::fs::create_dir_all(dir);
    let s3dis: String = (0..c.len().min(500))
        .map(|i| format!("{:.4} {:.4} {:.4} 128 128 128\n", c.x[i], c.y[i], c.z[i]))
        .collect();
    vec![
        (
            "txt",
            bytes(&|w| spacewise_cloud::text::write(w, c, &classes, WriteLayout::Combined)),
        ),
        (
            "semantic",
            bytes(&|w| spacewise_cloud::text::write(w, c, &classes, WriteLayout::Semantic)),
        ),
        (
            "spaces",
            bytes(&|w| spacewise_cloud::text::write(w, c, &classes, WriteLayout::Spaces)),
        ),
        (
            "ply",
            bytes(&|w| spacewise_cloud::ply::write(w, c, &classes)),
        ),
        ("ply-ascii", ply_ascii(c)),
        (
            "las",
            bytes(&|w| spacewise_cloud::las::write(w, c, &classes, false)),
        ),
        (
            "laz",
            bytes(&|w| spacewise_cloud::las::write(w, c, &classes, true)),
        ),
        (
            "pcd",
            bytes(&|w| spacewise_cloud::pcd::write(w, c, &classes)),
        ),
        ("pcd-ascii", pcd_ascii(c)),
        ("pcd-lzf", pcd_compressed(c)),
        (
            "e57",
            bytes(&|w| spacewise_cloud::e57::write(w, c, &classes, &b.seen_from, &names)),
        ),
        ("s3dis", s3dis.into_bytes()),
        (
            "adjacency-csv",
            bytes(&|w| {
                spacewise_cloud::adjacency::write_csv(w, &b.adjacency, |l| format!("Room {l}"))
            }),
        ),
        (
            "adjacency-json",
            serde_json::to_vec(&b.adjacency.label_pairs()).expect("pairs serialise"),
        ),
        ("model", b.reference.to_json().into_bytes()),
        ("config", Config::default().to_toml().into_bytes()),
    ]
}
