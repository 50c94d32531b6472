//! The contact peaks of a drop, refined on the dense output, and the MB air gap.
//!
//! PI 1 (peak radial force, per CB and its time), PI 2 (peak axial force) and PI 15 (the
//! smallest MB air gap). A contact peak can fall between two step ends: inside contact steps
//! the dense output is read at the step's ends and 3 interior points, and refined where a
//! sampled curve may top the running peak: the vertex of the parabola through the largest
//! sample and its neighbours, evaluated on the dense output. The radial peak is tracked by
//! the penetration (`F = K s^n` is monotonic: the force is evaluated only when the peak
//! grows), the axial one by the face compression.

use super::{RunEnd, Step, StepContact, Tracker};
use crate::drop::contact::hertz;
use crate::drop::indices::Indices;
use crate::drop::integrator::DenseRow;
use crate::drop::model::Model;
use crate::drop::state::*;
use crate::machine::Machine;

/// The state components the peak curves read ([`ContactPeaks::curves`]): the rotor's
/// lateral position and tilt, the inner races, the face and its rate.
const PROBED: [usize; 12] = [XR, YR, ZR, TXR, TYR, XI1, YI1, XI2, YI2, ZI2, v(ZR), v(ZI2)];

/// The running contact peaks and MB excursion of a run (module docs).
pub struct ContactPeaks<'a> {
    model: &'a Model,
    /// CB radial clearance, m.
    c: f64,
    /// Face stiffness K_c, N/m.
    kc: f64,
    /// Axial gap at the start, m.
    gap: f64,
    /// CB axial positions (top, bottom), m.
    z_cb: (f64, f64),
    /// MB axial positions (top, bottom), m.
    z_mb: (f64, f64),
    /// MB radial clearance, m.
    mb_clearance: f64,
    /// The peak curves at the last step's end.
    last_end: [f64; 3],
    /// Largest squared rotor excursion at the MBs, m^2.
    max_exc2: f64,
    /// Largest penetration in either CB so far, m.
    s_peak: f64,
    /// The same per CB (top, bottom).
    s_peak_cb: [f64; 2],
    peak_radial_n: f64,
    peak_radial_time_s: f64,
    peak_axial_n: f64,
    scratch: [f64; N],
}

impl<'a> ContactPeaks<'a> {
    /// The tracker of a run of `model` (machine `m`) started at `y0`.
    pub fn new(model: &'a Model, m: &Machine, y0: &[f64; N]) -> Self {
        let mut p = ContactPeaks {
            model,
            c: model.contact.c,
            kc: m.face_stiffness(),
            gap: m.initial.axial_gap_m,
            z_cb: model.cb_positions(),
            z_mb: (
                m.geometry.top_magnetic_bearing_position_m,
                m.geometry.bottom_magnetic_bearing_position_m,
            ),
            mb_clearance: m.magnetic_bearing.radial_clearance_m,
            last_end: [0.0; 3],
            max_exc2: 0.0,
            s_peak: 0.0,
            s_peak_cb: [0.0; 2],
            peak_radial_n: 0.0,
            peak_radial_time_s: 0.0,
            peak_axial_n: 0.0,
            scratch: [0.0; N],
        };
        p.last_end = p.curves(y0);
        p
    }

    /// The peak curves at a state: squared rotor-to-race distance at the two CBs and the
    /// face compression (negative: open), or with Hunt-Crossley damping the face force over
    /// K_c while closed.
    fn curves(&self, q: &[f64; N]) -> [f64; 3] {
        let (a, b, _, _) = self.model.rotor_at(q, self.z_cb.0);
        let (p, r, _, _) = self.model.rotor_at(q, self.z_cb.1);
        let (u1, v1) = (a - q[XI1], b - q[YI1]);
        let (u2, v2) = (p - q[XI2], r - q[YI2]);
        let delta = q[ZR] - q[ZI2] - self.gap;
        let face = if delta > 0.0 { self.model.face_force(q) / self.kc } else { delta };
        [u1 * u1 + v1 * v1, u2 * u2 + v2 * v2, face]
    }

    /// Squared rotor excursion at the MBs, the larger of the two, m^2.
    fn excursion2(&self, y: &[f64; N]) -> f64 {
        let (a, b, _, _) = self.model.rotor_at(y, self.z_mb.0);
        let (p, q, _, _) = self.model.rotor_at(y, self.z_mb.1);
        (a * a + b * b).max(p * p + q * q)
    }

