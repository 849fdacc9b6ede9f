//! A run's outputs as one unit: a reader of the output folder sees the old set of files or the
//! new set, never a mixture, and a failed or interrupted run leaves no trace.
//!
//! # The transaction
//!
//! [`OutputDir::begin`] takes an advisory lock (`flock`) on the output folder, waiting while
//! another run holds it, and creates a staging folder. Every file of the run is written into the
//! staging folder ([`OutputDir::write`], flushed and `fsync`ed). [`OutputDir::commit`] checks
//! that every staged file has the length that was written, then puts the new set in place in
//! one of two ways:
//!
//! - **Exchange** (the rule): the staging folder sits beside the output folder (same
//!   filesystem). The entries of the output folder that this command does not own (files a user
//!   put there, the result folder of another command) are carried into it, files as hard links,
//!   and the two folders are swapped by one `renameat2(RENAME_EXCHANGE)`: atomic, so a reader
//!   that opened the folder before sees the whole old set and one that opens it after sees the
//!   whole new set. The old folder, now at the staging name, loses its owned entries; anything
//!   else still in it (a sub-folder, a file created meanwhile) is moved into the new folder, and
//!   it is removed. A sub-folder the command does not own is thus absent for the moment between
//!   the exchange and its move back.
//! - **Renames** (where an exchange cannot be used: the output folder is a mount point, the
//!   working directory, holds a mount point, or its filesystem has no `RENAME_EXCHANGE`; and
//!   for [`OutputDir::files`], single files beside unrelated ones): each owned entry is renamed
//!   into place one after the other, and owned entries of the old set that the new one lacks are
//!   removed. The folder is whole once the commit returns; a reader listing it during the
//!   commit (microseconds) can see a mixture, and so can a SIGKILL or power loss within it.
//!
//! Either way the commit runs with [`interrupt`] held off, so SIGINT and SIGTERM (which the
//! binary routes to [`interrupt`]) never cut a commit in two: before it they remove the staging
//! folder and the folders the run created, after it there is nothing left to remove. A staging
//! folder left by a run that was killed outright (SIGKILL) is removed by the next run into the
//! same folder: a live run holds a lock on its staging folder, a dead one does not.
//!
//! # What is refused
//!
//! An owned path in the output folder that is not a regular file or folder (a FIFO, a device, a
//! socket), a symbolic link (unless [`Options::replace_symlinks`]: then the link itself is
//! replaced, its target is left alone) or read-only is an error naming the path, found before
//! anything is written. So is a read-only output folder.
//!
//! An output folder given as a symbolic link to a folder is followed: the folder it points to is
//! the one written. Not kept across an exchange: the output folder's extended attributes and
//! ACLs (its mode and, for root, its owner are), and its inode: another process whose working
//! directory is the output folder (a shell `cd`ed into it) is left in the retired folder, which
//! is gone (spacewise's own working directory is detected and committed by renames instead).

use std::collections::BTreeMap;
use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::os::unix::fs::{MetadataExt, PermissionsExt};
use std::path::{Component, Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard};
use std::time::Duration;

/// Why outputs could not be written. Every message names the path.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum OutputError {
    #[error("{}: is {what}, not a regular file: refusing to replace it (remove it or write elsewhere)", path.display())]
    NotRegular { path: PathBuf, what: &'static str },
    #[error("{}: is a symbolic link: refusing to replace it (remove it, or pass --replace-symlinks to replace the link itself)", path.display())]
    Symlink { path: PathBuf },
    #[error("{}: is read-only: refusing to replace it (make it writable or write elsewhere)", path.display())]
    ReadOnly { path: PathBuf },
    #[error("{}: is not a folder", path.display())]
    NotAFolder { path: PathBuf },
    #[error("{}: {what}", path.display())]
    BadName { path: PathBuf, what: &'static str },
    #[error("cannot {op} {}: {source}", path.display())]
    Io {
        op: &'static str,
        path: PathBuf,
        source: io::Error,
    },
}

fn io_err(op: &'static str, path: &Path) -> impl FnOnce(io::Error) -> OutputError {
    let path = path.to_path_buf();
    move |source| OutputError::Io { op, path, source }
}

/// How a transaction behaves.
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// Replace a symbolic link at an output path by the new file (its target is left alone);
    /// without it such a path is an error.
    pub replace_symlinks: bool,
    /// Sleep this long after creating each staged file: for tests that interrupt a run while it
    /// writes (the binary sets it from `SPACEWISE_TEST_SLOW_WRITES`, in milliseconds).
    pub slow_writes: Option<Duration>,
    /// Called once, with the folder, when another run holds its lock and this one waits.
    pub on_wait: Option<fn(&Path)>,
}

/// Which entries of the output folder a command owns: these are replaced as a set, the others
/// are kept.
pub type Owned = Box<dyn Fn(&str) -> bool + Send + Sync>;

/// How the staged set is put in place.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Strategy {
    Exchange,
    Renames,
}

/// What an interrupted run must remove.
#[derive(Debug)]
enum Trace {
    /// A staging folder, with all it holds.
    Tree(PathBuf),
    /// A folder the run created, removed if it is empty.
    EmptyDir(PathBuf),
}

