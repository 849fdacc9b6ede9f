//! The spacewise parameter model: spaces, walls and their adjacency, in world coordinates.
//!
//! This crate is the `model.json` contract (schema `spacewise.model/1`) shared by the pipeline,
//! the writers, the simulator's reference output and the evaluator. It also holds the small plane
//! geometry those types are made of ([`geom`]).
//!
//! ```
//! use spacewise_model::{Model, Space, Label};
//! let mut m = Model::default();
//! m.spaces.push(Space::new("S1", Label::Int(9), vec![[0.0, 0.0], [4.0, 0.0], [4.0, 3.0], [0.0, 3.0]], 0.0, 2.7));
//! assert_eq!(m.spaces[0].area, 12.0);
//! let json = m.to_json();
//! assert_eq!(Model::from_json(&json).unwrap(), m);
//! ```

pub mod geom;
pub mod index;

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt;

/// The schema tag written into every `model.json`.
pub const SCHEMA: &str = "spacewise.model/1";

/// A space label as the input gave it: a number (`9`) or a name (`"Room 1"`).
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Label {
    Int(i64),
    Text(String),
}

impl Label {
    /// Parses a token: integers become [`Label::Int`], anything else [`Label::Text`].
    pub fn parse(token: &str) -> Label {
        let t = token.trim();
        match t.parse::<i64>() {
            Ok(v) => Label::Int(v),
            Err(_) => match t.parse::<f64>() {
                Ok(v) if v.fract() == 0.0 && v.abs() < 9e15 => Label::Int(v as i64),
                _ => Label::Text(t.to_string()),
            },
        }
    }

    /// The trailing integer of a label (`"Room 12"` → 12), used to match matrix names to cloud codes.
    pub fn trailing_number(&self) -> Option<i64> {
        match self {
            Label::Int(v) => Some(*v),
            Label::Text(s) => {
                let digits: String = s
                    .chars()
                    .rev()
                    .take_while(|c| c.is_ascii_digit())
                    .collect::<Vec<_>>()
                    .into_iter()
                    .rev()
                    .collect();
                digits.parse().ok()
            }
        }
    }
}

impl fmt::Display for Label {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Label::Int(v) => write!(f, "{v}"),
            Label::Text(s) => f.write_str(s),
        }
    }
}

/// A room: its floor polygon (inner faces of its walls, counter-clockwise), elevation and height.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Space {
    pub id: String,
    pub source_label: Label,
    pub polygon: Vec<[f64; 2]>,
    #[serde(default)]
    pub floor_elevation: f64,
    #[serde(default)]
    pub height: f64,
    /// Floor area; recomputed from the polygon when a file leaves it out.
    #[serde(default)]
    pub area: f64,
    /// Share of the space's labelled points that fall inside the placed space (thesis 3.2.3).
    #[serde(default = "one")]
    pub reliability: f64,
    /// The name of the storey it is on ([`Model::storeys`]); absent in single-storey files
    /// written before storeys were known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub storey: Option<String>,
}

fn one() -> f64 {
    1.0
}

fn schema() -> String {
    SCHEMA.to_string()
}

fn metres() -> String {
    "m".to_string()
}

impl Space {
    /// A space with its area computed and its polygon made counter-clockwise.
    pub fn new(
        id: &str,
        label: Label,
        polygon: Vec<[f64; 2]>,
        floor_elevation: f64,
        height: f64,
    ) -> Space {
        let polygon = geom::ccw(polygon);
        Space {
            id: id.to_string(),
            source_label: label,
            area: geom::area(&polygon).abs(),
            polygon,
            floor_elevation,
            height,
            reliability: 1.0,
            storey: None,
        }
    }
}

/// Whether a wall separates two spaces or bounds the building.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WallKind {
    #[default]
    Interior,
    Exterior,
}

/// How a wall value was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Source {
    /// Measured from points.
    Measured,
    /// Taken from the configuration because the points could not tell.
    Assumed,
}

/// What the points said about a wall; written to `model.json` and to the IFC property set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Evidence {
    pub thickness_source: Source,
    pub height_source: Source,
    /// Wall points used for the thickness.
    pub points: usize,
    /// Spread (standard deviation, m) of the face points about their fitted planes.
    pub residual: f64,
}

