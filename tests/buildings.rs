//! Whole generated buildings through the pipeline, scored against the generator's reference.
//!
//! Tolerances are several times tighter than the thesis's Table 4.3 averages (length 0.13 m,
//! thickness 0.08 m, height 0.07 m) for clean data and at or below them for hard data.

use spacewise_cloud::PointCloud;
use spacewise_eval::{evaluate, Report};
use spacewise_model::WallKind;
use spacewise_pipeline::{reconstruct, Config, Input};
use spacewise_synth::{generate, Difficulty, SynthOptions};

fn run(opts: &SynthOptions, cfg: &Config) -> (Report, spacewise_model::Model) {
    let b = generate(opts);
    let out = reconstruct(
        &Input {
            semantic: b.cloud.view(),
            spaces: None,
            adjacency: Some(&b.adjacency),
        },
        cfg,
    )
    .expect("reconstructs");
    (
        evaluate(&b.reference, &out.model, &Default::default()),
        out.model,
    )
}

fn check(r: &Report, length: f64, thickness: f64, height: f64, completeness: f64, iou: f64) {
    let t = r.table();
    assert_eq!(r.walls_matched, r.walls_reference, "every wall found\n{t}");
    assert!(
        r.length_error <= length,
        "length {:.3} > {length}\n{t}",
        r.length_error
    );
    assert!(
        r.thickness_error <= thickness,
        "thickness {:.3} > {thickness}\n{t}",
        r.thickness_error
    );
    assert!(
        r.height_error <= height,
        "height {:.3} > {height}\n{t}",
        r.height_error
    );
    assert!(
        r.completeness_10cm >= completeness,
        "completeness {:.3} < {completeness}\n{t}",
        r.completeness_10cm
    );
    assert!(
        r.room_iou_mean >= iou,
        "room IoU {:.3} < {iou}\n{t}",
        r.room_iou_mean
    );
}

#[test]
fn clean_offices_along_a_corridor() {
    let o = SynthOptions::for_difficulty(101, Difficulty::Easy);
    let (r, m) = run(&o, &Config::default());
    assert_eq!(m.spaces.len(), 14);
    check(&r, 0.02, 0.01, 0.01, 0.99, 0.99);
}

#[test]
fn split_plan_with_clutter_noise_and_l_shaped_rooms() {
    let o = SynthOptions {
        seed: 1,
        ..SynthOptions::for_difficulty(1, Difficulty::Medium)
    };
    let (r, m) = run(&o, &Config::default());
    assert!(
        m.spaces.iter().filter(|s| s.polygon.len() > 4).count() >= 2,
        "the two L-shaped rooms are found"
    );
    check(&r, 0.03, 0.02, 0.01, 0.97, 0.98);
}

#[test]
fn rotated_storey() {
    let o = SynthOptions::for_difficulty(107, Difficulty::Medium);
    assert!(o.rotation_deg.abs() > 30.0);
    let (r, _) = run(&o, &Config::default());
    check(&r, 0.06, 0.03, 0.01, 0.95, 0.96);
}

#[test]
fn georeferenced_noisy_storey_with_ceiling_labels() {
    let mut o = SynthOptions::for_difficulty(109, Difficulty::Hard);
    o.labels_on = spacewise_synth::LabelsOn::Ceiling;
    assert!(o.offset[0] > 690_000.0 && o.offset[1] > 5_330_000.0);
    let (r, m) = run(&o, &Config::default());
    check(&r, 0.05, 0.03, 0.03, 0.95, 0.97);
    // World coordinates come back in the input frame, to the centimetre.
    assert!(m.walls.iter().all(|w| w
        .axis
        .iter()
        .all(|p| p[0] > 690_000.0 && p[1] > 5_330_000.0)));
    assert!(m
        .spaces
        .iter()
        .all(|s| (s.floor_elevation - o.offset[2]).abs() < 0.02));
}

