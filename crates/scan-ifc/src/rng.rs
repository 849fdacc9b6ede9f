//! Random numbers for the scan: SplitMix64 (Steele, Lea and Flood), one generator per ring
//! of rays seeded from the seed, the station and the ring, so that the scan is the same
//! whatever order the rings are cast in and on every platform.

/// A SplitMix64 stream.
#[derive(Debug, Clone)]
pub struct Stream(u64);

impl Stream {
    /// The stream of `keys` (seed, station, ring, ...), each mixed in turn.
    pub fn of(keys: &[u64]) -> Stream {
        let mut s = Stream(0x5EED_5CA1_1F0F_0001);
        for &k in keys {
            s.0 ^= k;
            s.0 = s.next_u64();
        }
        s
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Standard normal, by the polar method.
    pub fn gauss(&mut self) -> f64 {
        loop {
            let a = 2.0 * self.unit() - 1.0;
            let b = 2.0 * self.unit() - 1.0;
            let r = a * a + b * b;
            if r > 0.0 && r < 1.0 {
                return a * (-2.0 * r.ln() / r).sqrt();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_are_fixed_and_spread() {
        assert_eq!(
            Stream::of(&[1, 2]).next_u64(),
            Stream::of(&[1, 2]).next_u64()
        );
        assert_ne!(
            Stream::of(&[1, 2]).next_u64(),
            Stream::of(&[2, 1]).next_u64()
        );
        let mut s = Stream::of(&[7]);
        let n = 20_000.0;
        let mean = (0..20_000).map(|_| s.unit()).sum::<f64>() / n;
        assert!((mean - 0.5).abs() < 0.01, "{mean}");
        let var = (0..20_000).map(|_| s.gauss().powi(2)).sum::<f64>() / n;
        assert!((var - 1.0).abs() < 0.05, "{var}");
    }
}