/// A straight wall: its axis (centre line, ending where it meets the axis of the wall it joins).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Wall {
    pub id: String,
    pub axis: [[f64; 2]; 2],
    pub thickness: f64,
    pub height: f64,
    #[serde(default)]
    pub base_elevation: f64,
    #[serde(default)]
    pub kind: WallKind,
    #[serde(default)]
    pub spaces: Vec<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub evidence: Option<Evidence>,
    /// The name of the storey it stands on.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub storey: Option<String>,
}

impl Wall {
    /// Length of the axis.
    pub fn length(&self) -> f64 {
        geom::dist(self.axis[0], self.axis[1])
    }

    /// The solid parts of this wall around `openings` (its own; see [`geom::wall_pieces`]).
    pub fn pieces(&self, openings: &[&Opening]) -> Vec<[f64; 4]> {
        let holes: Vec<(f64, f64, f64, f64)> = openings
            .iter()
            .map(|o| (o.offset, o.width, o.sill, o.height))
            .collect();
        geom::wall_pieces(self.length(), self.height, &holes)
    }
}

/// A door or window in a wall, by its position along the wall axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Opening {
    pub id: String,
    pub wall: String,
    #[serde(rename = "type")]
    pub kind: OpeningKind,
    /// Distance of the opening's centre from the wall axis's start point.
    pub offset: f64,
    pub width: f64,
    pub height: f64,
    /// Height of the opening's bottom above the wall base.
    pub sill: f64,
    /// The spaces it opens into: two for an interior door, one for an exterior door or a window
    /// (ids of [`Model::spaces`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub spaces: Vec<String>,
    /// What the points said about it (written by the reconstruction).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub evidence: Option<OpeningEvidence>,
    /// The name of the storey of its wall.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub storey: Option<String>,
}

/// Why the reconstruction believes in an opening.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OpeningEvidence {
    /// Faces of the wall on which the opening was seen empty (1 or 2).
    pub faces: u8,
    /// Share of the opening's cells on its faces that were seen (scanned around, not occluded)
    /// and held no wall point.
    pub empty_share: f64,
    /// Wall points across the wall's thickness at the opening's sides, top and sill (reveals).
    pub reveal_points: usize,
    /// Floor points (or labels of the next space) seen through a door.
    pub through_points: usize,
}

/// A door between spaces, or between a space and the outside: what indoor navigation and egress
/// analysis need.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Connection {
    /// The door's opening id.
    pub door: String,
    /// The one or two space ids it joins.
    pub spaces: Vec<String>,
    /// A door to the outside.
    #[serde(default)]
    pub exterior: bool,
}

/// Door or window.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum OpeningKind {
    Door,
    Window,
}

/// A level of the building: its floor's elevation and its clear height (floor to ceiling).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Storey {
    /// 0 for the lowest storey, counting up.
    pub index: usize,
    /// What elements name it by (`"Level 0"`, ...).
    pub name: String,
    /// The floor's top (m, world).
    pub elevation: f64,
    /// Floor to ceiling (m): the highest ceiling seen on the storey, else its tallest space.
    pub height: f64,
}

impl Storey {
    /// The name of storey `index` (`"Level 0"`, ...), as the reconstruction and the scan
    /// simulator's references both name their storeys.
    pub fn name_of(index: usize) -> String {
        format!("Level {index}")
    }
}

/// What a slab is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SlabKind {
    /// The floor slab of a storey (its top is the storey's floor).
    Floor,
    /// The slab over the top storey (its bottom is that storey's ceiling).
    Roof,
}

/// A horizontal slab: its outline, the height of its top and its thickness.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Slab {
    pub id: String,
    #[serde(rename = "type")]
    pub kind: SlabKind,
    /// The storey it belongs to (a roof: the storey under it).
    pub storey: String,
    /// Outline (counter-clockwise, world).
    pub polygon: Vec<[f64; 2]>,
    /// Height of its top face (m, world).
    pub top: f64,
    pub thickness: f64,
    /// `measured` (the ceiling below and the floor above seen) or `assumed` (configured).
    pub thickness_source: Source,
}

/// A column: a pier standing free in a room or out of a wall's face (a pilaster), from its
/// base to its top. Rooms run past it (a column is not a wall and cuts no room's edge).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Column {
    pub id: String,
    /// Footprint (counter-clockwise, world).
    pub polygon: Vec<[f64; 2]>,
    pub base_elevation: f64,
    pub height: f64,
    /// The wall it stands out of (a pilaster), if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall: Option<String>,
    /// The space it stands in.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub space: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub storey: Option<String>,
}

