//! Design studies from files: `catcher optimise` (one objective, any optimiser, with a dense
//! sweep for comparison) and `catcher pareto` (multi-objective trade studies).
//!
//! Every run leaves what reproduces it in its output folder: the resolved study, the
//! history (JSON for resume, CSV for people), the evaluation cache. [`pipeline`] owns that
//! folder, the resume key, replay and checkpoints for optimise, pareto and calibrate.

pub mod history;
pub mod optimise;
pub mod pareto;
pub mod pipeline;
pub mod population;

use crate::toml_io::FileError;

/// Read a study file that names an objective file (relative to it) into its spec
/// ([`crate::toml_io::read`]: unknown keys, wrong types and TOML syntax are errors naming the
/// file, the key path and the value) and load that objective.
pub(crate) fn read_study<T: serde::de::DeserializeOwned>(
    path: &std::path::Path,
    objective: impl Fn(&T) -> &str,
) -> Result<(T, crate::objective::DesignProblem), String> {
    let spec: T = crate::toml_io::read(path)?;
    let name = objective(&spec);
    let file = path.parent().unwrap_or(std::path::Path::new(".")).join(name);
    if !file.is_file() {
        let message = format!("objective file {} does not exist", file.display());
        return Err(FileError::field(path, "objective", format!("{name:?}"), message).into());
    }
    Ok((spec, crate::objective::DesignProblem::load(file)?))
}

/// The checks every objective-file study makes of its run settings: the optimiser
/// (`optimizer`: building it from the study), the budget (at least `min_budget`), the batch
/// size and the executor.
pub(crate) fn check_run_settings(
    path: &std::path::Path,
    optimizer: (&str, Result<Box<dyn crate::optim::Optimizer>, String>),
    (budget, min_budget): (usize, usize),
    batch_size: usize,
    executor: &crate::executor::ExecutorSpec,
) -> Result<(), FileError> {
    let (name, built) = optimizer;
    built.map_err(|e| FileError::field(path, "optimizer", format!("{name:?}"), e))?;
    if budget < min_budget {
        return Err(FileError::field(
            path,
            "budget",
            budget,
            format!("must be at least {min_budget}"),
        ));
    }
    executor.validate().map_err(|e| FileError::content(path, e))?;
    if batch_size == 0 {
        return Err(FileError::field(path, "batch_size", 0, "must be at least 1"));
    }
    Ok(())
}

/// Run `problem`'s drops through the executor `spec` asks for (nothing to do for the local
/// default: the problem evaluates in parallel itself). Slurm's shared folder is `out/slurm/`.
pub(crate) fn attach_executor(
    problem: crate::objective::DesignProblem,
    spec: &crate::executor::ExecutorSpec,
    out: &std::path::Path,
    name: &str,
) -> Result<crate::objective::DesignProblem, String> {
    match spec.kind {
        crate::executor::ExecutorKind::Local => Ok(problem),
        crate::executor::ExecutorKind::Slurm => {
            let e = crate::executor::build(spec, out, None, name)?;
            problem.with_executor(std::sync::Arc::from(e))
        }
    }
}
