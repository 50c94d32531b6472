use std::process::ExitCode;

use clap::{Args, ValueEnum};

use catcher::optim::benchmark::{run_benchmarks, BenchEntry, BenchmarkConfig};
use catcher::optim::ego::surrogate_optimizers;
use catcher::optim::mo_benchmark;

#[derive(Clone, Debug, ValueEnum)]
pub enum Suite {
    /// Every optimiser on Branin, Hartmann-6, Gramacy (constrained), Rosenbrock-2 and a 1-D
    /// problem, seeds 1-5, beside the peers' published results (shared/peers.md); then the
    /// multi-objective problems (ZDT1-3, BNH, 6-variable ZDT1) with hypervolume ratios.
    Optimisers,
}

#[derive(Args, Debug)]
pub struct BenchmarkArgs {
    /// Which suite.
    suite: Suite,
    /// Print one JSON array, one object per (problem, optimizer) (multi-objective entries add
    /// "budget" and "median_hv_ratio").
    #[arg(long)]
    json: bool,
    /// Skip the multi-objective part (about two minutes on 2 cores).
    #[arg(long)]
    single_only: bool,
    /// Skip the surrogate-based single-objective methods (EGO, SRBF, TR-RSM; minutes).
    #[arg(long)]
    no_surrogates: bool,
}

/// Peer of each surrogate method in shared/peers.md.
fn surrogate_peer(name: &str) -> Option<&'static str> {
    match name {
        "EGO" | "EGO (q = 4)" => Some("egobox Egor"),
        "TR-RSM" => Some("nlopt BOBYQA"),
        _ => None,
    }
}

pub fn run(a: BenchmarkArgs) -> Result<ExitCode, String> {
    match a.suite {
        Suite::Optimisers => {
            let mut cfg = BenchmarkConfig::default();
            if !a.no_surrogates {
                for (name, make) in surrogate_optimizers() {
                    let mut e = BenchEntry::new(&name, 200, make);
                    if let Some(p) = surrogate_peer(&name) {
                        e = e.with_peer(p);
                    }
                    cfg.optimizers.push(e);
                }
            }
            let rows = run_benchmarks(&cfg);
            let mo = if a.single_only {
                Vec::new()
            } else {
                mo_benchmark::run_mo_benchmarks(&[1, 2, 3, 4, 5])
            };
            if a.json {
                let mut all: Vec<serde_json::Value> =
                    rows.iter().map(|r| serde_json::to_value(r).expect("row serialises")).collect();
                all.extend(mo.iter().map(|r| r.to_benchmark_json()));
                super::print_json(&all)?;
            } else {
                print!("{}", cfg.format_table(&rows));
                if !mo.is_empty() {
                    println!();
                    print!("{}", mo_benchmark::format_table(&mo));
                }
            }
        }
    }
    Ok(ExitCode::SUCCESS)
}
