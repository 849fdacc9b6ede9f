//! `spacewise info`: count, bound and histogram a cloud (the read-only baseline for timing).

use super::input::{class_map, read_cloud};
use super::print::outln;
use anyhow::Result;
use clap::Args;
use spacewise_cloud::{ReadOptions, Role};
use std::path::PathBuf;
use std::time::Instant;

/// The arguments of `spacewise info`.
#[derive(Args)]
pub struct InfoArgs {
    file: PathBuf,
    #[arg(long)]
    classes: Option<String>,
    #[arg(long)]
    class_field: Option<String>,
    #[arg(long)]
    space_field: Option<String>,
}

/// Runs `spacewise info`.
pub fn run(a: &InfoArgs) -> Result<()> {
    let file = &a.file;
    let classes = class_map(a.classes.as_deref())?;
    let t = Instant::now();
    // Read as a semantic cloud, taking a space field when there is one; raw ASCII scans
    // (`.pts`, `.xyz`) as coordinates, with what labels a header names.
    let raw = matches!(
        spacewise_cloud::sources::extension(file).as_str(),
        "pts" | "xyz"
    );
    let opts = ReadOptions {
        max_points: Some(25_000_000),
        space_from_scan: false,
        role: if raw { Role::Points } else { Role::Semantic },
        columns: None,
        class_field: a.class_field.clone(),
        space_field: a.space_field.clone(),
    };
    let c = read_cloud(file, &opts, &classes)?;
    let secs = t.elapsed().as_secs_f64();
    outln!(
        "{}: {} points read in {:.2} s",
        file.display(),
        c.len(),
        secs
    );
    if let Some([lo, hi]) = c.bounds() {
        outln!(
            "  bounds x {:.3} .. {:.3}  y {:.3} .. {:.3}  z {:.3} .. {:.3}",
            lo[0],
            hi[0],
            lo[1],
            hi[1],
            lo[2],
            hi[2]
        );
    }
    outln!("  classes:");
    for (k, n) in c.class_histogram() {
        outln!("    {:<8} {n}", k.name());
    }
    if !c.unknown_codes.is_empty() {
        let codes: Vec<String> = c
            .unknown_codes
            .iter()
            .map(|(k, n)| format!("{k} ({n} points)"))
            .collect();
        outln!("  codes not in the class map: {}", codes.join(", "));
    }
    let spaces = c.space_histogram();
    outln!("  spaces: {}", spaces.len());
    for (k, n) in spaces {
        outln!("    {:<12} {n}", c.labels.get(k).to_string());
    }
    Ok(())
}
