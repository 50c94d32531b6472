//! Running a drop: initial state, the integration loop, divergence checks, index tracking,
//! the time history and the energy account.

use std::time::Instant;

use serde::Serialize;

use super::contact::hertz;
use super::indices::Indices;
pub use super::initial::{initial_state, steady_unbalance};
use super::integrator::{Counters, Method, Settings, StepFailure, Stepper, System};
use super::life::{self, LifeSample, LifeSummary, LifeTracker};
use super::model::{CbStiffness, EnergyTerms, Forces, Model};
use super::state::*;
use super::stiff::RaceJacobian;
use crate::bearing::stiffness_table::StiffnessTable;
use crate::machine::{Machine, RPM};

/// How a run ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum RunStatus {
    /// Reached the end time.
    Completed,
    /// Stopped early: the time and the reason.
    Failed {
        /// Simulated time of the failure, s.
        t: f64,
        /// What happened.
        reason: String,
    },
}

/// Solver work and time.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct SolverStats {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps.
    pub rejected_steps: u64,
    /// RHS evaluations.
    pub rhs_evaluations: u64,
    /// Wall time of the integration, s.
    pub wall_seconds: f64,
    /// Simulated time, s.
    pub simulated_seconds: f64,
}

/// The energy account (paper Fig. 18).
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct EnergyAccount {
    /// Drop of the rotor's kinetic + potential energy (plus the work the unbalance forces
    /// put in), J.
    pub rotor_energy_drop_j: f64,
    /// What went into race kinetic energy, springs, dampers, hubs and heat, J.
    pub accounted_j: f64,
    /// `rotor_energy_drop_j - accounted_j`, J.
    pub residual_j: f64,
    /// Residual as a percentage of the rotor's energy drop.
    pub residual_percent: f64,
    /// The terms at the end of the run.
    pub terms: EnergyTerms,
}

/// One row of the time history.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct Sample {
    /// Time, s.
    pub t_s: f64,
    /// Rotor at the top CB, x, m.
    pub x_top_m: f64,
    /// Rotor at the top CB, y, m.
    pub y_top_m: f64,
    /// Rotor at the bottom CB, x, m.
    pub x_bottom_m: f64,
    /// Rotor at the bottom CB, y, m.
    pub y_bottom_m: f64,
    /// Top inner race x, m.
    pub inner_x_top_m: f64,
    /// Top inner race y, m.
    pub inner_y_top_m: f64,
    /// Bottom inner race x, m.
    pub inner_x_bottom_m: f64,
    /// Bottom inner race y, m.
    pub inner_y_bottom_m: f64,
    /// Top outer race x, m.
    pub outer_x_top_m: f64,
    /// Top outer race y, m.
    pub outer_y_top_m: f64,
    /// Bottom outer race x, m.
    pub outer_x_bottom_m: f64,
    /// Bottom outer race y, m.
    pub outer_y_bottom_m: f64,
    /// Shaft axial position (down), m.
    pub z_shaft_m: f64,
    /// Bottom inner race axial position, m.
    pub z_inner_m: f64,
    /// Bottom outer race axial position, m.
    pub z_outer_m: f64,
    /// Rotor spin, rpm.
    pub shaft_speed_rpm: f64,
    /// Top inner race spin, rpm.
    pub race_speed_top_rpm: f64,
    /// Bottom inner race spin, rpm.
    pub race_speed_bottom_rpm: f64,
    /// Whirl rate at the top CB, rpm.
    pub whirl_top_rpm: f64,
    /// Whirl rate at the bottom CB, rpm.
    pub whirl_bottom_rpm: f64,
    /// Contact angle at the top CB, deg.
    pub alpha_top_deg: f64,
    /// Contact angle at the bottom CB, deg.
    pub alpha_bottom_deg: f64,
    /// Normal force, top CB, N.
    pub normal_force_top_n: f64,
    /// Normal force, bottom CB, N.
    pub normal_force_bottom_n: f64,
    /// Friction force, top CB, N.
    pub friction_force_top_n: f64,
    /// Friction force, bottom CB, N.
    pub friction_force_bottom_n: f64,
    /// Axial contact force, N.
    pub axial_force_n: f64,
    /// Drag power, both CBs, W.
    pub drag_power_w: f64,
    /// Contact power, both CBs, W.
    pub contact_power_w: f64,
    /// Drag heat so far, J.
    pub drag_heat_j: f64,
    /// Contact heat so far, J.
    pub contact_heat_j: f64,
    /// Radial impulse so far, top CB, N s.
    pub radial_impulse_top_ns: f64,
    /// Radial impulse so far, bottom CB, N s.
    pub radial_impulse_bottom_ns: f64,
    /// Axial impulse so far, N s.
    pub axial_impulse_ns: f64,
    /// Rotor energy drop so far, J.
    pub rotor_energy_drop_j: f64,
    /// Energy accounted for so far, J.
    pub accounted_j: f64,
    /// 1 while the top contact rolls.
    pub rolling_top: u8,
    /// 1 while the bottom contact rolls.
    pub rolling_bottom: u8,
}