#[test]
fn doors_and_windows_of_a_rotated_georeferenced_storey() {
    // Held out of the benchmark (seeds 100-111): hard, rotated and georeferenced.
    for seed in [31, 32] {
        let o = SynthOptions::for_difficulty(seed, Difficulty::Hard);
        assert!(o.offset[0] > 690_000.0 && o.rotation_deg.abs() > 1.0);
        let (r, m) = run(&o, &Config::default());
        let t = r.table();
        let windows = m
            .openings
            .iter()
            .filter(|o| o.kind == spacewise_model::OpeningKind::Window)
            .count();
        assert!(windows >= 3, "seed {seed}: {windows} windows\n{t}");
        assert!(r.opening_precision.unwrap() >= 0.9, "seed {seed}\n{t}");
        assert!(r.opening_recall.unwrap() >= 0.85, "seed {seed}\n{t}");
        assert!(r.opening_width_error.unwrap() <= 0.05, "seed {seed}\n{t}");
        assert!(r.opening_sill_error.unwrap() <= 0.05, "seed {seed}\n{t}");
        // Every door names the spaces it joins, and connectivity lists each door.
        let doors = m
            .openings
            .iter()
            .filter(|o| o.kind == spacewise_model::OpeningKind::Door)
            .count();
        assert_eq!(m.connectivity.len(), doors);
        assert!(m.connectivity.iter().all(|c| !c.spaces.is_empty()));
        // Openings lie within their walls.
        for op in &m.openings {
            let w = m.wall(&op.wall).unwrap();
            assert!(
                op.offset - op.width / 2.0 >= -1e-9
                    && op.offset + op.width / 2.0 <= w.length() + 1e-9
            );
            assert!(op.sill + op.height <= w.height + 1e-9);
        }
    }
}

/// How many of the model's walls run in none of the storey frame's two directions (within 1°).
fn oblique_walls(m: &spacewise_model::Model, frame_deg: f64) -> usize {
    m.walls
        .iter()
        .filter(|w| {
            let [a, b] = w.axis;
            let t = (b[1] - a[1]).atan2(b[0] - a[0]).to_degrees() - frame_deg;
            let off = t.rem_euclid(90.0);
            off.min(90.0 - off) > 1.0
        })
        .count()
}

#[test]
fn wing_at_an_angle_with_a_diagonal_store_and_a_chamfer() {
    // Angled plans (`synth --layout angled`): a main block, a wing at 30-45° with its own
    // corridor, a chamfered corner and a diagonal store; outside the angled benchmark's seeds
    // (300-305). Easy (unrotated) and hard (rotated, georeferenced, noisy).
    for (seed, d) in [(306, Difficulty::Easy), (310, Difficulty::Hard)] {
        let mut o = SynthOptions::for_difficulty(seed, d);
        o.layout = spacewise_synth::LayoutKind::Angled;
        let (r, m) = run(&o, &Config::default());
        let oblique = oblique_walls(&reference_of(&o), o.rotation_deg);
        assert!(
            oblique >= 8,
            "the plan has its wing: {oblique} oblique walls"
        );
        let found = oblique_walls(&m, o.rotation_deg);
        assert!(
            found + 1 >= oblique,
            "seed {seed}: {found} oblique walls of {oblique} modelled at their angle"
        );
        check(&r, 0.05, 0.02, 0.01, 0.97, 0.97);
        assert!(r.correctness_10cm >= 0.95, "{}", r.table());
    }
}

#[test]
fn the_wings_exterior_wall_reaches_the_joint() {
    // At the joint of the angled seed-302 plan a room of the wing's frame has an acute tip
    // along the main block's exterior wall. Its box's bottom edge cuts the tip off; both
    // crossing walls there once made a false face for it, and pushing it out with the room's
    // other free edges made every cut front too little of the room, so the exterior wall stopped
    // 1.3 m short (and its neighbour 1.1 m).
    exterior_walls_within(302, Difficulty::Medium, 0.1);
}

