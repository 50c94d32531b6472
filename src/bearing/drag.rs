//! Palmgren's drag torques of a catcher bearing (paper Eqs. 14-16, as the reference machine
//! fixes them; Palmgren, *Ball and Roller Bearing Engineering*, 3rd ed., 1959, as cited by
//! Harris, *Rolling Bearing Analysis*, ch. on friction).
//!
//! * Load torque, per CB (Eq. 14): `T_dl = f1 F_beta d_m` with
//!   `F_beta = max(0.9 F_ax cot(alpha_0) - 0.1 F_r, F_r)` (Palmgren's equivalent load for
//!   angular-contact ball bearings).
//! * Viscous torque, per row, in N mm with d_m in mm and n in rpm (Eqs. 15-16):
//!   `T_dv = 1e-7 f0 (nu_0 n)^(2/3) d_m^3` if `nu_0 n > 2000`, else `160e-7 f0 d_m^3`;
//!   a CB of `rows` rows has `rows` times it.
//!
//! Torques are returned as magnitudes in N m; the simulator applies them against the race's
//! rotation. The total drag is `T_d = T_dl + T_dv` (paper, after Eq. 16).

use super::hertz::cbrt_pos;
use super::BallBearing;

/// Palmgren's drag model of one catcher bearing, with its constants precomputed so that the
/// torques are cheap to evaluate (no allocation; one `powf`, or one cube root, for the viscous part).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PalmgrenDrag {
    /// f1 d_m, m.
    load_coeff_m: f64,
    /// cot(alpha_0).
    cot_alpha0: f64,
    /// rows 1e-7 f0 nu0^(2/3) d_m[mm]^3 1e-3: multiplies n_rpm^(2/3), gives N m.
    viscous_coeff: f64,
    /// rows 160e-7 f0 d_m[mm]^3 1e-3: the low-speed torque, N m.
    viscous_low_n_m: f64,
    /// Speed (rpm) below which nu_0 n <= 2000.
    threshold_rpm: f64,
    rows: f64,
    /// `n^(2/3)` as the cube root of `n^2` ([`cbrt_pos`]) instead of libm `pow`
    /// (`simulation.power_laws = "fast_drag"` or `"fast"`; [`PalmgrenDrag::with_fast_power`]).
    fast_power: bool,
}

/// rad/s to rpm.
const RAD_S_TO_RPM: f64 = 30.0 / std::f64::consts::PI;

/// Palmgren's equivalent load `F_beta = max(0.9 F_ax cot(alpha_0) - 0.1 F_r, F_r)`, N, from
/// the axial load `f_ax` and radial load `f_r` (magnitudes, N) and `cot(alpha_0)`.
#[inline]
pub fn equivalent_load(f_ax: f64, f_r: f64, cot_alpha0: f64) -> f64 {
    let (f_ax, f_r) = (f_ax.abs(), f_r.abs());
    (0.9 * f_ax * cot_alpha0 - 0.1 * f_r).max(f_r)
}

impl PalmgrenDrag {
    /// The drag model of bearing `b` (its pitch diameter, free contact angle, rows,
    /// viscosity and factors f1, f0).
    pub fn new(b: &BallBearing) -> Self {
        let dm_mm = b.pitch_diameter_m * 1e3;
        let rows = b.rows as f64;
        let f0 = b.drag_viscous_factor;
        let nu = b.viscosity_cst;
        Self {
            load_coeff_m: b.drag_load_factor * b.pitch_diameter_m,
            cot_alpha0: 1.0 / b.free_contact_angle_rad.tan(),
            viscous_coeff: rows * 1e-7 * f0 * nu.powf(2.0 / 3.0) * dm_mm.powi(3) * 1e-3,
            viscous_low_n_m: rows * 160e-7 * f0 * dm_mm.powi(3) * 1e-3,
            threshold_rpm: 2000.0 / nu,
            rows,
            fast_power: false,
        }
    }

    /// The same model with `n^(2/3)` evaluated as the cube root of `n^2` when `fast` (equal
    /// to a few roundings, `2.0 / 3.0` being itself rounded; a third of the cost of `pow`).
    pub fn with_fast_power(self, fast: bool) -> Self {
        Self { fast_power: fast, ..self }
    }

