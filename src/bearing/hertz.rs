//! Hertz point contact between a ball and a race groove.
//!
//! Two bodies touching at a point, with principal radii of curvature in the rolling direction
//! x and the transverse direction y, have the effective radii
//! `1/R_x = 1/r_ax + 1/r_bx`, `1/R_y = 1/r_ay + 1/r_by` (concave radii negative),
//! the curvature sum `1/R = 1/R_x + 1/R_y` and the curvature difference
//! `F(rho) = (1/R_x - 1/R_y) / (1/R_x + 1/R_y)`. With the effective modulus
//! `E' = 2 / ((1 - nu_a^2)/E_a + (1 - nu_b^2)/E_b)`, Hertz' theory gives
//! (Harris, *Rolling Bearing Analysis*, 4th ed., ch. 6; Hamrock & Dowson, *Ball Bearing
//! Lubrication*, ch. 3):
//!
//! * the ellipticity `k = a/b` (a transverse, b rolling), root of
//!   `F(rho) = [(k^2 + 1) E(e) - 2 K(e)] / [(k^2 - 1) E(e)]`, `e^2 = 1 - 1/k^2`,
//!   with `K`, `E` the complete elliptic integrals of the first and second kind;
//! * the semi-axes `a = (6 k^2 E Q R / (pi E'))^(1/3)`, `b = (6 E Q R / (pi k E'))^(1/3)`;
//! * the approach `delta = K (9/(2 E R) (Q / (pi k E'))^2)^(1/3)`, i.e. `Q = K_c delta^1.5`
//!   with `K_c = pi k E' sqrt(2 E R / (9 K^3))`;
//! * the maximum pressure `p_max = 3 Q / (2 pi a b)`.
//!
//! The elliptic integrals are computed exactly with the arithmetic-geometric mean
//! (Abramowitz & Stegun 17.6.1-17.6.4). [`HertzContact::hamrock_brewe`] gives the usual
//! curve fits (Hamrock & Brewe, ASME J. Lubr. Technol. 105, 1983) for cross-checks.
//!
//! For a ball of diameter D in a groove of radius r at contact angle alpha in a bearing of
//! pitch diameter d_m, with `gamma = D cos(alpha)/d_m` (Harris ch. 2):
//! inner race `1/R_x = 2/D + 2/D gamma/(1-gamma)`, outer race `1/R_x = 2/D - 2/D gamma/(1+gamma)`,
//! both `1/R_y = 2/D - 1/r`.
//!
//! Also the fast positive roots the simulator's power laws use ([`cbrt_pos`],
//! [`ninth_root_pos`]): Newton-type iterations, each step Halley's for `y^k = x`
//! (`y <- y ((k-1) y^k + (k+1) x) / ((k+1) y^k + (k-1) x)`, cubic convergence).

use super::{BallBearing, BearingError, Material};
use std::f64::consts::PI;

/// Cube root of a positive finite number to full double precision: an exponent-bit
/// estimate (about 3% off) refined by three Halley steps `y <- y (y^3 + 2x) / (2 y^3 + x)`
/// (cubic convergence: 3e-2, 1e-5, 1e-15, below rounding). About 4x faster than `f64::cbrt`
/// on this toolchain, whose software cube root was a third of the simulator's time.
#[inline]
pub fn cbrt_pos(x: f64) -> f64 {
    if !(x > 0.0 && x.is_normal()) {
        return x.cbrt();
    }
    let mut y = f64::from_bits(x.to_bits() / 3 + 0x2A9F_7893_782D_A1CE);
    for _ in 0..3 {
        let y3 = y * y * y;
        y *= (y3 + 2.0 * x) / (2.0 * y3 + x);
    }
    y
}

/// Ninth root of a positive finite number to full double precision: an exponent-bit
/// estimate (under 4% off) refined by three Halley steps for `y^9 = x`,
/// `y <- y (4 y^9 + 5 x) / (5 y^9 + 4 x)` (cubic convergence, error constant 20/3:
/// 4e-2, 4e-4, 4e-10, below rounding). Half the divisions of two [`cbrt_pos`] calls.
#[inline]
pub fn ninth_root_pos(x: f64) -> f64 {
    if !(x > 0.0 && x.is_normal()) {
        return x.cbrt().cbrt();
    }
    // (1023 - 1023/9) in the exponent field, less a shift that centres the estimate's error.
    let mut y = f64::from_bits(x.to_bits() / 9 + 0x38D4_9555_5555_5600);
    for _ in 0..3 {
        let y2 = y * y;
        let y4 = y2 * y2;
        let y9 = y4 * y4 * y;
        y *= (4.0 * y9 + 5.0 * x) / (5.0 * y9 + 4.0 * x);
    }
    y
}

