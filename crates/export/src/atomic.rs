//! Files written whole or not at all: into a temporary file beside the target, then renamed.

use std::io::{BufWriter, Write};
use std::path::Path;

/// Writes `path` through `f`; on any error the target is left as it was.
///
/// ```
/// let p = std::env::temp_dir().join("spacewise-atomic-doc.txt");
/// spacewise_export::atomic::write(&p, |w| w.write_all(b"hello")).unwrap();
/// assert_eq!(std::fs::read_to_string(&p).unwrap(), "hello");
/// ```
pub fn write(
    path: &Path,
    f: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    let result = (|| {
        let file = std::fs::File::create(&tmp)?;
        let mut w = BufWriter::with_capacity(1 << 20, file);
        f(&mut w)?;
        w.flush()?;
        w.into_inner().map_err(|e| e.into_error())?.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_failed_write_leaves_nothing() {
        let p = std::env::temp_dir().join(format!("spacewise-atomic-{}.txt", std::process::id()));
        let _ = std::fs::remove_file(&p);
        let r = super::write(&p, |w| {
            w.write_all(b"part")?;
            Err(std::io::Error::other("boom"))
        });
        assert!(r.is_err());
        assert!(!p.exists());
        let dir = p.parent().unwrap();
        let left = std::fs::read_dir(dir)
            .unwrap()
            .filter_map(|e| e.ok())
            .any(|e| {
                e.file_name()
                    .to_string_lossy()
                    .contains(&format!("spacewise-atomic-{}.txt.", std::process::id()))
            });
        assert!(!left, "no temporary file left behind");
    }
}
