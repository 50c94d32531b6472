//! The surrogate-based optimisers of the benchmark table (`catcher benchmark optimisers`) as
//! seeded factories, and the test problems of the surrogate optimisers' unit tests.

use super::{Ego, EgoSettings};
use crate::optim::Optimizer;

/// A named optimiser factory: seed to a boxed optimiser.
pub type OptimizerFactory = Box<dyn Fn(u64) -> Box<dyn Optimizer> + Sync + Send>;

/// The surrogate-based optimisers for the benchmark table, as `(name, seed -> optimiser)`:
/// EGO, EGO with batches of 4 (kriging believer), the stochastic RBF method and the
/// trust-region response-surface method, all with default settings.
pub fn surrogate_optimizers() -> Vec<(String, OptimizerFactory)> {
    use crate::optim::rbf_opt::{StochasticRbf, StochasticRbfSettings};
    use crate::optim::trust_region::{TrustRegion, TrustRegionSettings};
    vec![
        (
            "EGO".to_string(),
            Box::new(|s| {
                Box::new(Ego { settings: EgoSettings { seed: Some(s), ..Default::default() } })
                    as Box<dyn Optimizer>
            }) as OptimizerFactory,
        ),
        (
            "EGO (q = 4)".to_string(),
            Box::new(|s| {
                Box::new(Ego {
                    settings: EgoSettings { seed: Some(s), batch: Some(4), ..Default::default() },
                }) as Box<dyn Optimizer>
            }),
        ),
        (
            "SRBF".to_string(),
            Box::new(|s| {
                Box::new(StochasticRbf {
                    settings: StochasticRbfSettings { seed: Some(s), ..Default::default() },
                }) as Box<dyn Optimizer>
            }),
        ),
        (
            "TR-RSM".to_string(),
            Box::new(|s| {
                Box::new(TrustRegion {
                    settings: TrustRegionSettings { seed: Some(s), ..Default::default() },
                }) as Box<dyn Optimizer>
            }),
        ),
    ]
}

/// The test problems of `optim::problems`, for the surrogate optimisers' tests.
#[cfg(test)]
pub(crate) mod test_problems {
    pub use crate::optim::problems::{Branin, Gramacy};

    use crate::optim::{Evaluation, Problem};

    /// Evaluations until a feasible record reaches `target` (None if never).
    pub fn evals_to(h: &crate::optim::History, target: f64) -> Option<usize> {
        h.best_so_far().iter().position(|v| *v <= target).map(|i| i + 1)
    }

    /// A smooth bowl plus a deterministic high-frequency ripple on `[0, 1]` (a rough
    /// objective).
    pub fn rough(x: &[f64]) -> Result<f64, String> {
        let t = x[0];
        Ok((t - 0.4).powi(2) + 0.05 * (97.0 * t).sin() * (41.0 * t + 1.0).cos())
    }

    /// A test problem from a function of `x` (an objective value, or a failure message).
    pub struct FnProblem {
        /// The box.
        pub bounds: Vec<(f64, f64)>,
        /// The objective.
        pub f: fn(&[f64]) -> Result<f64, String>,
    }

    impl Problem for FnProblem {
        fn name(&self) -> String {
            "test function".into()
        }
        fn bounds(&self) -> Vec<(f64, f64)> {
            self.bounds.clone()
        }
        fn evaluate(&self, x: &[f64]) -> Result<Evaluation, String> {
            (self.f)(x).map(|f| Evaluation { objectives: vec![f], ..Default::default() })
        }
    }
}
