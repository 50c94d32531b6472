use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use catcher::design::pareto::{front_json, ParetoStudy};

#[derive(Args, Debug)]
#[command(after_help = catcher::optim::catalogue::help(true))]
pub struct ParetoArgs {
    /// Pareto study file (TOML), e.g. studies/drop-pareto.toml.
    study: PathBuf,
    /// Output folder (default reports/<study name>/); rerunning into the same folder resumes.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print the front as a JSON array of {eval, x, objectives, constraints} on stdout.
    #[arg(long)]
    json: bool,
    /// Where the drops run: local (this machine) or slurm (each optimiser batch of q designs
    /// times the scenarios as one array job; the file's [executor] table, else its
    /// defaults). Default: the study file's, else local.
    #[arg(long, value_enum)]
    executor: Option<super::study::ExecutorArg>,
}

pub fn run(a: ParetoArgs) -> Result<ExitCode, String> {
    let mut study = ParetoStudy::load(&a.study)?;
    study.spec.executor =
        study.spec.executor.clone().with_override(a.executor.map(super::study::ExecutorArg::kind));
    let out = a.out.clone().unwrap_or_else(|| super::default_out(&study.spec.name));
    let bar = super::progress::Bar::new(study.spec.budget, "designs", a.json);
    let (study, o) = study.run(&out, bar.callback())?;
    bar.finish();
    let command = format!("cargo run --release -- pareto {}", a.study.display());
    let readme = catcher::report::pareto::write(&study, &o, &out, &command)
        .map_err(|e| format!("{}: {e}", out.display()))?;
    if a.json {
        super::print_json(&front_json(&study.problem, &o.run.history, &o.front))?;
    } else {
        println!(
            "{} by {}: {} designs, {} simulations ({} designs resumed), {:.1} s",
            study.spec.name,
            o.run.optimizer,
            o.run.history.records.len(),
            o.simulations,
            o.reused,
            o.wall_seconds
        );
        println!(
            "  front: {} designs, normalised hypervolume {:.4}",
            o.front.len(),
            o.hypervolume.last().copied().unwrap_or(0.0)
        );
        if let Some(k) = o.knee {
            println!("  knee: evaluation {}", k + 1);
        }
        println!("report: {}", readme.display());
    }
    Ok(super::no_success_exit(&o.run.history))
}
