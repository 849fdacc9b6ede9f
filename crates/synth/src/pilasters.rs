//! Pilasters: narrow piers standing out of a wall's room face between two of its windows, from
//! the floor to the ceiling, as real façades have them (a column in the wall, a pier between
//! window bays). They are scanned as wall, but the wall's face is still the one behind them:
//! the reference's walls and rooms do not change (it lists the piers in its columns), and a
//! reconstruction that takes a pilaster's front for the wall's face is wrong by its depth.

pub use crate::features::{Axis, Placed};
use crate::rng::Rng;
use crate::scan::{Plan, Solid, Surface, Turn};

/// Width of a pilaster along the wall (m), least and most.
const WIDTH: (f64, f64) = (0.3, 0.5);
/// How far it stands out of the wall's face (m), least and most.
const DEPTH: (f64, f64) = (0.1, 0.2);

/// Pilasters in the walls with windows (`windows`: the wall's index, the centre's distance from
/// `p0` and the width): in the middle of each stretch of wall between two windows, or between a
/// window and the wall's end, where one room lies along it and nothing meets the wall there,
/// with chance `share`. Draws from its own fork of `rng`, so a plan without pilasters is scanned as
/// before.
pub fn pilasters(
    plan: &dyn Plan,
    walls: &[Axis],
    windows: &[(usize, f64, f64)],
    share: f64,
    rng: &Rng,
) -> Vec<Placed> {
    let mut out = Vec::new();
    if share <= 0.0 {
        return out;
    }
    let mut rng = rng.fork(0x9175_7e25);
    for (wi, w) in walls.iter().enumerate() {
        let len = spacewise_model::geom::dist(w.p0, w.p1);
        if len < 1e-9 {
            continue;
        }
        let u = [(w.p1[0] - w.p0[0]) / len, (w.p1[1] - w.p0[1]) / len];
        let at = |a: f64, s: f64| [w.p0[0] + u[0] * a - u[1] * s, w.p0[1] + u[1] * a + u[0] * s];
        let mut mine: Vec<(f64, f64)> = windows
            .iter()
            .filter(|o| o.0 == wi)
            .map(|o| (o.1 - o.2 / 2.0, o.1 + o.2 / 2.0))
            .collect();
        if mine.is_empty() {
            continue;
        }
        mine.sort_by(|a, b| a.0.total_cmp(&b.0));
        // The wall between its windows, and from its ends to the first and last window.
        let mut gaps = vec![(0.0, mine[0].0)];
        gaps.extend(mine.windows(2).map(|p| (p[0].1, p[1].0)));
        gaps.push((mine[mine.len() - 1].1, len));
        for (g0, g1) in gaps {
            let width = rng.range(WIDTH.0, WIDTH.1);
            let depth = rng.range(DEPTH.0, DEPTH.1);
            if !rng.chance(share) || g1 - g0 < width + 0.8 {
                continue;
            }
            let mid = (g0 + g1) / 2.0;
            // One room all along the pier and a little beyond it: no wall meets it there.
            let reach = width / 2.0 + 0.3;
            let inside = [1.0, -1.0].into_iter().find_map(|side: f64| {
                let s = side * (w.t / 2.0 + 0.05);
                let room = plan.room_at(at(mid, s))?;
                [
                    at(mid - reach, s),
                    at(mid + reach, s),
                    at(mid, side * (w.t / 2.0 + 0.5)),
                ]
                .iter()
                .all(|&p| plan.room_at(p) == Some(room))
                .then_some((side, room))
            });
            let Some((side, room)) = inside else {
                continue;
            };
            let (c0, c1) = (side * w.t / 2.0, side * (w.t / 2.0 + depth));
            out.push(Placed {
                solid: Solid {
                    min: [mid - width / 2.0, c0.min(c1), 0.0],
                    max: [mid + width / 2.0, c0.max(c1), plan.room_height(room)],
                    surface: Surface::Wall,
                    turn: Some(Turn { o: w.p0, u }),
                },
                wall: wi,
                room,
            });
        }
    }
    out
}
