//! Argument parsing, logging and error reporting for the `spacewise` binary.

use anyhow::{bail, Context, Result};
use clap::{Args, Parser, Subcommand, ValueEnum};
use spacewise_cloud::{adjacency, text::WriteLayout, ClassMap, PointCloud, ReadOptions, Role};
use spacewise_model::Model;
use spacewise_pipeline::{Config, Input, Preset};
use spacewise_synth::{Difficulty, LabelsOn, LayoutKind, SynthOptions};
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Parser)]
#[command(
    name = "spacewise",
    version,
    about = "Parametric building models (JSON, SVG, IFC) from space-wise segmented indoor point clouds"
)]
struct Cli {
    /// More log output (-v: stages and Table 3.4, -vv: debug).
    #[arg(short, long, action = clap::ArgAction::Count, global = true)]
    verbose: u8,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Generate the built-in sample building, reconstruct it and write every output.
    Demo {
        #[arg(long, default_value = "out")]
        out: PathBuf,
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
    /// Reconstruct a parametric model from a segmented point cloud.
    Reconstruct(Box<ReconstructArgs>),
    /// Simulate a laser scan of a generated building, with its reference model.
    Synth(Box<SynthArgs>),
    /// Score a model.json against a reference model.json.
    Eval {
        #[arg(long)]
        reference: PathBuf,
        #[arg(long)]
        model: PathBuf,
        /// Print one JSON object instead of the table.
        #[arg(long)]
        json: bool,
        /// Also write an HTML report of the model against the reference.
        #[arg(long, value_name = "FILE")]
        report: Option<PathBuf>,
    },
    /// Generate buildings from easy to hard, reconstruct and score each: a Table 4.3.
    Benchmark {
        #[arg(long, default_value = "out/benchmark")]
        out: PathBuf,
        #[arg(long, default_value_t = 12)]
        count: usize,
        /// Seed of the first building (the benchmark's are 100 on; others are held out).
        #[arg(long, default_value_t = 100)]
        first_seed: u64,
        #[arg(long, default_value_t = 400_000)]
        points: usize,
        #[arg(long, value_enum, default_value_t = PresetArg::Default)]
        preset: PresetArg,
    },
    /// Write a model.json again as IFC (and glTF), without the cloud.
    Export {
        #[arg(long)]
        model: PathBuf,
        #[arg(long)]
        ifc: Option<PathBuf>,
        #[arg(long)]
        glb: Option<PathBuf>,
        /// The floor plan (SVG), without points.
        #[arg(long)]
        svg: Option<PathBuf>,
        /// Name of the projected CRS for georeferenced models.
        #[arg(long, default_value = "EPSG:25832")]
        crs: String,
    },
    /// Count, bound and histogram a cloud (the read-only baseline for timing).
    Info {
        file: PathBuf,
        #[arg(long)]
        classes: Option<String>,
        #[arg(long)]
        class_field: Option<String>,
        #[arg(long)]
        space_field: Option<String>,
    },
    /// Print the configuration (every threshold, as TOML) of a preset.
    Config {
        #[arg(long, value_enum, default_value_t = PresetArg::Default)]
        preset: PresetArg,
    },
}

#[derive(Clone, Copy, ValueEnum)]
enum PresetArg {
    Default,
    Thesis,
}

impl From<PresetArg> for Preset {
    fn from(p: PresetArg) -> Preset {
        match p {
            PresetArg::Default => Preset::Default,
            PresetArg::Thesis => Preset::Thesis,
        }
    }
}

#[derive(Args)]
struct ReconstructArgs {
    /// One cloud carrying class and space per point.
    #[arg(long, conflicts_with_all = ["semantic", "spaces"])]
    cloud: Option<PathBuf>,
    /// The semantic cloud (x y z class).
    #[arg(long, requires = "spaces")]
    semantic: Option<PathBuf>,
    /// The space-wise floor or ceiling cloud (x y z space).
    #[arg(long, requires = "semantic")]
    spaces: Option<PathBuf>,
    /// Adjacency matrix (CSV like thesis Table 3.3, or JSON pairs); derived when absent.
    #[arg(long)]
    adjacency: Option<PathBuf>,
    /// Output folder for model.json and plan.svg.
    #[arg(long)]
    out: PathBuf,
    /// Parameter set: default (measures) or thesis (Table 4.2 exactly).
    #[arg(long, value_enum, default_value_t = PresetArg::Default)]
    preset: PresetArg,
    /// A TOML file of parameters (see `spacewise config`), applied over the preset.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Set one parameter, e.g. --set refine.cell=1.5 (repeatable).
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
    set: Vec<String>,
    /// Class codes, e.g. wall=3,floor=1,ceiling=0,clutter=2 (the thesis's codes by default).
    #[arg(long)]
    classes: Option<String>,
    /// Column layout of text clouds, e.g. x,y,z,r,g,b,class.
    #[arg(long)]
    columns: Option<String>,
    /// Name of the class field (PLY property or text column).
    #[arg(long)]
    class_field: Option<String>,
    /// Name of the space field (PLY property or text column).
    #[arg(long)]
    space_field: Option<String>,
    /// Placement step d1 (m).
    #[arg(long)]
    d1: Option<f64>,
    /// Placement step d2 (m).
    #[arg(long)]
    d2: Option<f64>,
    /// Allowable reliability ratio (0..1).
    #[arg(long)]
    reliability: Option<f64>,
    /// Common edge tolerance (m).
    #[arg(long)]
    edge_tolerance: Option<f64>,
    /// Refinement cell size (m).
    #[arg(long)]
    refine_cell: Option<f64>,
    /// Name of the projected CRS written into the IFC of georeferenced models.
    #[arg(long, default_value = "EPSG:25832")]
    crs: String,
    /// Keep at most about this many points of a LAS/LAZ or binary PLY file while reading it
    /// (every k-th point), so that huge clouds stay in bounded memory.
    #[arg(long, default_value_t = 25_000_000)]
    max_points: usize,
    /// E57: make each scan (scanner position) a space.
    #[arg(long)]
    space_from_scan: bool,
    /// A reference model.json: report.html then shows the accuracy and each wall's misfit.
    #[arg(long, value_name = "FILE")]
    reference: Option<PathBuf>,
}

#[derive(Args)]
struct SynthArgs {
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
    /// Cloud formats to write: txt (semantic.txt, spaces.txt, cloud.txt), ply, las, laz, pcd, e57, s3dis.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "txt,ply,las,laz,pcd,e57,s3dis"
    )]
    formats: Vec<String>,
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

