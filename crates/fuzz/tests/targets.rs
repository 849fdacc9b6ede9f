//! A short in-process fuzz run in the test suite: every reader and parser on mutants of its
//! seed, none may panic (caught or not).

use spacewise_fuzz::{mutate::Mutator, targets};

#[test]
fn no_reader_or_parser_panics_on_mutants() {
    let panics = targets::PanicCounter::install();
    let dir = std::env::temp_dir().join(format!("spacewise-fuzz-targets-{}", std::process::id()));
    let seeds = targets::seeds(&dir);
    assert_eq!(seeds.len(), targets::TARGETS.len());
    let mut runs = 0;
    for (target, seed) in &seeds {
        assert!(
            matches!(targets::run(target, seed, &dir), targets::Outcome::Ok),
            "the {target} seed reads"
        );
        let mut m = Mutator::new(2024);
        for _ in 0..100 {
            let mutant = if *target == "e57" {
                m.e57_mutant(seed, 4 << 20)
            } else {
                m.mutant(seed, 4 << 20)
            };
            targets::run(target, &mutant, &dir);
            runs += 1;
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(
        panics.count(),
        0,
        "{} panics in {runs} runs (see stderr)",
        panics.count()
    );
}
