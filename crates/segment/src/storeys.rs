//! Storeys of a raw cloud: the heights at which it is cut so that each part is one storey.
//!
//! # Algorithm
//! Walls fill a storey's height histogram evenly from its floor to its highest ceiling; between
//! a storey's ceiling and the next storey's floor lies the slab, which no scanner sees into: a
//! band of (nearly) empty heights. The sample's heights (but for 0.1 % at each end) are counted
//! in bins of `level_bin`; a bin is empty when it holds less than `storey_gap_share` of the
//! median of the bins that hold any point; a run of empty bins at least `storey_gap` high, with
//! at least `min_room_height` of heights on each side (from the last cut, to the top), is a
//! slab, and the cloud is cut in its middle. Stairs through the slab and stray points leave a
//! few points in such a band, hence a share and not zero. A one-storey cloud has no such band
//! (its walls span every height from floor to ceiling) and is not cut.

use crate::Params;

/// Most bins of the height histogram; a taller cloud is counted in coarser bins.
const MAX_BINS: usize = 1_000_000;

/// The heights (m, ascending) at which to cut a cloud whose sampled heights are `z` (finite,
/// reordered); empty for one storey (or `storey_gap` = 0).
pub fn cuts(z: &mut [f64], p: &Params) -> Vec<f64> {
    if p.storey_gap <= 0.0 || z.len() < 2 {
        return Vec::new();
    }
    let lo = crate::quantile(z, 0.001);
    let hi = crate::quantile(z, 0.999);
    if hi - lo < 2.0 * p.min_room_height + p.storey_gap {
        return Vec::new();
    }
    let bin = p.level_bin.max((hi - lo) / MAX_BINS as f64);
    let n = ((hi - lo) / bin) as usize + 1;
    let mut h = vec![0u32; n];
    for &v in z.iter() {
        if (lo..=hi).contains(&v) {
            h[(((v - lo) / bin) as usize).min(n - 1)] += 1;
        }
    }
    let mut held: Vec<u32> = h.iter().copied().filter(|&c| c > 0).collect();
    if held.is_empty() {
        return Vec::new();
    }
    let m = held.len() / 2;
    let median = *held.select_nth_unstable(m).1 as f64;
    let empty = |c: u32| (c as f64) < p.storey_gap_share * median;
    let at = |b: usize| lo + b as f64 * bin;
    let mut out = Vec::new();
    let mut from = lo;
    let mut b = 0;
    while b < n {
        if !empty(h[b]) {
            b += 1;
            continue;
        }
        let start = b;
        while b < n && empty(h[b]) {
            b += 1;
        }
        let (a, e) = (at(start), at(b));
        if e - a >= p.storey_gap && a - from >= p.min_room_height && hi - e >= p.min_room_height {
            let cut = (a + e) / 2.0;
            out.push(cut);
            from = e;
        }
    }
    out
}

/// The part (storey, from 0) of a point at height `z` between `cuts` (not finite: the lowest).
pub fn part_at(cuts: &[f64], z: f64) -> usize {
    if cuts.is_empty() || !z.is_finite() {
        return 0;
    }
    cuts.iter().take_while(|&&c| z >= c).count()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Heights of a storey from `floor` to `ceiling`: walls (evenly), floor and ceiling peaks.
    fn storey(z: &mut Vec<f64>, floor: f64, ceiling: f64) {
        let steps = ((ceiling - floor) / 0.005) as usize;
        for i in 0..=steps {
            z.extend(std::iter::repeat_n(floor + i as f64 * 0.005, 10));
        }
        for _ in 0..20_000 {
            z.push(floor);
            z.push(ceiling);
        }
    }

    #[test]
    fn one_storey_is_not_cut() {
        let mut z = Vec::new();
        storey(&mut z, 0.0, 2.8);
        // A lower ceiling in some rooms, walls going on above it in others.
        z.extend(std::iter::repeat_n(2.5, 10_000));
        assert!(cuts(&mut z, &Params::default()).is_empty());
    }

    #[test]
    fn two_storeys_are_cut_in_the_slab() {
        let mut z = Vec::new();
        storey(&mut z, 0.0, 2.8);
        storey(&mut z, 3.1, 6.0);
        // Stairs through the slab.
        for i in 0..300 {
            z.push(i as f64 * 0.01);
        }
        let c = cuts(&mut z, &Params::default());
        assert_eq!(c.len(), 1, "{c:?}");
        assert!((c[0] - 2.95).abs() < 0.03, "{c:?}");
        assert_eq!(part_at(&c, 2.9), 0);
        assert_eq!(part_at(&c, 3.0), 1);
        assert_eq!(part_at(&c, f64::NAN), 0);
        let off = Params {
            storey_gap: 0.0,
            ..Params::default()
        };
        assert!(cuts(&mut z, &off).is_empty());
    }
}
