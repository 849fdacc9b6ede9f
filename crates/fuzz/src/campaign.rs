//! The campaign runner: the real `spacewise` binary on mutants, as subprocesses, each with a
//! time limit and an address-space cap (`ulimit -v`, so a runaway allocation fails as it would
//! on a user's machine), every outcome classified.
//!
//! The time limit is on CPU time (`ulimit -t`), so that a run on a shared, loaded machine is
//! not taken for a hang; six times as much wall-clock time backs it up (a run blocked without
//! using the CPU).
//!
//! | class | what it means |
//! |---|---|
//! | `panic` | exit 101: a Rust panic reached `main` |
//! | `abort` | killed by a signal: a failed allocation (abort), a stack overflow, ... |
//! | `hang` | past the CPU-time limit (killed by SIGXCPU), or still running at the wall-clock one |
//! | `nonfinite` | exit 0 with NaN, inf or `null` in an output file or in what it printed |
//! | `caught` | exit 1, but a decoder panicked on the way (caught at the reader's boundary) |
//! | `error` | exit 1 (or 2) with a message: what bad input should give |
//! | `ok` | exit 0, every output finite |
//!
//! Mutant `k` of format `f` is made by [`crate::mutate::Mutator`] from seed `k`, so a run is
//! reproducible and its findings (kept under `findings/` with the command and the error) can be
//! replayed one by one.

use crate::mutate::Mutator;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// What is fuzzed, and with which command (see [`command`]): every in-process target, and
/// `set` (`--set key=value` assignments).
pub fn formats() -> Vec<String> {
    crate::targets::TARGETS
        .iter()
        .chain(&["set"])
        .map(|s| s.to_string())
        .collect()
}

/// The outcome classes, in the order of the table.
pub const CLASSES: &[&str] = &[
    "panic",
    "abort",
    "hang",
    "nonfinite",
    "caught",
    "error",
    "ok",
];

/// A campaign's settings.
#[derive(Debug, Clone)]
pub struct Campaign {
    /// The `spacewise` binary.
    pub bin: PathBuf,
    /// Where the seeds are made ([`make_seeds`]), mutants run and findings kept.
    pub dir: PathBuf,
    pub mutants: usize,
    /// Formats fuzzed, in turn.
    pub formats: Vec<String>,
    pub jobs: usize,
    /// CPU time each run may take (six times as much wall-clock time backs it up).
    pub timeout: Duration,
    /// Address-space cap of each run, in KiB.
    pub memory_kib: u64,
    /// Mutants are at most this long.
    pub max_len: usize,
    /// Mutant `k` uses seed `first_seed + k`.
    pub first_seed: u64,
}

impl Campaign {
    /// 10 s, 4 GiB, files under 10 MB, both cores.
    pub fn new(bin: PathBuf, dir: PathBuf, mutants: usize) -> Campaign {
        Campaign {
            bin,
            dir,
            mutants,
            formats: formats(),
            jobs: 2,
            timeout: Duration::from_secs(10),
            memory_kib: 4 << 20,
            max_len: 10_000_000,
            first_seed: 1,
        }
    }
}

/// Counts per format and class, and the findings' files.
#[derive(Debug, Clone, Default)]
pub struct Summary {
    pub counts: BTreeMap<String, BTreeMap<String, usize>>,
    pub findings: Vec<PathBuf>,
    pub seconds: f64,
}

impl Summary {
    /// Runs of one class, over every format.
    pub fn total(&self, class: &str) -> usize {
        self.counts
            .values()
            .map(|c| c.get(class).copied().unwrap_or(0))
            .sum()
    }

    pub fn executions(&self) -> usize {
        self.counts.values().flat_map(|c| c.values()).sum()
    }

    /// Panics, aborts, hangs and non-finite outputs: what must be 0.
    pub fn failures(&self) -> usize {
        ["panic", "abort", "hang", "nonfinite"]
            .iter()
            .map(|c| self.total(c))
            .sum()
    }