/// Runs the command line; returns the exit code.
pub fn run() -> i32 {
    let cli = Cli::parse();
    let level = match cli.verbose {
        0 => "error",
        1 => "info",
        _ => "debug",
    };
    let filter = tracing_subscriber::EnvFilter::try_from_env("SPACEWISE_LOG")
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new(level));
    tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .with_target(false)
        .init();
    let verbose = cli.verbose > 0;
    let r = match cli.command {
        Command::Demo { out, seed } => demo(&out, seed, verbose),
        Command::Reconstruct(a) => reconstruct_cmd(&a, verbose).map(|_| ()),
        Command::Synth(a) => synth_cmd(&a),
        Command::Eval {
            reference,
            model,
            json,
            report,
        } => eval_cmd(&reference, &model, json, report.as_deref()),
        Command::Benchmark {
            out,
            count,
            first_seed,
            points,
            preset,
        } => benchmark(&out, count, first_seed, points, preset.into()),
        Command::Export {
            model,
            ifc,
            glb,
            svg,
            crs,
        } => export_cmd(&model, ifc.as_deref(), glb.as_deref(), svg.as_deref(), &crs),
        Command::Info {
            file,
            classes,
            class_field,
            space_field,
        } => info_cmd(&file, classes.as_deref(), class_field, space_field),
        Command::Config { preset } => {
            print!("{}", Config::preset(preset.into()).to_toml());
            Ok(())
        }
    };
    match r {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("error: {e}");
            for c in e.chain().skip(1) {
                eprintln!("  caused by: {c}");
            }
            1
        }
    }
}

fn write_file(
    path: &Path,
    f: impl FnOnce(&mut dyn std::io::Write) -> std::io::Result<()>,
) -> Result<()> {
    spacewise_export::atomic::write(path, f)
        .with_context(|| format!("cannot write {}", path.display()))
}

