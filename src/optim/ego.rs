//! Efficient global optimisation (EGO): Kriging surrogates and expected improvement.
//!
//! ## Method (Jones, Schonlau & Welch 1998)
//! 1. Evaluate an initial design: the run's `initial_points`, then a Latin hypercube up to
//!    `n_init` points (default `max(5, 2d + 1)`), in one parallel batch.
//! 2. Fit a Kriging model of the objective on the successful evaluations and one per
//!    constraint (all in the unit box, see [`crate::surrogate::kriging`]).
//! 3. Maximise the acquisition and evaluate its maximiser; repeat until the budget is used
//!    or the best expected improvement falls below `ei_tolerance` times the observed
//!    objective range (a relative test).
//!
//! With `y_min` the best feasible value, `z = (y_min - mu(x)) / s(x)`,
//! `EI(x) = s (z Phi(z) + phi(z))`. Constraints `g_i <= tol` have their own Kriging models and
//! `PoF_i(x) = Phi((tol - mu_i) / s_i)`; the constrained criterion is
//! `EI(x) prod_i PoF_i(x)` (Schonlau 1997), and before any feasible point exists the search
//! maximises `prod_i PoF_i(x)` alone. Everything is computed in logarithms, with asymptotic
//! expansions of `ln(z Phi(z) + phi(z))` and `ln Phi(z)` for `z < -10`, so the criterion keeps
//! a useful gradient where the plain EI underflows (the log-EI idea).
//!
//! **Failed evaluations** never enter the constraint models. By default ([`FailureHandling`])
//! they enter the objective model with the worst successful value observed (which removes
//! the EI near them), and a failure model is fitted as well: a Kriging regression of the
//! label `+1` (failed) / `-1` (succeeded) over all points, used as one more constraint
//! (`PoF_fail = Phi(-mu / s)`, the probability that the latent label is negative).
//!
//! **Infill search**: uniform random candidates plus Gaussian perturbations of the best
//! points are scored, and the best few start a projected gradient ascent on the log
//! criterion (analytic gradients from the Kriging predictors), in the unit box.
//!
//! **Batches** (Ginsbourger, Le Riche & Carraro 2010): `q` points per iteration, chosen one
//! after another; after each choice the models are conditioned on a fantasy value at it (the
//! Kriging mean: kriging believer, or the best observed value for the objective: constant
//! liar) with the length-scales kept, and the next point maximises the criterion of the
//! updated models. The `q` points go to the driver in one `evaluate_batch` call (parallel).
//! `q = 1` is exactly the sequential method. The search itself is sequential and seeded, so a
//! run is reproducible whatever the thread count.
//!
//! **TREGO** (on by default, [`EgoSettings::trego`]; Diouane et al. 2023): after a global
//! step that did not improve the best point, the next step maximises the same criterion in
//! a box about the best feasible point whose size adapts to the local steps' success. It
//! cuts the slow final convergence of plain EI (on Branin from 27 to 21 evaluations).
//!
//! **Rough objectives** (both off by default): [`EgoSettings::estimate_nugget`] makes the
//! objective model a regression Kriging whose nugget is chosen by likelihood, with the EI's
//! incumbent the lowest model mean at a feasible evaluation; [`EgoSettings::exploit_last`]
//! turns the last evaluations of the budget into local steps about the best point.
//!
//! **Hyperparameters** are re-estimated at every iteration from a warm start (the previous
//! iteration's length-scales; above `fixed_theta_above` points they are kept fixed instead)
//! and, every `full_refit_every` iterations (every iteration
//! while there are fewer than `always_full_below` points), from the multi-start design of
//! [`KrigingSettings::n_starts`] as well.
//!
//! ## References
//! * D. R. Jones, M. Schonlau, W. J. Welch (1998), Efficient global optimization of expensive
//!   black-box functions, J. Global Optim. 13, 455-492.
//! * M. Schonlau (1997), Computer experiments and global optimization, PhD thesis, University
//!   of Waterloo (constrained EI).
//! * D. Ginsbourger, R. Le Riche, L. Carraro (2010), Kriging is well-suited to parallelize
//!   optimization, in Computational Intelligence in Expensive Optimization Problems,
//!   Springer, 131-162 (kriging believer, constant liar).
//! * S. Ament, S. Daulton, D. Eriksson, M. Balandat, E. Bakshy (2023), Unexpected improvements
//!   to expected improvement for Bayesian optimization, NeurIPS (log-EI).
//! * V. Picheny, T. Wagner, D. Ginsbourger (2013), A benchmark of kriging-based infill
//!   criteria for noisy optimization, Struct. Multidiscip. Optim. 48, 607-626 (plug-in EI).
//! * Y. Diouane, V. Picheny, R. Le Riche, A. Scotto Di Perrotolo (2023), TREGO: a trust-region
//!   framework for efficient global optimization, J. Global Optim. 86, 1-23.

use rand::Rng as _;
use serde::{Deserialize, Serialize};

use super::{Driver, History, Optimizer, Stop};
use crate::sampling::{latin_hypercube, to_bounds, to_unit};
use crate::surrogate::kriging::{Kernel, Kriging, KrigingSettings, Prediction};
use crate::surrogate::SurrogateError;
use crate::util::Rng;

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

/// Settings of [`Ego`].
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
    /// the expected improvement of their maximum (see [`log_ei_of_max`]). Without parts the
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

/// One infill proposal.
#[derive(Debug, Clone, PartialEq)]
pub struct Proposal {
    /// The proposed points, in the problem's coordinates.
    pub points: Vec<Vec<f64>>,
    /// The criterion's value at the first point: the constrained EI when a feasible point
    /// exists, else the probability of feasibility.
    pub criterion: f64,
    /// Whether a feasible point existed (so `criterion` is an EI).
    pub feasible_found: bool,
    /// Observed range of the successful objective values (for relative stopping tests).
    pub y_range: f64,
}

// ---------------------------------------------------------------------------------------
// Normal distribution helpers, robust in the lower tail.

const SQRT_2PI_LN: f64 = 0.918_938_533_204_672_7; // ln sqrt(2 pi)

use crate::util::erfc;

fn norm_cdf(z: f64) -> f64 {
    0.5 * erfc(-z / std::f64::consts::SQRT_2)
}

fn norm_pdf(z: f64) -> f64 {
    (-0.5 * z * z - SQRT_2PI_LN).exp()
}

/// `(ln h(z), Phi(z) / h(z))` with `h(z) = z Phi(z) + phi(z)`.
fn log_h(z: f64) -> (f64, f64) {
    if z > -10.0 {
        let h = (z * norm_cdf(z) + norm_pdf(z)).max(1e-300);
        (h.ln(), norm_cdf(z) / h)
    } else {
        let z2 = 1.0 / (z * z);
        let sh = 1.0 - 3.0 * z2 + 15.0 * z2 * z2 - 105.0 * z2 * z2 * z2;
        let sc = 1.0 - z2 + 3.0 * z2 * z2 - 15.0 * z2 * z2 * z2;
        (-0.5 * z * z - SQRT_2PI_LN - 2.0 * (-z).ln() + sh.ln(), -z * sc / sh)
    }
}

/// `(ln Phi(w), phi(w) / Phi(w))`.
fn log_cdf(w: f64) -> (f64, f64) {
    if w > -10.0 {
        let c = norm_cdf(w).max(1e-300);
        (c.ln(), norm_pdf(w) / c)
    } else {
        let w2 = 1.0 / (w * w);
        let sc = 1.0 - w2 + 3.0 * w2 * w2 - 15.0 * w2 * w2 * w2;
        (-0.5 * w * w - SQRT_2PI_LN - (-w).ln() + sc.ln(), -w / sc)
    }
}