/// The traces of the transactions in flight, by transaction.
static LIVE: Mutex<BTreeMap<u64, Vec<Trace>>> = Mutex::new(BTreeMap::new());
static NEXT: AtomicU64 = AtomicU64::new(0);

fn live() -> MutexGuard<'static, BTreeMap<u64, Vec<Trace>>> {
    LIVE.lock().unwrap_or_else(|e| e.into_inner())
}

fn remove(trace: &Trace) {
    match trace {
        Trace::Tree(p) => {
            let _ = fs::remove_dir_all(p);
        }
        Trace::EmptyDir(p) => {
            let _ = fs::remove_dir(p);
        }
    }
}

/// Removes what every transaction in flight has written so far (their staging folders, and the
/// folders they created), waiting for a commit in progress to finish. The returned guard keeps
/// any further file from being created and any commit from starting: hold it while the process
/// ends (the binary calls this from its SIGINT/SIGTERM handler, then re-raises the signal).
///
/// ```
/// let guard = spacewise_export::outputs::interrupt();
/// drop(guard); // nothing was in flight
/// ```
pub fn interrupt() -> MutexGuard<'static, impl Sized> {
    let mut g = live();
    for traces in g.values() {
        // Deepest first: the staging folder, then the created folders from the inside out.
        traces.iter().rev().for_each(remove);
    }
    g.clear();
    g
}

/// Files linked into the staging folder before an exchange: by name, the (device, inode) of
/// the file linked.
type Links = BTreeMap<String, (u64, u64)>;

/// One run's outputs into one folder.
pub struct OutputDir {
    id: u64,
    out: PathBuf,
    stage: PathBuf,
    owned: Owned,
    strategy: Strategy,
    opts: Options,
    /// Lengths of the staged files, by path relative to the folder.
    written: Mutex<BTreeMap<PathBuf, u64>>,
    committed: bool,
    _locks: [File; 2],
}

impl std::fmt::Debug for OutputDir {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("OutputDir")
            .field("out", &self.out)
            .field("stage", &self.stage)
            .field("strategy", &self.strategy)
            .finish()
    }
}

impl OutputDir {
    /// Begins a run's outputs into the folder `out` (created if missing), of which the command
    /// owns the entries `owned` names: locks it (waiting for another run), checks the owned
    /// paths already there, and creates the staging folder.
    ///
    /// ```
    /// use spacewise_export::outputs::{OutputDir, Options};
    /// use std::io::Write;
    /// let out = std::env::temp_dir().join(format!("spacewise-outputs-doc-{}", std::process::id()));
    /// let tx = OutputDir::begin(&out, Box::new(|n| n == "a.txt"), &Options::default()).unwrap();
    /// tx.write("a.txt", |w| w.write_all(b"new")).unwrap();
    /// assert!(!out.join("a.txt").exists(), "staged, not yet in place");
    /// tx.commit().unwrap();
    /// assert_eq!(std::fs::read_to_string(out.join("a.txt")).unwrap(), "new");
    /// # std::fs::remove_dir_all(&out).unwrap();
    /// ```
    pub fn begin(out: &Path, owned: Owned, opts: &Options) -> Result<OutputDir, OutputError> {
        Self::start(out, owned, opts, None)
    }

    /// Begins writing the files `names` into the existing folder `dir`, beside whatever else it
    /// holds (the `export` command): staged inside `dir`, renamed into place one after the other.
    pub fn files(dir: &Path, names: &[String], opts: &Options) -> Result<OutputDir, OutputError> {
        let names = names.to_vec();
        for n in &names {
            if n.is_empty() || n.contains('/') || n == "." || n == ".." {
                return Err(OutputError::BadName {
                    path: dir.join(n),
                    what: "is not a file name",
                });
            }
        }
        if !dir.is_dir() {
            return Err(OutputError::NotAFolder {
                path: dir.to_path_buf(),
            });
        }
        for n in &names {
            if fs::symlink_metadata(dir.join(n)).is_ok_and(|m| m.is_dir()) {
                return Err(OutputError::NotRegular {
                    path: dir.join(n),
                    what: "a folder",
                });
            }
        }
        let owned: Owned = Box::new(move |n| names.iter().any(|x| x == n));
        Self::start(dir, owned, opts, Some(Strategy::Renames))
    }

    fn start(
        out: &Path,
        owned: Owned,
        opts: &Options,
        strategy: Option<Strategy>,
    ) -> Result<OutputDir, OutputError> {
        let id = NEXT.fetch_add(1, Ordering::Relaxed);
        let mut created = Vec::new();
        let r = Self::start_in(out, owned, opts, strategy, id, &mut created);
        if r.is_err() {
            let mut g = live();
            created.iter().rev().for_each(|p| {
                let _ = fs::remove_dir(p);
            });
            g.remove(&id);
        }
        r
    }

