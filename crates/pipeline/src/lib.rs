//! The reconstruction pipeline of "Parameter-Based Model Reconstruction from Space-wise
//! Segmented Point Cloud" (TUM, 2023), Chapter 3, as a library.
//!
//! [`reconstruct`] runs the stages of the thesis's Figure 3.1 in order, each in its own module
//! under [`stages`]:
//!
//! 1. `prepare` ([`scene`]) and `orientation`: split the clouds by class, find the dominant wall
//!    direction, move into the building frame;
//! 2. `characteristics` (3.1.4): extents, bottom-left corner, neighbour count (Table 3.4);
//! 3. `primary` (3.2.1), `placement` (3.2.2, steps d1 and d2) and `reliability` (3.2.3);
//! 4. `adjust` (3.2.4): boundaries to the middle of gaps, or to the measured wall faces;
//! 5. `refine` (3.3.2): grid subdivision for rooms that are not rectangles;
//! 6. `merge` (3.3.1): common walls, exterior walls, collinear pieces;
//! 7. `elevation` and `params` (3.3.3): thickness, height, axes joined end to end.
//!
//! ```
//! use spacewise_cloud::{Class, PointCloud, NO_SPACE};
//! use spacewise_model::Label;
//! use spacewise_pipeline::{reconstruct, Config, Input};
//! // A 4 x 3 m room: floor points labelled space 1, wall points on its four sides.
//! let mut c = PointCloud::default();
//! let s = c.labels.intern(Label::Int(1));
//! for i in 0..80 { for j in 0..60 { c.push([i as f64 * 0.05 + 0.02, j as f64 * 0.05 + 0.02, 0.0], Class::Floor, s); } }
//! for k in 0..400 {
//!     let t = k as f64 * 0.01;
//!     for z in [0.5, 1.5, 2.5] {
//!         c.push([t, 0.0, z], Class::Wall, NO_SPACE);
//!         c.push([t, 3.0, z], Class::Wall, NO_SPACE);
//!         c.push([0.0, t * 0.75, z], Class::Wall, NO_SPACE);
//!         c.push([4.0, t * 0.75, z], Class::Wall, NO_SPACE);
//!     }
//! }
//! let out = reconstruct(&Input { semantic: c.view(), spaces: None, adjacency: None }, &Config::default()).unwrap();
//! assert_eq!(out.model.spaces.len(), 1);
//! assert_eq!(out.model.walls.len(), 4);
//! assert!((out.model.spaces[0].area - 12.0).abs() < 0.1);
//! ```

pub mod config;
pub mod level;
/// The plane geometry, shared with the scan simulator: the `spacewise-geometry` crate.
pub use spacewise_geometry as geometry;
pub mod prescan;
mod run;
pub mod sanitize;
pub mod scene;
pub mod stages;
pub mod storeys;

pub use config::{AdjustMode, CellTest, Config, LabelClash, Preset};
pub use storeys::{
    reconstruct_building, reconstruct_building_prescanned, reconstruct_building_with,
};

use spacewise_cloud::{Adjacency, PointCloud, Points};
use spacewise_model::{Label, Model};
use std::time::Instant;

/// What the pipeline reads: borrowed columns ([`Points`]: a [`PointCloud`]'s, by
/// [`PointCloud::view`], or a caller's own memory), never copied when they are clean (see
/// [`sanitize`]).
#[derive(Debug, Clone, Copy)]
pub struct Input<'a> {
    /// The semantic cloud (classes; its space labels are used when `spaces` is `None`).
    pub semantic: Points<'a>,
    /// A separate space-wise cloud (floor or ceiling points labelled by space).
    pub spaces: Option<Points<'a>>,
    pub adjacency: Option<&'a Adjacency>,
}

