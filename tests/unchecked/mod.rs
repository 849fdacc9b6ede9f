//! A check that could not run, said where people see it: under CI (the `CI` variable set) it
//! fails the test; elsewhere the test passes, says so on stderr, and adds a line to
//! [`LIST`], which `scripts/test.sh` (the README's test command) prints after the summary.

use std::io::Write;

/// The list of checks that could not run in this build's tests: `target/tmp/unchecked.txt`.
pub const LIST: &str = concat!(env!("CARGO_TARGET_TMPDIR"), "/unchecked.txt");

/// `what` was not checked, because of `why` (and what to do about it).
pub fn unchecked(what: &str, why: &str) {
    assert!(std::env::var("CI").is_err(), "CI must check {what}: {why}");
    eprintln!("\n!!!!!!!! {what} NOT CHECKED: {why} !!!!!!!!\n");
    let line = format!("{what}: {why}\n");
    if let Ok(mut f) = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(LIST)
    {
        let _ = f.write_all(line.as_bytes());
    }
}
