//! Outputs that are whole or absent, under real faults (issue 15): a full disk (a small tmpfs
//! mounted here, and a file size limit), SIGTERM, SIGINT and SIGKILL while the writes are slowed
//! (`SPACEWISE_TEST_SLOW_WRITES`), and two runs into one folder at once. After each, `--out`
//! holds the old set or the new set of files, whole, with the files that spacewise did not
//! write beside them, and no staging folder is left.
//!
//! Mounting a tmpfs needs root; without it the disk-full test says so loudly and fails in CI.

mod scratch;
mod unchecked;
use scratch::Scratch;
use std::collections::BTreeMap;
use std::os::unix::process::ExitStatusExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::Instant;

const FILES: [&str; 5] = [
    "model.json",
    "plan.svg",
    "model.ifc",
    "model.glb",
    "report.html",
];

/// A file of a set as compared: `report.html` without its line of stage timings (the only part
/// of a run's files that differs between two runs on one input).
fn read_file(path: impl AsRef<Path>) -> Option<Vec<u8>> {
    let path = path.as_ref();
    let bytes = std::fs::read(path).ok()?;
    if !path.ends_with("report.html") {
        return Some(bytes);
    }
    let text = String::from_utf8_lossy(&bytes);
    let kept: Vec<&str> = text
        .lines()
        .filter(|l| !l.contains("id=\"sw-timings\""))
        .collect();
    Some(kept.join("\n").into_bytes())
}

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_spacewise"))
}

fn tmp(name: &str) -> Scratch {
    Scratch::new(&format!("faults-{name}"))
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).to_string()
}

fn ok(o: Output) -> Output {
    assert!(o.status.success(), "{}", text(&o.stderr));
    o
}

/// Two small buildings and their reconstructions' files, by building.
struct Sets {
    dir: PathBuf,
    /// The folder `dir` is, removed when the sets are dropped.
    _scratch: Option<Scratch>,
    files: BTreeMap<char, Vec<Vec<u8>>>,
}

impl Sets {
    fn new(name: &str) -> Sets {
        let scratch = tmp(name);
        let dir = scratch.to_path_buf();
        let mut files = BTreeMap::new();
        for (k, seed) in [('A', "11"), ('B', "12")] {
            let b = dir.join(format!("scan{k}"));
            ok(bin()
                .args([
                    "synth",
                    "--seed",
                    seed,
                    "--points",
                    "60000",
                    "--formats",
                    "ply",
                ])
                .arg("--out")
                .arg(&b)
                .output()
                .unwrap());
            let r = dir.join(format!("ref{k}"));
            ok(self_run(&dir, k, &r).output().unwrap());
            files.insert(
                k,
                FILES
                    .iter()
                    .map(|f| read_file(r.join(f)).unwrap())
                    .collect(),
            );
        }
        Sets {
            dir,
            _scratch: Some(scratch),
            files,
        }
    }

    /// The reconstruction of building `k` into `out`.
    fn run(&self, k: char, out: &Path) -> Command {
        self_run(&self.dir, k, out)
    }

    /// Which set the folder holds, read through one handle on the folder (so that a folder
    /// swapped meanwhile is read whole): `Some('A')`, `Some('B')`, `Some('-')` for none of the
    /// files; `None` when some files are missing (a folder being retired: read again).
    fn held(&self, out: &Path) -> Option<char> {
        let dir = std::fs::File::open(out).ok()?;
        let fd = std::os::fd::AsRawFd::as_raw_fd(&dir);
        let read: Vec<Option<Vec<u8>>> = FILES
            .iter()
            .map(|f| read_file(format!("/proc/self/fd/{fd}/{f}")))
            .collect();
        if read.iter().all(Option::is_none) {
            return Some('-');
        }
        let read: Vec<Vec<u8>> = read.into_iter().collect::<Option<_>>()?;
        let which: Vec<char> = self
            .files
            .iter()
            .filter(|(_, set)| **set == read)
            .map(|(k, _)| *k)
            .collect();
        match which[..] {
            [k] => Some(k),
            _ => panic!("{}: a mixed or partial set", out.display()),
        }
    }
}

fn self_run(dir: &Path, k: char, out: &Path) -> Command {
    let mut c = bin();
    c.arg("reconstruct")
        .arg("--cloud")
        .arg(dir.join(format!("scan{k}/cloud.ply")))
        .arg("--out")
        .arg(out);
    c
}