#[test]
fn a_room_stops_at_the_exterior_corner_of_the_joint() {
    // Seed 330 (hard: rotated, georeferenced, noisy): at the joint a room of the main block's
    // frame has an obtuse exterior corner, one of its walls in the room's own direction and the
    // other oblique. Its box's free edge, pushed out for the oblique cut, was left where the cut
    // and the room's side met outside the building, 1.2-1.8 m past the corner.
    exterior_walls_within(330, Difficulty::Hard, 0.1);
}

/// Asserts that every exterior wall of the angled plan of `seed` is within `tolerance` of its
/// reference length.
fn exterior_walls_within(seed: u64, d: Difficulty, tolerance: f64) {
    let mut o = SynthOptions::for_difficulty(seed, d);
    o.layout = spacewise_synth::LayoutKind::Angled;
    let (r, _) = run(&o, &Config::default());
    let reference = reference_of(&o);
    for w in reference
        .walls
        .iter()
        .filter(|w| w.kind == WallKind::Exterior)
    {
        let m = r
            .walls
            .iter()
            .find(|m| m.reference == w.id)
            .expect("scored");
        assert!(
            m.length_error < tolerance,
            "seed {seed}: exterior wall {}: length off by {:.3} m\n{}",
            w.id,
            m.length_error,
            r.table()
        );
    }
}

/// The generator's reference model for these options.
fn reference_of(o: &SynthOptions) -> spacewise_model::Model {
    generate(o).reference
}

#[test]
fn benchmark_average_beats_the_thesis() {
    // Six buildings from easy to hard; the thesis's averages are the bar.
    let mut sum = [0.0; 3];
    let seeds = [
        (100, Difficulty::Easy),
        (102, Difficulty::Easy),
        (104, Difficulty::Medium),
        (107, Difficulty::Medium),
        (109, Difficulty::Hard),
        (111, Difficulty::Hard),
    ];
    for (seed, d) in seeds {
        let (r, _) = run(&SynthOptions::for_difficulty(seed, d), &Config::default());
        sum[0] += r.length_error / seeds.len() as f64;
        sum[1] += r.thickness_error / seeds.len() as f64;
        sum[2] += r.height_error / seeds.len() as f64;
    }
    assert!(
        sum[0] < 0.13 / 2.0 && sum[1] < 0.08 / 2.0 && sum[2] < 0.07 / 2.0,
        "{sum:?}"
    );
}

#[test]
fn thesis_preset_follows_table_4_2() {
    let o = SynthOptions::for_difficulty(100, Difficulty::Easy);
    let (r, m) = run(&o, &Config::thesis());
    assert!(!m.walls.is_empty());
    for w in &m.walls {
        let steps = w.thickness / 0.05;
        assert!(
            (steps - steps.round()).abs() < 1e-6
                && w.thickness >= 0.30 - 1e-9
                && w.thickness <= 0.60 + 1e-9,
            "{}",
            w.thickness
        );
        assert!(w.height >= 3.0 - 1e-9, "{}", w.height);
    }
    assert!(r.walls_matched * 2 >= r.walls_reference, "{}", r.table());
    assert!(m.openings.is_empty(), "the thesis finds no openings");
}

#[test]
fn same_input_same_model() {
    let o = SynthOptions {
        points: 100_000,
        ..SynthOptions::for_difficulty(3, Difficulty::Medium)
    };
    let b = generate(&o);
    let input = Input {
        semantic: b.cloud.view(),
        spaces: None,
        adjacency: None,
    };
    let a = reconstruct(&input, &Config::default())
        .unwrap()
        .model
        .to_json();
    let c = reconstruct(&input, &Config::default())
        .unwrap()
        .model
        .to_json();
    assert_eq!(a, c);
    let _ = PointCloud::default();
}

