use std::process::ExitCode;

use clap::{Args, ValueEnum};

use catcher::optim::benchmark::{run_benchmarks, BenchmarkConfig};

#[derive(Clone, Debug, ValueEnum)]
pub enum Suite {
    /// Every optimiser on Branin, Hartmann-6, Gramacy (constrained) and Rosenbrock-2,
    /// seeds 1-5, beside the peers' published results (shared/peers.md).
    Optimisers,
}

#[derive(Args, Debug)]
pub struct BenchmarkArgs {
    /// Which suite.
    suite: Suite,
    /// Print one JSON array, one object per (problem, optimizer).
    #[arg(long)]
    json: bool,
}

pub fn run(a: BenchmarkArgs) -> Result<ExitCode, String> {
    match a.suite {
        Suite::Optimisers => {
            let cfg = BenchmarkConfig::default();
            let rows = run_benchmarks(&cfg);
            if a.json {
                super::print_json(&rows)?;
            } else {
                print!("{}", cfg.format_table(&rows));
            }
        }
    }
    Ok(ExitCode::SUCCESS)
}
