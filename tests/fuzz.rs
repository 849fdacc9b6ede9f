//! A short fuzz campaign in the test suite: the real binary on mutants of every format, each
//! run under 10 s and 4 GiB; no panic, abort, hang or non-finite output (issue 14). The long
//! campaign is run by hand (`spacewise-fuzz campaign`) and recorded in BENCHMARKS.md.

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
