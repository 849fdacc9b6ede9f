//! `spacewise synth`: labelled laser scans of generated buildings, with their reference model.
//!
//! A seed gives a floor plan ([`layout`]), furniture and scanner stations, and a simulated scan
//! ([`scan`]): rays cast from each station, first hits with range noise, weak grazing returns
//! dropped, space labels from the station that saw each point (so they leak through doors),
//! semantic labels with a tunable share of mislabels, and a few outliers. The storey is then
//! rotated and moved (georeferenced if asked). The reference model follows the `model.json`
//! contract, so `spacewise eval` can score a reconstruction against it.
//!
//! ```
//! use spacewise_synth::{generate, SynthOptions};
//! let b = generate(&SynthOptions { seed: 3, points: 20_000, ..SynthOptions::default() });
//! assert!(b.cloud.len() > 10_000);
//! assert!(b.reference.walls.len() >= 4);
//! ```

pub mod angled;
pub mod features;
pub mod large;
pub mod layout;
pub mod pilasters;
pub mod rng;
pub mod scan;
pub mod storeys;

use layout::Layout;
use rayon::prelude::*;
use rng::Rng;
use scan::Surface;
use spacewise_cloud::{Adjacency, Class, PointCloud, NO_SPACE};
use spacewise_model::geom::Frame;
use spacewise_model::{Label, Model, Opening, OpeningKind, Space, Wall, WallKind};

/// Floor plan families.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LayoutKind {
    /// Chosen by the seed.
    Auto,
    /// Offices along a corridor (the corridor may turn into an office row).
    Offices,
    /// A recursively split plan, with L-shaped rooms.
    Split,
    /// A main block with a wing at 30–45°, an angled corridor and diagonal walls
    /// ([`angled`]).
    Angled,
}

/// Which points carry the space label.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LabelsOn {
    Floor,
    Ceiling,
    Both,
}

/// Everything that shapes a generated building.
#[derive(Debug, Clone)]
pub struct SynthOptions {
    pub seed: u64,
    pub layout: LayoutKind,
    /// Rooms wanted (split plans).
    pub rooms: usize,
    /// Scale of the building's footprint.
    pub size: f64,
    /// Points wanted, about.
    pub points: usize,
    /// Range noise, standard deviation at 20 m (m).
    pub noise: f64,
    /// Share of outliers.
    pub outliers: f64,
    /// Share of wall points labelled clutter; cabinets against walls are labelled wall ten times
    /// as often.
    pub mislabel: f64,
    pub clutter: bool,
    /// Share of the windows that a cupboard may stand in front of.
    pub window_furniture: f64,
    /// Share of neighbouring window pairs with a pilaster between them ([`pilasters`]).
    pub pilasters: f64,
    /// Windows to 0.15–0.2 m under the ceiling, their frames and glass set back ([`features`]).
    pub tall_windows: bool,
    /// Bands in the top 0.3 m of window walls, out of or behind the face ([`features`]).
    pub bands: bool,
    /// Door leaves standing open into a room ([`features`]).
    pub open_doors: bool,
    /// Pilasters 0.3–0.9 m wide and 0.1–0.5 m deep and corner columns, in the reference's
    /// columns ([`features`]).
    pub columns: bool,
    /// Wall faces bowed, wavy and leaning by up to about a centimetre ([`features`]).
    pub off_plane: bool,
    pub l_shapes: bool,
    /// Share of rooms with a lower (false) ceiling.
    pub false_ceilings: f64,
    pub stations_per_room: usize,
    pub labels_on: LabelsOn,
    /// Rotation of the storey (degrees, counter-clockwise) and its offset (m).
    pub rotation_deg: f64,
    pub offset: [f64; 3],
}

