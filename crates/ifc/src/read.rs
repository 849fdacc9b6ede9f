//! The reading: records scanned once, the relations folded into maps, every product meshed
//! by `ifc-lite-geometry`, then the model's parts measured from the meshes.

use crate::plan::{self, signed_area};
use crate::{Counts, Element, ElementClass, IfcError, Read, Warning, WarningKind};
use ifc_lite_core::{DecodedEntity, EntityDecoder, EntityScanner};
use ifc_lite_geometry::GeometryRouter;
use spacewise_model::{
    Column, Label, Model, Opening, OpeningKind, Slab, SlabKind, Source, Space, Storey, Wall,
    WallKind,
};
use std::collections::{BTreeSet, HashMap};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Faces within this of a body's lowest (highest) z are its floor (top), m.
const FACE_TOL: f64 = 0.01;
/// A wall is a straight box when the corners of its hull in plan lie within this of its long
/// faces, m (as `scripts/ifc_reference.py` decides for all its vertices).
const BOX_TOL: f64 = 0.005;
/// Openings and walls smaller than this along any side are not openings or walls, m.
const MIN_SIZE: f64 = 0.005;

/// A product's triangles in world coordinates.
#[derive(Debug, Clone, Default)]
struct Body {
    v: Vec<[f64; 3]>,
    t: Vec<[u32; 3]>,
}

impl Body {
    fn of(m: &ifc_lite_geometry::Mesh) -> Body {
        let o = m.origin;
        let v: Vec<[f64; 3]> = m
            .positions
            .chunks_exact(3)
            .map(|p| [o[0] + p[0] as f64, o[1] + p[1] as f64, o[2] + p[2] as f64])
            .collect();
        let n = v.len() as u32;
        let t = m
            .indices
            .chunks_exact(3)
            .filter(|t| t.iter().all(|&i| i < n))
            .map(|t| [t[0], t[1], t[2]])
            .collect();
        Body { v, t }
    }

    fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    fn z_range(&self) -> [f64; 2] {
        self.v
            .iter()
            .fold([f64::INFINITY, f64::NEG_INFINITY], |r, p| {
                [r[0].min(p[2]), r[1].max(p[2])]
            })
    }

    fn plan_points(&self) -> Vec<[f64; 2]> {
        self.v.iter().map(|p| [p[0], p[1]]).collect()
    }

    fn plan_triangles(&self, keep: impl Fn([[f64; 3]; 3]) -> bool) -> Vec<[[f64; 2]; 3]> {
        self.t
            .iter()
            .map(|t| t.map(|i| self.v[i as usize]))
            .filter(|t| keep(*t))
            .map(|t| t.map(|p| [p[0], p[1]]))
            .collect()
    }

    /// The outline in plan of the horizontal triangles at height `z`.
    fn face_at(&self, z: f64) -> Vec<(Vec<[f64; 2]>, usize)> {
        plan::outline(&self.plan_triangles(|t| t.iter().all(|p| (p[2] - z).abs() <= FACE_TOL)))
    }

    /// The outline in plan of the whole body.
    fn footprint(&self) -> Vec<(Vec<[f64; 2]>, usize)> {
        plan::outline(&self.plan_triangles(|_| true))
    }
}

/// One record of the file: its number, type and byte span.
struct Rec {
    id: u32,
    ty: String,
    start: usize,
    end: usize,
}

/// The relations that tie the records, folded into maps.
#[derive(Default)]
struct Rels {
    /// Aggregated part → whole (`IfcRelAggregates`).
    parent: HashMap<u32, u32>,
    /// Element → spatial structure (`IfcRelContainedInSpatialStructure`).
    container: HashMap<u32, u32>,
    /// Door or window → its opening (`IfcRelFillsElement`).
    fills: HashMap<u32, u32>,
    /// Opening → the element it voids (`IfcRelVoidsElement`).
    voids: HashMap<u32, u32>,
    /// Element → the spaces it bounds (`IfcRelSpaceBoundary`).
    bounds: HashMap<u32, BTreeSet<u32>>,
    /// Wall → `Pset_WallCommon.IsExternal`.
    external: HashMap<u32, bool>,
}

struct Reader<'a> {
    dec: EntityDecoder<'a>,
    types: HashMap<u32, String>,
    rels: Rels,
    warnings: Vec<Warning>,
}

fn text(e: &DecodedEntity, i: usize) -> Option<String> {
    let s = e.get_string(i)?;
    let s = ifc_lite_core::decode_ifc_string(s).trim().to_string();
    (!s.is_empty()).then_some(s)
}

fn is_wall(ty: &str) -> bool {
    ElementClass::of_type(ty) == Some(ElementClass::Wall)
}

fn report_sink(line: &str) {
    tracing::warn!(target: "spacewise_ifc", "ifc-lite: {line}");
}