/// Gauss-Legendre nodes and weights on `[-1, 1]` (Newton's iteration on `P_n`).
fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let legendre = |x: f64| {
        // (P_n(x), P_n'(x)) by the three-term recurrence.
        let (mut p0, mut p1) = (1.0, x);
        for k in 2..=n {
            let k = k as f64;
            let p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
            p0 = p1;
            p1 = p2;
        }
        (p1, n as f64 * (x * p1 - p0) / (x * x - 1.0))
    };
    (0..n)
        .map(|i| {
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            for _ in 0..100 {
                let (p, dp) = legendre(x);
                let dx = p / dp;
                x -= dx;
                if dx.abs() < 1e-15 {
                    break;
                }
            }
            let dp = legendre(x).1;
            (x, 2.0 / ((1.0 - x * x) * dp * dp))
        })
        .collect()
}

/// Nodes per piece of the composite EI's quadrature.
const EI_MAX_NODES: usize = 8;

/// The expected improvement of a maximum, in logarithms: `ln E[max(0, y_min - max_k Y_k)]`
/// for independent `Y_k ~ N(mu_k, s_k^2)`, with its derivatives with respect to every
/// `mu_k` and `s_k` (returned as `(value, d/dmu, d/ds)`).
///
/// Integrating `E[(y_min - M)^+]` by parts, with `F(t) = P(M <= t) = prod_k Phi((t - mu_k) / s_k)`
/// the distribution of the maximum `M`, gives `EI = int_{-inf}^{y_min} F(t) dt`, a 1-D integral
/// whatever the number of parts. For one part it is the usual `s (z Phi(z) + phi(z))`.
/// `ln F` is concave (a sum of log-concave CDFs) and increasing, so below `y_min` it lies
/// under its tangent there: `F(t) <= F(y_min) exp(lambda (t - y_min))` with
/// `lambda = (ln F)'(y_min)`, and the integral stops `40 / lambda` below `y_min` (a relative
/// error below `e^-40`), or where some factor is below `Phi(-9)` when `F(y_min)` is not tiny.
/// The integrand, scaled by `F(y_min)` so that nothing underflows however far `y_min` lies
/// in the tail, is summed by composite Gauss-Legendre on pieces split at each
/// `mu_k + {0, +-1.5, +-3, +-6} s_k` and no wider than twice the smallest of the `s_k` and
/// `1 / lambda` (at most 256 pieces). Derivatives differentiate under the integral sign
/// (the limits' dependence is negligible: the integrand vanishes at the lower one and the
/// upper one is fixed).
pub fn log_ei_of_max(y_min: f64, mu: &[f64], s: &[f64]) -> (f64, Vec<f64>, Vec<f64>) {
    thread_local! {
        static GL: Vec<(f64, f64)> = gauss_legendre(EI_MAX_NODES);
    }
    let k = mu.len();
    let ln_f = |t: f64| -> f64 { (0..k).map(|j| log_cdf((t - mu[j]) / s[j]).0).sum() };
    let lf0 = ln_f(y_min);
    let lam: f64 = (0..k).map(|j| log_cdf((y_min - mu[j]) / s[j]).1 / s[j]).sum();
    let tail = 40.0 / lam.max(1e-300);
    let t_low = (0..k).map(|j| mu[j] - 9.0 * s[j]).fold(f64::NEG_INFINITY, f64::max);
    let a = if lf0 > -30.0 && t_low < y_min { (y_min - tail).max(t_low) } else { y_min - tail };
    let mut cuts = vec![a, y_min];
    for j in 0..k {
        for m in [-6.0, -3.0, -1.5, 0.0, 1.5, 3.0, 6.0] {
            let t = mu[j] + m * s[j];
            if t > a && t < y_min {
                cuts.push(t);
            }
        }
    }
    cuts.sort_by(f64::total_cmp);
    let smin = s.iter().copied().fold(f64::INFINITY, f64::min);
    let mut h = 2.0 * smin.min(1.0 / lam.max(1e-300));
    let total = y_min - a;
    if total / h > 256.0 {
        h = total / 256.0;
    }
    let (mut i0, mut dmu, mut ds) = (0.0, vec![0.0; k], vec![0.0; k]);
    let mut ratios = vec![0.0; k]; // d ln Phi(w_j) / d w_j at the current node
    GL.with(|gl| {
        for w in cuts.windows(2) {
            let (lo, hi) = (w[0], w[1]);
            let len = hi - lo;
            if len <= 0.0 {
                continue;
            }
            let n = (len / h).ceil().clamp(1.0, 256.0) as usize;
            let step = len / n as f64;
            for p in 0..n {
                let c = lo + step * (p as f64 + 0.5);
                for &(x, wt) in gl {
                    let t = c + 0.5 * step * x;
                    let mut lf = 0.0;
                    for j in 0..k {
                        let (l, r) = log_cdf((t - mu[j]) / s[j]);
                        lf += l;
                        ratios[j] = r;
                    }
                    let f = wt * 0.5 * step * (lf - lf0).exp();
                    if f == 0.0 {
                        continue;
                    }
                    i0 += f;
                    for j in 0..k {
                        dmu[j] -= f * ratios[j] / s[j];
                        ds[j] -= f * ratios[j] * (t - mu[j]) / (s[j] * s[j]);
                    }
                }
            }
        }
    });
    if i0.is_nan() || i0 <= 0.0 {
        return (f64::NEG_INFINITY, vec![0.0; k], vec![0.0; k]);
    }
    for j in 0..k {
        dmu[j] /= i0;
        ds[j] /= i0;
    }
    (lf0 + i0.ln(), dmu, ds)
}

// ---------------------------------------------------------------------------------------
// The acquisition.

struct Models {
    obj: Option<Kriging>,
    /// Models of the parts of a composite objective (empty: the objective as a whole).
    parts: Vec<Kriging>,
    cons: Vec<Kriging>,
    fail: Option<Kriging>,
    y_min: Option<f64>,
    tol: f64,
}

/// A model's prediction at `u`, with the gradients only when `grad`.
fn predict_at(m: &Kriging, u: &[f64], grad: bool) -> Prediction {
    if grad {
        m.predict_with_gradient(u)
    } else {
        let (mean, std) = m.predict(u);
        Prediction { mean, std, grad_mean: vec![], grad_std: vec![] }
    }
}

