//! `spacewise-fuzz`: the in-process targets (`targets`) and the subprocess campaign
//! (`campaign`); see the crate's documentation.

use spacewise_fuzz::{campaign, mutate::Mutator, targets};
use std::path::PathBuf;

fn arg(args: &[String], name: &str) -> Option<String> {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1).cloned())
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let num = |n: &str, d: usize| arg(&args, n).and_then(|v| v.parse().ok()).unwrap_or(d);
    let dir = PathBuf::from(arg(&args, "--dir").unwrap_or_else(|| "out/fuzz".into()));
    match args.first().map(String::as_str) {
        Some("targets") => {
            let panics = targets::PanicCounter::install();
            let n = num("--iterations", 1000);
            let work = dir.join("targets");
            let mut runs = 0;
            for (target, seed) in targets::seeds(&work) {
                let mut m = Mutator::new(num("--seed", 1) as u64);
                for _ in 0..n {
                    let mutant = if target == "e57" {
                        m.e57_mutant(&seed, 4 << 20)
                    } else {
                        m.mutant(&seed, 4 << 20)
                    };
                    targets::run(target, &mutant, &work);
                    runs += 1;
                }
                println!("{target}: {n} mutants, panics so far {}", panics.count());
            }
            println!("{runs} runs, {} panics", panics.count());
            std::process::exit(if panics.count() == 0 { 0 } else { 1 });
        }
        Some("campaign") => {
            let bin = PathBuf::from(
                arg(&args, "--bin").unwrap_or_else(|| "target/release/spacewise".into()),
            );
            let mut c = campaign::Campaign::new(bin, dir, num("--mutants", 1000));
            c.jobs = num("--jobs", 2);
            c.first_seed = num("--seed", 1) as u64;
            if let Some(f) = arg(&args, "--formats") {
                c.formats = f.split(',').map(str::to_string).collect();
            }
            match campaign::run(&c) {
                Ok(s) => {
                    print!("{}", s.table());
                    println!(
                        "{} executions in {:.0} s; panics, aborts, hangs, non-finite outputs: {}",
                        s.executions(),
                        s.seconds,
                        s.failures()
                    );
                    for f in &s.findings {
                        println!("finding: {}", f.display());
                    }
                    std::process::exit(if s.failures() == 0 { 0 } else { 1 });
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    std::process::exit(1);
                }
            }
        }
        _ => {
            eprintln!("usage: spacewise-fuzz targets [--iterations N] [--seed S] [--dir D]\n       spacewise-fuzz campaign [--bin PATH] [--mutants N] [--jobs J] [--seed S] [--formats a,b] [--dir D]");
            std::process::exit(2);
        }
    }
}