/// Options of one run.
#[derive(Default)]
pub struct RunOptions<'a> {
    /// Override the machine's end time, s.
    pub t_end: Option<f64>,
    /// Record the time history at the machine's output interval.
    pub record_history: bool,
    /// Called now and then with the simulated time (progress bars).
    pub progress: Option<&'a (dyn Fn(f64) + Sync)>,
    /// Override the relative tolerance.
    pub rtol: Option<f64>,
    /// Override the integration method (default [`Method::default`]).
    pub method: Option<Method>,
}

/// Everything a run produces.
#[derive(Debug, Clone, Serialize)]
pub struct DropResult {
    /// How it ended.
    pub status: RunStatus,
    /// The indices (for a failed run: up to the failure).
    pub indices: Indices,
    /// The energy account.
    pub energy: EnergyAccount,
    /// Solver counters.
    pub solver: SolverStats,
    /// Friction law used (see `drop::contact`).
    pub friction_law: String,
    /// Discrete events.
    pub events: Events,
    /// Ball stress, fatigue and temperature (`drop::life`); its numbers are also indices.
    pub life: LifeSummary,
    /// Time history (empty unless requested).
    #[serde(skip)]
    pub history: Vec<Sample>,
    /// The life model's time history at the output times (empty unless requested).
    #[serde(skip)]
    pub life_history: Vec<LifeSample>,
    /// The state at the end of the run (layout: [`super::state`]).
    #[serde(skip)]
    pub final_state: Vec<f64>,
}

/// Discrete events, located on the dense output.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct Events {
    /// First axial contact with the bottom CB's face, s.
    pub first_axial_contact_s: Option<f64>,
    /// First radial contact in either CB, s.
    pub first_radial_contact_s: Option<f64>,
}

/// Locate the root of `f` on `[a, b]` (f(a) <= 0 < f(b)) by bisection.
fn bisect(mut a: f64, mut b: f64, f: impl Fn(f64) -> f64) -> f64 {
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

impl DropResult {
    /// Whether the run reached its end time.
    pub fn completed(&self) -> bool {
        self.status == RunStatus::Completed
    }
}

struct Sys<'a> {
    model: &'a Model,
    last: Forces,
    /// The stiff race blocks (IMEX method only).
    jac: RaceJacobian,
}

impl System<N> for Sys<'_> {
    #[inline]
    fn rhs(&mut self, t: f64, y: &[f64; N], dy: &mut [f64; N]) {
        self.model.eval_into(t, y, dy, &mut self.last);
    }
    fn linearize(&mut self, _t: f64, y: &[f64; N]) {
        // `last` holds the forces at this point (the stepper's last evaluation).
        self.model.race_jacobian(y, &self.last, &mut self.jac);
    }
    fn factor(&mut self, g: f64) {
        self.jac.factor(g);
    }
    fn solve(&self, r: &mut [f64; N]) {
        self.jac.solve(r);
    }
}

/// Absolute tolerances per state component from the machine's characteristic sizes.
fn tolerances(m: &Machine) -> [f64; N] {
    let s = m.simulation.absolute_tolerance_scale;
    let c = m.catcher_bearing.radial_clearance_m;
    let l = m.geometry.bottom_catcher_position_m.abs().max(m.geometry.top_catcher_position_m.abs());
    let vref = c * 1e3; // clearance per millisecond
    let mut a = [f64::INFINITY; N];
    for i in [XR, YR, ZR, XF, YF, ZF, XM, YM, ZM, XI1, YI1, XO1, YO1, XI2, YI2, ZI2, XO2, YO2, ZO2]
    {
        a[i] = s * c;
        a[v(i)] = s * vref;
    }
    for i in [TXR, TYR, TXF, TYF, TXM, TYM] {
        a[i] = s * c / l;
        a[v(i)] = s * vref / l;
    }
    a[SPIN] = 1e-3; // spin angle (deviation): only phases the unbalance
    a[v(SPIN)] = s; // rotor spin deviation, rad/s
    let w0 = m.initial_spin().max(1.0);
    a[v(SI1)] = s * w0;
    a[v(SI2)] = s * w0;
    a
}

