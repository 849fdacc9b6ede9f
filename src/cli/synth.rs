//! `spacewise synth`: simulate a labelled scan of a generated building and write it in every
//! format the readers take, with its adjacency matrix and reference model.

use super::output::{self, write_file, WriteArgs};
use super::print::outln;
use anyhow::{bail, Result};
use clap::{Args, ValueEnum};
use spacewise_cloud::{adjacency, text::WriteLayout, ClassMap};
use spacewise_export::outputs::OutputDir;
use spacewise_synth::{Difficulty, LabelsOn, LayoutKind, SynthOptions};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The arguments of `spacewise synth`.
#[derive(Args)]
pub struct SynthArgs {
    #[arg(long, default_value_t = 1)]
    seed: u64,
    #[arg(long)]
    out: PathBuf,
    #[arg(long, value_enum, default_value_t = DifficultyArg::Medium)]
    difficulty: DifficultyArg,
    #[arg(long)]
    points: Option<usize>,
    #[arg(long, value_enum)]
    layout: Option<LayoutArg>,
    #[arg(long)]
    rooms: Option<usize>,
    /// Rotation of the storey, degrees.
    #[arg(long, allow_hyphen_values = true)]
    rotation: Option<f64>,
    /// Offset X,Y,Z of the storey (georeferenced coordinates).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    offset: Option<Vec<f64>>,
    #[arg(long, value_enum)]
    labels_on: Option<LabelsArg>,
    /// Range noise (m).
    #[arg(long)]
    noise: Option<f64>,
    /// Share (0..1) of neighbouring window pairs with a pilaster between them: a pier 0.3-0.5
    /// m wide standing 0.1-0.2 m out of the wall's face, floor to ceiling (0 by default; alone,
    /// 1). For the real room's wider and deeper piers and corner columns see --columns.
    #[arg(long, value_parser = share, num_args = 0..=1, default_missing_value = "1")]
    pilasters: Option<f64>,
    #[command(flatten)]
    features: FeatureArgs,
    /// Storeys, stacked with slabs between them (each storey a plan of its own, stairs as
    /// clutter); 1 is the one-storey building.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..=20))]
    storeys: u64,
    /// Cloud formats to write: txt (semantic.txt, spaces.txt, cloud.txt), ply, las, laz, pcd,
    /// e57, s3dis (all by default); with --raw txt (cloud.txt), ply, las, laz, e57 (all by
    /// default).
    #[arg(long, value_delimiter = ',')]
    formats: Option<Vec<String>>,
    /// Write the scan as a scanner gives it: coordinates only (no class, no space), the E57
    /// with one scan per station posed at it, with `stations.csv` (the stations) and
    /// `truth.ply` (every point's true class and space, for `eval --truth`).
    #[arg(long)]
    raw: bool,
    /// Scan a design's IFC model instead of generating a building (its own triangles, from
    /// stations in its spaces): the labelled cloud (cloud.ply; --formats txt, ply, las, laz,
    /// pcd), the raw one (raw.ply; txt, ply, las, laz, e57) with stations.csv, and the
    /// reference read from the same IFC.
    #[arg(long, value_name = "IFC", conflicts_with_all = ["points", "layout", "rooms", "rotation", "offset", "pilasters", "storeys", "raw", "tall_windows", "bands", "open_doors", "columns", "off_plane", "real_features"])]
    from_ifc: Option<PathBuf>,
    #[command(flatten)]
    ifc_scan: super::synth_ifc::IfcScanArgs,
    #[command(flatten)]
    write: WriteArgs,
}

/// What real rooms have (issue 27; `spacewise_synth::features`), each off by default.
#[derive(Args, Clone, Copy, Default)]
pub struct FeatureArgs {
    /// Windows from a sill of 0.6-0.9 m to 0.15-0.2 m under the ceiling, 1.2-2.0 m wide, set in
    /// a recess: frames and mullions (wall) and glass (clutter, passing most rays) 0.08-0.12 m
    /// behind the wall's face.
    #[arg(long)]
    pub tall_windows: bool,
    /// A band in the top 0.25-0.35 m of each window wall (never below a window's head), 0.05-0.15
    /// m out of the face or set back into it.
    #[arg(long)]
    pub bands: bool,
    /// Door leaves standing open into a room at 60-95° to the wall (clutter); the opening stays
    /// the gap in the wall.
    #[arg(long)]
    pub open_doors: bool,
    /// Pilasters 0.3-0.9 m wide and 0.1-0.5 m deep between and beside windows and columns in room
    /// corners, floor to ceiling, scanned as wall and listed in the reference's columns.
    #[arg(long)]
    pub columns: bool,
    /// Wall faces off plane: a bow up to 8 mm, a wave up to 3 mm, a lean up to 3 mm/m (the
    /// reference face their mean plane).
    #[arg(long)]
    pub off_plane: bool,
    /// All of --tall-windows, --bands, --open-doors, --columns and --off-plane.
    #[arg(long)]
    pub real_features: bool,
}

