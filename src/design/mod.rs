//! Design studies from files: `catcher optimise` (one objective, any optimiser, with a dense
//! sweep for comparison) and `catcher pareto` (multi-objective trade studies).
//!
//! Every run leaves what reproduces it in its output folder: the resolved study, the
//! history (JSON for resume, CSV for people), the evaluation cache.

pub mod history;
pub mod optimise;
pub mod pareto;
pub mod population;

/// Read a study file into its spec: unknown keys, wrong types and TOML syntax are errors
/// naming the file and the key path.
pub(crate) fn read_spec<T: serde::de::DeserializeOwned>(
    path: &std::path::Path,
) -> Result<T, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
    let table: toml::Table =
        text.parse().map_err(|e| format!("{}: invalid TOML: {e}", path.display()))?;
    serde_path_to_error::deserialize(toml::Value::Table(table))
        .map_err(|e| format!("{}: {}: {}", path.display(), e.path(), e.inner()))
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