/// The whole parameter model of a building: one storey or several.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Model {
    #[serde(default = "schema")]
    pub schema: String,
    #[serde(default = "metres")]
    pub units: String,
    #[serde(default)]
    pub spaces: Vec<Space>,
    #[serde(default)]
    pub walls: Vec<Wall>,
    #[serde(default)]
    pub adjacency: Vec<[Label; 2]>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub openings: Vec<Opening>,
    /// Doors as links between spaces (and to the outside), derived from `openings`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub connectivity: Vec<Connection>,
    /// The storeys, lowest first; empty in files written before storeys were known (one
    /// storey, implied).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub storeys: Vec<Storey>,
    /// Floor and roof slabs.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub slabs: Vec<Slab>,
    /// Columns and pilasters.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub columns: Vec<Column>,
}

impl Default for Model {
    fn default() -> Self {
        Model {
            schema: SCHEMA.to_string(),
            units: "m".to_string(),
            spaces: Vec::new(),
            walls: Vec::new(),
            adjacency: Vec::new(),
            openings: Vec::new(),
            connectivity: Vec::new(),
            storeys: Vec::new(),
            slabs: Vec::new(),
            columns: Vec::new(),
        }
    }
}

/// A number as people write it in a message: `1e300`, not three hundred digits.
///
/// ```
/// assert_eq!(spacewise_model::number(1e300), "1e300");
/// assert_eq!(spacewise_model::number(0.25), "0.25");
/// ```
pub fn number(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-4..1e6).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// `Ok` when `v` is finite and in `[lo, hi]`; else the message configuration checks give,
/// naming `key` and the range.
///
/// ```
/// assert!(spacewise_model::within("a.b", 0.5, 0.0, 1.0).is_ok());
/// assert_eq!(spacewise_model::within("a.b", f64::NAN, 0.0, 1.0).unwrap_err(), "a.b must be a number from 0 to 1, not NaN");
/// ```
pub fn within(key: &str, v: f64, lo: f64, hi: f64) -> Result<(), String> {
    if v.is_finite() && (lo..=hi).contains(&v) {
        Ok(())
    } else {
        Err(format!(
            "{key} must be a number from {} to {}, not {}",
            number(lo),
            number(hi),
            number(v)
        ))
    }
}

/// The largest absolute coordinate or elevation (m) a model may hold: beyond any projected
/// CRS, and far enough from `f64`'s limits that areas, lengths and rounding stay finite.
pub const MAX_COORDINATE: f64 = 1e9;

/// The largest size (m) of one element: a wall's length, thickness or height, a space's
/// extent, an opening's size or offset. No building has a wall 10 km long.
pub const MAX_SIZE: f64 = 1e4;

/// Why a `model.json` could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    #[error("not a spacewise model: {0}")]
    Json(#[from] serde_json::Error),
    #[error("unsupported model schema {found:?}: expected {SCHEMA:?}")]
    Schema { found: String },
    #[error("units {0:?} are not supported: only metres (\"m\")")]
    Units(String),
    /// A value no building has; `at` names it as a path into the JSON (`walls[3].thickness`).
    #[error("{at} (id {id:?}) is {}: {rule}", number(*value))]
    Value {
        at: String,
        id: String,
        value: f64,
        rule: &'static str,
    },
    /// The storeys do not fit together (order, names, an element naming an unknown storey).
    #[error("{0}")]
    Storey(String),
}

impl Model {
    /// Pretty JSON in the `spacewise.model/1` contract, with coordinates rounded to 0.1 mm.
    pub fn to_json(&self) -> String {
        let mut v = serde_json::to_value(self).expect("model serialises");
        round_numbers(&mut v);
        let mut s = serde_json::to_string_pretty(&v).expect("value serialises");
        s.push('\n');
        s
    }

    /// Reads a model and checks its schema and units. Optional keys may be left out (`schema`,
    /// `units`, `adjacency`, a wall's `kind`, `spaces` and `base_elevation`, a space's `area`,
    /// `floor_elevation`, `height`, `reliability`; `storeys`, `slabs` and an element's `storey`,
    /// which files of one storey written before storeys were known lack); a missing area is
    /// computed from the polygon.
    pub fn from_json(text: &str) -> Result<Model, ModelError> {
        let mut m: Model = serde_json::from_str(text)?;
        for s in &mut m.spaces {
            if s.area == 0.0 {
                s.area = geom::area(&s.polygon).abs();
            }
        }
        if m.schema != SCHEMA {
            return Err(ModelError::Schema { found: m.schema });
        }
        if m.units != "m" {
            return Err(ModelError::Units(m.units));
        }
        m.validate()?;
        Ok(m)
    }

