//! Readers on one generated building (about 400 000 points), from files in a temp folder.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use spacewise_cloud::{ClassMap, PointCloud, ReadOptions, Role};
use spacewise_synth::{generate, SynthOptions};

fn readers(c: &mut Criterion) {
    let b = generate(&SynthOptions {
        seed: 7,
        ..SynthOptions::default()
    });
    let classes = ClassMap::thesis();
    let dir = std::env::temp_dir().join(format!("spacewise-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let write = |name: &str, f: &dyn Fn(&mut Vec<u8>) -> std::io::Result<()>| {
        let mut bytes = Vec::new();
        f(&mut bytes).unwrap();
        std::fs::write(dir.join(name), bytes).unwrap();
        dir.join(name)
    };
    let files = [
        write("c.txt", &|w| {
            spacewise_cloud::text::write(
                w,
                &b.cloud,
                &classes,
                spacewise_cloud::text::WriteLayout::Combined,
            )
        }),
        write("c.ply", &|w| {
            spacewise_cloud::ply::write(w, &b.cloud, &classes)
        }),
        write("c.laz", &|w| {
            spacewise_cloud::las::write(w, &b.cloud, &classes, true)
        }),
        write("c.pcd", &|w| {
            spacewise_cloud::pcd::write(w, &b.cloud, &classes)
        }),
    ];
    let mut g = c.benchmark_group("read");
    g.throughput(Throughput::Elements(b.cloud.len() as u64));
    g.sample_size(10);
    for f in &files {
        let name = f.extension().unwrap().to_string_lossy().to_string();
        g.bench_function(name, |bench| {
            bench.iter(|| {
                let mut cloud = PointCloud::default();
                spacewise_cloud::read_path(
                    f,
                    &ReadOptions::new(Role::Combined),
                    &classes,
                    &mut cloud,
                )
                .unwrap();
                cloud.len()
            })
        });
    }
    g.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, readers);
criterion_main!(benches);
