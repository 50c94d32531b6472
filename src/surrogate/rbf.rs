//! Radial basis function interpolation with a linear polynomial tail.
//!
//! `s(x) = sum_i lambda_i phi(|x - x_i|) + c_0 + sum_k c_k x_k` with the cubic
//! `phi(r) = r^3` or the thin-plate spline `phi(r) = r^2 ln r`, both conditionally positive
//! definite of order 2, so the interpolation conditions plus the orthogonality conditions
//! `P^T lambda = 0` give the non-singular saddle-point system
//! `[Phi P; P^T 0] [lambda; c] = [y; 0]` whenever the points are unisolvent for linear
//! polynomials (at least `d + 1` points not on a hyperplane). It is solved by LU with partial
//! pivoting. Inputs are scaled to the unit box of the data internally. Because of the tail,
//! linear functions are reproduced exactly.
//!
//! ## References
//! * M. D. Buhmann (2003), Radial Basis Functions, Cambridge University Press.
//! * H.-M. Gutmann (2001), A radial basis function method for global optimization, J. Global
//!   Optim. 19, 201-227.

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use super::{check_data, data_box, SurrogateError};

/// Radial basis function.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum RbfKernel {
    /// `phi(r) = r^3`.
    Cubic,
    /// `phi(r) = r^2 ln r` (0 at r = 0).
    ThinPlate,
}

impl RbfKernel {
    fn phi(self, r: f64) -> f64 {
        match self {
            RbfKernel::Cubic => r * r * r,
            RbfKernel::ThinPlate => {
                if r > 0.0 {
                    r * r * r.ln()
                } else {
                    0.0
                }
            }
        }
    }
}

/// A fitted RBF interpolant.
#[derive(Debug, Clone)]
pub struct Rbf {
    kernel: RbfKernel,
    lo: Vec<f64>,
    scale: Vec<f64>,
    x: Vec<Vec<f64>>,
    lambda: Vec<f64>,
    tail: Vec<f64>,
}

impl Rbf {
    /// Interpolate `ys` at `xs` (needs at least `d + 1` affinely independent points).
    pub fn fit(xs: &[Vec<f64>], ys: &[f64], kernel: RbfKernel) -> Result<Rbf, SurrogateError> {
        let d = check_data(xs, ys, 1)?;
        if xs.len() < d + 1 {
            return Err(SurrogateError::BadData(format!("{} points, need {}", xs.len(), d + 1)));
        }
        let (lo, scale) = data_box(xs);
        let u: Vec<Vec<f64>> =
            xs.iter().map(|x| (0..d).map(|k| (x[k] - lo[k]) / scale[k]).collect()).collect();
        let n = u.len();
        let m = n + d + 1;
        let mut a = DMatrix::zeros(m, m);
        for i in 0..n {
            for j in 0..n {
                a[(i, j)] = kernel.phi(dist(&u[i], &u[j]));
            }
            a[(i, n)] = 1.0;
            a[(n, i)] = 1.0;
            for k in 0..d {
                a[(i, n + 1 + k)] = u[i][k];
                a[(n + 1 + k, i)] = u[i][k];
            }
        }
        let mut b = DVector::zeros(m);
        for (i, y) in ys.iter().enumerate() {
            b[i] = *y;
        }
        let sol = a
            .lu()
            .solve(&b)
            .ok_or_else(|| SurrogateError::Singular("RBF saddle-point system".into()))?;
        if sol.iter().any(|v| !v.is_finite()) {
            return Err(SurrogateError::Singular("RBF saddle-point system".into()));
        }
        Ok(Rbf {
            kernel,
            lo,
            scale,
            x: u,
            lambda: sol.rows(0, n).iter().copied().collect(),
            tail: sol.rows(n, d + 1).iter().copied().collect(),
        })
    }

    /// The interpolant at `x`.
    pub fn predict(&self, x: &[f64]) -> f64 {
        let u = self.unit(x);
        let mut s = self.tail[0] + u.iter().zip(&self.tail[1..]).map(|(a, b)| a * b).sum::<f64>();
        for (xi, l) in self.x.iter().zip(&self.lambda) {
            s += l * self.kernel.phi(dist(&u, xi));
        }
        s
    }

    /// Distance from `x` to the nearest data point, in the model's unit-box coordinates.
    pub fn min_distance(&self, x: &[f64]) -> f64 {
        let u = self.unit(x);
        self.x.iter().map(|xi| dist(&u, xi)).fold(f64::INFINITY, f64::min)
    }

    fn unit(&self, x: &[f64]) -> Vec<f64> {
        x.iter().zip(self.lo.iter().zip(&self.scale)).map(|(v, (l, s))| (v - l) / s).collect()
    }
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pts() -> Vec<Vec<f64>> {
        (0..20)
            .map(|i| vec![(i as f64 * 0.37).fract() * 4.0 - 1.0, (i as f64 * 0.73).fract() * 2.0])
            .collect()
    }

    #[test]
    fn interpolates() {
        let xs = pts();
        let ys: Vec<f64> = xs.iter().map(|x| (x[0] * 2.0).sin() * x[1] + x[0] * x[0]).collect();
        for k in [RbfKernel::Cubic, RbfKernel::ThinPlate] {
            let r = Rbf::fit(&xs, &ys, k).unwrap();
            for (x, y) in xs.iter().zip(&ys) {
                assert!((r.predict(x) - y).abs() < 1e-8, "{k:?}");
            }
            assert!(r.min_distance(&xs[4]) < 1e-12);
        }
    }

    #[test]
    fn reproduces_linear_functions() {
        let xs = pts();
        let lin = |x: &[f64]| 3.0 - 2.0 * x[0] + 0.5 * x[1];
        let ys: Vec<f64> = xs.iter().map(|x| lin(x)).collect();
        for k in [RbfKernel::Cubic, RbfKernel::ThinPlate] {
            let r = Rbf::fit(&xs, &ys, k).unwrap();
            for x in [[0.3, 0.2], [-3.0, 5.0], [2.5, -1.0]] {
                assert!((r.predict(&x) - lin(&x)).abs() < 1e-8, "{k:?} {x:?}");
            }
        }
    }
}