impl Models {
    /// Log criterion at a unit-box point, with its gradient when `grad`.
    fn log_acq(&self, u: &[f64], grad: bool) -> (f64, Vec<f64>) {
        let d = u.len();
        let mut val = 0.0;
        let mut g = vec![0.0; if grad { d } else { 0 }];
        if let (false, Some(y)) = (self.parts.is_empty(), self.y_min) {
            // The EI of the maximum of the parts.
            let preds: Vec<Prediction> =
                self.parts.iter().map(|m| predict_at(m, u, grad)).collect();
            let floors: Vec<f64> =
                self.parts.iter().map(|m| 1e-9 * m.process_variance().sqrt().max(1e-300)).collect();
            let mus: Vec<f64> = preds.iter().map(|p| p.mean).collect();
            let ss: Vec<f64> = preds.iter().zip(&floors).map(|(p, f)| p.std.max(*f)).collect();
            let (lv, dmu, dsd) = log_ei_of_max(y, &mus, &ss);
            val += lv;
            if grad {
                for (j, p) in preds.iter().enumerate() {
                    let active = p.std > floors[j];
                    for (k, gk) in g.iter_mut().enumerate() {
                        let dsk = if active { p.grad_std[k] } else { 0.0 };
                        *gk += dmu[j] * p.grad_mean[k] + dsd[j] * dsk;
                    }
                }
            }
        }
        let mut add = |m: &Kriging, kind: Term| {
            let p = predict_at(m, u, grad);
            let floor = 1e-9 * m.process_variance().sqrt().max(1e-300);
            let s = p.std.max(floor);
            let active = p.std > floor;
            match kind {
                Term::Ei(ymin) => {
                    let z = (ymin - p.mean) / s;
                    let (lh, ratio) = log_h(z);
                    val += s.ln() + lh;
                    if grad {
                        for (k, gk) in g.iter_mut().enumerate() {
                            let ds = if active { p.grad_std[k] } else { 0.0 };
                            let dz = (-p.grad_mean[k] - z * ds) / s;
                            *gk += ds / s + ratio * dz;
                        }
                    }
                }
                Term::Pof(thr) => {
                    let w = (thr - p.mean) / s;
                    let (lc, ratio) = log_cdf(w);
                    val += lc;
                    if grad {
                        for (k, gk) in g.iter_mut().enumerate() {
                            let ds = if active { p.grad_std[k] } else { 0.0 };
                            *gk += ratio * (-p.grad_mean[k] - w * ds) / s;
                        }
                    }
                }
            }
        };
        if let (Some(m), Some(y), true) = (&self.obj, self.y_min, self.parts.is_empty()) {
            add(m, Term::Ei(y));
        }
        for m in &self.cons {
            add(m, Term::Pof(self.tol));
        }
        if let Some(m) = &self.fail {
            add(m, Term::Pof(0.0));
        }
        (val, g)
    }
}

#[derive(Clone, Copy)]
enum Term {
    Ei(f64),
    Pof(f64),
}

/// Projected, normalised gradient ascent with an adaptive step in the unit box.
fn ascend(models: &Models, u0: &[f64], iters: usize, lo: &[f64], hi: &[f64]) -> (f64, Vec<f64>) {
    let mut u = u0.to_vec();
    let (mut fu, mut g) = models.log_acq(&u, true);
    let mut step = 0.05;
    for _ in 0..iters {
        for (k, gk) in g.iter_mut().enumerate() {
            if (u[k] <= lo[k] && *gk < 0.0) || (u[k] >= hi[k] && *gk > 0.0) || !gk.is_finite() {
                *gk = 0.0;
            }
        }
        let gn = g.iter().map(|v| v * v).sum::<f64>().sqrt();
        if gn < 1e-14 {
            break;
        }
        let un: Vec<f64> =
            u.iter().enumerate().map(|(k, x)| (x + step * g[k] / gn).clamp(lo[k], hi[k])).collect();
        let (fnew, gnew) = models.log_acq(&un, true);
        if fnew > fu {
            u = un;
            fu = fnew;
            g = gnew;
            step = (step * 1.6).min(0.3);
        } else {
            step *= 0.3;
            if step < 1e-7 {
                break;
            }
        }
    }
    (fu, u)
}

fn too_close(u: &[f64], pts: &[Vec<f64>]) -> bool {
    pts.iter().any(|p| p.iter().zip(u).map(|(a, b)| (a - b) * (a - b)).sum::<f64>() < 1e-12)
}

/// Stateful proposer: keeps the length-scales between calls for warm starts. The ask half of
/// an ask/tell interface; [`propose`] is its stateless form.
#[derive(Debug, Clone)]
pub struct EgoSession {
    settings: EgoSettings,
    bounds: Vec<(f64, f64)>,
    thetas: Vec<Option<Vec<f64>>>,
    calls: usize,
    last_objective_model: Option<Kriging>,
    last_part_models: Vec<Kriging>,
    region: Option<(Vec<f64>, Vec<f64>)>,
    parts: Option<Vec<Vec<f64>>>,
}

impl EgoSession {
    /// A session over `bounds`.
    pub fn new(bounds: &[(f64, f64)], settings: EgoSettings) -> Self {
        EgoSession {
            settings,
            bounds: bounds.to_vec(),
            thetas: Vec::new(),
            calls: 0,
            last_objective_model: None,
            last_part_models: Vec::new(),
            region: None,
            parts: None,
        }
    }

    /// The parts of a composite objective for the next asks (see
    /// [`EgoSettings::composite`]): one row per point of `xs`, in the objective's units with
    /// the objective their maximum, empty for a failed evaluation; `None` models the
    /// objective as a whole. Ignored unless every successful point has the same number
    /// (at least 2) of finite parts.
    pub fn set_parts(&mut self, parts: Option<Vec<Vec<f64>>>) {
        self.parts = parts;
    }

    /// The part models of the last [`EgoSession::ask`] of a composite objective (unit-box
    /// coordinates; empty otherwise).
    pub fn last_part_models(&self) -> &[Kriging] {
        &self.last_part_models
    }

    /// The objective model of the last [`EgoSession::ask`], in unit-box coordinates.
    pub fn last_objective_model(&self) -> Option<&Kriging> {
        self.last_objective_model.as_ref()
    }

    /// Fit the model of one slot (0 the objective, then the constraints, the failure model
    /// and the composite objective's parts); `objective_like` picks the objective's
    /// Kriging settings instead of the constraints'.
    #[allow(clippy::too_many_arguments)]
    fn fit(
        &mut self,
        slot: usize,
        objective_like: bool,
        xs: &[Vec<f64>],
        ys: &[f64],
        full: bool,
        seed: u64,
    ) -> Option<Kriging> {
        if xs.len() < 2 {
            return None;
        }
        if self.thetas.len() <= slot {
            self.thetas.resize(slot + 1, None);
        }
        let d = xs[0].len();
        let mut ks = if objective_like {
            self.settings.kriging.clone()
        } else {
            self.settings.constraint_kriging.clone()
        };
        ks.seed = seed;
        let warm = self.thetas[slot].clone();
        let big = xs.len() > self.settings.fixed_theta_above;
        if warm.is_some() && (!full || big) {
            // Warm start only; with many points also a shorter search (the cost of one
            // likelihood evaluation grows as n^3).
            ks.n_starts = 0;
            if big {
                ks.max_iters = ks.max_iters.min(20);
            }
        }
        let unit = vec![(0.0, 1.0); d];
        if slot == 0 && self.settings.estimate_nugget {
            // Profile likelihood over the nugget grid; the length-scales are searched for each.
            let mut best: Option<Kriging> = None;
            for &nug in &NUGGET_GRID {
                let k = KrigingSettings { nugget: nug, ..ks.clone() };
                if let Ok(m) = Kriging::fit_in(xs, ys, &unit, &k, warm.as_deref()) {
                    if best.as_ref().is_none_or(|b| m.log_likelihood() > b.log_likelihood()) {
                        best = Some(m);
                    }
                }
            }
            let m = best?;
            self.thetas[slot] = Some(m.theta().to_vec());
            return Some(m);
        }
        let m: Result<Kriging, SurrogateError> = match &warm {
            Some(w) if !full && xs.len() > self.settings.fixed_theta_above => {
                Kriging::fit_with_theta(xs, ys, &unit, &ks, w)
            }
            _ => Kriging::fit_in(xs, ys, &unit, &ks, warm.as_deref()),
        };
        let m = m.ok()?;
        self.thetas[slot] = Some(m.theta().to_vec());
        Some(m)
    }

