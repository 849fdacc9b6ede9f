//! Stage "placement" (thesis 3.2.2): rooms placed one by one around the rooms already placed.
//!
//! # Algorithm
//! Starting from each primary room (placed at its own extents), rooms are visited breadth-first
//! along the adjacency graph. A neighbour's box (its measured width and length) is slid around
//! the perimeter of the room just placed in steps of `d1`; at each trial the neighbour's labelled
//! points inside the box are counted (a summed-area table makes that O(1)). Around the best trial
//! a second series in steps of `d2` runs between the trials before and after it. Rooms already
//! placed are excluded, and trials that overlap them are skipped. The thesis places boxes
//! touching; with `max_gap > 0` the gap to the placed room (the wall between them) is searched
//! too, in steps of `d2`. Each result then goes through the reliability check
//! ([`super::reliability`]).

use super::characteristics::RoomStats;
use super::reliability;
use crate::config::Placement as Params;
use crate::geometry::Rect;
use rayon::prelude::*;

/// Counts points in boxes in constant time.
#[derive(Debug, Clone)]
pub struct Counter {
    x0: f64,
    y0: f64,
    res: f64,
    nx: usize,
    ny: usize,
    sum: Vec<u32>,
}

impl Counter {
    pub fn new(pts: &[[f64; 2]], ext: &Rect, res: f64) -> Counter {
        let margin = 1.0;
        let (x0, y0) = (ext.x0 - margin, ext.y0 - margin);
        let res = res.max((ext.w() + 2.0 * margin).max(ext.h() + 2.0 * margin) / 1500.0);
        let nx = ((ext.w() + 2.0 * margin) / res).ceil() as usize + 1;
        let ny = ((ext.h() + 2.0 * margin) / res).ceil() as usize + 1;
        let mut sum = vec![0u32; (nx + 1) * (ny + 1)];
        for p in pts {
            // A cast saturates below 0 (and takes NaN to 0) and truncates above: the floor
            // clamped at 0, without the call to `floor` the target's baseline makes of it.
            let i = (((p[0] - x0) / res) as usize).min(nx - 1);
            let j = (((p[1] - y0) / res) as usize).min(ny - 1);
            sum[(j + 1) * (nx + 1) + i + 1] += 1;
        }
        for j in 1..=ny {
            for i in 1..=nx {
                let k = j * (nx + 1) + i;
                sum[k] += sum[k - 1] + sum[k - nx - 1] - sum[k - nx - 2];
            }
        }
        Counter {
            x0,
            y0,
            res,
            nx,
            ny,
            sum,
        }
    }

    /// Points inside `r` (to the table's resolution).
    pub fn count(&self, r: &Rect) -> u32 {
        let ix = |v: f64| (((v - self.x0) / self.res).round().max(0.0) as usize).min(self.nx);
        let iy = |v: f64| (((v - self.y0) / self.res).round().max(0.0) as usize).min(self.ny);
        let (i0, i1, j0, j1) = (ix(r.x0), ix(r.x1), iy(r.y0), iy(r.y1));
        if i1 <= i0 || j1 <= j0 {
            return 0;
        }
        let w = self.nx + 1;
        self.sum[j1 * w + i1] + self.sum[j0 * w + i0]
            - self.sum[j0 * w + i1]
            - self.sum[j1 * w + i0]
    }
}

/// Where a room ended up.
#[derive(Debug, Clone, PartialEq)]
pub struct Placed {
    pub rect: Rect,
    pub reliability: f64,
    /// True when the reliability check failed and the box went to the room's own corner.
    pub fallback: bool,
    /// The room it was placed against (`None` for primary rooms).
    pub parent: Option<usize>,
}

#[derive(Clone, Copy)]
enum Side {
    Right,
    Left,
    Top,
    Bottom,
}

fn trial(parent: &Rect, w: f64, h: f64, side: Side, gap: f64, slide: f64) -> Rect {
    match side {
        Side::Right => Rect::at(parent.x1 + gap, parent.y0 - h + slide, w, h),
        Side::Left => Rect::at(parent.x0 - gap - w, parent.y0 - h + slide, w, h),
        Side::Top => Rect::at(parent.x0 - w + slide, parent.y1 + gap, w, h),
        Side::Bottom => Rect::at(parent.x0 - w + slide, parent.y0 - gap - h, w, h),
    }
}

