//! What every reader shares to stay within bounds on hostile input: lines of bounded length,
//! header counts checked against the file's size, thinning to `--max-points` while the file
//! streams, and a boundary that turns a panic inside a decoder crate into an error naming the
//! file.
//!
//! ```
//! use spacewise_cloud::guard::{stride, Thinner};
//! assert_eq!(stride(10, Some(3)), 4);
//! let mut t = Thinner::new(Some(4));
//! let kept: Vec<bool> = (0..6).map(|_| t.keep()).collect();
//! assert_eq!(kept, [true; 6]);
//! ```

use crate::{CloudError, PointCloud};
use std::io::{BufRead, Read};
use std::path::Path;

/// The longest line a text format may have (1 MiB): a point is a few dozen bytes, so a longer
/// line is a damaged or binary file, and reading it whole could ask for gigabytes.
pub const MAX_LINE: usize = 1 << 20;

/// Reads one line, with its `\n`, into `buf`; `Ok(false)` at the end of the file. A line longer
/// than [`MAX_LINE`] is an error naming `line_no`; so is one that is not UTF-8.
pub fn read_line<R: BufRead>(
    r: &mut R,
    buf: &mut Vec<u8>,
    path: &Path,
    line_no: usize,
) -> Result<bool, CloudError> {
    buf.clear();
    let n = r
        .by_ref()
        .take(MAX_LINE as u64 + 1)
        .read_until(b'\n', buf)
        .map_err(|e| CloudError::Io {
            path: path.to_path_buf(),
            source: e,
        })?;
    if n == 0 {
        return Ok(false);
    }
    if buf.len() > MAX_LINE {
        return Err(CloudError::Parse {
            path: path.to_path_buf(),
            line: line_no,
            message: format!(
                "the line is longer than {} bytes: the file is damaged or not a text cloud",
                MAX_LINE
            ),
        });
    }
    if let Err(e) = std::str::from_utf8(buf) {
        return Err(CloudError::Parse {
            path: path.to_path_buf(),
            line: line_no,
            message: format!(
                "byte {} of the line is not UTF-8 text: the file is damaged or binary",
                e.valid_up_to() + 1
            ),
        });
    }
    Ok(true)
}

/// The line `read_line` filled, as text (it checked the UTF-8).
pub fn text(buf: &[u8]) -> &str {
    std::str::from_utf8(buf).unwrap_or("")
}

/// Every how many points to keep of `total` so that about `max` remain (1: all).
pub fn stride(total: u64, max: Option<usize>) -> u64 {
    max.map_or(1, |m| total.div_ceil(m.max(1) as u64).max(1))
}

/// Thins a stream of unknown length to at most `max` points: every point is kept until there
/// are `max`, then every second of those kept is dropped and from then on every second
/// point is kept, and so on. The points kept are every `k`-th of the stream for a power of
/// two `k`, as if the count had been known.
#[derive(Debug, Clone)]
pub struct Thinner {
    max: Option<usize>,
    stride: usize,
    seen: usize,
    kept: usize,
}

impl Thinner {
    pub fn new(max: Option<usize>) -> Thinner {
        Thinner {
            max: max.map(|m| m.max(1)),
            stride: 1,
            seen: 0,
            kept: 0,
        }
    }

    /// Whether it keeps each of the next `n` points (as `n` calls of [`Thinner::keep`] would
    /// say), and if so counts them; `false` (nothing counted) when it keeps only some.
    pub fn keep_run(&mut self, n: usize) -> bool {
        if self.stride != 1 {
            return false;
        }
        self.seen += n;
        self.kept += n;
        true
    }

    /// Whether to keep the next point of the stream.
    pub fn keep(&mut self) -> bool {
        let k = self.seen.is_multiple_of(self.stride);
        self.seen += 1;
        if k {
            self.kept += 1;
        }
        k
    }

    /// Call after pushing kept points to `cloud` (whose points from `start` on are this
    /// stream's): halves them when there are more than `max`. Whether it did.
    pub fn trim(&mut self, cloud: &mut PointCloud, start: usize) -> bool {
        let Some(max) = self.max else { return false };
        let mut halved = false;
        while self.kept > max {
            cloud.keep_every_other(start);
            self.kept = cloud.len() - start;
            self.stride *= 2;
            halved = true;
        }
        halved
    }
}