impl Reader<'_> {
    fn warn(&mut self, kind: WarningKind, element: String, message: impl Into<String>) {
        let message = message.into();
        tracing::debug!("{kind}: {element}: {message}");
        self.warnings.push(Warning {
            kind,
            element,
            message,
        });
    }

    fn decode(&mut self, r: &Rec) -> Option<DecodedEntity> {
        match self.dec.decode_at_with_id(r.id, r.start, r.end) {
            Ok(e) => Some(e),
            Err(e) => {
                let el = format!("{} #{}", r.ty, r.id);
                self.warn(WarningKind::Unreadable, el, e.to_string());
                None
            }
        }
    }

    fn decode_id(&mut self, id: u32) -> Option<DecodedEntity> {
        self.dec.decode_by_id(id).ok()
    }

    fn ty(&self, id: u32) -> &str {
        self.types.get(&id).map(String::as_str).unwrap_or("")
    }

    fn relation(&mut self, r: &Rec) {
        let Some(e) = self.decode(r) else { return };
        let refs = |i: usize| e.get_refs(i).unwrap_or_default();
        match r.ty.as_str() {
            "IFCRELAGGREGATES" => {
                if let Some(p) = e.get_ref(4) {
                    for c in refs(5) {
                        self.rels.parent.insert(c, p);
                    }
                }
            }
            "IFCRELCONTAINEDINSPATIALSTRUCTURE" => {
                if let Some(s) = e.get_ref(5) {
                    for c in refs(4) {
                        self.rels.container.entry(c).or_insert(s);
                    }
                }
            }
            "IFCRELFILLSELEMENT" => {
                if let (Some(o), Some(f)) = (e.get_ref(4), e.get_ref(5)) {
                    self.rels.fills.insert(f, o);
                }
            }
            "IFCRELVOIDSELEMENT" => {
                if let (Some(h), Some(o)) = (e.get_ref(4), e.get_ref(5)) {
                    self.rels.voids.insert(o, h);
                }
            }
            "IFCRELSPACEBOUNDARY"
            | "IFCRELSPACEBOUNDARY1STLEVEL"
            | "IFCRELSPACEBOUNDARY2NDLEVEL" => {
                if let (Some(s), Some(el)) = (e.get_ref(4), e.get_ref(5)) {
                    self.rels.bounds.entry(el).or_default().insert(s);
                }
            }
            "IFCRELDEFINESBYPROPERTIES" => {
                let walls: Vec<u32> = refs(4)
                    .into_iter()
                    .filter(|o| is_wall(self.ty(*o)))
                    .collect();
                if walls.is_empty() {
                    return;
                }
                if let Some(v) = e.get_ref(5).and_then(|p| self.is_external(p)) {
                    for w in walls {
                        self.rels.external.insert(w, v);
                    }
                }
            }
            _ => {}
        }
    }

    /// `IsExternal` of a property set, if it says.
    fn is_external(&mut self, pset: u32) -> Option<bool> {
        let p = self.decode_id(pset)?;
        if self.ty(pset) != "IFCPROPERTYSET" {
            return None;
        }
        for prop in p.get_refs(4).unwrap_or_default() {
            let Some(v) = self.decode_id(prop) else {
                continue;
            };
            if text(&v, 0).as_deref() == Some("IsExternal") {
                return v
                    .get(2)
                    .and_then(|a| a.as_enum())
                    .map(|t| t.eq_ignore_ascii_case("T"));
            }
        }
        None
    }

    /// The storey an element is on: its container, its whole's, or a space's storey.
    fn storey_of(&self, mut id: u32) -> Option<u32> {
        for _ in 0..32 {
            let next = self
                .rels
                .container
                .get(&id)
                .or_else(|| self.rels.parent.get(&id));
            let &n = next?;
            if self.ty(n) == "IFCBUILDINGSTOREY" {
                return Some(n);
            }
            id = n;
        }
        None
    }

    /// The class of an element: its whole's when that decides for its parts.
    fn class_of(&self, id: u32, own: ElementClass) -> ElementClass {
        let mut at = id;
        for _ in 0..32 {
            let Some(&p) = self.rels.parent.get(&at) else {
                break;
            };
            if let Some(c) = ElementClass::of_type(self.ty(p)).and_then(ElementClass::of_parts) {
                return c;
            }
            at = p;
        }
        own
    }

    fn under_roof(&self, id: u32) -> bool {
        let mut at = id;
        for _ in 0..32 {
            let Some(&p) = self.rels.parent.get(&at) else {
                return false;
            };
            if self.ty(p) == "IFCROOF" {
                return true;
            }
            at = p;
        }
        false
    }
}

/// An element as warnings name it: `IFCDOOR 2Vc…`.
fn named(ty: &str, gid: &str) -> String {
    format!("{ty} {gid}")
}