    /// A Markdown table: one row per format, one column per class.
    pub fn table(&self) -> String {
        let mut s = String::from("| format | runs |");
        for c in CLASSES {
            s.push_str(&format!(" {c} |"));
        }
        s.push_str("\n|---|---:|");
        s.push_str(&"---:|".repeat(CLASSES.len()));
        s.push('\n');
        let mut rows: Vec<(&str, &BTreeMap<String, usize>)> =
            self.counts.iter().map(|(f, c)| (f.as_str(), c)).collect();
        let all: BTreeMap<String, usize> = CLASSES
            .iter()
            .map(|c| (c.to_string(), self.total(c)))
            .collect();
        rows.push(("**all**", &all));
        for (f, c) in rows {
            let n: usize = c.values().sum();
            s.push_str(&format!("| {f} | {n} |"));
            for k in CLASSES {
                s.push_str(&format!(" {} |", c.get(*k).copied().unwrap_or(0)));
            }
            s.push('\n');
        }
        s
    }
}

fn run_ok(c: &mut Command) -> Result<(), String> {
    let o = c.output().map_err(|e| format!("cannot run {c:?}: {e}"))?;
    if o.status.success() {
        Ok(())
    } else {
        Err(format!(
            "{c:?} failed: {}",
            String::from_utf8_lossy(&o.stderr)
        ))
    }
}

/// Makes the seeds under `dir/seeds`: a small building from `spacewise synth` in every format,
/// and the files derived from it (ASCII PLY and PCD, compressed PCD, JSON adjacency, the
/// model reconstructed from it, the configuration).
pub fn make_seeds(bin: &Path, dir: &Path) -> Result<PathBuf, String> {
    let seeds = dir.join("seeds");
    if seeds.join("done").exists() {
        return Ok(seeds);
    }
    let s = seeds.to_string_lossy().to_string();
    run_ok(Command::new(bin).args(["synth", "--seed", "5", "--points", "20000", "--out", &s]))?;
    let out = seeds.join("result").to_string_lossy().to_string();
    run_ok(Command::new(bin).args([
        "reconstruct",
        "--cloud",
        &format!("{s}/cloud.ply"),
        "--out",
        &out,
    ]))?;
    let mut cloud = spacewise_cloud::PointCloud::default();
    spacewise_cloud::read_path(
        &seeds.join("cloud.ply"),
        &spacewise_cloud::ReadOptions::new(spacewise_cloud::Role::Combined),
        &spacewise_cloud::ClassMap::thesis(),
        &mut cloud,
    )
    .map_err(|e| e.to_string())?;
    let adj = spacewise_cloud::adjacency::read_path(&seeds.join("adjacency.csv"))
        .map_err(|e| e.to_string())?;
    let write = |name: &str, bytes: Vec<u8>| {
        std::fs::write(seeds.join(name), bytes).map_err(|e| format!("{name}: {e}"))
    };
    write("ascii.ply", crate::targets::ply_ascii(&cloud))?;
    write("ascii.pcd", crate::targets::pcd_ascii(&cloud))?;
    write("lzf.pcd", crate::targets::pcd_compressed(&cloud))?;
    write(
        "adjacency.json",
        serde_json::to_vec(&adj.label_pairs()).map_err(|e| e.to_string())?,
    )?;
    std::fs::copy(seeds.join("result/model.json"), seeds.join("model.json"))
        .map_err(|e| format!("model.json: {e}"))?;
    write(
        "config.toml",
        spacewise_pipeline::Config::default().to_toml().into_bytes(),
    )?;
    write("done", Vec::new())?;
    Ok(seeds)
}

