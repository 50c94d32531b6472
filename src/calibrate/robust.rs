//! Robust losses: how each weighted residual enters the calibration loss.
//!
//! With `r_i` a fit cell's weighted residual (`sqrt(w_i)` times its log or linear residual,
//! [`super::residual::Residual`]) and `c` the `robust_scale`, the loss is
//!
//! `L = sum_i c^2 rho((r_i / c)^2)`
//!
//! with `rho(z) = z` for `"none"` (the plain sum of squares, the default), and the robust forms
//! used for nonlinear least squares with outliers (Triggs, McLauchlan, Hartley and Fitzgibbon,
//! *Bundle Adjustment: a Modern Synthesis*, 2000, section 3.4; Huber, *Robust Statistics*,
//! 1981):
//!
//! * `"soft_l1"`: `rho(z) = 2 (sqrt(1 + z) - 1)`, quadratic for |r| << c, linear in |r| beyond;
//! * `"cauchy"`: `rho(z) = ln(1 + z)`, grows only logarithmically;
//! * `"huber"`: `rho(z) = z` for `z <= 1`, `2 sqrt(z) - 1` beyond.
//!
//! Why a calibration wants one: a model has cells it cannot reach at any parameter value (model
//! error, or a misprint in the data). Under the sum of squares such a cell, 0.6 in ln ratio
//! off, pulls on the parameters as hard as 36 cells that are 0.1 off, and the optimum trades
//! many good cells for a slightly better bad one. A robust form keeps the pull of small
//! residuals and caps that of large ones. `c` is the residual size where the change starts:
//! for log residuals a few tenths (`c = 0.2` is a 22 % miss).
//!
//! The Gauss-Newton statistics at the optimum use the iteratively reweighted least-squares
//! form of the same loss: each residual and its Jacobian row scaled by
//! `sqrt(rho'((r_i / c)^2))` ([`RobustLoss::irls_weight`]), so a cell the robust loss
//! discounts also counts less in the standard errors (for `"none"` every weight is 1).

use serde::{Deserialize, Serialize};

/// The robust forms a calibration file may name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RobustKind {
    /// The plain sum of squares.
    #[default]
    None,
    /// `2 (sqrt(1 + z) - 1)`.
    SoftL1,
    /// `ln(1 + z)`.
    Cauchy,
    /// `z` up to 1, `2 sqrt(z) - 1` beyond.
    Huber,
}

impl RobustKind {
    /// The names a file may use.
    pub const NAMES: [&'static str; 4] = ["none", "soft_l1", "cauchy", "huber"];

    /// From a file's value.
    pub fn parse(s: &str) -> Option<RobustKind> {
        match s {
            "none" => Some(RobustKind::None),
            "soft_l1" => Some(RobustKind::SoftL1),
            "cauchy" => Some(RobustKind::Cauchy),
            "huber" => Some(RobustKind::Huber),
            _ => None,
        }
    }

    /// The file's name of the form.
    pub fn name(&self) -> &'static str {
        match self {
            RobustKind::None => "none",
            RobustKind::SoftL1 => "soft_l1",
            RobustKind::Cauchy => "cauchy",
            RobustKind::Huber => "huber",
        }
    }
}

/// A robust form and its scale `c`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobustLoss {
    /// The form.
    pub kind: RobustKind,
    /// The residual size `c` where the form leaves the square.
    pub scale: f64,
}

impl RobustLoss {
    /// The plain sum of squares.
    pub const SQUARES: RobustLoss = RobustLoss { kind: RobustKind::None, scale: 1.0 };

    /// `rho(z)` of the form.
    fn rho(&self, z: f64) -> f64 {
        match self.kind {
            RobustKind::None => z,
            RobustKind::SoftL1 => 2.0 * ((1.0 + z).sqrt() - 1.0),
            RobustKind::Cauchy => z.ln_1p(),
            RobustKind::Huber => {
                if z <= 1.0 {
                    z
                } else {
                    2.0 * z.sqrt() - 1.0
                }
            }
        }
    }

    /// `rho'(z)`.
    fn drho(&self, z: f64) -> f64 {
        match self.kind {
            RobustKind::None => 1.0,
            RobustKind::SoftL1 => 1.0 / (1.0 + z).sqrt(),
            RobustKind::Cauchy => 1.0 / (1.0 + z),
            RobustKind::Huber => {
                if z <= 1.0 {
                    1.0
                } else {
                    1.0 / z.sqrt()
                }
            }
        }
    }

