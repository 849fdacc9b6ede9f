//! A short fuzz campaign in the test suite: the real binary on mutants of every format, each
//! run under 10 s and 4 GiB; no panic, abort, hang or non-finite output (issue 14). The long
//! campaign is run by hand (`spacewise-fuzz campaign`; the command is in BENCHMARKS.md, "Not
//! regenerated here").

use spacewise_fuzz::campaign::{self, Campaign};
use std::path::PathBuf;

#[test]
fn a_short_campaign_finds_no_crash() {
    let dir = std::env::temp_dir().join(format!("spacewise-fuzz-campaign-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let mut c = Campaign::new(
        PathBuf::from(env!("CARGO_BIN_EXE_spacewise")),
        dir.clone(),
        17 * 12,
    );
    c.first_seed = 1_000_000;
    let s = campaign::run(&c).expect("the campaign runs");
    println!("{}", s.table());
    assert_eq!(s.executions(), 17 * 12);
    assert_eq!(s.failures(), 0, "findings: {:?}\n{}", s.findings, s.table());
    assert!(
        s.total("ok") > 0 && s.total("error") > 0,
        "mutants both pass and fail"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// The long campaign's findings (hang-las-2267, hang-las-4222), rebuilt: a LAS whose records
/// slip by a few bytes (a token spliced into the point data) scatters its points; those left
/// within `sanitize.extent` kept the characteristics stage at its 40 M-cell cap for seconds,
/// past 10 s of wall time on the loaded machine (0.8 and 2 s of CPU time). Such files must run
/// within the campaign's limits.
#[test]
fn las_records_that_slip_run_within_the_limits() {
    let dir = std::env::temp_dir().join(format!("spacewise-fuzz-slip-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let c = Campaign::new(
        PathBuf::from(env!("CARGO_BIN_EXE_spacewise")),
        dir.clone(),
        0,
    );
    let seeds = campaign::make_seeds(&c.bin, &c.dir).expect("seeds");
    let las = std::fs::read(seeds.join("cloud.las")).unwrap();
    let data = u32::from_le_bytes(las[96..100].try_into().unwrap()) as usize;
    let work = dir.join("work");
    std::fs::create_dir_all(&work).unwrap();
    for (at, token) in [
        (4000, &b"1e-300"[..]),
        (9000, &b"1e6"[..]),
        (500, &b"nan"[..]),
    ] {
        let mut b = las.clone();
        let k = data + 24 * at + 7;
        b.splice(k..k, token.iter().copied());
        b.truncate(las.len());
        let f = work.join("slip.las");
        std::fs::write(&f, &b).unwrap();
        let out = work.join("out");
        let args: Vec<String> = [
            "reconstruct",
            "--cloud",
            f.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        let (class, stderr) = campaign::run_one(&c, &args, &work);
        assert!(
            class == "ok" || class == "error",
            "slip at {at}: {class}: {stderr}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