/// The seed file a format mutates, and the extension its mutant is written with.
fn seed_of(format: &str) -> (&'static str, &'static str) {
    match format {
        "txt" => ("cloud.txt", "txt"),
        "semantic" => ("semantic.txt", "txt"),
        "spaces" => ("spaces.txt", "txt"),
        "adjacency-csv" => ("adjacency.csv", "csv"),
        "adjacency-json" => ("adjacency.json", "json"),
        "ply" => ("cloud.ply", "ply"),
        "ply-ascii" => ("ascii.ply", "ply"),
        "las" => ("cloud.las", "las"),
        "laz" => ("cloud.laz", "laz"),
        "pcd" => ("cloud.pcd", "pcd"),
        "pcd-ascii" => ("ascii.pcd", "pcd"),
        "pcd-lzf" => ("lzf.pcd", "pcd"),
        "e57" => ("cloud.e57", "e57"),
        "s3dis" => ("s3dis/Area_1", "txt"),
        "model" => ("model.json", "json"),
        _ => ("config.toml", "toml"),
    }
}

/// The keys `set` mutants assign.
const KEYS: &[&str] = &[
    "placement.d1",
    "placement.d2",
    "placement.max_gap",
    "placement.reliability",
    "adjust.snap_range",
    "adjust.min_support",
    "merge.edge_tolerance",
    "merge.min_overlap",
    "merge.max_join_gap",
    "refine.cell",
    "refine.min_notch",
    "walls.interior_min",
    "walls.interior_max",
    "walls.thickness_step",
    "walls.height_min",
    "walls.height_step",
    "walls.exterior_thickness",
    "characteristics.wall_cell",
    "characteristics.leak_cell",
    "characteristics.min_points",
    "characteristics.extent_trim",
    "orientation.angle_deg",
    "orientation.auto",
    "prepare.max_wall_points",
    "sanitize.extent",
    "sanitize.max_coordinate",
];

/// Writes mutant `k` of `format` into `work` and returns the command's arguments.
pub fn command(format: &str, k: u64, seeds: &Path, work: &Path, max_len: usize) -> Vec<String> {
    let mut m = Mutator::new(k.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ 0x5eed);
    let s = |f: &str| seeds.join(f).to_string_lossy().to_string();
    let out = work.join("out").to_string_lossy().to_string();
    let (seed, ext) = seed_of(format);
    let mutant = work.join(format!("mutant.{ext}"));
    let mpath = mutant.to_string_lossy().to_string();
    let mutate = |m: &mut Mutator, from: &Path, to: &Path| {
        let b = std::fs::read(from).unwrap_or_default();
        let bytes = if format == "e57" {
            m.e57_mutant(&b, max_len)
        } else {
            m.mutant(&b, max_len)
        };
        let _ = std::fs::write(to, bytes);
    };
    let args: Vec<String> = match format {
        "set" => {
            let key = KEYS[(k as usize) % KEYS.len()];
            let v = crate::mutate::TOKENS[(k as usize / KEYS.len()) % crate::mutate::TOKENS.len()];
            let _ = std::fs::write(&mutant, format!("{key}={v}\n"));
            vec![
                "reconstruct".into(),
                "--cloud".into(),
                s("cloud.ply"),
                "--set".into(),
                format!("{key}={v}"),
                "--out".into(),
                out,
            ]
        }
        "s3dis" => {
            let area = work.join("Area_1");
            let _ = std::fs::remove_dir_all(&area);
            copy_dir(&seeds.join(seed), &area);
            let files = annotation_files(&area);
            if !files.is_empty() {
                let f = &files[(k as usize) % files.len()];
                mutate(&mut m, f, f);
                if k.is_multiple_of(7) {
                    let _ = std::fs::rename(f, f.with_extension("TXT"));
                }
            }
            vec![
                "reconstruct".into(),
                "--cloud".into(),
                area.to_string_lossy().to_string(),
                "--out".into(),
                out,
            ]
        }
        _ => {
            mutate(&mut m, &seeds.join(seed), &mutant);
            match format {
                "semantic" => vec![
                    "reconstruct".into(),
                    "--semantic".into(),
                    mpath,
                    "--spaces".into(),
                    s("spaces.txt"),
                    "--adjacency".into(),
                    s("adjacency.csv"),
                    "--out".into(),
                    out,
                ],
                "spaces" => vec![
                    "reconstruct".into(),
                    "--semantic".into(),
                    s("semantic.txt"),
                    "--spaces".into(),
                    mpath,
                    "--adjacency".into(),
                    s("adjacency.csv"),
                    "--out".into(),
                    out,
                ],
                "adjacency-csv" | "adjacency-json" => vec![
                    "reconstruct".into(),
                    "--semantic".into(),
                    s("semantic.txt"),
                    "--spaces".into(),
                    s("spaces.txt"),
                    "--adjacency".into(),
                    mpath,
                    "--out".into(),
                    out,
                ],
                "model" if k.is_multiple_of(2) => vec![
                    "eval".into(),
                    "--reference".into(),
                    s("reference.json"),
                    "--model".into(),
                    mpath,
                ],
                "model" => vec![
                    "export".into(),
                    "--model".into(),
                    mpath,
                    "--ifc".into(),
                    format!("{out}/model.ifc"),
                    "--glb".into(),
                    format!("{out}/model.glb"),
                ],
                "config" => vec![
                    "reconstruct".into(),
                    "--cloud".into(),
                    s("cloud.ply"),
                    "--config".into(),
                    mpath,
                    "--out".into(),
                    out,
                ],
                _ if k.is_multiple_of(5) => vec!["info".into(), mpath],
                _ => vec![
                    "reconstruct".into(),
                    "--cloud".into(),
                    mpath,
                    "--out".into(),
                    out,
                ],
            }
        }
    };
    args
}

