//! The catcher bearing: a duplex pair of angular-contact ball bearings (paper section 3).
//!
//! * `hertz`: point-contact constants of the ball/race contacts (exact elliptic integrals).
//! * `quasi_static`: the quasi-static model with ball centrifugal force (Eqs. 19-25).
//! * `stiffness_table`: radial and axial stiffness over inner race speed, interpolated.
//! * `drag`: Palmgren's drag torques (Eqs. 14-16).
//!
//! [`BallBearing`] is this module's own input, built by the machine description; the module
//! knows nothing of rotors.

use serde::{Deserialize, Serialize};

/// An isotropic elastic material.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Material {
    /// Density, kg/m^3.
    pub density_kg_per_m3: f64,
    /// Young's modulus, Pa.
    pub youngs_modulus_pa: f64,
    /// Poisson's ratio.
    pub poisson_ratio: f64,
}

/// One catcher bearing: `rows` identical angular-contact rows mounted back to back (DB),
/// preloaded axially. All lengths in metres, angles in radians, forces in newtons.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BallBearing {
    /// Number of rows in the pair (2 for a duplex pair).
    pub rows: usize,
    /// Bore diameter, m.
    pub bore_m: f64,
    /// Outside diameter, m.
    pub outer_diameter_m: f64,
    /// Pitch diameter d_m, m.
    pub pitch_diameter_m: f64,
    /// Balls per row Z.
    pub ball_count: usize,
    /// Ball diameter D, m.
    pub ball_diameter_m: f64,
    /// Inner race groove radius r_i, m.
    pub inner_groove_radius_m: f64,
    /// Outer race groove radius r_o, m.
    pub outer_groove_radius_m: f64,
    /// Free (unloaded) contact angle alpha_0, rad.
    pub free_contact_angle_rad: f64,
    /// Axial preload of the pair, N (each row carries it).
    pub preload_n: f64,
    /// Ball material.
    pub ball: Material,
    /// Race material.
    pub race: Material,
    /// Lubricant kinematic viscosity nu_0, cSt (the unit of Palmgren's formula).
    pub viscosity_cst: f64,
    /// Palmgren load factor f1 (Eq. 14).
    pub drag_load_factor: f64,
    /// Palmgren viscous factor f0 (Eqs. 15-16).
    pub drag_viscous_factor: f64,
}
