//! Discrete events of a drop, located on the dense output by bisection: the first axial
//! contact with the bottom CB's face and the first radial contact in either CB.

use serde::Serialize;

use super::{RunEnd, Step, Tracker};
use crate::drop::indices::Indices;
use crate::drop::model::Model;
use crate::drop::state::*;
use crate::machine::Machine;

/// Discrete events, located on the dense output.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct Events {
    /// First axial contact with the bottom CB's face, s.
    pub first_axial_contact_s: Option<f64>,
    /// First radial contact in either CB, s.
    pub first_radial_contact_s: Option<f64>,
}

/// Locate the root of `f` on `[a, b]` (f(a) <= 0 < f(b)) by bisection.
pub fn bisect(mut a: f64, mut b: f64, f: impl Fn(f64) -> f64) -> f64 {
    for _ in 0..60 {
        let m = 0.5 * (a + b);
        if f(m) > 0.0 {
            b = m;
        } else {
            a = m;
        }
    }
    0.5 * (a + b)
}

/// Finds the [`Events`] of a run.
pub struct EventTracker<'a> {
    model: &'a Model,
    /// CB radial clearance, m.
    c: f64,
    /// Axial gap at the start, m.
    gap: f64,
    /// CB axial positions (top, bottom), m.
    z_cb: (f64, f64),
    /// What was found so far.
    pub events: Events,
}

impl<'a> EventTracker<'a> {
    /// The tracker of a run of `model` (machine `m`).
    pub fn new(model: &'a Model, m: &Machine) -> Self {
        EventTracker {
            model,
            c: model.contact.c,
            gap: m.initial.axial_gap_m,
            z_cb: model.cb_positions(),
            events: Events::default(),
        }
    }

    /// The larger radial penetration of the two CBs on the dense output at `t`, m.
    fn penetration(&self, s: &Step, t: f64) -> f64 {
        let mut q = [0.0; N];
        for i in [XR, YR, TXR, TYR, XI1, YI1, XI2, YI2] {
            q[i] = s.dense(i, t);
        }
        let (a, b, _, _) = self.model.rotor_at(&q, self.z_cb.0);
        let (p, r, _, _) = self.model.rotor_at(&q, self.z_cb.1);
        let c = self.c;
        ((a - q[XI1]).hypot(b - q[YI1]) - c).max((p - q[XI2]).hypot(r - q[YI2]) - c)
    }
}

impl Tracker for EventTracker<'_> {
    fn step(&mut self, s: &Step) {
        let (ta, tb, gap) = (s.t_prev, s.t, self.gap);
        let ev = &mut self.events;
        if ev.first_axial_contact_s.is_none() && s.y[ZR] - s.y[ZI2] - gap > 0.0 {
            ev.first_axial_contact_s =
                Some(bisect(ta, tb, |t| s.dense(ZR, t) - s.dense(ZI2, t) - gap));
        }
        if self.events.first_radial_contact_s.is_none() && s.contact.radial() {
            let pen = |t: f64| self.penetration(s, t);
            self.events.first_radial_contact_s =
                Some(if pen(ta) > 0.0 { ta } else { bisect(ta, tb, pen) });
        }
    }

    fn finish(&mut self, _end: &RunEnd, _ix: &mut Indices) {}
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bisection_finds_the_sign_change_to_rounding() {
        // A root of a monotone function, and the first crossing of a non-smooth one.
        let r = bisect(0.0, 2.0, |t| t * t - 2.0);
        assert!((r - 2f64.sqrt()).abs() < 1e-15, "{r}");
        let r = bisect(-1.0, 1.0, |t| if t > 0.25 { 1.0 } else { -1.0 });
        assert!((r - 0.25).abs() < 1e-15, "{r}");
    }
}