fn copy_dir(from: &Path, to: &Path) {
    let _ = std::fs::create_dir_all(to);
    if let Ok(d) = std::fs::read_dir(from) {
        for e in d.flatten() {
            let p = e.path();
            let q = to.join(e.file_name());
            if p.is_dir() {
                copy_dir(&p, &q);
            } else {
                let _ = std::fs::copy(&p, &q);
            }
        }
    }
}

fn annotation_files(area: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    if let Ok(d) = std::fs::read_dir(area) {
        for room in d.flatten() {
            if let Ok(a) = std::fs::read_dir(room.path().join("Annotations")) {
                out.extend(a.flatten().map(|e| e.path()));
            }
        }
    }
    out.sort();
    out
}

/// Whether `text` holds a non-finite number outside quoted strings (IFC, SVG and JSON keep
/// labels, which may say `inf`, in quotes or between tags).
pub fn has_nonfinite(text: &str, quote: char) -> bool {
    let mut inside = false;
    let mut plain = String::with_capacity(text.len());
    for ch in text.chars() {
        if ch == quote {
            inside = !inside;
            plain.push(' ');
        } else if !inside {
            plain.push(ch);
        }
    }
    plain
        .split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .any(|t| matches!(t, "NaN" | "nan" | "inf" | "Infinity" | "null"))
}

