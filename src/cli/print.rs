//! Printing without panics. `println!` panics when stdout is a closed pipe or a full disk; the
//! commands print through [`outln!`] and [`out!`] instead, which turn a failed write into a
//! [`StdoutError`] that the command returns: [`super::report`] ends the run quietly with exit 0
//! after a broken pipe (`spacewise config | true`, `info FILE | head -1`), as Unix tools do, and
//! with an error message and exit 1 otherwise (`> /dev/full`). [`errln!`] writes notes to
//! stderr and ignores its failures: a report on stderr is never worth a failed run.

use std::fmt;
use std::io::{self, Write};

/// Writing the report to stdout failed.
#[derive(Debug)]
pub struct StdoutError(pub io::Error);

impl StdoutError {
    /// Whether the reader went away (a closed pipe): the quiet end of a run, not an error.
    pub fn is_broken_pipe(&self) -> bool {
        self.0.kind() == io::ErrorKind::BrokenPipe
    }
}

impl fmt::Display for StdoutError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "cannot write to stdout: {}", self.0)
    }
}

impl std::error::Error for StdoutError {}

/// Writes formatted text to stdout.
pub fn write_out(args: fmt::Arguments<'_>) -> Result<(), StdoutError> {
    io::stdout().lock().write_fmt(args).map_err(StdoutError)
}

/// Flushes stdout, so that the last line's failure is seen before the exit code is chosen.
pub fn flush() -> Result<(), StdoutError> {
    io::stdout().lock().flush().map_err(StdoutError)
}

/// Writes formatted text to stderr, ignoring failures.
pub fn write_err(args: fmt::Arguments<'_>) {
    let _ = io::stderr().lock().write_fmt(args);
}

/// `print!` to stdout that returns a [`StdoutError`] from the enclosing function instead of
/// panicking.
macro_rules! out {
    ($($t:tt)*) => {
        $crate::cli::print::write_out(format_args!($($t)*))?
    };
}

/// `println!` to stdout that returns a [`StdoutError`] from the enclosing function instead of
/// panicking.
macro_rules! outln {
    ($($t:tt)*) => {
        $crate::cli::print::write_out(format_args!("{}\n", format_args!($($t)*)))?
    };
}

/// `eprintln!` that never panics (a failed write to stderr is ignored).
macro_rules! errln {
    ($($t:tt)*) => {
        $crate::cli::print::write_err(format_args!("{}\n", format_args!($($t)*)))
    };
}

pub(crate) use {errln, out, outln};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_broken_pipe_is_told_apart_from_a_full_disk() {
        let pipe = StdoutError(io::Error::from(io::ErrorKind::BrokenPipe));
        assert!(pipe.is_broken_pipe());
        let full = StdoutError(io::Error::from_raw_os_error(28));
        assert!(!full.is_broken_pipe());
        assert!(full.to_string().starts_with("cannot write to stdout: "));
    }
}
