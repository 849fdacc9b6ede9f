//! Error reporting and exit codes: 0 success (also after a broken pipe on stdout), 1 error;
//! clap exits 2 on usage errors itself.
//!
//! An error is one line by default, its causes joined by `: ` (`scan.ply: the cloud has no wall
//! points: check the class codes (--classes wall=N,...)`); under `-v` each cause gets a line of
//! its own.

use super::print::{self, errln, StdoutError};

/// Prints a finished command's error (if any) to stderr and returns the exit code.
pub fn exit_code(r: anyhow::Result<()>, verbose: bool) -> i32 {
    let r = r.and_then(|()| print::flush().map_err(anyhow::Error::from));
    let Err(e) = r else { return 0 };
    if e.downcast_ref::<StdoutError>()
        .is_some_and(StdoutError::is_broken_pipe)
    {
        return 0;
    }
    if verbose {
        errln!("error: {}", one_line(&e.to_string()));
        for c in e.chain().skip(1) {
            errln!("  caused by: {}", one_line(&c.to_string()));
        }
    } else {
        errln!("error: {}", message(&e));
    }
    1
}

/// The whole chain of an error on one line, outermost first.
fn message(e: &anyhow::Error) -> String {
    let parts: Vec<String> = e.chain().map(|c| one_line(&c.to_string())).collect();
    parts.join(": ")
}

/// A message that spans lines (some libraries' do), as one line.
fn one_line(s: &str) -> String {
    let lines: Vec<&str> = s.lines().map(str::trim).filter(|l| !l.is_empty()).collect();
    lines.join("; ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_error_and_its_causes_make_one_line() {
        let e = anyhow::anyhow!("the cloud has no wall points").context("scan.ply");
        assert_eq!(message(&e), "scan.ply: the cloud has no wall points");
        assert_eq!(
            one_line("bad value\n  |\n  expected a number\n"),
            "bad value; |; expected a number"
        );
    }

    #[test]
    fn a_broken_pipe_is_a_quiet_success() {
        let pipe = StdoutError(std::io::Error::from(std::io::ErrorKind::BrokenPipe));
        assert_eq!(exit_code(Err(pipe.into()), false), 0);
        let full = StdoutError(std::io::Error::from_raw_os_error(28));
        assert_eq!(exit_code(Err(full.into()), false), 1);
    }
}
