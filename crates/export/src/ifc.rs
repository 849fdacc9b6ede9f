//! IFC4 output: walls, spaces, openings, space boundaries and wall joins, for every BIM program.
//!
//! The model is written near the origin: when its coordinates are georeferenced (beyond 10 km)
//! an `IfcMapConversion` carries the offset and the building's rotation to an `IfcProjectedCRS`,
//! so viewers keep full precision. GlobalIds are derived from the model's content and each
//! element's id, and the header's timestamp is fixed (or `SOURCE_DATE_EPOCH`), so the same model
//! gives a byte-identical file.
//!
//! Per wall: an `IfcWall` named by its id, with an `Axis` (2D polyline) and a `Body`
//! (`IfcExtrudedAreaSolid` of a rectangle centred on the axis), a wall type per distinct kind and
//! thickness ("Interior 150 mm") with its `IfcMaterialLayerSet`, an `IfcMaterialLayerSetUsage`,
//! `Pset_WallCommon` (IsExternal), `Qto_WallBaseQuantities` and `Spacewise_WallEvidence` (how
//! thickness and height were obtained). Per space: an `IfcSpace` named by its input label,
//! extruded from its polygon, with `Qto_SpaceBaseQuantities`. `IfcRelSpaceBoundary` ties each
//! space to the walls that bound it; `IfcRelConnectsPathElements` keeps joined walls joined.
//!
//! Per opening: an `IfcOpeningElement` voiding its wall (`IfcRelVoidsElement`), so the wall's
//! body shows the hole in every viewer, filled (`IfcRelFillsElement`) by an `IfcDoor` or
//! `IfcWindow` with its overall width and height and a panel for a body, typed by size
//! (`IfcDoorType`/`IfcWindowType` "Door 90 x 210 cm"), with `Pset_DoorCommon` or
//! `Pset_WindowCommon` (IsExternal) and `Qto_DoorBaseQuantities`/`Qto_WindowBaseQuantities`.
//! Walls carry their net side area and volume; doors are space boundaries of the spaces they
//! connect.

use crate::step::{e, f, guid, r, reals, refs, s, StepFile, Value};
use spacewise_model::index::{Segment, SegmentIndex};
use spacewise_model::{geom, Model, OpeningKind, SlabKind, Source, Wall, WallKind};
use std::collections::BTreeMap;

/// Options of the IFC writer.
#[derive(Debug, Clone)]
pub struct IfcOptions {
    pub project_name: String,
    /// Name of the projected CRS of georeferenced models (e.g. `EPSG:25832`).
    pub crs_name: String,
    /// The header's timestamp (ISO 8601).
    pub timestamp: String,
    /// File name written into the header.
    pub file_name: String,
}

impl Default for IfcOptions {
    fn default() -> Self {
        let timestamp = std::env::var("SOURCE_DATE_EPOCH")
            .ok()
            .and_then(|v| v.parse::<i64>().ok())
            .map(iso8601)
            .unwrap_or_else(|| "1970-01-01T00:00:00".into());
        IfcOptions {
            project_name: "spacewise".into(),
            crs_name: "EPSG:25832".into(),
            timestamp,
            file_name: "model.ifc".into(),
        }
    }
}

impl IfcOptions {
    /// The options every command writes with: `file_name` in the header, georeferenced models
    /// in the projected CRS `crs`, the rest by default.
    pub fn named(file_name: &str, crs: &str) -> IfcOptions {
        IfcOptions {
            crs_name: crs.to_string(),
            file_name: file_name.to_string(),
            ..Default::default()
        }
    }
}

/// Seconds since 1970 as `YYYY-MM-DDThh:mm:ss` (UTC).
fn iso8601(secs: i64) -> String {
    let days = secs.div_euclid(86_400);
    let rem = secs.rem_euclid(86_400);
    // Civil from days (Howard Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let y = yoe + era * 400;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = if m <= 2 { y + 1 } else { y };
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

/// Where the file's local frame sits in the model's world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    pub origin: [f64; 3],
    /// Rotation of the local x axis from world east (radians).
    pub angle: f64,
    pub georeferenced: bool,
}

impl Placement {
    /// Georeferenced models (beyond 10 km) move to a whole-metre origin and the building's axes.
    pub fn of(m: &Model) -> Placement {
        let pts: Vec<[f64; 2]> = m
            .walls
            .iter()
            .flat_map(|w| w.axis)
            .chain(m.spaces.iter().flat_map(|s| s.polygon.iter().copied()))
            .collect();
        let far = pts
            .iter()
            .any(|p| p[0].abs() > 10_000.0 || p[1].abs() > 10_000.0);
        if !far {
            return Placement {
                origin: [0.0; 3],
                angle: 0.0,
                georeferenced: false,
            };
        }
        let x0 = pts
            .iter()
            .map(|p| p[0])
            .fold(f64::INFINITY, f64::min)
            .floor();
        let y0 = pts
            .iter()
            .map(|p| p[1])
            .fold(f64::INFINITY, f64::min)
            .floor();
        let z0 = m
            .spaces
            .iter()
            .map(|s| s.floor_elevation)
            .chain(m.walls.iter().map(|w| w.base_elevation))
            .fold(f64::INFINITY, f64::min);
        let z0 = if z0.is_finite() { z0.floor() } else { 0.0 };
        // The longest wall's direction, modulo 90 degrees.
        let angle = m
            .walls
            .iter()
            .max_by(|a, b| a.length().total_cmp(&b.length()).then(b.id.cmp(&a.id)))
            .map(|w| {
                let a = (w.axis[1][1] - w.axis[0][1]).atan2(w.axis[1][0] - w.axis[0][0]);
                let q = std::f64::consts::FRAC_PI_2;
                let a = a.rem_euclid(q);
                if a > q / 2.0 {
                    a - q
                } else {
                    a
                }
            })
            .unwrap_or(0.0);
        Placement {
            origin: [x0, y0, z0],
            angle,
            georeferenced: true,
        }
    }

    pub fn local(&self, p: [f64; 2]) -> [f64; 2] {
        geom::Frame {
            origin: [self.origin[0], self.origin[1]],
            angle: self.angle,
        }
        .to_local(p)
    }
}

struct Ctx {
    f: StepFile,
    key: String,
    origin3: usize,
    z: usize,
    x: usize,
    body: usize,
    axis: usize,
}

