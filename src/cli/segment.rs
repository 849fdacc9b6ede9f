//! `spacewise segment`: read an unlabelled scan (E57, LAS/LAZ, PLY, text; several files or a
//! folder of them, one scan each), find every point's class and space
//! (`spacewise_segment::segment`) and write the labelled cloud (`.ply`, `.las` or `.laz`), so
//! that it can be checked and corrected in CloudCompare and fed back to `reconstruct`.
//!
//! Also what `reconstruct` shares for raw input: [`RawArgs`] (`--stations`) and [`read_raw`]
//! (the clouds and what seeds their rooms).

use super::input::{class_map, read_cloud_fed};
use super::output::{self, WriteArgs};
use super::print::outln;
use super::reconstruct::{config_from, ParamArgs};
use anyhow::{bail, Result};
use clap::Args;
use spacewise_cloud::feed::RunSink;
use spacewise_cloud::{ClassMap, PointCloud, ReadOptions, Role};
use spacewise_export::outputs::OutputDir;
use spacewise_segment::Seeds;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// How the rooms of a raw scan are seeded (shared by `segment` and `reconstruct`).
#[derive(Args, Clone, Default)]
pub struct RawArgs {
    /// Scanner stations: a CSV file with a header x,y,z and one station per line (each seeds a
    /// room). Without it: the E57 file's scan poses, or one station per file when several
    /// clouds (or a folder) are given, else none.
    #[arg(long, value_name = "FILE")]
    pub stations: Option<PathBuf>,
    /// The cloud's up axis: z, or y (as many mesh and mobile-mapping tools write): a y-up
    /// cloud (and its stations) is turned a quarter about x as it is read.
    #[arg(long, value_enum, default_value_t = UpArg::Z)]
    pub up: UpArg,
}

/// The up axis of a cloud file.
#[derive(Clone, Copy, PartialEq, Eq, Debug, Default, clap::ValueEnum)]
pub enum UpArg {
    #[default]
    Z,
    Y,
}

/// `cloud` (and its `stations`) turned into spacewise's frame: y up to z up (`up`), then
/// levelled by its floor (`level.*`, see `spacewise_pipeline::level`); a note for each change
/// (for the warnings). Returns whether the coordinates changed.
pub fn orient(
    cloud: &mut PointCloud,
    stations: Option<&mut Vec<[f64; 3]>>,
    up: UpArg,
    level: &spacewise_pipeline::config::Level,
    notes: &mut Vec<String>,
) -> bool {
    use spacewise_pipeline::level;
    let mut stations = stations.map(|s| &mut s[..]);
    let mut changed = false;
    if up == UpArg::Y {
        level::y_up_cloud(cloud);
        for p in stations.iter_mut().flat_map(|s| s.iter_mut()) {
            *p = level::y_up(*p);
        }
        changed = true;
    }
    if let Some(l) = level::level(cloud, level) {
        for p in stations.iter_mut().flat_map(|s| s.iter_mut()) {
            *p = l.turn(*p);
        }
        notes.push(format!(
            "the cloud was tilted {:.2}° (its floor's plane, {:.0} % of the plan on it): levelled about ({:.2}, {:.2}, {:.2}); the model is in the levelled frame (level.min_tilt = {}°, level.max_tilt = {}°)",
            l.tilt_deg,
            100.0 * l.inliers,
            l.centre[0],
            l.centre[1],
            l.centre[2],
            level.min_tilt,
            level.max_tilt
        ));
        changed = true;
    }
    changed
}

