//! The pipeline's heavy stages and the whole reconstruction on one generated building.

use criterion::{criterion_group, criterion_main, Criterion};
use spacewise_pipeline::stages::{characteristics, orientation};
use spacewise_pipeline::{reconstruct, Config, Input};
use spacewise_synth::{generate, Difficulty, SynthOptions};

fn stages(c: &mut Criterion) {
    let b = generate(&SynthOptions::for_difficulty(104, Difficulty::Medium));
    let cfg = Config::default();
    let input = Input {
        semantic: b.cloud.view(),
        spaces: None,
        adjacency: Some(&b.adjacency),
    };
    let mut diag = spacewise_pipeline::Diagnostics::default();
    let scene = spacewise_pipeline::scene::prepare(&input, &cfg, &mut diag).unwrap();
    let mut g = c.benchmark_group("stages");
    g.sample_size(10);
    g.bench_function("orientation", |bench| {
        bench.iter(|| orientation::dominant_angle(&scene.walls.xy))
    });
    g.bench_function("characteristics", |bench| {
        bench.iter(|| {
            characteristics::characteristics(
                &scene.rooms,
                &scene.walls.xy,
                &[],
                &cfg.characteristics,
            )
            .len()
        })
    });
    g.bench_function("prepare", |bench| {
        bench.iter(|| {
            spacewise_pipeline::scene::prepare(
                &input,
                &cfg,
                &mut spacewise_pipeline::Diagnostics::default(),
            )
            .unwrap()
            .rooms
            .len()
        })
    });
    g.bench_function("reconstruct", |bench| {
        bench.iter(|| reconstruct(&input, &cfg).unwrap().model.walls.len())
    });
    g.finish();
}

criterion_group!(benches, stages);
criterion_main!(benches);
