//! Writes one of the large test models of issue 16 as `model.json`, for timing and profiling
//! the command line on it:
//! `cargo run --release -p spacewise-bench --example large_model -- grid|campus [A B] FILE`
//! (`grid`: 30 × 30 rooms, 1 860 walls, or `A × B` rooms; `campus`: 2 000 rooms, 37 464 walls,
//! georeferenced, or `A × B` buildings of 10 × 10 rooms).

use spacewise_synth::large::{campus, grid, CampusOptions, GridOptions};

const USAGE: &str = "usage: large_model grid|campus [A B] FILE";

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let size = |a: &str| a.parse::<usize>().ok();
    let (kind, dims, path) = match &args[..] {
        [k, p] => (k.as_str(), None, p),
        [k, a, b, p] => match (size(a), size(b)) {
            (Some(a), Some(b)) => (k.as_str(), Some([a, b]), p),
            _ => fail(USAGE),
        },
        _ => fail(USAGE),
    };
    let model = match kind {
        "grid" => {
            let [nx, ny] = dims.unwrap_or([30, 30]);
            grid(&GridOptions {
                nx,
                ny,
                ..GridOptions::default()
            })
        }
        "campus" => campus(&CampusOptions {
            buildings: dims.unwrap_or(CampusOptions::default().buildings),
            ..CampusOptions::default()
        }),
        _ => fail(USAGE),
    };
    if let Err(e) = std::fs::write(path, model.to_json()) {
        fail(&format!("cannot write {path}: {e}"));
    }
    println!(
        "{path}: {} spaces, {} walls, {} openings",
        model.spaces.len(),
        model.walls.len(),
        model.openings.len()
    );
}

fn fail(message: &str) -> ! {
    eprintln!("{message}");
    std::process::exit(2)
}