fn read_cloud(path: &Path, opts: &ReadOptions, classes: &ClassMap) -> Result<PointCloud> {
    let bar = indicatif::ProgressBar::new_spinner();
    bar.set_message(format!("reading {}", path.display()));
    bar.enable_steady_tick(std::time::Duration::from_millis(200));
    let mut cloud = PointCloud::default();
    let r = spacewise_cloud::read_path(path, opts, classes, &mut cloud);
    bar.finish_and_clear();
    r?;
    tracing::info!("read {} points from {}", cloud.len(), path.display());
    Ok(cloud)
}

/// How input files are read, from the `[input]` section of a config file; flags win.
#[derive(Default)]
struct InputSettings {
    classes: Option<String>,
    columns: Option<String>,
    class_field: Option<String>,
    space_field: Option<String>,
}

fn build_config(a: &ReconstructArgs) -> Result<(Config, InputSettings)> {
    let mut cfg = Config::preset(a.preset.into());
    let mut input = InputSettings::default();
    if let Some(p) = &a.config {
        let text =
            std::fs::read_to_string(p).with_context(|| format!("cannot read {}", p.display()))?;
        let doc: toml::Table =
            toml::from_str(&text).map_err(|e| anyhow::anyhow!("{}: {e}", p.display()))?;
        for (section, v) in doc {
            let Some(t) = v.as_table() else {
                bail!("{}: {section} is not a [section]", p.display())
            };
            if section == "input" {
                for (k, val) in t {
                    let text = val.as_str().map(str::to_string).ok_or_else(|| {
                        anyhow::anyhow!("{}: input.{k} must be a string", p.display())
                    })?;
                    match k.as_str() {
                        "classes" => input.classes = Some(text),
                        "columns" => input.columns = Some(text),
                        "class_field" => input.class_field = Some(text),
                        "space_field" => input.space_field = Some(text),
                        _ => bail!("{}: [input] has no key {k:?} (classes, columns, class_field, space_field)", p.display()),
                    }
                }
                continue;
            }
            for (k, val) in t {
                cfg.set(&format!("{section}.{k}={val}"))
                    .map_err(|e| anyhow::anyhow!("{}: {e}", p.display()))?;
            }
        }
    }
    for (v, key) in [
        (a.d1, "placement.d1"),
        (a.d2, "placement.d2"),
        (a.reliability, "placement.reliability"),
        (a.edge_tolerance, "merge.edge_tolerance"),
        (a.refine_cell, "refine.cell"),
    ] {
        if let Some(v) = v {
            cfg.set(&format!("{key}={v}")).map_err(anyhow::Error::msg)?;
        }
    }
    for s in &a.set {
        cfg.set(s).map_err(anyhow::Error::msg)?;
    }
    for (flag, setting) in [
        (&a.classes, &mut input.classes),
        (&a.columns, &mut input.columns),
        (&a.class_field, &mut input.class_field),
        (&a.space_field, &mut input.space_field),
    ] {
        if flag.is_some() {
            *setting = flag.clone();
        }
    }
    cfg.validate().map_err(anyhow::Error::msg)?;
    Ok((cfg, input))
}