impl Ctx {
    fn guid(&self, what: &str) -> Value {
        s(&guid(&format!("{}/{what}", self.key)))
    }
    fn point3(&mut self, p: [f64; 3]) -> usize {
        self.f.add("IFCCARTESIANPOINT", vec![reals(&p)])
    }
    fn point2(&mut self, p: [f64; 2]) -> usize {
        self.f.add("IFCCARTESIANPOINT", vec![reals(&p)])
    }
    fn dir3(&mut self, d: [f64; 3]) -> usize {
        self.f.add("IFCDIRECTION", vec![reals(&d)])
    }
    fn placement(&mut self, rel: Option<usize>, at: [f64; 3], xdir: Option<[f64; 2]>) -> usize {
        let p = self.point3(at);
        let xd = xdir.map(|d| self.dir3([d[0], d[1], 0.0]));
        let ax = self.f.add(
            "IFCAXIS2PLACEMENT3D",
            vec![
                r(p),
                xd.map(|_| r(self.z)).unwrap_or(Value::Null),
                xd.map(r).unwrap_or(Value::Null),
            ],
        );
        self.f.add(
            "IFCLOCALPLACEMENT",
            vec![rel.map(r).unwrap_or(Value::Null), r(ax)],
        )
    }
    /// A `Body` representation: `profile` extruded along z by `depth`.
    fn body(&mut self, profile: usize, depth: f64) -> usize {
        let at = self.f.add(
            "IFCAXIS2PLACEMENT3D",
            vec![r(self.origin3), Value::Null, Value::Null],
        );
        let solid = self.f.add(
            "IFCEXTRUDEDAREASOLID",
            vec![r(profile), r(at), r(self.z), f(depth)],
        );
        self.f.add(
            "IFCSHAPEREPRESENTATION",
            vec![r(self.body), s("Body"), s("SweptSolid"), refs(&[solid])],
        )
    }
    /// The shape of a plan polygon (world coordinates, made local by `place`) extruded up by
    /// `depth`: a closed polyline profile and its body.
    fn prism(&mut self, polygon: &[[f64; 2]], place: &Placement, depth: f64) -> usize {
        let mut pts: Vec<usize> = polygon
            .iter()
            .map(|p| self.point2(place.local(*p)))
            .collect();
        if let Some(&first) = pts.first() {
            pts.push(first);
        }
        let line = self.f.add("IFCPOLYLINE", vec![refs(&pts)]);
        let prof = self.f.add(
            "IFCARBITRARYCLOSEDPROFILEDEF",
            vec![e("AREA"), Value::Null, r(line)],
        );
        let rep = self.body(prof, depth);
        self.shape(&[rep])
    }

    fn shape(&mut self, reps: &[usize]) -> usize {
        self.f.add(
            "IFCPRODUCTDEFINITIONSHAPE",
            vec![Value::Null, Value::Null, refs(reps)],
        )
    }
    /// An IfcProduct: GlobalId (from `key`), no owner history, `name`, no description or object
    /// type, its placement and shape, then the entity's own attributes.
    fn product(
        &mut self,
        entity: &str,
        key: &str,
        name: &str,
        placement: usize,
        shape: Option<usize>,
        own: Vec<Value>,
    ) -> usize {
        let mut v = vec![
            self.guid(key),
            Value::Null,
            s(name),
            Value::Null,
            Value::Null,
            r(placement),
            shape.map(r).unwrap_or(Value::Null),
        ];
        v.extend(own);
        self.f.add(entity, v)
    }
    /// An element type (`IFCWALLTYPE`, ...) named `name`, with its own attributes after the
    /// nine every IfcElementType has, assigned to `objects`.
    fn element_type(
        &mut self,
        entity: &str,
        name: &str,
        own: Vec<Value>,
        objects: &[usize],
    ) -> usize {
        let mut v = vec![self.guid(&format!("type/{name}")), Value::Null, s(name)];
        v.extend(std::iter::repeat_n(Value::Null, 6));
        v.extend(own);
        let ty = self.f.add(entity, v);
        self.rel(
            "IFCRELDEFINESBYTYPE",
            &format!("type/{name}/rel"),
            vec![refs(objects), r(ty)],
        );
        ty
    }

    /// A type of one material layer `t` thick: the layer, its set named `name`, the set's usage
    /// (`axis` AXIS2 for walls, AXIS3 for slabs, the layer starting `offset` from the
    /// reference line), the element type `entity` with its own attributes `own` assigned to
    /// `objects`, the set associated with the type and the usage with the objects.
    #[allow(clippy::too_many_arguments)]
    fn layered_type(
        &mut self,
        entity: &str,
        name: &str,
        own: Vec<Value>,
        objects: &[usize],
        material: usize,
        t: f64,
        axis: &'static str,
        offset: f64,
    ) {
        let layer = self.f.add(
            "IFCMATERIALLAYER",
            vec![
                r(material),
                f(t),
                Value::Null,
                Value::Null,
                Value::Null,
                Value::Null,
                Value::Null,
            ],
        );
        let set = self.f.add(
            "IFCMATERIALLAYERSET",
            vec![refs(&[layer]), s(name), Value::Null],
        );
        let usage = self.f.add(
            "IFCMATERIALLAYERSETUSAGE",
            vec![r(set), e(axis), e("POSITIVE"), f(offset), Value::Null],
        );
        let ty = self.element_type(entity, name, own, objects);
        self.rel(
            "IFCRELASSOCIATESMATERIAL",
            &format!("type/{name}/mat"),
            vec![refs(&[ty]), r(set)],
        );
        self.rel(
            "IFCRELASSOCIATESMATERIAL",
            &format!("type/{name}/usage"),
            vec![refs(objects), r(usage)],
        );
    }