/// The folder's entries that are not spacewise's (by name), and what staging folders are left
/// beside it or in it.
fn others_and_leftovers(out: &Path) -> (Vec<String>, Vec<String>) {
    let names = |d: &Path| -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(d)
            .map(|r| {
                r.filter_map(|e| e.ok())
                    .map(|e| e.file_name().to_string_lossy().to_string())
                    .collect()
            })
            .unwrap_or_default();
        v.sort();
        v
    };
    let inside = names(out);
    let mut left: Vec<String> = names(out.parent().unwrap())
        .into_iter()
        .filter(|n| n.contains(".spacewise-"))
        .collect();
    left.extend(inside.iter().filter(|n| n.contains(".spacewise-")).cloned());
    let others = inside
        .into_iter()
        .filter(|n| !FILES.contains(&n.as_str()))
        .collect();
    (others, left)
}

/// Puts a file and a folder of the user's into `out`.
fn add_user_files(out: &Path) {
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    std::fs::create_dir_all(out.join("result")).unwrap();
    std::fs::write(out.join("result/model.json"), "{}").unwrap();
}

fn assert_user_files(out: &Path) {
    let (others, left) = others_and_leftovers(out);
    assert_eq!(others, ["notes.txt", "result"], "{}", out.display());
    assert!(left.is_empty(), "staging left: {left:?}");
    assert_eq!(
        std::fs::read_to_string(out.join("notes.txt")).unwrap(),
        "mine"
    );
    assert_eq!(
        std::fs::read_to_string(out.join("result/model.json")).unwrap(),
        "{}"
    );
}

/// A tmpfs of `kib` KiB mounted at `at` for as long as it lives.
struct Tmpfs(PathBuf);

impl Tmpfs {
    fn mount(at: &Path, kib: u64) -> Option<Tmpfs> {
        std::fs::create_dir_all(at).unwrap();
        let o = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={kib}k"), "tmpfs"])
            .arg(at)
            .output();
        match o {
            Ok(o) if o.status.success() => Some(Tmpfs(at.to_path_buf())),
            Ok(o) => {
                loud(&format!(
                    "mount -t tmpfs failed: {}",
                    text(&o.stderr).trim()
                ));
                None
            }
            Err(e) => {
                loud(&format!("mount could not be run: {e}"));
                None
            }
        }
    }
}

impl Drop for Tmpfs {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.0).status();
    }
}

/// Says loudly why a fault could not be set up; in CI that is a failure.
fn loud(why: &str) {
    unchecked::unchecked(
        "the disk-full test",
        &format!("{why} (it needs root to mount a tmpfs)"),
    );
}

/// The sizes (KiB) of the two sets of files, larger first.
fn set_sizes(sets: &Sets) -> (u64, u64) {
    let kib = |k: char| sets.files[&k].iter().map(|f| f.len() as u64).sum::<u64>() / 1024;
    let (a, b) = (kib('A'), kib('B'));
    (a.max(b), a.min(b))
}