fn reconstruct_cmd(a: &ReconstructArgs, verbose: bool) -> Result<Model> {
    let (cfg, input) = build_config(a)?;
    let classes = match &input.classes {
        Some(s) => ClassMap::parse(s).map_err(|e| anyhow::anyhow!("class map: {e}"))?,
        None => ClassMap::thesis(),
    };
    let t0 = Instant::now();
    let opts = |role| ReadOptions {
        role,
        max_points: Some(a.max_points),
        space_from_scan: a.space_from_scan,
        columns: input.columns.clone(),
        class_field: input.class_field.clone(),
        space_field: input.space_field.clone(),
    };
    let (semantic, spaces) = match (&a.cloud, &a.semantic, &a.spaces) {
        (Some(c), _, _) => (read_cloud(c, &opts(Role::Combined), &classes)?, None),
        (None, Some(s), Some(p)) => {
            let sem = read_cloud(s, &opts(Role::Semantic), &classes)?;
            let mut so = opts(Role::Spaces);
            so.columns = None;
            (sem, Some(read_cloud(p, &so, &classes)?))
        }
        _ => bail!("give --cloud FILE, or --semantic FILE and --spaces FILE"),
    };
    let adj = match &a.adjacency {
        Some(p) => Some(adjacency::read_path(p)?),
        None => None,
    };
    let read_s = t0.elapsed().as_secs_f64();
    let points = semantic.len() + spaces.as_ref().map_or(0, |s| s.len());
    // A bar over the stages for large inputs (hidden when stderr is not a terminal).
    let bar = if points > 1_000_000 {
        indicatif::ProgressBar::new(spacewise_pipeline::STAGES.len() as u64)
    } else {
        indicatif::ProgressBar::hidden()
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} stages, last: {msg}")
            .unwrap(),
    );
    let out = spacewise_pipeline::reconstruct_with(
        &Input {
            semantic: &semantic,
            spaces: spaces.as_ref(),
            adjacency: adj.as_ref(),
        },
        &cfg,
        &mut |stage| {
            bar.set_message(stage);
            bar.inc(1);
        },
    )
    .context("reconstruction failed")?;
    bar.finish_and_clear();
    std::fs::create_dir_all(&a.out)
        .with_context(|| format!("cannot create {}", a.out.display()))?;
    // Every output is written from the model as model.json holds it (rounded to 0.1 mm), so
    // that they agree to the digit.
    let json = out.model.to_json();
    let model = Model::from_json(&json).context("the model does not read back")?;
    write_file(&a.out.join("model.json"), |w| w.write_all(json.as_bytes()))?;
    let svg = spacewise_export::svg::plan(&model, Some(&semantic), 40_000);
    write_file(&a.out.join("plan.svg"), |w| w.write_all(svg.as_bytes()))?;
    write_ifc(&model, &a.out.join("model.ifc"), &a.crs)?;
    let glb = spacewise_export::glb::write(&model);
    write_file(&a.out.join("model.glb"), |w| w.write_all(&glb))?;
    let d = &out.diagnostics;
    write_report(a, &model, &semantic, d, read_s)?;
    if verbose {
        eprintln!("Table 3.4: rooms' initial characteristics");
        eprintln!(
            "{:>10} {:>8} {:>8} {:>28} {:>10} {:>9}",
            "room", "width", "length", "bottom left (x, y)", "adjacent", "points"
        );
        for r in &d.characteristics {
            eprintln!(
                "{:>10} {:>8.2} {:>8.2} {:>28} {:>10} {:>9}",
                r.label.to_string(),
                r.width,
                r.length,
                format!("({:.2}, {:.2})", r.bottom_left[0], r.bottom_left[1]),
                r.neighbours,
                r.points
            );
        }
    }
    let interior = model
        .walls
        .iter()
        .filter(|w| w.kind == spacewise_model::WallKind::Interior)
        .count();
    println!(
        "spacewise: {} spaces, {} walls ({} interior, {} exterior) from {} points in {:.2} s (reading {:.2} s)",
        model.spaces.len(),
        model.walls.len(),
        interior,
        model.walls.len() - interior,
        points,
        t0.elapsed().as_secs_f64(),
        read_s
    );
    for s in &d.stages {
        println!("  {:<16} {:>8.1} ms  {}", s.name, s.seconds * 1e3, s.note);
    }
    for w in &d.warnings {
        println!("  warning: {w}");
    }
    println!(
        "  wrote {}/{{model.json,plan.svg,model.ifc,model.glb,report.html}}",
        a.out.display()
    );
    Ok(model)
}

/// The input files' names, as a report's title (not the output folder's: two runs on one
/// input give the same report).
fn title_of(inputs: &[&Option<PathBuf>]) -> String {
    let names: Vec<String> = inputs
        .iter()
        .filter_map(|p| p.as_ref()?.file_name())
        .map(|n| n.to_string_lossy().into_owned())
        .collect();
    names.join(" + ")
}