/// The arguments of `spacewise segment`.
#[derive(Args)]
pub struct SegmentArgs {
    /// The unlabelled cloud: E57, LAS/LAZ, PLY or text; repeat it (or give a folder) for one
    /// scan per file.
    #[arg(long, required = true)]
    pub cloud: Vec<PathBuf>,
    /// The labelled cloud to write: .ply (class and space properties) or .las/.laz
    /// (classification and a `space` extra-bytes attribute).
    #[arg(long)]
    pub out: PathBuf,
    #[command(flatten)]
    pub raw: RawArgs,
    #[command(flatten)]
    pub params: ParamArgs,
    /// Class codes written, e.g. wall=3,floor=1,ceiling=0,clutter=2 (the thesis's codes by
    /// default).
    #[arg(long)]
    pub classes: Option<String>,
    /// Keep at most about this many points of each file while reading it (every k-th point).
    #[arg(long, default_value_t = 25_000_000)]
    pub max_points: usize,
    #[command(flatten)]
    pub write: WriteArgs,
}

/// What seeds the rooms of a raw scan.
pub struct RawSeeds {
    /// The stations (from `--stations` or the E57 poses), if any.
    pub stations: Option<Vec<[f64; 3]>>,
    /// The scan (file) of each point, when there are several.
    pub scans: Option<Vec<u32>>,
    /// Where the seeds come from, for the report.
    pub seeded_by: String,
}

impl RawSeeds {
    /// The seeds of [`spacewise_segment::segment`].
    pub fn seeds(&self) -> Seeds<'_> {
        match (&self.stations, &self.scans) {
            (Some(s), _) => Seeds::Stations(s),
            (None, Some(s)) => Seeds::Scans(s),
            (None, None) => Seeds::None,
        }
    }
}

/// Reads the clouds of `paths` (one scan per file; folders as their files) as raw points
/// (class and space kept where a file has them), and the seeds of their rooms: `stations`
/// (a CSV file) first, else the poses of a single E57 file's scans, else one scan per file
/// when there are several. The first file's points are handed on to `sink` as they are read
/// (`spacewise_cloud::feed`).
pub fn read_raw(
    paths: &[PathBuf],
    stations: Option<&Path>,
    opts: &ReadOptions,
    classes: &ClassMap,
    mut sink: Option<&mut dyn RunSink>,
) -> Result<(PointCloud, RawSeeds)> {
    let opts = ReadOptions {
        role: Role::Points,
        ..opts.clone()
    };
    let sources = spacewise_cloud::sources::read_many_with(paths, |f| {
        read_cloud_fed(f, &opts, classes, sink.take())
    })?;
    let (cloud, files, scans) = (sources.cloud, sources.files, sources.scans);
    let given = match stations {
        Some(p) => {
            let s = spacewise_cloud::stations::read_path(p)?;
            if s.is_empty() {
                bail!("{}: no stations (one line x,y,z per station)", p.display());
            }
            Some((s, format!("{}", p.display())))
        }
        None => None,
    };
    let from_poses = match &given {
        None => spacewise_cloud::sources::e57_stations(&files)?
            .map(|p| (p, format!("the scan poses of {}", files[0].display()))),
        Some(_) => None,
    };
    let (stations, seeded_by) = match given.or(from_poses) {
        Some((s, by)) => {
            let by = format!("{} stations from {by}", s.len());
            (Some(s), by)
        }
        None if files.len() > 1 => (
            None,
            format!("one station per file ({} files)", files.len()),
        ),
        None => (None, "no stations".to_string()),
    };
    let seeds = RawSeeds {
        scans: scans.filter(|_| stations.is_none()),
        stations,
        seeded_by,
    };
    Ok((cloud, seeds))
}

/// The writer for a labelled cloud at `path`, by its extension.
#[derive(Clone, Copy)]
enum OutFormat {
    Ply,
    Las { compress: bool },
}

fn out_format(path: &Path) -> Result<OutFormat> {
    Ok(match spacewise_cloud::sources::extension(path).as_str() {
        "ply" => OutFormat::Ply,
        "las" => OutFormat::Las { compress: false },
        "laz" => OutFormat::Las { compress: true },
        _ => bail!(
            "{}: --out must end in .ply, .las or .laz (the formats that carry a class and a space per point)",
            path.display()
        ),
    })
}

