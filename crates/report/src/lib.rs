//! `report.html`: one self-contained page to review a reconstructed storey.
//!
//! A model is only worth what a person can check of it. The report shows where each wall came
//! from and where not to trust the model: the floor plan (rooms, walls, openings) over the
//! points, with zoom and pan, each element's parameters and evidence on hover and click, a 3D
//! view (three.js, vendored under `vendor/three` and embedded), tables of every element, the
//! warnings with the elements they name, the stage timings and, with a reference model, the
//! accuracy figures and each wall's misfit coloured on the plan.
//!
//! The input is a plain struct ([`ReportInput`]); the output is one HTML string with its
//! scripts, styles, model and points inlined, so that it opens from disk with no network.
//! The page renders the model generically: any field an element has is shown, so new fields of
//! the `model.json` contract appear without a change here. The same input gives the same bytes.
//!
//! ```
//! use spacewise_model::{Label, Model, Space};
//! use spacewise_report::{html, Points, ReportInput};
//! let mut m = Model::default();
//! m.spaces.push(Space::new("S1", Label::Int(9), vec![[0.0, 0.0], [4.0, 0.0], [4.0, 3.0], [0.0, 3.0]], 0.0, 2.7));
//! let page = html(&ReportInput::new("office", &m));
//! assert!(page.starts_with("<!DOCTYPE html>"));
//! assert!(page.contains("\"S1\""));
//! assert!(!page.contains("src=\"http") && !page.contains("<link"), "nothing is fetched");
//! ```

mod data;
mod page;

pub use data::{mentions, misfits, Misfit, Points};

use spacewise_model::Model;

/// The three.js release embedded in every report (its MIT licence is in `vendor/three/LICENSE`
/// and in the page).
pub const THREE_VERSION: &str = "0.185.1";

/// How many points a report embeds by default: enough for a dense plan and 3D view, few enough
/// for a file of a few megabytes that opens in well under a second.
pub const DEFAULT_MAX_POINTS: usize = 200_000;

/// The time one stage took, with its one-line note (`spacewise_pipeline::StageReport`).
#[derive(Debug, Clone, PartialEq)]
pub struct Stage {
    pub name: String,
    pub seconds: f64,
    pub note: String,
}

/// A reference model and the evaluator's scores of the model against it.
#[derive(Debug, Clone, Copy)]
pub struct Reference<'a> {
    pub model: &'a Model,
    pub scores: &'a spacewise_eval::Report,
}

/// Everything a report shows.
#[derive(Debug, Clone)]
pub struct ReportInput<'a> {
    /// Shown as the page's heading (a folder or building name).
    pub title: String,
    pub model: &'a Model,
    /// An evenly thinned set of the input points ([`Points::thinned`]).
    pub points: Points,
    /// The reconstruction's warnings, as printed.
    pub warnings: Vec<String>,
    /// Stage timings, in order.
    pub stages: Vec<Stage>,
    pub reference: Option<Reference<'a>>,
    /// What `spacewise check` finds doubtful without a reference: the floor in no room is
    /// drawn, the walls the scan barely shows are marked.
    pub doubts: Option<&'a spacewise_eval::check::Doubts>,
}

impl<'a> ReportInput<'a> {
    /// A report of the model alone: no points, warnings, timings or reference.
    ///
    /// ```
    /// let m = spacewise_model::Model::default();
    /// let r = spacewise_report::ReportInput::new("empty", &m);
    /// assert!(r.points.is_empty() && r.reference.is_none());
    /// ```
    pub fn new(title: &str, model: &'a Model) -> ReportInput<'a> {
        ReportInput {
            title: title.to_string(),
            model,
            points: Points::default(),
            warnings: Vec::new(),
            stages: Vec::new(),
            reference: None,
            doubts: None,
        }
    }
}

/// The report as one self-contained HTML document.
///
/// ```
/// use spacewise_report::{html, ReportInput, Stage};
/// let m = spacewise_model::Model::default();
/// let mut r = ReportInput::new("t", &m);
/// r.stages.push(Stage { name: "prepare".into(), seconds: 0.012, note: "1 space".into() });
/// r.warnings.push("space 3 has only 12 labelled points".into());
/// let a = html(&r);
/// assert_eq!(a, html(&r), "deterministic");
/// assert!(a.contains("prepare") && a.contains("space 3 has only 12 labelled points"));
/// ```
pub fn html(input: &ReportInput) -> String {
    page::render(input)
}