/// `report.html` beside the other outputs: the model over the thinned points, the warnings,
/// the stage timings and, with `--reference`, the accuracy.
fn write_report(
    a: &ReconstructArgs,
    model: &Model,
    cloud: &PointCloud,
    d: &spacewise_pipeline::Diagnostics,
    read_s: f64,
) -> Result<()> {
    let t = Instant::now();
    let path = a.out.join("report.html");
    let reference = a.reference.as_deref().map(read_model).transpose()?;
    let scores = reference
        .as_ref()
        .map(|r| spacewise_eval::evaluate(r, model, &Default::default()));
    let title = title_of(&[&a.cloud, &a.semantic, &a.spaces]);
    let mut input = spacewise_report::ReportInput::new(&title, model);
    input.points = spacewise_report::Points::thinned(cloud, spacewise_report::DEFAULT_MAX_POINTS);
    input.warnings = d.warnings.clone();
    input.stages = std::iter::once(spacewise_report::Stage {
        name: "read".into(),
        seconds: read_s,
        note: "input files".into(),
    })
    .chain(d.stages.iter().map(|s| spacewise_report::Stage {
        name: s.name.into(),
        seconds: s.seconds,
        note: s.note.clone(),
    }))
    .collect();
    if let (Some(model), Some(scores)) = (&reference, &scores) {
        input.reference = Some(spacewise_report::Reference { model, scores });
    }
    let html = spacewise_report::html(&input);
    write_file(&path, |w| w.write_all(html.as_bytes()))?;
    tracing::info!(
        "wrote {} ({} bytes) in {:.1} ms",
        path.display(),
        html.len(),
        t.elapsed().as_secs_f64() * 1e3
    );
    Ok(())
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
            bail!("--offset takes X,Y,Z (three numbers), not {v:?}")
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
    Ok(o)
}