    /// As [`EgoSession::ask`], with the infill search restricted to the box of half-width
    /// `radius` (unit-box units) about `centre` (problem coordinates): the local step of
    /// TREGO.
    #[allow(clippy::too_many_arguments)]
    pub fn ask_local(
        &mut self,
        xs: &[Vec<f64>],
        ys: &[f64],
        constraints: &[Vec<f64>],
        q: usize,
        centre: &[f64],
        radius: f64,
        rng: &mut Rng,
    ) -> Proposal {
        let c = to_unit(centre, &self.bounds);
        let lo = c.iter().map(|v| (v - radius).max(0.0)).collect();
        let hi = c.iter().map(|v| (v + radius).min(1.0)).collect();
        self.region = Some((lo, hi));
        let p = self.ask(xs, ys, constraints, q, rng);
        self.region = None;
        p
    }

    /// Propose `q` points from the evaluations so far: `xs` in the problem's coordinates,
    /// `ys` the objective (non-finite for a failed evaluation), `constraints` per point (empty
    /// for a failure; all points of one problem have the same number otherwise).
    pub fn ask(
        &mut self,
        xs: &[Vec<f64>],
        ys: &[f64],
        constraints: &[Vec<f64>],
        q: usize,
        rng: &mut Rng,
    ) -> Proposal {
        let tol = self.settings.constraint_tolerance;
        let full = xs.len() <= self.settings.always_full_below
            || self.calls.is_multiple_of(self.settings.full_refit_every.max(1));
        self.calls += 1;
        let seed: u64 = rng.random();
        let us: Vec<Vec<f64>> = xs.iter().map(|x| to_unit(x, &self.bounds)).collect();
        let ok: Vec<bool> = (0..xs.len())
            .map(|i| {
                ys[i].is_finite()
                    && constraints.get(i).is_none_or(|c| c.iter().all(|v| v.is_finite()))
            })
            .collect();
        let n_con = (0..xs.len())
            .filter(|i| ok[*i])
            .map(|i| constraints.get(i).map_or(0, |c| c.len()))
            .max()
            .unwrap_or(0);
        let mut su: Vec<Vec<f64>> = Vec::new();
        let mut sy: Vec<f64> = Vec::new();
        let mut sc: Vec<Vec<f64>> = vec![Vec::new(); n_con];
        let mut y_min: Option<f64> = None;
        for i in 0..xs.len() {
            if !ok[i] {
                continue;
            }
            su.push(us[i].clone());
            sy.push(ys[i]);
            let c = constraints.get(i).cloned().unwrap_or_default();
            for (j, col) in sc.iter_mut().enumerate() {
                col.push(c.get(j).copied().unwrap_or(0.0));
            }
            if c.iter().all(|v| *v <= tol) {
                y_min = Some(y_min.map_or(ys[i], |m: f64| m.min(ys[i])));
            }
        }
        let y_range = sy.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            - sy.iter().copied().fold(f64::INFINITY, f64::min);
        let any_fail = ok.iter().any(|o| !o);
        let fh = self.settings.failures;
        let n_success = su.len();
        let (mut ou, mut oy) = (su.clone(), sy.clone());
        if any_fail && matches!(fh, FailureHandling::WorstValue | FailureHandling::Both) {
            let worst = sy.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            for i in 0..xs.len() {
                if !ok[i] {
                    ou.push(us[i].clone());
                    oy.push(worst);
                }
            }
        }
        let obj = if y_min.is_some() && n_success > 0 {
            self.fit(0, true, &ou, &oy, full, seed)
        } else {
            None
        };
        let cons: Vec<Kriging> = (0..n_con)
            .filter_map(|j| self.fit(1 + j, false, &su, &sc[j], full, seed ^ (j as u64 + 1)))
            .collect();
        let labels: Vec<f64> = ok.iter().map(|o| if *o { -1.0 } else { 1.0 }).collect();
        let fail = if any_fail && matches!(fh, FailureHandling::Classifier | FailureHandling::Both)
        {
            self.fit(1 + n_con, false, &us, &labels, full, seed ^ 0xfa11)
        } else {
            None
        };
        // The composite objective's parts: the same points as the objective model (failures
        // with each part's worst value under the worst-value rule).
        let part_rows: Option<Vec<Vec<f64>>> = match (&self.parts, self.settings.composite) {
            (Some(rows), true) if rows.len() == xs.len() => {
                let good: Vec<&Vec<f64>> =
                    (0..xs.len()).filter(|i| ok[*i]).map(|i| &rows[i]).collect();
                let k = good.first().map_or(0, |r| r.len());
                let consistent =
                    good.iter().all(|r| r.len() == k && r.iter().all(|v| v.is_finite()));
                (k >= 2 && consistent).then(|| {
                    let mut cols: Vec<Vec<f64>> =
                        (0..k).map(|j| good.iter().map(|r| r[j]).collect()).collect();
                    if ou.len() > su.len() {
                        for col in cols.iter_mut() {
                            let worst = col.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                            col.resize(ou.len(), worst);
                        }
                    }
                    cols
                })
            }
            _ => None,
        };
        let mut parts: Vec<Kriging> = Vec::new();
        let mut part_data: Vec<Vec<f64>> = Vec::new();
        if let (Some(cols), true) = (part_rows, obj.is_some()) {
            for (j, col) in cols.iter().enumerate() {
                match self.fit(2 + n_con + j, true, &ou, col, full, seed ^ (0xc0 + j as u64)) {
                    Some(m) => parts.push(m),
                    None => {
                        parts.clear();
                        break;
                    }
                }
            }
            if !parts.is_empty() {
                part_data = cols;
            }
        }
        if let Some(m) = &obj {
            self.last_objective_model = Some(m.clone());
        }
        self.last_part_models = parts.clone();
        // Regression model: the incumbent is the lowest mean at a feasible evaluation.
        let y_inc = match (&obj, y_min) {
            (Some(m), Some(_)) if self.settings.estimate_nugget && m.nugget() > 1e-6 => (0..su
                .len())
                .filter(|i| sc.iter().all(|c| c[*i] <= tol))
                .map(|i| m.predict_mean(&su[i]))
                .fold(None, |a: Option<f64>, v| Some(a.map_or(v, |a| a.min(v)))),
            _ => y_min,
        };
        let mut models = Models { obj, parts, cons, fail, y_min: y_inc, tol };
        // Ranking of the successful points for the local candidates: feasible ones by
        // objective, then infeasible ones by violation (Deb's rule as one number).
        let worst_feasible = (0..su.len())
            .filter(|i| sc.iter().all(|c| c[*i] <= tol))
            .map(|i| sy[i])
            .fold(f64::NEG_INFINITY, f64::max);
        let rank: Vec<f64> = (0..su.len())
            .map(|i| {
                let v: f64 = sc.iter().map(|c| (c[i] - tol).max(0.0)).sum();
                if v == 0.0 {
                    sy[i]
                } else {
                    worst_feasible.max(sy.iter().copied().fold(f64::NEG_INFINITY, f64::max))
                        + 1.0
                        + v
                }
            })
            .collect();
        // Fantasy data for the batch.
        let mut fu = ou.clone();
        let mut fy = oy.clone();
        let mut fcu = su.clone();
        let mut fc = sc.clone();
        let mut fall = us.clone();
        let mut flab = labels.clone();
        let mut taken: Vec<Vec<f64>> = us.clone();
        let mut points = Vec::with_capacity(q);
        let mut first_crit = 0.0;
        for j in 0..q.max(1) {
            let (lv, u) = self.search(&models, &su, &rank, &taken, rng);
            if j == 0 {
                first_crit = lv.exp();
            }
            points.push(to_bounds(&u, &self.bounds));
            if j + 1 == q.max(1) {
                break;
            }
            // Condition every model on the fantasy at u, keeping the length-scales.
            taken.push(u.clone());
            if let Some(m) = &models.obj {
                let v = match self.settings.strategy {
                    BatchStrategy::KrigingBeliever => m.predict_mean(&u),
                    BatchStrategy::ConstantLiar => y_min.unwrap_or(m.predict_mean(&u)),
                };
                fu.push(u.clone());
                fy.push(v);
                if let Ok(mn) = m.with_data(&fu, &fy) {
                    models.obj = Some(mn);
                }
                // The parts: their own means (kriging believer), or under the constant liar
                // the lower of the mean and the lie, so that the maximum is at most the lie.
                let mut fitted = Vec::with_capacity(models.parts.len());
                for (pm, col) in models.parts.iter().zip(part_data.iter_mut()) {
                    let mean = pm.predict_mean(&u);
                    col.push(match self.settings.strategy {
                        BatchStrategy::KrigingBeliever => mean,
                        BatchStrategy::ConstantLiar => y_min.map_or(mean, |y| mean.min(y)),
                    });
                    if let Ok(mn) = pm.with_data(&fu, col) {
                        fitted.push(mn);
                    }
                }
                if fitted.len() == models.parts.len() {
                    models.parts = fitted;
                }
            }
            fcu.push(u.clone());
            for (k, mc) in models.cons.iter().enumerate() {
                fc[k].push(mc.predict_mean(&u));
            }
            let newc: Vec<Kriging> = models
                .cons
                .iter()
                .enumerate()
                .filter_map(|(k, m)| m.with_data(&fcu, &fc[k]).ok())
                .collect();
            if newc.len() == models.cons.len() {
                models.cons = newc;
            }
            if let Some(m) = &models.fail {
                fall.push(u.clone());
                flab.push(-1.0);
                if let Ok(mn) = m.with_data(&fall, &flab) {
                    models.fail = Some(mn);
                }
            }
        }
        Proposal { points, criterion: first_crit, feasible_found: y_min.is_some(), y_range }
    }

