use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use catcher::objective::DesignProblem;

#[derive(Args, Debug)]
pub struct EvaluateArgs {
    /// Objective file (TOML), e.g. objectives/peak-force.toml.
    objective: PathBuf,
    /// The design: one value per variable in the file's order, in each key's own unit
    /// (e.g. --x 3500 for C_s = 3500 N s/m).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, required = true)]
    x: Vec<f64>,
    /// Print JSON {x, objectives, constraints, feasible, outputs} (or {error}) to stdout.
    #[arg(long)]
    json: bool,
    /// Folder of the evaluation cache (default reports/<objective name>/).
    #[arg(long)]
    out: Option<PathBuf>,
}

pub fn run(a: EvaluateArgs) -> Result<ExitCode, String> {
    let p = DesignProblem::load(&a.objective).map_err(|e| e.to_string())?;
    if a.x.len() != p.variables.len() {
        return Err(format!(
            "--x: {} values given, the objective has {} variables ({})",
            a.x.len(),
            p.variables.len(),
            p.variables.iter().map(|v| v.key.as_str()).collect::<Vec<_>>().join(", ")
        ));
    }
    for (v, x) in p.variables.iter().zip(&a.x) {
        if !(x.is_finite() && *x >= v.lower && *x <= v.upper) {
            return Err(format!(
                "--x: {} = {x} is outside its bounds [{}, {}]",
                v.key, v.lower, v.upper
            ));
        }
    }
    let dir = a.out.unwrap_or_else(|| super::default_out(&p.spec.name));
    let p = p
        .with_cache_file(&dir.join("cache.jsonl"))
        .map_err(|e| format!("{}: {e}", dir.display()))?;
    let r = p.evaluate_physical(&a.x);
    let xmap: serde_json::Map<String, serde_json::Value> =
        p.variables.iter().zip(&a.x).map(|(v, x)| (v.key.clone(), (*x).into())).collect();
    match &r {
        Ok(e) => {
            let names = catcher::optim::Problem::objective_names(&p);
            let cnames = catcher::optim::Problem::constraint_names(&p);
            let feasible = e.constraints.iter().all(|g| *g <= 0.0);
            if a.json {
                let obj: serde_json::Map<String, serde_json::Value> = names
                    .iter()
                    .zip(&p.spec.objectives)
                    .map(|(n, g)| {
                        (n.clone(), e.outputs.get(&g.output).copied().unwrap_or(f64::NAN).into())
                    })
                    .collect();
                let con: serde_json::Map<String, serde_json::Value> = cnames
                    .iter()
                    .zip(&e.constraints)
                    .map(|(n, g)| (n.clone(), (*g).into()))
                    .collect();
                super::print_json(&serde_json::json!({
                    "x": xmap, "objectives": obj, "constraints": con, "feasible": feasible,
                    "outputs": e.outputs, "simulations": p.simulations(), "cache_hits": p.cache_hits(),
                }))?;
            } else {
                println!(
                    "{} at {}",
                    p.spec.name,
                    p.variables
                        .iter()
                        .zip(&a.x)
                        .map(|(v, x)| format!("{} = {x}", v.key))
                        .collect::<Vec<_>>()
                        .join(", ")
                );
                for (n, g) in names.iter().zip(&p.spec.objectives) {
                    println!(
                        "  objective  {n:<28} {:>14.4}",
                        e.outputs.get(&g.output).copied().unwrap_or(f64::NAN)
                    );
                }
                for (n, g) in cnames.iter().zip(&e.constraints) {
                    println!(
                        "  constraint {n:<28} {}",
                        if *g <= 0.0 { "holds".to_string() } else { format!("violated by {g:.4}") }
                    );
                }
                println!(
                    "  feasible: {feasible}; {} simulations, {} from cache ({})",
                    p.simulations(),
                    p.cache_hits(),
                    dir.join("cache.jsonl").display()
                );
            }
            Ok(ExitCode::SUCCESS)
        }
        Err(msg) => {
            if a.json {
                super::print_json(&serde_json::json!({"x": xmap, "error": msg}))?;
            } else {
                eprintln!("evaluation failed: {msg}");
            }
            Ok(ExitCode::from(1))
        }
    }
}