impl Default for SynthOptions {
    fn default() -> Self {
        SynthOptions {
            seed: 1,
            layout: LayoutKind::Auto,
            rooms: 8,
            size: 1.0,
            points: 400_000,
            noise: 0.004,
            outliers: 0.001,
            mislabel: 0.02,
            clutter: true,
            window_furniture: 0.15,
            pilasters: 0.0,
            tall_windows: false,
            bands: false,
            open_doors: false,
            columns: false,
            off_plane: false,
            l_shapes: true,
            false_ceilings: 0.15,
            stations_per_room: 2,
            labels_on: LabelsOn::Floor,
            rotation_deg: 0.0,
            offset: [0.0, 0.0, 0.0],
        }
    }
}

/// How hard a building is, from thesis data set 1 (easy) to data set 3 (hard).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Difficulty {
    Easy,
    Medium,
    Hard,
}

impl std::str::FromStr for Difficulty {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "easy" => Ok(Difficulty::Easy),
            "medium" => Ok(Difficulty::Medium),
            "hard" => Ok(Difficulty::Hard),
            _ => Err(format!(
                "unknown difficulty {s:?}: use easy, medium or hard"
            )),
        }
    }
}

impl SynthOptions {
    /// These options with every feature of a real room on ([`features`]: tall windows, bands,
    /// open doors, columns, off-plane walls).
    pub fn with_real_features(self) -> SynthOptions {
        SynthOptions {
            tall_windows: true,
            bands: true,
            open_doors: true,
            columns: true,
            off_plane: true,
            ..self
        }
    }

    /// Options for a difficulty level; the seed also picks rotation and offset for hard ones.
    pub fn for_difficulty(seed: u64, d: Difficulty) -> SynthOptions {
        let mut r = Rng::new(seed ^ 0xA5A5);
        let base = SynthOptions {
            seed,
            ..SynthOptions::default()
        };
        match d {
            Difficulty::Easy => SynthOptions {
                noise: 0.002,
                outliers: 0.0,
                mislabel: 0.0,
                false_ceilings: 0.0,
                l_shapes: false,
                ..base
            },
            Difficulty::Medium => SynthOptions {
                rotation_deg: r.range(-40.0, 40.0),
                ..base
            },
            Difficulty::Hard => SynthOptions {
                noise: 0.008,
                outliers: 0.004,
                mislabel: 0.05,
                false_ceilings: 0.3,
                stations_per_room: 1,
                labels_on: if r.chance(0.5) {
                    LabelsOn::Ceiling
                } else {
                    LabelsOn::Floor
                },
                rotation_deg: r.range(-45.0, 45.0),
                offset: [
                    690_000.0 + r.range(0.0, 5000.0),
                    5_330_000.0 + r.range(0.0, 5000.0),
                    500.0 + r.range(0.0, 20.0),
                ],
                ..base
            },
        }
    }
}

/// A generated building.
#[derive(Debug, Clone)]
pub struct Building {
    /// The combined cloud in world coordinates: class per point, space label on the floor or
    /// ceiling points.
    pub cloud: PointCloud,
    pub reference: Model,
    pub adjacency: Adjacency,
    /// Per point, the room (index into the reference's spaces) whose station saw it; what a
    /// scanner-position split (S3DIS, E57 scans) assigns points by.
    pub seen_from: Vec<u32>,
    /// The scanner stations in world coordinates (x, y, z of the scanner's centre), in scan
    /// order; what a registration tool exports as scan poses.
    pub stations: Vec<[f64; 3]>,
    /// Per point, the index into [`Building::stations`] of the station that saw it.
    pub station_of: Vec<u32>,
    /// Per point, the class of the surface it lies on, before any mislabelling (wall, floor,
    /// ceiling, clutter; [`Class::Other`] for outliers): the truth a segmentation of the
    /// unlabelled cloud is scored against.
    pub surface: Vec<Class>,
}