#[test]
fn a_full_disk_leaves_the_old_set_or_nothing() {
    let sets = Sets::new("full");
    let (large, small) = set_sizes(&sets);
    // Too small for one set: the run fails, and leaves nothing.
    let mnt = sets.dir.join("small");
    let Some(_fs) = Tmpfs::mount(&mnt, small / 2) else {
        return;
    };
    let out = mnt.join("out");
    let o = sets.run('A', &out).output().unwrap();
    let e = text(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(
        e.contains("No space left on device") && e.contains("/out/"),
        "{e}"
    );
    assert!(!e.contains("panicked"), "{e}");
    assert_eq!(std::fs::read_dir(&mnt).unwrap().count(), 0, "no trace");
    // Room for one set and a half: the first run fits, the second cannot stage beside it.
    let mnt = sets.dir.join("one");
    let Some(_fs) = Tmpfs::mount(&mnt, large + small / 2) else {
        return;
    };
    let out = mnt.join("out");
    ok(sets.run('A', &out).output().unwrap());
    add_user_files(&out);
    let o = sets.run('B', &out).output().unwrap();
    let e = text(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(e.contains("No space left on device"), "{e}");
    assert_eq!(sets.held(&out), Some('A'));
    assert_user_files(&out);
    let entries: Vec<_> = std::fs::read_dir(&mnt).unwrap().collect();
    assert_eq!(entries.len(), 1, "only out/ on the disk");
    // The space the failed run took is free again: the same run fits once the old set goes.
    std::fs::remove_dir_all(&out).unwrap();
    ok(sets.run('B', &out).output().unwrap());
    assert_eq!(sets.held(&out), Some('B'));
}

#[test]
fn a_file_size_limit_leaves_the_old_set() {
    let sets = Sets::new("fsize");
    let out = sets.dir.join("out");
    ok(sets.run('A', &out).output().unwrap());
    add_user_files(&out);
    // plan.svg is the largest file; a limit below it makes that write fail (EFBIG: spacewise
    // catches SIGXFSZ, which would otherwise kill it). `ulimit -f` counts blocks of 512 bytes
    // (1024 in some shells): a quarter of the plan's size in 512-byte blocks is below it either
    // way.
    let svg = sets.files[&'B'][1].len() as u64;
    let mut c = Command::new("sh");
    c.arg("-c")
        .arg(format!("ulimit -f {}; exec \"$@\"", svg / 4 / 512))
        .arg("sh");
    let run = sets.run('B', &out);
    c.arg(run.get_program()).args(run.get_args());
    let o = c.output().unwrap();
    let e = text(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(
        e.contains("File too large") && e.contains("plan.svg"),
        "{e}"
    );
    assert_eq!(sets.held(&out), Some('A'));
    assert_user_files(&out);
}

/// Starts a slowed run of building `k` into `out`.
fn slowed(sets: &Sets, k: char, out: &Path, ms: u64) -> Child {
    sets.run(k, out)
        .env("SPACEWISE_TEST_SLOW_WRITES", ms.to_string())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

#[test]
fn signals_while_writing_leave_the_old_set_or_the_new() {
    let sets = Sets::new("signals");
    let out = sets.dir.join("out");
    ok(sets.run('A', &out).output().unwrap());
    add_user_files(&out);
    // A whole slowed run, to spread the signals over it.
    let t = Instant::now();
    ok(slowed(&sets, 'B', &out, 150).wait_with_output().unwrap());
    let whole = t.elapsed();
    let mut held = sets.held(&out).unwrap();
    assert_eq!(held, 'B');
    let mut ended = BTreeMap::new();
    let trials = 12;
    for k in 0..trials {
        let other = if held == 'A' { 'B' } else { 'A' };
        let (sig, name) = match k % 4 {
            3 => (libc::SIGINT, "SIGINT"),
            _ => (libc::SIGTERM, "SIGTERM"),
        };
        let child = slowed(&sets, other, &out, 150);
        std::thread::sleep(whole.mul_f64((k as f64 + 0.5) / trials as f64));
        // SAFETY: kill has no memory-safety preconditions; the pid is our child's.
        unsafe { libc::kill(child.id() as i32, sig) };
        let o = child.wait_with_output().unwrap();
        let interrupted = match o.status.signal() {
            Some(s) if s == sig => true,
            None if o.status.success() => false,
            _ => panic!("{name}: {:?} {}", o.status, text(&o.stderr)),
        };
        let now = sets.held(&out).expect("a whole set");
        assert!(now == held || now == other, "{name}");
        // A signal after the commit (while the report prints) ends a run whose set is in place.
        let outcome = match (interrupted, now == other) {
            (true, false) => "interrupted, old set kept",
            (true, true) => "interrupted after its commit",
            (false, true) => "finished",
            (false, false) => panic!("{name}: a finished run whose set is not in place"),
        };
        *ended.entry(outcome).or_insert(0) += 1;
        assert_user_files(&out);
        held = now;
    }
    let kept = ended.get("interrupted, old set kept").copied().unwrap_or(0);
    assert!(kept >= trials / 2, "{ended:?}");
    // SIGKILL cannot be caught: the staging folder stays until the next run removes it, and the
    // folder still holds a whole set.
    let other = if held == 'A' { 'B' } else { 'A' };
    let mut child = slowed(&sets, other, &out, 150);
    std::thread::sleep(whole / 3);
    child.kill().unwrap();
    child.wait().unwrap();
    assert_eq!(sets.held(&out), Some(held));
    ok(sets.run(other, &out).output().unwrap());
    assert_eq!(sets.held(&out), Some(other));
    assert_user_files(&out);
    eprintln!("signals: {ended:?} over {trials} trials, a whole run {whole:?}");
}

#[test]
fn two_runs_into_one_folder_never_mix() {
    let sets = Sets::new("concurrent");
    let out = sets.dir.join("out");
    ok(sets.run('A', &out).output().unwrap());
    add_user_files(&out);
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    // A reader that looks at the folder all the time, through one handle each look.
    let reader = {
        let (stop, out) = (stop.clone(), out.clone());
        let files = sets.files.clone();
        std::thread::spawn(move || {
            let sets = Sets {
                dir: PathBuf::new(),
                _scratch: None,
                files,
            };
            let (mut looks, mut retired) = (0, 0);
            while !stop.load(std::sync::atomic::Ordering::Relaxed) {
                match sets.held(&out) {
                    Some('-') => panic!("the folder was seen empty"),
                    Some(_) => looks += 1,
                    None => retired += 1,
                }
            }
            (looks, retired)
        })
    };
    let mut waited = 0;
    let mut last = BTreeMap::new();
    for trial in 0..20 {
        let a = slowed(&sets, 'A', &out, 10);
        let b = slowed(&sets, 'B', &out, 10);
        let (oa, ob) = (a.wait_with_output().unwrap(), b.wait_with_output().unwrap());
        for o in [&oa, &ob] {
            assert!(o.status.success(), "trial {trial}: {}", text(&o.stderr));
            waited += text(&o.stderr).contains("waiting for another run") as usize;
        }
        let now = sets.held(&out).expect("a whole set");
        *last.entry(now).or_insert(0) += 1;
        assert_user_files(&out);
    }
    stop.store(true, std::sync::atomic::Ordering::Relaxed);
    let (looks, retired) = reader.join().unwrap();
    assert!(
        waited >= 10,
        "the lock made the second run wait in {waited} of 20 trials"
    );
    assert!(looks > 100, "{looks} looks");
    eprintln!(
        "concurrent: 20 trials, last set {last:?}, a run waited in {waited}; reader: {looks} whole looks, {retired} at a retired folder"
    );
}

#[test]
fn what_is_not_a_writable_regular_file_is_refused() {
    let d = tmp("refuse");
    let model = d.join("m.json");
    std::fs::write(
        &model,
        r#"{"walls": [{"id": "W1", "axis": [[0, 0], [4, 0]], "thickness": 0.2, "height": 2.5}]}"#,
    )
    .unwrap();
    let export = |target: &Path, extra: &[&str]| {
        bin()
            .args(["export", "--model"])
            .arg(&model)
            .arg("--ifc")
            .arg(target)
            .args(extra)
            .output()
            .unwrap()
    };
    let refused = |o: Output, what: &str| {
        let e = text(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{e}");
        assert!(e.contains(what), "expected {what:?} in {e:?}");
    };
    // A device node of the test's own (a copy of /dev/null), so that a binary that does replace
    // devices destroys nothing of the machine's.
    let dev = d.join("device.ifc");
    let c = std::ffi::CString::new(dev.to_str().unwrap()).unwrap();
    // SAFETY: `c` is a valid NUL-terminated path.
    if unsafe { libc::mknod(c.as_ptr(), libc::S_IFCHR | 0o666, libc::makedev(1, 3)) } == 0 {
        refused(
            export(&dev, &[]),
            "device.ifc: is a character device, not a regular file",
        );
        let m = std::fs::symlink_metadata(&dev).unwrap();
        assert!(std::os::unix::fs::FileTypeExt::is_char_device(
            &m.file_type()
        ));
    } else {
        unchecked::unchecked(
            "the refusal of a device as output",
            "mknod failed (not root?)",
        );
    }
    let fifo = d.join("fifo.ifc");
    let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
    // SAFETY: `c` is a valid NUL-terminated path.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o644) }, 0);
    refused(
        export(&fifo, &[]),
        "fifo.ifc: is a FIFO, not a regular file",
    );
    let target = d.join("target.ifc");
    std::fs::write(&target, "mine").unwrap();
    let link = d.join("link.ifc");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    refused(export(&link, &[]), "link.ifc: is a symbolic link");
    ok(export(&link, &["--replace-symlinks"]));
    assert!(std::fs::symlink_metadata(&link).unwrap().is_file());
    assert_eq!(
        std::fs::read_to_string(&target).unwrap(),
        "mine",
        "the target is left alone"
    );
    let ro = d.join("ro.ifc");
    std::fs::write(&ro, "old").unwrap();
    std::fs::set_permissions(&ro, std::os::unix::fs::PermissionsExt::from_mode(0o444)).unwrap();
    refused(export(&ro, &[]), "ro.ifc: is read-only");
    assert_eq!(std::fs::read_to_string(&ro).unwrap(), "old");
    // In an output folder too, before anything is computed.
    let out = d.join("out");
    std::fs::create_dir(&out).unwrap();
    std::os::unix::fs::symlink(&target, out.join("model.ifc")).unwrap();
    let o = bin().args(["demo", "--out"]).arg(&out).output().unwrap();
    refused(o, "out/model.ifc: is a symbolic link");
    assert_eq!(std::fs::read_dir(&out).unwrap().count(), 1);
}
