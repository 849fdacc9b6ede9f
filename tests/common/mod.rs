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
        crate::unchecked::unchecked(
            what,
            "IfcOpenShell not installed (run scripts/setup-checkers.sh)",
        );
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

/// The real IFC models of `../shared/ifc` (beside the repository): every `.ifc` there, sorted.
/// A missing folder fails the test, unless `SPACEWISE_NO_SHARED=1` says it is missing on
/// purpose (then the test says so and has nothing to check).
#[allow(dead_code)]
pub fn shared_ifc() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/ifc");
    let Ok(entries) = std::fs::read_dir(&dir) else {
        assert!(
            std::env::var("SPACEWISE_NO_SHARED").is_ok_and(|v| v == "1"),
            "{} is missing: the real IFC models are read from there (SPACEWISE_NO_SHARED=1 to run without them)",
            dir.display()
        );
        eprintln!("SPACEWISE_NO_SHARED=1: {} not read", dir.display());
        return Vec::new();
    };
    let mut files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x.eq_ignore_ascii_case("ifc")))
        .collect();
    files.sort();
    assert!(
        !files.is_empty() || std::env::var("SPACEWISE_NO_SHARED").is_ok_and(|v| v == "1"),
        "{} holds no .ifc file",
        dir.display()
    );
    files
}

/// A folder of `../shared/real` (real scans, beside the repository), or `None` when
/// `SPACEWISE_NO_SHARED=1` says it is missing on purpose; else a missing folder fails.
#[allow(dead_code)]
pub fn shared_real(name: &str) -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/real")
        .join(name);
    if dir.is_dir() {
        return Some(dir);
    }
    assert!(
        std::env::var("SPACEWISE_NO_SHARED").is_ok_and(|v| v == "1"),
        "{} is missing: the real scans are read from there (SPACEWISE_NO_SHARED=1 to run without them)",
        dir.display()
    );
    eprintln!("SPACEWISE_NO_SHARED=1: {} not read", dir.display());
    None
}