impl FeatureArgs {
    /// Turns the features asked for on in `o`.
    pub fn apply(&self, o: &mut SynthOptions) {
        if self.real_features {
            *o = o.clone().with_real_features();
        }
        o.tall_windows |= self.tall_windows;
        o.bands |= self.bands;
        o.open_doors |= self.open_doors;
        o.columns |= self.columns;
        o.off_plane |= self.off_plane;
    }

    /// Whether any feature is asked for.
    pub fn any(&self) -> bool {
        self.real_features
            || self.tall_windows
            || self.bands
            || self.open_doors
            || self.columns
            || self.off_plane
    }

    /// The features asked for, as the flags name them.
    pub fn names(&self) -> Vec<&'static str> {
        let mut o = SynthOptions::default();
        self.apply(&mut o);
        [
            (o.tall_windows, "tall windows"),
            (o.bands, "bands"),
            (o.open_doors, "open doors"),
            (o.columns, "columns"),
            (o.off_plane, "off-plane walls"),
        ]
        .into_iter()
        .filter_map(|(on, n)| on.then_some(n))
        .collect()
    }
}

#[derive(Clone, Copy, ValueEnum)]
enum DifficultyArg {
    Easy,
    Medium,
    Hard,
}

#[derive(Clone, Copy, ValueEnum)]
enum LayoutArg {
    Auto,
    Offices,
    Split,
    Angled,
}

#[derive(Clone, Copy, ValueEnum)]
enum LabelsArg {
    Floor,
    Ceiling,
    Both,
}

/// A share from 0 to 1 (`--pilasters`).
pub fn share(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if (0.0..=1.0).contains(&v) => Ok(v),
        _ => Err(format!("takes a share from 0 to 1, not {s}")),
    }
}

fn synth_options(a: &SynthArgs) -> Result<SynthOptions> {
    let d = match a.difficulty {
        DifficultyArg::Easy => Difficulty::Easy,
        DifficultyArg::Medium => Difficulty::Medium,
        DifficultyArg::Hard => Difficulty::Hard,
    };
    let mut o = SynthOptions::for_difficulty(a.seed, d);
    if let Some(p) = a.points {
        o.points = p;
    }
    if let Some(l) = a.layout {
        o.layout = match l {
            LayoutArg::Auto => LayoutKind::Auto,
            LayoutArg::Offices => LayoutKind::Offices,
            LayoutArg::Split => LayoutKind::Split,
            LayoutArg::Angled => LayoutKind::Angled,
        };
    }
    if let Some(r) = a.rooms {
        o.rooms = r;
    }
    if let Some(r) = a.rotation {
        o.rotation_deg = r;
    }
    if let Some(v) = &a.offset {
        let [x, y, z] = v[..] else {
            bail!(
                "--offset takes X,Y,Z (three numbers), not {} numbers",
                v.len()
            )
        };
        o.offset = [x, y, z];
    }
    if let Some(l) = a.labels_on {
        o.labels_on = match l {
            LabelsArg::Floor => LabelsOn::Floor,
            LabelsArg::Ceiling => LabelsOn::Ceiling,
            LabelsArg::Both => LabelsOn::Both,
        };
    }
    if let Some(n) = a.noise {
        o.noise = n;
    }
    if let Some(p) = a.pilasters {
        o.pilasters = p;
    }
    a.features.apply(&mut o);
    Ok(o)
}

/// Writes a generated building in every format the readers take, with its adjacency and reference.
/// The entries `synth` writes into `--out` (all formats): the set it replaces.
pub const FILES: [&str; 14] = [
    "semantic.txt",
    "spaces.txt",
    "cloud.txt",
    "cloud.ply",
    "cloud.las",
    "cloud.laz",
    "cloud.pcd",
    "cloud.e57",
    "s3dis",
    "adjacency.csv",
    "reference.json",
    "reference.svg",
    "stations.csv",
    "truth.ply",
];

/// The formats `synth` writes by default, labelled and raw.
const FORMATS: [&str; 7] = ["txt", "ply", "las", "laz", "pcd", "e57", "s3dis"];
const RAW_FORMATS: [&str; 5] = ["txt", "ply", "las", "laz", "e57"];

/// An error for the first of `formats` not among `known`.
pub fn check_formats(formats: &[String], known: &[&str], note: &str) -> Result<()> {
    match formats.iter().find(|f| !known.contains(&f.as_str())) {
        Some(f) => bail!(
            "--formats: unknown format \"{f}\" ({note}{})",
            known.join(", ")
        ),
        None => Ok(()),
    }
}