impl Building {
    /// The cloud as a scanner gives it: coordinates only, every class [`Class::Other`] and no
    /// space, with an empty label table.
    ///
    /// ```
    /// use spacewise_synth::{generate, SynthOptions};
    /// let b = generate(&SynthOptions { seed: 3, points: 20_000, ..SynthOptions::default() });
    /// let raw = b.raw_cloud();
    /// assert_eq!(raw.len(), b.cloud.len());
    /// assert!(raw.class.iter().all(|c| *c == spacewise_cloud::Class::Other));
    /// assert!(raw.labels.is_empty());
    /// ```
    pub fn raw_cloud(&self) -> PointCloud {
        let n = self.cloud.len();
        PointCloud {
            x: self.cloud.x.clone(),
            y: self.cloud.y.clone(),
            z: self.cloud.z.clone(),
            class: vec![Class::Other; n],
            space: vec![NO_SPACE; n],
            ..PointCloud::default()
        }
    }
}

/// A plan of either family.
enum PlanOf {
    Classic(Layout),
    Angled(angled::AngledPlan),
}

/// A furnished plan ready to scan: its stations, solids, columns and off-plane faces, and the
/// generator the scan draws from.
struct Prepared {
    plan: PlanOf,
    stations: Vec<scan::Station>,
    solids: Vec<scan::Solid>,
    columns: Vec<features::Placed>,
    faces: Vec<features::Face>,
    rng: Rng,
}

impl Prepared {
    fn plan(&self) -> &dyn scan::Plan {
        match &self.plan {
            PlanOf::Classic(l) => l,
            PlanOf::Angled(a) => a,
        }
    }

    fn heights(&self) -> Vec<f64> {
        match &self.plan {
            PlanOf::Classic(l) => l.rooms.iter().map(|r| r.height).collect(),
            PlanOf::Angled(a) => a.rooms.iter().map(|r| r.height).collect(),
        }
    }

    /// The reference model and adjacency, with the columns.
    fn reference(&self, labels: &[Label], f: &Frame, z0: f64) -> (Model, Adjacency) {
        let (mut m, adjacency) = match &self.plan {
            PlanOf::Classic(l) => reference_model(l, labels, f, z0),
            PlanOf::Angled(a) => a.reference(labels, f, z0),
        };
        m.columns = features::columns(&self.columns, f, z0);
        (m, adjacency)
    }
}

/// The plan frame as a world frame.
const PLAN_FRAME: Frame = Frame {
    origin: [0.0, 0.0],
    angle: 0.0,
};

/// The holes of a plan's openings, as [`features::tall_windows`] changes them.
fn holes<'a>(
    it: impl Iterator<Item = (usize, f64, f64, f64, f64, bool)> + 'a,
) -> Vec<features::Hole> {
    it.map(|(wall, centre, width, z0, z1, door)| features::Hole {
        wall,
        centre,
        width,
        z0,
        z1,
        door,
    })
    .collect()
}

