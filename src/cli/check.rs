//! `spacewise check`: where a model is doubtful, without a reference (issue 28): the floor the
//! scan saw outside every room, rooms that overlap, slivers, and the exterior walls
//! (`spacewise_eval::check`).

use super::input::{class_map, read_cloud, read_model};
use super::print::outln;
use anyhow::Result;
use clap::Args;
use spacewise_cloud::{Class, ReadOptions, Role};
use spacewise_eval::check::{check, Params, Scan};
use std::path::PathBuf;

/// The arguments of `spacewise check`.
#[derive(Args)]
pub struct CheckArgs {
    /// The model.json to check.
    #[arg(long)]
    model: PathBuf,
    /// The scan it was made from: its floor points (classed floor, or in a raw scan the points
    /// within 0.15 m of a space's floor that are neither a wall's foot nor the ground outside)
    /// must lie in rooms, and its points support the walls.
    #[arg(long)]
    cloud: Option<PathBuf>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    json: bool,
}

/// At most about this many points of the cloud are checked when a model is (`reconstruct`'s
/// check lines, the benchmarks): shares and supports, not counts, so a sample tells them.
pub const CHECK_POINTS: usize = 300_000;

/// The checks of `model` against `cloud` (labelled, or `raw`: its floor found by the check
/// itself, not by any class the segmentation gave it), on every k-th point so that at most
/// about `max_points` are looked at (0: all).
pub fn doubts(
    model: &spacewise_model::Model,
    cloud: &spacewise_cloud::PointCloud,
    raw: bool,
    max_points: usize,
) -> spacewise_eval::check::Doubts {
    let step = if max_points == 0 {
        1
    } else {
        cloud.len().div_ceil(max_points).max(1)
    };
    let take = (0..cloud.len()).step_by(step);
    let all: Vec<[f64; 3]> = take
        .clone()
        .map(|i| [cloud.x[i], cloud.y[i], cloud.z[i]])
        .collect();
    let p = Params::default();
    if raw {
        return check(model, Some(Scan::Raw(&all)), &p);
    }
    let floor: Vec<[f64; 3]> = take
        .filter(|&i| cloud.class[i] == Class::Floor)
        .map(|i| [cloud.x[i], cloud.y[i], cloud.z[i]])
        .collect();
    check(
        model,
        Some(Scan::Labelled {
            floor: &floor,
            all: &all,
        }),
        &p,
    )
}

/// The check's findings as lines (as `spacewise check` prints them, and `reconstruct` under
/// its stages).
pub fn lines(d: &spacewise_eval::check::Doubts) -> Vec<String> {
    let mut v = Vec::new();
    v.push(match (d.floor_points, d.floor_outside) {
        (Some(n), Some(s)) => format!(
            "floor in no room      {:.1} % of {n} floor points",
            100.0 * s
        ),
        (Some(_), None) => "floor in no room      no floor points near the spaces' floors".into(),
        _ => "floor in no room      not checked (give --cloud)".into(),
    });
    // Per storey when there are several; the floor seen over the plan always.
    for st in &d.storeys {
        let name = if d.storeys.len() > 1 {
            format!(
                "{}: {:.1} % of {} in no room; ",
                if st.storey.is_empty() {
                    "(no storey)"
                } else {
                    &st.storey
                },
                100.0 * st.floor_outside,
                st.floor_points
            )
        } else {
            String::new()
        };
        v.push(format!(
            "floor seen            {name}over {:.0} % of the rooms' plan{}",
            100.0 * st.floor_seen,
            if d.unseen_storeys.contains(&st.storey) {
                " (little: its rooms rest on walls and ceiling alone)"
            } else {
                ""
            }
        ));
    }
    v.push(format!(
        "rooms overlapping     {} pairs, {:.2} m² ({:.1} % of the rooms' area){}",
        d.overlaps.len(),
        d.overlap_area,
        100.0 * d.overlap_share,
        d.overlaps
            .iter()
            .take(5)
            .map(|o| format!("; {} and {}: {:.2} m²", o.a, o.b, o.area))
            .collect::<String>()
    ));
    v.push(format!(
        "slivers               {}{}",
        d.slivers.len(),
        d.slivers
            .iter()
            .take(5)
            .map(|s| format!("; {}: {:.2} m², {:.2} m wide", s.space, s.area, s.width))
            .collect::<String>()
    ));
    v.push(format!(
        "exterior walls        {} of {} ({} shorter than 1 m)",
        d.exterior_walls, d.walls, d.short_exterior_walls
    ));
    v.push(match (&d.weak_walls, d.bare_walls) {
        (Some(weak), Some(bare)) => format!(
            "walls barely seen     {} with points over less than {:.0} % of their length ({bare} with none){}",
            weak.len(),
            100.0 * Params::default().min_support,
            weak.iter()
                .take(5)
                .map(|w| format!("; {}: {:.0} %", w.wall, 100.0 * w.support))
                .collect::<String>()
        ),
        _ => "walls barely seen     not checked (give --cloud)".into(),
    });
    v
}

/// Runs `spacewise check`.
pub fn run(a: &CheckArgs) -> Result<()> {
    let model = read_model(&a.model)?;
    let d = match &a.cloud {
        Some(path) => {
            let c = read_cloud(path, &ReadOptions::new(Role::Points), &class_map(None)?)?;
            let raw = !c.class.contains(&Class::Floor);
            doubts(&model, &c, raw, 0)
        }
        None => check(&model, None, &Params::default()),
    };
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
    for l in lines(&d) {
        outln!("  {l}");
    }
    Ok(())
}