/// Why no model could be made.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PipelineError {
    #[error("the cloud has no wall points: check the class codes (--classes wall=N,...)")]
    NoWalls,
    #[error("{0}")]
    Empty(String),
    #[error("no space has enough labelled points (at least {min} are needed; see characteristics.min_points)")]
    NoRooms { min: usize },
    #[error("invalid configuration: {0}")]
    Config(String),
    /// The input itself cannot be used (see [`sanitize`]).
    #[error("{0}")]
    Input(String),
    /// An unlabelled cloud could not be segmented ([`reconstruct_raw`]).
    #[error("segmentation: {0}")]
    Segment(#[from] spacewise_segment::SegmentError),
    /// The storeys cannot be told apart, or a label clash is an error (see [`storeys`]).
    #[error("{0}")]
    Storeys(String),
}

/// Timing and a one-line note of one stage.
#[derive(Debug, Clone)]
pub struct StageReport {
    pub name: &'static str,
    pub seconds: f64,
    pub note: String,
}

/// One row of the thesis's Table 3.4.
#[derive(Debug, Clone)]
pub struct CharacteristicsRow {
    pub label: Label,
    pub width: f64,
    pub length: f64,
    pub bottom_left: [f64; 3],
    pub neighbours: usize,
    pub points: usize,
}

/// Warnings and stage timings of one run.
#[derive(Debug, Clone, Default)]
pub struct Diagnostics {
    pub warnings: Vec<String>,
    pub stages: Vec<StageReport>,
    pub characteristics: Vec<CharacteristicsRow>,
    /// Rotation of the building frame (degrees) and its origin.
    pub angle_deg: f64,
    pub origin: [f64; 2],
    /// What `regularise` moved, one line per change (with `regularise.enabled`).
    pub regularised: Vec<String>,
    /// Room edges put on a wall's main face rather than the plane its points near the
    /// ceiling show (`adjust.min_low`), one line each: which face was taken and why.
    pub faces: Vec<String>,
    /// Overlaps between rooms taken out (`overlaps.enabled`), one line each: who gave up how
    /// much to whom.
    pub overlaps: Vec<String>,
}

impl Diagnostics {
    pub fn warn(&mut self, w: String) {
        tracing::warn!("{w}");
        self.warnings.push(w);
    }

    fn stage(&mut self, name: &'static str, t: Instant, note: String) {
        let seconds = t.elapsed().as_secs_f64();
        tracing::info!(stage = name, ms = seconds * 1e3, "{note}");
        self.stages.push(StageReport {
            name,
            seconds,
            note,
        });
    }
}

/// The model and what happened on the way.
#[derive(Debug, Clone)]
pub struct Reconstruction {
    pub model: Model,
    pub diagnostics: Diagnostics,
}

/// Runs the whole pipeline.
pub fn reconstruct(input: &Input, cfg: &Config) -> Result<Reconstruction, PipelineError> {
    reconstruct_with(input, cfg, &mut |_| {})
}

/// The stages of the default preset, in the order [`reconstruct_with`] reports them (the
/// thesis preset swaps `adjust` and `refine`).
pub const STAGES: [&str; 17] = [
    "prepare",
    "adjacency",
    "directions",
    "characteristics",
    "primary",
    "placement",
    "refine",
    "adjust",
    "elevation",
    "cuts",
    "overlaps",
    "fill",
    "merge",
    "params",
    "openings",
    "columns",
    "model",
];