/// Generates and furnishes the plan of `opts` (deterministic per seed and options).
fn prepare(opts: &SynthOptions) -> Prepared {
    let mut rng = Rng::new(opts.seed);
    let (plan, axes) = if opts.layout == LayoutKind::Angled {
        let mut plan = angled::AngledPlan::generate(opts, &mut rng);
        let axes: Vec<features::Axis> = plan
            .walls
            .iter()
            .map(|w| features::Axis {
                p0: w.p0,
                p1: w.p1,
                t: w.t,
            })
            .collect();
        if opts.tall_windows {
            let mut h = holes(
                plan.openings
                    .iter()
                    .map(|o| (o.wall, o.centre, o.width, o.z0, o.z1, o.door)),
            );
            features::tall_windows(&plan, &axes, &mut h, &rng);
            for (o, h) in plan.openings.iter_mut().zip(h) {
                (o.width, o.z0, o.z1) = (h.width, h.z0, h.z1);
            }
        }
        (PlanOf::Angled(plan), axes)
    } else {
        let mut layout = Layout::generate(opts, &mut rng);
        let axes: Vec<features::Axis> = layout
            .walls
            .iter()
            .map(|w| {
                let [p0, p1] = spacewise_geometry::axis_points(w.horizontal, w.c, w.a0, w.a1);
                features::Axis { p0, p1, t: w.t }
            })
            .collect();
        if opts.tall_windows {
            let a0: Vec<f64> = layout
                .openings
                .iter()
                .map(|o| layout.walls[o.wall].a0)
                .collect();
            let mut h = holes(
                layout
                    .openings
                    .iter()
                    .zip(&a0)
                    .map(|(o, a0)| (o.wall, o.centre - a0, o.width, o.z0, o.z1, o.door)),
            );
            features::tall_windows(&layout, &axes, &mut h, &rng);
            for ((o, h), a0) in layout.openings.iter_mut().zip(h).zip(a0) {
                (o.centre, o.width, o.z0, o.z1) = (h.centre + a0, h.width, h.z0, h.z1);
            }
        }
        (PlanOf::Classic(layout), axes)
    };
    // The features draw from a fork of their own, so that they do not change the furniture.
    let feature_rng = rng.fork(0x7a11_0000);
    let mut p = Prepared {
        plan,
        stations: Vec::new(),
        solids: Vec::new(),
        columns: Vec::new(),
        faces: Vec::new(),
        rng: Rng::new(0),
    };
    let (stations, furniture, walls, windows) = match &p.plan {
        PlanOf::Angled(plan) => {
            let (stations, furniture) = plan.furnish(opts, &mut rng);
            let windows: Vec<(usize, f64, f64)> = plan
                .openings
                .iter()
                .filter(|o| !o.door)
                .map(|o| (o.wall, o.centre, o.width))
                .collect();
            (stations, furniture, plan.wall_solids(), windows)
        }
        PlanOf::Classic(layout) => {
            let (stations, furniture) = scan::furnish(layout, opts, &mut rng);
            let windows: Vec<(usize, f64, f64)> = layout
                .openings
                .iter()
                .filter(|o| !o.door)
                .map(|o| (o.wall, o.centre - layout.walls[o.wall].a0, o.width))
                .collect();
            (stations, furniture, scan::wall_solids(layout), windows)
        }
    };
    let site = features::Site {
        corridors: match &p.plan {
            PlanOf::Classic(l) => l.rooms.iter().map(|r| r.corridor).collect(),
            PlanOf::Angled(a) => a.rooms.iter().map(|r| r.corridor).collect(),
        },
        stations: stations.iter().map(|s| [s.p[0], s.p[1]]).collect(),
    };
    let labels = labels_of(p.heights().len());
    let plan_model = p.reference(&labels, &PLAN_FRAME, 0.0).0;
    let extras = features::build(p.plan(), &plan_model, &axes, &site, opts, &feature_rng);
    let piers = pilasters::pilasters(p.plan(), &axes, &windows, opts.pilasters, &rng);
    let mut solids = features::cut_walls(walls, &extras.cuts);
    solids.extend(piers.iter().map(|q| q.solid));
    solids.extend(extras.solids);
    solids.extend(furniture);
    p.columns = piers;
    p.columns.extend(extras.columns);
    p.stations = stations;
    p.solids = solids;
    p.faces = extras.faces;
    p.rng = rng;
    p
}

/// Generates the building of `opts` (deterministic per seed and options).
pub fn generate(opts: &SynthOptions) -> Building {
    generate_with_footprint(opts).0
}

/// [`generate`]'s building and its footprint in world coordinates (counter-clockwise, out to
/// the exterior walls' outer faces), from the plan itself: what [`storeys`] lays the
/// reference's slabs on.
pub(crate) fn generate_with_footprint(opts: &SynthOptions) -> (Building, Vec<[f64; 2]>) {
    let p = prepare(opts);
    let frame = frame_of(opts);
    let footprint = match &p.plan {
        PlanOf::Classic(l) => l.footprint(),
        PlanOf::Angled(a) => a.footprint(),
    };
    let footprint = footprint.into_iter().map(|q| frame.to_world(q)).collect();
    let bbox = match &p.plan {
        PlanOf::Classic(l) => l.outline,
        PlanOf::Angled(a) => a.bbox(),
    };
    let b = scan_building(
        p.plan(),
        &p.heights(),
        &p.solids,
        &p.stations,
        &p.faces,
        bbox,
        opts,
        p.rng.clone(),
        |labels, frame, z0| p.reference(labels, frame, z0),
    );
    (b, footprint)
}