/// Writes a generated building in every format the readers take, with its adjacency and reference.
fn write_building(b: &spacewise_synth::Building, out: &Path, formats: &[String]) -> Result<()> {
    for f in formats {
        if !["txt", "ply", "las", "laz", "pcd", "e57", "s3dis"].contains(&f.as_str()) {
            bail!("--formats: unknown format {f:?} (txt, ply, las, laz, pcd, e57, s3dis)");
        }
    }
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let classes = ClassMap::thesis();
    let want = |f: &str| formats.iter().any(|x| x == f);
    if want("txt") {
        for (name, layout) in [
            ("semantic.txt", WriteLayout::Semantic),
            ("spaces.txt", WriteLayout::Spaces),
            ("cloud.txt", WriteLayout::Combined),
        ] {
            write_file(&out.join(name), |w| {
                spacewise_cloud::text::write(w, &b.cloud, &classes, layout)
            })?;
        }
    }
    if want("ply") {
        write_file(&out.join("cloud.ply"), |w| {
            spacewise_cloud::ply::write(w, &b.cloud, &classes)
        })?;
    }
    for (f, compress) in [("las", false), ("laz", true)] {
        if want(f) {
            write_file(&out.join(format!("cloud.{f}")), |w| {
                spacewise_cloud::las::write(w, &b.cloud, &classes, compress)
            })?;
        }
    }
    if want("pcd") {
        write_file(&out.join("cloud.pcd"), |w| {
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
        write_file(&out.join("cloud.e57"), |w| {
            spacewise_cloud::e57::write(w, &b.cloud, &classes, &b.seen_from, &names)
        })?;
    }
    if want("s3dis") {
        write_s3dis(b, &out.join("s3dis").join("Area_1"))?;
    }
    write_file(&out.join("adjacency.csv"), |w| {
        adjacency::write_csv(w, &b.adjacency, |l| format!("Room {l}"))
    })?;
    write_file(&out.join("reference.json"), |w| {
        w.write_all(b.reference.to_json().as_bytes())
    })?;
    let svg = spacewise_export::svg::plan(&b.reference, Some(&b.cloud), 40_000);
    write_file(&out.join("reference.svg"), |w| w.write_all(svg.as_bytes()))?;
    Ok(())
}

/// The S3DIS layout: `<room>/Annotations/<class>_1.txt` (`x y z r g b`), each point in the room
/// whose station saw it.
fn write_s3dis(b: &spacewise_synth::Building, area: &Path) -> Result<()> {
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
        std::fs::create_dir_all(&dir)
            .with_context(|| format!("cannot create {}", dir.display()))?;
        write_file(&dir.join(format!("{class}_1.txt")), |w| {
            w.write_all(text.as_bytes())
        })?;
    }
    Ok(())
}

fn synth_cmd(a: &SynthArgs) -> Result<()> {
    let t = Instant::now();
    let b = spacewise_synth::generate(&synth_options(a)?);
    let gen = t.elapsed().as_secs_f64();
    write_building(&b, &a.out, &a.formats)?;
    println!(
        "spacewise synth: {} points, {} spaces, {} walls, {} openings in {:.2} s; wrote {} ({}, adjacency.csv, reference.json)",
        b.cloud.len(),
        b.reference.spaces.len(),
        b.reference.walls.len(),
        b.reference.openings.len(),
        gen,
        a.out.display(),
        a.formats.join(", ")
    );
    Ok(())
}

fn write_ifc(model: &Model, path: &Path, crs: &str) -> Result<()> {
    let opts = spacewise_export::ifc::IfcOptions {
        crs_name: crs.to_string(),
        file_name: path
            .file_name()
            .map(|n| n.to_string_lossy().to_string())
            .unwrap_or_default(),
        ..Default::default()
    };
    let text = spacewise_export::ifc::write(model, &opts);
    write_file(path, |w| w.write_all(text.as_bytes()))
}

fn export_cmd(
    model: &Path,
    ifc: Option<&Path>,
    glb: Option<&Path>,
    svg: Option<&Path>,
    crs: &str,
) -> Result<()> {
    let m = read_model(model)?;
    if ifc.is_none() && glb.is_none() && svg.is_none() {
        bail!("nothing to export: give --ifc FILE, --glb FILE and/or --svg FILE");
    }
    if let Some(svg) = svg {
        let text = spacewise_export::svg::plan(&m, None, 0);
        write_file(svg, |w| w.write_all(text.as_bytes()))?;
        println!("wrote {}", svg.display());
    }
    if let Some(ifc) = ifc {
        write_ifc(&m, ifc, crs)?;
        println!("wrote {}", ifc.display());
    }
    if let Some(glb) = glb {
        let bytes = spacewise_export::glb::write(&m);
        write_file(glb, |w| w.write_all(&bytes))?;
        println!("wrote {}", glb.display());
    }
    Ok(())
}

fn info_cmd(
    file: &Path,
    classes: Option<&str>,
    class_field: Option<String>,
    space_field: Option<String>,
) -> Result<()> {
    let classes = match classes {
        Some(s) => ClassMap::parse(s).map_err(|e| anyhow::anyhow!("class map: {e}"))?,
        None => ClassMap::thesis(),
    };
    let t = Instant::now();
    // Read as a semantic cloud, taking a space field when there is one.
    let opts = ReadOptions {
        max_points: Some(25_000_000),
        space_from_scan: false,
        role: Role::Semantic,
        columns: None,
        class_field,
        space_field,
    };
    let c = read_cloud(file, &opts, &classes)?;
    let secs = t.elapsed().as_secs_f64();
    println!(
        "{}: {} points read in {:.2} s",
        file.display(),
        c.len(),
        secs
    );
    if let Some([lo, hi]) = c.bounds() {
        println!(
            "  bounds x {:.3} .. {:.3}  y {:.3} .. {:.3}  z {:.3} .. {:.3}",
            lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]
        );
    }
    println!("  classes:");
    for (k, n) in c.class_histogram() {
        println!("    {:<8} {n}", k.name());
    }
    if !c.unknown_codes.is_empty() {
        println!("  codes not in the class map: {:?}", c.unknown_codes);
    }
    let spaces = c.space_histogram();
    println!("  spaces: {}", spaces.len());
    for (k, n) in spaces {
        println!("    {:<12} {n}", c.labels.get(k).to_string());
    }
    Ok(())
}

fn read_model(p: &Path) -> Result<Model> {
    let text =
        std::fs::read_to_string(p).with_context(|| format!("cannot read {}", p.display()))?;
    Model::from_json(&text).with_context(|| format!("{} is not a spacewise model", p.display()))
}