/// Non-finite values in the outputs of a run: model.json, plan.svg (tags only), model.ifc
/// (outside strings), model.glb (its JSON chunk and its binary floats), and the numbers it
/// printed: all of `eval`'s, the bounds of `info` (whose other lines are labels, which may
/// read `inf`).
pub fn nonfinite_outputs(out: &Path, command: &str, stdout: &str) -> Vec<String> {
    let mut bad = Vec::new();
    let read = |f: &str| std::fs::read(out.join(f)).ok();
    if let Some(b) = read("model.json") {
        if has_nonfinite(&String::from_utf8_lossy(&b), '"') {
            bad.push("model.json".into());
        }
    }
    if let Some(b) = read("plan.svg") {
        let t = String::from_utf8_lossy(&b);
        let tags: String = t
            .split('<')
            .map(|p| p.split('>').next().unwrap_or(""))
            .collect::<Vec<_>>()
            .join(" ");
        if has_nonfinite(&tags, '"') {
            bad.push("plan.svg".into());
        }
    }
    if let Some(b) = read("model.ifc") {
        if has_nonfinite(&String::from_utf8_lossy(&b), '\'') {
            bad.push("model.ifc".into());
        }
    }
    if let Some(b) = read("model.glb") {
        if glb_nonfinite(&b) {
            bad.push("model.glb".into());
        }
    }
    let printed: String = match command {
        "eval" => stdout.to_string(),
        "info" => stdout
            .lines()
            .filter(|l| l.trim_start().starts_with("bounds"))
            .collect::<Vec<_>>()
            .join("\n"),
        _ => String::new(),
    };
    if has_nonfinite(&printed, '"') {
        bad.push("stdout".into());
    }
    bad
}

fn glb_nonfinite(b: &[u8]) -> bool {
    let u32_at = |k: usize| {
        b.get(k..k + 4)
            .map(|s| u32::from_le_bytes([s[0], s[1], s[2], s[3]]))
    };
    let Some(json_len) = u32_at(12) else {
        return false;
    };
    let json_end = 20 + json_len as usize;
    let Some(json) = b.get(20..json_end) else {
        return true;
    };
    if has_nonfinite(&String::from_utf8_lossy(json), '"') {
        return true;
    }
    b.get(json_end + 8..)
        .unwrap_or(&[])
        .chunks_exact(4)
        .any(|c| !f32::from_le_bytes([c[0], c[1], c[2], c[3]]).is_finite())
}

/// Runs one command under the caps; returns its class and what it printed on stderr.
pub fn run_one(c: &Campaign, args: &[String], work: &Path) -> (String, String) {
    let out = work.join("out");
    let _ = std::fs::remove_dir_all(&out);
    let (so, se) = (work.join("stdout"), work.join("stderr"));
    let (Ok(fo), Ok(fe)) = (std::fs::File::create(&so), std::fs::File::create(&se)) else {
        return ("error".into(), "cannot create the output files".into());
    };
    let mut cmd = Command::new("sh");
    cmd.arg("-c")
        .arg(format!(
            "ulimit -v {} && ulimit -t {} && exec \"$0\" \"$@\"",
            c.memory_kib,
            c.timeout.as_secs().max(1)
        ))
        .arg(&c.bin)
        .args(args)
        .stdin(std::process::Stdio::null())
        .stdout(fo)
        .stderr(fe);
    let mut child = match cmd.spawn() {
        Ok(ch) => ch,
        Err(e) => return ("error".into(), format!("cannot spawn: {e}")),
    };
    let start = Instant::now();
    let status = loop {
        match child.try_wait() {
            Ok(Some(s)) => break Some(s),
            Ok(None) if start.elapsed() > c.timeout * 6 => {
                let _ = child.kill();
                let _ = child.wait();
                break None;
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(5)),
            Err(_) => break None,
        }
    };
    let stderr = std::fs::read_to_string(&se).unwrap_or_default();
    let stdout = std::fs::read_to_string(&so).unwrap_or_default();
    use std::os::unix::process::ExitStatusExt;
    let class = match status {
        None => "hang",
        Some(s) if s.signal() == Some(24) => "hang",
        Some(s) if s.signal().is_some() => "abort",
        Some(s) => match s.code() {
            Some(0)
                if !nonfinite_outputs(&out, args.first().map_or("", String::as_str), &stdout)
                    .is_empty() =>
            {
                "nonfinite"
            }
            Some(0) => "ok",
            Some(101) => "panic",
            Some(_) if stderr.contains("panicked at") || stderr.contains("decoder failed") => {
                "caught"
            }
            Some(_) => "error",
            None => "abort",
        },
    };
    (class.to_string(), stderr)
}