    /// The peak curves on the dense output at `t` of the step whose polynomials of the
    /// [`PROBED`] components are `rows` (only the components the curves read).
    fn probe(&mut self, s: &Step, rows: &[DenseRow; PROBED.len()], t: f64) -> [f64; 3] {
        let th = s.theta(t);
        for (&i, row) in PROBED.iter().zip(rows) {
            self.scratch[i] = row.at(th);
        }
        self.curves(&self.scratch)
    }

    /// The step's contact: the forces at its end, and inside contact steps the refined
    /// peaks (module docs). Also follows the MB excursion at the points it reads.
    pub fn search(&mut self, s: &Step) -> StepContact {
        let f = s.forces;
        let c = self.c;
        let mut s_cb = f.s;
        let mut peak_z = f.fcz;
        self.max_exc2 = self.max_exc2.max(self.excursion2(s.y));
        // The ends from the states themselves (the start is the last step's end).
        let end = self.curves(s.y);
        if s_cb[0].max(s_cb[1]) > 0.0 || peak_z > 0.0 || s.dy[Q_IMP1] + s.dy[Q_IMP2] > 0.0 {
            let (ta, tb) = (s.t_prev, s.t);
            let dt = (tb - ta) / 4.0;
            let rows = s.dense_rows(PROBED);
            let mut smp = [[0.0f64; 5]; 3];
            for (k, row) in smp.iter_mut().enumerate() {
                row[0] = self.last_end[k];
                row[4] = end[k];
            }
            for j in 1..4 {
                let v = self.probe(s, &rows, ta + dt * j as f64);
                self.max_exc2 = self.max_exc2.max(self.excursion2(&self.scratch));
                for (row, x) in smp.iter_mut().zip(v) {
                    row[j] = x;
                }
            }
            // What a curve must exceed to raise a peak (each CB its own).
            let r2 = |s: f64| (s.max(0.0) + c).powi(2);
            let thresholds = [
                r2(self.s_peak_cb[0]),
                r2(self.s_peak_cb[1]),
                self.peak_axial_n.max(peak_z) / self.kc,
            ];
            let mut best = [0.0f64; 3];
            for k in 0..3 {
                let v = smp[k];
                let jm = (0..5).fold(0, |m, j| if v[j] > v[m] { j } else { m });
                best[k] = v[jm];
                let jc = jm.clamp(1, 3);
                let (f0, f1, f2) = (v[jc - 1], v[jc], v[jc + 1]);
                let den = f0 - 2.0 * f1 + f2;
                if den < 0.0 {
                    let off = (0.5 * (f0 - f2) / den).clamp(-1.0, 1.0);
                    let top = f1 - 0.125 * (f0 - f2) * (f0 - f2) / den;
                    if top > thresholds[k] && top > best[k] {
                        let w = self.probe(s, &rows, ta + dt * (jc as f64 + off));
                        best[k] = best[k].max(w[k]);
                    }
                }
            }
            for j in 0..2 {
                s_cb[j] = s_cb[j].max(best[j].sqrt() - c);
            }
            if best[2] > 0.0 {
                peak_z = peak_z.max(self.kc * best[2]);
            }
        }
        self.last_end = end;
        StepContact { penetration_m: s_cb, axial_force_n: peak_z }
    }
}

impl Tracker for ContactPeaks<'_> {
    fn step(&mut self, s: &Step) {
        let s_cb = s.contact.penetration_m;
        let s_step = s_cb[0].max(s_cb[1]);
        for (peak, s) in self.s_peak_cb.iter_mut().zip(s_cb) {
            if s > *peak {
                *peak = s;
            }
        }
        if s.contact.radial() && s_step > self.s_peak {
            self.s_peak = s_step;
            let k = &self.model.contact;
            self.peak_radial_n = self.peak_radial_n.max(hertz(k.k, k.n, s_step));
            self.peak_radial_time_s = s.t;
        }
        self.peak_axial_n = self.peak_axial_n.max(s.contact.axial_force_n);
    }

    fn finish(&mut self, _end: &RunEnd, ix: &mut Indices) {
        let k = &self.model.contact;
        let cb_force = |s: f64| if s > 0.0 { hertz(k.k, k.n, s) } else { 0.0 };
        ix.peak_radial_force_n = self.peak_radial_n;
        ix.peak_radial_force_top_n = cb_force(self.s_peak_cb[0]);
        ix.peak_radial_force_bottom_n = cb_force(self.s_peak_cb[1]);
        ix.peak_radial_force_time_s = self.peak_radial_time_s;
        ix.peak_axial_force_n = self.peak_axial_n;
        ix.min_air_gap_mm = (self.mb_clearance - self.max_exc2.sqrt()) * 1e3;
    }
}