    fn start_in(
        out: &Path,
        owned: Owned,
        opts: &Options,
        strategy: Option<Strategy>,
        id: u64,
        created: &mut Vec<PathBuf>,
    ) -> Result<OutputDir, OutputError> {
        let out = folder_path(out)?;
        let out_lock = loop {
            create_missing(&out, id, created)?;
            if let Some(lock) = lock_if_current(&out, opts)? {
                break lock;
            }
        };
        let md = fs::metadata(&out).map_err(io_err("read", &out))?;
        if md.permissions().readonly() {
            return Err(OutputError::ReadOnly { path: out });
        }
        let name = out
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let parent = out.parent().unwrap_or(Path::new("/")).to_path_buf();
        remove_stale(&parent, &format!(".{name}.spacewise-"));
        remove_stale(&out, ".spacewise-");
        check_owned(&out, &owned, opts)?;
        let strategy = match strategy {
            Some(s) => s,
            None if exchange_possible(&out, &md, &owned) => Strategy::Exchange,
            None => Strategy::Renames,
        };
        let unique = format!("{}-{id}.tmp", std::process::id());
        let stage = match strategy {
            Strategy::Exchange => parent.join(format!(".{name}.spacewise-{unique}")),
            Strategy::Renames => out.join(format!(".spacewise-{unique}")),
        };
        {
            let mut g = live();
            fs::create_dir(&stage).map_err(io_err("create", &stage))?;
            g.entry(id).or_default().push(Trace::Tree(stage.clone()));
        }
        let stage_lock = File::open(&stage).map_err(io_err("open", &stage))?;
        stage_lock.lock().map_err(io_err("lock", &stage))?;
        Ok(OutputDir {
            id,
            out,
            stage,
            owned,
            strategy,
            opts: opts.clone(),
            written: Mutex::new(BTreeMap::new()),
            committed: false,
            _locks: [out_lock, stage_lock],
        })
    }

    /// The output folder.
    pub fn out(&self) -> &Path {
        &self.out
    }

    /// Where `rel` (a path inside the output folder) is staged until the commit: the file to
    /// read back what was written.
    pub fn staged(&self, rel: impl AsRef<Path>) -> PathBuf {
        self.stage.join(rel)
    }

    /// Where `rel` will be once committed: the path to name in messages.
    pub fn final_path(&self, rel: impl AsRef<Path>) -> PathBuf {
        self.out.join(rel)
    }

    /// Writes the file `rel` (inside the output folder, under an entry the command owns) through
    /// `f`, into the staging folder. Errors name the final path.
    pub fn write(
        &self,
        rel: impl AsRef<Path>,
        f: impl FnOnce(&mut dyn Write) -> io::Result<()>,
    ) -> Result<(), OutputError> {
        let rel = rel.as_ref();
        let target = self.final_path(rel);
        let first = match rel.components().collect::<Vec<_>>().as_slice() {
            [Component::Normal(first), ..]
                if rel.components().all(|c| matches!(c, Component::Normal(_))) =>
            {
                first.to_string_lossy().into_owned()
            }
            _ => {
                return Err(OutputError::BadName {
                    path: target,
                    what: "is not a path inside the output folder",
                })
            }
        };
        if !(self.owned)(&first) {
            return Err(OutputError::BadName {
                path: target,
                what: "is not one of this command's outputs",
            });
        }
        let path = self.stage.join(rel);
        let file = {
            // Held while the file is created, so that an interrupt removes it with the rest.
            let g = live();
            if !g.contains_key(&self.id) {
                return Err(OutputError::Io {
                    op: "write",
                    path: target,
                    source: io::Error::from(io::ErrorKind::Interrupted),
                });
            }
            if let Some(dir) = path.parent() {
                fs::create_dir_all(dir).map_err(io_err("write", &target))?;
            }
            let file = File::create_new(&path).map_err(io_err("write", &target))?;
            drop(g);
            file
        };
        if let Some(d) = self.opts.slow_writes {
            std::thread::sleep(d);
        }
        let mut w = BufWriter::with_capacity(1 << 20, file);
        let file = f(&mut w)
            .and_then(|()| w.into_inner().map_err(|e| e.into_error()))
            .map_err(io_err("write", &target))?;
        file.sync_all().map_err(io_err("write", &target))?;
        let len = file.metadata().map_err(io_err("write", &target))?.len();
        self.written
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .insert(rel.to_path_buf(), len);
        Ok(())
    }

    /// Checks the staged files and puts the new set in place (see the module documentation).
    pub fn commit(mut self) -> Result<(), OutputError> {
        let mut g = live();
        let written = std::mem::take(&mut *self.written.lock().unwrap_or_else(|e| e.into_inner()));
        for (rel, len) in &written {
            let p = self.stage.join(rel);
            let ok = fs::symlink_metadata(&p).is_ok_and(|m| m.is_file() && m.len() == *len);
            if !ok {
                return Err(OutputError::Io {
                    op: "check",
                    path: self.final_path(rel),
                    source: io::Error::other("the staged file is missing or was cut short"),
                });
            }
        }
        check_owned(&self.out, &self.owned, &self.opts)?;
        sync_dir(&self.stage);
        let parent = self.out.parent().unwrap_or(Path::new("/")).to_path_buf();
        if self.strategy == Strategy::Exchange {
            if let Some(linked) = self.swap()? {
                // The new set is in place and the old one at the staging path: from here on
                // nothing may remove that path whole, as it can still hold what is not ours.
                self.committed = true;
                g.remove(&self.id);
                let r = self.empty_old(&linked);
                sync_dir(&parent);
                return r;
            }
        }
        self.renames()?;
        sync_dir(&self.out);
        self.committed = true;
        g.remove(&self.id);
        drop(g);
        let _ = fs::remove_dir_all(&self.stage);
        Ok(())
    }