fn wrap(a: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    a - tau * ((a + std::f64::consts::PI) / tau).floor()
}

/// The peak PIs read at the output samples (`simulation.peak_sampling = "output"`).
#[derive(Default)]
struct SampledPeaks {
    radial: [f64; 2],
    radial_time: f64,
    axial: f64,
    drag: f64,
    contact: f64,
    total: f64,
}

impl SampledPeaks {
    fn add(&mut self, t: f64, f: &Forces) {
        if f.fn_[0].max(f.fn_[1]) > self.radial[0].max(self.radial[1]) {
            self.radial_time = t;
        }
        for j in 0..2 {
            self.radial[j] = self.radial[j].max(f.fn_[j]);
        }
        self.axial = self.axial.max(f.fcz);
        let (p1, p2) = (f.pl1[0] + f.pl1[1], f.pl2[0] + f.pl2[1]);
        self.drag = self.drag.max(p1);
        self.contact = self.contact.max(p2);
        self.total = self.total.max(p1 + p2);
    }

    fn apply(&self, ix: &mut Indices) {
        ix.peak_radial_force_n = self.radial[0].max(self.radial[1]);
        ix.peak_radial_force_top_n = self.radial[0];
        ix.peak_radial_force_bottom_n = self.radial[1];
        ix.peak_radial_force_time_s = self.radial_time;
        ix.peak_axial_force_n = self.axial;
        ix.max_drag_power_w = self.drag;
        ix.max_contact_power_w = self.contact;
        ix.max_total_power_w = self.total;
    }
}

