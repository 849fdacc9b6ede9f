//! The writers on the 2 000-room campus of issue 16 (37 464 walls, 2 780 openings,
//! georeferenced): IFC, glTF and the SVG plan.

use criterion::{criterion_group, criterion_main, Criterion};
use spacewise_export::ifc::IfcOptions;
use spacewise_export::{glb, ifc, svg};
use spacewise_synth::large::{campus, CampusOptions};

fn export(c: &mut Criterion) {
    let m = campus(&CampusOptions::default());
    let opts = IfcOptions::default();
    let mut group = c.benchmark_group("export campus");
    group.sample_size(10);
    group.bench_function("ifc", |b| b.iter(|| ifc::write(&m, &opts).len()));
    group.bench_function("glb", |b| b.iter(|| glb::write(&m).len()));
    group.bench_function("svg", |b| b.iter(|| svg::plan(&m, None, 0).len()));
    group.finish();
}

criterion_group!(benches, export);
criterion_main!(benches);
