//! The `spacewise` command line: one module per subcommand (its clap arguments and its `run`),
//! and the pieces they share: [`logging`] (the `-v` log), [`report`] (errors and exit codes),
//! [`input`] (reading clouds and models), [`output`] (writing files as one transaction),
//! [`signals`] (SIGINT and SIGTERM leave no trace), [`print`] (stdout and stderr without
//! panics) and [`preset`].

mod benchmark;
mod benchmark_ifc;
mod benchmark_real;
mod benchmark_storeys;
mod check;
mod config;
mod demo;
mod edit;
mod eval;
mod export;
mod import;
mod info;
mod input;
mod logging;
mod output;
mod preset;
mod print;
mod reconstruct;
mod report;
mod segment;
mod signals;
mod synth;
mod synth_ifc;

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};

#[derive(Parser)]
#[command(
    name = "spacewise",
    version,
    about = "Parametric building models (JSON, SVG, IFC) from space-wise segmented indoor point clouds"
)]
struct Cli {
    /// More log output (-v: stages and Table 3.4, -vv: debug).
    #[arg(short, long, action = clap::ArgAction::Count, global = true)]
    verbose: u8,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Generate the built-in sample building, reconstruct it and write every output.
    Demo(demo::DemoArgs),
    /// Reconstruct a parametric model from a segmented point cloud (an unlabelled one is
    /// segmented first).
    Reconstruct(Box<reconstruct::ReconstructArgs>),
    /// Find the classes and spaces of an unlabelled scan and write the labelled cloud.
    Segment(Box<segment::SegmentArgs>),
    /// Simulate a laser scan of a generated building, with its reference model.
    Synth(Box<synth::SynthArgs>),
    /// Score a model.json against a reference model.json (or a design's IFC).
    Eval(eval::EvalArgs),
    /// Generate buildings from easy to hard, reconstruct and score each: a Table 4.3.
    Benchmark(benchmark::BenchmarkArgs),
    /// Write a model.json again as IFC (and glTF), without the cloud.
    Export(export::ExportArgs),
    /// Read a design's IFC (IFC2x3, IFC4) as a model.json: storeys, spaces, walls, doors,
    /// windows, slabs and columns, and what could not be said, counted.
    Import(import::ImportArgs),
    /// Edit walls of a model.json (move, thickness, height, remove, split, align, regularise):
    /// the rooms, openings and junctions follow; every file written again.
    Edit(Box<edit::EditArgs>),
    /// Count, bound and histogram a cloud (the read-only baseline for timing).
    Info(info::InfoArgs),
    /// Print the configuration (every threshold, as TOML) of a preset.
    Config(config::ConfigArgs),
    /// Where a model is doubtful, without a reference: floor outside every room, rooms that
    /// overlap, slivers, exterior walls.
    Check(check::CheckArgs),
}

/// Runs the command line; returns the exit code.
pub fn run() -> i32 {
    // The matches are kept: `edit` applies its operations in the order they were given.
    let matches = Cli::command().get_matches();
    let cli = Cli::from_arg_matches(&matches).unwrap_or_else(|e| e.exit());
    signals::install();
    logging::init(cli.verbose);
    let verbose = cli.verbose > 0;
    let r = match &cli.command {
        Command::Demo(a) => demo::run(a, verbose),
        Command::Reconstruct(a) => reconstruct::run(a, verbose),
        Command::Segment(a) => segment::run(a),
        Command::Synth(a) => synth::run(a),
        Command::Eval(a) => eval::run(a),
        Command::Benchmark(a) => benchmark::run(a),
        Command::Export(a) => export::run(a),
        Command::Import(a) => import::run(a, verbose),
        Command::Edit(a) => match matches.subcommand_matches("edit") {
            Some(m) => edit::run(a, m),
            None => Err(anyhow::anyhow!("edit: no arguments")),
        },
        Command::Info(a) => info::run(a),
        Command::Config(a) => config::run(a),
        Command::Check(a) => check::run(a),
    };
    report::exit_code(r, verbose)
}
