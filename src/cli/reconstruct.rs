//! `spacewise reconstruct`: read a segmented cloud (one combined file, or the thesis's semantic
//! and space-wise pair), run the pipeline, write `model.json`, `plan.svg`, `model.ifc`,
//! `model.glb` and `report.html`, and report the stages.

use super::input::{class_map, read_cloud, read_cloud_fed, read_model_or_ifc};
use super::output::{self, WriteArgs};
use super::preset::PresetArg;
use super::print::{errln, outln};
use super::segment::{read_raw, stage_bar, storeys_of, RawArgs};
use anyhow::{bail, Context, Result};
use clap::Args;
use spacewise_cloud::{adjacency, ReadOptions, Role};
use spacewise_export::outputs::OutputDir;
use spacewise_model::Model;
use spacewise_pipeline::prescan::Prescan;
use spacewise_pipeline::{Config, Input, PipelineError};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The arguments of `spacewise reconstruct`.
#[derive(Args)]
pub struct ReconstructArgs {
    /// One cloud carrying class and space per point; or an unlabelled scan, which is segmented
    /// first (see `spacewise segment`). Repeat it (or give a folder) for one scan per file.
    #[arg(long, conflicts_with_all = ["semantic", "spaces"])]
    pub cloud: Vec<PathBuf>,
    /// Segment the cloud even when it has classes and spaces (they are replaced).
    #[arg(long, conflicts_with_all = ["semantic", "spaces"])]
    pub segment: bool,
    #[command(flatten)]
    pub raw: RawArgs,
    /// The semantic cloud (x y z class).
    #[arg(long, requires = "spaces")]
    pub semantic: Option<PathBuf>,
    /// The space-wise floor or ceiling cloud (x y z space).
    #[arg(long, requires = "semantic")]
    pub spaces: Option<PathBuf>,
    /// Adjacency matrix (CSV like thesis Table 3.3, or JSON pairs); derived when absent.
    #[arg(long)]
    pub adjacency: Option<PathBuf>,
    /// Output folder for model.json and plan.svg.
    #[arg(long)]
    pub out: PathBuf,
    /// Parameter set: default (measures) or thesis (Table 4.2 exactly).
    #[arg(long, value_enum, default_value_t = PresetArg::Default)]
    pub preset: PresetArg,
    #[command(flatten)]
    pub params: ParamArgs,
    /// Class codes, e.g. wall=3,floor=1,ceiling=0,clutter=2 (the thesis's codes by default).
    #[arg(long)]
    pub classes: Option<String>,
    /// Column layout of text clouds, e.g. x,y,z,r,g,b,class.
    #[arg(long)]
    pub columns: Option<String>,
    /// Name of the class field (PLY property or text column).
    #[arg(long)]
    pub class_field: Option<String>,
    /// Name of the space field (PLY property or text column).
    #[arg(long)]
    pub space_field: Option<String>,
    /// Placement step d1 (m).
    #[arg(long)]
    pub d1: Option<f64>,
    /// Placement step d2 (m).
    #[arg(long)]
    pub d2: Option<f64>,
    /// Allowable reliability ratio (0..1).
    #[arg(long)]
    pub reliability: Option<f64>,
    /// Common edge tolerance (m).
    #[arg(long)]
    pub edge_tolerance: Option<f64>,
    /// Refinement cell size (m).
    #[arg(long)]
    pub refine_cell: Option<f64>,
    /// Name of the projected CRS written into the IFC of georeferenced models.
    #[arg(long, default_value = "EPSG:25832")]
    pub crs: String,
    /// Keep at most about this many points of a LAS/LAZ or binary PLY file while reading it
    /// (every k-th point), so that huge clouds stay in bounded memory.
    #[arg(long, default_value_t = 25_000_000)]
    pub max_points: usize,
    /// E57: make each scan (scanner position) a space.
    #[arg(long)]
    pub space_from_scan: bool,
    /// A reference model.json (or a design's IFC): report.html then shows the accuracy and
    /// each wall's misfit.
    #[arg(long, value_name = "FILE")]
    pub reference: Option<PathBuf>,
    /// Regularise the model: wall types, square corners, one wall across rooms, within the
    /// `[regularise]` tolerances (`regularise.enabled = true`).
    #[arg(long)]
    pub regularise: bool,
    #[command(flatten)]
    pub write: WriteArgs,
}

