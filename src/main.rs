//! `spacewise`: a thin command line over the spacewise libraries.
//!
//! Every subcommand parses its arguments, calls a library and reports; the work happens in
//! `spacewise-cloud` (reading), `spacewise-pipeline` (reconstruction), `spacewise-export`
//! (writing), `spacewise-synth` (simulation) and `spacewise-eval` (scoring).

mod cli;

fn main() {
    let code = cli::run();
    std::process::exit(code);
}
