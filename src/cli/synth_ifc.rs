//! `spacewise synth --from-ifc model.ifc`: a terrestrial laser scan simulated from a design's
//! own triangles (`spacewise_scan_ifc`), written as `synth` writes a generated building's:
//! the labelled cloud, the raw cloud and `stations.csv` beside it, and the reference read
//! from the same IFC, its spaces numbered as the cloud labels them (`spaces.csv` names them).

use super::input::read_ifc;
use super::output::{self, write_file};
use super::print::outln;
use super::synth::{check_formats, write_labelled, write_raw_points, write_reference};
use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use spacewise_cloud::{Class, ClassMap};
use spacewise_scan_ifc::{Doors, Scan, ScanOptions, Station};
use spacewise_synth::Building;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The options of `synth --from-ifc` (the scan's; `--seed`, `--noise`, `--labels-on` and
/// `--formats` are synth's own).
#[derive(Args, Clone, Default)]
pub struct IfcScanArgs {
    /// Scanner stations (CSV x,y,z) instead of one at the pole of each IfcSpace's footprint
    /// (more in big spaces) 1.5 m over its floor.
    #[arg(long, value_name = "FILE", requires = "from_ifc")]
    pub stations: Option<PathBuf>,
    /// Doors closed (scanned, class door) or open (their leaves left out: rays pass).
    #[arg(long, value_enum, requires = "from_ifc")]
    pub doors: Option<DoorsArg>,
    /// Angular step between rays, degrees (0.4: about 260 000 rays a station).
    #[arg(long, value_name = "DEGREES", requires = "from_ifc")]
    pub step: Option<f64>,
    /// Share of the rays reaching a window pane that return from it (0.25; the rest pass).
    #[arg(long, value_name = "SHARE", requires = "from_ifc")]
    pub glass_return: Option<f64>,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum DoorsArg {
    Open,
    Closed,
}

/// The entries `synth --from-ifc` writes beside `synth`'s own: the raw cloud's, the labelled
/// cloud's class codes, and the spaces' numbers (the labels of the cloud and the reference)
/// with their ids and names in the IFC.
pub const IFC_FILES: [&str; 7] = [
    "raw.txt",
    "raw.ply",
    "raw.las",
    "raw.laz",
    "raw.e57",
    "classes.txt",
    "spaces.csv",
];

/// The formats `--from-ifc` writes: the labelled cloud in txt, ply, las, laz and pcd, the
/// raw one in txt, ply, las, laz and e57.
const FORMATS: [&str; 6] = ["txt", "ply", "las", "laz", "pcd", "e57"];

/// The class codes of the labelled cloud: the thesis's, and door 4, window 5.
pub const CLASSES: &str = "ceiling=0,floor=1,clutter=2,wall=3,door=4,window=5";

/// The scan options of the flags over the defaults.
pub fn scan_options(
    a: &IfcScanArgs,
    seed: u64,
    noise: Option<f64>,
    labels_on: Option<spacewise_scan_ifc::LabelsOn>,
) -> ScanOptions {
    let d = ScanOptions::default();
    ScanOptions {
        seed,
        step_deg: a.step.unwrap_or(d.step_deg),
        noise: noise.unwrap_or(d.noise),
        glass_return: a.glass_return.unwrap_or(d.glass_return),
        doors: match a.doors {
            Some(DoorsArg::Open) => Doors::Open,
            _ => Doors::Closed,
        },
        labels_on: labels_on.unwrap_or(d.labels_on),
        ..d
    }
}

/// The stations of `read`: from `file`, or the default ones (their notes logged).
pub fn stations(
    read: &spacewise_ifc::Read,
    file: Option<&Path>,
    o: &ScanOptions,
) -> Result<Vec<Station>> {
    match file {
        Some(f) => {
            let pts = spacewise_cloud::stations::read_path(f)?;
            let bounds = spacewise_scan_ifc::bounds(&read.elements)
                .ok_or(spacewise_scan_ifc::ScanError::NoElements)?;
            let st = spacewise_scan_ifc::stations_at(&read.model, &pts, bounds)
                .with_context(|| format!("{}", f.display()))?;
            for (k, s) in st.iter().enumerate().filter(|(_, s)| s.space.is_none()) {
                tracing::warn!(
                    "{}: station {} at ({:.2}, {:.2}, {:.2}) stands in no IfcSpace: its points carry no space",
                    f.display(),
                    k + 1,
                    s.p[0],
                    s.p[1],
                    s.p[2]
                );
            }
            Ok(st)
        }
        None => {
            let (st, notes) = spacewise_scan_ifc::default_stations(&read.model, o);
            for n in notes {
                tracing::warn!("{n}");
            }
            Ok(st)
        }
    }
}

/// Scans `read` from `stations` with a progress bar, one step a station.
pub fn scan_with_bar(
    read: &spacewise_ifc::Read,
    stations: &[Station],
    o: &ScanOptions,
) -> Result<Scan> {
    let bar = indicatif::ProgressBar::new(stations.len() as u64);
    bar.set_message("scanning");
    let scan = spacewise_scan_ifc::scan(read, stations, o, &|| bar.inc(1));
    bar.finish_and_clear();
    Ok(scan?)
}

/// The scan as the writers of `synth` take a generated building.
fn building(read: &spacewise_ifc::Read, scan: Scan) -> Building {
    let stations = scan.positions();
    let seen_from = scan
        .station_of
        .iter()
        .map(|&k| scan.stations[k as usize].space.unwrap_or(0) as u32)
        .collect();
    let reference = spacewise_scan_ifc::numbered(&read.model);
    Building {
        surface: scan.cloud.class.clone(),
        cloud: scan.cloud,
        adjacency: spacewise_scan_ifc::adjacency(&reference),
        reference,
        seen_from,
        stations,
        station_of: scan.station_of,
    }
}

/// Runs `spacewise synth --from-ifc`.
pub fn run(
    ifc: &Path,
    a: &IfcScanArgs,
    o: &ScanOptions,
    out: &Path,
    formats: Option<&[String]>,
    write: &super::output::WriteArgs,
) -> Result<()> {
    let formats: Vec<String> = formats.map_or(vec!["ply".to_string()], <[String]>::to_vec);
    check_formats(&formats, &FORMATS, "with --from-ifc: ")?;
    o.validate()?;
    let t = Instant::now();
    let read = read_ifc(ifc)?;
    let st = stations(&read, a.stations.as_deref(), o)?;
    let scan =
        scan_with_bar(&read, &st, o).with_context(|| format!("scanning {}", ifc.display()))?;
    let secs = t.elapsed().as_secs_f64();
    let (rays, misses, n_st) = (scan.rays, scan.misses, scan.stations.len());
    let b = building(&read, scan);
    let tx = output::begin(
        out,
        Box::new(|n| super::synth::FILES.contains(&n) || IFC_FILES.contains(&n)),
        write,
    )?;
    let labelled: Vec<String> = formats.iter().filter(|f| *f != "e57").cloned().collect();
    let raw: Vec<String> = formats.iter().filter(|f| *f != "pcd").cloned().collect();
    let classes = ClassMap::parse(CLASSES).map_err(anyhow::Error::msg)?;
    write_labelled(&tx, Path::new(""), &b, &labelled, &classes)?;
    write_raw_points(&tx, Path::new(""), "raw", &b, &raw)?;
    let repairs = write_reference(&tx, Path::new(""), &b)?;
    write_file(&tx, "classes.txt", |w| writeln!(w, "{CLASSES}"))?;
    write_file(&tx, "spaces.csv", |w| {
        writeln!(w, "label,id,name")?;
        for (k, id, name) in spacewise_scan_ifc::space_names(&read.model) {
            writeln!(w, "{k},{id},\"{}\"", name.replace('"', "\"\""))?;
        }
        Ok(())
    })?;
    tx.commit()?;
    let hist = b.cloud.class_histogram();
    let share =
        |c: Class| 100.0 * hist.get(&c).copied().unwrap_or(0) as f64 / b.cloud.len().max(1) as f64;
    outln!(
        "spacewise synth --from-ifc: {} points from {n_st} stations ({rays} rays, {misses} without a return) of {} in {secs:.2} s: wall {:.1} %, floor {:.1} %, ceiling {:.1} %, door {:.1} %, window {:.1} %, clutter {:.1} %",
        b.cloud.len(),
        ifc.display(),
        share(Class::Wall),
        share(Class::Floor),
        share(Class::Ceiling),
        share(Class::Door),
        share(Class::Window),
        share(Class::Clutter),
    );
    outln!(
        "  reference: {} storeys, {} spaces, {} walls, {} openings; wrote {} (cloud and raw: {}; stations.csv, adjacency.csv, reference.json, reference.svg, spaces.csv: the spaces numbered as the cloud labels them; class codes {CLASSES}: read the cloud with --classes {CLASSES})",
        b.reference.storeys.len(),
        b.reference.spaces.len(),
        b.reference.walls.len(),
        b.reference.openings.len(),
        out.display(),
        formats.join(", ")
    );
    for r in &repairs {
        outln!("  warning: reference: {r}");
    }
    Ok(())
}