    fn rel(&mut self, kind: &str, what: &str, mut attrs: Vec<Value>) -> usize {
        let mut v = vec![self.guid(what), Value::Null, Value::Null, Value::Null];
        v.append(&mut attrs);
        self.f.add(kind, v)
    }
    fn pset(&mut self, owner: &str, name: &str, props: Vec<(&str, Value)>, objects: &[usize]) {
        let ids: Vec<usize> = props
            .into_iter()
            .map(|(n, v)| {
                self.f.add(
                    "IFCPROPERTYSINGLEVALUE",
                    vec![s(n), Value::Null, v, Value::Null],
                )
            })
            .collect();
        let g = self.guid(&format!("{owner}/{name}"));
        let ps = self.f.add(
            "IFCPROPERTYSET",
            vec![g, Value::Null, s(name), Value::Null, refs(&ids)],
        );
        self.rel(
            "IFCRELDEFINESBYPROPERTIES",
            &format!("{owner}/{name}/rel"),
            vec![refs(objects), r(ps)],
        );
    }
    fn quantities(
        &mut self,
        owner: &str,
        name: &str,
        q: Vec<(&'static str, &str, f64)>,
        object: usize,
    ) {
        let ids: Vec<usize> = q
            .into_iter()
            .map(|(kind, n, v)| {
                self.f.add(
                    kind,
                    vec![s(n), Value::Null, Value::Null, f(v), Value::Null],
                )
            })
            .collect();
        let g = self.guid(&format!("{owner}/{name}"));
        let eq = self.f.add(
            "IFCELEMENTQUANTITY",
            vec![
                g,
                Value::Null,
                s(name),
                Value::Null,
                Value::Null,
                refs(&ids),
            ],
        );
        self.rel(
            "IFCRELDEFINESBYPROPERTIES",
            &format!("{owner}/{name}/rel"),
            vec![refs(&[object]), r(eq)],
        );
    }
}

fn typed(t: &'static str, v: Value) -> Value {
    Value::Typed(t, Box::new(v))
}

fn source(v: Source) -> &'static str {
    match v {
        Source::Measured => "measured",
        Source::Assumed => "assumed",
    }
}