/// The parameters' flags of `reconstruct` and `segment`.
#[derive(Args, Default)]
pub struct ParamArgs {
    /// A TOML file of parameters (see `spacewise config`), applied over the preset.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Set one parameter, e.g. --set refine.cell=1.5 or --set segment.door_width=0.9
    /// (repeatable).
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
    pub set: Vec<String>,
}

/// How input files are read, from the `[input]` section of a config file; flags win.
#[derive(Default)]
pub struct InputSettings {
    classes: Option<String>,
    columns: Option<String>,
    class_field: Option<String>,
    space_field: Option<String>,
}

fn build_config(a: &ReconstructArgs) -> Result<(Config, InputSettings)> {
    let flags = [
        (a.d1, "placement.d1"),
        (a.d2, "placement.d2"),
        (a.reliability, "placement.reliability"),
        (a.edge_tolerance, "merge.edge_tolerance"),
        (a.refine_cell, "refine.cell"),
    ];
    let (mut cfg, mut input) = config_from(a.preset.into(), &a.params, &flags)?;
    cfg.regularise.enabled |= a.regularise;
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
    Ok((cfg, input))
}

/// The configuration of a preset, a TOML file over it (its `[input]` section returned apart),
/// then the flags (`(value, "section.key")`) and `--set`s, validated.
pub fn config_from(
    preset: spacewise_pipeline::Preset,
    params: &ParamArgs,
    flags: &[(Option<f64>, &str)],
) -> Result<(Config, InputSettings)> {
    let mut cfg = Config::preset(preset);
    let mut input = InputSettings::default();
    if let Some(p) = &params.config {
        let text =
            std::fs::read_to_string(p).with_context(|| format!("cannot read {}", p.display()))?;
        let doc: toml::Table = toml::from_str(&text).map_err(|e| toml_error(p, &text, &e))?;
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
                        _ => bail!("{}: [input] has no key \"{k}\" (classes, columns, class_field, space_field)", p.display()),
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
    for &(v, key) in flags {
        if let Some(v) = v {
            cfg.set(&format!("{key}={v}")).map_err(anyhow::Error::msg)?;
        }
    }
    for s in &params.set {
        cfg.set(s).map_err(anyhow::Error::msg)?;
    }
    cfg.validate().map_err(anyhow::Error::msg)?;
    Ok((cfg, input))
}

/// A TOML syntax error as `FILE:LINE: message` on one line (the library's message spans
/// several, with a drawing of the line).
fn toml_error(p: &Path, text: &str, e: &toml::de::Error) -> anyhow::Error {
    match e.span() {
        Some(span) => {
            let end = span.start.min(text.len());
            let line = 1 + text.as_bytes()[..end]
                .iter()
                .filter(|&&b| b == b'\n')
                .count();
            anyhow::anyhow!("{}:{line}: {}", p.display(), e.message().trim())
        }
        None => anyhow::anyhow!("{}: {}", p.display(), e.message().trim()),
    }
}

/// The input file a pipeline error comes from: the wall points are the semantic cloud's, the
/// space labels the space-wise cloud's (or, for both, the one `--cloud`).
fn failed_input<'a>(
    e: &PipelineError,
    a: &'a ReconstructArgs,
    semantic_empty: bool,
) -> Option<&'a Path> {
    let semantic = a
        .cloud
        .first()
        .map(PathBuf::as_path)
        .or(a.semantic.as_deref());
    let spaces = a
        .cloud
        .first()
        .map(PathBuf::as_path)
        .or(a.spaces.as_deref());
    match e {
        PipelineError::NoWalls => semantic,
        PipelineError::Empty(_) if semantic_empty => semantic,
        PipelineError::Empty(_) | PipelineError::NoRooms { .. } => spaces,
        PipelineError::Segment(_) => semantic,
        _ => None,
    }
}

/// The files `reconstruct` writes into `--out`: the set it replaces.
pub const FILES: [&str; 5] = [
    "model.json",
    "plan.svg",
    "model.ifc",
    "model.glb",
    "report.html",
];

/// Runs `spacewise reconstruct`: the folder is locked and checked first, the files are written
/// into it as one unit once the model is made, and the report is printed after.
pub fn run(a: &ReconstructArgs, verbose: bool) -> Result<()> {
    let tx = output::begin(&a.out, Box::new(|n| FILES.contains(&n)), &a.write)?;
    let mut r = reconstruct(a)?;
    let repairs = r.write(&tx, a)?;
    tx.commit()?;
    r.report(&a.out, &repairs, verbose)
}