/// Reads IFC2x3 or IFC4 STEP text.
pub fn read(content: &[u8]) -> Result<Read, IfcError> {
    let start = content
        .iter()
        .position(|b| !b.is_ascii_whitespace() && !matches!(b, 0xEF | 0xBB | 0xBF))
        .unwrap_or(content.len());
    if !content[start..].starts_with(b"ISO-10303-21") {
        return Err(IfcError::NotStep);
    }
    let schema = ifc_lite_core::declared_schema_bounded(content)
        .ok_or(IfcError::NoSchema)?
        .to_ascii_uppercase();
    if !(schema.starts_with("IFC2X3") || schema.starts_with("IFC4")) {
        return Err(IfcError::Schema(schema));
    }
    ifc_lite_core::set_report_sink(report_sink);
    let mut dec = EntityDecoder::new(content);
    if dec.project_id().is_none() {
        return Err(IfcError::NoProject);
    }
    let scale = dec.length_unit_scale();
    let router = GeometryRouter::with_units(content, &mut dec);
    let void_index = ifc_lite_geometry::void_index_from_content(content, &mut dec);

    let mut recs = Vec::new();
    let mut scanner = EntityScanner::new(content);
    while let Some((id, ty, start, end)) = scanner.next_entity() {
        recs.push(Rec {
            id,
            ty: ty.to_ascii_uppercase(),
            start,
            end,
        });
    }
    let types = recs.iter().map(|r| (r.id, r.ty.clone())).collect();
    let mut rd = Reader {
        dec,
        types,
        rels: Rels::default(),
        warnings: Vec::new(),
    };
    for r in recs.iter().filter(|r| r.ty.starts_with("IFCREL")) {
        rd.relation(r);
    }

    // every product meshed, openings cut; walls and openings also whole, to measure them
    let mesh = |rd: &mut Reader, e: &DecodedEntity, cut: bool| -> Result<Body, String> {
        let r = catch_unwind(AssertUnwindSafe(|| {
            if cut {
                router.process_element_with_voids(e, &mut rd.dec, &void_index)
            } else {
                router.process_element(e, &mut rd.dec)
            }
        }));
        match r {
            Ok(Ok(m)) => Ok(Body::of(&m)),
            Ok(Err(err)) => Err(err.to_string()),
            Err(_) => Err("the geometry kernel failed (panicked) on it".to_string()),
        }
    };
    let mut counts = Counts::default();
    let mut elements: Vec<Element> = Vec::new();
    let mut whole: HashMap<u32, Body> = HashMap::new(); // walls, uncut
    let mut bodies: HashMap<u32, usize> = HashMap::new(); // entity → elements[i]
    let mut gids: HashMap<u32, String> = HashMap::new();
    let mut seen_gid: BTreeSet<String> = BTreeSet::new();
    let mut storey_recs = Vec::new();
    let mut openings_to_read = Vec::new();
    for r in &recs {
        match r.ty.as_str() {
            "IFCBUILDINGSTOREY" => {
                counts.storeys += 1;
                storey_recs.push(r);
                continue;
            }
            "IFCSPACE" => counts.spaces += 1,
            "IFCDOOR" | "IFCDOORSTANDARDCASE" => counts.doors += 1,
            "IFCWINDOW" | "IFCWINDOWSTANDARDCASE" => counts.windows += 1,
            "IFCSLAB" | "IFCSLABSTANDARDCASE" | "IFCSLABELEMENTEDCASE" => counts.slabs += 1,
            "IFCCOLUMN" | "IFCCOLUMNSTANDARDCASE" => counts.columns += 1,
            t if is_wall(t) => counts.walls += 1,
            _ => {}
        }
        let Some(own) = ElementClass::of_type(&r.ty) else {
            continue;
        };
        if !ifc_lite_core::has_geometry_by_name(&r.ty) {
            continue;
        }
        let Some(e) = rd.decode(r) else { continue };
        let mut gid = text(&e, 0).unwrap_or_else(|| format!("#{}", r.id));
        if !seen_gid.insert(gid.clone()) {
            let new = format!("{gid}#{}", r.id);
            rd.warn(
                WarningKind::Renamed,
                named(&r.ty, &gid),
                format!("GlobalId used twice: this one is {new}"),
            );
            gid = new;
        }
        gids.insert(r.id, gid.clone());
        if matches!(own, ElementClass::Door | ElementClass::Window) {
            if let Some(&o) = rd.rels.fills.get(&r.id) {
                openings_to_read.push(o);
            }
        }
        if e.get(6).is_none_or(|a| a.is_null()) {
            continue; // a whole without a body of its own (a stair of flights)
        }
        let cut = void_index.contains_key(&r.id);
        let body = match mesh(&mut rd, &e, cut) {
            Ok(b) if !b.is_empty() => b,
            Ok(_) => {
                rd.warn(
                    WarningKind::NoGeometry,
                    named(&r.ty, &gid),
                    "its representation gives no triangles",
                );
                continue;
            }
            Err(m) => {
                rd.warn(WarningKind::NoGeometry, named(&r.ty, &gid), m);
                continue;
            }
        };
        if own == ElementClass::Wall && cut {
            match mesh(&mut rd, &e, false) {
                Ok(b) if !b.is_empty() => {
                    whole.insert(r.id, b);
                }
                _ => {}
            }
        }
        let class = rd.class_of(r.id, own);
        bodies.insert(r.id, elements.len());
        elements.push(Element {
            id: gid,
            entity: r.id,
            ifc_type: r.ty.clone(),
            class,
            storey: None,
            space: None,
            vertices: body.v,
            triangles: body.t,
        });
    }
    let mut opening_bodies: HashMap<u32, Body> = HashMap::new();
    for o in openings_to_read {
        if let Some(e) = rd.decode_id(o) {
            if let Ok(b) = mesh(&mut rd, &e, false) {
                if !b.is_empty() {
                    opening_bodies.insert(o, b);
                }
            }
        }
    }
    let mut children: HashMap<u32, Vec<u32>> = HashMap::new();
    for (&c, &p) in &rd.rels.parent {
        children.entry(p).or_default().push(c);
    }
    // an element's body, else the bodies of its parts together (a window of frame and panes)
    let body_of = |elements: &[Element], id: u32| -> Option<Body> {
        let mut b = Body::default();
        let mut todo = vec![id];
        let mut seen = BTreeSet::new();
        while let Some(x) = todo.pop() {
            if !seen.insert(x) {
                continue;
            }
            match bodies.get(&x) {
                Some(&i) => {
                    let base = b.v.len() as u32;
                    b.v.extend_from_slice(&elements[i].vertices);
                    b.t.extend(elements[i].triangles.iter().map(|t| t.map(|k| k + base)));
                }
                None => todo.extend(children.get(&x).into_iter().flatten()),
            }
        }
        (!b.is_empty()).then_some(b)
    };

    // storeys: the elevation of their placement (world), else their Elevation attribute
    let mut storeys: Vec<(u32, String, f64)> = Vec::new();
    for r in storey_recs {
        let Some(e) = rd.decode(r) else { continue };
        let placed = ifc_lite_geometry::placement::resolve_object_placement(&e, &mut rd.dec)
            .ok()
            .flatten()
            .map(|m| m[(2, 3)] * scale);
        let z = placed
            .or_else(|| e.get_float(9).map(|v| v * scale))
            .unwrap_or(0.0);
        let name = text(&e, 2).unwrap_or_default();
        storeys.push((r.id, name, z));
    }
    storeys.sort_by(|a, b| a.2.total_cmp(&b.2).then(a.0.cmp(&b.0)));
    let mut storey_name: HashMap<u32, String> = HashMap::new();
    let mut model = Model::default();
    for (k, (id, name, z)) in storeys.iter().enumerate() {
        let mut n = if name.is_empty() {
            format!("Storey {k}")
        } else {
            name.clone()
        };
        if model.storeys.iter().any(|s| s.name == n) || n != *name {
            let new = if n == *name {
                format!("{n} ({})", k + 1)
            } else {
                n.clone()
            };
            rd.warn(
                WarningKind::Renamed,
                named("IFCBUILDINGSTOREY", &format!("#{id}")),
                format!("storey name {name:?} empty or used twice: it is {new:?}"),
            );
            n = new;
        }
        storey_name.insert(*id, n.clone());
        model.storeys.push(Storey {
            index: k,
            name: n,
            elevation: *z,
            height: 0.0,
        });
    }
    for el in &mut elements {
        el.storey = rd
            .storey_of(el.entity)
            .and_then(|s| storey_name.get(&s).cloned());
    }
    let storey_at = |model: &Model, rd: &Reader, id: u32, z: f64| -> Option<String> {
        rd.storey_of(id)
            .and_then(|s| storey_name.get(&s).cloned())
            .or_else(|| model.storey_of(None, z).map(|s| s.name.clone()))
    };

    // spaces
    let mut space_id: HashMap<u32, String> = HashMap::new();
    let space_names: Vec<Option<String>> = elements
        .iter()
        .filter(|e| e.ifc_type == "IFCSPACE")
        .map(|e| rd.decode_id(e.entity).and_then(|d| text(&d, 2)))
        .collect();
    let mut name_uses: HashMap<&str, usize> = HashMap::new();
    for n in space_names.iter().flatten() {
        *name_uses.entry(n.as_str()).or_insert(0) += 1;
    }
    let mut k = 0;
    for i in 0..elements.len() {
        if elements[i].ifc_type != "IFCSPACE" {
            continue;
        }
        let name = space_names[k].clone();
        k += 1;
        let (gid, entity) = (elements[i].id.clone(), elements[i].entity);
        let b = body_of(&elements, entity).unwrap_or_default();
        let [z0, z1] = b.z_range();
        let pieces = b.face_at(z0);
        let Some((ring, holes)) = pieces.first().cloned() else {
            rd.warn(
                WarningKind::SpaceUnmeasured,
                named("IFCSPACE", &gid),
                "its body has no horizontal floor face",
            );
            continue;
        };
        let more = pieces[1..]
            .iter()
            .filter(|(r, _)| signed_area(r).abs() > 0.01)
            .count();
        if holes > 0 || more > 0 {
            rd.warn(
                WarningKind::SpaceShape,
                named("IFCSPACE", &gid),
                format!("its floor has {holes} holes and {} pieces: the outline of the largest piece is kept", more + 1),
            );
        }
        let label = match &name {
            Some(n) if name_uses.get(n.as_str()) == Some(&1) => Label::parse(n),
            _ => Label::Text(gid.clone()),
        };
        let mut s = Space::new(&gid, label, ring, z0, z1 - z0);
        s.storey = storey_at(&model, &rd, entity, z0);
        elements[i].space = Some(gid.clone());
        space_id.insert(entity, gid);
        model.spaces.push(s);
    }
    for el in &mut elements {
        if el.space.is_none() {
            if let Some(s) = rd
                .rels
                .container
                .get(&el.entity)
                .and_then(|c| space_id.get(c))
            {
                el.space = Some(s.clone());
            }
        }
    }

    // walls
    let mut wall_index: HashMap<u32, usize> = HashMap::new();
    let wall_entities: Vec<(u32, String, String)> = recs
        .iter()
        .filter(|r| is_wall(&r.ty))
        .filter_map(|r| gids.get(&r.id).map(|g| (r.id, g.clone(), r.ty.clone())))
        .collect();
    for (entity, gid, ty) in wall_entities {
        let b = whole.remove(&entity).or_else(|| body_of(&elements, entity));
        let Some(b) = b else {
            rd.warn(
                WarningKind::WallUnmeasured,
                named(&ty, &gid),
                "no body to measure",
            );
            continue;
        };
        let pts = b.plan_points();
        let Some(rect) = plan::min_rect(&pts) else {
            rd.warn(
                WarningKind::WallUnmeasured,
                named(&ty, &gid),
                "its body has no extent in plan",
            );
            continue;
        };
        let [z0, z1] = b.z_range();
        if rect.width() < MIN_SIZE || rect.length() < MIN_SIZE || z1 - z0 < MIN_SIZE {
            rd.warn(
                WarningKind::WallUnmeasured,
                named(&ty, &gid),
                format!(
                    "its body is {:.3} × {:.3} × {:.3} m: not a wall",
                    rect.length(),
                    rect.width(),
                    z1 - z0
                ),
            );
            continue;
        }
        // a straight box: the corners of its outline in plan lie on the rectangle's long faces
        // (mitred ends allowed; points a kernel leaves inside the body do not count)
        if !rect.is_box(&plan::hull(&pts), BOX_TOL) {
            rd.warn(
                WarningKind::NotStraight,
                named(&ty, &gid),
                format!(
                    "its body is not a straight box: the smallest rectangle around it ({:.3} × {:.3} m) stands for it",
                    rect.length(),
                    rect.width()
                ),
            );
        }
        let spaces = rd
            .rels
            .bounds
            .get(&entity)
            .map(|s| s.iter().filter_map(|s| space_id.get(s).cloned()).collect())
            .unwrap_or_default();
        let kind = match rd.rels.external.get(&entity) {
            Some(true) => WallKind::Exterior,
            _ => WallKind::Interior,
        };
        wall_index.insert(entity, model.walls.len());
        model.walls.push(Wall {
            id: gid,
            axis: rect.axis(),
            thickness: rect.width(),
            height: z1 - z0,
            base_elevation: z0,
            kind,
            spaces,
            evidence: None,
            storey: storey_at(&model, &rd, entity, z0),
        });
    }

    // doors and windows, in their walls
    let fillers: Vec<(u32, String, String, OpeningKind)> = recs
        .iter()
        .filter_map(|r| {
            let kind = match ElementClass::of_type(&r.ty) {
                Some(ElementClass::Door) => OpeningKind::Door,
                Some(ElementClass::Window) => OpeningKind::Window,
                _ => return None,
            };
            let gid = gids
                .get(&r.id)
                .cloned()
                .unwrap_or_else(|| format!("#{}", r.id));
            Some((r.id, gid, r.ty.clone(), kind))
        })
        .collect();
    for (entity, gid, ty, kind) in fillers {
        let opening = rd.rels.fills.get(&entity).copied();
        let host = opening.and_then(|o| rd.rels.voids.get(&o).copied());
        let own = body_of(&elements, entity);
        let shape = opening
            .and_then(|o| opening_bodies.remove(&o))
            .or(own.clone());
        let Some(shape) = shape else {
            rd.warn(
                WarningKind::OpeningUnhosted,
                named(&ty, &gid),
                "neither it nor its opening has a body to measure",
            );
            continue;
        };
        let w = match host {
            Some(h) => match wall_index.get(&h) {
                Some(&w) => w,
                None => {
                    let what = format!(
                        "{} {}",
                        rd.ty(h),
                        gids.get(&h).cloned().unwrap_or(format!("#{h}"))
                    );
                    let why = if is_wall(rd.ty(h)) {
                        format!("its wall {what} is not in the model")
                    } else {
                        format!("it is in {what}, not in a wall")
                    };
                    rd.warn(WarningKind::OpeningUnhosted, named(&ty, &gid), why);
                    continue;
                }
            },
            None => match wall_by_position(&model.walls, &shape) {
                Some(w) => {
                    rd.warn(
                        WarningKind::OpeningByPosition,
                        named(&ty, &gid),
                        format!(
                            "no opening relation names its wall: placed in {} by its position",
                            model.walls[w].id
                        ),
                    );
                    w
                }
                None => {
                    rd.warn(
                        WarningKind::OpeningUnhosted,
                        named(&ty, &gid),
                        "in no wall (no opening relation, and no wall around it)",
                    );
                    continue;
                }
            },
        };
        match opening_in(&model.walls[w], &shape) {
            Some((offset, width, sill, height)) => {
                let wall = &model.walls[w];
                model.openings.push(Opening {
                    id: gid,
                    wall: wall.id.clone(),
                    kind,
                    offset,
                    width,
                    height,
                    sill,
                    spaces: Vec::new(),
                    evidence: None,
                    storey: wall.storey.clone(),
                });
            }
            None => rd.warn(
                WarningKind::OpeningUnhosted,
                named(&ty, &gid),
                format!("its body lies outside its wall {}", model.walls[w].id),
            ),
        }
    }

    // slabs and columns
    for el in &elements {
        let (entity, ty, gid) = (el.entity, el.ifc_type.clone(), el.id.clone());
        let class = ElementClass::of_type(&ty);
        if !matches!(class, Some(ElementClass::Slab | ElementClass::Column)) {
            continue;
        }
        let b = Body {
            v: el.vertices.clone(),
            t: el.triangles.clone(),
        };
        let [z0, z1] = b.z_range();
        if class == Some(ElementClass::Slab) {
            let top = b.face_at(z1);
            let plan_area: f64 = b
                .footprint()
                .iter()
                .map(|(r, _)| signed_area(r).abs())
                .sum();
            let top_area: f64 = top.iter().map(|(r, _)| signed_area(r).abs()).sum::<f64>() + 0.0;
            if top.is_empty() || top_area < 0.95 * plan_area {
                rd.warn(
                    WarningKind::SlabNotFlat,
                    named(&ty, &gid),
                    format!(
                        "its top is not flat ({:.1} of {:.1} m² in plan at its highest point, z from {:.3} to {:.3} m): not a model slab",
                        top_area, plan_area, z0, z1
                    ),
                );
                continue;
            }
            let roof = ty == "IFCROOF"
                || rd.under_roof(entity)
                || rd
                    .decode_id(entity)
                    .and_then(|e| {
                        e.get(8)
                            .and_then(|a| a.as_enum())
                            .map(|s| s.eq_ignore_ascii_case("ROOF"))
                    })
                    .unwrap_or(false);
            let Some(storey) = storey_at(&model, &rd, entity, z1) else {
                rd.warn(
                    WarningKind::NoStorey,
                    named(&ty, &gid),
                    "a slab needs a storey, and the file has none",
                );
                continue;
            };
            model.slabs.push(Slab {
                id: gid,
                kind: if roof {
                    SlabKind::Roof
                } else {
                    SlabKind::Floor
                },
                storey,
                polygon: top[0].0.clone(),
                top: z1,
                thickness: z1 - z0,
                thickness_source: Source::Measured,
            });
        } else if class == Some(ElementClass::Column) {
            let Some((ring, _)) = b.footprint().into_iter().next() else {
                continue;
            };
            model.columns.push(Column {
                id: gid,
                polygon: ring,
                base_elevation: z0,
                height: z1 - z0,
                wall: None,
                space: el.space.clone(),
                storey: storey_at(&model, &rd, entity, z0),
            });
        }
    }

    // storey heights: the tallest space, else the tallest wall, else up to the next storey
    for k in 0..model.storeys.len() {
        let name = model.storeys[k].name.clone();
        let of = |h: Vec<f64>| h.into_iter().fold(0.0f64, f64::max);
        let spaces = of(model
            .spaces
            .iter()
            .filter(|s| s.storey.as_ref() == Some(&name))
            .map(|s| s.height)
            .collect());
        let walls = of(model
            .walls
            .iter()
            .filter(|w| w.storey.as_ref() == Some(&name))
            .map(|w| w.height)
            .collect());
        let gap = model
            .storeys
            .get(k + 1)
            .map_or(0.0, |n| n.elevation - model.storeys[k].elevation);
        model.storeys[k].height = if spaces > 0.0 {
            spaces
        } else if walls > 0.0 {
            walls
        } else {
            gap
        };
    }

    // adjacency: spaces bounded by one wall
    let label: HashMap<&str, &Label> = model
        .spaces
        .iter()
        .map(|s| (s.id.as_str(), &s.source_label))
        .collect();
    let mut adjacency: BTreeSet<[Label; 2]> = BTreeSet::new();
    for w in &model.walls {
        for (i, a) in w.spaces.iter().enumerate() {
            for b in &w.spaces[i + 1..] {
                if let (Some(&la), Some(&lb)) = (label.get(a.as_str()), label.get(b.as_str())) {
                    let mut p = [la.clone(), lb.clone()];
                    p.sort();
                    adjacency.insert(p);
                }
            }
        }
    }
    model.adjacency = adjacency.into_iter().collect();
    model.validate()?;
    Ok(Read {
        schema,
        unit_scale: scale,
        counts,
        model,
        elements,
        warnings: rd.warnings,
    })
}

