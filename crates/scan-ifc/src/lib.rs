//! A terrestrial laser scan simulated from a real building's IFC model (issue 29): the
//! model's own triangles ([`spacewise_ifc::Element`]) ray cast from stations in its spaces,
//! with occlusion, range noise, window panes that let most rays through and doors open or
//! closed; each point classed by the element it hit and labelled with the space of the
//! station that saw it.
//!
//! It is a reference for the pipeline, so it knows nothing of it: it depends on the model,
//! the cloud's columns and the IFC reader, never on `spacewise-pipeline` or
//! `spacewise-segment`.
//!
//! - [`stations`]: where the scanner stands ([`default_stations`]: the pole of
//!   inaccessibility of every space's footprint, more in big spaces; [`stations_at`]: given),
//! - [`Scene`]: the triangles in a bounding volume hierarchy (`bvh`) and the nearest hit of a ray,
//! - [`scan`]: rings of rays from every station, the hits classed and labelled.
//!
//! The same model, stations and options give the same points, in the same order.

mod ray;
mod rng;
pub mod stations;

pub use ray::{Hit, Mesh, Scene};
pub use stations::{default_stations, stations_at};

use rayon::prelude::*;
use spacewise_cloud::{Class, PointCloud, NO_SPACE};
use spacewise_ifc::{Element, ElementClass, Read};
use spacewise_model::{Label, Model};

/// Why a scan could not be made.
#[derive(Debug, thiserror::Error)]
pub enum ScanError {
    #[error("the model has no element with triangles to scan")]
    NoElements,
    #[error("no station: the model has no space with an inside point and no wall to stand between (give --stations)")]
    NoStations,
    #[error("station {index} at ({:.3}, {:.3}, {:.3}) is outside the model (x {:.3} to {:.3}, y {:.3} to {:.3}, z {:.3} to {:.3})", at[0], at[1], at[2], lo[0], hi[0], lo[1], hi[1], lo[2], hi[2])]
    StationOutside {
        index: usize,
        at: [f64; 3],
        lo: [f64; 3],
        hi: [f64; 3],
    },
    #[error("{name} must be {what}, not {value}")]
    BadOption {
        name: &'static str,
        what: &'static str,
        value: f64,
    },
}

/// Doors as the scanner finds them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Doors {
    /// Every door's leaf left out: rays pass the opening.
    Open,
    /// Every door's triangles scanned (class door).
    Closed,
}

/// Which points carry the space label (as `spacewise synth --labels-on`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LabelsOn {
    Floor,
    Ceiling,
    Both,
}

/// How to scan.
#[derive(Debug, Clone, PartialEq)]
pub struct ScanOptions {
    pub seed: u64,
    /// Angular step between rays, vertically and (at the horizon) horizontally, degrees.
    pub step_deg: f64,
    /// Lowest elevation of a ray, degrees (the scanner's blind cone under it).
    pub lowest_deg: f64,
    /// Range noise at 0 m (m, one standard deviation); it grows by 1/20 a metre of range.
    pub noise: f64,
    /// Farthest return (m).
    pub max_range: f64,
    /// Share of the rays reaching a window pane that return from it (the rest pass).
    pub glass_return: f64,
    pub doors: Doors,
    pub labels_on: LabelsOn,
    /// Scanner height over a space's floor (m; 60 % of a lower space's height).
    pub station_height: f64,
    /// Floor area each default station covers (m²): a space gets one per this much.
    pub area_per_station: f64,
}

impl Default for ScanOptions {
    fn default() -> ScanOptions {
        ScanOptions {
            seed: 1,
            step_deg: 0.4,
            lowest_deg: -60.0,
            noise: 0.002,
            max_range: 60.0,
            glass_return: 0.25,
            doors: Doors::Closed,
            labels_on: LabelsOn::Floor,
            station_height: 1.5,
            area_per_station: 40.0,
        }
    }
}

