//! The `[population]` table of an optimisation study with a sampled objective: the optimum
//! and other named designs re-evaluated on a **fresh, larger sample set** (another seed, a
//! set the optimiser never saw), and the first-order and total Sobol indices of an output
//! at the optimum from a Saltelli design over the uncertain inputs.
//!
//! ```toml
//! [population]
//! samples = 128            # the fresh set
//! seed = 1001              # another seed than the objective's
//! sobol_samples = 32       # Saltelli base size N: N (d + 2) drops at the optimum (0: none)
//! sobol_output = "peak_radial_force_n"   # default: the first objective's output
//! [[population.designs]]
//! name = "single-drop optimum"
//! x = [3169.8]             # physical units, one per design variable
//! ```

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::objective::{DesignProblem, SampledEvaluation};
use crate::uncertainty::sensitivity::{saltelli_points, sobol_indices, SobolIndices};

/// The `[population]` table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PopulationSpec {
    /// Size of the fresh sample set.
    pub samples: usize,
    /// Its seed (should differ from the objective's).
    pub seed: u64,
    /// Saltelli base size for the Sobol indices at the optimum (0: none).
    #[serde(default)]
    pub sobol_samples: usize,
    /// The output whose indices are computed (default: the first objective's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sobol_output: Option<String>,
    /// Designs to compare with the optimum.
    #[serde(default)]
    pub designs: Vec<NamedDesign>,
}

/// A named design in physical units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NamedDesign {
    /// Name for the report.
    pub name: String,
    /// One value per design variable, physical units.
    pub x: Vec<f64>,
}

/// Sobol indices at the optimum: the output, the inputs' names, the Saltelli base size and
/// the indices (or why there are none).
pub type SobolAtOptimum = (String, Vec<String>, usize, Result<SobolIndices, String>);

/// What the `[population]` recheck found.
pub struct Population {
    /// The fresh set's size and seed.
    pub samples: usize,
    /// Its seed.
    pub seed: u64,
    /// `(name, physical design, evaluation on the fresh set)`, the optimum first.
    pub designs: Vec<(String, Vec<f64>, SampledEvaluation)>,
    /// The indices at the optimum: the output, the inputs' names, the base size, the
    /// indices (or why there are none).
    pub sobol: Option<SobolAtOptimum>,
    /// Simulations it needed (beyond the cache).
    pub simulations: usize,
}

impl PopulationSpec {
    /// Check the table against the objective; errors name the study file and the key.
    pub fn check(&self, study: &Path, p: &DesignProblem) -> Result<(), String> {
        let f = study.display();
        let Some(sm) = p.sampled() else {
            return Err(format!("{f}: [population]: the objective has no [uncertainty] table"));
        };
        if self.samples < 2 {
            return Err(format!("{f}: population.samples = {}: needs at least 2", self.samples));
        }
        if self.seed == sm.uncertainty.seed {
            return Err(format!(
                "{f}: population.seed = {}: the objective's own seed; a fresh set needs another",
                self.seed
            ));
        }
        if self.sobol_samples > 0 && (self.sobol_samples < 4 || 2 * sm.uncertainty.dim() > 16) {
            return Err(format!(
                "{f}: population.sobol_samples = {}: needs at least 4, and at most 8 uncertain inputs",
                self.sobol_samples
            ));
        }
        if let Some(o) = &self.sobol_output {
            if !crate::drop::OUTPUT_NAMES.contains(&o.as_str()) {
                return Err(format!("{f}: population.sobol_output = {o:?}: unknown output"));
            }
        }
        for (i, d) in self.designs.iter().enumerate() {
            if d.x.len() != p.variables.len() {
                return Err(format!(
                    "{f}: population.designs[{i}].x = {:?}: needs {} values",
                    d.x,
                    p.variables.len()
                ));
            }
            for (v, x) in p.variables.iter().zip(&d.x) {
                if !(*x >= v.lower && *x <= v.upper) {
                    return Err(format!(
                        "{f}: population.designs[{i}].x: {} = {x} is outside [{}, {}]",
                        v.key, v.lower, v.upper
                    ));
                }
            }
        }
        Ok(())
    }

    /// Run the recheck of `optimum` (physical) and the named designs, through the cache
    /// file `cache`.
    pub fn run(
        &self,
        p: &DesignProblem,
        optimum: Option<Vec<f64>>,
        cache: &Path,
    ) -> Result<Population, String> {
        let fresh = p
            .with_samples(self.samples, self.seed)
            .map_err(|e| e.to_string())?
            .with_cache_file(cache)
            .map_err(|e| format!("{}: {e}", cache.display()))?;
        let mut todo: Vec<(String, Vec<f64>)> = Vec::new();
        if let Some(x) = &optimum {
            todo.push(("robust optimum".into(), x.clone()));
        }
        todo.extend(self.designs.iter().map(|d| (d.name.clone(), d.x.clone())));
        let designs = todo
            .into_iter()
            .map(|(n, x)| {
                let e = fresh.evaluate_sampled(&x);
                (n, x, e)
            })
            .collect();
        let mut simulations = fresh.simulations();
        let sobol = match (&optimum, self.sobol_samples) {
            (Some(x), n) if n > 0 => {
                let sm = p.sampled().expect("checked");
                let d = sm.uncertainty.dim();
                let output = self
                    .sobol_output
                    .clone()
                    .unwrap_or_else(|| p.spec.objectives[0].output.clone());
                let pts = saltelli_points(n, d, self.seed)?;
                let sp = p
                    .with_samples(2, self.seed)
                    .map_err(|e| e.to_string())?
                    .with_sample_points(pts)
                    .with_cache_file(cache)
                    .map_err(|e| format!("{}: {e}", cache.display()))?;
                let r = sp.evaluate_sampled(x);
                simulations += sp.simulations();
                let f = r.values(&output);
                let names = sm.uncertainty.inputs.iter().map(|i| i.name.clone()).collect();
                Some((output, names, n, sobol_indices(&f, n, d, sm.uncertainty.confidence, 1)))
            }
            _ => None,
        };
        Ok(Population { samples: self.samples, seed: self.seed, designs, sobol, simulations })
    }
}