/// [`reconstruct`], calling `progress` with each stage's name as it ends (for progress bars).
pub fn reconstruct_with(
    input: &Input,
    cfg: &Config,
    progress: &mut dyn FnMut(&'static str),
) -> Result<Reconstruction, PipelineError> {
    cfg.validate().map_err(PipelineError::Config)?;
    let mut diag = Diagnostics::default();
    let clean = sanitize::Clean::new(input, cfg, &mut diag)?;
    reconstruct_clean(&clean.input(), cfg, diag, progress, None)
}

/// [`reconstruct_with`] of an input already sanitized (its warnings in `diag`) and a
/// configuration already validated: what [`reconstruct_building_with`] runs after its own
/// sanitizing, so that the points are checked once. `kinds` is the semantic cloud's class
/// split when storey detection made it ([`scene::class_kinds`] of this input), so that
/// `prepare` does not split it again.
pub(crate) fn reconstruct_clean(
    input: &Input,
    cfg: &Config,
    diag: Diagnostics,
    progress: &mut dyn FnMut(&'static str),
    kinds: Option<scene::Kinds>,
) -> Result<Reconstruction, PipelineError> {
    let t = Instant::now();
    let (mut run, note) = run::Run::prepare(input, cfg, diag, kinds)?;
    run.diag.stage("prepare", t, note);
    progress("prepare");
    for (name, stage) in run::stages(cfg) {
        let t = Instant::now();
        let note = stage(&mut run)?;
        run.diag.stage(name, t, note);
        progress(name);
    }
    let t = Instant::now();
    let model = run.model();
    run.diag.stage(
        "model",
        t,
        format!(
            "{} spaces, {} walls, {} openings",
            model.spaces.len(),
            model.walls.len(),
            model.openings.len()
        ),
    );
    progress("model");
    let model = regularised(model, cfg, &mut run.diag)?;
    Ok(Reconstruction {
        model,
        diagnostics: run.diag,
    })
}

/// The `regularise` step, with `regularise.enabled` (else the model as it is): its stage
/// report and its changes in `diag`. [`reconstruct_with`] runs it on its model, and
/// [`reconstruct_building_with`] once on the joined storeys (their final ids in the changes).
fn regularised(model: Model, cfg: &Config, diag: &mut Diagnostics) -> Result<Model, PipelineError> {
    if !cfg.regularise.enabled {
        return Ok(model);
    }
    let t = Instant::now();
    let r = spacewise_edit::regularise(&model, &cfg.regularise)
        .map_err(|e| PipelineError::Config(e.to_string()))?;
    diag.stage(
        "regularise",
        t,
        format!(
            "{} changes, {} wall types, ends moved ≤ {:.3} m",
            r.changes.len(),
            r.types.len(),
            r.max_moved
        ),
    );
    diag.regularised = r.changes;
    Ok(r.model)
}

/// What [`reconstruct_raw`] made: the segmentation (its labels are in the cloud) and the model.
#[derive(Debug, Clone)]
pub struct RawReconstruction {
    pub segmentation: spacewise_segment::Segmentation,
    pub reconstruction: Reconstruction,
}

/// Segments an unlabelled cloud in place (`cfg.segment`; classes and spaces written into
/// `cloud`, see [`spacewise_segment::segment`]) and reconstructs the building from it with the
/// segmentation's adjacency, as [`reconstruct_building`] does a labelled cloud: a cloud of
/// several storeys is segmented storey by storey (its rooms numbered on), then split at its
/// storeys again and each reconstructed. The segmentation's stages come first in the
/// diagnostics (named `segment ...`), its warnings too (prefixed `segmentation: `). A bad
/// configuration is refused before anything is written into the cloud.
///
/// `progress` is called with each stage's name as it ends: [`spacewise_segment::STAGES`], then
/// [`STAGES`].
pub fn reconstruct_raw(
    cloud: &mut PointCloud,
    seeds: &spacewise_segment::Seeds,
    cfg: &Config,
    progress: &mut dyn FnMut(&'static str),
) -> Result<RawReconstruction, PipelineError> {
    cfg.validate().map_err(PipelineError::Config)?;
    let seg = spacewise_segment::segment_with(cloud, seeds, &cfg.segment, progress)?;
    let mut rec = reconstruct_building_with(
        &Input {
            semantic: cloud.view(),
            spaces: None,
            adjacency: Some(&seg.adjacency),
        },
        cfg,
        progress,
    )?;
    let d = &mut rec.diagnostics;
    let stages = seg.stages.iter().map(|s| StageReport {
        name: s.name,
        seconds: s.seconds,
        note: s.note.clone(),
    });
    d.stages = stages.chain(d.stages.drain(..)).collect();
    let warnings = seg.warnings.iter().map(|w| format!("segmentation: {w}"));
    d.warnings = warnings.chain(d.warnings.drain(..)).collect();
    Ok(RawReconstruction {
        segmentation: seg,
        reconstruction: rec,
    })
}