/// Scans a furnished plan from its stations and labels the points; `reference` gives the
/// model the scan is scored against.
#[allow(clippy::too_many_arguments)]
fn scan_building(
    plan: &dyn scan::Plan,
    room_heights: &[f64],
    solids: &[scan::Solid],
    stations: &[scan::Station],
    faces: &[features::Face],
    bbox: spacewise_geometry::Rect,
    opts: &SynthOptions,
    rng: Rng,
    reference: impl FnOnce(&[Label], &Frame, f64) -> (Model, Adjacency),
) -> Building {
    let base = rng.fork(1);
    let mut heights = room_heights.to_vec();
    heights.sort_by(|a, b| a.total_cmp(b));
    heights.dedup();
    let hits: Vec<Vec<scan::Hit>> = stations
        .par_iter()
        .enumerate()
        .map(|(k, st)| {
            scan::scan_station(plan, &heights, solids, st, opts, base.fork(k as u64 + 1))
        })
        .collect();
    let frame = frame_of(opts);
    let z0 = opts.offset[2];
    let labels = labels_of(room_heights.len());

    let mut cloud = PointCloud::default();
    let ids: Vec<u32> = labels
        .iter()
        .map(|l| cloud.labels.intern(l.clone()))
        .collect();
    let mut seen_from = Vec::new();
    let mut station_of = Vec::new();
    let mut surface = Vec::new();
    let mut lr = rng.fork(2);
    let top = room_heights.iter().copied().fold(0.0, f64::max);
    let numbered = hits
        .iter()
        .enumerate()
        .flat_map(|(k, hs)| hs.iter().map(move |h| (k as u32, h)));
    for (station, h) in numbered {
        let truth = match h.surface {
            Surface::Wall => Class::Wall,
            Surface::Floor => Class::Floor,
            Surface::Ceiling => Class::Ceiling,
            Surface::Furniture { .. } | Surface::Glass => Class::Clutter,
        };
        let class = match h.surface {
            Surface::Wall if lr.chance(opts.mislabel) => Class::Clutter,
            Surface::Wall => Class::Wall,
            Surface::Floor => Class::Floor,
            Surface::Ceiling => Class::Ceiling,
            Surface::Furniture { near_wall }
                if near_wall && lr.chance((opts.mislabel * 10.0).min(0.5)) =>
            {
                Class::Wall
            }
            Surface::Furniture { .. } | Surface::Glass => Class::Clutter,
        };
        let labelled = match opts.labels_on {
            LabelsOn::Floor => h.surface == Surface::Floor,
            LabelsOn::Ceiling => h.surface == Surface::Ceiling,
            LabelsOn::Both => matches!(h.surface, Surface::Floor | Surface::Ceiling),
        };
        let mut p = h.p;
        if h.surface == Surface::Wall && !faces.is_empty() {
            p = features::warp(faces, p);
        }
        let space = if labelled { ids[h.room] } else { NO_SPACE };
        if labelled && lr.chance(opts.outliers * 0.5) {
            // A stray labelled point anywhere in the building.
            p[0] = lr.range(bbox.x0, bbox.x1);
            p[1] = lr.range(bbox.y0, bbox.y1);
        }
        if lr.chance(opts.outliers) {
            let q = [
                lr.range(bbox.x0 - 1.0, bbox.x1 + 1.0),
                lr.range(bbox.y0 - 1.0, bbox.y1 + 1.0),
                lr.range(-0.3, top + 0.5),
            ];
            let c = if lr.chance(0.5) {
                Class::Wall
            } else {
                Class::Clutter
            };
            push_world(&mut cloud, &frame, z0, q, c, NO_SPACE);
            seen_from.push(h.room as u32);
            station_of.push(station);
            surface.push(Class::Other);
            continue;
        }
        push_world(&mut cloud, &frame, z0, p, class, space);
        seen_from.push(h.room as u32);
        station_of.push(station);
        surface.push(truth);
    }
    let stations = stations
        .iter()
        .map(|s| {
            let w = frame.to_world([s.p[0], s.p[1]]);
            [w[0], w[1], s.p[2] + z0]
        })
        .collect();
    let (reference, adjacency) = reference(&labels, &frame, z0);
    Building {
        cloud,
        reference,
        adjacency,
        seen_from,
        stations,
        station_of,
        surface,
    }
}

