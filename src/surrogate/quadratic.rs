//! Quadratic response surfaces and their trust-region step.
//!
//! ## Model
//! `q(x) = c + g^T (x - x0) + (x - x0)^T H (x - x0) / 2` fitted by linear least squares (SVD)
//! about the data's centroid `x0`. The full model has `(d + 1)(d + 2) / 2` coefficients; with
//! fewer points the fit falls back to the diagonal model (`2d + 1` coefficients: no cross
//! terms), then to the linear model (`d + 1`), see [`QuadraticForm`].
//!
//! ## Trust-region step
//! [`qp_step`] solves, with clarabel (an interior-point conic solver),
//! `min_s g^T s + s^T H+ s / 2` subject to `lower <= s <= upper` (the trust region
//! intersected with the bounds, relative to the centre) and linear inequalities
//! `a_i^T s <= b_i` (the constraints' own surrogates linearised at the centre,
//! `c_i(x_c) + grad c_i^T s <= 0`). `H+` is the model Hessian made positive semidefinite by
//! **eigenvalue clipping**: `H = V diag(lambda) V^T` is replaced by
//! `V diag(max(lambda, 0)) V^T`, so the QP is convex; negative curvature is dropped (the
//! step then follows the gradient to the trust-region boundary, where the box bounds it).
//! With `elastic = Some(mu)` the linear constraints are softened by one slack `t >= 0`
//! (`a_i^T s <= b_i + t`, cost `+ mu t`), which keeps the QP feasible when the linearised
//! constraints do not meet the box (an l1 exact-penalty step).
//!
//! ## References
//! * G. E. P. Box, K. B. Wilson (1951), On the experimental attainment of optimum conditions,
//!   J. R. Stat. Soc. B 13, 1-45 (response surfaces).
//! * A. R. Conn, N. I. M. Gould, Ph. L. Toint (2000), Trust-Region Methods, SIAM.
//! * P. J. Goulart, Y. Chen (2024), Clarabel: an interior-point solver for conic programs with
//!   quadratic objectives, arXiv:2405.12762.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
};
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use super::{check_data, SurrogateError};

/// Which terms a fitted quadratic model has.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum QuadraticForm {
    /// All linear, square and cross terms.
    Full,
    /// Linear and square terms only (no interactions).
    Diagonal,
    /// Linear terms only.
    Linear,
}

impl QuadraticForm {
    /// Number of coefficients in dimension `d`.
    pub fn n_terms(self, d: usize) -> usize {
        match self {
            QuadraticForm::Full => (d + 1) * (d + 2) / 2,
            QuadraticForm::Diagonal => 2 * d + 1,
            QuadraticForm::Linear => d + 1,
        }
    }
}

/// A fitted quadratic response surface.
#[derive(Debug, Clone)]
pub struct Quadratic {
    form: QuadraticForm,
    x0: Vec<f64>,
    c: f64,
    g: DVector<f64>,
    h: DMatrix<f64>,
}

fn basis(form: QuadraticForm, z: &[f64]) -> Vec<f64> {
    let d = z.len();
    let mut b = Vec::with_capacity(form.n_terms(d));
    b.push(1.0);
    b.extend_from_slice(z);
    match form {
        QuadraticForm::Full => {
            for i in 0..d {
                for j in i..d {
                    b.push(if i == j { 0.5 * z[i] * z[i] } else { z[i] * z[j] });
                }
            }
        }
        QuadraticForm::Diagonal => b.extend(z.iter().map(|v| 0.5 * v * v)),
        QuadraticForm::Linear => {}
    }
    b
}

impl Quadratic {
    /// Fit the richest model the number of points allows (full, else diagonal, else linear).
    pub fn fit(xs: &[Vec<f64>], ys: &[f64]) -> Result<Quadratic, SurrogateError> {
        let d = check_data(xs, ys, 1)?;
        let form = [QuadraticForm::Full, QuadraticForm::Diagonal, QuadraticForm::Linear]
            .into_iter()
            .find(|f| xs.len() >= f.n_terms(d))
            .ok_or_else(|| {
                SurrogateError::BadData(format!("{} points, need {}", xs.len(), d + 1))
            })?;
        Self::fit_form(xs, ys, form)
    }