/// The IFC4 file of a model, [sanitized](crate::sanitize) first.
pub fn write(m: &Model, opts: &IfcOptions) -> String {
    let clean = crate::sanitize::sanitize(m);
    let m = &clean.model;
    let place = Placement::of(m);
    let key = guid(&m.to_json());
    let mut c = Ctx {
        f: StepFile::new(&opts.file_name, &opts.timestamp, "IFC4"),
        key,
        origin3: 0,
        z: 0,
        x: 0,
        body: 0,
        axis: 0,
    };
    c.origin3 = c.point3([0.0, 0.0, 0.0]);
    c.z = c.dir3([0.0, 0.0, 1.0]);
    c.x = c.dir3([1.0, 0.0, 0.0]);
    let world =
        c.f.add("IFCAXIS2PLACEMENT3D", vec![r(c.origin3), r(c.z), r(c.x)]);
    let north = c.f.add("IFCDIRECTION", vec![reals(&[0.0, 1.0])]);
    let ctx = c.f.add(
        "IFCGEOMETRICREPRESENTATIONCONTEXT",
        vec![
            Value::Null,
            s("Model"),
            Value::Int(3),
            f(1e-5),
            r(world),
            r(north),
        ],
    );
    c.body = c.f.add(
        "IFCGEOMETRICREPRESENTATIONSUBCONTEXT",
        vec![
            s("Body"),
            s("Model"),
            Value::Derived,
            Value::Derived,
            Value::Derived,
            Value::Derived,
            r(ctx),
            Value::Null,
            e("MODEL_VIEW"),
            Value::Null,
        ],
    );
    c.axis = c.f.add(
        "IFCGEOMETRICREPRESENTATIONSUBCONTEXT",
        vec![
            s("Axis"),
            s("Model"),
            Value::Derived,
            Value::Derived,
            Value::Derived,
            Value::Derived,
            r(ctx),
            Value::Null,
            e("GRAPH_VIEW"),
            Value::Null,
        ],
    );
    let units: Vec<usize> = [
        ("LENGTHUNIT", "METRE"),
        ("AREAUNIT", "SQUARE_METRE"),
        ("VOLUMEUNIT", "CUBIC_METRE"),
        ("PLANEANGLEUNIT", "RADIAN"),
    ]
    .iter()
    .map(|(u, n)| {
        c.f.add("IFCSIUNIT", vec![Value::Derived, e(u), Value::Null, e(n)])
    })
    .collect();
    let ua = c.f.add("IFCUNITASSIGNMENT", vec![refs(&units)]);
    let g = c.guid("project");
    let project = c.f.add(
        "IFCPROJECT",
        vec![
            g,
            Value::Null,
            s(&opts.project_name),
            Value::Null,
            Value::Null,
            Value::Null,
            Value::Null,
            refs(&[ctx]),
            r(ua),
        ],
    );
    if place.georeferenced {
        let crs = c.f.add(
            "IFCPROJECTEDCRS",
            vec![
                s(&opts.crs_name),
                Value::Null,
                Value::Null,
                Value::Null,
                Value::Null,
                Value::Null,
                Value::Null,
            ],
        );
        c.f.add(
            "IFCMAPCONVERSION",
            vec![
                r(ctx),
                r(crs),
                f(place.origin[0]),
                f(place.origin[1]),
                f(place.origin[2]),
                f(place.angle.cos()),
                f(place.angle.sin()),
                f(1.0),
            ],
        );
    }
    let site_pl = c.placement(None, [0.0; 3], None);
    let g = c.guid("site");
    let site = c.f.add(
        "IFCSITE",
        vec![
            g,
            Value::Null,
            s("Site"),
            Value::Null,
            Value::Null,
            r(site_pl),
            Value::Null,
            Value::Null,
            e("ELEMENT"),
            Value::Null,
            Value::Null,
            Value::Null,
            Value::Null,
            Value::Null,
        ],
    );
    let bld_pl = c.placement(Some(site_pl), [0.0; 3], None);
    let g = c.guid("building");
    let building = c.f.add(
        "IFCBUILDING",
        vec![
            g,
            Value::Null,
            s("Building"),
            Value::Null,
            Value::Null,
            r(bld_pl),
            Value::Null,
            Value::Null,
            e("ELEMENT"),
            Value::Null,
            Value::Null,
            Value::Null,
        ],
    );
    // The storeys, lowest first: the model's, or one holding everything (files written before
    // storeys were known), named and keyed as this writer always named it.
    let levels: Vec<(String, String, f64)> = if m.storeys.is_empty() {
        let elevation = m
            .spaces
            .iter()
            .map(|s| s.floor_elevation)
            .chain(m.walls.iter().map(|w| w.base_elevation))
            .fold(f64::INFINITY, f64::min);
        let elevation = if elevation.is_finite() {
            elevation - place.origin[2]
        } else {
            0.0
        };
        vec![("Storey".into(), "storey".into(), elevation)]
    } else {
        let mut v: Vec<&spacewise_model::Storey> = m.storeys.iter().collect();
        v.sort_by(|a, b| a.elevation.total_cmp(&b.elevation));
        v.iter()
            .map(|s| {
                (
                    s.name.clone(),
                    format!("storey/{}", s.name),
                    s.elevation - place.origin[2],
                )
            })
            .collect()
    };
    let mut storey_pls = Vec::new();
    let mut storeys = Vec::new();
    for (name, key, elevation) in &levels {
        let pl = c.placement(Some(bld_pl), [0.0, 0.0, *elevation], None);
        let g = c.guid(key);
        storeys.push(c.f.add(
            "IFCBUILDINGSTOREY",
            vec![
                g,
                Value::Null,
                s(name),
                Value::Null,
                Value::Null,
                r(pl),
                Value::Null,
                Value::Null,
                e("ELEMENT"),
                f(*elevation),
            ],
        ));
        storey_pls.push(pl);
    }
    // Which storey an element is on (by the storey it names, else by its height).
    let level_of = |name: Option<&String>, z: f64| -> usize {
        m.storey_of(name.map(|n| n.as_str()), z)
            .and_then(|st| levels.iter().position(|l| l.0 == st.name))
            .unwrap_or(0)
    };
    c.rel(
        "IFCRELAGGREGATES",
        "agg/project",
        vec![r(project), refs(&[site])],
    );
    c.rel(
        "IFCRELAGGREGATES",
        "agg/site",
        vec![r(site), refs(&[building])],
    );
    c.rel(
        "IFCRELAGGREGATES",
        "agg/building",
        vec![r(building), refs(&storeys)],
    );
    let z_of = |k: usize, z: f64| z - place.origin[2] - levels[k].2;

    // Walls, with the side area their openings take.
    let mut opening_area: BTreeMap<&str, f64> = BTreeMap::new();
    for o in &m.openings {
        *opening_area.entry(o.wall.as_str()).or_default() += o.width * o.height;
    }
    let mut wall_ids: BTreeMap<&str, usize> = BTreeMap::new();
    let mut wall_pl: BTreeMap<&str, usize> = BTreeMap::new();
    let mut wall_level: BTreeMap<&str, usize> = BTreeMap::new();
    let mut groups: BTreeMap<(bool, i64), Vec<(usize, f64)>> = BTreeMap::new();
    for w in &m.walls {
        let (a, b) = (place.local(w.axis[0]), place.local(w.axis[1]));
        let len = geom::dist(a, b);
        let u = if len > 0.0 {
            [(b[0] - a[0]) / len, (b[1] - a[1]) / len]
        } else {
            [1.0, 0.0]
        };
        let k = level_of(w.storey.as_ref(), w.base_elevation);
        let pl = c.placement(
            Some(storey_pls[k]),
            [a[0], a[1], z_of(k, w.base_elevation)],
            Some(u),
        );
        let p0 = c.point2([0.0, 0.0]);
        let p1 = c.point2([len, 0.0]);
        let line = c.f.add("IFCPOLYLINE", vec![refs(&[p0, p1])]);
        let axis_rep = c.f.add(
            "IFCSHAPEREPRESENTATION",
            vec![r(c.axis), s("Axis"), s("Curve2D"), refs(&[line])],
        );
        let centre = c.point2([len / 2.0, 0.0]);
        let p2 = c.f.add("IFCAXIS2PLACEMENT2D", vec![r(centre), Value::Null]);
        let prof = c.f.add(
            "IFCRECTANGLEPROFILEDEF",
            vec![e("AREA"), Value::Null, r(p2), f(len), f(w.thickness)],
        );
        let body_rep = c.body(prof, w.height);
        let shape = c.shape(&[axis_rep, body_rep]);
        let id = c.product(
            "IFCWALL",
            &format!("wall/{}", w.id),
            &w.id,
            pl,
            Some(shape),
            vec![s(&w.id), e("STANDARD")],
        );
        wall_ids.insert(&w.id, id);
        wall_pl.insert(&w.id, pl);
        wall_level.insert(&w.id, k);
        let ext = w.kind == WallKind::Exterior;
        groups
            .entry((ext, (w.thickness * 1000.0).round() as i64))
            .or_default()
            .push((id, w.thickness));
        c.pset(
            &format!("wall/{}", w.id),
            "Pset_WallCommon",
            vec![
                ("IsExternal", typed("IFCBOOLEAN", Value::Bool(ext))),
                ("Reference", typed("IFCIDENTIFIER", s(&w.id))),
            ],
            &[id],
        );
        let net_side =
            (len * w.height - opening_area.get(w.id.as_str()).copied().unwrap_or(0.0)).max(0.0);
        c.quantities(
            &format!("wall/{}", w.id),
            "Qto_WallBaseQuantities",
            vec![
                ("IFCQUANTITYLENGTH", "Length", len),
                ("IFCQUANTITYLENGTH", "Width", w.thickness),
                ("IFCQUANTITYLENGTH", "Height", w.height),
                ("IFCQUANTITYAREA", "GrossSideArea", len * w.height),
                ("IFCQUANTITYAREA", "NetSideArea", net_side),
                (
                    "IFCQUANTITYVOLUME",
                    "GrossVolume",
                    len * w.thickness * w.height,
                ),
                ("IFCQUANTITYVOLUME", "NetVolume", net_side * w.thickness),
            ],
            id,
        );
        let mut ev = vec![(
            "Kind",
            typed("IFCLABEL", s(if ext { "exterior" } else { "interior" })),
        )];
        if let Some(x) = &w.evidence {
            ev.push((
                "ThicknessSource",
                typed("IFCLABEL", s(source(x.thickness_source))),
            ));
            ev.push((
                "HeightSource",
                typed("IFCLABEL", s(source(x.height_source))),
            ));
            ev.push((
                "PointsUsed",
                typed("IFCINTEGER", Value::Int(x.points as i64)),
            ));
            ev.push(("FitResidual", typed("IFCLENGTHMEASURE", f(x.residual))));
        }
        c.pset(
            &format!("wall/{}", w.id),
            "Spacewise_WallEvidence",
            ev,
            &[id],
        );
    }
    // Wall types, one per kind and thickness, with their material layers.
    let mat =
        c.f.add("IFCMATERIAL", vec![s("Wall"), Value::Null, Value::Null]);
    for ((ext, mm), walls) in &groups {
        let t = walls[0].1;
        let name = format!("{} {mm} mm", if *ext { "Exterior" } else { "Interior" });
        let ids: Vec<usize> = walls.iter().map(|w| w.0).collect();
        c.layered_type(
            "IFCWALLTYPE",
            &name,
            vec![e("STANDARD")],
            &ids,
            mat,
            t,
            "AXIS2",
            -t / 2.0,
        );
    }

    // Openings, with the doors and windows that fill them.
    let mut fillers = Vec::new();
    let mut filler_level = Vec::new();
    let mut filler_types: BTreeMap<(bool, i64, i64), Vec<usize>> = BTreeMap::new();
    let mut filler_of: BTreeMap<&str, (usize, bool)> = BTreeMap::new();
    let mut first_wall: BTreeMap<&str, &Wall> = BTreeMap::new();
    for w in &m.walls {
        first_wall.entry(w.id.as_str()).or_insert(w);
    }
    for o in &m.openings {
        let (Some(&w), Some(&host)) = (
            first_wall.get(o.wall.as_str()),
            wall_ids.get(o.wall.as_str()),
        ) else {
            continue;
        };
        let pl = c.placement(
            Some(wall_pl[o.wall.as_str()]),
            [o.offset - o.width / 2.0, -w.thickness / 2.0 - 0.01, o.sill],
            None,
        );
        let centre = c.point2([o.width / 2.0, w.thickness / 2.0 + 0.01]);
        let p2 = c.f.add("IFCAXIS2PLACEMENT2D", vec![r(centre), Value::Null]);
        let prof = c.f.add(
            "IFCRECTANGLEPROFILEDEF",
            vec![
                e("AREA"),
                Value::Null,
                r(p2),
                f(o.width),
                f(w.thickness + 0.02),
            ],
        );
        let rep = c.body(prof, o.height);
        let shape = c.shape(&[rep]);
        let op = c.product(
            "IFCOPENINGELEMENT",
            &format!("opening/{}", o.id),
            &o.id,
            pl,
            Some(shape),
            vec![Value::Null, e("OPENING")],
        );
        c.rel(
            "IFCRELVOIDSELEMENT",
            &format!("opening/{}/voids", o.id),
            vec![r(host), r(op)],
        );
        let fpl = c.placement(Some(pl), [0.0; 3], None);
        let (entity, kind) = match o.kind {
            OpeningKind::Door => ("IFCDOOR", "DOOR"),
            OpeningKind::Window => ("IFCWINDOW", "WINDOW"),
        };
        // A simple body: a panel in the middle of the wall's thickness.
        let panel = (PANEL).min(w.thickness);
        let centre = c.point2([o.width / 2.0, w.thickness / 2.0 + 0.01]);
        let p2 = c.f.add("IFCAXIS2PLACEMENT2D", vec![r(centre), Value::Null]);
        let prof = c.f.add(
            "IFCRECTANGLEPROFILEDEF",
            vec![e("AREA"), Value::Null, r(p2), f(o.width), f(panel)],
        );
        let rep = c.body(prof, o.height);
        let shape = c.shape(&[rep]);
        // IfcDoor and IfcWindow share their attribute layout in IFC4.
        let filler = c.product(
            entity,
            &format!("filler/{}", o.id),
            &o.id,
            fpl,
            Some(shape),
            vec![
                Value::Null,
                f(o.height),
                f(o.width),
                e(kind),
                Value::Null,
                Value::Null,
            ],
        );
        c.rel(
            "IFCRELFILLSELEMENT",
            &format!("opening/{}/fills", o.id),
            vec![r(op), r(filler)],
        );
        let external = w.kind == WallKind::Exterior;
        let (pset, qto) = match o.kind {
            OpeningKind::Door => ("Pset_DoorCommon", "Qto_DoorBaseQuantities"),
            OpeningKind::Window => ("Pset_WindowCommon", "Qto_WindowBaseQuantities"),
        };
        let key = format!("filler/{}", o.id);
        c.pset(
            &key,
            pset,
            vec![
                ("IsExternal", typed("IFCBOOLEAN", Value::Bool(external))),
                ("Reference", typed("IFCIDENTIFIER", s(&o.id))),
            ],
            &[filler],
        );
        c.quantities(
            &key,
            qto,
            vec![
                ("IFCQUANTITYLENGTH", "Width", o.width),
                ("IFCQUANTITYLENGTH", "Height", o.height),
                ("IFCQUANTITYLENGTH", "Perimeter", 2.0 * (o.width + o.height)),
                ("IFCQUANTITYAREA", "Area", o.width * o.height),
            ],
            filler,
        );
        filler_types
            .entry((
                o.kind == OpeningKind::Door,
                (o.width * 100.0).round() as i64,
                (o.height * 100.0).round() as i64,
            ))
            .or_default()
            .push(filler);
        fillers.push(filler);
        filler_level.push(wall_level[o.wall.as_str()]);
        filler_of.insert(o.id.as_str(), (filler, external));
    }
    // Door and window types, one per kind and size ("Door 90 x 210 cm").
    for ((door, wcm, hcm), ids) in &filler_types {
        let name = format!("{} {wcm} x {hcm} cm", if *door { "Door" } else { "Window" });
        // PredefinedType, OperationType (doors) or PartitioningType (windows),
        // ParameterTakesPrecedence, and the user-defined type.
        let (entity, kind) = if *door {
            ("IFCDOORTYPE", "DOOR")
        } else {
            ("IFCWINDOWTYPE", "WINDOW")
        };
        let own = vec![e(kind), e("NOTDEFINED"), Value::Null, Value::Null];
        c.element_type(entity, &name, own, ids);
    }
    // Every element in its storey: walls, doors and windows (with their walls), slabs.
    let mut contained: Vec<Vec<usize>> = vec![Vec::new(); levels.len()];
    let mut walls_sorted: Vec<(usize, usize)> = wall_ids
        .iter()
        .map(|(w, &id)| (id, wall_level[w]))
        .collect();
    walls_sorted.sort_unstable();
    for (id, k) in walls_sorted {
        contained[k].push(id);
    }
    for (&id, &k) in fillers.iter().zip(&filler_level) {
        contained[k].push(id);
    }
    for (k, ids) in slabs(&mut c, m, &place, &levels, &storey_pls, &level_of) {
        contained[k].extend(ids);
    }
    for (k, ids) in columns(&mut c, m, &place, &levels, &storey_pls, &level_of) {
        contained[k].extend(ids);
    }
    for (k, ids) in contained.iter().enumerate() {
        // RelatedElements is a SET [1:?]: a storey without elements contains nothing.
        if ids.is_empty() {
            continue;
        }
        let key = if m.storeys.is_empty() {
            "contained".to_string()
        } else {
            format!("contained/{}", levels[k].0)
        };
        c.rel(
            "IFCRELCONTAINEDINSPATIALSTRUCTURE",
            &key,
            vec![refs(ids), r(storeys[k])],
        );
    }

    // Wall joins.
    for (i, j) in join_candidates(&m.walls) {
        let (a, b) = (&m.walls[i], &m.walls[j]);
        // Walls of two storeys never join, however they line up.
        if wall_level.get(a.id.as_str()) != wall_level.get(b.id.as_str()) {
            continue;
        }
        if let Some((ta, tb)) = join(a, b) {
            let ga = wall_ids[a.id.as_str()];
            let gb = wall_ids[b.id.as_str()];
            c.rel(
                "IFCRELCONNECTSPATHELEMENTS",
                &format!("join/{}/{}", a.id, b.id),
                vec![
                    Value::Null,
                    r(ga),
                    r(gb),
                    Value::List(vec![]),
                    Value::List(vec![]),
                    e(tb),
                    e(ta),
                ],
            );
        }
    }

    // Spaces, with the walls and openings that name each (in their order, each once).
    let walls_of = by_space(m.walls.iter().map(|w| &w.spaces));
    let openings_of = by_space(m.openings.iter().map(|o| &o.spaces));
    let mut space_ids = vec![Vec::new(); levels.len()];
    for sp in &m.spaces {
        let k = level_of(sp.storey.as_ref(), sp.floor_elevation);
        let pl = c.placement(
            Some(storey_pls[k]),
            [0.0, 0.0, z_of(k, sp.floor_elevation)],
            None,
        );
        let shape = c.prism(&sp.polygon, &place, sp.height);
        let id = c.product(
            "IFCSPACE",
            &format!("space/{}", sp.id),
            &sp.source_label.to_string(),
            pl,
            Some(shape),
            vec![s(&sp.id), e("ELEMENT"), e("INTERNAL"), Value::Null],
        );
        c.quantities(
            &format!("space/{}", sp.id),
            "Qto_SpaceBaseQuantities",
            vec![
                ("IFCQUANTITYAREA", "NetFloorArea", sp.area),
                ("IFCQUANTITYLENGTH", "Height", sp.height),
                (
                    "IFCQUANTITYLENGTH",
                    "GrossPerimeter",
                    geom::perimeter(&sp.polygon),
                ),
            ],
            id,
        );
        for w in walls_of
            .get(sp.id.as_str())
            .into_iter()
            .flatten()
            .map(|&k| &m.walls[k])
        {
            let ie = if w.kind == WallKind::Exterior {
                "EXTERNAL"
            } else {
                "INTERNAL"
            };
            c.rel(
                "IFCRELSPACEBOUNDARY",
                &format!("boundary/{}/{}", sp.id, w.id),
                vec![
                    r(id),
                    r(wall_ids[w.id.as_str()]),
                    Value::Null,
                    e("PHYSICAL"),
                    e(ie),
                ],
            );
        }
        // Doors bound the spaces they connect.
        for o in openings_of
            .get(sp.id.as_str())
            .into_iter()
            .flatten()
            .map(|&k| &m.openings[k])
        {
            if let (OpeningKind::Door, Some(&(door, external))) =
                (o.kind, filler_of.get(o.id.as_str()))
            {
                c.rel(
                    "IFCRELSPACEBOUNDARY",
                    &format!("boundary/{}/{}", sp.id, o.id),
                    vec![
                        r(id),
                        r(door),
                        Value::Null,
                        e("PHYSICAL"),
                        e(if external { "EXTERNAL" } else { "INTERNAL" }),
                    ],
                );
            }
        }
        space_ids[k].push(id);
    }
    for (k, ids) in space_ids.iter().enumerate() {
        if ids.is_empty() {
            continue;
        }
        let key = if m.storeys.is_empty() {
            "agg/storey".to_string()
        } else {
            format!("agg/storey/{}", levels[k].0)
        };
        c.rel("IFCRELAGGREGATES", &key, vec![r(storeys[k]), refs(ids)]);
    }
    c.f.finish()
}

