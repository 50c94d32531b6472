//! The acquisition of EGO: the normal distribution in logarithms (robust far in the lower
//! tail), the expected improvement of one model ([`log_expected_improvement`], also ParEGO's)
//! and of the maximum of several ([`log_ei_of_max`]), the constrained and failure-aware
//! criterion over the fitted models, and the infill search that maximises it (random and
//! perturbed candidates, then projected gradient ascent), all in the unit box.
//!
//! `Phi` comes from [`crate::util::erfc`] (about 1e-14 relative accuracy, smooth).

use rand::Rng as _;

use super::EgoSettings;
use crate::surrogate::kriging::{Kriging, Prediction};
use crate::util::Rng;

// Normal distribution helpers, robust in the lower tail.

const SQRT_2PI_LN: f64 = 0.918_938_533_204_672_7; // ln sqrt(2 pi)

fn norm_cdf(z: f64) -> f64 {
    0.5 * crate::util::erfc(-z / std::f64::consts::SQRT_2)
}

fn norm_pdf(z: f64) -> f64 {
    (-0.5 * z * z - SQRT_2PI_LN).exp()
}

/// `ln EI` below `y_min` of a normal prediction `(mean, sd)`, `sd > 0`: `ln sd + ln h(z)` with
/// `z = (y_min - mean) / sd` and `h(z) = z Phi(z) + phi(z)` (Jones, Schonlau & Welch 1998), with
/// the asymptotic form of `h` below `z = -10`, so that far in the tail candidates stay
/// comparable where the EI itself underflows (the log-EI idea of Ament et al. 2023).
pub fn log_expected_improvement(y_min: f64, mean: f64, sd: f64) -> f64 {
    sd.ln() + log_h((y_min - mean) / sd).0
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

// The acquisition.

/// The fitted models of one infill search, all in unit-box coordinates.
pub(super) struct Models {
    /// The objective's model (`None` before a feasible point exists).
    pub obj: Option<Kriging>,
    /// Models of the parts of a composite objective (empty: the objective as a whole).
    pub parts: Vec<Kriging>,
    /// One model per constraint `g_i <= tol`.
    pub cons: Vec<Kriging>,
    /// The failure classifier (labels `+1` failed, `-1` succeeded).
    pub fail: Option<Kriging>,
    /// The EI's incumbent (`None`: no feasible point, the criterion is the PoF alone).
    pub y_min: Option<f64>,
    /// Feasibility tolerance of the constraints.
    pub tol: f64,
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
    pub(super) fn log_acq(&self, u: &[f64], grad: bool) -> (f64, Vec<f64>) {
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

    /// The infill search: maximise the log criterion in the box `[lo, hi]` of the unit box;
    /// returns `(value, unit point)`. Candidates are `settings.n_candidates` uniform points
    /// and Gaussian perturbations of the three best successful points `su` by `sy` (lower
    /// is better); the best few start [`ascend`]; a point closer than `1e-6` to one of
    /// `taken` is never returned (a uniform random point when everything is).
    pub(super) fn search(
        &self,
        settings: &EgoSettings,
        (lo, hi): (&[f64], &[f64]),
        su: &[Vec<f64>],
        sy: &[f64],
        taken: &[Vec<f64>],
        rng: &mut Rng,
    ) -> (f64, Vec<f64>) {
        let models = self;
        let d = lo.len();
        let n_cand = if settings.n_candidates == 0 { 200 + 50 * d } else { settings.n_candidates };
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
                            let g = crate::util::normal(rng);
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
            if starts.len() >= settings.n_local.max(1) {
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
            starts.iter().map(|s| ascend(models, s, settings.local_iters, lo, hi)).collect();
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

#[cfg(test)]
mod tests {
    use super::*;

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
                let m = (0..3)
                    .map(|j| mu[j] + s[j] * crate::util::normal(&mut rng))
                    .fold(f64::MIN, f64::max);
                let v = (y - m).max(0.0);
                sum += v;
                sum2 += v * v;
            }
            let mean = sum / n as f64;
            let se = ((sum2 / n as f64 - mean * mean) / n as f64).sqrt();
            let (lv, dmu, ds) = log_ei_of_max(y, &mu, &s);
            assert!((lv.exp() - mean).abs() < 4.0 * se + 1e-12, "{} vs {mean} +- {se}", lv.exp());
            // Central differences in mu_j (of_mu) or s_j.
            let central = |j: usize, of_mu: bool| {
                let e = 1e-6;
                let at = |h: f64| {
                    let (mut m, mut sd) = (mu, s);
                    if of_mu {
                        m[j] += h;
                    } else {
                        sd[j] += h;
                    }
                    log_ei_of_max(y, &m, &sd).0
                };
                (at(e) - at(-e)) / (2.0 * e)
            };
            for j in 0..3 {
                for (g, of_mu) in [(dmu[j], true), (ds[j], false)] {
                    let fd = central(j, of_mu);
                    assert!((g - fd).abs() < 1e-4 * fd.abs().max(1.0), "{j} {of_mu}: {g} vs {fd}");
                }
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
    fn log_expected_improvement_is_the_closed_form_and_finite_in_the_tail() {
        for (mean, sd, y) in [(0.0, 1.0, 0.0), (1.0, 0.5, 0.2), (-2.0, 3.0, 1.0)] {
            let z: f64 = (y - mean) / sd;
            let ei = sd * (z * norm_cdf(z) + norm_pdf(z));
            let lv = log_expected_improvement(y, mean, sd);
            assert!((lv - ei.ln()).abs() < 1e-12, "{lv} vs {}", ei.ln());
            assert!((lv - log_ei_of_max(y, &[mean], &[sd]).0).abs() < 1e-7);
        }
        // Grows with the standard deviation and as the mean drops; finite far in the tail.
        assert!(log_expected_improvement(0.0, 0.0, 1.0) > log_expected_improvement(0.0, 0.0, 0.5));
        assert!(log_expected_improvement(0.0, -1.0, 1.0) > log_expected_improvement(0.0, 0.0, 1.0));
        let far = log_expected_improvement(0.0, 30.0, 1.0);
        assert!(far.is_finite() && far < log_expected_improvement(0.0, 20.0, 1.0));
    }
}