/// The input files' names, as a report's title (not the output folder's: two runs on one
/// input give the same report).
pub fn title_of(inputs: &[Option<&PathBuf>]) -> String {
    let names: Vec<String> = inputs
        .iter()
        .filter_map(|p| p.as_ref()?.file_name())
        .map(|n| n.to_string_lossy().into_owned())
        .collect();
    names.join(" + ")
}

/// What a reconstruction made, and what its report needs.
pub struct Reconstruction {
    pub model: Model,
    pub diagnostics: spacewise_pipeline::Diagnostics,
    /// What the segmentation of an unlabelled cloud found (`None`: the cloud was labelled).
    pub segmented: Option<String>,
    /// The semantic (or combined) cloud, drawn in the plan.
    pub semantic: spacewise_cloud::PointCloud,
    /// The report's thinned points of `semantic`, when they were taken while the pipeline ran.
    report_points: Option<spacewise_report::Points>,
    /// What `spacewise check` finds doubtful in the model against its cloud (a raw cloud's
    /// floor found by the check itself, not by the segmentation's classes).
    pub doubts: spacewise_eval::check::Doubts,
    points: usize,
    /// Seconds from before reading the inputs to the pipeline's model, before any file is
    /// written: reading, the class check, the input's sanitizing and every stage (the stages'
    /// times do not add up to it: storeys run in parallel).
    elapsed_s: f64,
    read_s: f64,
}

/// Reads the inputs of `a` and runs the pipeline on them.
pub fn reconstruct(a: &ReconstructArgs) -> Result<Reconstruction> {
    let (cfg, input) = build_config(a)?;
    let classes = class_map(input.classes.as_deref())?;
    let t0 = Instant::now();
    let opts = |role| ReadOptions {
        role,
        max_points: Some(a.max_points),
        space_from_scan: a.space_from_scan,
        columns: input.columns.clone(),
        class_field: input.class_field.clone(),
        space_field: input.space_field.clone(),
    };
    let adj = match &a.adjacency {
        Some(p) => Some(adjacency::read_path(p)?),
        None => None,
    };
    let mut segmented = None;
    let mut notes: Vec<String> = Vec::new();
    // The stages' times do not add up to the run's (storeys run in parallel): reading is timed.
    let read_s;
    let (semantic, spaces, (out, report_points)) = if a.cloud.is_empty() {
        let (Some(s), Some(p)) = (&a.semantic, &a.spaces) else {
            bail!("give --cloud FILE, or --semantic FILE and --spaces FILE");
        };
        // The first passes over the semantic cloud are made while it is read.
        let mut pre = Prescan::new(false);
        let mut sem = read_cloud_fed(s, &opts(Role::Semantic), &classes, Some(&mut pre))?;
        let mut so = opts(Role::Spaces);
        so.columns = None;
        let mut spaces = read_cloud(p, &so, &classes)?;
        read_s = t0.elapsed().as_secs_f64();
        // The spaces' cloud turns with the semantic one (whose floor levels them).
        let mut pre = Some(pre);
        if a.raw.up == super::segment::UpArg::Y {
            spacewise_pipeline::level::y_up_cloud(&mut sem);
            spacewise_pipeline::level::y_up_cloud(&mut spaces);
            pre = None;
        }
        if let Some(l) =
            spacewise_pipeline::level::tilt(&sem, &cfg.level).filter(|_| cfg.level.enabled)
        {
            spacewise_pipeline::level::apply(&mut sem, &l);
            spacewise_pipeline::level::apply(&mut spaces, &l);
            notes.push(format!(
                "the cloud was tilted {:.2}° (its floor's plane): levelled about ({:.2}, {:.2}, {:.2}); the model is in the levelled frame",
                l.tilt_deg, l.centre[0], l.centre[1], l.centre[2]
            ));
            pre = None;
        }
        let out = run_pipeline(a, &cfg, &sem, Some(&spaces), adj.as_ref(), pre)?;
        (sem, Some(spaces), out)
    } else {
        let mut pre = Prescan::new(true);
        let (mut cloud, mut seeds) = read_raw(
            &a.cloud,
            a.raw.stations.as_deref(),
            &opts(Role::Points),
            &classes,
            Some(&mut pre),
        )?;
        read_s = t0.elapsed().as_secs_f64();
        // What was prescanned while reading no longer holds for turned coordinates.
        let turned = super::segment::orient(
            &mut cloud,
            seeds.stations.as_mut(),
            a.raw.up,
            &cfg.level,
            &mut notes,
        );
        let pre = (!turned).then_some(pre);
        let why = if a.segment {
            Some("--segment")
        } else {
            spacewise_segment::unlabelled(&cloud)
        };
        match why {
            None => {
                if a.raw.stations.is_some() {
                    bail!("--stations: the cloud is labelled, so there is nothing to seed (add --segment to segment it anyway)");
                }
                let out = run_pipeline(a, &cfg, &cloud, None, adj.as_ref(), pre)?;
                (cloud, None, out)
            }
            Some(why) => {
                let bar = stage_bar(
                    cloud.len(),
                    spacewise_segment::STAGES.len() + spacewise_pipeline::STAGES.len(),
                );
                let raw = spacewise_pipeline::reconstruct_raw(
                    &mut cloud,
                    &seeds.seeds(),
                    &cfg,
                    &mut |stage| {
                        bar.set_message(stage);
                        bar.inc(1);
                    },
                )
                .map_err(|e| match e {
                    PipelineError::Segment(e) => anyhow::anyhow!(
                        "{}: {why}, so it was segmented, and {e}",
                        a.cloud[0].display()
                    ),
                    e => in_file(e, a, false),
                })?;
                bar.finish_and_clear();
                let seg = &raw.segmentation;
                segmented = Some(format!(
                    "segmented the cloud ({why}): {}{} rooms ({}), {} adjacent pairs",
                    storeys_of(seg),
                    seg.rooms,
                    seeds.seeded_by,
                    seg.adjacency.pairs.len()
                ));
                (cloud, None, (raw.reconstruction, None))
            }
        }
    };
    // The model is made; writing it is not counted.
    let elapsed_s = t0.elapsed().as_secs_f64();
    let points = semantic.len() + spaces.as_ref().map_or(0, |s| s.len());
    let doubts = super::check::doubts(
        &out.model,
        &semantic,
        segmented.is_some(),
        super::check::CHECK_POINTS,
    );
    let mut diagnostics = out.diagnostics;
    for n in notes.into_iter().rev() {
        diagnostics.warnings.insert(0, n);
    }
    Ok(Reconstruction {
        doubts,
        model: out.model,
        diagnostics,
        segmented,
        semantic,
        report_points,
        points,
        elapsed_s,
        read_s,
    })
}