/// Writes the raw scan of `b` (see `--raw`) into the folder `out` of `tx`, with its adjacency
/// and reference; returns the sanitizer's repairs of the reference.
pub fn write_raw_building(
    tx: &OutputDir,
    out: &Path,
    b: &spacewise_synth::Building,
    formats: &[String],
) -> Result<Vec<String>> {
    write_raw_points(tx, out, "cloud", b, formats)?;
    let mut truth = b.cloud.clone();
    truth.class.clone_from(&b.surface);
    write_file(tx, out.join("truth.ply"), |w| {
        spacewise_cloud::ply::write(w, &truth, &ClassMap::thesis())
    })?;
    write_reference(tx, out, b)
}

/// Writes the coordinates of `b`'s points as `{stem}.txt`, `.ply`, `.las`, `.laz` and `.e57`
/// (one scan per station posed at it), those of `formats`, and `stations.csv`.
pub fn write_raw_points(
    tx: &OutputDir,
    out: &Path,
    stem: &str,
    b: &spacewise_synth::Building,
    formats: &[String],
) -> Result<()> {
    check_formats(formats, &RAW_FORMATS, "with --raw: ")?;
    let raw = b.raw_cloud();
    let classes = ClassMap::thesis();
    let want = |f: &str| formats.iter().any(|x| x == f);
    let file = |ext: &str| out.join(format!("{stem}.{ext}"));
    if want("txt") {
        write_file(tx, file("txt"), |w| {
            spacewise_cloud::text::write(w, &raw, &classes, WriteLayout::Points)
        })?;
    }
    if want("ply") {
        write_file(tx, file("ply"), |w| {
            spacewise_cloud::ply::write_points(w, &raw)
        })?;
    }
    for (f, compress) in [("las", false), ("laz", true)] {
        if want(f) {
            write_file(tx, file(f), |w| {
                spacewise_cloud::las::write(w, &raw, &classes, compress)
            })?;
        }
    }
    if want("e57") {
        let names: Vec<String> = (1..=b.stations.len())
            .map(|k| format!("scan_{k}"))
            .collect();
        write_file(tx, file("e57"), |w| {
            spacewise_cloud::e57::write_scans(
                w,
                &raw,
                None,
                &b.station_of,
                &names,
                Some(&b.stations),
            )
        })?;
    }
    write_file(tx, out.join("stations.csv"), |w| {
        spacewise_cloud::stations::write_csv(w, &b.stations)
    })
}

/// Writes a generated building into the folder `out` of the transaction `tx` (a path relative
/// to it: `""`, or the demo's `input`) in every format asked for, with its adjacency and
/// reference; returns the sanitizer's repairs of the reference.
pub fn write_building(
    tx: &OutputDir,
    out: &Path,
    b: &spacewise_synth::Building,
    formats: &[String],
) -> Result<Vec<String>> {
    check_formats(formats, &FORMATS, "")?;
    write_labelled(tx, out, b, formats, &ClassMap::thesis())?;
    write_reference(tx, out, b)
}

/// Writes the labelled cloud of `b` in `formats` (checked by the caller), its classes coded
/// by `classes`.
pub fn write_labelled(
    tx: &OutputDir,
    out: &Path,
    b: &spacewise_synth::Building,
    formats: &[String],
    classes: &ClassMap,
) -> Result<()> {
    let classes = classes.clone();
    let want = |f: &str| formats.iter().any(|x| x == f);
    if want("txt") {
        for (name, layout) in [
            ("semantic.txt", WriteLayout::Semantic),
            ("spaces.txt", WriteLayout::Spaces),
            ("cloud.txt", WriteLayout::Combined),
        ] {
            write_file(tx, out.join(name), |w| {
                spacewise_cloud::text::write(w, &b.cloud, &classes, layout)
            })?;
        }
    }
    if want("ply") {
        write_file(tx, out.join("cloud.ply"), |w| {
            spacewise_cloud::ply::write(w, &b.cloud, &classes)
        })?;
    }
    for (f, compress) in [("las", false), ("laz", true)] {
        if want(f) {
            write_file(tx, out.join(format!("cloud.{f}")), |w| {
                spacewise_cloud::las::write(w, &b.cloud, &classes, compress)
            })?;
        }
    }
    if want("pcd") {
        write_file(tx, out.join("cloud.pcd"), |w| {
            spacewise_cloud::pcd::write(w, &b.cloud, &classes)
        })?;
    }
    if want("e57") {
        // One scan per room's stations, named like the S3DIS rooms.
        let names: Vec<String> = b
            .reference
            .spaces
            .iter()
            .map(|s| format!("room_{}", s.source_label))
            .collect();
        write_file(tx, out.join("cloud.e57"), |w| {
            spacewise_cloud::e57::write(w, &b.cloud, &classes, &b.seen_from, &names)
        })?;
    }
    if want("s3dis") {
        write_s3dis(tx, &out.join("s3dis").join("Area_1"), b)?;
    }
    Ok(())
}

