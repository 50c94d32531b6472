use std::process::ExitCode;

use clap::Args;

use catcher::drop::{simulate, RunOptions};
use catcher::machine::{Machine, Overrides};

#[derive(Args, Debug)]
pub struct BenchArgs {
    /// Repeats of the 1-second drop (the median is printed).
    #[arg(long, default_value_t = 5)]
    repeats: usize,
    /// Case file of the drop benchmark.
    #[arg(long, default_value = "studies/paper/case-I-2.toml")]
    case: std::path::PathBuf,
}

/// CPU time of this process (user + system), s, from /proc/self/stat (Linux; clock ticks
/// of 1/100 s, the kernel's USER_HZ on every mainstream architecture). `None` elsewhere.
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the command name (which is in parentheses and may hold spaces).
    let rest = stat.rsplit_once(')')?.1;
    let f: Vec<&str> = rest.split_whitespace().collect();
    let utime: f64 = f.get(11)?.parse().ok()?;
    let stime: f64 = f.get(12)?.parse().ok()?;
    Some((utime + stime) / 100.0)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

pub fn run(a: BenchArgs) -> Result<ExitCode, String> {
    println!("catcher bench (medians; this machine is shared and noisy)");
    let b = catcher::bearing::bench::bench();
    println!(
        "bearing: default table (3 preloads x 9 speeds) {:.3} ms (target < 20 ms); stiffness table build {:.3} ms (target < 5 ms)",
        b.table_s * 1e3,
        b.stiffness_table_s * 1e3
    );
    let k = catcher::surrogate::kriging::bench();
    println!(
        "kriging: at 200 points in 6 dimensions, one cold fit (5 likelihood starts) {:.2} s, a warm-started refit {:.3} s",
        k.cold_s, k.warm_s
    );
    let m = Machine::load(&a.case, &Overrides::none()).map_err(|e| e.to_string())?;
    let mut walls = Vec::new();
    let mut cpus = Vec::new();
    let mut last = None;
    for _ in 0..a.repeats.max(1) {
        let c0 = cpu_seconds();
        let r = simulate(&m, &RunOptions::default());
        if let (Some(a), Some(b)) = (c0, cpu_seconds()) {
            cpus.push(b - a);
        }
        if !r.completed() {
            return Err(format!("benchmark drop failed: {:?}", r.status));
        }
        walls.push(r.solver.wall_seconds);
        last = Some(r);
    }
    let r = last.expect("at least one run");
    let w = median(walls.clone());
    let sim = r.solver.simulated_seconds;
    println!(
        "drop {} ({} s simulated, {} runs): median {:.3} s wall per simulated second (must < 0.3, aim 0.1); min {:.3}, max {:.3}",
        m.name,
        sim,
        walls.len(),
        w / sim,
        walls.iter().cloned().fold(f64::INFINITY, f64::min) / sim,
        walls.iter().cloned().fold(0.0, f64::max) / sim
    );
    if !cpus.is_empty() {
        println!(
            "     CPU time (load-independent, 10 ms resolution): median {:.3} s per simulated second",
            median(cpus) / sim
        );
    }
    println!(
        "     {} steps, {} rejected, {} RHS evaluations, {:.0} ns per RHS evaluation (incl. integrator), energy residual {:.2e} %",
        r.solver.steps,
        r.solver.rejected_steps,
        r.solver.rhs_evaluations,
        w / r.solver.rhs_evaluations as f64 * 1e9,
        r.energy.residual_percent
    );
    Ok(ExitCode::SUCCESS)
}
