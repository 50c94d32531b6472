//! The settings of [`super::Ego`] and [`super::EgoSession`]: one documented struct with its
//! defaults (the `[ego]` table of a study maps onto some of its fields), and the two choices
//! it names (batch fantasies, failure handling).

use serde::{Deserialize, Serialize};

use crate::surrogate::kriging::{Kernel, KrigingSettings};

/// How the fantasy values of a batch are chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum BatchStrategy {
    /// Kriging believer: the model's own mean.
    KrigingBeliever,
    /// Constant liar: the best observed objective value (constraints still use their mean).
    ConstantLiar,
}

/// How failed evaluations steer the search away (they never enter the constraint models).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum FailureHandling {
    /// Failed points enter the objective model with the worst successful value observed.
    WorstValue,
    /// A Kriging regression of the labels `+1` failed / `-1` succeeded multiplies the
    /// criterion by its probability of a negative label; the objective model excludes them.
    Classifier,
    /// Both of the above.
    Both,
}

/// Settings of [`super::Ego`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EgoSettings {
    /// Size of the initial design including the run's initial points (default
    /// `max(5, 2d + 1)` when `None`).
    pub n_init: Option<usize>,
    /// Points per iteration (default: the run's `batch_size`).
    pub batch: Option<usize>,
    /// How batch points are fantasised.
    pub strategy: BatchStrategy,
    /// Kriging settings of the objective model (default squared exponential).
    pub kriging: KrigingSettings,
    /// Kriging settings of the constraint and failure models (default Matern 5/2, which is
    /// less over-confident about a constraint boundary than the squared exponential).
    pub constraint_kriging: KrigingSettings,
    /// Random candidates scored per infill search (default `200 + 50 d` when 0).
    pub n_candidates: usize,
    /// Gradient-ascent starts per infill search (default 5).
    pub n_local: usize,
    /// Iterations of each gradient ascent (default 40).
    pub local_iters: usize,
    /// Stop when the best EI is below this fraction of the observed objective range
    /// (default `1e-8`).
    pub ei_tolerance: f64,
    /// Multi-start hyperparameter search every this many iterations (default 5); warm start
    /// only in between.
    pub full_refit_every: usize,
    /// Below this many points every iteration uses the multi-start search (default 40: it is
    /// cheap there and the length-scales still move a lot).
    pub always_full_below: usize,
    /// Above this many points the iterations between the periodic searches keep the previous
    /// length-scales without any likelihood search (one factorisation instead of an L-BFGS
    /// run: the length-scales move little there), and the periodic search is a warm-started
    /// L-BFGS of at most 20 iterations instead of the multi-start (default 60).
    pub fixed_theta_above: usize,
    /// Feasibility tolerance on constraints (the driver's run overrides it by the problem's).
    pub constraint_tolerance: f64,
    /// TREGO (Diouane, Picheny, Le Riche & Scotto Di Perrotolo 2023): after a global step that
    /// did not improve the best point, one local step maximises the criterion in a box about
    /// the best feasible point (half-width 0.1 of the unit box at first, doubled after a
    /// successful local step up to 0.25, halved after a failed one down to 1e-4).
    pub trego: bool,
    /// How failed evaluations are handled (default [`FailureHandling::Both`]).
    pub failures: FailureHandling,
    /// Estimate the objective model's nugget by likelihood (regression Kriging, for rough or
    /// noisy objectives; default off). The concentrated likelihood is profiled over the
    /// relative nuggets [`NUGGET_GRID`] (each with its own length-scale search) and the
    /// largest wins; when that nugget exceeds `1e-6`, the EI's incumbent is the lowest model
    /// mean at the feasible evaluations instead of the lowest observed value, so the EI is
    /// not driven by the scatter the model smooths away (the plug-in EI of Picheny, Wagner
    /// & Ginsbourger 2013). Costs one fit per grid value.
    pub estimate_nugget: bool,
    /// The last this many evaluations of the budget are TREGO-style local steps about the
    /// best feasible point (an exploitation phase; default 0). The box keeps TREGO's radius
    /// rules; needs a feasible point, else the step stays global.
    pub exploit_last: usize,
    /// Model a composite objective part by part (default on): when the problem says its
    /// objective is the maximum of several parts ([`crate::optim::Problem::objective_components`],
    /// a design file's `max_of`), each part gets its own Kriging model and the criterion is
    /// the expected improvement of their maximum (see [`super::log_ei_of_max`]). Without parts the
    /// setting does nothing.
    pub composite: bool,
    /// Seed; `None` uses the run's seed.
    pub seed: Option<u64>,
}

const TREGO_DEFAULT: bool = true;

/// Relative nuggets profiled by [`EgoSettings::estimate_nugget`] (fractions of the process
/// variance; `1e-8` is the interpolating default).
pub const NUGGET_GRID: [f64; 7] = [1e-8, 1e-3, 1e-2, 0.03, 0.1, 0.3, 1.0];

impl Default for EgoSettings {
    fn default() -> Self {
        EgoSettings {
            n_init: None,
            batch: None,
            strategy: BatchStrategy::KrigingBeliever,
            kriging: KrigingSettings { n_starts: 4, max_iters: 40, ..Default::default() },
            constraint_kriging: KrigingSettings {
                kernel: Kernel::Matern52,
                n_starts: 4,
                max_iters: 40,
                ..Default::default()
            },
            n_candidates: 0,
            n_local: 5,
            local_iters: 40,
            ei_tolerance: 1e-8,
            full_refit_every: 5,
            always_full_below: 40,
            fixed_theta_above: 60,
            constraint_tolerance: 1e-4,
            failures: FailureHandling::Both,
            trego: TREGO_DEFAULT,
            estimate_nugget: false,
            exploit_last: 0,
            composite: true,
            seed: None,
        }
    }
}