    /// Checks that every number is finite, every coordinate within [`MAX_COORDINATE`] and
    /// every size from 0 to [`MAX_SIZE`] (wall axes and space polygons spanning at most that),
    /// so that no writer or score meets a value that overflows.
    ///
    /// ```
    /// use spacewise_model::Model;
    /// let t = r#"{"walls": [{"id": "W1", "axis": [[0, 0], [4, 0]], "thickness": -0.2, "height": 3}]}"#;
    /// let e = Model::from_json(t).unwrap_err();
    /// assert_eq!(e.to_string(), "walls[0].thickness (id \"W1\") is -0.2: sizes are from 0 to 10000 m");
    /// ```
    pub fn validate(&self) -> Result<(), ModelError> {
        const COORD: &str = "coordinates are finite and at most 1e9 m from zero";
        const SIZE: &str = "sizes are from 0 to 10000 m";
        const SPAN: &str = "an element spans at most 10000 m";
        const SHARE: &str = "a share is from 0 to 1";
        let check = |at: String, id: &str, v: f64, ok: bool, rule| {
            if ok {
                Ok(())
            } else {
                Err(ModelError::Value {
                    at,
                    id: id.to_string(),
                    value: v,
                    rule,
                })
            }
        };
        let coord = |v: f64| v.is_finite() && v.abs() <= MAX_COORDINATE;
        let size = |v: f64| v.is_finite() && (0.0..=MAX_SIZE).contains(&v);
        let span = |pts: &[[f64; 2]]| {
            let lo = pts
                .iter()
                .fold([f64::INFINITY; 2], |a, p| [a[0].min(p[0]), a[1].min(p[1])]);
            let hi = pts.iter().fold([f64::NEG_INFINITY; 2], |a, p| {
                [a[0].max(p[0]), a[1].max(p[1])]
            });
            (hi[0] - lo[0]).max(hi[1] - lo[1])
        };
        for (k, s) in self.spaces.iter().enumerate() {
            let at = |f: &str| format!("spaces[{k}].{f}");
            for (i, p) in s.polygon.iter().enumerate() {
                for (c, v) in p.iter().enumerate() {
                    check(
                        at(&format!("polygon[{i}][{c}]")),
                        &s.id,
                        *v,
                        coord(*v),
                        COORD,
                    )?;
                }
            }
            let w = span(&s.polygon);
            check(
                at("polygon"),
                &s.id,
                w,
                s.polygon.is_empty() || w <= MAX_SIZE,
                SPAN,
            )?;
            check(
                at("floor_elevation"),
                &s.id,
                s.floor_elevation,
                coord(s.floor_elevation),
                COORD,
            )?;
            check(at("height"), &s.id, s.height, size(s.height), SIZE)?;
            check(
                at("area"),
                &s.id,
                s.area,
                s.area.is_finite() && s.area >= 0.0,
                SIZE,
            )?;
            check(
                at("reliability"),
                &s.id,
                s.reliability,
                (0.0..=1.0).contains(&s.reliability),
                SHARE,
            )?;
        }
        for (k, w) in self.walls.iter().enumerate() {
            let at = |f: &str| format!("walls[{k}].{f}");
            for (i, p) in w.axis.iter().enumerate() {
                for (c, v) in p.iter().enumerate() {
                    check(at(&format!("axis[{i}][{c}]")), &w.id, *v, coord(*v), COORD)?;
                }
            }
            let l = w.length();
            check(at("axis"), &w.id, l, l <= MAX_SIZE, SPAN)?;
            check(at("thickness"), &w.id, w.thickness, size(w.thickness), SIZE)?;
            check(at("height"), &w.id, w.height, size(w.height), SIZE)?;
            check(
                at("base_elevation"),
                &w.id,
                w.base_elevation,
                coord(w.base_elevation),
                COORD,
            )?;
            if let Some(e) = &w.evidence {
                check(
                    at("evidence.residual"),
                    &w.id,
                    e.residual,
                    size(e.residual),
                    SIZE,
                )?;
            }
        }
        for (k, o) in self.openings.iter().enumerate() {
            let at = |f: &str| format!("openings[{k}].{f}");
            for (f, v) in [
                ("offset", o.offset),
                ("width", o.width),
                ("height", o.height),
                ("sill", o.sill),
            ] {
                check(at(f), &o.id, v, size(v), SIZE)?;
            }
            if let Some(e) = &o.evidence {
                check(
                    at("evidence.empty_share"),
                    &o.id,
                    e.empty_share,
                    (0.0..=1.0).contains(&e.empty_share),
                    SHARE,
                )?;
            }
        }
        self.validate_storeys()
    }