    /// Load torque of the CB, `T_dl = f1 F_beta d_m` (Eq. 14), N m, for the axial load
    /// `f_ax` (the preload, plus the axial contact force at the bottom CB) and the radial
    /// load `f_r`, both N.
    #[inline]
    pub fn load_torque(&self, f_ax: f64, f_r: f64) -> f64 {
        self.load_coeff_m * equivalent_load(f_ax, f_r, self.cot_alpha0)
    }

    /// Viscous torque of the whole CB (all rows) at inner race speed `speed_rad_s` (sign
    /// ignored), Eqs. 15-16, N m.
    #[inline]
    pub fn viscous_torque(&self, speed_rad_s: f64) -> f64 {
        let n = speed_rad_s.abs() * RAD_S_TO_RPM;
        if n > self.threshold_rpm {
            let n_two_thirds = if self.fast_power { cbrt_pos(n * n) } else { n.powf(2.0 / 3.0) };
            self.viscous_coeff * n_two_thirds
        } else {
            self.viscous_low_n_m
        }
    }

    /// Viscous torque of one row in Palmgren's units, N mm, at `n_rpm` (for checks and tables).
    pub fn viscous_torque_per_row_n_mm(&self, n_rpm: f64) -> f64 {
        self.viscous_torque(n_rpm / RAD_S_TO_RPM) / self.rows * 1e3
    }

    /// Total drag torque magnitude `T_dl + T_dv` of the CB, N m.
    #[inline]
    pub fn torque(&self, f_ax: f64, f_r: f64, speed_rad_s: f64) -> f64 {
        self.load_torque(f_ax, f_r) + self.viscous_torque(speed_rad_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viscous_check_figure_at_40000_rpm() {
        let d = PalmgrenDrag::new(&BallBearing::reference());
        let t = d.viscous_torque_per_row_n_mm(40_000.0);
        assert!((t - 55.8).abs() < 0.05, "T_dv per row = {t} N mm");
        // The CB (two rows) in N m, at the same speed given in rad/s.
        let w = 40_000.0 * std::f64::consts::PI / 30.0;
        assert!((d.viscous_torque(w) - 2.0 * t * 1e-3).abs() < 1e-12);
        assert_eq!(d.viscous_torque(-w), d.viscous_torque(w));
    }

    #[test]
    fn fast_viscous_torque_equals_pow_to_rounding() {
        let d = PalmgrenDrag::new(&BallBearing::reference());
        let f = d.with_fast_power(true);
        for rpm in [10.0, 41.0, 100.0, 3686.0, 40_000.0, 46_000.0] {
            let w = rpm / RAD_S_TO_RPM;
            let (a, b) = (d.viscous_torque(w), f.viscous_torque(-w));
            assert!((b / a - 1.0).abs() < 2e-15, "{rpm} rpm: {a} vs {b}");
            assert!((f.torque(88.964, 500.0, w) / d.torque(88.964, 500.0, w) - 1.0).abs() < 2e-15);
        }
    }

    #[test]
    fn viscous_low_speed_branch() {
        let d = PalmgrenDrag::new(&BallBearing::reference());
        // nu0 n = 50 * 30 = 1500 <= 2000: 160e-7 f0 d_m^3 = 160e-7 * 2 * 26^3 = 0.5624 N mm.
        let t = d.viscous_torque_per_row_n_mm(30.0);
        assert!((t - 160e-7 * 2.0 * 26f64.powi(3)).abs() < 1e-12, "{t}");
        assert_eq!(d.viscous_torque_per_row_n_mm(0.0), t);
        assert!(d.viscous_torque_per_row_n_mm(50.0) > t * 0.99);
    }

    #[test]
    fn equivalent_load_branches() {
        let cot = 1.0 / 15f64.to_radians().tan();
        // Preload dominates: 0.9 * 88.964 * cot 15 - 0.1 * 20 = 296.8 N > 20 N.
        let f = equivalent_load(88.964, 20.0, cot);
        assert!((f - (0.9 * 88.964 * cot - 2.0)).abs() < 1e-9 && f > 20.0);
        // Radial load dominates: 0.9 * 88.964 * cot 15 - 100 = 198.8 N < 1000 N.
        assert_eq!(equivalent_load(88.964, 1000.0, cot), 1000.0);
        let d = PalmgrenDrag::new(&BallBearing::reference());
        assert!((d.load_torque(88.964, 1000.0) - 0.0004 * 1000.0 * 0.026).abs() < 1e-15);
        assert!(d.torque(88.964, 0.0, 0.0) > d.load_torque(88.964, 0.0));
    }
}
