//! The mutation engine: a seed file's bytes changed the ways that broke the readers before
//! (issue 14), a few changes per mutant, reproducibly from a seed.
//!
//! Byte-level: bit flips, interesting bytes, truncation, 4- and 8-byte fields set to absurd
//! integers or to NaN, infinities and 1e308 (weighted towards the first 512 bytes, where the
//! headers are), chunks duplicated or deleted, bytes that are not UTF-8. Text-level: a number
//! replaced by `nan`, `inf`, `1e308`, `-1`, `0.5`, `2`, `18446744073709551615`, ...; a huge line.
//!
//! ```
//! use spacewise_fuzz::mutate::Mutator;
//! let seed = b"ply\nformat ascii 1.0\nelement vertex 1\n".to_vec();
//! let a = Mutator::new(7).mutant(&seed, 1 << 20);
//! assert_eq!(a, Mutator::new(7).mutant(&seed, 1 << 20), "reproducible");
//! ```

use spacewise_synth::rng::Rng;

/// Numbers that broke readers and stages: counts, sizes, scales and coordinates.
pub const TOKENS: &[&str] = &[
    "nan",
    "NaN",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "1e20",
    "1e9",
    "1e6",
    "-1",
    "0",
    "0.5",
    "2",
    "1e-9",
    "1e-300",
    "4294967295",
    "18446744073709551615",
    "9223372036854775807",
    "-9223372036854775808",
    "1000000000000",
    "65535",
    "",
];

const INTS: &[u64] = &[
    0,
    1,
    0x7f,
    0xff,
    0xffff,
    0x7fff_ffff,
    0xffff_ffff,
    0x1_0000_0000,
    0x7fff_ffff_ffff_ffff,
    u64::MAX,
    1 << 40,
];

const FLOATS: &[f64] = &[
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    1e308,
    -1e308,
    1e20,
    1e9,
    0.0,
    -0.0,
    1e-300,
    f64::MIN_POSITIVE,
];

/// Makes mutants of seed files.
#[derive(Debug, Clone)]
pub struct Mutator {
    rng: Rng,
}

impl Mutator {
    pub fn new(seed: u64) -> Mutator {
        Mutator {
            rng: Rng::new(seed),
        }
    }