    /// Links the entries this command does not own into the staging folder and exchanges it
    /// with the output folder. Returns the links made (by name, the linked file's identity), or
    /// `None` when the filesystem cannot exchange (then nothing has moved).
    fn swap(&self) -> Result<Option<Links>, OutputError> {
        let md = fs::metadata(&self.out).map_err(io_err("read", &self.out))?;
        let _ = fs::set_permissions(&self.stage, fs::Permissions::from_mode(md.mode() & 0o7777));
        if is_root() {
            let _ = std::os::unix::fs::chown(&self.stage, Some(md.uid()), Some(md.gid()));
        }
        // Files are linked first, so that they never disappear; folders move after the exchange.
        let mut linked = BTreeMap::new();
        for (name, m) in entries(&self.out)? {
            if (self.owned)(&name) || m.is_dir() {
                continue;
            }
            if fs::hard_link(self.out.join(&name), self.stage.join(&name)).is_ok() {
                linked.insert(name, (m.dev(), m.ino()));
            }
        }
        sync_dir(&self.stage);
        match sys::exchange(&self.stage, &self.out) {
            Ok(()) => Ok(Some(linked)),
            Err(e) if sys::unsupported(&e) => {
                for name in linked.keys() {
                    let _ = fs::remove_file(self.stage.join(name));
                }
                Ok(None)
            }
            Err(e) => {
                for name in linked.keys() {
                    let _ = fs::remove_file(self.stage.join(name));
                }
                Err(io_err("replace", &self.out)(e))
            }
        }
    }

    /// After an exchange: removes the old set from the old folder (at the staging path), moves
    /// what else it holds into the new one, and removes it.
    fn empty_old(&self, linked: &Links) -> Result<(), OutputError> {
        let old = &self.stage;
        for _ in 0..16 {
            for (name, m) in entries(old).unwrap_or_default() {
                let from = old.join(&name);
                if (self.owned)(&name) {
                    let _ = if m.is_dir() {
                        fs::remove_dir_all(&from)
                    } else {
                        fs::remove_file(&from)
                    };
                    continue;
                }
                let to = self.out.join(&name);
                match fs::symlink_metadata(&to) {
                    Ok(t) if (t.dev(), t.ino()) == (m.dev(), m.ino()) => {
                        let _ = fs::remove_file(&from);
                    }
                    // Replaced in the old folder after it was linked: that one is the newer.
                    Ok(t) if linked.get(&name) == Some(&(t.dev(), t.ino())) => {
                        let _ = fs::rename(&from, &to);
                    }
                    Ok(_) => {}
                    Err(_) => {
                        let _ = sys::rename_noreplace(&from, &to);
                    }
                }
            }
            if fs::remove_dir(old).is_ok() {
                return Ok(());
            }
        }
        // Something another program wrote while we committed could not be moved: keep it.
        Err(OutputError::Io {
            op: "empty the old folder",
            path: old.clone(),
            source: io::Error::other(
                "it still holds files written while spacewise committed; they were kept there",
            ),
        })
    }

    /// The one-by-one commit, undone if a rename fails: the old owned entries are kept (files
    /// as hard links) in the staging folder's `.old` until the new ones are all in place.
    fn renames(&self) -> Result<(), OutputError> {
        let aside = self.stage.join(".old");
        fs::create_dir(&aside).map_err(io_err("create", &aside))?;
        let new: Vec<(String, fs::Metadata)> = entries(&self.stage)?
            .into_iter()
            .filter(|(n, _)| (self.owned)(n))
            .collect();
        let old: Vec<(String, fs::Metadata)> = entries(&self.out)?
            .into_iter()
            .filter(|(n, _)| (self.owned)(n))
            .collect();
        for (name, m) in &old {
            if !m.is_dir() {
                let _ = fs::hard_link(self.out.join(name), aside.join(name));
            }
        }
        // Each step done, to undo in reverse: (name, whether it put a new entry in place).
        let mut done: Vec<(&str, bool)> = Vec::new();
        let step = |name: &str, put_new: bool| -> io::Result<()> {
            let to = self.out.join(name);
            let old_dir = old.iter().any(|(n, m)| n == name && m.is_dir());
            if old_dir || (!put_new && old.iter().any(|(n, _)| n == name)) {
                if !aside.join(name).exists() {
                    fs::rename(&to, aside.join(name))?;
                } else {
                    fs::remove_file(&to)?;
                }
            }
            if put_new {
                fs::rename(self.stage.join(name), &to)?;
            }
            Ok(())
        };
        let mut failed = None;
        for (name, _) in &new {
            match step(name, true) {
                Ok(()) => done.push((name, true)),
                Err(e) => {
                    failed = Some((name.clone(), e));
                    break;
                }
            }
        }
        if failed.is_none() {
            for (name, _) in old.iter().filter(|(n, _)| !new.iter().any(|(x, _)| x == n)) {
                match step(name, false) {
                    Ok(()) => done.push((name, false)),
                    Err(e) => {
                        failed = Some((name.clone(), e));
                        break;
                    }
                }
            }
        }
        let Some((name, e)) = failed else {
            return Ok(());
        };
        // Undo: the new entries back to the staging folder, the old ones back in place.
        for (n, put_new) in done.iter().rev() {
            let at = self.out.join(n);
            if *put_new {
                let _ = fs::rename(&at, self.stage.join(n));
            }
            if aside.join(n).exists() {
                let _ = fs::rename(aside.join(n), &at);
            }
        }
        Err(io_err("replace", &self.out.join(name))(e))
    }
}