/// The storey's placement: rotation and offset.
fn frame_of(opts: &SynthOptions) -> Frame {
    Frame {
        origin: [opts.offset[0], opts.offset[1]],
        angle: opts.rotation_deg.to_radians(),
    }
}

/// The labels of `n` rooms, 1, 2, ...
fn labels_of(n: usize) -> Vec<Label> {
    (0..n).map(|k| Label::Int(k as i64 + 1)).collect()
}

/// The reference model of the building [`generate`] makes for `opts`, without scanning it.
///
/// ```
/// use spacewise_synth::{generate, reference, SynthOptions};
/// let o = SynthOptions { seed: 3, points: 20_000, ..SynthOptions::default() };
/// assert_eq!(reference(&o), generate(&o).reference);
/// ```
pub fn reference(opts: &SynthOptions) -> Model {
    let p = prepare(opts);
    let labels = labels_of(p.heights().len());
    p.reference(&labels, &frame_of(opts), opts.offset[2]).0
}

fn push_world(cloud: &mut PointCloud, f: &Frame, z0: f64, p: [f64; 3], class: Class, space: u32) {
    let w = f.to_world([p[0], p[1]]);
    cloud.push([w[0], w[1], p[2] + z0], class, space);
}

/// The reference model and adjacency of a layout.
pub fn reference_model(l: &Layout, labels: &[Label], f: &Frame, z0: f64) -> (Model, Adjacency) {
    let sid = |r: usize| format!("S{}", r + 1);
    let spaces: Vec<Space> = (0..l.rooms.len())
        .map(|r| {
            let poly = l
                .room_polygon(r)
                .into_iter()
                .map(|p| f.to_world(p))
                .collect();
            Space::new(&sid(r), labels[r].clone(), poly, z0, l.rooms[r].height)
        })
        .collect();
    let walls: Vec<Wall> = l
        .walls
        .iter()
        .enumerate()
        .map(|(k, w)| {
            let [p0, p1] = spacewise_geometry::axis_points(w.horizontal, w.c, w.a0, w.a1);
            Wall {
                id: format!("W{}", k + 1),
                axis: [f.to_world(p0), f.to_world(p1)],
                thickness: w.t,
                height: l.wall_height(w),
                base_elevation: z0,
                kind: if w.exterior {
                    WallKind::Exterior
                } else {
                    WallKind::Interior
                },
                spaces: l.rooms_of_wall(w).into_iter().map(sid).collect(),
                evidence: None,
                storey: None,
            }
        })
        .collect();
    let openings: Vec<Opening> = l
        .openings
        .iter()
        .enumerate()
        .map(|(k, o)| {
            let w = &l.walls[o.wall];
            Opening {
                id: format!("O{}", k + 1),
                wall: format!("W{}", o.wall + 1),
                kind: if o.door {
                    OpeningKind::Door
                } else {
                    OpeningKind::Window
                },
                offset: o.centre - w.a0,
                width: o.width,
                height: o.z1 - o.z0,
                sill: o.z0,
                spaces: opening_spaces(l, w, o).into_iter().map(sid).collect(),
                evidence: None,
                storey: None,
            }
        })
        .collect();
    let mut adjacency = Adjacency {
        labels: labels.to_vec(),
        ..Adjacency::default()
    };
    for a in 0..l.leaves.len() {
        for b in (a + 1)..l.leaves.len() {
            if let Some((_, _, s0, s1)) = layout::shared(&l.leaves[a], &l.leaves[b]) {
                let (ra, rb) = (l.room_of_leaf(a), l.room_of_leaf(b));
                if ra != rb && s1 - s0 >= 0.5 {
                    adjacency.pairs.insert((ra.min(rb), ra.max(rb)));
                }
            }
        }
    }
    let mut model = Model {
        spaces,
        walls,
        adjacency: adjacency.label_pairs(),
        openings,
        ..Model::default()
    };
    model.connectivity = model.derive_connectivity();
    (model, adjacency)
}