/// Run a drop with a given CB stiffness model.
pub fn simulate_with(
    m: &Machine,
    stiffness: Box<dyn CbStiffness>,
    opts: &RunOptions,
) -> DropResult {
    let model = Model::new(m, stiffness);
    let sim = &m.simulation;
    let t_end = opts.t_end.unwrap_or(sim.end_time_s);
    let settings = Settings {
        rtol: opts.rtol.unwrap_or(sim.relative_tolerance),
        atol: tolerances(m),
        h_max: sim.max_step_s,
        h_min: sim.min_step_s,
        h0: 1e-6,
        method: opts.method.or_else(|| Method::parse(&sim.integrator)).unwrap_or_default(),
    };
    let mut sys = Sys { model: &model, last: Forces::default(), jac: RaceJacobian::default() };
    let y0 = initial_state(m);
    let wall = Instant::now();
    let mut st = Stepper::new(&mut sys, 0.0, y0, settings);
    let e0 = model.energy(&y0);

    let c = model.contact.c;
    let mbc = m.magnetic_bearing.radial_clearance_m;
    let (zmb1, zmb2) =
        (m.geometry.top_magnetic_bearing_position_m, m.geometry.bottom_magnetic_bearing_position_m);
    let (z1, z2) = model.cb_positions();
    let max_pen = sim.max_penetration_clearances * c;
    let whirl_window = 0.05f64.min(t_end);
    let t_whirl = t_end - whirl_window;

    let mut ix = Indices::default();
    // Largest squared excursion at the MBs, and the penetration of the peak radial force so
    // far (the Hertz law is monotonic: the force is evaluated only when the peak grows).
    let mut max_exc2: f64 = 0.0;
    let mut s_peak: f64 = 0.0;
    // The same per CB (top, bottom), for the per-CB peaks and the time of the peak.
    let mut s_peak_cb = [0.0f64; 2];
    let mut alpha_prev = [0.0f64; 2];
    let mut alpha_acc = [0.0f64; 2];
    let mut in_window = t_whirl <= 0.0;
    let mut history = Vec::new();
    let out_dt = sim.output_interval_s;
    let mut next_out = 0.0;
    let mut status = RunStatus::Completed;
    let mut next_progress = 0.0;
    // The life model reads the state at every output time (history recorded or not).
    let mut life = LifeTracker::new(m, opts.record_history).ok();

    let excursion2 = |y: &[f64; N]| -> f64 {
        let (a, b, _, _) = model.rotor_at(y, zmb1);
        let (p, q, _, _) = model.rotor_at(y, zmb2);
        (a * a + b * b).max(p * p + q * q)
    };
    let alphas = |y: &[f64; N]| -> [f64; 2] {
        let (a, b, _, _) = model.rotor_at(y, z1);
        let (p, q, _, _) = model.rotor_at(y, z2);
        [(b - y[YI1]).atan2(a - y[XI1]), (q - y[YI2]).atan2(p - y[XI2])]
    };
    alpha_prev = if in_window { alphas(&y0) } else { alpha_prev };
    let sample = |t: f64, y: &[f64; N], f: &Forces, out: &mut Vec<Sample>| {
        let (x1, y1, _, _) = model.rotor_at(y, z1);
        let (x2, y2, _, _) = model.rotor_at(y, z2);
        let e = model.energy(y);
        out.push(Sample {
            t_s: t,
            x_top_m: x1,
            y_top_m: y1,
            x_bottom_m: x2,
            y_bottom_m: y2,
            inner_x_top_m: y[XI1],
            inner_y_top_m: y[YI1],
            inner_x_bottom_m: y[XI2],
            inner_y_bottom_m: y[YI2],
            outer_x_top_m: y[XO1],
            outer_y_top_m: y[YO1],
            outer_x_bottom_m: y[XO2],
            outer_y_bottom_m: y[YO2],
            z_shaft_m: y[ZR],
            z_inner_m: y[ZI2],
            z_outer_m: y[ZO2],
            shaft_speed_rpm: f.w / RPM,
            race_speed_top_rpm: y[v(SI1)] / RPM,
            race_speed_bottom_rpm: y[v(SI2)] / RPM,
            whirl_top_rpm: f.whirl[0] / RPM,
            whirl_bottom_rpm: f.whirl[1] / RPM,
            alpha_top_deg: f.dir[0].1.atan2(f.dir[0].0).to_degrees(),
            alpha_bottom_deg: f.dir[1].1.atan2(f.dir[1].0).to_degrees(),
            normal_force_top_n: f.fn_[0],
            normal_force_bottom_n: f.fn_[1],
            friction_force_top_n: f.ft[0],
            friction_force_bottom_n: f.ft[1],
            axial_force_n: f.fcz,
            drag_power_w: f.pl1[0] + f.pl1[1],
            contact_power_w: f.pl2[0] + f.pl2[1],
            drag_heat_j: y[Q_DRAG1] + y[Q_DRAG2],
            contact_heat_j: y[Q_CONT1] + y[Q_CONT2],
            radial_impulse_top_ns: y[Q_IMP1],
            radial_impulse_bottom_ns: y[Q_IMP2],
            axial_impulse_ns: y[Q_IMPZ],
            rotor_energy_drop_j: e0.rotor_mechanical - e.rotor_mechanical + e.input_work,
            accounted_j: e.accounted() - e0.accounted(),
            rolling_top: f.rolling[0] as u8,
            rolling_bottom: f.rolling[1] as u8,
        });
    };
    // The peak curves at a state: squared rotor-to-race distance at the two CBs and the
    // face compression.
    let kc = m.face_stiffness();
    let curves = |q: &[f64; N]| -> [f64; 3] {
        let (a, b, _, _) = model.rotor_at(q, z1);
        let (p, r, _, _) = model.rotor_at(q, z2);
        let (u1, v1) = (a - q[XI1], b - q[YI1]);
        let (u2, v2) = (p - q[XI2], r - q[YI2]);
        // The face curve is the compression (negative: open), or with Hunt-Crossley damping
        // the force over K_c while closed.
        let delta = q[ZR] - q[ZI2] - m.initial.axial_gap_m;
        let face = if delta > 0.0 { model.face_force(q) / kc } else { delta };
        [u1 * u1 + v1 * v1, u2 * u2 + v2 * v2, face]
    };
    let mut last_end = curves(&y0);
    let mut scratch = [0.0; N];
    let mut dscratch = [0.0; N];
    let mut events = Events::default();
    let gap = m.initial.axial_gap_m;
    // simulation.peak_sampling = "output": the peaks read at the output samples only.
    let sampled_peaks = m.simulation.peak_sampling == "output";
    let mut next_peak = 0.0;
    let mut sp = SampledPeaks::default();

    while st.t < t_end {
        if let Err(e) = st.step(&mut sys, t_end) {
            status = RunStatus::Failed {
                t: st.t,
                reason: match e {
                    StepFailure::StepCollapse { t, h } => {
                        format!("step size collapsed to {h:.3e} s at t = {t:.6} s")
                    }
                    StepFailure::NotFinite { t } => {
                        format!("the state became NaN/infinite at t = {t:.6} s")
                    }
                },
            };
            break;
        }
        let y = &st.y;
        let f = sys.last; // forces at the step end (the FSAL stage)
                          // Divergence: a penetration no real contact reaches.
        let smax = f.s[0].max(f.s[1]).max(y[ZR] - y[ZI2] - m.initial.axial_gap_m);
        if smax > max_pen {
            status = RunStatus::Failed {
                t: st.t,
                reason: format!(
                    "diverged: contact penetration {:.3e} m exceeds {:.3e} m at t = {:.6} s",
                    smax, max_pen, st.t
                ),
            };
            break;
        }
        if st.counters.steps as usize >= sim.max_steps {
            status = RunStatus::Failed {
                t: st.t,
                reason: format!(
                    "more than {} steps (simulation.max_steps) by t = {:.6} s",
                    sim.max_steps, st.t
                ),
            };
            break;
        }
        // Peaks: the step end, and inside contact steps the dense output at the step's ends
        // and 3 interior points, refined where a sampled curve may top the running peak: the
        // vertex of the parabola through the largest sample and its neighbours, evaluated on
        // the dense output. The radial peak is tracked by the penetration (F = K s^n is
        // monotonic), the axial one by the face compression.
        let mut s_cb = f.s;
        let mut s_step = s_cb[0].max(s_cb[1]);
        let mut peak_z = f.fcz;
        max_exc2 = max_exc2.max(excursion2(y));
        let (ta, tb) = (st.t_prev(), st.t);
        if s_step > 0.0 || peak_z > 0.0 || st.dy[Q_IMP1] + st.dy[Q_IMP2] > 0.0 {
            // The dense output at t, then the peak curves there.
            let probe = |t: f64, q: &mut [f64; N]| -> [f64; 3] {
                for i in [XR, YR, ZR, TXR, TYR, XI1, YI1, XI2, YI2, ZI2, v(ZR), v(ZI2)] {
                    q[i] = st.dense(i, t);
                }
                curves(q)
            };
            let dt = (tb - ta) / 4.0;
            let mut smp = [[0.0f64; 5]; 3];
            // The ends from the states themselves (the start is the last step's end).
            let end = curves(y);
            for (k, row) in smp.iter_mut().enumerate() {
                row[0] = last_end[k];
                row[4] = end[k];
            }
            for j in 1..4 {
                let v = probe(ta + dt * j as f64, &mut scratch);
                max_exc2 = max_exc2.max(excursion2(&scratch));
                for (row, x) in smp.iter_mut().zip(v) {
                    row[j] = x;
                }
            }
            // What a curve must exceed to raise a peak (each CB its own).
            let r2 = |s: f64| (s.max(0.0) + c).powi(2);
            let thresholds =
                [r2(s_peak_cb[0]), r2(s_peak_cb[1]), ix.peak_axial_force_n.max(peak_z) / kc];
            let mut best = [0.0f64; 3];
            for k in 0..3 {
                let v = &smp[k];
                let jm = (0..5).fold(0, |m, j| if v[j] > v[m] { j } else { m });
                best[k] = v[jm];
                let jc = jm.clamp(1, 3);
                let (f0, f1, f2) = (v[jc - 1], v[jc], v[jc + 1]);
                let den = f0 - 2.0 * f1 + f2;
                if den < 0.0 {
                    let off = (0.5 * (f0 - f2) / den).clamp(-1.0, 1.0);
                    let top = f1 - 0.125 * (f0 - f2) * (f0 - f2) / den;
                    if top > thresholds[k] && top > best[k] {
                        let w = probe(ta + dt * (jc as f64 + off), &mut scratch);
                        best[k] = best[k].max(w[k]);
                    }
                }
            }
            for j in 0..2 {
                s_cb[j] = s_cb[j].max(best[j].sqrt() - c);
            }
            s_step = s_cb[0].max(s_cb[1]);
            if best[2] > 0.0 {
                peak_z = peak_z.max(kc * best[2]);
            }
        }
        last_end = curves(y);
        let radial_contact = s_step > 0.0;
        for j in 0..2 {
            if s_cb[j] > s_peak_cb[j] {
                s_peak_cb[j] = s_cb[j];
            }
        }
        if radial_contact && s_step > s_peak {
            s_peak = s_step;
            ix.peak_radial_force_n =
                ix.peak_radial_force_n.max(hertz(model.contact.k, model.contact.n, s_step));
            ix.peak_radial_force_time_s = tb;
        }
        if events.first_axial_contact_s.is_none() && y[ZR] - y[ZI2] - gap > 0.0 {
            events.first_axial_contact_s =
                Some(bisect(ta, tb, |t| st.dense(ZR, t) - st.dense(ZI2, t) - gap));
        }
        if events.first_radial_contact_s.is_none() && radial_contact {
            let pen = |t: f64| {
                let mut q = [0.0; N];
                for i in [XR, YR, TXR, TYR, XI1, YI1, XI2, YI2] {
                    q[i] = st.dense(i, t);
                }
                let (a, b, _, _) = model.rotor_at(&q, z1);
                let (p, r, _, _) = model.rotor_at(&q, z2);
                ((a - q[XI1]).hypot(b - q[YI1]) - c).max((p - q[XI2]).hypot(r - q[YI2]) - c)
            };
            events.first_radial_contact_s =
                Some(if pen(ta) > 0.0 { ta } else { bisect(ta, tb, pen) });
        }
        ix.peak_axial_force_n = ix.peak_axial_force_n.max(peak_z);
        let p1 = f.pl1[0] + f.pl1[1];
        let p2 = f.pl2[0] + f.pl2[1];
        ix.max_drag_power_w = ix.max_drag_power_w.max(p1);
        ix.max_contact_power_w = ix.max_contact_power_w.max(p2);
        ix.max_total_power_w = ix.max_total_power_w.max(p1 + p2);
        // Final whirl: unwrapped contact angle over the last window.
        if !in_window && tb >= t_whirl {
            st.dense_all(t_whirl, &mut scratch);
            alpha_prev = alphas(&scratch);
            in_window = true;
        }
        if in_window {
            let a = alphas(y);
            for j in 0..2 {
                alpha_acc[j] += wrap(a[j] - alpha_prev[j]);
            }
            alpha_prev = a;
        }
        if sampled_peaks {
            while next_peak <= tb + 1e-12 && next_peak <= t_end + 1e-12 {
                st.dense_all(next_peak.min(tb), &mut scratch);
                let fo = model.eval(next_peak, &scratch, &mut dscratch);
                sp.add(next_peak, &fo);
                next_peak += out_dt;
            }
        }
        if opts.record_history || life.is_some() {
            while next_out <= tb + 1e-12 && next_out <= t_end + 1e-12 {
                st.dense_all(next_out.min(tb), &mut scratch);
                let fo = model.eval(next_out, &scratch, &mut dscratch);
                if opts.record_history {
                    sample(next_out, &scratch, &fo, &mut history);
                }
                if let Some(l) = life.as_mut() {
                    l.feed(next_out, &life::input_at(m, &scratch, &fo));
                }
                next_out += out_dt;
            }
        }
        if let Some(p) = opts.progress {
            if st.t >= next_progress {
                p(st.t);
                next_progress = st.t + t_end / 200.0;
            }
        }
    }

    let y = st.y;
    let t_done = st.t;
    ix.radial_impulse_ns = y[Q_IMP1].max(y[Q_IMP2]);
    ix.axial_impulse_ns = y[Q_IMPZ];
    ix.shaft_speed_drop_rpm = -y[v(SPIN)] / RPM;
    ix.final_race_speed_rpm = y[v(SI1)].max(y[v(SI2)]) / RPM;
    ix.drag_heat_j = y[Q_DRAG1] + y[Q_DRAG2];
    ix.contact_heat_j = y[Q_CONT1] + y[Q_CONT2];
    ix.total_heat_j = ix.drag_heat_j + ix.contact_heat_j;
    let win = (t_done - t_whirl).max(1e-12).min(whirl_window);
    ix.mean_whirl_top_rpm = alpha_acc[0] / win / RPM;
    ix.mean_whirl_bottom_rpm = alpha_acc[1] / win / RPM;
    // PIs 13/14: the whirl rate at t_end (the forces at the last step's end, where the step
    // lands on t_end exactly).
    ix.final_whirl_top_rpm = sys.last.whirl[0] / RPM;
    ix.final_whirl_bottom_rpm = sys.last.whirl[1] / RPM;
    ix.min_air_gap_mm = (mbc - max_exc2.sqrt()) * 1e3;
    let cb_force = |s: f64| if s > 0.0 { hertz(model.contact.k, model.contact.n, s) } else { 0.0 };
    ix.peak_radial_force_top_n = cb_force(s_peak_cb[0]);
    ix.peak_radial_force_bottom_n = cb_force(s_peak_cb[1]);
    ix.backward_whirl_rpm = 0.5 * (y[Q_BW1] + y[Q_BW2]) / t_done.max(1e-12) / RPM;
    ix.contact_time_fraction = y[Q_TCONT] / t_done.max(1e-12);
    let (life, life_history) = life.map(LifeTracker::finish).unwrap_or_default();
    ix.max_ball_load_n = life.max_ball_load_n;
    ix.max_contact_stress_inner_pa = life.max_contact_stress_inner_pa;
    ix.max_contact_stress_outer_pa = life.max_contact_stress_outer_pa;
    ix.time_above_stress_limit_s = life.time_above_stress_limit_s;
    ix.stress_damage_per_drop = life.stress_damage_per_drop;
    ix.drops_to_failure = life.drops_to_failure;
    ix.max_inner_race_temperature_rise_k = life.max_inner_race_temperature_rise_k;
    if sampled_peaks {
        sp.apply(&mut ix);
    }

    let e = model.energy(&y);
    let drop = e0.rotor_mechanical - e.rotor_mechanical + e.input_work - e0.input_work;
    let acc = e.accounted() - e0.accounted();
    let energy = EnergyAccount {
        rotor_energy_drop_j: drop,
        accounted_j: acc,
        residual_j: drop - acc,
        residual_percent: if drop.abs() > 0.0 { 100.0 * (drop - acc) / drop } else { 0.0 },
        terms: e,
    };
    let Counters { steps, rejected_steps, rhs_evaluations } = st.counters;
    DropResult {
        status,
        indices: ix,
        energy,
        solver: SolverStats {
            steps,
            rejected_steps,
            rhs_evaluations,
            wall_seconds: wall.elapsed().as_secs_f64(),
            simulated_seconds: t_done,
        },
        friction_law: format!(
            "rolling band |u| < {:.1e} m/s on the spin slip, mu_s clip, mu_d sliding",
            model.contact.band
        ),
        events,
        life,
        history,
        life_history,
        final_state: y.to_vec(),
    }
}