impl Drop for OutputDir {
    /// An uncommitted run leaves no trace: the staging folder and the folders it created go.
    fn drop(&mut self) {
        if self.committed {
            return;
        }
        let mut g = live();
        if let Some(traces) = g.remove(&self.id) {
            traces.iter().rev().for_each(remove);
        }
    }
}

/// Writes single files (`spacewise export --ifc`, `eval --report`, the Python package's
/// `write_ifc`) beside whatever their folders hold: one [`OutputDir::files`] transaction per
/// folder, begun in the folders' order (two runs never wait on each other crosswise),
/// committed together at the end (in sequence: files in two folders are not one unit).
///
/// ```
/// use spacewise_export::outputs::{write_files, Options};
/// let dir = std::env::temp_dir().join(format!("spacewise-write-files-doc-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let (a, b) = (dir.join("a.txt"), dir.join("b.txt"));
/// write_files(&[(a.as_path(), b"one"), (b.as_path(), b"two")], &Options::default()).unwrap();
/// assert_eq!(std::fs::read_to_string(&b).unwrap(), "two");
/// assert!(write_files(&[(a.as_path(), b"1"), (a.as_path(), b"2")], &Options::default()).is_err());
/// # std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub fn write_files<B: AsRef<[u8]>>(
    files: &[(&Path, B)],
    opts: &Options,
) -> Result<(), OutputError> {
    let mut by_dir: BTreeMap<PathBuf, Vec<(String, &[u8])>> = BTreeMap::new();
    for (path, bytes) in files {
        let bad = |what| OutputError::BadName {
            path: path.to_path_buf(),
            what,
        };
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .ok_or_else(|| bad("is not a file name"))?;
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let dir = std::path::absolute(&dir).map_err(io_err("resolve", &dir))?;
        let names = by_dir.entry(dir).or_default();
        if names.iter().any(|(n, _)| *n == name) {
            return Err(bad("given twice"));
        }
        names.push((name, bytes.as_ref()));
    }
    let mut txs = Vec::new();
    for (dir, files) in &by_dir {
        let names: Vec<String> = files.iter().map(|(n, _)| n.clone()).collect();
        let tx = OutputDir::files(dir, &names, opts)?;
        for (name, bytes) in files {
            tx.write(name, |w| w.write_all(bytes))?;
        }
        txs.push(tx);
    }
    for tx in txs {
        tx.commit()?;
    }
    Ok(())
}

fn is_root() -> bool {
    // SAFETY: geteuid has no preconditions and cannot fail.
    unsafe { libc::geteuid() == 0 }
}

/// `out` as an absolute path; a symbolic link to a folder is followed (the folder is written).
fn folder_path(out: &Path) -> Result<PathBuf, OutputError> {
    let abs = std::path::absolute(out).map_err(io_err("find", out))?;
    match fs::symlink_metadata(&abs) {
        Ok(m) if m.file_type().is_symlink() => match fs::canonicalize(&abs) {
            Ok(p) if p.is_dir() => Ok(p),
            _ => Err(OutputError::NotAFolder { path: abs }),
        },
        Ok(m) if !m.is_dir() => Err(OutputError::NotAFolder { path: abs }),
        _ => {
            if abs.file_name().is_none() {
                return Err(OutputError::BadName {
                    path: abs,
                    what: "cannot be an output folder",
                });
            }
            Ok(abs)
        }
    }
}

/// Creates `out` and its missing ancestors, recording (and registering) each one created.
fn create_missing(out: &Path, id: u64, created: &mut Vec<PathBuf>) -> Result<(), OutputError> {
    let missing: Vec<&Path> = out.ancestors().take_while(|p| !p.exists()).collect();
    for p in missing.into_iter().rev() {
        let mut g = live();
        match fs::create_dir(p) {
            Ok(()) => {
                created.push(p.to_path_buf());
                g.entry(id)
                    .or_default()
                    .push(Trace::EmptyDir(p.to_path_buf()));
            }
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => {}
            Err(e) => return Err(io_err("create", p)(e)),
        }
    }
    Ok(())
}

/// Locks the folder at `out`, waiting for another run; `None` when the folder at that path is
/// no longer the one locked (the run that held it exchanged or removed it): try again.
fn lock_if_current(out: &Path, opts: &Options) -> Result<Option<File>, OutputError> {
    let f = match File::open(out) {
        Ok(f) => f,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(io_err("open", out)(e)),
    };
    match f.try_lock() {
        Ok(()) => {}
        Err(fs::TryLockError::WouldBlock) => {
            if let Some(w) = opts.on_wait {
                w(out);
            }
            f.lock().map_err(io_err("lock", out))?;
        }
        Err(fs::TryLockError::Error(e)) => return Err(io_err("lock", out)(e)),
    }
    let held = f.metadata().map_err(io_err("read", out))?;
    Ok(match fs::metadata(out) {
        Ok(now) if (now.dev(), now.ino()) == (held.dev(), held.ino()) => Some(f),
        _ => None,
    })
}