/// Runs the campaign: `c.mutants` mutants, the formats in turn.
pub fn run(c: &Campaign) -> Result<Summary, String> {
    let start = Instant::now();
    let seeds = make_seeds(&c.bin, &c.dir)?;
    let findings = c.dir.join("findings");
    std::fs::create_dir_all(&findings).map_err(|e| e.to_string())?;
    let next = AtomicUsize::new(0);
    let summary = Mutex::new(Summary::default());
    std::thread::scope(|scope| {
        for j in 0..c.jobs.max(1) {
            let (next, summary, seeds, findings) = (&next, &summary, &seeds, &findings);
            scope.spawn(move || {
                let work = c.dir.join(format!("work/{j}"));
                let _ = std::fs::create_dir_all(&work);
                loop {
                    let i = next.fetch_add(1, Ordering::SeqCst);
                    if i >= c.mutants {
                        break;
                    }
                    let format = &c.formats[i % c.formats.len()];
                    let k = c.first_seed + i as u64;
                    let args = command(format, k, seeds, &work, c.max_len);
                    let (class, stderr) = run_one(c, &args, &work);
                    let mut s = summary.lock().unwrap_or_else(|e| e.into_inner());
                    if (s.executions() + 1).is_multiple_of(1000) {
                        eprintln!(
                            "{} of {} mutants run, {} failures",
                            s.executions() + 1,
                            c.mutants,
                            s.failures()
                        );
                    }
                    *s.counts
                        .entry(format.clone())
                        .or_default()
                        .entry(class.clone())
                        .or_insert(0) += 1;
                    if matches!(
                        class.as_str(),
                        "panic" | "abort" | "hang" | "nonfinite" | "caught"
                    ) {
                        let name = format!("{class}-{format}-{k}");
                        let (_, ext) = seed_of(format);
                        let _ = std::fs::copy(
                            work.join(format!("mutant.{ext}")),
                            findings.join(format!("{name}.{ext}")),
                        );
                        let note = format!(
                            "spacewise {}\n\n{}\n",
                            args.join(" "),
                            stderr
                                .chars()
                                .rev()
                                .take(4000)
                                .collect::<String>()
                                .chars()
                                .rev()
                                .collect::<String>()
                        );
                        let _ = std::fs::write(findings.join(format!("{name}.log")), note);
                        s.findings.push(findings.join(name));
                    }
                }
            });
        }
    });
    let mut s = summary.into_inner().unwrap_or_else(|e| e.into_inner());
    s.seconds = start.elapsed().as_secs_f64();
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nonfinite_values_are_found_outside_strings_only() {
        assert!(has_nonfinite("{\"x\": null}", '"'));
        assert!(has_nonfinite("#5=IFCCARTESIANPOINT((inf,0.));", '\''));
        assert!(!has_nonfinite("#5=IFCSPACE('inf room',$);", '\''));
        assert!(!has_nonfinite("{\"label\": \"NaN\"}", '"'));
        assert!(!has_nonfinite("information, infinite", '"'));
    }

    /// The long campaign's two false findings (nonfinite-txt-8195, -10660): `info` printing a
    /// space labelled `inf` and `-inf`.
    #[test]
    fn labels_that_read_inf_are_not_numbers() {
        let dir = std::env::temp_dir().join("spacewise-fuzz-no-outputs");
        let info = "t.txt: 3 points read in 0.01 s\n  bounds x 0.000 .. 1.000  y 0.000 .. 1.000  z 0.000 .. 1.000\n  spaces: 2\n    inf          1\n    -inf         1\n";
        assert!(nonfinite_outputs(&dir, "info", info).is_empty());
        assert!(!nonfinite_outputs(&dir, "info", &info.replace("1.000  z", "inf  z")).is_empty());
        assert!(!nonfinite_outputs(&dir, "eval", "mean |d length|     NaN m\n").is_empty());
    }
}