/// A pipeline error with the input file it comes from.
fn in_file(e: PipelineError, a: &ReconstructArgs, semantic_empty: bool) -> anyhow::Error {
    match failed_input(&e, a, semantic_empty) {
        Some(file) => anyhow::anyhow!("{}: {e}", file.display()),
        None => e.into(),
    }
}

/// Runs the pipeline on labelled clouds, with a bar over its stages for large inputs, and
/// what `prescan` made of the semantic cloud as it was read. Meanwhile a thread of its own
/// thins the semantic cloud for the report (memory-bound reads of a cold cloud that were the
/// longest part of writing the outputs), also returned.
fn run_pipeline(
    a: &ReconstructArgs,
    cfg: &Config,
    semantic: &spacewise_cloud::PointCloud,
    spaces: Option<&spacewise_cloud::PointCloud>,
    adjacency: Option<&spacewise_cloud::Adjacency>,
    prescan: Option<Prescan>,
) -> Result<(
    spacewise_pipeline::Reconstruction,
    Option<spacewise_report::Points>,
)> {
    let points = semantic.len() + spaces.map_or(0, |s| s.len());
    let bar = stage_bar(points, spacewise_pipeline::STAGES.len());
    let (out, thinned) = std::thread::scope(|s| {
        let thinned = s.spawn(|| {
            spacewise_report::Points::thinned(semantic, spacewise_report::DEFAULT_MAX_POINTS)
        });
        let out = spacewise_pipeline::reconstruct_building_prescanned(
            &Input {
                semantic: semantic.view(),
                spaces: spaces.map(spacewise_cloud::PointCloud::view),
                adjacency,
            },
            cfg,
            &mut |stage| {
                bar.set_message(stage);
                bar.inc(1);
            },
            prescan,
        );
        let thinned = thinned
            .join()
            .unwrap_or_else(|e| std::panic::resume_unwind(e));
        (out, thinned)
    });
    bar.finish_and_clear();
    let out = out.map_err(|e| in_file(e, a, semantic.is_empty()))?;
    Ok((out, Some(thinned)))
}