    /// Maximise the log criterion; returns `(value, unit point)`.
    fn search(
        &self,
        models: &Models,
        su: &[Vec<f64>],
        sy: &[f64],
        taken: &[Vec<f64>],
        rng: &mut Rng,
    ) -> (f64, Vec<f64>) {
        let d = self.bounds.len();
        let n_cand =
            if self.settings.n_candidates == 0 { 200 + 50 * d } else { self.settings.n_candidates };
        let (lo, hi) = self.region.clone().unwrap_or((vec![0.0; d], vec![1.0; d]));
        let mut cands: Vec<Vec<f64>> = (0..n_cand)
            .map(|_| (0..d).map(|k| lo[k] + (hi[k] - lo[k]) * rng.random::<f64>()).collect())
            .collect();
        // Perturbations of the best few successful points (by the feasibility rule).
        let mut order: Vec<usize> = (0..su.len()).collect();
        order.sort_by(|a, b| sy[*a].total_cmp(&sy[*b]));
        for &i in order.iter().take(3) {
            for sigma in [0.01, 0.05, 0.15] {
                for _ in 0..(5 * d) {
                    let c = su[i]
                        .iter()
                        .enumerate()
                        .map(|(k, v)| {
                            let g = gauss(rng);
                            (v + sigma * g).clamp(lo[k], hi[k])
                        })
                        .collect();
                    cands.push(c);
                }
            }
        }
        let mut scored: Vec<(f64, Vec<f64>)> = cands
            .into_iter()
            .map(|c| (models.log_acq(&c, false).0, c))
            .filter(|(v, _)| v.is_finite())
            .collect();
        scored.sort_by(|a, b| b.0.total_cmp(&a.0));
        let mut starts: Vec<Vec<f64>> = Vec::new();
        for (_, c) in &scored {
            if starts.len() >= self.settings.n_local.max(1) {
                break;
            }
            if starts
                .iter()
                .all(|s| s.iter().zip(c).map(|(a, b)| (a - b).powi(2)).sum::<f64>() > 1e-4)
            {
                starts.push(c.clone());
            }
        }
        let mut results: Vec<(f64, Vec<f64>)> =
            starts.iter().map(|s| ascend(models, s, self.settings.local_iters, &lo, &hi)).collect();
        results.extend(scored.into_iter().take(20));
        results.sort_by(|a, b| b.0.total_cmp(&a.0));
        for (v, u) in &results {
            if v.is_finite() && !too_close(u, taken) {
                return (*v, u.clone());
            }
        }
        // Everything coincides with data: a uniform random point.
        (f64::NEG_INFINITY, (0..d).map(|_| rng.random::<f64>()).collect())
    }
}

