//! Criterion benchmarks live in `benches/`: `readers` (text, PLY, LAZ, PCD of one generated
//! building) and `stages` (the pipeline's heavy stages and the whole reconstruction). Run them
//! with `cargo bench -p spacewise-bench`.
