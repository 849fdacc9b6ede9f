//! A test's scratch folder under the system's temporary folder: made empty when the test
//! starts, and removed when it ends, unless it fails, when it is kept for a look and named on
//! stderr. (Left behind by every run, the tests' folders filled a disk: a few hundred MB a run.)

use std::ops::Deref;
use std::path::{Path, PathBuf};

/// See the module's documentation.
pub struct Scratch(PathBuf);

impl Scratch {
    /// `spacewise-{what}-{process id}` under the temporary folder, empty.
    pub fn new(what: &str) -> Scratch {
        let d = std::env::temp_dir().join(format!("spacewise-{what}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        Scratch(d)
    }
}

impl Deref for Scratch {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl AsRef<Path> for Scratch {
    fn as_ref(&self) -> &Path {
        &self.0
    }
}

impl AsRef<std::ffi::OsStr> for Scratch {
    fn as_ref(&self) -> &std::ffi::OsStr {
        self.0.as_os_str()
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        if std::thread::panicking() {
            eprintln!("kept for a look: {}", self.0.display());
        } else {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}