/// The stretches of wall between two neighbouring windows that hold a pilaster: wall points
/// near the ceiling standing 8-25 cm out of the wall's inner face into a room. Each is the wall
/// and the window pair's (start, end) along its axis.
fn pilasters_between_windows(b: &spacewise_synth::Building) -> Vec<(String, f64, f64)> {
    use spacewise_model::{geom, OpeningKind};
    let m = &b.reference;
    let mut out = Vec::new();
    for w in &m.walls {
        let mut windows: Vec<(f64, f64)> = m
            .openings
            .iter()
            .filter(|o| o.wall == w.id && o.kind == OpeningKind::Window)
            .map(|o| (o.offset - o.width / 2.0, o.offset + o.width / 2.0))
            .collect();
        windows.sort_by(|a, b| a.0.total_cmp(&b.0));
        let len = w.length();
        let u = [
            (w.axis[1][0] - w.axis[0][0]) / len,
            (w.axis[1][1] - w.axis[0][1]) / len,
        ];
        for pair in windows.windows(2) {
            let (g0, g1) = (pair[0].1, pair[1].0);
            let mut front = [0usize; 2];
            for i in 0..b.cloud.len() {
                if b.cloud.class[i] != spacewise_cloud::Class::Wall
                    || b.cloud.z[i] < w.base_elevation + w.height - 0.3
                {
                    continue;
                }
                let d = [b.cloud.x[i] - w.axis[0][0], b.cloud.y[i] - w.axis[0][1]];
                let (a, s) = (d[0] * u[0] + d[1] * u[1], -d[0] * u[1] + d[1] * u[0]);
                let out_of_face = s.abs() - w.thickness / 2.0;
                let room = |side: f64| {
                    let p = [
                        w.axis[0][0] + u[0] * a - u[1] * side,
                        w.axis[0][1] + u[1] * a + u[0] * side,
                    ];
                    m.spaces.iter().any(|r| geom::contains(&r.polygon, p))
                };
                if a > g0 && a < g1 && (0.08..0.25).contains(&out_of_face) && room(s) {
                    front[(s > 0.0) as usize] += 1;
                }
            }
            if front.iter().any(|&n| n >= 30) {
                out.push((w.id.clone(), g0, g1));
            }
        }
    }
    out
}

#[test]
fn a_room_with_a_pilaster_between_two_windows() {
    // Pilasters (`synth --pilasters`): piers 0.3-0.5 m wide standing 0.1-0.2 m out of a wall's
    // face, floor to ceiling, between windows and beside them. The room's edge stays on the
    // face that carries the wall's length, so the wall keeps its thickness and the room its
    // area; a pilaster's front taken for the face would be wrong by its depth.
    let mut o = SynthOptions::for_difficulty(4, Difficulty::Medium);
    o.pilasters = 1.0;
    let b = generate(&o);
    let between = pilasters_between_windows(&b);
    assert!(
        !between.is_empty(),
        "the building has a pilaster between two windows"
    );
    let (r, m) = run(&o, &Config::default());
    check(&r, 0.03, 0.015, 0.01, 0.97, 0.98);
    for (id, g0, g1) in &between {
        let w = b.reference.wall(id).unwrap();
        let mid = (g0 + g1) / 2.0 / w.length();
        let p = [
            w.axis[0][0] + (w.axis[1][0] - w.axis[0][0]) * mid,
            w.axis[0][1] + (w.axis[1][1] - w.axis[0][1]) * mid,
        ];
        // The model's wall through the pier's place, within 3 cm of the true axis.
        let near = m.walls.iter().find(|v| {
            let len = v.length();
            let u = [
                (v.axis[1][0] - v.axis[0][0]) / len,
                (v.axis[1][1] - v.axis[0][1]) / len,
            ];
            let d = [p[0] - v.axis[0][0], p[1] - v.axis[0][1]];
            let a = d[0] * u[0] + d[1] * u[1];
            (-d[0] * u[1] + d[1] * u[0]).abs() < 0.03 && a > 0.0 && a < len
        });
        let v = near.unwrap_or_else(|| {
            panic!(
                "{id}: no model wall within 3 cm at the pilaster\n{}",
                r.table()
            )
        });
        assert!(
            (v.thickness - w.thickness).abs() < 0.02,
            "{id}: thickness {:.3} against {:.3} at the pilaster",
            v.thickness,
            w.thickness
        );
    }
}