fn gauss(rng: &mut Rng) -> f64 {
    // Box-Muller.
    let u1: f64 = rng.random::<f64>().max(1e-300);
    let u2: f64 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

/// Propose `q` points (stateless form of [`EgoSession::ask`]): `xs` in the problem's
/// coordinates within `bounds`, `ys` the objective values (non-finite for failures),
/// `constraints` the constraint values per point (`g <= settings.constraint_tolerance`
/// feasible). Building block for ParEGO-style methods.
pub fn propose(
    xs: &[Vec<f64>],
    ys: &[f64],
    constraints: &[Vec<f64>],
    bounds: &[(f64, f64)],
    q: usize,
    settings: &EgoSettings,
    rng: &mut Rng,
) -> Vec<Vec<f64>> {
    EgoSession::new(bounds, settings.clone()).ask(xs, ys, constraints, q, rng).points
}

/// Split a history into `(xs, ys, constraints)` for [`propose`]: failures (and non-finite
/// objectives or constraints) get `ys = NaN` and no constraints.
pub fn history_data(history: &History) -> (Vec<Vec<f64>>, Vec<f64>, Vec<Vec<f64>>) {
    let mut xs = Vec::new();
    let mut ys = Vec::new();
    let mut cs = Vec::new();
    for r in &history.records {
        xs.push(r.x.clone());
        match &r.result {
            Ok(e) if r.f().is_finite() && e.constraints.iter().all(|c| c.is_finite()) => {
                ys.push(r.f());
                cs.push(e.constraints.clone());
            }
            _ => {
                ys.push(f64::NAN);
                cs.push(Vec::new());
            }
        }
    }
    (xs, ys, cs)
}

/// Fit the Kriging model of the first objective on a history's successful evaluations, in
/// the problem's coordinates (inputs scaled by `bounds`): for plotting the surrogate's
/// mean +- std after a run.
pub fn fit_objective_model(
    history: &History,
    bounds: &[(f64, f64)],
    settings: &KrigingSettings,
) -> Result<Kriging, SurrogateError> {
    let (xs, ys, _) = history_data(history);
    let (x, y): (Vec<Vec<f64>>, Vec<f64>) =
        xs.into_iter().zip(ys).filter(|(_, y)| y.is_finite()).unzip();
    Kriging::fit_in(&x, &y, bounds, settings, None)
}

/// The EGO optimiser.
#[derive(Debug, Clone, Default)]
pub struct Ego {
    /// Its settings.
    pub settings: EgoSettings,
}

impl Ego {
    /// EGO with default settings.
    pub fn new() -> Self {
        Ego::default()
    }

    /// Run, and also return the last objective model (unit-box coordinates) of the search.
    /// For a model over the problem's own coordinates use [`fit_objective_model`].
    pub fn run_with_model(&self, driver: &Driver) -> (Result<(), Stop>, Option<Kriging>) {
        let mut session = None;
        let r = self.run_impl(driver, &mut session);
        (r, session.and_then(|s: EgoSession| s.last_objective_model))
    }

    fn run_impl(&self, driver: &Driver, session_out: &mut Option<EgoSession>) -> Result<(), Stop> {
        let bounds = driver.bounds().to_vec();
        let d = bounds.len();
        let seed = self.settings.seed.unwrap_or(driver.settings().seed);
        let mut rng = crate::util::rng(seed, 0xe60);
        let mut settings = self.settings.clone();
        settings.constraint_tolerance = driver.problem().constraint_tolerance();
        let n_init = settings.n_init.unwrap_or((2 * d + 1).max(5)).max(1);
        let mut init: Vec<Vec<f64>> = driver.settings().initial_points.clone();
        if init.len() < n_init {
            for u in latin_hypercube(n_init - init.len(), d, &mut rng) {
                init.push(to_bounds(&u, &bounds));
            }
        }
        *session_out = Some(EgoSession::new(&bounds, settings.clone()));
        driver.evaluate_batch(&init)?;
        let q = settings.batch.unwrap_or(driver.settings().batch_size).max(1);
        let mut local_next = false;
        let mut radius = 0.1;
        loop {
            let (xs, ys, cs) = driver.with_history(history_data);
            let n_ok = ys.iter().filter(|y| y.is_finite()).count();
            if n_ok < 2 {
                // Too little to model: more space filling.
                let pts: Vec<Vec<f64>> =
                    latin_hypercube(q, d, &mut rng).iter().map(|u| to_bounds(u, &bounds)).collect();
                driver.evaluate_batch(&pts)?;
                continue;
            }
            let session = session_out.as_mut().expect("session");
            if settings.composite {
                let problem = driver.problem();
                let rows: Vec<Option<Vec<f64>>> = driver.with_history(|h| {
                    h.records
                        .iter()
                        .map(|r| match &r.result {
                            Ok(e) => problem.objective_components(e),
                            Err(_) => Some(Vec::new()),
                        })
                        .collect()
                });
                session.set_parts(rows.into_iter().collect());
            }
            let best_before = driver.with_history(|h| h.best_index().map(|i| h.records[i].clone()));
            let done = driver.with_history(|h| h.records.len());
            let exploit = settings.exploit_last > 0
                && done + settings.exploit_last >= driver.settings().budget;
            let local = (local_next || exploit) && best_before.as_ref().is_some_and(|b| b.feasible);
            let p = if local {
                let c = best_before.as_ref().map(|b| b.x.clone()).unwrap_or_default();
                session.ask_local(&xs, &ys, &cs, q, &c, radius, &mut rng)
            } else {
                session.ask(&xs, &ys, &cs, q, &mut rng)
            };
            if !local
                && p.feasible_found
                && p.criterion < settings.ei_tolerance * p.y_range.max(1e-300)
            {
                return Ok(());
            }
            driver.evaluate_batch(&p.points)?;
            let best_after = driver.with_history(|h| h.best_index().map(|i| h.records[i].clone()));
            let improved = match (&best_before, &best_after) {
                (Some(a), Some(b)) => b.better_than(a),
                (None, Some(_)) => true,
                _ => false,
            };
            if local {
                radius = if improved { (2.0 * radius).min(0.25) } else { (0.5 * radius).max(1e-4) };
                local_next = false;
            } else {
                local_next = settings.trego && !improved;
            }
        }
    }
}

impl Optimizer for Ego {
    fn name(&self) -> String {
        match self.settings.batch {
            Some(q) if q > 1 => format!("EGO (q = {q})"),
            _ => "EGO".into(),
        }
    }

    fn run(&self, driver: &Driver) -> Result<(), Stop> {
        self.run_impl(driver, &mut None)
    }
}

/// A named optimiser factory: seed to a boxed optimiser.
pub type OptimizerFactory = Box<dyn Fn(u64) -> Box<dyn Optimizer> + Sync + Send>;

/// The surrogate-based optimisers for the benchmark table, as `(name, seed -> optimiser)`:
/// EGO, EGO with batches of 4 (kriging believer), the stochastic RBF method and the
/// trust-region response-surface method, all with default settings.
pub fn surrogate_optimizers() -> Vec<(String, OptimizerFactory)> {
    use super::rbf_opt::{StochasticRbf, StochasticRbfSettings};
    use super::trust_region::{TrustRegion, TrustRegionSettings};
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

/// The test problems of `benchmark::problems`, for the surrogate optimisers' tests.
#[cfg(test)]
pub(crate) mod test_problems {
    pub use crate::benchmark::problems::{Branin, Gramacy};

    /// Evaluations until a feasible record reaches `target` (None if never).
    pub fn evals_to(h: &crate::optim::History, target: f64) -> Option<usize> {
        h.best_so_far().iter().position(|v| *v <= target).map(|i| i + 1)
    }
}

#[cfg(test)]
mod tests {
    use super::test_problems::*;
    use super::*;
    use crate::optim::{optimize, Evaluation, Problem, RunSettings};

    #[test]
    fn ei_of_a_maximum_of_one_part_is_the_closed_form() {
        // One part: EI = s (z Phi(z) + phi(z)), from the body to far in the tail.
        for (mu, s) in [(0.0, 1.0), (3.0, 0.2), (-2.0, 5.0)] {
            for z in [-25.0, -12.0, -6.0, -2.0, -0.5, 0.0, 1.0, 3.0, 8.0] {
                let y = mu + z * s;
                let (lv, dmu, ds) = log_ei_of_max(y, &[mu], &[s]);
                let exact = s.ln() + log_h(z).0;
                assert!((lv - exact).abs() < 1e-7 * exact.abs().max(1.0), "z {z}: {lv} vs {exact}");
                // d ln EI / d mu = -Phi(z) / h(z) / s.
                let e = 1e-6 * s;
                let fd = (log_ei_of_max(y, &[mu + e], &[s]).0
                    - log_ei_of_max(y, &[mu - e], &[s]).0)
                    / (2.0 * e);
                assert!(
                    (dmu[0] - fd).abs() < 1e-4 * fd.abs().max(1.0),
                    "z {z}: {} vs {fd}",
                    dmu[0]
                );
                let fd = (log_ei_of_max(y, &[mu], &[s + e]).0
                    - log_ei_of_max(y, &[mu], &[s - e]).0)
                    / (2.0 * e);
                assert!((ds[0] - fd).abs() < 1e-4 * fd.abs().max(1.0), "z {z}: {} vs {fd}", ds[0]);
            }
        }
    }

    #[test]
    fn ei_of_a_maximum_matches_monte_carlo_and_its_gradient() {
        let mut rng = crate::util::rng(7, 1);
        let cases: [(f64, [f64; 3], [f64; 3]); 3] = [
            (1.0, [0.5, 1.2, -3.0], [1.0, 0.3, 2.0]),
            (0.0, [0.0, 0.0, 0.0], [1.0, 1.0, 1.0]),
            (-1.0, [0.2, -0.5, 0.1], [0.5, 0.8, 0.05]),
        ];
        for (y, mu, s) in cases {
            let n = 400_000;
            let (mut sum, mut sum2) = (0.0, 0.0);
            for _ in 0..n {
                let m = (0..3).map(|j| mu[j] + s[j] * gauss(&mut rng)).fold(f64::MIN, f64::max);
                let v = (y - m).max(0.0);
                sum += v;
                sum2 += v * v;
            }
            let mean = sum / n as f64;
            let se = ((sum2 / n as f64 - mean * mean) / n as f64).sqrt();
            let (lv, dmu, ds) = log_ei_of_max(y, &mu, &s);
            assert!((lv.exp() - mean).abs() < 4.0 * se + 1e-12, "{} vs {mean} +- {se}", lv.exp());
            for j in 0..3 {
                let e = 1e-6;
                let mut a = mu;
                let mut b = mu;
                a[j] += e;
                b[j] -= e;
                let fd = (log_ei_of_max(y, &a, &s).0 - log_ei_of_max(y, &b, &s).0) / (2.0 * e);
                assert!((dmu[j] - fd).abs() < 1e-4 * fd.abs().max(1.0), "{j}: {} vs {fd}", dmu[j]);
                let mut a = s;
                let mut b = s;
                a[j] += e;
                b[j] -= e;
                let fd = (log_ei_of_max(y, &mu, &a).0 - log_ei_of_max(y, &mu, &b).0) / (2.0 * e);
                assert!((ds[j] - fd).abs() < 1e-4 * fd.abs().max(1.0), "{j}: {} vs {fd}", ds[j]);
            }
        }
        // A part far below the others changes nothing: the maximum is the other part's.
        let one = log_ei_of_max(0.3, &[0.0], &[1.0]).0;
        let two = log_ei_of_max(0.3, &[0.0, -40.0], &[1.0, 1.0]).0;
        assert!((one - two).abs() < 1e-9, "{one} vs {two}");
        // Far in the tail the logarithm stays finite and keeps decreasing.
        let far: Vec<f64> = [-10.0, -20.0, -40.0]
            .iter()
            .map(|y| log_ei_of_max(*y, &[0.0, 0.5], &[1.0, 1.0]).0)
            .collect();
        assert!(far.iter().all(|v| v.is_finite()) && far[0] > far[1] && far[1] > far[2], "{far:?}");
    }

    #[test]
    fn log_ei_helpers_are_consistent() {
        for z in [-14.0, -10.5, -9.5, -6.0, -2.0, 0.0, 1.5] {
            let (lh, ratio) = log_h(z);
            // d ln h / dz = Phi / h, by central differences.
            let e = 1e-5;
            let fd = (log_h(z + e).0 - log_h(z - e).0) / (2.0 * e);
            assert!((fd - ratio).abs() < 2e-3 * ratio.abs().max(1.0), "z {z}: {fd} vs {ratio}");
            assert!(lh.is_finite());
            let (lc, r2) = log_cdf(z);
            let fd = (log_cdf(z + e).0 - log_cdf(z - e).0) / (2.0 * e);
            assert!((fd - r2).abs() < 2e-3 * r2.abs().max(1.0), "z {z}: {fd} vs {r2}");
            assert!(lc <= 0.0);
        }
        // Continuity across the switch to the asymptotic forms.
        assert!((log_h(-9.999_999).0 - log_h(-10.000_001).0).abs() < 1e-4);
        assert!((log_cdf(-9.999_999).0 - log_cdf(-10.000_001).0).abs() < 1e-4);
    }

    #[test]
    fn branin_within_budget() {
        let target = 0.397887 + 1e-3;
        let r = optimize(
            &Branin,
            &Ego::new(),
            RunSettings { budget: 40, seed: 1, target: Some(target), ..Default::default() },
        );
        let n = evals_to(&r.history, target);
        assert!(
            n.is_some_and(|n| n <= 40),
            "not reached: best {:?}",
            r.best_record().map(|b| b.f())
        );
    }

    #[test]
    fn batch_of_two_evaluates_two_distinct_points_per_iteration() {
        struct Logged(std::sync::Mutex<Vec<usize>>);
        impl Problem for Logged {
            fn name(&self) -> String {
                "logged".into()
            }
            fn bounds(&self) -> Vec<(f64, f64)> {
                Branin.bounds()
            }
            fn evaluate(&self, x: &[f64]) -> Result<Evaluation, String> {
                Branin.evaluate(x)
            }
            fn evaluate_batch(&self, xs: &[Vec<f64>]) -> Vec<Result<Evaluation, String>> {
                self.0.lock().unwrap().push(xs.len());
                xs.iter().map(|x| self.evaluate(x)).collect()
            }
        }
        let p = Logged(Default::default());
        let ego = Ego { settings: EgoSettings { batch: Some(2), ..Default::default() } };
        let r = optimize(&p, &ego, RunSettings { budget: 15, seed: 3, ..Default::default() });
        let sizes = p.0.lock().unwrap().clone();
        assert_eq!(sizes[0], 5, "initial design");
        assert!(sizes[1..].iter().all(|s| *s == 2), "{sizes:?}");
        for pair in r.history.records[5..].chunks(2) {
            if pair.len() == 2 {
                assert_ne!(pair[0].x, pair[1].x);
            }
        }
    }

    #[test]
    fn q1_equals_sequential_and_is_thread_independent() {
        let s = RunSettings { budget: 14, seed: 5, ..Default::default() };
        let batch1 =
            Ego { settings: EgoSettings { batch: Some(1), trego: false, ..Default::default() } };
        let a = optimize(&Gramacy, &batch1, s.clone());
        // Sequential reference: the same session, one driver.evaluate per point.
        struct Seq;
        impl Optimizer for Seq {
            fn name(&self) -> String {
                "seq".into()
            }
            fn run(&self, d: &Driver) -> Result<(), Stop> {
                let bounds = d.bounds().to_vec();
                let mut rng = crate::util::rng(d.settings().seed, 0xe60);
                let st = EgoSettings {
                    constraint_tolerance: d.problem().constraint_tolerance(),
                    ..Default::default()
                };
                let init: Vec<Vec<f64>> =
                    latin_hypercube(5, 2, &mut rng).iter().map(|u| to_bounds(u, &bounds)).collect();
                for x in &init {
                    d.evaluate(x)?;
                }
                let mut session = EgoSession::new(&bounds, st);
                loop {
                    let (xs, ys, cs) = d.with_history(history_data);
                    let p = session.ask(&xs, &ys, &cs, 1, &mut rng);
                    d.evaluate(&p.points[0])?;
                }
            }
        }
        let b = optimize(&Gramacy, &Seq, s.clone());
        let xa: Vec<_> = a.history.records.iter().map(|r| r.x.clone()).collect();
        let xb: Vec<_> = b.history.records.iter().map(|r| r.x.clone()).collect();
        assert_eq!(xa, xb);
        let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        let c = one.install(|| {
            optimize(
                &Gramacy,
                &Ego { settings: EgoSettings { batch: Some(2), ..Default::default() } },
                s.clone(),
            )
        });
        let d = optimize(
            &Gramacy,
            &Ego { settings: EgoSettings { batch: Some(2), ..Default::default() } },
            s,
        );
        let xc: Vec<_> = c.history.records.iter().map(|r| (r.x.clone(), r.f())).collect();
        let xd: Vec<_> = d.history.records.iter().map(|r| (r.x.clone(), r.f())).collect();
        assert_eq!(xc, xd);
    }

    #[test]
    fn one_dimensional_small_budget() {
        struct Damp;
        impl Problem for Damp {
            fn name(&self) -> String {
                "damp".into()
            }
            fn bounds(&self) -> Vec<(f64, f64)> {
                vec![(2.0, 6.0)]
            }
            fn evaluate(&self, x: &[f64]) -> Result<Evaluation, String> {
                // Smooth, asymmetric, unimodal-ish with a shoulder.
                let t = x[0];
                Ok(Evaluation {
                    objectives: vec![
                        1.0 + (t - 4.3).powi(2) + 0.3 * (3.0 * t).sin() + 0.2 * (t - 2.0),
                    ],
                    ..Default::default()
                })
            }
        }
        // Dense grid optimum.
        let fstar = (0..=40_000)
            .map(|i| Damp.evaluate(&[2.0 + 4.0 * i as f64 / 40_000.0]).unwrap().objectives[0])
            .fold(f64::INFINITY, f64::min);
        for seed in 1..=5 {
            let r = optimize(
                &Damp,
                &Ego::new(),
                RunSettings { budget: 15, seed, ..Default::default() },
            );
            let best = r.best_record().unwrap().f();
            assert!(best <= fstar + 0.02 * fstar.abs(), "seed {seed}: {best} vs {fstar}");
        }
        let r =
            optimize(&Damp, &Ego::new(), RunSettings { budget: 10, seed: 1, ..Default::default() });
        let m =
            fit_objective_model(&r.history, &Damp.bounds(), &KrigingSettings::default()).unwrap();
        let (mean, sd) = m.predict(&r.history.records[0].x);
        assert!((mean - r.history.records[0].f()).abs() < 1e-3 && sd < 1e-2);
    }

    /// The maximum of a rising line and a swinging part that dips under it now and then:
    /// the shape of the peak contact force vs the support damping (the first impact's peak
    /// rises with it, a later impact's swings with the bounce's phase). The minimum sits at
    /// a kink, where the swinging part crosses the line.
    struct MaxOfTwo {
        parts: bool,
    }
    impl MaxOfTwo {
        fn parts_at(t: f64) -> [f64; 2] {
            [1.0 + t, 1.6 + 0.9 * (2.0 * std::f64::consts::PI * 4.0 * t + 0.5).cos()]
        }
    }
    impl Problem for MaxOfTwo {
        fn name(&self) -> String {
            "max of two".into()
        }
        fn bounds(&self) -> Vec<(f64, f64)> {
            vec![(0.0, 1.0)]
        }
        fn evaluate(&self, x: &[f64]) -> Result<Evaluation, String> {
            let [a, b] = Self::parts_at(x[0]);
            let mut outputs = std::collections::BTreeMap::new();
            outputs.insert("a".to_string(), a);
            outputs.insert("b".to_string(), b);
            Ok(Evaluation { objectives: vec![a.max(b)], constraints: vec![], outputs })
        }
        fn objective_components(&self, e: &Evaluation) -> Option<Vec<f64>> {
            self.parts.then(|| vec![e.outputs["a"], e.outputs["b"]])
        }
    }

    #[test]
    fn composite_objective_finds_the_kink_that_one_model_misses() {
        let fstar = (0..=200_000)
            .map(|i| {
                let [a, b] = MaxOfTwo::parts_at(i as f64 / 200_000.0);
                a.max(b)
            })
            .fold(f64::INFINITY, f64::min);
        let errors = |parts: bool| -> Vec<f64> {
            let mut e: Vec<f64> = (1..=7)
                .map(|seed| {
                    let r = optimize(
                        &MaxOfTwo { parts },
                        &Ego::new(),
                        RunSettings { budget: 15, seed, ..Default::default() },
                    );
                    (r.best_record().unwrap().f() - fstar) / fstar
                })
                .collect();
            e.sort_by(f64::total_cmp);
            e
        };
        let (with, without) = (errors(true), errors(false));
        eprintln!("with parts {with:?}\nwithout {without:?}");
        assert!(with[3] < 1e-3, "median error with parts {}", with[3]);
        assert!(with[3] < without[3], "{with:?} vs {without:?}");
        // Without parts (or with the setting off) EGO is the plain method, to the bit.
        let plain = |parts: bool, composite: bool| {
            let ego = Ego { settings: EgoSettings { composite, ..Default::default() } };
            let r = optimize(
                &MaxOfTwo { parts },
                &ego,
                RunSettings { budget: 10, ..Default::default() },
            );
            r.history.records.iter().map(|r| r.x[0]).collect::<Vec<f64>>()
        };
        assert_eq!(plain(false, true), plain(true, false));
    }

    /// A smooth bowl plus a deterministic high-frequency ripple (a rough objective).
    struct Rough;
    impl Problem for Rough {
        fn name(&self) -> String {
            "rough".into()
        }
        fn bounds(&self) -> Vec<(f64, f64)> {
            vec![(0.0, 1.0)]
        }
        fn evaluate(&self, x: &[f64]) -> Result<Evaluation, String> {
            let t = x[0];
            let f = (t - 0.4).powi(2) + 0.05 * (97.0 * t).sin() * (41.0 * t + 1.0).cos();
            Ok(Evaluation { objectives: vec![f], ..Default::default() })
        }
    }

    #[test]
    fn estimated_nugget_smooths_rough_data_and_not_smooth_data() {
        let mut rng = crate::util::rng(7, 1);
        let xs: Vec<Vec<f64>> = latin_hypercube(25, 1, &mut rng);
        let mut fit = |p: &dyn Problem| {
            let ys: Vec<f64> = xs.iter().map(|x| p.evaluate(x).unwrap().objectives[0]).collect();
            let cs = vec![Vec::new(); xs.len()];
            let mut s = EgoSession::new(
                &p.bounds(),
                EgoSettings { estimate_nugget: true, ..Default::default() },
            );
            s.ask(&xs, &ys, &cs, 1, &mut rng);
            s.last_objective_model().unwrap().nugget()
        };
        let rough = fit(&Rough);
        assert!(rough > 1e-3, "rough: nugget {rough}");
        struct Smooth;
        impl Problem for Smooth {
            fn name(&self) -> String {
                "smooth".into()
            }
            fn bounds(&self) -> Vec<(f64, f64)> {
                vec![(0.0, 1.0)]
            }
            fn evaluate(&self, x: &[f64]) -> Result<Evaluation, String> {
                Ok(Evaluation { objectives: vec![(3.0 * x[0]).sin()], ..Default::default() })
            }
        }
        let smooth = fit(&Smooth);
        assert!(smooth < 1e-6, "smooth: nugget {smooth}");
    }

    #[test]
    fn exploitation_phase_stays_near_the_best_point() {
        let ego = Ego {
            settings: EgoSettings { estimate_nugget: true, exploit_last: 4, ..Default::default() },
        };
        let r = optimize(&Rough, &ego, RunSettings { budget: 16, seed: 2, ..Default::default() });
        assert_eq!(r.history.records.len(), 16);
        // Each of the last 4 points lies within the largest TREGO box (0.25) of the best
        // point before it.
        for k in 12..16 {
            let h = History { records: r.history.records[..k].to_vec() };
            let b = &h.records[h.best_index().unwrap()];
            let x = r.history.records[k].x[0];
            assert!((x - b.x[0]).abs() <= 0.25 + 1e-12, "eval {}: {x} vs best {}", k + 1, b.x[0]);
        }
    }

    #[test]
    fn failures_are_avoided() {
        struct Holey;
        impl Problem for Holey {
            fn name(&self) -> String {
                "holey".into()
            }
            fn bounds(&self) -> Vec<(f64, f64)> {
                vec![(0.0, 1.0); 2]
            }
            fn evaluate(&self, x: &[f64]) -> Result<Evaluation, String> {
                if x[0] < 0.3 {
                    return Err("diverged".into());
                }
                Ok(Evaluation {
                    objectives: vec![(x[0] - 0.5).powi(2) + (x[1] - 0.5).powi(2)],
                    ..Default::default()
                })
            }
        }
        let r = optimize(
            &Holey,
            &Ego::new(),
            RunSettings { budget: 25, seed: 2, ..Default::default() },
        );
        let fails_after_init = r.history.records[5..].iter().filter(|r| r.result.is_err()).count();
        assert!(fails_after_init <= 3, "{fails_after_init} failures");
        assert!(r.best_record().unwrap().f() < 1e-3);
    }
}