/// Removes the staging folders in `dir` whose names start with `prefix` and that no live run
/// holds (left by a run killed outright).
fn remove_stale(dir: &Path, prefix: &str) {
    for (name, m) in entries(dir).unwrap_or_default() {
        if !(m.is_dir() && name.starts_with(prefix) && name.ends_with(".tmp")) {
            continue;
        }
        let p = dir.join(&name);
        if let Ok(f) = File::open(&p) {
            if f.try_lock().is_ok() {
                let _ = fs::remove_dir_all(&p);
            }
        }
    }
}

/// The entries of a folder with their metadata (links not followed), by name.
fn entries(dir: &Path) -> Result<Vec<(String, fs::Metadata)>, OutputError> {
    let mut v = Vec::new();
    for e in fs::read_dir(dir).map_err(io_err("read", dir))? {
        let e = e.map_err(io_err("read", dir))?;
        if let Ok(m) = fs::symlink_metadata(e.path()) {
            v.push((e.file_name().to_string_lossy().into_owned(), m));
        }
    }
    v.sort_by(|a, b| a.0.cmp(&b.0));
    Ok(v)
}

/// Refuses owned paths that must not be replaced (see the module documentation), inside owned
/// folders too.
fn check_owned(out: &Path, owned: &Owned, opts: &Options) -> Result<(), OutputError> {
    for (name, m) in entries(out)? {
        if owned(&name) {
            check_path(&out.join(name), &m, opts)?;
        }
    }
    Ok(())
}

fn check_path(p: &Path, m: &fs::Metadata, opts: &Options) -> Result<(), OutputError> {
    use std::os::unix::fs::FileTypeExt;
    let t = m.file_type();
    if t.is_symlink() {
        return if opts.replace_symlinks {
            Ok(())
        } else {
            Err(OutputError::Symlink {
                path: p.to_path_buf(),
            })
        };
    }
    let what = if t.is_fifo() {
        "a FIFO"
    } else if t.is_char_device() {
        "a character device"
    } else if t.is_block_device() {
        "a block device"
    } else if t.is_socket() {
        "a socket"
    } else {
        ""
    };
    if !what.is_empty() {
        return Err(OutputError::NotRegular {
            path: p.to_path_buf(),
            what,
        });
    }
    if m.permissions().readonly() {
        return Err(OutputError::ReadOnly {
            path: p.to_path_buf(),
        });
    }
    if t.is_dir() {
        for (name, m) in entries(p)? {
            check_path(&p.join(name), &m, opts)?;
        }
    }
    Ok(())
}

/// Whether the folder can be exchanged: not a mount point, not the working directory, holding
/// no mount point among the entries it keeps.
fn exchange_possible(out: &Path, md: &fs::Metadata, owned: &Owned) -> bool {
    let cwd = std::env::current_dir()
        .and_then(fs::metadata)
        .is_ok_and(|c| (c.dev(), c.ino()) == (md.dev(), md.ino()));
    if cwd || sys::is_mount_point(out, md) {
        return false;
    }
    entries(out).is_ok_and(|es| {
        es.iter()
            .all(|(n, m)| owned(n) || !m.is_dir() || !sys::is_mount_point(&out.join(n), m))
    })
}

fn sync_dir(dir: &Path) {
    if let Ok(f) = File::open(dir) {
        let _ = f.sync_all();
    }
}

/// The system calls std does not offer.
mod sys {
    use std::fs;
    use std::io;
    use std::os::unix::fs::MetadataExt;
    use std::path::Path;

    #[cfg(target_os = "linux")]
    fn cstr(p: &Path) -> io::Result<std::ffi::CString> {
        use std::os::unix::ffi::OsStrExt;
        std::ffi::CString::new(p.as_os_str().as_bytes()).map_err(io::Error::other)
    }

    #[cfg(target_os = "linux")]
    fn renameat2(a: &Path, b: &Path, flags: libc::c_uint) -> io::Result<()> {
        let (a, b) = (cstr(a)?, cstr(b)?);
        // SAFETY: both are valid NUL-terminated paths that outlive the call, which only reads
        // them.
        let r = unsafe {
            libc::renameat2(
                libc::AT_FDCWD,
                a.as_ptr(),
                libc::AT_FDCWD,
                b.as_ptr(),
                flags,
            )
        };
        if r == 0 {
            Ok(())
        } else {
            Err(io::Error::last_os_error())
        }
    }

    /// Swaps two paths atomically.
    #[cfg(target_os = "linux")]
    pub fn exchange(a: &Path, b: &Path) -> io::Result<()> {
        renameat2(a, b, libc::RENAME_EXCHANGE)
    }

    #[cfg(not(target_os = "linux"))]
    pub fn exchange(_: &Path, _: &Path) -> io::Result<()> {
        Err(io::Error::from(io::ErrorKind::Unsupported))
    }

    /// Renames `a` to `b` unless `b` exists.
    #[cfg(target_os = "linux")]
    pub fn rename_noreplace(a: &Path, b: &Path) -> io::Result<()> {
        renameat2(a, b, libc::RENAME_NOREPLACE)
    }