/// A bar over `n` stages for large inputs (hidden when stderr is not a terminal or the input
/// is small).
pub fn stage_bar(points: usize, n: usize) -> indicatif::ProgressBar {
    let bar = if points > 1_000_000 {
        indicatif::ProgressBar::new(n as u64)
    } else {
        indicatif::ProgressBar::hidden()
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} stages, last: {msg}")
            .unwrap(),
    );
    bar
}

/// "N storeys, " for a segmentation of several storeys, else nothing.
pub fn storeys_of(seg: &spacewise_segment::Segmentation) -> String {
    match seg.cuts.len() {
        0 => String::new(),
        n => format!("{} storeys, ", n + 1),
    }
}

/// Runs `spacewise segment`: the output is checked and locked first, the labelled cloud is
/// written as one unit once the segmentation succeeded (a failed run writes nothing).
pub fn run(a: &SegmentArgs) -> Result<()> {
    let format = out_format(&a.out)?;
    let (cfg, _) = config_from(spacewise_pipeline::Preset::Default, &a.params, &[])?;
    let classes = class_map(a.classes.as_deref())?;
    let name = a
        .out
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .ok_or_else(|| anyhow::anyhow!("{}: is not a file name", a.out.display()))?;
    let dir = match a.out.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let tx = OutputDir::files(
        &dir,
        std::slice::from_ref(&name),
        &output::options(&a.write),
    )?;
    let t0 = Instant::now();
    let mut opts = ReadOptions::new(Role::Points);
    opts.max_points = Some(a.max_points);
    let (mut cloud, mut seeds) =
        read_raw(&a.cloud, a.raw.stations.as_deref(), &opts, &classes, None)?;
    let mut notes = Vec::new();
    orient(
        &mut cloud,
        seeds.stations.as_mut(),
        a.raw.up,
        &cfg.level,
        &mut notes,
    );
    let read_s = t0.elapsed().as_secs_f64();
    let bar = stage_bar(cloud.len(), spacewise_segment::STAGES.len());
    let seg = spacewise_segment::segment_with(&mut cloud, &seeds.seeds(), &cfg.segment, &mut |s| {
        bar.set_message(s);
        bar.inc(1);
    })
    .map_err(|e| anyhow::anyhow!("{}: {e}", a.cloud[0].display()))?;
    bar.finish_and_clear();
    let t = Instant::now();
    output::write_file(&tx, &name, |w| match format {
        OutFormat::Ply => spacewise_cloud::ply::write(w, &cloud, &classes),
        OutFormat::Las { compress } => spacewise_cloud::las::write(w, &cloud, &classes, compress),
    })?;
    let write_s = t.elapsed().as_secs_f64();
    tx.commit()?;
    let count = |c| seg.classes.get(&c).copied().unwrap_or(0);
    use spacewise_cloud::Class;
    outln!(
        "spacewise segment: {}{} rooms ({}), {} adjacent pairs; {} wall, {} floor, {} ceiling, {} clutter points of {} in {:.2} s (reading {:.2} s)",
        storeys_of(&seg),
        seg.rooms,
        seeds.seeded_by,
        seg.adjacency.pairs.len(),
        count(Class::Wall),
        count(Class::Floor),
        count(Class::Ceiling),
        count(Class::Clutter),
        cloud.len(),
        t0.elapsed().as_secs_f64(),
        read_s
    );
    for s in &seg.stages {
        outln!("  {:<16} {:>8.1} ms  {}", s.name, s.seconds * 1e3, s.note);
    }
    outln!(
        "  {:<16} {:>8.1} ms  {}",
        "write",
        write_s * 1e3,
        a.out.display()
    );
    for w in notes.iter().chain(&seg.warnings) {
        outln!("  warning: {w}");
    }
    outln!("  wrote {}", a.out.display());
    Ok(())
}