/// The wall whose rectangle holds the body's centre in plan (within 5 cm of its faces), and
/// whose height spans it.
fn wall_by_position(walls: &[Wall], b: &Body) -> Option<usize> {
    let n = b.v.len().max(1) as f64;
    let c = b.v.iter().fold([0.0; 3], |a, p| {
        [a[0] + p[0] / n, a[1] + p[1] / n, a[2] + p[2] / n]
    });
    walls.iter().position(|w| {
        let (a, l) = (w.axis[0], w.length());
        if l <= 0.0 {
            return false;
        }
        let d = [(w.axis[1][0] - a[0]) / l, (w.axis[1][1] - a[1]) / l];
        let (x, y) = (c[0] - a[0], c[1] - a[1]);
        let along = x * d[0] + y * d[1];
        let across = (-x * d[1] + y * d[0]).abs();
        (0.0..=l).contains(&along)
            && across <= w.thickness / 2.0 + 0.05
            && (w.base_elevation..=w.base_elevation + w.height).contains(&c[2])
    })
}

/// An opening's body measured in its wall: the offset of its centre from the axis's start,
/// its width along the axis, sill above the wall's base and height, clipped to the wall.
fn opening_in(w: &Wall, b: &Body) -> Option<(f64, f64, f64, f64)> {
    let (a, l) = (w.axis[0], w.length());
    if l <= 0.0 {
        return None;
    }
    let d = [(w.axis[1][0] - a[0]) / l, (w.axis[1][1] - a[1]) / l];
    let mut along = [f64::INFINITY, f64::NEG_INFINITY];
    for p in &b.v {
        let s = (p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1];
        along = [along[0].min(s), along[1].max(s)];
    }
    let [z0, z1] = b.z_range();
    let (lo, hi) = (along[0].max(0.0), along[1].min(l));
    let top = w.base_elevation + w.height;
    let (zlo, zhi) = (z0.max(w.base_elevation), z1.min(top));
    if hi - lo < MIN_SIZE || zhi - zlo < MIN_SIZE {
        return None;
    }
    Some(((lo + hi) / 2.0, hi - lo, zlo - w.base_elevation, zhi - zlo))
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEADER: &str = "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION((''),'2;1');\nFILE_NAME('t.ifc','',(''),(''),'','','');\n";

    fn file(schema: &str, data: &str) -> Vec<u8> {
        format!("{HEADER}FILE_SCHEMA(('{schema}'));\nENDSEC;\nDATA;\n{data}ENDSEC;\nEND-ISO-10303-21;\n").into_bytes()
    }

    #[test]
    fn what_is_not_ifc_is_an_error() {
        assert!(matches!(
            read(b"ply\nformat ascii 1.0\n"),
            Err(IfcError::NotStep)
        ));
        assert!(matches!(read(b""), Err(IfcError::NotStep)));
        let no_schema = format!("{HEADER}ENDSEC;\nDATA;\nENDSEC;\n");
        assert!(matches!(
            read(no_schema.as_bytes()),
            Err(IfcError::NoSchema)
        ));
        assert!(
            matches!(read(&file("IFC2X2_FINAL", "")), Err(IfcError::Schema(s)) if s == "IFC2X2_FINAL")
        );
        assert!(matches!(
            read(&file("IFC4", "#1=IFCWALL('x',$,$,$,$,$,$,$,$);\n")),
            Err(IfcError::NoProject)
        ));
        assert_eq!(
            IfcError::Schema("IFC2X2_FINAL".into()).to_string(),
            "schema IFC2X2_FINAL is not supported: IFC2X3 and IFC4 are"
        );
    }

    /// A storey with a wall of 4 m × 0.2 m × 2.7 m (in millimetres), a door in an opening, a
    /// window that no relation places, and a record the parser cannot read.
    const HOUSE: &str = "#1=IFCPROJECT('p',$,'P',$,$,$,$,(#10),#5);
#2=IFCSIUNIT(*,.LENGTHUNIT.,.MILLI.,.METRE.);
#5=IFCUNITASSIGNMENT((#2));
#6=IFCCARTESIANPOINT((0.,0.,0.));
#7=IFCAXIS2PLACEMENT3D(#6,$,$);
#10=IFCGEOMETRICREPRESENTATIONCONTEXT($,'Model',3,1.E-05,#7,$);
#20=IFCLOCALPLACEMENT($,#7);
#21=IFCBUILDINGSTOREY('s',$,'Ground',$,$,#20,$,$,.ELEMENT.,0.);
#22=IFCRELAGGREGATES('a',$,$,$,#1,(#21));
#30=IFCCARTESIANPOINT((2000.,100.));
#31=IFCAXIS2PLACEMENT2D(#30,$);
#32=IFCRECTANGLEPROFILEDEF(.AREA.,$,#31,4000.,200.);
#33=IFCDIRECTION((0.,0.,1.));
#34=IFCEXTRUDEDAREASOLID(#32,#7,#33,2700.);
#35=IFCSHAPEREPRESENTATION(#10,'Body','SweptSolid',(#34));
#36=IFCPRODUCTDEFINITIONSHAPE($,$,(#35));
#37=IFCWALL('w',$,'W',$,$,#20,#36,$,$);
#40=IFCCARTESIANPOINT((1000.,100.));
#41=IFCAXIS2PLACEMENT2D(#40,$);
#42=IFCRECTANGLEPROFILEDEF(.AREA.,$,#41,900.,400.);
#43=IFCEXTRUDEDAREASOLID(#42,#7,#33,2100.);
#44=IFCSHAPEREPRESENTATION(#10,'Body','SweptSolid',(#43));
#45=IFCPRODUCTDEFINITIONSHAPE($,$,(#44));
#46=IFCOPENINGELEMENT('o',$,$,$,$,#20,#45,$,$);
#47=IFCRELVOIDSELEMENT('v',$,$,$,#37,#46);
#48=IFCDOOR('d',$,'D',$,$,#20,$,$,2100.,900.,$,$,$);
#49=IFCRELFILLSELEMENT('f',$,$,$,#46,#48);
#50=IFCRELCONTAINEDINSPATIALSTRUCTURE('c',$,$,$,(#37,#48,#60),#21);
#51=IFCCARTESIANPOINT((3000.,100.));
#52=IFCAXIS2PLACEMENT2D(#51,$);
#53=IFCRECTANGLEPROFILEDEF(.AREA.,$,#52,600.,100.);
#54=IFCCARTESIANPOINT((0.,0.,900.));
#55=IFCAXIS2PLACEMENT3D(#54,$,$);
#56=IFCEXTRUDEDAREASOLID(#53,#55,#33,1200.);
#57=IFCSHAPEREPRESENTATION(#10,'Body','SweptSolid',(#56));
#58=IFCPRODUCTDEFINITIONSHAPE($,$,(#57));
#60=IFCWINDOW('n',$,'N',$,$,#20,#58,$,$,1200.,600.,$,$,$);
#70=IFCWALL('bad',$,'broken',$,$,#20,#999,$,$);
";

    #[test]
    fn a_small_house_in_millimetres() {
        let r = read(&file("IFC4", HOUSE)).unwrap();
        assert_eq!(r.unit_scale, 0.001);
        assert_eq!(
            (
                r.counts.storeys,
                r.counts.walls,
                r.counts.doors,
                r.counts.windows
            ),
            (1, 2, 1, 1)
        );
        let m = &r.model;
        assert_eq!(m.storeys.len(), 1);
        assert_eq!(m.storeys[0].name, "Ground");
        assert_eq!(m.walls.len(), 1, "{:?}", r.warnings);
        let w = &m.walls[0];
        let close = |a: f64, b: f64| (a - b).abs() < 1e-4;
        assert!(
            close(w.thickness, 0.2) && close(w.height, 2.7) && close(w.base_elevation, 0.0),
            "{w:?}"
        );
        assert!(close(w.length(), 4.0), "{w:?}");
        let mut xs = [w.axis[0][0], w.axis[1][0]];
        xs.sort_by(f64::total_cmp);
        assert!(
            close(xs[0], 0.0) && close(xs[1], 4.0) && close(w.axis[0][1], 0.1),
            "{w:?}"
        );
        assert_eq!(w.storey.as_deref(), Some("Ground"));
        // the door by its opening, the window by its position
        assert_eq!(m.openings.len(), 2, "{:?}", r.warnings);
        let d = m.openings.iter().find(|o| o.id == "d").unwrap();
        let from_start = |o: &Opening| {
            if w.axis[0][0] < w.axis[1][0] {
                o.offset
            } else {
                4.0 - o.offset
            }
        };
        assert!(
            close(from_start(d), 1.0)
                && close(d.width, 0.9)
                && close(d.height, 2.1)
                && close(d.sill, 0.0),
            "{d:?}"
        );
        let n = m.openings.iter().find(|o| o.id == "n").unwrap();
        assert!(
            close(from_start(n), 3.0)
                && close(n.width, 0.6)
                && close(n.height, 1.2)
                && close(n.sill, 0.9),
            "{n:?}"
        );
        let kinds: Vec<WarningKind> = r.warnings.iter().map(|w| w.kind).collect();
        assert!(
            kinds.contains(&WarningKind::OpeningByPosition),
            "{:?}",
            r.warnings
        );
        // the wall whose representation is missing is named, not a panic
        assert!(
            r.warnings.iter().any(|w| w.element.contains("bad")),
            "{:?}",
            r.warnings
        );
        // the wall's triangles have the door cut out: more than a box's 12
        let e = r.elements.iter().find(|e| e.id == "w").unwrap();
        assert_eq!(e.class, ElementClass::Wall);
        assert!(e.triangles.len() > 12, "{}", e.triangles.len());
        assert_eq!(e.storey.as_deref(), Some("Ground"));
    }
}
