//! What the integration tests share: IfcOpenShell, the outside checker of our IFC.

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The Python that has IfcOpenShell: `$SPACEWISE_PYTHON`, or `.venv` as
/// `scripts/setup-checkers.sh` (which `.ci/run` calls) makes it. Without it the test says so on
/// stderr and passes, but only outside CI; under CI (the `CI` variable set) it fails.
pub fn ifc_python(what: &str) -> Option<PathBuf> {
    let found = match std::env::var("SPACEWISE_PYTHON") {
        Ok(p) => Some(PathBuf::from(p)),
        Err(_) => {
            let venv = Path::new(env!("CARGO_MANIFEST_DIR")).join(".venv/bin/python");
            venv.exists().then_some(venv)
        }
    };
    if found.is_none() {
        assert!(
            std::env::var("CI").is_err(),
            "CI must provide IfcOpenShell: run scripts/setup-checkers.sh"
        );
        eprintln!("IfcOpenShell not installed: run scripts/setup-checkers.sh to check {what}");
    }
    found
}

/// IfcOpenShell's checks (`scripts/check_ifc.py`) on `(model.json, model.ifc)` pairs, given
/// one after the other: every pair must pass.
pub fn check_ifc(py: &Path, pairs: &[impl AsRef<OsStr>]) {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/check_ifc.py");
    let o = Command::new(py).arg(script).args(pairs).output().unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    println!("{out}");
    assert!(
        o.status.success(),
        "{out}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(
        out.contains(&format!("{} passed, 0 failed", pairs.len() / 2)),
        "{out}"
    );
}