/// Build the CB stiffness table of a machine: its ball bearing at its preload, from 0 to
/// `simulation.stiffness_table_speed_factor` x the initial spin (at least 1000 rpm).
pub fn stiffness_table(m: &Machine) -> Result<StiffnessTable, String> {
    let max = (m.initial_spin() * m.simulation.stiffness_table_speed_factor).max(1000.0 * RPM);
    StiffnessTable::build(&m.ball_bearing(), max).map_err(|e| {
        format!(
            "bearing model: the CB stiffness table up to {:.0} rpm (initial.spin_rpm = {} x \
             simulation.stiffness_table_speed_factor = {}) cannot be solved: {e}",
            max / RPM,
            m.initial.spin_rpm,
            m.simulation.stiffness_table_speed_factor
        )
    })
}

/// Run a drop of `m` with the CB stiffness table built from its ball bearing model. A
/// bearing model that cannot be solved gives a failed run at t = 0 with its message.
pub fn simulate(m: &Machine, opts: &RunOptions) -> DropResult {
    match stiffness_table(m) {
        Ok(t) => simulate_with(m, Box::new(t), opts),
        Err(reason) => failed_at_start(reason),
    }
}

fn failed_at_start(reason: String) -> DropResult {
    DropResult {
        status: RunStatus::Failed { t: 0.0, reason },
        indices: Indices::default(),
        energy: EnergyAccount::default(),
        solver: SolverStats::default(),
        friction_law: String::new(),
        events: Events::default(),
        life: LifeSummary::default(),
        history: Vec::new(),
        life_history: Vec::new(),
        final_state: Vec::new(),
    }
}