/// `a * b`, or an error saying the header's numbers overflow.
pub fn mul(a: u64, b: u64, path: &Path, what: &str) -> Result<u64, CloudError> {
    a.checked_mul(b).ok_or_else(|| CloudError::Format {
        path: path.to_path_buf(),
        message: format!("the header's {what} ({a} × {b}) overflows: the header is damaged"),
    })
}

/// The error for a header that announces more data than the file holds.
pub fn short(path: &Path, announced: String, have: u64) -> CloudError {
    CloudError::Format {
        path: path.to_path_buf(),
        message: format!(
            "the header announces {announced}, but only {have} bytes follow it: the file is truncated or its header is damaged"
        ),
    }
}

/// Reads exactly `buf.len()` bytes, or says after how many records of `rec` bytes the file
/// ends (`done` records were read before).
pub fn read_records<R: Read>(
    r: &mut R,
    buf: &mut [u8],
    rec: usize,
    done: u64,
    total: u64,
    what: &str,
    path: &Path,
) -> Result<(), CloudError> {
    let mut got = 0;
    while got < buf.len() {
        let k = match r.read(&mut buf[got..]) {
            Ok(k) => k,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => {
                return Err(CloudError::Io {
                    path: path.to_path_buf(),
                    source: e,
                })
            }
        };
        if k == 0 {
            let at = done + (got / rec.max(1)) as u64;
            return Err(CloudError::Parse {
                path: path.to_path_buf(),
                line: at as usize + 1,
                message: format!("the file ends after {at} of {total} {what}"),
            });
        }
        got += k;
    }
    Ok(())
}

/// Runs a reader, turning a panic inside it (or inside a decoder crate it calls) into an
/// error naming the file. The cloud may then hold part of the file.
pub fn catch<T>(path: &Path, f: impl FnOnce() -> Result<T, CloudError>) -> Result<T, CloudError> {
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(p) => {
            let why = p
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| p.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "no message".into());
            Err(CloudError::Format {
                path: path.to_path_buf(),
                message: format!("the decoder failed on this file ({why}): the file is damaged"),
            })
        }
    }
}

/// Opens a file for streaming (1 MiB buffer); returns its reader and its size.
pub fn open(path: &Path) -> Result<(std::io::BufReader<std::fs::File>, u64), CloudError> {
    let file = std::fs::File::open(path).map_err(|e| CloudError::Open {
        path: path.to_path_buf(),
        source: e,
    })?;
    let len = file_len(path)?;
    Ok((std::io::BufReader::with_capacity(1 << 20, file), len))
}

/// The size of the file at `path`.
pub fn file_len(path: &Path) -> Result<u64, CloudError> {
    std::fs::metadata(path)
        .map(|m| m.len())
        .map_err(|e| CloudError::Open {
            path: path.to_path_buf(),
            source: e,
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Class, NO_SPACE};

    #[test]
    fn a_thinner_keeps_every_kth_point_of_a_stream_of_unknown_length() {
        let mut t = Thinner::new(Some(10));
        let mut c = PointCloud::default();
        for i in 0..1000 {
            if t.keep() {
                c.push([i as f64, 0.0, 0.0], Class::Wall, NO_SPACE);
                t.trim(&mut c, 0);
            }
        }
        assert!(c.len() <= 10 && c.len() >= 5, "{}", c.len());
        let k = c.x[1] - c.x[0];
        assert!(c.x.windows(2).all(|w| w[1] - w[0] == k), "{:?}", c.x);
        assert_eq!(c.x[0], 0.0);
    }

    /// Issue 14: a 2 GB line (a sparse file) asked for 4 GB.
    #[test]
    fn huge_lines_and_binary_lines_are_errors_with_their_line() {
        let mut big = vec![b'1'; MAX_LINE + 10];
        big.push(b'\n');
        let mut buf = Vec::new();
        let e = read_line(&mut &big[..], &mut buf, Path::new("h.txt"), 7).unwrap_err();
        assert!(
            e.to_string().starts_with("h.txt:7: the line is longer"),
            "{e}"
        );
        let e = read_line(&mut &b"1 2 \xff\n"[..], &mut buf, Path::new("b.txt"), 3).unwrap_err();
        assert!(e.to_string().starts_with("b.txt:3: byte 5"), "{e}");
    }
}