fn eval_cmd(
    reference_path: &Path,
    model_path: &Path,
    json: bool,
    report: Option<&Path>,
) -> Result<()> {
    let (reference, model) = (read_model(reference_path)?, read_model(model_path)?);
    let r = spacewise_eval::evaluate(&reference, &model, &Default::default());
    if let Some(path) = report {
        let title = format!(
            "{} against {}",
            title_of(&[&Some(model_path.to_path_buf())]),
            title_of(&[&Some(reference_path.to_path_buf())])
        );
        let mut input = spacewise_report::ReportInput::new(&title, &model);
        input.reference = Some(spacewise_report::Reference {
            model: &reference,
            scores: &r,
        });
        let html = spacewise_report::html(&input);
        write_file(path, |w| w.write_all(html.as_bytes()))?;
    }
    if json {
        println!("{}", serde_json::to_string_pretty(&r)?);
    } else {
        print!("{}", r.table());
    }
    Ok(())
}

fn demo(out: &Path, seed: u64, verbose: bool) -> Result<()> {
    let input = out.join("input");
    let b = spacewise_synth::generate(&SynthOptions::for_difficulty(seed, Difficulty::Medium));
    write_building(&b, &input, &["txt".into(), "ply".into()])?;
    println!(
        "sample building (seed {seed}): {} points, {} rooms, written to {}",
        b.cloud.len(),
        b.reference.spaces.len(),
        input.display()
    );
    let args = ReconstructArgs {
        cloud: None,
        semantic: Some(input.join("semantic.txt")),
        spaces: Some(input.join("spaces.txt")),
        adjacency: Some(input.join("adjacency.csv")),
        out: out.to_path_buf(),
        preset: PresetArg::Default,
        config: None,
        set: vec![],
        classes: None,
        columns: None,
        class_field: None,
        space_field: None,
        d1: None,
        d2: None,
        reliability: None,
        edge_tolerance: None,
        refine_cell: None,
        crs: "EPSG:25832".into(),
        max_points: 25_000_000,
        space_from_scan: false,
        reference: Some(input.join("reference.json")),
    };
    let model = reconstruct_cmd(&args, verbose)?;
    let r = spacewise_eval::evaluate(&b.reference, &model, &Default::default());
    write_file(&out.join("accuracy.json"), |w| {
        w.write_all(serde_json::to_string_pretty(&r).unwrap().as_bytes())
    })?;
    println!(
        "accuracy against the generator's reference ({}):",
        out.join("accuracy.json").display()
    );
    print!("{}", r.table());
    Ok(())
}