    /// The storeys and slabs: numbers as [`Model::validate`] checks them, storeys indexed 0, 1,
    /// ... in order of elevation with names used once, and every element's and slab's storey
    /// one of them.
    fn validate_storeys(&self) -> Result<(), ModelError> {
        const COORD: &str = "coordinates are finite and at most 1e9 m from zero";
        const SIZE: &str = "sizes are from 0 to 10000 m";
        let bad = |at: String, id: &str, value: f64, rule| ModelError::Value {
            at,
            id: id.to_string(),
            value,
            rule,
        };
        let coord = |v: f64| v.is_finite() && v.abs() <= MAX_COORDINATE;
        let size = |v: f64| v.is_finite() && (0.0..=MAX_SIZE).contains(&v);
        for (k, s) in self.storeys.iter().enumerate() {
            if !coord(s.elevation) {
                return Err(bad(
                    format!("storeys[{k}].elevation"),
                    &s.name,
                    s.elevation,
                    COORD,
                ));
            }
            if !size(s.height) {
                return Err(bad(format!("storeys[{k}].height"), &s.name, s.height, SIZE));
            }
            if s.index != k {
                return Err(ModelError::Storey(format!(
                    "storeys[{k}] (name {:?}) has index {}: storeys are indexed 0, 1, ... in order",
                    s.name, s.index
                )));
            }
            if k > 0 && s.elevation < self.storeys[k - 1].elevation {
                return Err(ModelError::Storey(format!(
                    "storeys[{k}] (name {:?}) lies below storeys[{}]: storeys are listed lowest first",
                    s.name,
                    k - 1
                )));
            }
            if self.storeys[..k].iter().any(|o| o.name == s.name) {
                return Err(ModelError::Storey(format!(
                    "storeys[{k}]: the name {:?} is used twice",
                    s.name
                )));
            }
        }
        let known = |name: &Option<String>, at: String, id: &str| match name {
            Some(n) if !self.storeys.iter().any(|s| &s.name == n) => Err(ModelError::Storey(
                format!("{at} (id {id:?}) names storey {n:?}, which is not in storeys[]"),
            )),
            _ => Ok(()),
        };
        for (k, s) in self.spaces.iter().enumerate() {
            known(&s.storey, format!("spaces[{k}].storey"), &s.id)?;
        }
        for (k, w) in self.walls.iter().enumerate() {
            known(&w.storey, format!("walls[{k}].storey"), &w.id)?;
        }
        for (k, o) in self.openings.iter().enumerate() {
            known(&o.storey, format!("openings[{k}].storey"), &o.id)?;
        }
        for (k, s) in self.slabs.iter().enumerate() {
            let at = |f: &str| format!("slabs[{k}].{f}");
            known(&Some(s.storey.clone()), at("storey"), &s.id)?;
            for (i, p) in s.polygon.iter().enumerate() {
                for (c, v) in p.iter().enumerate() {
                    if !coord(*v) {
                        return Err(bad(at(&format!("polygon[{i}][{c}]")), &s.id, *v, COORD));
                    }
                }
            }
            if !coord(s.top) {
                return Err(bad(at("top"), &s.id, s.top, COORD));
            }
            if !size(s.thickness) {
                return Err(bad(at("thickness"), &s.id, s.thickness, SIZE));
            }
        }
        for (k, c) in self.columns.iter().enumerate() {
            let at = |f: &str| format!("columns[{k}].{f}");
            known(&c.storey, at("storey"), &c.id)?;
            for (i, p) in c.polygon.iter().enumerate() {
                for (j, v) in p.iter().enumerate() {
                    if !coord(*v) {
                        return Err(bad(at(&format!("polygon[{i}][{j}]")), &c.id, *v, COORD));
                    }
                }
            }
            if !coord(c.base_elevation) {
                return Err(bad(at("base_elevation"), &c.id, c.base_elevation, COORD));
            }
            if !size(c.height) {
                return Err(bad(at("height"), &c.id, c.height, SIZE));
            }
        }
        Ok(())
    }