/// Places every room; `primaries` from [`super::primary::primary_rooms`].
pub fn place_rooms(stats: &[RoomStats], primaries: &[usize], p: &Params) -> Vec<Placed> {
    let counters: Vec<Counter> = stats
        .par_iter()
        .map(|s| Counter::new(&s.points, &s.extent, p.d2 / 2.0))
        .collect();
    let mut placed: Vec<Option<Placed>> = vec![None; stats.len()];
    let gaps: Vec<f64> = if p.max_gap > 0.0 {
        (0..=((p.max_gap / p.d2).floor() as usize))
            .map(|k| k as f64 * p.d2)
            .collect()
    } else {
        vec![0.0]
    };
    for &root in primaries {
        let e = stats[root].extent;
        let inside = counters[root].count(&e) as usize;
        placed[root] = Some(Placed {
            rect: e,
            reliability: reliability::ratio(inside, stats[root].points.len()),
            fallback: false,
            parent: None,
        });
        let mut queue = std::collections::VecDeque::from([root]);
        while let Some(par) = queue.pop_front() {
            let prect = placed[par].as_ref().unwrap().rect;
            for &c in &stats[par].neighbours {
                if placed[c].is_some() {
                    continue;
                }
                let (w, h) = (stats[c].extent.w(), stats[c].extent.h());
                let others: Vec<Rect> = placed
                    .iter()
                    .enumerate()
                    .filter(|(i, q)| *i != par && q.is_some())
                    .map(|(_, q)| q.as_ref().unwrap().rect)
                    .collect();
                let free = |r: &Rect| others.iter().all(|o| r.overlap(o) <= 0.1 * r.area());
                let mut best: Option<(u32, Rect, Side, f64, f64)> = None;
                let consider = |best: &mut Option<(u32, Rect, Side, f64, f64)>,
                                side: Side,
                                gap: f64,
                                slide: f64| {
                    let r = trial(&prect, w, h, side, gap, slide);
                    if !free(&r) {
                        return;
                    }
                    let n = counters[c].count(&r);
                    if best.as_ref().is_none_or(|b| n > b.0) {
                        *best = Some((n, r, side, gap, slide));
                    }
                };
                for side in [Side::Right, Side::Left, Side::Top, Side::Bottom] {
                    let run = match side {
                        Side::Right | Side::Left => prect.h() + h,
                        _ => prect.w() + w,
                    };
                    let steps = (run / p.d1).floor() as usize;
                    for &gap in &gaps {
                        for k in 1..steps.max(2) {
                            consider(&mut best, side, gap, k as f64 * p.d1);
                        }
                    }
                }
                // Second series: between the neighbours of the best coarse trial, in steps of d2.
                if let Some((_, _, side, gap, slide)) = best {
                    let n = (2.0 * p.d1 / p.d2).round() as i64;
                    for k in 0..=n {
                        let s = slide - p.d1 + k as f64 * p.d2;
                        for &g in &gaps {
                            if (g - gap).abs() <= p.d1 + 1e-9 {
                                consider(&mut best, side, g, s);
                            }
                        }
                    }
                }
                let total = stats[c].points.len();
                let (count, rect) = best
                    .map(|b| (b.0 as usize, b.1))
                    .unwrap_or((0, stats[c].extent));
                placed[c] = Some(reliability::check(
                    rect,
                    count,
                    total,
                    &stats[c].extent,
                    counters[c].count(&stats[c].extent) as usize,
                    p.reliability,
                    par,
                ));
                queue.push_back(c);
            }
        }
    }
    placed
        .into_iter()
        .enumerate()
        .map(|(i, q)| {
            q.unwrap_or(Placed {
                rect: stats[i].extent,
                reliability: 1.0,
                fallback: false,
                parent: None,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid_pts(r: Rect) -> Vec<[f64; 2]> {
        let mut v = Vec::new();
        let mut x = r.x0 + 0.025;
        while x < r.x1 {
            let mut y = r.y0 + 0.025;
            while y < r.y1 {
                v.push([x, y]);
                y += 0.05;
            }
            x += 0.05;
        }
        v
    }

    fn stats(r: Rect, n: Vec<usize>) -> RoomStats {
        RoomStats {
            points: grid_pts(r),
            total: 0,
            extent: r,
            neighbours: n,
        }
    }

    #[test]
    fn counter_counts_boxes() {
        let r = Rect {
            x0: 0.0,
            y0: 0.0,
            x1: 2.0,
            y1: 1.0,
        };
        let c = Counter::new(&grid_pts(r), &r, 0.05);
        assert_eq!(c.count(&r), 800);
        assert_eq!(
            c.count(&Rect {
                x0: 0.0,
                y0: 0.0,
                x1: 1.0,
                y1: 1.0
            }),
            400
        );
        assert_eq!(
            c.count(&Rect {
                x0: 5.0,
                y0: 5.0,
                x1: 6.0,
                y1: 6.0
            }),
            0
        );
    }

    #[test]
    fn neighbour_lands_beside_the_primary_across_its_wall() {
        let a = Rect {
            x0: 0.0,
            y0: 0.0,
            x1: 4.0,
            y1: 3.0,
        };
        let b = Rect {
            x0: 4.2,
            y0: 0.5,
            x1: 7.0,
            y1: 3.5,
        };
        let s = vec![stats(a, vec![1]), stats(b, vec![0])];
        let p = crate::Config::default().placement;
        let out = place_rooms(&s, &[0], &p);
        let r = out[1].rect;
        // The gap is searched in steps of d2, the slide in d2 too: both land within d2.
        assert!((r.x0 - 4.2).abs() <= p.d2, "{r:?}");
        assert!((r.y0 - 0.5).abs() <= p.d2, "{r:?}");
        assert!(out[1].reliability > 0.95 && !out[1].fallback);
        // Touching boxes (the thesis) lose the 0.2 m strip of the wall gap, 7 % of the room:
        // below 95 %, so the room falls back to its own corner.
        let t = crate::Config::thesis().placement;
        let out = place_rooms(&s, &[0], &t);
        assert!(out[1].fallback);
        assert_eq!(out[1].rect, b);
    }
}
