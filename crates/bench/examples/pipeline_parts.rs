//! Times the parts of a one-storey reconstruction in process, each several times (medians):
//! the sanitizer, storey detection, `prepare`, the orientation search, the whole `reconstruct` and the storeys wrapper
//! around it. `cargo run --release -p spacewise-bench --example pipeline_parts -- FILE [ROUNDS]`
use spacewise_cloud::{ClassMap, PointCloud, ReadOptions, Role};
use spacewise_pipeline::{sanitize::Clean, storeys, Config, Diagnostics, Input};
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn time<T>(rounds: usize, name: &str, mut f: impl FnMut() -> T) {
    if let Ok(only) = std::env::var("ONLY") {
        if only != name && name != "read" {
            return;
        }
    }
    let mut v = Vec::new();
    for _ in 0..rounds {
        let t = Instant::now();
        std::hint::black_box(f());
        v.push(t.elapsed().as_secs_f64() * 1e3);
    }
    println!(
        "{name:<24} {:>8.1} ms (min {:.1})",
        median(v.clone()),
        v.iter().copied().fold(f64::INFINITY, f64::min)
    );
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let path = std::path::Path::new(&args[1]);
    let rounds: usize = args.get(2).map_or(5, |s| s.parse().unwrap());
    let mut opts = ReadOptions::new(Role::Points);
    opts.max_points = Some(25_000_000);
    let mut c = PointCloud::default();
    time(1, "read", || {
        c = PointCloud::default();
        spacewise_cloud::read_path(path, &opts, &ClassMap::thesis(), &mut c).unwrap()
    });
    let cfg = Config::default();
    let input = Input {
        semantic: c.view(),
        spaces: None,
        adjacency: None,
    };
    time(rounds, "sanitize", || {
        Clean::new(&input, &cfg, &mut Diagnostics::default())
            .unwrap()
            .input()
            .semantic
            .len()
    });
    time(rounds, "detect", || {
        storeys::detect(&input, &cfg, &mut Diagnostics::default()).unwrap()
    });
    time(rounds, "scene::prepare", || {
        spacewise_pipeline::scene::prepare(&input, &cfg, &mut Diagnostics::default())
            .unwrap()
            .walls
            .len()
    });
    // The orientation search on the storey's wall points (in the building frame: the same
    // points and bins as in `prepare`, turned).
    let scene =
        spacewise_pipeline::scene::prepare(&input, &cfg, &mut Diagnostics::default()).unwrap();
    time(rounds, "orientation", || {
        spacewise_pipeline::stages::orientation::dominant_angle(&scene.walls.xy)
    });
    let walls = |r: spacewise_pipeline::Reconstruction| r.model.walls.len();
    time(rounds, "reconstruct", || {
        walls(spacewise_pipeline::reconstruct(&input, &cfg).unwrap())
    });
    time(rounds, "reconstruct_building", || {
        walls(spacewise_pipeline::reconstruct_building(&input, &cfg).unwrap())
    });
}