    #[cfg(not(target_os = "linux"))]
    pub fn rename_noreplace(a: &Path, b: &Path) -> io::Result<()> {
        if fs::symlink_metadata(b).is_ok() {
            return Err(io::Error::from(io::ErrorKind::AlreadyExists));
        }
        fs::rename(a, b)
    }

    /// Whether an exchange failed because the filesystem (or kernel) has none.
    pub fn unsupported(e: &io::Error) -> bool {
        e.kind() == io::ErrorKind::Unsupported
            || matches!(
                e.raw_os_error(),
                Some(libc::EINVAL | libc::ENOSYS | libc::EOPNOTSUPP)
            )
    }

    /// Whether `dir` is a mount point: on another device than its parent, or (bind mounts of
    /// the same filesystem) marked a mount root by `statx`.
    pub fn is_mount_point(dir: &Path, md: &fs::Metadata) -> bool {
        let parent = dir.parent().and_then(|p| fs::metadata(p).ok());
        if parent.is_none_or(|p| p.dev() != md.dev()) {
            return true;
        }
        mount_root(dir).unwrap_or(false)
    }

    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    fn mount_root(dir: &Path) -> Option<bool> {
        let c = cstr(dir).ok()?;
        // SAFETY: statx is plain old data, for which all zeroes is a valid value.
        let mut buf: libc::statx = unsafe { std::mem::zeroed() };
        // SAFETY: `c` is a valid NUL-terminated path and `buf` a statx the kernel fills in.
        let r = unsafe {
            libc::statx(
                libc::AT_FDCWD,
                c.as_ptr(),
                libc::AT_SYMLINK_NOFOLLOW,
                0,
                &mut buf,
            )
        };
        let flag = libc::STATX_ATTR_MOUNT_ROOT as u64;
        (r == 0 && buf.stx_attributes_mask & flag != 0).then_some(buf.stx_attributes & flag != 0)
    }

