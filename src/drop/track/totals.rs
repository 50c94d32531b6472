//! The PIs that need no search: the power maxima at the step ends (PIs 7-9) and the
//! quadratures of the state read at the end of the run (PIs 3-6 and 10-12, the contact time
//! fraction).

use super::{RunEnd, Step, Tracker};
use crate::drop::indices::Indices;
use crate::drop::state::*;
use crate::machine::RPM;

/// The power maxima so far; the rest is read from the final state.
#[derive(Debug, Clone, Copy, Default)]
pub struct Totals {
    drag_w: f64,
    contact_w: f64,
    total_w: f64,
}

impl Tracker for Totals {
    fn step(&mut self, s: &Step) {
        let f = s.forces;
        let p1 = f.pl1[0] + f.pl1[1];
        let p2 = f.pl2[0] + f.pl2[1];
        self.drag_w = self.drag_w.max(p1);
        self.contact_w = self.contact_w.max(p2);
        self.total_w = self.total_w.max(p1 + p2);
    }

    fn finish(&mut self, end: &RunEnd, ix: &mut Indices) {
        let y = end.y;
        ix.max_drag_power_w = self.drag_w;
        ix.max_contact_power_w = self.contact_w;
        ix.max_total_power_w = self.total_w;
        ix.radial_impulse_ns = y[Q_IMP1].max(y[Q_IMP2]);
        ix.axial_impulse_ns = y[Q_IMPZ];
        ix.shaft_speed_drop_rpm = -y[v(SPIN)] / RPM;
        ix.final_race_speed_rpm = y[v(SI1)].max(y[v(SI2)]) / RPM;
        ix.drag_heat_j = y[Q_DRAG1] + y[Q_DRAG2];
        ix.contact_heat_j = y[Q_CONT1] + y[Q_CONT2];
        ix.total_heat_j = ix.drag_heat_j + ix.contact_heat_j;
        ix.contact_time_fraction = y[Q_TCONT] / end.t.max(1e-12);
    }
}