/// Complete elliptic integrals `(K(m), E(m))` of parameter `m = e^2` (`0 <= m < 1`), by the
/// arithmetic-geometric mean (Abramowitz & Stegun 17.6.1-17.6.4):
/// `K = pi / (2 AGM(1, sqrt(1-m)))`, `E = K (1 - sum_n 2^(n-1) c_n^2)` with `c_0^2 = m`.
/// Returns NaN outside `[0, 1)`.
pub fn elliptic_integrals(m: f64) -> (f64, f64) {
    if !(0.0..1.0).contains(&m) {
        return (f64::NAN, f64::NAN);
    }
    let mut a = 1.0_f64;
    let mut b = (1.0 - m).sqrt();
    let mut sum = 0.5 * m; // 2^(-1) c_0^2
    let mut pow2 = 0.5;
    for _ in 0..40 {
        let c = 0.5 * (a - b);
        pow2 *= 2.0;
        sum += pow2 * c * c;
        let an = 0.5 * (a + b);
        b = (a * b).sqrt();
        a = an;
        if c.abs() <= 1e-17 * a {
            break;
        }
    }
    let k = PI / (2.0 * a);
    (k, k * (1.0 - sum))
}

/// Effective modulus `E' = 2 / ((1 - nu_a^2)/E_a + (1 - nu_b^2)/E_b)`, Pa.
pub fn effective_modulus(a: &Material, b: &Material) -> f64 {
    2.0 / ((1.0 - a.poisson_ratio.powi(2)) / a.youngs_modulus_pa
        + (1.0 - b.poisson_ratio.powi(2)) / b.youngs_modulus_pa)
}

/// Which race a ball touches.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Race {
    /// The inner race (convex in the rolling direction).
    Inner,
    /// The outer race (concave in the rolling direction).
    Outer,
}

/// Effective radii `(R_x, R_y)` of the ball/`race` contact at contact angle `alpha` (rad), m.
/// `R_x` is in the rolling direction; a conforming groove makes `R_y >> R_x`.
pub fn race_contact_radii(b: &BallBearing, race: Race, alpha: f64) -> (f64, f64) {
    let d = b.ball_diameter_m;
    let gamma = d * alpha.cos() / b.pitch_diameter_m;
    let (rho_x, groove) = match race {
        Race::Inner => (2.0 / d + 2.0 / d * gamma / (1.0 - gamma), b.inner_groove_radius_m),
        Race::Outer => (2.0 / d - 2.0 / d * gamma / (1.0 + gamma), b.outer_groove_radius_m),
    };
    let rho_y = 2.0 / d - 1.0 / groove;
    (1.0 / rho_x, 1.0 / rho_y)
}

/// The constants of one elliptical Hertz contact: everything that does not depend on the load.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzContact {
    /// Effective radius in the rolling direction R_x, m.
    pub rx_m: f64,
    /// Effective radius in the transverse direction R_y, m.
    pub ry_m: f64,
    /// Effective modulus E', Pa.
    pub effective_modulus_pa: f64,
    /// Ellipticity k = a/b.
    pub ellipticity: f64,
    /// Complete elliptic integral of the first kind K(e) (or its fit).
    pub elliptic_k: f64,
    /// Complete elliptic integral of the second kind E(e) (or its fit).
    pub elliptic_e: f64,
    /// Load-deflection constant K_c of `Q = K_c delta^1.5`, N/m^1.5.
    pub stiffness: f64,
    /// `a = a_coeff Q^(1/3)`: transverse semi-axis per cube root of load, m/N^(1/3).
    pub a_coeff: f64,
    /// `b = b_coeff Q^(1/3)`: rolling-direction semi-axis per cube root of load, m/N^(1/3).
    pub b_coeff: f64,
}

impl HertzContact {
    fn from_ellipse(rx: f64, ry: f64, e_eff: f64, k: f64, ek: f64, ee: f64) -> Self {
        let r = 1.0 / (1.0 / rx + 1.0 / ry);
        let stiffness = PI * k * e_eff * (2.0 * ee * r / (9.0 * ek.powi(3))).sqrt();
        let a_coeff = (6.0 * k * k * ee * r / (PI * e_eff)).cbrt();
        let b_coeff = (6.0 * ee * r / (PI * k * e_eff)).cbrt();
        Self {
            rx_m: rx,
            ry_m: ry,
            effective_modulus_pa: e_eff,
            ellipticity: k,
            elliptic_k: ek,
            elliptic_e: ee,
            stiffness,
            a_coeff,
            b_coeff,
        }
    }

