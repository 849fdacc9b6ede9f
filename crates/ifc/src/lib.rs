//! Real buildings' IFC models (IFC2x3 and IFC4, STEP text) read into a spacewise [`Model`],
//! with every element's triangles in world coordinates.
//!
//! Parsing and geometry are `ifc-lite-core` and `ifc-lite-geometry` (MPL-2.0): placements,
//! units (millimetres or metres), mapped items, Booleans and the openings cut from
//! `IfcRelVoidsElement` are theirs. This crate reads what a parametric model can say from the
//! meshes, as IfcOpenShell's geometry would give it (`scripts/ifc_reference.py`):
//!
//! - storeys (`IfcBuildingStorey`: name, elevation of its placement),
//! - spaces (`IfcSpace`: the outline of the horizontal faces at the bottom of its body, its
//!   floor and height),
//! - walls (`IfcWall`, `IfcWallStandardCase`: the smallest rectangle around the body's
//!   vertices in plan gives the axis, its centre line, and the thickness, its short side; the
//!   extent in z the base and height),
//! - doors and windows hosted in walls (`IfcRelFillsElement` to their opening,
//!   `IfcRelVoidsElement` to its wall): offset, width, height and sill of the opening's body
//!   along the wall,
//! - slabs (`IfcSlab`: the outline of their top face, the top and thickness) and columns,
//! - every product's triangles ([`Element`]) with its [`ElementClass`], for a scan simulator.
//!
//! What cannot be read or said is a [`Warning`] of a named [`WarningKind`], never a panic; a
//! file that is not IFC at all is an [`IfcError`].
//!
//! ```no_run
//! let read = spacewise_ifc::read_path(std::path::Path::new("house.ifc")).unwrap();
//! println!("{} walls, {} warnings", read.model.walls.len(), read.warnings.len());
//! ```

mod plan;
mod read;

pub use plan::{min_rect, outline, Rect};
pub use read::read;

use spacewise_model::Model;
use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};

/// Why a file could not be read at all.
#[derive(Debug, thiserror::Error)]
pub enum IfcError {
    /// The file could not be read (`path` is kept for callers; the message leaves it and the
    /// cause to the chain, which names both).
    #[error("cannot read the file")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("not an IFC file (ISO 10303-21 STEP text): it does not begin with ISO-10303-21")]
    NotStep,
    #[error("the file names no schema (FILE_SCHEMA in its header)")]
    NoSchema,
    #[error("schema {0} is not supported: IFC2X3 and IFC4 are")]
    Schema(String),
    #[error("the file holds no IfcProject")]
    NoProject,
    /// The model made from the file breaks `model.json`'s rules (a bug of this crate).
    #[error("the model read does not hold together: {0}")]
    Model(#[from] spacewise_model::ModelError),
}

/// What an element is for a scanner: what a ray that hits it sees.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ElementClass {
    Wall,
    Column,
    CurtainWall,
    Slab,
    Covering,
    Door,
    Window,
    Space,
    Stair,
    Furniture,
    Other,
}

impl ElementClass {
    /// The class of an IFC entity type (upper case, as STEP writes it), or `None` for what is
    /// not a physical element (openings, spatial structure but spaces, annotations, grids).
    pub fn of_type(ifc_type: &str) -> Option<ElementClass> {
        use ElementClass::*;
        let t = ifc_type.to_ascii_uppercase();
        Some(match t.as_str() {
            "IFCWALL" | "IFCWALLSTANDARDCASE" | "IFCWALLELEMENTEDCASE" => Wall,
            "IFCCOLUMN" | "IFCCOLUMNSTANDARDCASE" => Column,
            "IFCCURTAINWALL" => CurtainWall,
            "IFCSLAB" | "IFCSLABSTANDARDCASE" | "IFCSLABELEMENTEDCASE" | "IFCROOF" => Slab,
            "IFCCOVERING" => Covering,
            "IFCDOOR" | "IFCDOORSTANDARDCASE" => Door,
            "IFCWINDOW" | "IFCWINDOWSTANDARDCASE" => Window,
            "IFCSPACE" => Space,
            "IFCSTAIR" | "IFCSTAIRFLIGHT" | "IFCRAMP" | "IFCRAMPFLIGHT" => Stair,
            "IFCFURNISHINGELEMENT" | "IFCFURNITURE" | "IFCSYSTEMFURNITUREELEMENT" => Furniture,
            "IFCOPENINGELEMENT"
            | "IFCOPENINGSTANDARDCASE"
            | "IFCVIRTUALELEMENT"
            | "IFCANNOTATION"
            | "IFCGRID"
            | "IFCSITE"
            | "IFCBUILDING"
            | "IFCBUILDINGSTOREY"
            | "IFCSPATIALZONE"
            | "IFCEXTERNALSPATIALELEMENT"
            | "IFCPROJECT" => return None,
            _ => Other,
        })
    }

    /// The class an element's parts take (a stair's flights are stair, a curtain wall's plates
    /// and members are curtain wall, a roof's slabs are slab), if the whole decides it.
    fn of_parts(self) -> Option<ElementClass> {
        use ElementClass::*;
        matches!(self, Stair | CurtainWall | Slab | Wall | Door | Window).then_some(self)
    }