    fn below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            (self.rng.next_u64() % n as u64) as usize
        }
    }

    /// A position, in the first 512 bytes half of the time.
    fn pos(&mut self, len: usize) -> usize {
        if self.below(2) == 0 {
            self.below(len.min(512))
        } else {
            self.below(len)
        }
    }

    /// One to four mutations of `seed` (mostly one), the result at most `max_len` bytes long.
    /// Text seeds get a number replaced half of the time, so that most of their mutants still
    /// parse and carry their absurd values into the pipeline.
    pub fn mutant(&mut self, seed: &[u8], max_len: usize) -> Vec<u8> {
        let mut b = seed.to_vec();
        let text = seed.iter().take(4096).all(|c| c.is_ascii());
        let n = [1, 1, 1, 2, 2, 3, 4][self.below(7)];
        for _ in 0..n {
            if text && self.below(2) == 0 {
                self.token(&mut b);
            } else {
                self.once(&mut b, max_len);
            }
        }
        b.truncate(max_len);
        b
    }

    /// A mutant of an E57 file that gets past the page checksums three times in four: its
    /// length made a whole number of 1024-byte pages again and every page's CRC-32C
    /// recomputed, so that the mutation reaches the XML and the binary sections.
    pub fn e57_mutant(&mut self, seed: &[u8], max_len: usize) -> Vec<u8> {
        let mut b = self.mutant(seed, max_len);
        if self.below(4) > 0 {
            let pages = b.len().div_ceil(1024).max(1);
            b.resize(pages * 1024, 0);
            for page in b.chunks_exact_mut(1024) {
                let crc = crc32c(&page[..1020]);
                page[1020..].copy_from_slice(&crc.to_be_bytes());
            }
        }
        b
    }

    fn once(&mut self, b: &mut Vec<u8>, max_len: usize) {
        let len = b.len();
        match self.below(12) {
            0 | 1 => {
                for _ in 0..1 + self.below(8) {
                    if len > 0 {
                        let k = self.pos(len);
                        b[k] ^= 1 << self.below(8);
                    }
                }
            }
            2 => {
                if len > 0 {
                    let k = self.pos(len);
                    b[k] = [0u8, 0xff, 0x7f, 0x80, b'\n', b'-', b'9'][self.below(7)];
                }
            }
            3 => {
                let k = self.below(len + 1);
                b.truncate(k);
            }
            4 => {
                let v = INTS[self.below(INTS.len())];
                let w = [2usize, 4, 8][self.below(3)];
                if len >= w {
                    let k = self.pos(len - w + 1);
                    b[k..k + w].copy_from_slice(&v.to_le_bytes()[..w]);
                }
            }
            5 => {
                let v = FLOATS[self.below(FLOATS.len())];
                if self.below(2) == 0 && len >= 8 {
                    let k = self.pos(len - 7);
                    b[k..k + 8].copy_from_slice(&v.to_le_bytes());
                } else if len >= 4 {
                    let k = self.pos(len - 3);
                    b[k..k + 4].copy_from_slice(&(v as f32).to_le_bytes());
                }
            }
            6 | 7 => self.token(b),
            8 => {
                // A huge line: past the readers' 1 MiB bound, or just long.
                let n = [1 << 10, 1 << 16, (1 << 20) + 16, 3 << 20][self.below(4)];
                let n = n.min(max_len.saturating_sub(len));
                let k = self.below(len + 1);
                let fill = [b'7', b' ', b',', b'a'][self.below(4)];
                b.splice(k..k, std::iter::repeat_n(fill, n));
            }
            9 => {
                if len > 0 {
                    let (a, n) = (self.below(len), 1 + self.below(256));
                    let e = (a + n).min(len);
                    let chunk: Vec<u8> = b[a..e].to_vec();
                    let at = self.below(len + 1);
                    let copies = 1 + self.below(16);
                    for _ in 0..copies {
                        if b.len() + chunk.len() > max_len {
                            break;
                        }
                        b.splice(at..at, chunk.iter().copied());
                    }
                }
            }
            10 => {
                if len > 0 {
                    let (a, n) = (self.below(len), 1 + self.below(512));
                    let e = (a + n).min(len);
                    b.drain(a..e);
                }
            }
            _ => {
                let k = self.below(len + 1);
                let junk: Vec<u8> = (0..1 + self.below(8))
                    .map(|_| self.rng.next_u64() as u8 | 0x80)
                    .collect();
                b.splice(k..k, junk);
            }
        }
    }

    /// Replaces a number (a run of digits, signs, dots and exponents) by one of [`TOKENS`].
    fn token(&mut self, b: &mut Vec<u8>) {
        let len = b.len();
        if len == 0 {
            return;
        }
        let is_num = |c: u8| c.is_ascii_digit() || matches!(c, b'.' | b'-' | b'+' | b'e' | b'E');
        // Look for a number from a random place, wrapping once.
        let start = self.pos(len);
        let Some(k) = (0..len)
            .map(|i| (start + i) % len)
            .find(|&i| b[i].is_ascii_digit())
        else {
            return;
        };
        let mut a = k;
        while a > 0 && is_num(b[a - 1]) {
            a -= 1;
        }
        let mut e = k;
        while e < len && is_num(b[e]) {
            e += 1;
        }
        let t = TOKENS[self.below(TOKENS.len())];
        b.splice(a..e, t.bytes());
    }
}

/// CRC-32C (Castagnoli), as E57 pages carry it.
pub fn crc32c(data: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in data {
        crc ^= b as u32;
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0x82F6_3B78
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

#[cfg(test)]
mod tests {
    #[test]
    fn crc32c_of_the_check_string() {
        assert_eq!(super::crc32c(b"123456789"), 0xE306_9283);
    }

    use super::*;

    #[test]
    fn mutants_differ_stay_bounded_and_repeat() {
        let seed: Vec<u8> = b"x y z class\n1.5 2.5 0.0 3\n".repeat(100);
        let mut m = Mutator::new(1);
        let all: Vec<Vec<u8>> = (0..200).map(|_| m.mutant(&seed, 4 << 20)).collect();
        assert!(all.iter().all(|a| a.len() <= 4 << 20));
        assert!(all.iter().filter(|a| **a != seed).count() > 150);
        let mut again = Mutator::new(1);
        assert_eq!(again.mutant(&seed, 4 << 20), all[0]);
    }
}
