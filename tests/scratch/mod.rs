//! A test's scratch folder under the system's temporary folder: made empty when the test
//! starts, and removed when it ends, unless it fails, when it is kept for a look and named on
//! stderr. (Left behind by every run, the tests' folders filled a disk: a few hundred MB a run.)
//!
//! The library crates' unit tests use it too (`#[path]` to this file), for the files they read
//! back ([`Scratch::file`]), so that `cargo test` leaves nothing in the temporary folder.

use std::ops::Deref;
use std::path::{Path, PathBuf};

/// See the module's documentation.
pub struct Scratch {
    /// The folder, removed on drop.
    dir: PathBuf,
    /// What the scratch stands for: the folder, or a file in it.
    path: PathBuf,
}

impl Scratch {
    /// `spacewise-{what}-{process id}` under the temporary folder, empty.
    pub fn new(what: &str) -> Scratch {
        let d = std::env::temp_dir().join(format!("spacewise-{what}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        Scratch {
            dir: d.clone(),
            path: d,
        }
    }

    /// A file `name` holding `bytes` in a scratch folder of its own ([`Scratch::new`]); the
    /// scratch stands for the file, and the folder goes with it.
    #[allow(dead_code)] // not every test binary writes single files
    pub fn file(what: &str, name: &str, bytes: &[u8]) -> Scratch {
        let mut s = Scratch::new(what);
        s.path = s.dir.join(name);
        std::fs::write(&s.path, bytes).unwrap();
        s
    }
}

impl Deref for Scratch {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.path
    }
}

impl AsRef<Path> for Scratch {
    fn as_ref(&self) -> &Path {
        &self.path
    }
}

impl AsRef<std::ffi::OsStr> for Scratch {
    fn as_ref(&self) -> &std::ffi::OsStr {
        self.path.as_os_str()
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        if std::thread::panicking() {
            eprintln!("kept for a look: {}", self.dir.display());
        } else {
            let _ = std::fs::remove_dir_all(&self.dir);
        }
    }
}