    /// The storey an element named `storey` is on: that storey, or, for elements that name
    /// none, the highest storey whose elevation is at most `z` (+ 0.5 m), else the lowest.
    pub fn storey_of(&self, storey: Option<&str>, z: f64) -> Option<&Storey> {
        if let Some(n) = storey {
            if let Some(s) = self.storeys.iter().find(|s| s.name == n) {
                return Some(s);
            }
        }
        self.storeys
            .iter()
            .rev()
            .find(|s| s.elevation <= z + 0.5)
            .or(self.storeys.first())
    }

    /// The part of the model on one storey (its spaces, walls, openings, connectivity and
    /// slabs, and that storey alone in `storeys`); elements naming no storey are placed by
    /// [`Model::storey_of`].
    pub fn storey_part(&self, name: &str) -> Model {
        let on = |s: Option<&String>, z: f64| {
            self.storey_of(s.map(|s| s.as_str()), z)
                .is_some_and(|s| s.name == name)
        };
        let spaces: Vec<Space> = self
            .spaces
            .iter()
            .filter(|s| on(s.storey.as_ref(), s.floor_elevation))
            .cloned()
            .collect();
        let walls: Vec<Wall> = self
            .walls
            .iter()
            .filter(|w| on(w.storey.as_ref(), w.base_elevation))
            .cloned()
            .collect();
        let openings: Vec<Opening> = self
            .openings
            .iter()
            .filter(|o| walls.iter().any(|w| w.id == o.wall))
            .cloned()
            .collect();
        let labels: Vec<&Label> = spaces.iter().map(|s| &s.source_label).collect();
        Model {
            adjacency: self
                .adjacency
                .iter()
                .filter(|[a, b]| labels.contains(&a) && labels.contains(&b))
                .cloned()
                .collect(),
            connectivity: self
                .connectivity
                .iter()
                .filter(|c| openings.iter().any(|o| o.id == c.door))
                .cloned()
                .collect(),
            storeys: self
                .storeys
                .iter()
                .filter(|s| s.name == name)
                .cloned()
                .collect(),
            slabs: self
                .slabs
                .iter()
                .filter(|s| s.storey == name)
                .cloned()
                .collect(),
            columns: self
                .columns
                .iter()
                .filter(|c| on(c.storey.as_ref(), c.base_elevation))
                .cloned()
                .collect(),
            spaces,
            walls,
            openings,
            ..Model::default()
        }
    }

    /// The space with this id.
    pub fn space(&self, id: &str) -> Option<&Space> {
        self.spaces.iter().find(|s| s.id == id)
    }

    /// The wall with this id.
    pub fn wall(&self, id: &str) -> Option<&Wall> {
        self.walls.iter().find(|w| w.id == id)
    }

    /// The solid parts of a wall around its openings (see [`geom::wall_pieces`]). Looks through
    /// every opening: for all walls, [`Model::openings_by_wall`] and [`Wall::pieces`].
    pub fn wall_pieces(&self, w: &Wall) -> Vec<[f64; 4]> {
        let own: Vec<&Opening> = self.openings.iter().filter(|o| o.wall == w.id).collect();
        w.pieces(&own)
    }

    /// Each wall's openings by wall id, in the openings' order, gathered in one pass.
    ///
    /// ```
    /// use spacewise_model::{Model, Opening, OpeningKind};
    /// let mut m = Model::default();
    /// let door = |id: &str, wall: &str| Opening { id: id.into(), wall: wall.into(),
    ///     kind: OpeningKind::Door, offset: 1.0, width: 0.9, height: 2.1, sill: 0.0,
    ///     spaces: vec![], evidence: None, storey: None };
    /// m.openings = vec![door("O1", "W2"), door("O2", "W1"), door("O3", "W2")];
    /// let by = m.openings_by_wall();
    /// assert_eq!(by["W2"].iter().map(|o| o.id.as_str()).collect::<Vec<_>>(), ["O1", "O3"]);
    /// ```
    pub fn openings_by_wall(&self) -> BTreeMap<&str, Vec<&Opening>> {
        let mut out: BTreeMap<&str, Vec<&Opening>> = BTreeMap::new();
        for o in &self.openings {
            out.entry(o.wall.as_str()).or_default().push(o);
        }
        out
    }

