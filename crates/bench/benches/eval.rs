//! `evaluate` on the large models of issue 16: a 30 × 30-room grid (1 860 walls) and the
//! 2 000-room campus (37 464 walls), each scored against itself.

use criterion::{criterion_group, criterion_main, Criterion};
use spacewise_eval::{evaluate, EvalOptions};
use spacewise_synth::large::{campus, grid, CampusOptions, GridOptions};

fn eval(c: &mut Criterion) {
    let g = grid(&GridOptions {
        nx: 30,
        ny: 30,
        ..GridOptions::default()
    });
    let k = campus(&CampusOptions::default());
    let o = EvalOptions::default();
    let mut group = c.benchmark_group("eval");
    group.sample_size(10);
    group.bench_function("grid 30 x 30 against itself", |b| {
        b.iter(|| evaluate(&g, &g, &o).walls_matched)
    });
    group.bench_function("campus against itself", |b| {
        b.iter(|| evaluate(&k, &k, &o).walls_matched)
    });
    group.finish();
}

criterion_group!(benches, eval);
criterion_main!(benches);