impl ScanOptions {
    /// An error for the first option out of its range.
    pub fn validate(&self) -> Result<(), ScanError> {
        let checks: [(&'static str, f64, bool, &'static str); 7] = [
            (
                "step",
                self.step_deg,
                (0.01..=10.0).contains(&self.step_deg),
                "from 0.01 to 10 degrees",
            ),
            (
                "lowest elevation",
                self.lowest_deg,
                (-90.0..=0.0).contains(&self.lowest_deg),
                "from -90 to 0 degrees",
            ),
            (
                "noise",
                self.noise,
                (0.0..=0.5).contains(&self.noise),
                "from 0 to 0.5 m",
            ),
            (
                "max range",
                self.max_range,
                (1.0..=10_000.0).contains(&self.max_range),
                "from 1 to 10 000 m",
            ),
            (
                "glass return",
                self.glass_return,
                (0.0..=1.0).contains(&self.glass_return),
                "a share from 0 to 1",
            ),
            (
                "station height",
                self.station_height,
                (0.1..=10.0).contains(&self.station_height),
                "from 0.1 to 10 m",
            ),
            (
                "area per station",
                self.area_per_station,
                (1.0..=1e6).contains(&self.area_per_station),
                "from 1 to 1e6 m²",
            ),
        ];
        match checks.into_iter().find(|c| !c.2) {
            Some((name, value, _, what)) => Err(ScanError::BadOption { name, what, value }),
            None => Ok(()),
        }
    }
}

/// A scanner position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Station {
    /// World coordinates of the scanner's centre.
    pub p: [f64; 3],
    /// The space it stands in (index into the model's spaces), whose label its points carry.
    pub space: Option<usize>,
}

/// A simulated scan.
#[derive(Debug, Clone)]
pub struct Scan {
    /// The points in world coordinates: class from the element hit, space (the model's spaces
    /// numbered 1, 2, ... in their order, as [`numbered`] labels them) on the points
    /// [`ScanOptions::labels_on`] names.
    pub cloud: PointCloud,
    pub stations: Vec<Station>,
    /// Per point, the station (index into `stations`) that saw it.
    pub station_of: Vec<u32>,
    /// Per point, the element (index into the read's elements) it lies on.
    pub element_of: Vec<u32>,
    /// Rays cast, and rays that returned nothing (into the open, past the range).
    pub rays: usize,
    pub misses: usize,
}

impl Scan {
    /// The cloud as a scanner gives it: coordinates only.
    pub fn raw_cloud(&self) -> PointCloud {
        let mut raw = self.cloud.clone();
        raw.class.fill(Class::Other);
        raw.space.fill(NO_SPACE);
        raw.labels = Default::default();
        raw
    }

    /// The stations' positions.
    pub fn positions(&self) -> Vec<[f64; 3]> {
        self.stations.iter().map(|s| s.p).collect()
    }
}

/// The class a point on an element of class `c` takes, its surface's normal (facing the
/// scanner) `n`: walls, columns and curtain walls are wall; slabs and coverings floor where
/// they face up, ceiling where they face down (a covering's upright side is wall, a slab's
/// edge clutter); doors and windows their own; the rest (stairs, furniture, proxies) clutter.
pub fn class_of(c: ElementClass, n: [f64; 3]) -> Class {
    use ElementClass::*;
    match c {
        Wall | Column | CurtainWall => Class::Wall,
        Slab | Covering if n[2] > 0.5 => Class::Floor,
        Slab | Covering if n[2] < -0.5 => Class::Ceiling,
        Covering => Class::Wall,
        Door => Class::Door,
        Window => Class::Window,
        _ => Class::Clutter,
    }
}

/// A window's panes: the inside of its extent along its long side in plan and in height,
/// less [`FRAME`] all round (the frame, which returns every ray).
#[derive(Debug, Clone, Copy)]
struct Panes {
    o: [f64; 2],
    u: [f64; 2],
    len: f64,
    z: [f64; 2],
}

/// Width of a window's frame (m): hits closer than this to its extent's edges are frame.
const FRAME: f64 = 0.06;

