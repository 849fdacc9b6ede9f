//! Writes one of the large test models of issue 16 as `model.json`, for timing the command
//! line on it: `cargo run --release -p spacewise-bench --example large_model -- grid|campus FILE`
//! (`grid`: 30 × 30 rooms, 1 860 walls; `campus`: 2 000 rooms, 37 464 walls, georeferenced).

use spacewise_synth::large::{campus, grid, CampusOptions, GridOptions};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (Some(kind), Some(path)) = (args.get(1), args.get(2)) else {
        eprintln!("usage: large_model grid|campus FILE");
        std::process::exit(2);
    };
    let model = match kind.as_str() {
        "grid" => grid(&GridOptions {
            nx: 30,
            ny: 30,
            ..GridOptions::default()
        }),
        "campus" => campus(&CampusOptions::default()),
        _ => {
            eprintln!("usage: large_model grid|campus FILE");
            std::process::exit(2);
        }
    };
    if let Err(e) = std::fs::write(path, model.to_json()) {
        eprintln!("cannot write {path}: {e}");
        std::process::exit(1);
    }
    println!(
        "{path}: {} spaces, {} walls, {} openings",
        model.spaces.len(),
        model.walls.len(),
        model.openings.len()
    );
}