/// The slabs: an `IfcSlab` (FLOOR or ROOF) per slab of the model, extruded from its outline
/// by its thickness, with a slab type and material layer set per kind and thickness
/// ("Floor slab 250 mm", `IfcMaterialLayerSetUsage` along AXIS3), `Pset_SlabCommon`,
/// `Qto_SlabBaseQuantities` and `Spacewise_SlabEvidence` (measured or assumed). Returns each
/// storey's slab entities.
fn slabs(
    c: &mut Ctx,
    m: &Model,
    place: &Placement,
    levels: &[(String, String, f64)],
    storey_pls: &[usize],
    level_of: &dyn Fn(Option<&String>, f64) -> usize,
) -> Vec<(usize, Vec<usize>)> {
    let mut out: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    let mut groups: BTreeMap<(bool, i64), Vec<(usize, f64)>> = BTreeMap::new();
    for sl in &m.slabs {
        let k = level_of(Some(&sl.storey), sl.top - sl.thickness);
        let bottom = sl.top - sl.thickness - place.origin[2] - levels[k].2;
        let pl = c.placement(Some(storey_pls[k]), [0.0, 0.0, bottom], None);
        let shape = c.prism(&sl.polygon, place, sl.thickness);
        let roof = sl.kind == SlabKind::Roof;
        let key = format!("slab/{}", sl.id);
        let id = c.product(
            "IFCSLAB",
            &key,
            &sl.id,
            pl,
            Some(shape),
            vec![s(&sl.id), e(if roof { "ROOF" } else { "FLOOR" })],
        );
        c.pset(
            &key,
            "Pset_SlabCommon",
            vec![
                ("IsExternal", typed("IFCBOOLEAN", Value::Bool(roof))),
                ("Reference", typed("IFCIDENTIFIER", s(&sl.id))),
            ],
            &[id],
        );
        let area = geom::area(&sl.polygon).abs();
        let perimeter = geom::perimeter(&sl.polygon);
        c.quantities(
            &key,
            "Qto_SlabBaseQuantities",
            vec![
                ("IFCQUANTITYLENGTH", "Width", sl.thickness),
                ("IFCQUANTITYLENGTH", "Perimeter", perimeter),
                ("IFCQUANTITYAREA", "GrossArea", area),
                ("IFCQUANTITYAREA", "NetArea", area),
                ("IFCQUANTITYVOLUME", "GrossVolume", area * sl.thickness),
                ("IFCQUANTITYVOLUME", "NetVolume", area * sl.thickness),
            ],
            id,
        );
        c.pset(
            &key,
            "Spacewise_SlabEvidence",
            vec![(
                "ThicknessSource",
                typed("IFCLABEL", s(source(sl.thickness_source))),
            )],
            &[id],
        );
        groups
            .entry((roof, (sl.thickness * 1000.0).round() as i64))
            .or_default()
            .push((id, sl.thickness));
        out.entry(k).or_default().push(id);
    }
    if !groups.is_empty() {
        let mat =
            c.f.add("IFCMATERIAL", vec![s("Slab"), Value::Null, Value::Null]);
        for ((roof, mm), slabs) in &groups {
            let t = slabs[0].1;
            let name = format!("{} {mm} mm", if *roof { "Roof slab" } else { "Floor slab" });
            let ids: Vec<usize> = slabs.iter().map(|s| s.0).collect();
            c.layered_type(
                "IFCSLABTYPE",
                &name,
                vec![e(if *roof { "ROOF" } else { "FLOOR" })],
                &ids,
                mat,
                t,
                "AXIS3",
                0.0,
            );
        }
    }
    out.into_iter().collect()
}