/// The adjacency, `reference.json` and `reference.svg` of `b`; returns the sanitizer's repairs
/// of the reference.
pub fn write_reference(
    tx: &OutputDir,
    out: &Path,
    b: &spacewise_synth::Building,
) -> Result<Vec<String>> {
    write_file(tx, out.join("adjacency.csv"), |w| {
        adjacency::write_csv(w, &b.adjacency, |l| format!("Room {l}"))
    })?;
    let reference = spacewise_export::sanitize::sanitize(&b.reference);
    write_file(tx, out.join("reference.json"), |w| {
        w.write_all(reference.model.to_json().as_bytes())
    })?;
    let svg = spacewise_export::svg::plan(&reference.model, Some(&b.cloud), 40_000);
    write_file(tx, out.join("reference.svg"), |w| {
        w.write_all(svg.as_bytes())
    })?;
    Ok(reference.repairs)
}

/// The S3DIS layout: `<room>/Annotations/<class>_1.txt` (`x y z r g b`), each point in the room
/// whose station saw it.
fn write_s3dis(tx: &OutputDir, area: &Path, b: &spacewise_synth::Building) -> Result<()> {
    use std::fmt::Write as _;
    let names: Vec<String> = b
        .reference
        .spaces
        .iter()
        .map(|s| format!("room_{}", s.source_label))
        .collect();
    let mut files: std::collections::BTreeMap<(usize, &'static str), String> = Default::default();
    for i in 0..b.cloud.len() {
        let room = b.seen_from[i] as usize;
        let class = match b.cloud.class[i] {
            spacewise_cloud::Class::Clutter => "clutter",
            c => c.name(),
        };
        let t = files.entry((room, class)).or_default();
        let _ = writeln!(
            t,
            "{:.4} {:.4} {:.4} 128 128 128",
            b.cloud.x[i], b.cloud.y[i], b.cloud.z[i]
        );
    }
    for ((room, class), text) in files {
        let dir = area.join(&names[room]).join("Annotations");
        write_file(tx, dir.join(format!("{class}_1.txt")), |w| {
            w.write_all(text.as_bytes())
        })?;
    }
    Ok(())
}

/// Runs `spacewise synth`.
pub fn run(a: &SynthArgs) -> Result<()> {
    if let Some(ifc) = &a.from_ifc {
        let labels_on = a.labels_on.map(|l| match l {
            LabelsArg::Floor => spacewise_scan_ifc::LabelsOn::Floor,
            LabelsArg::Ceiling => spacewise_scan_ifc::LabelsOn::Ceiling,
            LabelsArg::Both => spacewise_scan_ifc::LabelsOn::Both,
        });
        let o = super::synth_ifc::scan_options(&a.ifc_scan, a.seed, a.noise, labels_on);
        return super::synth_ifc::run(ifc, &a.ifc_scan, &o, &a.out, a.formats.as_deref(), &a.write);
    }
    let t = Instant::now();
    let (b, _) = spacewise_synth::storeys::generate_storeys(&synth_options(a)?, a.storeys as usize);
    let gen = t.elapsed().as_secs_f64();
    let tx = output::begin(&a.out, Box::new(|n| FILES.contains(&n)), &a.write)?;
    let formats: Vec<String> = match &a.formats {
        Some(f) => f.clone(),
        None if a.raw => RAW_FORMATS.map(String::from).to_vec(),
        None => FORMATS.map(String::from).to_vec(),
    };
    let repairs = if a.raw {
        write_raw_building(&tx, Path::new(""), &b, &formats)?
    } else {
        write_building(&tx, Path::new(""), &b, &formats)?
    };
    tx.commit()?;
    outln!(
        "spacewise synth: {} points, {} storeys, {} spaces, {} walls, {} openings in {:.2} s; wrote {} ({}{}, adjacency.csv, reference.json)",
        b.cloud.len(),
        b.reference.storeys.len().max(1),
        b.reference.spaces.len(),
        b.reference.walls.len(),
        b.reference.openings.len(),
        gen,
        a.out.display(),
        if a.raw { "raw " } else { "" },
        formats.join(", ")
    );
    for r in &repairs {
        outln!("  warning: reference: {r}");
    }
    Ok(())
}