impl Panes {
    fn of(e: &Element) -> Option<Panes> {
        let plan: Vec<[f64; 2]> = e.vertices.iter().map(|p| [p[0], p[1]]).collect();
        let r = spacewise_ifc::min_rect(&plan)?;
        let [a, b] = r.axis();
        let len = r.length();
        if len <= 2.0 * FRAME {
            return None;
        }
        let u = [(b[0] - a[0]) / len, (b[1] - a[1]) / len];
        let z = e
            .vertices
            .iter()
            .fold([f64::INFINITY, f64::NEG_INFINITY], |z, p| {
                [z[0].min(p[2]), z[1].max(p[2])]
            });
        Some(Panes { o: a, u, len, z })
    }

    fn holds(&self, p: [f64; 3]) -> bool {
        let s = (p[0] - self.o[0]) * self.u[0] + (p[1] - self.o[1]) * self.u[1];
        s > FRAME && s < self.len - FRAME && p[2] > self.z[0] + FRAME && p[2] < self.z[1] - FRAME
    }
}

/// The elements a scan sees: all with triangles but spaces (volumes, not surfaces) and,
/// with `Doors::Open`, doors; their indices into `elements`.
pub fn scanned(elements: &[Element], doors: Doors) -> Vec<usize> {
    (0..elements.len())
        .filter(|&i| match elements[i].class {
            ElementClass::Space => false,
            ElementClass::Door => doors == Doors::Closed,
            _ => true,
        })
        .collect()
}