    /// The door connectivity of the openings: one entry per door, joining its one or two
    /// spaces (a door with one space leads outside), in the openings' order.
    ///
    /// ```
    /// use spacewise_model::{Model, Opening, OpeningKind};
    /// let mut m = Model::default();
    /// m.openings.push(Opening { id: "O1".into(), wall: "W1".into(), kind: OpeningKind::Door,
    ///     offset: 1.0, width: 0.9, height: 2.1, sill: 0.0, spaces: vec!["S1".into(), "S2".into()],
    ///     evidence: None, storey: None });
    /// let c = m.derive_connectivity();
    /// assert_eq!(c[0].spaces, ["S1", "S2"]);
    /// assert!(!c[0].exterior);
    /// ```
    pub fn derive_connectivity(&self) -> Vec<Connection> {
        self.openings
            .iter()
            .filter(|o| o.kind == OpeningKind::Door && !o.spaces.is_empty())
            .map(|o| Connection {
                door: o.id.clone(),
                spaces: o.spaces.clone(),
                exterior: o.spaces.len() == 1,
            })
            .collect()
    }
}

/// Rounds every float in a JSON value to 1e-4 so that output is stable and readable.
fn round_numbers(v: &mut serde_json::Value) {
    match v {
        serde_json::Value::Number(n) if n.is_f64() => {
            if let Some(f) = n.as_f64() {
                let r = (f * 1e4).round() / 1e4;
                let r = if r == 0.0 { 0.0 } else { r };
                if let Some(num) = serde_json::Number::from_f64(r) {
                    *n = num;
                }
            }
        }
        serde_json::Value::Array(a) => a.iter_mut().for_each(round_numbers),
        serde_json::Value::Object(o) => o.values_mut().for_each(round_numbers),
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_parse_as_numbers_or_names() {
        assert_eq!(Label::parse("9"), Label::Int(9));
        assert_eq!(Label::parse("9.0"), Label::Int(9));
        assert_eq!(Label::parse("Room 1"), Label::Text("Room 1".into()));
        assert_eq!(Label::parse("Room 12").trailing_number(), Some(12));
        assert_eq!(Label::parse("hall").trailing_number(), None);
    }

    #[test]
    fn json_round_trips_and_checks_schema() {
        let mut m = Model::default();
        m.spaces.push(Space::new(
            "S1",
            Label::Text("Room 1".into()),
            vec![[0.0, 0.0], [0.0, 3.0], [4.0, 3.0], [4.0, 0.0]],
            0.0,
            2.7,
        ));
        assert!(
            geom::area(&m.spaces[0].polygon) > 0.0,
            "made counter-clockwise"
        );
        let back = Model::from_json(&m.to_json()).unwrap();
        assert_eq!(back, m);
        let bad = m.to_json().replace(SCHEMA, "other/1");
        assert!(matches!(
            Model::from_json(&bad),
            Err(ModelError::Schema { .. })
        ));
    }

    /// Issue 14: model.json values that made exporters write `null` and `inf`, or made `eval`
    /// size a grid of terabytes, are refused with the place named.
    #[test]
    fn absurd_values_are_refused_with_their_place() {
        let wall = |axis: &str, t: &str| {
            format!(
                r#"{{"walls": [{{"id": "W1", "axis": {axis}, "thickness": {t}, "height": 3}}]}}"#
            )
        };
        for (text, at) in [
            (wall("[[0, 0], [1e300, 0]]", "0.2"), "walls[0].axis[1][0]"),
            (wall("[[0, 0], [1e8, 0]]", "0.2"), "walls[0].axis "),
            (wall("[[0, 0], [4, 0]]", "1e300"), "walls[0].thickness"),
            (
                r#"{"spaces": [{"id": "S1", "source_label": 1, "polygon": [[0, 0], [1e9, 0], [0, 1]], "height": 3}]}"#.to_string(),
                "spaces[0].polygon ",
            ),
            (
                r#"{"spaces": [{"id": "S1", "source_label": 1, "polygon": [[0, 0], [1, 0], [0, 1]], "height": -3}]}"#.to_string(),
                "spaces[0].height",
            ),
        ] {
            let e = Model::from_json(&text).unwrap_err().to_string();
            assert!(e.starts_with(at), "{at}: {e}");
        }
        assert!(Model::from_json(&wall("[[0, 0], [4, 0]]", "1e999")).is_err());
    }
}