    /// Lower-case name (`curtain wall`).
    pub fn name(self) -> &'static str {
        use ElementClass::*;
        match self {
            Wall => "wall",
            Column => "column",
            CurtainWall => "curtain wall",
            Slab => "slab",
            Covering => "covering",
            Door => "door",
            Window => "window",
            Space => "space",
            Stair => "stair",
            Furniture => "furniture",
            Other => "other",
        }
    }
}

impl fmt::Display for ElementClass {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One product's body as triangles, in world coordinates (metres, z up), openings cut.
#[derive(Debug, Clone, PartialEq)]
pub struct Element {
    /// Its `GlobalId` (or `#id` when it has none).
    pub id: String,
    /// The STEP entity number.
    pub entity: u32,
    /// Its entity type as the file writes it (`IFCWALLSTANDARDCASE`).
    pub ifc_type: String,
    pub class: ElementClass,
    /// The storey it is in (a name of [`Model::storeys`]).
    pub storey: Option<String>,
    /// The space it is in, if the file says so (an id of [`Model::spaces`]).
    pub space: Option<String>,
    pub vertices: Vec<[f64; 3]>,
    pub triangles: Vec<[u32; 3]>,
}

/// What went unread or unsaid, by kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum WarningKind {
    /// A record the parser could not decode.
    Unreadable,
    /// A product with a representation that gave no triangles, or whose geometry failed.
    NoGeometry,
    /// A wall whose body is not a straight box (an L, a curve, a slanted top): its smallest
    /// rectangle stands for it.
    NotStraight,
    /// A wall without a body to measure: not in the model.
    WallUnmeasured,
    /// A door or window in no wall (or in something else than a wall): not in the model.
    OpeningUnhosted,
    /// A door or window placed in its wall by its position (no fills/voids relation).
    OpeningByPosition,
    /// A space without a floor to outline: not in the model.
    SpaceUnmeasured,
    /// A space whose floor has holes or several pieces: its largest outline kept.
    SpaceShape,
    /// A slab whose top is not flat (a pitched roof) or that has no top: not a model slab.
    SlabNotFlat,
    /// An element on no storey where the model needs one.
    NoStorey,
    /// A name or id used twice (or empty), made unique.
    Renamed,
    /// Something of the file the model has no place for (a schema read as another).
    Unsupported,
}

impl WarningKind {
    /// Its name, as summaries print it.
    pub fn name(self) -> &'static str {
        use WarningKind::*;
        match self {
            Unreadable => "unreadable record",
            NoGeometry => "no geometry",
            NotStraight => "wall not a straight box",
            WallUnmeasured => "wall not measured",
            OpeningUnhosted => "opening in no wall",
            OpeningByPosition => "opening placed by position",
            SpaceUnmeasured => "space not measured",
            SpaceShape => "space outline simplified",
            SlabNotFlat => "slab not flat",
            NoStorey => "on no storey",
            Renamed => "renamed",
            Unsupported => "unsupported",
        }
    }
}

impl fmt::Display for WarningKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One thing unread or unsaid: its kind, the element (`IFCDOOR 2Vc…` or `#123`) and why.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Warning {
    pub kind: WarningKind,
    pub element: String,
    pub message: String,
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}: {}", self.kind, self.element, self.message)
    }
}

/// How many of each kind the file holds (as IfcOpenShell's `by_type` counts them: subtypes
/// included), whether or not the model could say them.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Counts {
    pub storeys: usize,
    pub spaces: usize,
    pub walls: usize,
    pub doors: usize,
    pub windows: usize,
    pub slabs: usize,
    pub columns: usize,
}

/// Everything read from one file.
#[derive(Debug, Clone)]
pub struct Read {
    /// The schema its header names (`IFC4`, `IFC2X3`).
    pub schema: String,
    /// Metres per length unit of the file (0.001 for millimetres).
    pub unit_scale: f64,
    /// What the file holds, counted.
    pub counts: Counts,
    /// What a `model.json` can say of it (validated).
    pub model: Model,
    /// Every product with triangles (openings cut), in file order.
    pub elements: Vec<Element>,
    pub warnings: Vec<Warning>,
}

impl Read {
    /// The warnings counted by kind.
    pub fn warning_counts(&self) -> BTreeMap<WarningKind, usize> {
        let mut m = BTreeMap::new();
        for w in &self.warnings {
            *m.entry(w.kind).or_insert(0) += 1;
        }
        m
    }

    /// The elements counted by class.
    pub fn class_counts(&self) -> BTreeMap<ElementClass, usize> {
        let mut m = BTreeMap::new();
        for e in &self.elements {
            *m.entry(e.class).or_insert(0) += 1;
        }
        m
    }
}

/// Reads an IFC file ([`read`] on its bytes).
pub fn read_path(path: &Path) -> Result<Read, IfcError> {
    let bytes = std::fs::read(path).map_err(|source| IfcError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    read(&bytes)
}
