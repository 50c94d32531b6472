//! Optimisers by name, for study files and the command line.

use super::brent::Brent;
use super::cmaes::CmaEs;
use super::ego::Ego;
use super::nelder_mead::NelderMead;
use super::pso::ParticleSwarm;
use super::random::{LatinHypercubeSearch, RandomSearch};
use super::rbf_opt::StochasticRbf;
use super::trust_region::TrustRegion;
use super::Optimizer;

/// The single-objective optimisers' names, with one line each.
pub const SINGLE_OBJECTIVE: [(&str, &str); 9] = [
    ("ego", "efficient global optimisation: Kriging + expected improvement (constrained, batches)"),
    ("rbf", "stochastic radial-basis-function surrogate search"),
    ("trust-region", "quadratic response surface with a clarabel trust-region QP step"),
    ("brent", "bounded 1-D Brent (golden section + parabolic steps)"),
    ("nelder-mead", "Nelder-Mead simplex (argmin), reflected into the bounds, restarts"),
    ("cma-es", "CMA-ES with IPOP restarts"),
    ("particle-swarm", "particle swarm (argmin)"),
    ("random", "uniform random search"),
    ("lhs", "Latin-hypercube search"),
];

/// A single-objective optimiser by name.
pub fn single_objective(name: &str) -> Result<Box<dyn Optimizer>, String> {
    Ok(match name {
        "ego" => Box::new(Ego::new()),
        "rbf" => Box::new(StochasticRbf::default()),
        "trust-region" => Box::new(TrustRegion::default()),
        "brent" => Box::new(Brent::default()),
        "nelder-mead" => Box::new(NelderMead::default()),
        "cma-es" => Box::new(CmaEs::default()),
        "particle-swarm" => Box::new(ParticleSwarm::default()),
        "random" => Box::new(RandomSearch),
        "lhs" => Box::new(LatinHypercubeSearch),
        other => {
            return Err(format!(
                "unknown optimizer `{other}`; known: {}",
                SINGLE_OBJECTIVE.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", ")
            ))
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_listed_name_builds_and_unknown_names_are_refused() {
        for (n, _) in SINGLE_OBJECTIVE {
            assert!(single_objective(n).is_ok(), "{n}");
        }
        let e = single_objective("simplex").err().unwrap();
        assert!(e.contains("unknown optimizer `simplex`") && e.contains("nelder-mead"));
    }
}