/// The rooms on the two sides of an opening's centre (one for exterior walls), sorted.
fn opening_spaces(l: &Layout, w: &layout::LWall, o: &layout::LOpening) -> Vec<usize> {
    let d = w.t / 2.0 + 0.05;
    let mut rooms: Vec<usize> = [-d, d]
        .iter()
        .filter_map(|&s| {
            let p = if w.horizontal {
                [o.centre, w.c + s]
            } else {
                [w.c + s, o.centre]
            };
            l.room_at(p)
        })
        .collect();
    rooms.sort_unstable();
    rooms.dedup();
    rooms
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deterministic_per_seed() {
        let o = SynthOptions {
            seed: 5,
            points: 30_000,
            ..SynthOptions::default()
        };
        let a = generate(&o);
        let b = generate(&o);
        assert_eq!(a.cloud.x, b.cloud.x);
        assert_eq!(a.reference, b.reference);
    }

    #[test]
    fn labels_lie_in_their_rooms_and_walls_bound_them() {
        let o = SynthOptions {
            seed: 9,
            points: 60_000,
            outliers: 0.0,
            ..SynthOptions::default()
        };
        let b = generate(&o);
        let m = &b.reference;
        // Most of a label's floor points lie in its own room (the rest leaked through doors).
        for s in &m.spaces {
            let idx = b.cloud.labels.find(&s.source_label).unwrap();
            let pts: Vec<usize> = (0..b.cloud.len())
                .filter(|&i| b.cloud.space[i] == idx)
                .collect();
            let inside = pts
                .iter()
                .filter(|&&i| {
                    spacewise_model::geom::contains(&s.polygon, [b.cloud.x[i], b.cloud.y[i]])
                })
                .count();
            assert!(
                inside as f64 > 0.8 * pts.len() as f64,
                "{}: {inside} of {}",
                s.id,
                pts.len()
            );
        }
        // Every polygon edge of every space lies on the face of a wall that names the space.
        for s in &m.spaces {
            let n = s.polygon.len();
            for k in 0..n {
                let (a, c) = (s.polygon[k], s.polygon[(k + 1) % n]);
                let mid = [(a[0] + c[0]) / 2.0, (a[1] + c[1]) / 2.0];
                let on_face = m
                    .walls
                    .iter()
                    .filter(|w| w.spaces.contains(&s.id))
                    .any(|w| {
                        let (p, q) = (w.axis[0], w.axis[1]);
                        let len = spacewise_model::geom::dist(p, q);
                        let u = [(q[0] - p[0]) / len, (q[1] - p[1]) / len];
                        let along = (mid[0] - p[0]) * u[0] + (mid[1] - p[1]) * u[1];
                        let across = ((mid[0] - p[0]) * -u[1] + (mid[1] - p[1]) * u[0]).abs();
                        along > -0.3
                            && along < len + 0.3
                            && (across - w.thickness / 2.0).abs() < 1e-6
                    });
                assert!(on_face, "{} edge {k} bounds no wall", s.id);
            }
        }
    }

    #[test]
    fn rotation_and_offset_apply_to_points_and_reference() {
        let o = SynthOptions {
            seed: 2,
            points: 20_000,
            rotation_deg: 30.0,
            offset: [691_000.0, 5_334_000.0, 400.0],
            ..SynthOptions::default()
        };
        let b = generate(&o);
        assert!(b.cloud.x.iter().all(|x| (x - 691_000.0).abs() < 100.0));
        assert!(b.reference.walls.iter().all(|w| w.base_elevation == 400.0));
    }
}
