//! The residual form of one measurement: how a simulated value is compared with the measured
//! one in the calibration loss.
//!
//! The default is the log residual `ln(max(y / m, RATIO_FLOOR))`: a relative error, right
//! for the outputs that are positive by nature (forces, impulses, speeds, powers, heat). An
//! output that can reach zero or change sign has no relative error there: the minimum air gap
//! closes (the rotor hits the MB stator) and is simulated negative, and the log residual
//! then sits on its floor, flat, one cell worth 9 units of loss that no small step changes.
//! Such a row takes the linear residual `(y - m) / scale` (`scale` in the output's own unit:
//! the difference that counts as one unit of residual, like a factor-e miss of a log cell),
//! which is smooth through zero. Both are multiplied by `sqrt(weight)` like before.
//!
//! In the measurements CSV: an optional column `residual` (`log`, the default when the column
//! is absent or the cell empty, or `linear`) and a column `scale` (required, positive and
//! finite, for a `linear` row; empty for a `log` row). The summary statistics (within 30 %,
//! median |ln ratio|) do not depend on the form.

use serde::{Deserialize, Serialize};

use super::RATIO_FLOOR;

/// How one measurement's residual is formed (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(tag = "form", rename_all = "lowercase")]
pub enum Residual {
    /// `ln(max(simulated / measured, RATIO_FLOOR))`: for positive outputs (the default).
    #[default]
    Log,
    /// `(simulated - measured) / scale`: for outputs that can reach zero or change sign.
    Linear {
        /// The difference (in the output's unit) that counts as one unit of residual.
        scale: f64,
    },
}

impl Residual {
    /// The forms a CSV cell may name.
    pub const FORMS: [&'static str; 2] = ["log", "linear"];

    /// The unweighted residual of `simulated` against `measured`.
    pub fn of(&self, simulated: f64, measured: f64) -> f64 {
        match *self {
            Residual::Log => (simulated / measured).max(RATIO_FLOOR).ln(),
            Residual::Linear { scale } => (simulated - measured) / scale,
        }
    }

    /// From the CSV cells `residual` and `scale` (either may be empty). `Err((field, value,
    /// message))` names the offending cell.
    pub fn parse(form: &str, scale: &str) -> Result<Residual, (&'static str, String, String)> {
        match form {
            "" | "log" => {
                if scale.is_empty() {
                    Ok(Residual::Log)
                } else {
                    Err((
                        "scale",
                        scale.to_string(),
                        "a log residual has no scale (leave it empty, or set residual = linear)"
                            .into(),
                    ))
                }
            }
            "linear" => {
                let s: f64 = scale.parse().map_err(|_| {
                    (
                        "scale",
                        scale.to_string(),
                        "a linear residual needs a number: the difference that counts as one unit"
                            .to_string(),
                    )
                })?;
                if s > 0.0 && s.is_finite() {
                    Ok(Residual::Linear { scale: s })
                } else {
                    Err(("scale", scale.to_string(), "must be a positive, finite number".into()))
                }
            }
            other => Err((
                "residual",
                other.to_string(),
                format!("unknown residual form; known: {}", Residual::FORMS.join(", ")),
            )),
        }
    }

    /// Whether the measured value must be positive (the log form with a positive weight).
    pub fn needs_positive(&self) -> bool {
        matches!(self, Residual::Log)
    }

    /// A short label for reports and the resume key (`log`, `linear/0.05`).
    pub fn label(&self) -> String {
        match self {
            Residual::Log => "log".into(),
            Residual::Linear { scale } => format!("linear/{scale}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_form_is_the_floored_log_ratio_bit_for_bit() {
        for (s, m) in
            [(1.2f64, 1.0f64), (0.183, 0.1849), (3386.0, 3253.0), (-0.059, 0.05), (0.0, 2.0)]
        {
            let old = (s / m).max(RATIO_FLOOR).ln();
            assert_eq!(Residual::Log.of(s, m).to_bits(), old.to_bits());
        }
        assert_eq!(Residual::Log.of(-1.0, 1.0), RATIO_FLOOR.ln());
    }

    #[test]
    fn linear_form_is_smooth_through_zero_and_scaled() {
        let r = Residual::Linear { scale: 0.05 };
        assert!((r.of(-0.059, 0.05) - (-0.109 / 0.05)).abs() < 1e-12);
        assert_eq!(r.of(0.05, 0.05), 0.0);
        // Antisymmetric and linear: equal steps in y give equal steps in r, across y = 0.
        let (a, b, c) = (r.of(-0.01, 0.05), r.of(0.0, 0.05), r.of(0.01, 0.05));
        assert!(((b - a) - (c - b)).abs() < 1e-12 && (b - a - 0.2).abs() < 1e-12);
        assert!((Residual::Linear { scale: 2.0 }.of(3.0, 1.0) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn parse_accepts_the_forms_and_names_bad_cells() {
        assert_eq!(Residual::parse("", ""), Ok(Residual::Log));
        assert_eq!(Residual::parse("log", ""), Ok(Residual::Log));
        assert_eq!(Residual::parse("linear", "0.05"), Ok(Residual::Linear { scale: 0.05 }));
        let e = Residual::parse("quadratic", "").unwrap_err();
        assert_eq!((e.0, e.1.as_str()), ("residual", "quadratic"));
        assert!(e.2.contains("unknown residual form") && e.2.contains("log, linear"), "{}", e.2);
        for bad in ["0", "-0.1", "inf", "NaN"] {
            let e = Residual::parse("linear", bad).unwrap_err();
            assert_eq!((e.0, e.1.as_str()), ("scale", bad));
            assert!(e.2.contains("positive"), "{}", e.2);
        }
        let e = Residual::parse("linear", "").unwrap_err();
        assert!(e.0 == "scale" && e.2.contains("needs a number"), "{e:?}");
        let e = Residual::parse("log", "0.05").unwrap_err();
        assert!(e.0 == "scale" && e.2.contains("has no scale"), "{e:?}");
    }
}
