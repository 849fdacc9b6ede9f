//! The simulator and the scorer never depend on what they check: neither `spacewise-synth`
//! nor `spacewise-eval`, by any kind of dependency of their own (tests included) and
//! transitively, reaches `spacewise-pipeline` or `spacewise-segment`. Read from the resolved
//! graph `cargo metadata` gives (as `cargo tree -p spacewise-synth` shows it).

use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;
use std::process::Command;

const CHECKED: [&str; 2] = ["spacewise-synth", "spacewise-eval"];
const FORBIDDEN: [&str; 2] = ["spacewise-pipeline", "spacewise-segment"];

/// Each package's name, and its dependencies: (name, whether only for dev).
fn graph() -> BTreeMap<String, Vec<(String, bool)>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    // The host's platform only: a build downloads only the crates its platform needs, so
    // offline metadata of every platform (Android's, Windows') fails on a fresh machine.
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let v = Command::new(rustc)
        .arg("-vV")
        .output()
        .expect("rustc -vV runs");
    let host = String::from_utf8_lossy(&v.stdout)
        .lines()
        .find_map(|l| l.strip_prefix("host: ").map(str::to_string))
        .expect("rustc -vV names its host");
    let o = Command::new(cargo)
        .args(["metadata", "--format-version", "1", "--offline"])
        .args(["--filter-platform", &host])
        .current_dir(&root)
        .output()
        .expect("cargo metadata runs");
    assert!(
        o.status.success(),
        "cargo metadata: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    let names: BTreeMap<&str, &str> = v["packages"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| (p["id"].as_str().unwrap(), p["name"].as_str().unwrap()))
        .collect();
    v["resolve"]["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| {
            let deps = n["deps"]
                .as_array()
                .unwrap()
                .iter()
                .map(|d| {
                    let dev = d["dep_kinds"]
                        .as_array()
                        .unwrap()
                        .iter()
                        .all(|k| k["kind"].as_str() == Some("dev"));
                    (names[d["pkg"].as_str().unwrap()].to_string(), dev)
                })
                .collect();
            (names[n["id"].as_str().unwrap()].to_string(), deps)
        })
        .collect()
}

#[test]
fn synth_and_eval_never_depend_on_the_reconstruction() {
    let g = graph();
    for root in CHECKED {
        // The crate's own dependencies of every kind, then theirs as they are built.
        let mut seen = BTreeSet::new();
        let mut todo: Vec<(String, Vec<String>)> = g[root]
            .iter()
            .map(|(d, _)| (d.clone(), vec![root.to_string(), d.clone()]))
            .collect();
        while let Some((p, path)) = todo.pop() {
            assert!(
                !FORBIDDEN.contains(&p.as_str()),
                "{root} depends on {p}: {}",
                path.join(" -> ")
            );
            if !seen.insert(p.clone()) {
                continue;
            }
            for (d, dev) in g.get(&p).into_iter().flatten() {
                if !dev {
                    let mut next = path.clone();
                    next.push(d.clone());
                    todo.push((d.clone(), next));
                }
            }
        }
        assert!(seen.contains("spacewise-model"), "{root}: {seen:?}");
    }
}
