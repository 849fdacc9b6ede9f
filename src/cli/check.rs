//! `spacewise check`: where a model is doubtful, without a reference (issue 28): the floor the
//! scan saw outside every room, rooms that overlap, slivers, and the exterior walls
//! (`spacewise_eval::check`).

use super::input::{class_map, read_cloud, read_model};
use super::print::outln;
use anyhow::Result;
use clap::Args;
use spacewise_cloud::{Class, ReadOptions, Role};
use spacewise_eval::check::{check, Params};
use std::path::PathBuf;

/// The arguments of `spacewise check`.
#[derive(Args)]
pub struct CheckArgs {
    /// The model.json to check.
    #[arg(long)]
    model: PathBuf,
    /// The scan it was made from: its floor points (classed floor, or in a raw scan every
    /// point within 0.15 m of a space's floor) must lie in rooms.
    #[arg(long)]
    cloud: Option<PathBuf>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    json: bool,
}

/// Runs `spacewise check`.
pub fn run(a: &CheckArgs) -> Result<()> {
    let model = read_model(&a.model)?;
    let floor: Option<Vec<[f64; 3]>> = match &a.cloud {
        Some(path) => {
            let c = read_cloud(path, &ReadOptions::new(Role::Points), &class_map(None)?)?;
            let labelled = c.class.contains(&Class::Floor);
            Some(
                (0..c.len())
                    .filter(|&i| !labelled || c.class[i] == Class::Floor)
                    .map(|i| [c.x[i], c.y[i], c.z[i]])
                    .collect(),
            )
        }
        None => None,
    };
    let d = check(&model, floor.as_deref(), &Params::default());
    if a.json {
        outln!("{}", serde_json::to_string(&d)?);
        return Ok(());
    }
    outln!(
        "{}: {} spaces, {} walls",
        a.model.display(),
        d.spaces,
        d.walls
    );
    match (d.floor_points, d.floor_outside) {
        (Some(n), Some(s)) => outln!(
            "  floor in no room      {:.1} % of {n} floor points",
            100.0 * s
        ),
        (Some(_), None) => {
            outln!("  floor in no room      no floor points near the spaces' floors")
        }
        _ => outln!("  floor in no room      not checked (give --cloud)"),
    }
    outln!(
        "  rooms overlapping     {} pairs, {:.2} m² ({:.1} % of the rooms' area){}",
        d.overlaps.len(),
        d.overlap_area,
        100.0 * d.overlap_share,
        d.overlaps
            .iter()
            .take(5)
            .map(|o| format!("; {} and {}: {:.2} m²", o.a, o.b, o.area))
            .collect::<String>()
    );
    outln!(
        "  slivers               {}{}",
        d.slivers.len(),
        d.slivers
            .iter()
            .take(5)
            .map(|s| format!("; {}: {:.2} m², {:.2} m wide", s.space, s.area, s.width))
            .collect::<String>()
    );
    outln!(
        "  exterior walls        {} of {} ({} shorter than 1 m)",
        d.exterior_walls,
        d.walls,
        d.short_exterior_walls
    );
    Ok(())
}