/// The columns: an `IfcColumn` per column of the model (PILASTER when it stands against a
/// wall, else COLUMN), extruded from its footprint by its height, typed by an `IfcColumnType`
/// of its kind, with `Pset_ColumnCommon` and `Qto_ColumnBaseQuantities`. Returns each storey's
/// column entities.
fn columns(
    c: &mut Ctx,
    m: &Model,
    place: &Placement,
    levels: &[(String, String, f64)],
    storey_pls: &[usize],
    level_of: &dyn Fn(Option<&String>, f64) -> usize,
) -> Vec<(usize, Vec<usize>)> {
    let mut out: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    let mut kinds: BTreeMap<&'static str, Vec<usize>> = BTreeMap::new();
    for col in &m.columns {
        let k = level_of(col.storey.as_ref(), col.base_elevation);
        let bottom = col.base_elevation - place.origin[2] - levels[k].2;
        let pl = c.placement(Some(storey_pls[k]), [0.0, 0.0, bottom], None);
        let shape = c.prism(&col.polygon, place, col.height);
        let kind = if col.wall.is_some() {
            "PILASTER"
        } else {
            "COLUMN"
        };
        let key = format!("column/{}", col.id);
        let id = c.product(
            "IFCCOLUMN",
            &key,
            &col.id,
            pl,
            Some(shape),
            vec![s(&col.id), e(kind)],
        );
        c.pset(
            &key,
            "Pset_ColumnCommon",
            vec![
                ("Reference", typed("IFCIDENTIFIER", s(&col.id))),
                ("IsExternal", typed("IFCBOOLEAN", Value::Bool(false))),
            ],
            &[id],
        );
        let area = geom::area(&col.polygon).abs();
        c.quantities(
            &key,
            "Qto_ColumnBaseQuantities",
            vec![
                ("IFCQUANTITYLENGTH", "Length", col.height),
                ("IFCQUANTITYAREA", "CrossSectionArea", area),
                ("IFCQUANTITYVOLUME", "GrossVolume", area * col.height),
                ("IFCQUANTITYVOLUME", "NetVolume", area * col.height),
            ],
            id,
        );
        kinds.entry(kind).or_default().push(id);
        out.entry(k).or_default().push(id);
    }
    for (kind, ids) in &kinds {
        let name = if *kind == "PILASTER" {
            "Pilaster"
        } else {
            "Column"
        };
        c.element_type("IFCCOLUMNTYPE", name, vec![e(kind)], ids);
    }
    out.into_iter().collect()
}

