//! Error reporting and exit codes: 0 success, 1 error (clap exits 2 on usage errors itself).

/// Prints a failed command's error and its causes to stderr and returns the exit code.
pub fn exit_code(r: anyhow::Result<()>) -> i32 {
    match r {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("error: {e}");
            for c in e.chain().skip(1) {
                eprintln!("  caused by: {c}");
            }
            1
        }
    }
}