    /// Fit a model of the given form by least squares.
    pub fn fit_form(
        xs: &[Vec<f64>],
        ys: &[f64],
        form: QuadraticForm,
    ) -> Result<Quadratic, SurrogateError> {
        let d = check_data(xs, ys, form.n_terms(xs.first().map_or(1, |x| x.len())))?;
        let n = xs.len();
        let x0: Vec<f64> =
            (0..d).map(|k| xs.iter().map(|x| x[k]).sum::<f64>() / n as f64).collect();
        let p = form.n_terms(d);
        let mut a = DMatrix::zeros(n, p);
        for (i, x) in xs.iter().enumerate() {
            let z: Vec<f64> = x.iter().zip(&x0).map(|(a, b)| a - b).collect();
            for (j, v) in basis(form, &z).into_iter().enumerate() {
                a[(i, j)] = v;
            }
        }
        let y = DVector::from_column_slice(ys);
        let coef = a
            .svd(true, true)
            .solve(&y, 1e-12)
            .map_err(|e| SurrogateError::Singular(format!("least squares: {e}")))?;
        let c = coef[0];
        let g = DVector::from_iterator(d, (0..d).map(|k| coef[1 + k]));
        let mut h = DMatrix::zeros(d, d);
        let mut idx = 1 + d;
        match form {
            QuadraticForm::Full => {
                for i in 0..d {
                    for j in i..d {
                        h[(i, j)] = coef[idx];
                        h[(j, i)] = coef[idx];
                        idx += 1;
                    }
                }
            }
            QuadraticForm::Diagonal => {
                for i in 0..d {
                    h[(i, i)] = coef[idx + i];
                }
            }
            QuadraticForm::Linear => {}
        }
        Ok(Quadratic { form, x0, c, g, h })
    }

    /// The form that was fitted.
    pub fn form(&self) -> QuadraticForm {
        self.form
    }

    /// Model value at `x`.
    pub fn predict(&self, x: &[f64]) -> f64 {
        let z = DVector::from_iterator(x.len(), x.iter().zip(&self.x0).map(|(a, b)| a - b));
        self.c + self.g.dot(&z) + 0.5 * z.dot(&(&self.h * &z))
    }

    /// Model gradient at `x`.
    pub fn gradient(&self, x: &[f64]) -> Vec<f64> {
        let z = DVector::from_iterator(x.len(), x.iter().zip(&self.x0).map(|(a, b)| a - b));
        (&self.g + &self.h * z).iter().copied().collect()
    }

    /// Model Hessian (symmetric; zero for the linear form).
    pub fn hessian(&self) -> &DMatrix<f64> {
        &self.h
    }
}

/// `H` with its negative eigenvalues clipped to zero (see the module docs).
pub fn clip_psd(h: &DMatrix<f64>) -> DMatrix<f64> {
    let sym = (h + h.transpose()) * 0.5;
    let eig = sym.symmetric_eigen();
    let lam = DMatrix::from_diagonal(&eig.eigenvalues.map(|l| l.max(0.0)));
    &eig.eigenvectors * lam * eig.eigenvectors.transpose()
}

