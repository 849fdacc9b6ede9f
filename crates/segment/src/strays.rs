//! Points that are clearly not the building: what a real export carries besides the storey
//! (the ground and trees seen through windows and open doors, a passer-by, stray returns
//! hundreds of metres away).
//!
//! # Algorithm
//! In plan, the points fall into cells of `stray_cell` metres; non-empty cells group
//! 8-connected, and a group holding less than `stray_share` of the points (and not the largest)
//! lies apart from the building. Of the rest, heights fall into 0.1 m bins; runs of non-empty
//! bins joined across gaps up to `stray_gap` high are the candidates, and a run holding less
//! than `stray_share` of the points (and not the largest) is strays: a storey's points are
//! continuous from its floor to its ceiling or many, stray returns above or below it are few.

use crate::params::Params;
use std::collections::{HashMap, VecDeque};

/// Height bins of the height test (m).
const BIN: f64 = 0.1;

/// Which points belong to the building (`true`) and which are strays; `None` when every point
/// does (the usual case, nothing to copy).
pub fn keep(x: &[f64], y: &[f64], z: &[f64], p: &Params) -> Option<Vec<bool>> {
    let n = x.len();
    if p.stray_cell <= 0.0 || n == 0 {
        return None;
    }
    let finite = |i: usize| x[i].is_finite() && y[i].is_finite() && z[i].is_finite();
    let cell = |i: usize| {
        (
            (x[i] / p.stray_cell).floor() as i64,
            (y[i] / p.stray_cell).floor() as i64,
        )
    };
    let mut cells: HashMap<(i64, i64), (usize, usize)> = HashMap::new();
    for i in (0..n).filter(|&i| finite(i)) {
        cells.entry(cell(i)).or_insert((0, usize::MAX)).0 += 1;
    }
    // Groups, labelled in the cells' sorted order (deterministic).
    let mut keys: Vec<(i64, i64)> = cells.keys().copied().collect();
    keys.sort_unstable();
    let mut sizes: Vec<usize> = Vec::new();
    for &k in &keys {
        if cells[&k].1 != usize::MAX {
            continue;
        }
        let g = sizes.len();
        let mut total = 0;
        let mut queue = VecDeque::from([k]);
        cells.get_mut(&k).unwrap().1 = g;
        while let Some((cx, cy)) = queue.pop_front() {
            total += cells[&(cx, cy)].0;
            for dx in -1..=1 {
                for dy in -1..=1 {
                    if let Some(c) = cells.get_mut(&(cx + dx, cy + dy)) {
                        if c.1 == usize::MAX {
                            c.1 = g;
                            queue.push_back((cx + dx, cy + dy));
                        }
                    }
                }
            }
        }
        sizes.push(total);
    }
    let largest = (0..sizes.len()).max_by_key(|&g| (sizes[g], std::cmp::Reverse(g)))?;
    let min = (p.stray_share * n as f64).ceil() as usize;
    let group_kept: Vec<bool> = (0..sizes.len())
        .map(|g| g == largest || sizes[g] >= min)
        .collect();
    let mut keep: Vec<bool> = (0..n)
        .map(|i| finite(i) && group_kept[cells[&cell(i)].1])
        .collect();
    // Heights of the points kept so far.
    let (lo, hi) = (0..n)
        .filter(|&i| keep[i])
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), i| {
            (a.min(z[i]), b.max(z[i]))
        });
    if hi >= lo {
        let bins = (((hi - lo) / BIN) as usize + 1).min(10_000_000);
        let bin = |v: f64| (((v - lo) / BIN) as usize).min(bins - 1);
        let mut count = vec![0usize; bins];
        for i in (0..n).filter(|&i| keep[i]) {
            count[bin(z[i])] += 1;
        }
        let gap = (p.stray_gap / BIN).round() as usize;
        // Runs of bins whose empty gaps are no taller than `gap`: (first, last, points).
        let mut runs: Vec<(usize, usize, usize)> = Vec::new();
        let mut empty = usize::MAX;
        for (b, &c) in count.iter().enumerate() {
            if c == 0 {
                empty = if empty == usize::MAX { 1 } else { empty + 1 };
                continue;
            }
            match runs.last_mut() {
                Some(r) if empty == usize::MAX || empty <= gap => {
                    r.1 = b;
                    r.2 += c;
                }
                _ => runs.push((b, b, c)),
            }
            empty = 0;
        }
        // A run is the building's when it is the largest or holds `stray_share` of the points:
        // a cloud of a floor and a ceiling and little between them (a sparse scan, or no
        // walls) keeps both.
        let largest = (0..runs.len()).max_by_key(|&r| (runs[r].2, std::cmp::Reverse(r)));
        let kept_runs: Vec<(usize, usize)> = (0..runs.len())
            .filter(|&r| Some(r) == largest || runs[r].2 >= min)
            .map(|r| (runs[r].0, runs[r].1))
            .collect();
        for i in 0..n {
            if keep[i]
                && !kept_runs
                    .iter()
                    .any(|&(b0, b1)| (b0..=b1).contains(&bin(z[i])))
            {
                keep[i] = false;
            }
        }
    }
    keep.iter().any(|&k| !k).then_some(keep)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn far_points_and_returns_below_the_storey_are_strays() {
        // A 10 x 10 m storey, 0 to 3 m high, every 0.1 m; 20 points 300 m away, 20 points 8 m
        // below the floor inside the building's plan.
        let (mut x, mut y, mut z) = (Vec::new(), Vec::new(), Vec::new());
        for i in 0..100 {
            for j in 0..100 {
                x.push(i as f64 * 0.1);
                y.push(j as f64 * 0.1);
                z.push(((i * 7 + j * 13) % 30) as f64 * 0.1);
            }
        }
        for k in 0..20 {
            x.extend([300.0 + k as f64 * 0.01, 5.0]);
            y.extend([-200.0, 5.0 + k as f64 * 0.01]);
            z.extend([1.0, -8.0]);
        }
        let keep = keep(&x, &y, &z, &Params::default()).unwrap();
        assert_eq!(keep.iter().filter(|&&k| !k).count(), 40);
        assert!(keep[..10_000].iter().all(|&k| k));
        // A floor and a ceiling with nothing between them keep both.
        let (mut x2, mut y2, mut z2) = (Vec::new(), Vec::new(), Vec::new());
        for i in 0..2000 {
            x2.push((i % 50) as f64 * 0.1);
            y2.push((i / 50) as f64 * 0.1);
            z2.push(if i % 2 == 0 { 0.0 } else { 2.6 });
        }
        assert!(super::keep(&x2, &y2, &z2, &Params::default()).is_none());
        // A cloud of the building alone keeps everything.
        assert!(
            super::keep(&x[..10_000], &y[..10_000], &z[..10_000], &Params::default()).is_none()
        );
    }
}