    #[cfg(not(all(target_os = "linux", target_env = "gnu")))]
    fn mount_root(_: &Path) -> Option<bool> {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp(name: &str) -> crate::scratch::Scratch {
        crate::scratch::Scratch::new(&format!("outputs-{name}"))
    }

    fn owned() -> Owned {
        Box::new(|n| ["a.txt", "b.txt", "sub"].contains(&n))
    }

    fn names(dir: &Path) -> Vec<String> {
        entries(dir).unwrap().into_iter().map(|(n, _)| n).collect()
    }

    fn write_set(out: &Path, text: &str, files: &[&str]) -> Result<(), OutputError> {
        let tx = OutputDir::begin(out, owned(), &Options::default())?;
        for f in files {
            tx.write(f, |w| w.write_all(text.as_bytes()))?;
        }
        tx.commit()
    }

    #[test]
    fn a_new_set_replaces_the_old_and_keeps_what_is_not_ours() {
        let d = tmp("replace");
        let out = d.join("out");
        write_set(&out, "old", &["a.txt", "b.txt", "sub/c.txt"]).unwrap();
        fs::write(out.join("notes.txt"), "mine").unwrap();
        fs::create_dir(out.join("result")).unwrap();
        fs::write(out.join("result/model.json"), "{}").unwrap();
        let ino = fs::metadata(out.join("notes.txt")).unwrap().ino();
        write_set(&out, "new", &["a.txt", "sub/d.txt"]).unwrap();
        assert_eq!(names(&out), ["a.txt", "notes.txt", "result", "sub"]);
        assert_eq!(fs::read_to_string(out.join("a.txt")).unwrap(), "new");
        assert_eq!(
            names(&out.join("sub")),
            ["d.txt"],
            "owned folders are replaced whole"
        );
        assert_eq!(
            fs::metadata(out.join("notes.txt")).unwrap().ino(),
            ino,
            "the same file"
        );
        assert_eq!(
            fs::read_to_string(out.join("result/model.json")).unwrap(),
            "{}"
        );
        assert_eq!(names(&d), ["out"], "no staging folder left");
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn a_run_that_fails_leaves_no_trace() {
        let d = tmp("abort");
        let out = d.join("x/y/out");
        let tx = OutputDir::begin(&out, owned(), &Options::default()).unwrap();
        tx.write("a.txt", |w| w.write_all(b"new")).unwrap();
        let e = tx.write("b.txt", |w| {
            w.write_all(b"part")?;
            Err(io::Error::other("disk full"))
        });
        assert!(e.unwrap_err().to_string().ends_with("out/b.txt: disk full"));
        drop(tx);
        assert!(names(&d).is_empty(), "{:?}", names(&d));
        // Into an existing set: the old set stays.
        write_set(&out, "old", &["a.txt"]).unwrap();
        let tx = OutputDir::begin(&out, owned(), &Options::default()).unwrap();
        tx.write("a.txt", |w| w.write_all(b"new")).unwrap();
        drop(tx);
        assert_eq!(fs::read_to_string(out.join("a.txt")).unwrap(), "old");
        assert_eq!(names(&d.join("x/y")), ["out"]);
    }

    #[test]
    fn only_owned_paths_inside_the_folder_are_written() {
        let d = tmp("names");
        let tx = OutputDir::begin(&d.join("out"), owned(), &Options::default()).unwrap();
        for bad in ["../a.txt", "other.txt", "/etc/a.txt", ""] {
            assert!(
                matches!(tx.write(bad, |_| Ok(())), Err(OutputError::BadName { .. })),
                "{bad}"
            );
        }
    }

    #[test]
    fn what_is_not_a_writable_regular_file_is_refused() {
        let d = tmp("refuse");
        let out = d.join("out");
        fs::create_dir(&out).unwrap();
        std::os::unix::fs::symlink("/etc/hostname", out.join("a.txt")).unwrap();
        let e = write_set(&out, "new", &["a.txt"]).unwrap_err();
        assert!(matches!(e, OutputError::Symlink { .. }), "{e}");
        assert!(e.to_string().contains("out/a.txt: is a symbolic link"));
        let opts = Options {
            replace_symlinks: true,
            ..Options::default()
        };
        let tx = OutputDir::begin(&out, owned(), &opts).unwrap();
        tx.write("a.txt", |w| w.write_all(b"new")).unwrap();
        tx.commit().unwrap();
        assert!(fs::symlink_metadata(out.join("a.txt")).unwrap().is_file());
        let _listener = std::os::unix::net::UnixListener::bind(out.join("b.txt")).unwrap();
        let e = write_set(&out, "new", &["a.txt"]).unwrap_err();
        assert!(
            e.to_string()
                .contains("out/b.txt: is a socket, not a regular file"),
            "{e}"
        );
        fs::remove_file(out.join("b.txt")).unwrap();
        fs::write(out.join("b.txt"), "old").unwrap();
        fs::set_permissions(out.join("b.txt"), fs::Permissions::from_mode(0o444)).unwrap();
        let e = write_set(&out, "new", &["b.txt"]).unwrap_err();
        assert!(e.to_string().contains("out/b.txt: is read-only"), "{e}");
        assert_eq!(fs::read_to_string(out.join("b.txt")).unwrap(), "old");
        assert_eq!(names(&d), ["out"]);
    }

    #[test]
    fn a_second_run_waits_for_the_first() {
        static WAITED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);
        let d = tmp("wait");
        let out = d.join("out");
        let first = OutputDir::begin(&out, owned(), &Options::default()).unwrap();
        first.write("a.txt", |w| w.write_all(b"first")).unwrap();
        let o = out.clone();
        let second = std::thread::spawn(move || {
            let opts = Options {
                on_wait: Some(|_| WAITED.store(true, Ordering::SeqCst)),
                ..Options::default()
            };
            let tx = OutputDir::begin(&o, owned(), &opts).unwrap();
            let seen = fs::read_to_string(o.join("a.txt")).unwrap();
            tx.write("b.txt", |w| w.write_all(b"second")).unwrap();
            tx.commit().unwrap();
            seen
        });
        while !WAITED.load(Ordering::SeqCst) {
            std::thread::sleep(Duration::from_millis(5));
        }
        first.commit().unwrap();
        assert_eq!(
            second.join().unwrap(),
            "first",
            "the second began after the first's commit"
        );
        assert_eq!(names(&out), ["b.txt"]);
    }

    #[test]
    fn renames_replace_a_set_as_the_exchange_does() {
        let d = tmp("renames");
        let out = d.join("out");
        let set = |text: &str, files: &[&str]| {
            let tx = OutputDir::start(&out, owned(), &Options::default(), Some(Strategy::Renames))
                .unwrap();
            assert_eq!(tx.strategy, Strategy::Renames);
            for f in files {
                tx.write(f, |w| w.write_all(text.as_bytes())).unwrap();
            }
            tx.commit().unwrap();
        };
        set("old", &["a.txt", "b.txt", "sub/c.txt"]);
        fs::write(out.join("notes.txt"), "mine").unwrap();
        set("new", &["a.txt", "sub/d.txt"]);
        assert_eq!(names(&out), ["a.txt", "notes.txt", "sub"]);
        assert_eq!(fs::read_to_string(out.join("a.txt")).unwrap(), "new");
        assert_eq!(names(&out.join("sub")), ["d.txt"]);
        assert_eq!(names(&d), ["out"]);
    }

    #[test]
    fn single_files_are_renamed_into_place_beside_others() {
        let d = tmp("files");
        fs::write(d.join("other.txt"), "mine").unwrap();
        fs::create_dir(d.join("other")).unwrap();
        let tx =
            OutputDir::files(&d, &["m.ifc".into(), "m.glb".into()], &Options::default()).unwrap();
        tx.write("m.ifc", |w| w.write_all(b"ifc")).unwrap();
        tx.write("m.glb", |w| w.write_all(b"glb")).unwrap();
        tx.commit().unwrap();
        assert_eq!(names(&d), ["m.glb", "m.ifc", "other", "other.txt"]);
        assert!(OutputDir::files(&d, &["../x".into()], &Options::default()).is_err());
    }

    #[test]
    fn a_killed_runs_staging_folder_is_removed_by_the_next() {
        let d = tmp("stale");
        let out = d.join("out");
        write_set(&out, "old", &["a.txt"]).unwrap();
        fs::create_dir(d.join(".out.spacewise-999999-0.tmp")).unwrap();
        fs::write(d.join(".out.spacewise-999999-0.tmp/a.txt"), "half").unwrap();
        write_set(&out, "new", &["a.txt"]).unwrap();
        assert_eq!(names(&d), ["out"]);
    }
}
