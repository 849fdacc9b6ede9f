//! Criterion benchmarks live in `benches/`: `readers` (text, PLY, LAZ, PCD of one generated
//! building), `stages` (the pipeline's heavy stages and the whole reconstruction), `eval`
//! (scoring the large models of `spacewise_synth::large` against themselves) and `export` (the
//! IFC, glTF and SVG writers on the 2 000-room campus). Run them with
//! `cargo bench -p spacewise-bench`; `examples/large_model.rs` writes the large models as
//! `model.json` for timing the command line.