/// The bounds (min and max corners) of the elements' vertices, spaces included.
pub fn bounds(elements: &[Element]) -> Option<([f64; 3], [f64; 3])> {
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in elements.iter().flat_map(|e| e.vertices.iter()) {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (lo[0] <= hi[0]).then_some((lo, hi))
}

/// The model with its spaces labelled 1, 2, ... in their order, as a scan labels its points
/// (the formats that carry a space per point store integers, and an IFC's space names are
/// text), its adjacency with them: the reference a scan is scored against. Each space keeps
/// its `GlobalId` as its id; [`space_names`] pairs the numbers with the names.
pub fn numbered(model: &Model) -> Model {
    let mut m = model.clone();
    let number = |l: &Label| {
        model
            .spaces
            .iter()
            .position(|s| s.source_label == *l)
            .map(|k| Label::Int(k as i64 + 1))
    };
    m.adjacency = model
        .adjacency
        .iter()
        .filter_map(|[a, b]| {
            let mut p = [number(a)?, number(b)?];
            p.sort();
            Some(p)
        })
        .collect();
    for (k, s) in m.spaces.iter_mut().enumerate() {
        s.source_label = Label::Int(k as i64 + 1);
    }
    m
}

/// Each space's number (as [`numbered`] and [`scan`] label it), id and name (its label in the
/// IFC).
pub fn space_names(model: &Model) -> Vec<(i64, String, String)> {
    model
        .spaces
        .iter()
        .enumerate()
        .map(|(k, s)| (k as i64 + 1, s.id.clone(), s.source_label.to_string()))
        .collect()
}

/// The adjacency of the model's spaces (pairs of labels) over their labels, as the
/// pipeline takes it; the spaces of a model without any pair are all on their own.
pub fn adjacency(model: &Model) -> spacewise_cloud::Adjacency {
    let labels: Vec<Label> = model
        .spaces
        .iter()
        .map(|s| s.source_label.clone())
        .collect();
    let at = |l: &Label| labels.iter().position(|x| x == l);
    let pairs = model
        .adjacency
        .iter()
        .filter_map(|[a, b]| {
            let (a, b) = (at(a)?, at(b)?);
            (a != b).then(|| (a.min(b), a.max(b)))
        })
        .collect();
    spacewise_cloud::Adjacency {
        labels,
        pairs,
        warnings: Vec::new(),
    }
}

/// Faces of panes passed at most this many times a ray.
const MAX_PASSES: usize = 16;
/// A return closer than this to the scanner is dropped (m), as is one whose incidence is
/// more grazing than [`MIN_COS`].
const MIN_RANGE: f64 = 0.1;
const MIN_COS: f64 = 0.03;

/// One ring of rays cast: its returns (point, class, element), rays and misses.
struct Ring {
    points: Vec<([f64; 3], Class, u32)>,
    rays: usize,
    misses: usize,
}

/// Scans the elements of `read` from `stations`; `progress` is called once a station is done.
pub fn scan(
    read: &Read,
    stations: &[Station],
    o: &ScanOptions,
    progress: &(dyn Fn() + Sync),
) -> Result<Scan, ScanError> {
    o.validate()?;
    if stations.is_empty() {
        return Err(ScanError::NoStations);
    }
    let els = &read.elements;
    let seen = scanned(els, o.doors);
    let meshes: Vec<Mesh> = seen
        .iter()
        .map(|&i| (els[i].vertices.as_slice(), els[i].triangles.as_slice()))
        .collect();
    let scene = Scene::new(&meshes);
    if scene.is_empty() {
        return Err(ScanError::NoElements);
    }
    tracing::info!(
        "scan: {} triangles of {} elements in the hierarchy, {} stations, step {}°",
        scene.len(),
        seen.len(),
        stations.len(),
        o.step_deg
    );
    let panes: Vec<Option<Panes>> = seen
        .iter()
        .map(|&i| match els[i].class {
            ElementClass::Window => Panes::of(&els[i]),
            _ => None,
        })
        .collect();
    let mut cloud = PointCloud::default();
    let ids: Vec<u32> = (0..read.model.spaces.len())
        .map(|k| cloud.labels.intern(Label::Int(k as i64 + 1)))
        .collect();
    let step = o.step_deg.to_radians();
    let lowest = o.lowest_deg.to_radians();
    let rings = (((std::f64::consts::FRAC_PI_2 - lowest) / step).floor() as usize).max(1);
    let (mut station_of, mut element_of) = (Vec::new(), Vec::new());
    let (mut rays, mut misses) = (0, 0);
    for (k, st) in stations.iter().enumerate() {
        // one ring of rays at each elevation, cast in parallel, gathered in ring order
        let hits: Vec<Ring> = (0..rings)
            .into_par_iter()
            .map(|ring| {
                let el = lowest + (ring as f64 + 0.5) * step;
                let n = ((std::f64::consts::TAU * el.cos() / step).round() as usize).max(1);
                let mut rng = rng::Stream::of(&[o.seed, k as u64, ring as u64]);
                let phase = rng.unit();
                let mut pts = Vec::with_capacity(n / 2);
                let mut miss = 0;
                for j in 0..n {
                    let az = (j as f64 + phase) * std::f64::consts::TAU / n as f64;
                    let d = [el.cos() * az.cos(), el.cos() * az.sin(), el.sin()];
                    match cast(&scene, &panes, st.p, d, o, &mut rng) {
                        Some((p, mesh, normal)) => {
                            let e = seen[mesh as usize];
                            pts.push((p, class_of(els[e].class, normal), e as u32));
                        }
                        None => miss += 1,
                    }
                }
                Ring {
                    points: pts,
                    rays: n,
                    misses: miss,
                }
            })
            .collect();
        for ring in hits {
            rays += ring.rays;
            misses += ring.misses;
            for (p, class, e) in ring.points {
                let labelled = match o.labels_on {
                    LabelsOn::Floor => class == Class::Floor,
                    LabelsOn::Ceiling => class == Class::Ceiling,
                    LabelsOn::Both => matches!(class, Class::Floor | Class::Ceiling),
                };
                let space = match st.space {
                    Some(s) if labelled => ids[s],
                    _ => NO_SPACE,
                };
                cloud.push(p, class, space);
                station_of.push(k as u32);
                element_of.push(e);
            }
        }
        progress();
    }
    tracing::info!(
        "scan: {} points of {} rays ({} into the open or past {} m)",
        cloud.len(),
        rays,
        misses,
        o.max_range
    );
    Ok(Scan {
        cloud,
        stations: stations.to_vec(),
        station_of,
        element_of,
        rays,
        misses,
    })
}

/// One ray from `p` along `d`: its return (world point with range noise, the mesh, its
/// normal), passing window panes but for `glass_return` of them; `None` for no return.
fn cast(
    scene: &Scene,
    panes: &[Option<Panes>],
    p: [f64; 3],
    d: [f64; 3],
    o: &ScanOptions,
    rng: &mut rng::Stream,
) -> Option<([f64; 3], u32, [f64; 3])> {
    let mut t0 = MIN_RANGE;
    // the window whose pane the ray went through: its other faces pass too
    let mut through = None;
    for _ in 0..MAX_PASSES {
        let h = scene.first_hit(p, d, t0, o.max_range)?;
        let at = [p[0] + d[0] * h.t, p[1] + d[1] * h.t, p[2] + d[2] * h.t];
        if let Some(w) = &panes[h.mesh as usize] {
            if w.holds(at) && (through == Some(h.mesh) || rng.unit() >= o.glass_return) {
                through = Some(h.mesh);
                t0 = h.t + 1e-4;
                continue;
            }
        }
        let cos = -(h.normal[0] * d[0] + h.normal[1] * d[1] + h.normal[2] * d[2]);
        if cos < MIN_COS {
            return None;
        }
        let t = h.t + o.noise * (1.0 + h.t / 20.0) * rng.gauss();
        return Some((
            [p[0] + d[0] * t, p[1] + d[1] * t, p[2] + d[2] * t],
            h.mesh,
            h.normal,
        ));
    }
    None
}

#[cfg(test)]
mod tests {
    use super::ray::tests::cuboid;
    use super::*;
    use spacewise_model::Space;

    fn element(id: &str, class: ElementClass, (v, t): (Vec<[f64; 3]>, Vec<[u32; 3]>)) -> Element {
        Element {
            id: id.into(),
            entity: 1,
            ifc_type: "IFCX".into(),
            class,
            storey: None,
            space: None,
            vertices: v,
            triangles: t,
        }
    }

    /// A room 6 × 4 × 3 m: a floor slab, a ceiling slab, four walls 0.2 m thick, the one at
    /// x = 6 with a window 2 × 1.5 m (panes) whose outside is a far wall at x = 20, and a
    /// door in the wall at x = 0 (a leaf with a far wall behind at x = -10).
    fn room() -> Read {
        let mut e = vec![
            element(
                "floor",
                ElementClass::Slab,
                cuboid([-0.2, -0.2, -0.3], [6.2, 4.2, 0.0], false),
            ),
            element(
                "ceiling",
                ElementClass::Slab,
                cuboid([-0.2, -0.2, 3.0], [6.2, 4.2, 3.3], true),
            ),
            element(
                "s",
                ElementClass::Wall,
                cuboid([-0.2, -0.2, 0.0], [6.2, 0.0, 3.0], false),
            ),
            element(
                "n",
                ElementClass::Wall,
                cuboid([-0.2, 4.0, 0.0], [6.2, 4.2, 3.0], false),
            ),
            // the east wall around its window (below, above, either side)
            element(
                "e1",
                ElementClass::Wall,
                cuboid([6.0, 0.0, 0.0], [6.2, 4.0, 0.9], false),
            ),
            element(
                "e2",
                ElementClass::Wall,
                cuboid([6.0, 0.0, 2.4], [6.2, 4.0, 3.0], false),
            ),
            element(
                "e3",
                ElementClass::Wall,
                cuboid([6.0, 0.0, 0.9], [6.2, 1.0, 2.4], false),
            ),
            element(
                "e4",
                ElementClass::Wall,
                cuboid([6.0, 3.0, 0.9], [6.2, 4.0, 2.4], false),
            ),
            element(
                "window",
                ElementClass::Window,
                cuboid([6.05, 1.0, 0.9], [6.15, 3.0, 2.4], false),
            ),
            element(
                "far",
                ElementClass::Other,
                cuboid([20.0, -10.0, -5.0], [20.5, 10.0, 10.0], false),
            ),
            element(
                "w",
                ElementClass::Wall,
                cuboid([-0.2, 0.0, 0.0], [0.0, 4.0, 3.0], false),
            ),
            element(
                "door",
                ElementClass::Door,
                cuboid([-0.15, 1.5, 0.0], [-0.1, 2.5, 2.1], false),
            ),
            element(
                "space",
                ElementClass::Space,
                cuboid([0.0, 0.0, 0.0], [6.0, 4.0, 3.0], false),
            ),
        ];
        // the west wall has the door's hole: split it
        e.retain(|x| x.id != "w");
        e.push(element(
            "w1",
            ElementClass::Wall,
            cuboid([-0.2, 0.0, 0.0], [0.0, 1.5, 3.0], false),
        ));
        e.push(element(
            "w2",
            ElementClass::Wall,
            cuboid([-0.2, 2.5, 0.0], [0.0, 4.0, 3.0], false),
        ));
        e.push(element(
            "w3",
            ElementClass::Wall,
            cuboid([-0.2, 1.5, 2.1], [0.0, 2.5, 3.0], false),
        ));
        e.push(element(
            "behind",
            ElementClass::Other,
            cuboid([-10.5, -10.0, -5.0], [-10.0, 10.0, 10.0], false),
        ));
        let mut model = Model::default();
        model.spaces.push(Space::new(
            "space",
            Label::Int(7),
            vec![[0.0, 0.0], [6.0, 0.0], [6.0, 4.0], [0.0, 4.0]],
            0.0,
            3.0,
        ));
        Read {
            schema: "IFC4".into(),
            unit_scale: 1.0,
            counts: Default::default(),
            model,
            elements: e,
            warnings: Vec::new(),
        }
    }

    fn opts() -> ScanOptions {
        ScanOptions {
            step_deg: 1.0,
            ..ScanOptions::default()
        }
    }

    fn count(s: &Scan, read: &Read, id: &str) -> usize {
        s.element_of
            .iter()
            .filter(|&&e| read.elements[e as usize].id == id)
            .count()
    }

    #[test]
    fn a_room_scanned_from_its_pole() {
        let r = room();
        let (st, notes) = default_stations(&r.model, &opts());
        assert!(notes.is_empty(), "{notes:?}");
        assert_eq!(st.len(), 1);
        assert!(
            (st[0].p[0] - 3.0).abs() < 0.2 && (st[0].p[1] - 2.0).abs() < 0.2,
            "{st:?}"
        );
        assert!((st[0].p[2] - 1.5).abs() < 1e-9);
        let s = scan(&r, &st, &opts(), &|| {}).unwrap();
        assert_eq!(s.cloud.len(), s.station_of.len());
        assert!(s.cloud.len() > 20_000, "{}", s.cloud.len());
        // nothing from the space's volume; every point on a surface of the room (or seen
        // through the window and the door's hole... which is closed)
        assert_eq!(count(&s, &r, "space"), 0);
        assert_eq!(count(&s, &r, "behind"), 0, "the door is closed");
        let of = |c: Class| s.cloud.class.iter().filter(|k| **k == c).count();
        assert!(of(Class::Floor) > 1000 && of(Class::Ceiling) > 1000 && of(Class::Wall) > 5000);
        assert!(of(Class::Door) > 100 && of(Class::Window) > 100);
        // floor points labelled with the space, the rest not
        let label = s.cloud.labels.find(&Label::Int(1)).unwrap();
        for i in 0..s.cloud.len() {
            let floor = s.cloud.class[i] == Class::Floor;
            assert_eq!(s.cloud.space[i] == label, floor, "point {i}");
            if floor {
                assert!(s.cloud.z[i].abs() < 0.02, "{}", s.cloud.z[i]);
            }
        }
        // the same scan twice
        let t = scan(&r, &st, &opts(), &|| {}).unwrap();
        assert_eq!(
            (s.cloud.x.clone(), s.cloud.class.clone()),
            (t.cloud.x.clone(), t.cloud.class.clone())
        );
        let other = scan(&r, &st, &ScanOptions { seed: 2, ..opts() }, &|| {}).unwrap();
        assert_ne!(s.cloud.x, other.cloud.x, "another seed, other noise");
    }

    #[test]
    fn glass_lets_most_rays_pass_and_open_doors_all() {
        let r = room();
        let (st, _) = default_stations(&r.model, &opts());
        let s = scan(&r, &st, &opts(), &|| {}).unwrap();
        // the rays through the panes: about a quarter return from the glass, the rest go on
        // to the far wall
        let (glass, far) = (count(&s, &r, "window"), count(&s, &r, "far"));
        assert!(far > 0 && glass > 0, "{glass} {far}");
        let share = glass as f64 / (glass + far) as f64;
        assert!(
            share > 0.2 && share < 0.45,
            "{glass} on the window, {far} beyond: {share}"
        );
        let none = ScanOptions {
            glass_return: 1.0,
            ..opts()
        };
        assert_eq!(count(&scan(&r, &st, &none, &|| {}).unwrap(), &r, "far"), 0);
        let open = ScanOptions {
            doors: Doors::Open,
            ..opts()
        };
        let s = scan(&r, &st, &open, &|| {}).unwrap();
        assert_eq!(count(&s, &r, "door"), 0);
        assert!(count(&s, &r, "behind") > 100, "seen through the open door");
    }

    #[test]
    fn classes_by_element_and_side() {
        let up = [0.0, 0.0, 1.0];
        let down = [0.0, 0.0, -1.0];
        let side = [1.0, 0.0, 0.0];
        assert_eq!(class_of(ElementClass::Slab, up), Class::Floor);
        assert_eq!(class_of(ElementClass::Slab, down), Class::Ceiling);
        assert_eq!(class_of(ElementClass::Covering, down), Class::Ceiling);
        assert_eq!(class_of(ElementClass::Covering, side), Class::Wall);
        assert_eq!(class_of(ElementClass::Column, side), Class::Wall);
        assert_eq!(class_of(ElementClass::CurtainWall, side), Class::Wall);
        assert_eq!(class_of(ElementClass::Stair, up), Class::Clutter);
        assert_eq!(class_of(ElementClass::Furniture, up), Class::Clutter);
        assert_eq!(class_of(ElementClass::Door, side), Class::Door);
    }

    #[test]
    fn bad_options_and_stations_are_errors() {
        let r = room();
        let bad = ScanOptions {
            step_deg: 0.0,
            ..opts()
        };
        let e = scan(&r, &[], &bad, &|| {}).unwrap_err();
        assert_eq!(e.to_string(), "step must be from 0.01 to 10 degrees, not 0");
        assert!(matches!(
            scan(&r, &[], &opts(), &|| {}),
            Err(ScanError::NoStations)
        ));
        let b = bounds(&r.elements).unwrap();
        let e = stations_at(&r.model, &[[3.0, 2.0, 1.5], [100.0, 2.0, 1.5]], b).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("station 2 at (100.000, 2.000, 1.500) is outside the model"),
            "{e}"
        );
        let st = stations_at(&r.model, &[[3.0, 2.0, 1.5], [-5.0, 2.0, 1.5]], b).unwrap();
        assert_eq!(st[0].space, Some(0));
        assert_eq!(st[1].space, None);
        let empty = Read {
            elements: Vec::new(),
            ..room()
        };
        assert!(matches!(
            scan(&empty, &st, &opts(), &|| {}),
            Err(ScanError::NoElements)
        ));
        // the reference numbered as the scan labels its points, the names kept beside
        let mut m = r.model.clone();
        m.spaces.push(m.spaces[0].clone());
        m.spaces[1].source_label = Label::Text("Hall".into());
        m.adjacency = vec![[Label::Int(7), Label::Text("Hall".into())]];
        let n = numbered(&m);
        let labels: Vec<&Label> = n.spaces.iter().map(|s| &s.source_label).collect();
        assert_eq!(labels, [&Label::Int(1), &Label::Int(2)]);
        assert_eq!(n.adjacency, vec![[Label::Int(1), Label::Int(2)]]);
        assert_eq!(
            space_names(&m)[1],
            (2, "space".to_string(), "Hall".to_string())
        );
        assert_eq!(
            adjacency(&n).pairs.into_iter().collect::<Vec<_>>(),
            [(0, 1)]
        );
    }
}
