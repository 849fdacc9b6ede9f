//! Stage "primary room" (thesis 3.2.1): the room placement starts from.
//!
//! The primary room is the one with the most adjacent spaces; ties go to the larger room, then
//! to the smaller index. Each connected group of the adjacency graph gets its own primary room,
//! so a matrix that splits the storey into parts still places every part.

use super::characteristics::RoomStats;

/// The primary room of every connected group, in the order of their first room.
pub fn primary_rooms(stats: &[RoomStats]) -> Vec<usize> {
    let n = stats.len();
    let mut group = vec![usize::MAX; n];
    let mut out = Vec::new();
    for s in 0..n {
        if group[s] != usize::MAX {
            continue;
        }
        let mut members = vec![s];
        group[s] = s;
        let mut k = 0;
        while k < members.len() {
            let r = members[k];
            for &m in &stats[r].neighbours {
                if group[m] == usize::MAX {
                    group[m] = s;
                    members.push(m);
                }
            }
            k += 1;
        }
        let best = members
            .iter()
            .copied()
            .max_by(|&a, &b| {
                stats[a]
                    .neighbours
                    .len()
                    .cmp(&stats[b].neighbours.len())
                    .then(stats[a].extent.area().total_cmp(&stats[b].extent.area()))
                    .then(b.cmp(&a))
            })
            .unwrap();
        out.push(best);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Rect;

    fn room(n: Vec<usize>, w: f64) -> RoomStats {
        RoomStats {
            points: vec![],
            total: 0,
            extent: Rect {
                x0: 0.0,
                y0: 0.0,
                x1: w,
                y1: 1.0,
            },
            neighbours: n,
        }
    }

    #[test]
    fn most_neighbours_then_largest() {
        // Thesis Table 3.4: room 7 (index 3 here) has four neighbours.
        let s = vec![
            room(vec![3], 9.0),
            room(vec![3], 1.0),
            room(vec![3], 1.0),
            room(vec![0, 1, 2, 4], 2.0),
            room(vec![3], 1.0),
            room(vec![6], 1.0),
            room(vec![5], 3.0),
        ];
        assert_eq!(primary_rooms(&s), vec![3, 6]);
    }
}