/// Thickness of a door leaf's or window's body (m).
const PANEL: f64 = 0.05;

/// For each space id, the elements (indices, ascending, each once) whose space list names it.
fn by_space<'a>(lists: impl Iterator<Item = &'a Vec<String>>) -> BTreeMap<&'a str, Vec<usize>> {
    let mut out: BTreeMap<&str, Vec<usize>> = BTreeMap::new();
    for (k, spaces) in lists.enumerate() {
        for s in spaces {
            let v = out.entry(s.as_str()).or_default();
            if v.last() != Some(&k) {
                v.push(k);
            }
        }
    }
    out
}

/// How close (m) an end must come to another wall's end or axis for the two to join.
const JOIN_TOLERANCE: f64 = 0.01;

/// The pairs of walls `(i, j)`, `i < j`, ascending, that [`join`] may find joined: every pair
/// with an end of one within [`JOIN_TOLERANCE`] of the other's axis, found through a spatial
/// index instead of trying every pair (the others cannot join).
fn join_candidates(walls: &[Wall]) -> Vec<(usize, usize)> {
    let axes: Vec<Segment> = walls.iter().map(|w| w.axis).collect();
    let index = SegmentIndex::new(&axes, JOIN_TOLERANCE);
    let mut pairs = Vec::new();
    let mut near = Vec::new();
    for (b, w) in walls.iter().enumerate() {
        for p in w.axis {
            index.near_into(p, p, &mut near);
            pairs.extend(
                near.iter()
                    .filter(|&&a| a != b)
                    .map(|&a| (a.min(b), a.max(b))),
            );
        }
    }
    pairs.sort_unstable();
    pairs.dedup();
    pairs
}

