use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use catcher::design::optimise::OptimiseStudy;
use catcher::optim::Problem;

#[derive(Args, Debug)]
#[command(after_help = catcher::optim::catalogue::help(false))]
pub struct OptimiseArgs {
    /// Optimisation study file (TOML), e.g. studies/optimal-damping.toml.
    study: PathBuf,
    /// Output folder (default reports/<study name>/); rerunning into the same folder resumes.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print {"best": {"x", "objectives", "constraints"}, "evaluations", "history_csv"}.
    #[arg(long)]
    json: bool,
    /// Where the drops run: local (this machine) or slurm (each optimiser batch of q designs
    /// times the scenarios as one array job; the file's [executor] table, else its
    /// defaults). Default: the study file's, else local.
    #[arg(long, value_enum)]
    executor: Option<super::study::ExecutorArg>,
    /// Run on this machine: it replaces the root of every case's base chain (e.g. a
    /// calibrated machine, `reports/paper-calibration/calibrated-machine.toml`).
    #[arg(long, value_name = "FILE")]
    machine: Option<PathBuf>,
}

pub fn run(a: OptimiseArgs) -> Result<ExitCode, String> {
    catcher::machine::set_machine_root(a.machine.clone()).map_err(|e| e.to_string())?;
    let mut study = OptimiseStudy::load(&a.study)?;
    study.spec.executor =
        study.spec.executor.clone().with_override(a.executor.map(super::study::ExecutorArg::kind));
    let out = a.out.clone().unwrap_or_else(|| super::default_out(&study.spec.name));
    let bar = super::progress::Bar::new(study.spec.budget, "designs", a.json);
    let (study, o) = study.run(&out, bar.callback())?;
    bar.finish();
    let command = format!("cargo run --release -- optimise {}", a.study.display());
    let readme = catcher::report::optimise::write(&study, &o, &out, &command)
        .map_err(|e| format!("{}: {e}", out.display()))?;
    let p = &study.problem;
    let best = o.run.best_record();
    if a.json {
        let v = match best {
            Some(b) => {
                let e = b.result.as_ref().ok();
                let x: serde_json::Map<String, serde_json::Value> = p
                    .variables
                    .iter()
                    .zip(p.physical(&b.x))
                    .map(|(v, x)| (v.key.clone(), x.into()))
                    .collect();
                let obj: serde_json::Map<String, serde_json::Value> = p
                    .spec
                    .objectives
                    .iter()
                    .map(|g| {
                        (
                            g.output.clone(),
                            e.and_then(|e| e.outputs.get(&g.output))
                                .copied()
                                .unwrap_or(f64::NAN)
                                .into(),
                        )
                    })
                    .collect();
                let con: serde_json::Map<String, serde_json::Value> = p
                    .constraint_names()
                    .into_iter()
                    .zip(e.map(|e| e.constraints.clone()).unwrap_or_default())
                    .map(|(n, g)| (n, g.into()))
                    .collect();
                serde_json::json!({"x": x, "objectives": obj, "constraints": con, "feasible": b.feasible})
            }
            None => serde_json::Value::Null,
        };
        super::print_json(&serde_json::json!({
            "best": v,
            "evaluations": o.run.history.records.len(),
            "simulations": o.simulations,
            "history_csv": o.history_csv.display().to_string(),
            "report": readme.display().to_string(),
        }))?;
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
        match best {
            Some(b) => {
                for (v, x) in p.variables.iter().zip(p.physical(&b.x)) {
                    println!(
                        "  {} = {:.5} {} ({})",
                        v.name,
                        x * v.display_factor,
                        v.display_unit,
                        v.key
                    );
                }
                let e = b.result.as_ref().ok();
                for g in &p.spec.objectives {
                    println!(
                        "  {} = {:.4}",
                        g.output,
                        e.and_then(|e| e.outputs.get(&g.output)).copied().unwrap_or(f64::NAN)
                    );
                }
                println!("  feasible: {}", b.feasible);
            }
            None => println!("  no successful evaluation"),
        }
        println!("report: {}", readme.display());
    }
    Ok(super::no_success_exit(&o.run.history))
}