    /// One residual's share of the loss, `c^2 rho((r / c)^2)` (`r^2` for `"none"`, bit for
    /// bit).
    pub fn term(&self, r: f64) -> f64 {
        if self.kind == RobustKind::None {
            return r * r;
        }
        let c = self.scale;
        c * c * self.rho((r / c) * (r / c))
    }

    /// The loss of a set of residuals.
    pub fn total(&self, r: &[f64]) -> f64 {
        r.iter().map(|v| self.term(*v)).sum()
    }

    /// The IRLS weight `rho'((r / c)^2)` of a residual: the factor by which the robust loss's
    /// gradient discounts it against the sum of squares (1 for `"none"`).
    pub fn irls_weight(&self, r: f64) -> f64 {
        if self.kind == RobustKind::None {
            return 1.0;
        }
        let c = self.scale;
        self.drho((r / c) * (r / c))
    }

    /// A label for reports: `sum of squares`, `soft_l1 (c = 0.2)`.
    pub fn label(&self) -> String {
        match self.kind {
            RobustKind::None => "sum of squares".into(),
            k => format!("{} (c = {})", k.name(), self.scale),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn forms(c: f64) -> Vec<RobustLoss> {
        [RobustKind::SoftL1, RobustKind::Cauchy, RobustKind::Huber]
            .into_iter()
            .map(|kind| RobustLoss { kind, scale: c })
            .collect()
    }

    #[test]
    fn every_form_is_the_square_for_small_residuals_and_grows_slower_for_large_ones() {
        for l in forms(0.2) {
            // r << c: c^2 rho(z) = r^2 (1 + O(z)).
            let r = 1e-4;
            assert!((l.term(r) / (r * r) - 1.0).abs() < 1e-6, "{l:?}");
            assert!((l.irls_weight(r) - 1.0).abs() < 1e-6);
            // Far out: far below the square, and monotone.
            let (a, b) = (l.term(1.0), l.term(2.0));
            assert!(a < 0.5 && b > a, "{l:?}: {a} {b}");
            assert!(l.irls_weight(2.0) < 0.11, "{l:?}");
            // Symmetric in r.
            assert_eq!(l.term(-0.7), l.term(0.7));
        }
        assert_eq!(RobustLoss::SQUARES.term(0.3).to_bits(), (0.3f64 * 0.3).to_bits());
        assert_eq!(RobustLoss::SQUARES.irls_weight(5.0), 1.0);
    }

    #[test]
    fn closed_forms_and_the_irls_weight_is_the_derivative() {
        let c = 0.5;
        let [s, ca, h]: [RobustLoss; 3] = forms(c).try_into().unwrap();
        // r = c: z = 1.
        assert!((s.term(c) - c * c * 2.0 * (2f64.sqrt() - 1.0)).abs() < 1e-15);
        assert!((ca.term(c) - c * c * 2f64.ln()).abs() < 1e-15);
        assert!((h.term(c) - c * c).abs() < 1e-15);
        // r = 3c: huber linear, 2 * 3 - 1 = 5 c^2.
        assert!((h.term(3.0 * c) - 5.0 * c * c).abs() < 1e-14);
        // d term / d (r^2) = irls weight, by a central difference in r^2.
        for l in [s, ca, h] {
            for r in [0.1f64, 0.45, 0.55, 1.7] {
                let (e, r2): (f64, f64) = (1e-6, r * r);
                let d = (l.term((r2 + e).sqrt()) - l.term((r2 - e).sqrt())) / (2.0 * e);
                assert!((d - l.irls_weight(r)).abs() < 1e-6, "{l:?} at {r}: {d}");
            }
        }
    }

    #[test]
    fn names_round_trip() {
        for n in RobustKind::NAMES {
            assert_eq!(RobustKind::parse(n).unwrap().name(), n);
        }
        assert!(RobustKind::parse("tukey").is_none());
        assert_eq!(
            RobustLoss { kind: RobustKind::SoftL1, scale: 0.2 }.label(),
            "soft_l1 (c = 0.2)"
        );
    }
}