/// How two walls join: the connection type of each (`ATSTART`, `ATEND`, `ATPATH`).
fn join(a: &Wall, b: &Wall) -> Option<(&'static str, &'static str)> {
    let tol = JOIN_TOLERANCE;
    let end = |w: &Wall, p: [f64; 2]| -> Option<&'static str> {
        if geom::dist(w.axis[0], p) <= tol {
            Some("ATSTART")
        } else if geom::dist(w.axis[1], p) <= tol {
            Some("ATEND")
        } else {
            None
        }
    };
    let on_path = |w: &Wall, p: [f64; 2]| -> bool {
        let (q0, q1) = (w.axis[0], w.axis[1]);
        let len = geom::dist(q0, q1);
        if len <= 0.0 {
            return false;
        }
        let u = [(q1[0] - q0[0]) / len, (q1[1] - q0[1]) / len];
        let d = [p[0] - q0[0], p[1] - q0[1]];
        let t = d[0] * u[0] + d[1] * u[1];
        let n = (d[0] * u[1] - d[1] * u[0]).abs();
        n <= tol && t > tol && t < len - tol
    };
    for pa in a.axis {
        if let Some(ta) = end(a, pa) {
            if let Some(tb) = end(b, pa) {
                return Some((ta, tb));
            }
            if on_path(b, pa) {
                return Some((ta, "ATPATH"));
            }
        }
    }
    for pb in b.axis {
        if let Some(tb) = end(b, pb) {
            if on_path(a, pb) {
                return Some(("ATPATH", tb));
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use spacewise_model::{Label, Space};

    fn room(offset: [f64; 2]) -> Model {
        let o = |x: f64, y: f64| [x + offset[0], y + offset[1]];
        let w = |id: &str, a, b, kind| Wall {
            id: id.into(),
            axis: [a, b],
            thickness: 0.3,
            height: 2.7,
            base_elevation: 400.0,
            kind,
            spaces: vec!["S1".into()],
            evidence: None,
            storey: None,
        };
        Model {
            walls: vec![
                w("W1", o(0.0, 0.0), o(4.3, 0.0), WallKind::Exterior),
                w("W2", o(4.3, 0.0), o(4.3, 3.3), WallKind::Exterior),
                w("W3", o(4.3, 3.3), o(0.0, 3.3), WallKind::Exterior),
                w("W4", o(0.0, 3.3), o(0.0, 0.0), WallKind::Exterior),
                w("W5", o(2.0, 0.0), o(2.0, 3.3), WallKind::Interior),
            ],
            spaces: vec![Space::new(
                "S1",
                Label::Text("Room 'A'".into()),
                vec![o(0.15, 0.15), o(4.15, 0.15), o(4.15, 3.15), o(0.15, 3.15)],
                400.0,
                2.7,
            )],
            ..Model::default()
        }
    }

    #[test]
    fn a_room_in_ifc() {
        let m = room([0.0, 0.0]);
        let t = write(&m, &IfcOptions::default());
        assert_eq!(t.matches("=IFCWALL(").count(), 5);
        assert_eq!(t.matches("=IFCSPACE(").count(), 1);
        assert_eq!(t.matches("=IFCRELSPACEBOUNDARY(").count(), 5);
        assert!(t.contains("'Room ''A'''"));
        assert!(!t.contains("IFCMAPCONVERSION"));
        assert!(t.contains("'Exterior 300 mm'"));
        // W1 ends where W2 starts; W5 meets W1 and W3 on their paths.
        assert!(t.contains(".ATSTART.,.ATEND.);"), "W1 end joins W2 start");
        assert!(t.contains(".ATPATH."));
        assert_eq!(t, write(&m, &IfcOptions::default()), "byte-identical");
    }

    #[test]
    fn georeferenced_models_sit_near_the_origin() {
        let m = room([691_000.5, 5_334_000.25]);
        let t = write(&m, &IfcOptions::default());
        assert!(t.contains("IFCMAPCONVERSION"));
        assert!(
            t.contains("691000.,5334000.,400.,1.,0.,1.)"),
            "{}",
            t.lines().find(|l| l.contains("MAPCONVERSION")).unwrap()
        );
        assert!(
            !t.contains("691000.5"),
            "no large coordinates in the geometry"
        );
    }

    /// The index finds every join trying all pairs finds: walls ending on others' ends and
    /// paths (and just beyond the tolerance), of length 0, repeated, with a coordinate that is
    /// not a number, near the origin and georeferenced.
    #[test]
    fn joins_are_those_of_all_pairs() {
        let mut seed = 5u64;
        let mut rnd = move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for origin in [[0.0, 0.0], [691_000.0, 5_334_000.0]] {
            let mut walls: Vec<Wall> = Vec::new();
            for k in 0..700 {
                let p = if k > 10 && rnd() < 0.6 {
                    // Start at or near another wall's end or somewhere along it.
                    let w: &Wall = &walls[(rnd() * walls.len() as f64) as usize];
                    let t = if rnd() < 0.5 {
                        (rnd() < 0.5) as u8 as f64
                    } else {
                        rnd()
                    };
                    let d = [0.0, 0.005, 0.0099, 0.0101, 0.02][(rnd() * 5.0) as usize];
                    let a = rnd() * 6.3;
                    [
                        w.axis[0][0] + (w.axis[1][0] - w.axis[0][0]) * t + d * a.cos(),
                        w.axis[0][1] + (w.axis[1][1] - w.axis[0][1]) * t + d * a.sin(),
                    ]
                } else {
                    [origin[0] + rnd() * 40.0, origin[1] + rnd() * 40.0]
                };
                let a = if rnd() < 0.7 {
                    (rnd() * 4.0).floor() * std::f64::consts::FRAC_PI_2
                } else {
                    rnd() * 6.3
                };
                let len = if k % 50 == 0 { 0.0 } else { rnd() * 8.0 };
                let q = [p[0] + len * a.cos(), p[1] + len * a.sin()];
                walls.push(Wall {
                    id: format!("W{k}"),
                    axis: if rnd() < 0.5 { [p, q] } else { [q, p] },
                    thickness: 0.2,
                    height: 3.0,
                    base_elevation: 0.0,
                    kind: WallKind::Interior,
                    spaces: vec![],
                    evidence: None,
                    storey: None,
                });
            }
            walls.push(walls[3].clone());
            let mut odd = walls[20].clone();
            odd.axis[1][0] = f64::NAN;
            walls.push(odd);
            let mut all = Vec::new();
            for i in 0..walls.len() {
                for j in i + 1..walls.len() {
                    if let Some(t) = join(&walls[i], &walls[j]) {
                        all.push((i, j, t));
                    }
                }
            }
            let indexed: Vec<_> = join_candidates(&walls)
                .into_iter()
                .filter_map(|(i, j)| join(&walls[i], &walls[j]).map(|t| (i, j, t)))
                .collect();
            assert!(all.len() > 300, "the test joins walls: {}", all.len());
            assert!(all.iter().any(|j| j.2 .0 == "ATPATH" || j.2 .1 == "ATPATH"));
            assert_eq!(indexed, all);
        }
    }

    #[test]
    fn timestamps() {
        assert_eq!(iso8601(0), "1970-01-01T00:00:00");
        assert_eq!(iso8601(1_765_700_000), "2025-12-14T08:13:20");
    }
}
