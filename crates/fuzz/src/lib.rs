//! Fuzzing spacewise on the stable toolchain (cargo-fuzz needs nightly).
//!
//! - [`mutate`]: a small mutation engine, reproducible per seed;
//! - [`targets`]: in-process targets for every reader and parser (text, PLY, LAS/LAZ, PCD with
//!   LZF, E57, S3DIS, adjacency CSV and JSON, `model.json`, the configuration as TOML and as
//!   `--set` assignments), which must never panic;
//! - [`campaign`]: the real binary on mutants as subprocesses, 10 s of CPU time and 4 GiB each, classified
//!   into panics, aborts, hangs, non-finite outputs, errors and successes.
//!
//! `spacewise-fuzz targets --iterations N` runs the in-process targets; `spacewise-fuzz
//! campaign --bin target/release/spacewise --mutants N --dir out/fuzz` runs a campaign and
//! prints its table (BENCHMARKS.md names the long one's command). A short campaign runs in the test
//! suite (`tests/fuzz.rs` of the binary's crate).
//!
//! ```
//! use spacewise_fuzz::mutate::Mutator;
//! let m = Mutator::new(1).mutant(b"x y z class\n0 0 0 3\n", 1 << 20);
//! assert!(m.len() <= 1 << 20);
//! ```

pub mod campaign;
pub mod mutate;
pub mod targets;