    /// Exact Hertz constants: the ellipticity is the root of the curvature-difference
    /// equation (module docs), found by bisection on ln k with exact elliptic integrals.
    /// Needs `0 < R_x <= R_y` (finite, positive) and `E' > 0`.
    pub fn exact(rx: f64, ry: f64, e_eff: f64) -> Result<Self, BearingError> {
        if !(rx.is_finite() && ry.is_finite() && rx > 0.0 && ry >= rx && e_eff > 0.0) {
            return Err(BearingError::InvalidInput(format!(
                "Hertz contact needs 0 < R_x <= R_y and E' > 0, got R_x = {rx}, R_y = {ry}, \
                 E' = {e_eff}"
            )));
        }
        let f_rho = (1.0 / rx - 1.0 / ry) / (1.0 / rx + 1.0 / ry);
        if f_rho < 1e-12 {
            // Circular contact: k = 1, K = E = pi/2.
            return Ok(Self::from_ellipse(rx, ry, e_eff, 1.0, PI / 2.0, PI / 2.0));
        }
        // g(k) = [(k^2+1)E - 2K]/[(k^2-1)E] rises monotonically from 0 (k=1) to 1 (k->inf).
        let g = |k: f64| {
            let m = 1.0 - 1.0 / (k * k);
            let (ek, ee) = elliptic_integrals(m);
            ((k * k + 1.0) * ee - 2.0 * ek) / ((k * k - 1.0) * ee)
        };
        let guess = 1.0339 * (ry / rx).powf(0.636);
        let (mut lo, mut hi) = ((guess * 0.5).max(1.0 + 1e-9).ln(), (guess * 2.0).ln());
        while g(hi.exp()) < f_rho && hi < 20.0 {
            hi += 1.0;
        }
        while g(lo.exp()) > f_rho && lo > 1e-9 {
            lo *= 0.5;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if g(mid.exp()) < f_rho {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo < 1e-15 {
                break;
            }
        }
        let k = (0.5 * (lo + hi)).exp();
        let (ek, ee) = elliptic_integrals(1.0 - 1.0 / (k * k));
        Ok(Self::from_ellipse(rx, ry, e_eff, k, ek, ee))
    }

    /// Hamrock-Brewe curve fits: `k = 1.0339 (R_y/R_x)^0.636`, `E = 1.0003 + 0.5968 R_x/R_y`,
    /// `K = 1.5277 + 0.6023 ln(R_y/R_x)`. For cross-checks only.
    pub fn hamrock_brewe(rx: f64, ry: f64, e_eff: f64) -> Self {
        let k = 1.0339 * (ry / rx).powf(0.636);
        let ee = 1.0003 + 0.5968 * rx / ry;
        let ek = 1.5277 + 0.6023 * (ry / rx).ln();
        Self::from_ellipse(rx, ry, e_eff, k, ek, ee)
    }

    /// The exact contact of a ball with `race` of bearing `b` at contact angle `alpha`.
    pub fn for_race(b: &BallBearing, race: Race, alpha: f64) -> Result<Self, BearingError> {
        let (rx, ry) = race_contact_radii(b, race, alpha);
        Self::exact(rx, ry, effective_modulus(&b.ball, &b.race))
    }

    /// Normal load `Q = K_c delta^1.5` for an approach `delta` (m); zero when `delta <= 0`.
    pub fn load(&self, delta: f64) -> f64 {
        if delta > 0.0 {
            self.stiffness * delta * delta.sqrt()
        } else {
            0.0
        }
    }

    /// Contact ellipse semi-axes `(a, b)` (transverse, rolling), m, under load `q` (N).
    pub fn semi_axes(&self, q: f64) -> (f64, f64) {
        let c = q.max(0.0).cbrt();
        (self.a_coeff * c, self.b_coeff * c)
    }

    /// Maximum Hertz pressure `3 Q / (2 pi a b)`, Pa, under load `q` (N).
    pub fn max_pressure(&self, q: f64) -> f64 {
        let (a, b) = self.semi_axes(q);
        if a > 0.0 {
            1.5 * q / (PI * a * b)
        } else {
            0.0
        }
    }
}

/// Series combination of two contacts in one load path, `K_n = (K_i^(-2/3) + K_o^(-2/3))^(-3/2)`
/// (Harris): the constant of `Q = K_n (delta_i + delta_o)^1.5`.
pub fn series_stiffness(k_inner: f64, k_outer: f64) -> f64 {
    (k_inner.powf(-2.0 / 3.0) + k_outer.powf(-2.0 / 3.0)).powf(-1.5)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_roots_are_exact_to_rounding() {
        for x in [1e-300, 1e-20, 3.7e-9, 0.5, 1.0, 2.0, 27.0, 1e5, 8.9e150, 1e300] {
            let y = cbrt_pos(x);
            assert!((y / x.cbrt() - 1.0).abs() < 4e-16, "{x}: {y} vs {}", x.cbrt());
            let z = ninth_root_pos(x);
            // Against the ninth power (exact to a few roundings), not against powf(1/9),
            // whose exponent 1/9 is itself rounded.
            let z9 = z.powi(9);
            assert!((z9 / x - 1.0).abs() < 2e-15, "{x}: {z}^9 = {z9}");
        }
        assert_eq!(cbrt_pos(0.0), 0.0);
        assert_eq!(ninth_root_pos(0.0), 0.0);
        assert!((ninth_root_pos(512.0) - 2.0).abs() <= 2.0 * f64::EPSILON);
    }

    #[test]
    fn elliptic_integrals_known_values() {
        // A&S table 17.1 / 17.2: K(0.5) = 1.854074677301372, E(0.5) = 1.350643881047675.
        let (k, e) = elliptic_integrals(0.5);
        assert!((k - 1.854_074_677_301_372).abs() < 1e-14, "K(0.5) = {k}");
        assert!((e - 1.350_643_881_047_675).abs() < 1e-14, "E(0.5) = {e}");
        let (k0, e0) = elliptic_integrals(0.0);
        assert!((k0 - PI / 2.0).abs() < 1e-15 && (e0 - PI / 2.0).abs() < 1e-15);
        // K(0.99) = 3.695637362989875, E(0.99) = 1.015993545025224.
        let (k, e) = elliptic_integrals(0.99);
        assert!((k - 3.695_637_362_989_875).abs() < 1e-12, "K(0.99) = {k}");
        assert!((e - 1.015_993_545_025_224).abs() < 1e-12, "E(0.99) = {e}");
        assert!(elliptic_integrals(1.0).0.is_nan());
    }

    #[test]
    fn exact_ellipticity_solves_the_curvature_equation() {
        let c = HertzContact::exact(1.7e-3, 40e-3, 2.3e11).unwrap();
        let k = c.ellipticity;
        let (ek, ee) = elliptic_integrals(1.0 - 1.0 / (k * k));
        let g = ((k * k + 1.0) * ee - 2.0 * ek) / ((k * k - 1.0) * ee);
        let f = (1.0 / 1.7e-3 - 1.0 / 40e-3) / (1.0 / 1.7e-3 + 1.0 / 40e-3);
        assert!((g - f).abs() < 1e-12, "g = {g}, F = {f}");
        assert!(k > 1.0);
    }

    #[test]
    fn hertz_matches_hamrock_brewe_on_the_reference_contacts() {
        let b = BallBearing::reference();
        let e_eff = effective_modulus(&b.ball, &b.race);
        for race in [Race::Inner, Race::Outer] {
            let (rx, ry) = race_contact_radii(&b, race, b.free_contact_angle_rad);
            let ex = HertzContact::exact(rx, ry, e_eff).unwrap();
            let hb = HertzContact::hamrock_brewe(rx, ry, e_eff);
            let dk = (ex.stiffness / hb.stiffness - 1.0).abs();
            let q = 20.0;
            let dp = (ex.max_pressure(q) / hb.max_pressure(q) - 1.0).abs();
            assert!(dk < 0.015, "{race:?}: K exact {} vs HB {}", ex.stiffness, hb.stiffness);
            assert!(dp < 0.015, "{race:?}: p_max exact vs HB differ by {dp}");
        }
    }

    #[test]
    fn load_deflection_and_pressure_are_consistent() {
        let b = BallBearing::reference();
        let c = HertzContact::for_race(&b, Race::Inner, b.free_contact_angle_rad).unwrap();
        // Q = K delta^1.5 and delta = K (9/(2 E R) (Q/(pi k E'))^2)^(1/3) agree.
        let q = 50.0;
        let r = 1.0 / (1.0 / c.rx_m + 1.0 / c.ry_m);
        let delta = c.elliptic_k
            * (9.0 / (2.0 * c.elliptic_e * r)
                * (q / (PI * c.ellipticity * c.effective_modulus_pa)).powi(2))
            .cbrt();
        assert!((c.load(delta) / q - 1.0).abs() < 1e-12);
        assert_eq!(c.load(-1e-6), 0.0);
        // Integral of the ellipsoidal pressure equals the load: (2/3) pi a b p_max = Q.
        let (a, bb) = c.semi_axes(q);
        assert!((2.0 / 3.0 * PI * a * bb * c.max_pressure(q) / q - 1.0).abs() < 1e-12);
        assert!(a > bb, "a (transverse) must be the major axis");
    }

    #[test]
    fn bad_radii_are_an_error_not_a_panic() {
        assert!(HertzContact::exact(f64::NAN, 1.0, 1.0).is_err());
        assert!(HertzContact::exact(2.0, 1.0, 1.0).is_err());
    }
}
