//! Issue 14 at the command line: inputs and settings that used to panic, hang or be refused.

use std::path::PathBuf;
use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_spacewise"))
        .args(args)
        .output()
        .expect("runs")
}

fn building(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("spacewise-robust-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    let o = run(&[
        "synth",
        "--seed",
        "4",
        "--points",
        "40000",
        "--formats",
        "txt",
        "--out",
        d.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    d
}

/// `--d1 0.05 --d2 0.01` was refused whatever the order: each assignment was validated alone.
#[test]
fn d1_and_d2_work_in_either_order() {
    let d = building("d1d2");
    let cloud = d.join("cloud.txt");
    for args in [
        ["--d1", "0.05", "--d2", "0.01"],
        ["--d2", "0.01", "--d1", "0.05"],
    ] {
        let out = d.join("out");
        let mut a = vec![
            "reconstruct",
            "--cloud",
            cloud.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ];
        a.extend_from_slice(&args);
        let o = run(&a);
        assert!(
            o.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    let o = run(&[
        "reconstruct",
        "--cloud",
        cloud.to_str().unwrap(),
        "--out",
        d.join("x").to_str().unwrap(),
        "--set",
        "placement.max_gap=1e300",
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr)
        .contains("placement.max_gap must be a number from 0 to 2, not 1e300"));
    let _ = std::fs::remove_dir_all(&d);
}

/// One wall point at 1e9 asked for 40 GB; now it is dropped with a counted warning.
#[test]
fn a_far_point_is_dropped_with_a_warning() {
    let d = building("far");
    let cloud = d.join("cloud.txt");
    let mut text = std::fs::read_to_string(&cloud).unwrap();
    text.push_str("1000000000 5 1.5 3 -1\n-5 1e20 1.5 1 -1\n");
    std::fs::write(&cloud, text).unwrap();
    let t = std::time::Instant::now();
    let o = run(&[
        "reconstruct",
        "--cloud",
        cloud.to_str().unwrap(),
        "--out",
        d.join("out").to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(t.elapsed().as_secs() < 10);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("semantic cloud: 2 points with a coordinate beyond"),
        "{stdout}"
    );
    let _ = std::fs::remove_dir_all(&d);
}
