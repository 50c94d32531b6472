//! Subcommands of the `catcher` binary.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod drop;
mod report;
mod study;

/// catcher: design the catcher bearings of machines on active magnetic bearings.
///
/// A fast rotor-drop simulator with a quasi-static ball bearing model (the flywheel drop of
/// the catcher-bearing paper), and a design layer that wraps it as a black-box objective for
/// optimisers, parameter studies and Pareto trade studies. Machine files are TOML in SI units
/// (see studies/reference-machine.toml).
#[derive(Parser, Debug)]
#[command(name = "catcher", version, about, long_about)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Simulate one rotor drop and report the 15 performance indices.
    ///
    /// Without --json: a PI table on the terminal, and under --out (default
    /// reports/<case name>/) the time-history CSV and SVG plots like the paper's Figs. 9-22.
    /// With --json: one JSON object {indices, energy, solver} on stdout.
    Drop(drop::DropArgs),
    /// Run a parameter study: every case of a study file, in parallel, resumable.
    ///
    /// Writes DIR/indices.csv (one row per case: case, the varied keys, the 15 PIs,
    /// backward_whirl_rpm, energy_residual_percent, wall_seconds, status, machine_hash),
    /// DIR/study.toml (the resolved study) and DIR/run.json. Default DIR: reports/<study name>/.
    Study(study::StudyArgs),
    /// Write a report from results on disk (e.g. `report paper`).
    Report(report::ReportArgs),
}

/// Run a parsed command line.
pub fn run(cli: Cli) -> Result<ExitCode, String> {
    match cli.command {
        Command::Drop(a) => drop::run(a),
        Command::Study(a) => study::run(a),
        Command::Report(a) => report::run(a),
    }
}

/// Default output folder for a case.
pub fn default_out(name: &str) -> PathBuf {
    PathBuf::from("reports").join(name)
}