/// One trust-region step: minimise `g^T s + s^T H+ s / 2` over `lower <= s <= upper` and
/// `a_i^T s <= b_i` for each `(a_i, b_i)` in `cons` (hard constraints, or softened with the
/// penalty `elastic`). `H+` is [`clip_psd`] of `h`. Errors unless clarabel reports
/// `Solved` or `AlmostSolved` (e.g. `PrimalInfeasible` for incompatible hard constraints).
pub fn qp_step(
    g: &[f64],
    h: &DMatrix<f64>,
    lower: &[f64],
    upper: &[f64],
    cons: &[(Vec<f64>, f64)],
    elastic: Option<f64>,
) -> Result<Vec<f64>, SurrogateError> {
    let d = g.len();
    if h.nrows() != d || h.ncols() != d || lower.len() != d || upper.len() != d {
        return Err(SurrogateError::BadData("QP dimensions".into()));
    }
    if lower.iter().zip(upper).any(|(l, u)| l > u || !l.is_finite() || !u.is_finite()) {
        return Err(SurrogateError::BadData("QP box".into()));
    }
    let nv = d + usize::from(elastic.is_some());
    let hp = clip_psd(h);
    let mut p = vec![vec![0.0; nv]; nv];
    for i in 0..d {
        for j in 0..d {
            p[i][j] = hp[(i, j)];
        }
    }
    let mut q: Vec<f64> = g.to_vec();
    if let Some(mu) = elastic {
        q.push(mu);
    }
    let mut a_rows: Vec<Vec<f64>> = Vec::new();
    let mut b: Vec<f64> = Vec::new();
    for k in 0..d {
        let mut r = vec![0.0; nv];
        r[k] = 1.0;
        a_rows.push(r.clone());
        b.push(upper[k]);
        r[k] = -1.0;
        a_rows.push(r);
        b.push(-lower[k]);
    }
    for (a, bi) in cons {
        if a.len() != d {
            return Err(SurrogateError::BadData("constraint dimension".into()));
        }
        let mut r = a.clone();
        if elastic.is_some() {
            r.push(-1.0);
        }
        a_rows.push(r);
        b.push(*bi);
    }
    if elastic.is_some() {
        let mut r = vec![0.0; nv];
        r[d] = -1.0;
        a_rows.push(r);
        b.push(0.0);
    }
    let pm = CscMatrix::from(&p).to_triu();
    let am = CscMatrix::from(&a_rows);
    let cones = [NonnegativeConeT(b.len())];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .build()
        .map_err(|e| SurrogateError::Solver(format!("settings: {e:?}")))?;
    let mut solver = DefaultSolver::new(&pm, &q, &am, &b, &cones, settings)
        .map_err(|e| SurrogateError::Solver(format!("setup: {e:?}")))?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {
            let s: Vec<f64> = solver.solution.x[..d].to_vec();
            // Interior-point solutions may sit a hair outside the box: project.
            Ok(s.iter().zip(lower.iter().zip(upper)).map(|(v, (l, u))| v.clamp(*l, *u)).collect())
        }
        st => Err(SurrogateError::Solver(format!("{st:?}"))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pts(n: usize, d: usize) -> Vec<Vec<f64>> {
        (0..n)
            .map(|i| {
                (0..d).map(|k| ((i * (k + 3)) as f64 * 0.618_033_9).fract() * 2.0 - 1.0).collect()
            })
            .collect()
    }

    #[test]
    fn recovers_exact_quadratic() {
        let f = |x: &[f64]| {
            1.0 + 2.0 * x[0] - x[1] + 3.0 * x[0] * x[0] + 0.5 * x[0] * x[1] + x[1] * x[1]
                - x[2] * x[2]
        };
        let xs = pts(15, 3);
        let ys: Vec<f64> = xs.iter().map(|x| f(x)).collect();
        let q = Quadratic::fit(&xs, &ys).unwrap();
        assert_eq!(q.form(), QuadraticForm::Full);
        for x in [[0.1, 0.2, 0.3], [2.0, -1.0, 0.5]] {
            assert!((q.predict(&x) - f(&x)).abs() < 1e-9);
        }
        let h = q.hessian();
        assert!(
            (h[(0, 0)] - 6.0).abs() < 1e-9
                && (h[(0, 1)] - 0.5).abs() < 1e-9
                && (h[(2, 2)] + 2.0).abs() < 1e-9
        );
        let g = q.gradient(&[0.0, 0.0, 0.0]);
        assert!((g[0] - 2.0).abs() < 1e-9 && (g[1] + 1.0).abs() < 1e-9);
        // Too few points for the full model: diagonal fallback.
        let q = Quadratic::fit(&xs[..8], &ys[..8]).unwrap();
        assert_eq!(q.form(), QuadraticForm::Diagonal);
    }

    #[test]
    fn qp_step_respects_box_and_constraints() {
        // Unconstrained minimiser of |s - (2, 2)|^2 is (2, 2); box [-0.5, 1]^2, and s0 + s1 <= 1.2.
        let g = [-4.0, -4.0];
        let h = DMatrix::from_row_slice(2, 2, &[2.0, 0.0, 0.0, 2.0]);
        let s = qp_step(&g, &h, &[-0.5, -0.5], &[1.0, 1.0], &[], None).unwrap();
        assert!((s[0] - 1.0).abs() < 1e-6 && (s[1] - 1.0).abs() < 1e-6, "{s:?}");
        let cons = vec![(vec![1.0, 1.0], 1.2)];
        let s = qp_step(&g, &h, &[-0.5, -0.5], &[1.0, 1.0], &cons, None).unwrap();
        assert!(s[0] + s[1] <= 1.2 + 1e-7, "{s:?}");
        assert!((s[0] - 0.6).abs() < 1e-5 && (s[1] - 0.6).abs() < 1e-5, "{s:?}");
        // An indefinite Hessian is clipped: the step still stays in the box.
        let hn = DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, 1.0]);
        let s = qp_step(&[0.1, 0.0], &hn, &[-0.3, -0.3], &[0.3, 0.3], &[], None).unwrap();
        assert!((s[0] + 0.3).abs() < 1e-6 && s[1].abs() < 1e-6, "{s:?}");
        // Incompatible hard constraints are an error (status checked); elastic succeeds.
        let bad = vec![(vec![1.0, 0.0], -2.0)];
        assert!(matches!(
            qp_step(&g, &h, &[-0.5, -0.5], &[1.0, 1.0], &bad, None),
            Err(SurrogateError::Solver(_))
        ));
        let s = qp_step(&g, &h, &[-0.5, -0.5], &[1.0, 1.0], &bad, Some(100.0)).unwrap();
        assert!((s[0] + 0.5).abs() < 1e-5, "{s:?}");
    }
}