impl Reconstruction {
    /// Writes the model's files and `report.html` into `tx`; the model becomes the one
    /// `model.json` holds. Returns the sanitizer's repairs.
    pub fn write(&mut self, tx: &OutputDir, a: &ReconstructArgs) -> Result<Vec<String>> {
        let points = self.report_points.take();
        let this = &*self;
        let (model, repairs) = output::model_files_and(
            tx,
            &self.model,
            Some(&self.semantic),
            &a.crs,
            |model, repairs| {
                let t = Instant::now();
                let html = this.report_html(model, a, repairs, points)?;
                tracing::info!(
                    "made {} ({} bytes) in {:.1} ms",
                    tx.final_path("report.html").display(),
                    html.len(),
                    t.elapsed().as_secs_f64() * 1e3
                );
                Ok(vec![("report.html", html.into_bytes())])
            },
        )?;
        self.model = model;
        Ok(repairs)
    }

    /// `report.html` of `model` (the one `model.json` holds): the model over the thinned
    /// points (`points`, thinned here when not given), the warnings, the stage timings and,
    /// with `--reference`, the accuracy.
    fn report_html(
        &self,
        model: &Model,
        a: &ReconstructArgs,
        repairs: &[String],
        points: Option<spacewise_report::Points>,
    ) -> Result<String> {
        let d = &self.diagnostics;
        let reference = a.reference.as_deref().map(read_model_or_ifc).transpose()?;
        let scores = reference
            .as_ref()
            .map(|r| spacewise_eval::evaluate(r, model, &Default::default()));
        let clouds = a.cloud.iter().map(Some);
        let title = title_of(
            &clouds
                .chain([a.semantic.as_ref(), a.spaces.as_ref()])
                .collect::<Vec<_>>(),
        );
        let mut input = spacewise_report::ReportInput::new(&title, model);
        input.points = points.unwrap_or_else(|| {
            spacewise_report::Points::thinned(&self.semantic, spacewise_report::DEFAULT_MAX_POINTS)
        });
        input.warnings = d.warnings.iter().chain(repairs).cloned().collect();
        input.stages = std::iter::once(spacewise_report::Stage {
            name: "read".into(),
            seconds: self.read_s,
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
        input.doubts = Some(&self.doubts);
        Ok(spacewise_report::html(&input))
    }

    /// Prints the report: Table 3.4 on stderr under `-v`, then the counts (with the time from
    /// before reading to the model, files not written yet, and the reading's part of it),
    /// the stages, the warnings (the pipeline's, then the writers' `repairs`) and what was written into `out`.
    pub fn report(&self, out: &Path, repairs: &[String], verbose: bool) -> Result<()> {
        let (model, d) = (&self.model, &self.diagnostics);
        if verbose {
            errln!("Table 3.4: rooms' initial characteristics");
            errln!(
                "{:>10} {:>8} {:>8} {:>28} {:>10} {:>9}",
                "room",
                "width",
                "length",
                "bottom left (x, y)",
                "adjacent",
                "points"
            );
            for r in &d.characteristics {
                errln!(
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
        outln!(
            "spacewise: {} spaces, {} walls ({} interior, {} exterior) from {} points in {:.2} s (reading {:.2} s)",
            model.spaces.len(),
            model.walls.len(),
            interior,
            model.walls.len() - interior,
            self.points,
            self.elapsed_s,
            self.read_s
        );
        if let Some(s) = &self.segmented {
            outln!("  {s}");
        }
        for s in &d.stages {
            outln!("  {:<16} {:>8.1} ms  {}", s.name, s.seconds * 1e3, s.note);
        }
        for c in &d.regularised {
            outln!("  regularised: {c}");
        }
        for f in &d.faces {
            outln!("  face: {f}");
        }
        for o in &d.overlaps {
            outln!("  overlap: {o}");
        }
        for l in super::check::lines(&self.doubts) {
            outln!("  check: {l}");
        }
        let all: Vec<String> = d.warnings.iter().chain(repairs).cloned().collect();
        for w in spacewise_export::sanitize::summarize(&all) {
            outln!("  warning: {w}");
        }
        // `out/` as given prints once: `out/{model.json,...}`, not `out//{...}`.
        let dir = out.display().to_string();
        outln!(
            "  wrote {}/{{{}}}",
            dir.trim_end_matches(['/', '\\']),
            FILES.join(",")
        );
        Ok(())
    }
}
