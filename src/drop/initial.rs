//! The state at t = 0 of a drop: the MBs let go, the rotor moves laterally at the initial
//! velocity, optionally on the steady synchronous unbalance orbit of the spinning rotor.

use super::state::*;
use crate::machine::Machine;

/// The initial state: the MBs let go at t = 0; every rotor body moves laterally at the
/// initial velocity, nothing moves axially, races at rest. With `initial.state = "at_rest"`
/// (default) the hubs are undeflected; with `"steady_unbalance"` the flywheel and motor start
/// on the steady synchronous orbit of the spinning rotor (see [`steady_unbalance`]).
pub fn initial_state(m: &Machine) -> [f64; N] {
    let mut y = [0.0; N];
    let (vx, vy) = (m.initial.lateral_velocity_x_m_per_s, m.initial.lateral_velocity_y_m_per_s);
    for (x, yy) in [(XR, YR), (XF, YF), (XM, YM)] {
        y[v(x)] = vx;
        y[v(yy)] = vy;
    }
    y[SPIN] = m.initial.spin_angle_deg.to_radians();
    if m.initial.state == "steady_unbalance" {
        let w = m.initial_spin();
        for (k, (x, yy)) in steady_unbalance(m).into_iter().zip([(XR, YR), (XF, YF), (XM, YM)]) {
            // Position Z = (re, im) on the orbit, velocity i w Z.
            y[x] += k.0;
            y[yy] += k.1;
            y[v(x)] += -w * k.1;
            y[v(yy)] += w * k.0;
        }
    }
    y
}

/// The steady synchronous unbalance response of the free spinning rotor in translation, at
/// the initial spin `w` and spin angle `theta`: complex amplitudes (x, y) of the shaft, the
/// flywheel and the motor at t = 0.
///
/// Each body's unbalance force is `M e w^2 e^{i (theta + phase)}` (the model's Appendix A
/// convention), the hubs are `K + i w C` between body and shaft; the shaft carries no
/// external force (the MBs' force on the spinning rotor is neglected against the hubs').
/// Solving `-w^2 M_b Z_b = -(K_b + i w C_b)(Z_b - Z_s) + F_b` for each body and
/// `-w^2 M_s Z_s = sum_b (K_b + i w C_b)(Z_b - Z_s)` for the shaft gives the orbit; tilts
/// and the cross-coupled stiffnesses are left out (the hubs are near the shaft's mass centre),
/// so the start is close to, not exactly on, the model's steady orbit.
pub fn steady_unbalance(m: &Machine) -> [(f64, f64); 3] {
    type C = (f64, f64);
    let mul = |a: C, b: C| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
    let div = |a: C, b: C| {
        let d = b.0 * b.0 + b.1 * b.1;
        ((a.0 * b.0 + a.1 * b.1) / d, (a.1 * b.0 - a.0 * b.1) / d)
    };
    let r = &m.rotor;
    let w = m.initial_spin();
    let theta = m.initial.spin_angle_deg.to_radians();
    let mut den = (-w * w * r.shaft.mass_kg, 0.0); // shaft: -w^2 M_s + sum K~ (1 - K~/D)
    let mut num = (0.0, 0.0);
    let mut parts = Vec::new();
    for b in [&r.flywheel, &r.motor] {
        let k = (b.hub.radial_stiffness_n_per_m, w * b.hub.radial_damping_n_s_per_m);
        let ph = theta + b.unbalance_phase_deg.to_radians();
        let f0 = b.mass_kg * b.unbalance_eccentricity_m * w * w;
        let f = (f0 * ph.cos(), f0 * ph.sin());
        let d = (k.0 - w * w * b.mass_kg, k.1); // K~ - w^2 M_b
                                                // Z_b = (F_b + K~ Z_s) / d; shaft: (-w^2 M_s + K~ - K~^2/d) Z_s = K~ F_b / d (summed).
        let kk = div(mul(k, k), d);
        den = (den.0 + k.0 - kk.0, den.1 + k.1 - kk.1);
        let kf = div(mul(k, f), d);
        num = (num.0 + kf.0, num.1 + kf.1);
        parts.push((k, f, d));
    }
    let zs = div(num, den);
    let body = |(k, f, d): (C, C, C)| {
        let kz = mul(k, zs);
        div((f.0 + kz.0, f.1 + kz.1), d)
    };
    [zs, body(parts[0]), body(parts[1])]
}