fn benchmark(
    out: &Path,
    count: usize,
    first_seed: u64,
    points: usize,
    preset: Preset,
) -> Result<()> {
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let cfg = Config::preset(preset);
    let bar = indicatif::ProgressBar::new(count as u64);
    let mut rows = Vec::new();
    for k in 0..count {
        let d = match k * 3 / count.max(1) {
            0 => Difficulty::Easy,
            1 => Difficulty::Medium,
            _ => Difficulty::Hard,
        };
        let seed = first_seed + k as u64;
        let mut o = SynthOptions::for_difficulty(seed, d);
        o.points = points;
        let b = spacewise_synth::generate(&o);
        let t = Instant::now();
        let rec = spacewise_pipeline::reconstruct(
            &Input {
                semantic: &b.cloud,
                spaces: None,
                adjacency: Some(&b.adjacency),
            },
            &cfg,
        )
        .with_context(|| format!("building {seed} ({d:?})"))?;
        let secs = t.elapsed().as_secs_f64();
        let r = spacewise_eval::evaluate(&b.reference, &rec.model, &Default::default());
        let dir = out.join(format!("b{seed}"));
        std::fs::create_dir_all(&dir)?;
        write_file(&dir.join("model.json"), |w| {
            w.write_all(rec.model.to_json().as_bytes())
        })?;
        write_file(&dir.join("reference.json"), |w| {
            w.write_all(b.reference.to_json().as_bytes())
        })?;
        rows.push((
            seed,
            d,
            b.cloud.len(),
            b.reference.spaces.len(),
            o.rotation_deg,
            o.offset[0] != 0.0,
            secs,
            r,
        ));
        bar.inc(1);
    }
    bar.finish_and_clear();
    let mut md = String::new();
    md.push_str("| building | difficulty | points | rooms | rotation | georef | δ length (m) | δ thickness (m) | δ height (m) | walls matched | completeness 10 cm | correctness 10 cm | room IoU | time (s) |\n");
    md.push_str("|---|---|---:|---:|---:|:-:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    let n = rows.len().max(1) as f64;
    let mut avg = [0.0; 7];
    for (seed, d, pts, rooms, rot, geo, secs, r) in &rows {
        md.push_str(&format!(
            "| b{seed} | {d:?} | {pts} | {rooms} | {rot:.1}° | {} | {:.3} | {:.3} | {:.3} | {}/{} | {:.3} | {:.3} | {:.3} | {secs:.3} |\n",
            if *geo { "yes" } else { "no" },
            r.length_error, r.thickness_error, r.height_error, r.walls_matched, r.walls_reference, r.completeness_10cm, r.correctness_10cm, r.room_iou_mean
        ));
        for (k, v) in [
            r.length_error,
            r.thickness_error,
            r.height_error,
            r.completeness_10cm,
            r.correctness_10cm,
            r.room_iou_mean,
            *secs,
        ]
        .iter()
        .enumerate()
        {
            avg[k] += v / n;
        }
    }
    md.push_str(&format!(
        "| **average** | | | | | | **{:.3}** | **{:.3}** | **{:.3}** | | **{:.3}** | **{:.3}** | **{:.3}** | **{:.3}** |\n",
        avg[0], avg[1], avg[2], avg[3], avg[4], avg[5], avg[6]
    ));
    md.push_str("| thesis Table 4.3 average | | | | | | 0.13 | 0.08 | 0.07 | | | | | 10–22 |\n");
    md.push('\n');
    md.push_str(&openings_table(
        &rows.iter().map(|r| (r.0, r.1, &r.7)).collect::<Vec<_>>(),
    ));
    write_file(&out.join("benchmark.md"), |w| w.write_all(md.as_bytes()))?;
    print!("{md}");
    Ok(())
}

/// Doors and windows per building and per difficulty (pooled: matched over found and over
/// reference openings; errors over the matched ones).
fn openings_table(rows: &[(u64, Difficulty, &spacewise_eval::Report)]) -> String {
    let mut md = String::new();
    md.push_str("| building | difficulty | openings | found | matched | precision | recall | F1 | δ width (m) | δ height (m) | δ sill (m) |\n");
    md.push_str("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    let opt = |v: Option<f64>| v.map_or("–".to_string(), |v| format!("{v:.3}"));
    let mut line = |name: String, d: String, rs: &[&spacewise_eval::Report], bold: bool| {
        let (nr, nm, tp): (usize, usize, usize) = rs.iter().fold((0, 0, 0), |a, r| {
            (
                a.0 + r.openings_reference,
                a.1 + r.openings_model,
                a.2 + r.openings_matched,
            )
        });
        let p = (nm > 0).then(|| tp as f64 / nm as f64);
        let rc = (nr > 0).then(|| tp as f64 / nr as f64);
        let f1 = match (p, rc) {
            (Some(p), Some(r)) if p + r > 0.0 => Some(2.0 * p * r / (p + r)),
            _ => None,
        };
        let err = |f: fn(&spacewise_eval::OpeningMatch) -> f64| {
            let m: Vec<f64> = rs
                .iter()
                .flat_map(|r| r.openings.iter())
                .filter(|o| o.model.is_some())
                .map(f)
                .collect();
            (!m.is_empty()).then(|| m.iter().sum::<f64>() / m.len() as f64)
        };
        let b = |s: String| if bold { format!("**{s}**") } else { s };
        md.push_str(&format!(
            "| {name} | {d} | {nr} | {nm} | {tp} | {} | {} | {} | {} | {} | {} |\n",
            b(opt(p)),
            b(opt(rc)),
            b(opt(f1)),
            b(opt(err(|o| o.width_error))),
            b(opt(err(|o| o.height_error))),
            b(opt(err(|o| o.sill_error))),
        ));
    };
    for (seed, d, r) in rows {
        line(format!("b{seed}"), format!("{d:?}"), &[*r], false);
    }
    for d in [Difficulty::Easy, Difficulty::Medium, Difficulty::Hard] {
        let rs: Vec<&spacewise_eval::Report> =
            rows.iter().filter(|r| r.1 == d).map(|r| r.2).collect();
        if !rs.is_empty() {
            line(format!("**{d:?}**"), String::new(), &rs, true);
        }
    }
    let all: Vec<&spacewise_eval::Report> = rows.iter().map(|r| r.2).collect();
    line("**all**".into(), String::new(), &all, true);
    md
}
