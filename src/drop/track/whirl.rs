//! The whirl indices: PIs 13/14 (the whirl rate at t_end), the mean whirl rate over the
//! last 50 ms from the unwrapped contact angle, and the smooth backward-whirl measure (see
//! [`crate::drop::Indices`]).

use super::{RunEnd, Step, Tracker};
use crate::drop::indices::Indices;
use crate::drop::model::Model;
use crate::drop::state::*;
use crate::machine::RPM;

/// The window of the mean whirl rate: the last 50 ms (the whole run if shorter), s.
const WINDOW_S: f64 = 0.05;

/// `a` wrapped into `[-pi, pi)`.
fn wrap(a: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    a - tau * ((a + std::f64::consts::PI) / tau).floor()
}

/// Follows the contact angles over the last window of a run.
pub struct Whirl<'a> {
    model: &'a Model,
    /// CB axial positions (top, bottom), m.
    z_cb: (f64, f64),
    window: f64,
    /// Start of the window, s.
    t_window: f64,
    in_window: bool,
    /// The contact angles at the last step end in the window, rad.
    alpha_prev: [f64; 2],
    /// The unwrapped angle swept in the window, rad.
    alpha_acc: [f64; 2],
    scratch: [f64; N],
}

impl<'a> Whirl<'a> {
    /// The tracker of a run of `model` to `t_end` started at `y0`.
    pub fn new(model: &'a Model, t_end: f64, y0: &[f64; N]) -> Self {
        let window = WINDOW_S.min(t_end);
        let t_window = t_end - window;
        let mut w = Whirl {
            model,
            z_cb: model.cb_positions(),
            window,
            t_window,
            in_window: t_window <= 0.0,
            alpha_prev: [0.0; 2],
            alpha_acc: [0.0; 2],
            scratch: [0.0; N],
        };
        if w.in_window {
            w.alpha_prev = w.alphas(y0);
        }
        w
    }

    /// The contact angles alpha_j of the rotor in the two CBs, rad.
    fn alphas(&self, y: &[f64; N]) -> [f64; 2] {
        let (a, b, _, _) = self.model.rotor_at(y, self.z_cb.0);
        let (p, q, _, _) = self.model.rotor_at(y, self.z_cb.1);
        [(b - y[YI1]).atan2(a - y[XI1]), (q - y[YI2]).atan2(p - y[XI2])]
    }
}

impl Tracker for Whirl<'_> {
    fn step(&mut self, s: &Step) {
        if !self.in_window && s.t >= self.t_window {
            s.dense_all(self.t_window, &mut self.scratch);
            self.alpha_prev = self.alphas(&self.scratch);
            self.in_window = true;
        }
        if self.in_window {
            let a = self.alphas(s.y);
            for ((acc, a), prev) in self.alpha_acc.iter_mut().zip(a).zip(self.alpha_prev) {
                *acc += wrap(a - prev);
            }
            self.alpha_prev = a;
        }
    }

    fn finish(&mut self, end: &RunEnd, ix: &mut Indices) {
        let win = (end.t - self.t_window).max(1e-12).min(self.window);
        ix.mean_whirl_top_rpm = self.alpha_acc[0] / win / RPM;
        ix.mean_whirl_bottom_rpm = self.alpha_acc[1] / win / RPM;
        // PIs 13/14: the whirl rate at t_end (the forces at the last step's end, where the
        // step lands on t_end exactly).
        ix.final_whirl_top_rpm = end.forces.whirl[0] / RPM;
        ix.final_whirl_bottom_rpm = end.forces.whirl[1] / RPM;
        let y = end.y;
        ix.backward_whirl_rpm = 0.5 * (y[Q_BW1] + y[Q_BW2]) / end.t.max(1e-12) / RPM;
    }
}

#[cfg(test)]
mod tests {
    use super::wrap;
    use std::f64::consts::{PI, TAU};

    #[test]
    fn wrap_maps_to_minus_pi_to_pi_and_keeps_the_angle() {
        for k in -3..=3 {
            for a in [-3.0, -1.0, 0.0, 0.5, 3.1] {
                let w = wrap(a + TAU * k as f64);
                assert!((-PI..PI).contains(&w), "{a} + {k} tau -> {w}");
                assert!((w - a).abs() < 1e-12, "{a} + {k} tau -> {w}");
            }
        }
        // The unwrapped step across the branch cut is the short way round.
        assert!((wrap(-3.1 - 3.1) - (TAU - 6.2)).abs() < 1e-12);
    }
}
