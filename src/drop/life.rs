//! Will the catcher bearing survive the drop? Ball contact stress, fatigue damage and race
//! temperature, from the run's state at the output times.
//!
//! [`LifeTracker`] is fed the state and forces at every output time (`simulation.
//! output_interval_s`, whether or not the time history is recorded) and turns them into the
//! outputs `max_ball_load_n`, `max_contact_stress_inner_pa`, `max_contact_stress_outer_pa`,
//! `time_above_stress_limit_s`, `stress_damage_per_drop`, `drops_to_failure` and
//! `max_inner_race_temperature_rise_k`. It only reads the run: the other outputs do not
//! change.
//!
//! * **Loads** per CB, as the drop model defines them: the radial load of the ball set is
//!   the force between inner and outer race of the CB model (the spring `K_b` and the damper
//!   `C_b` together, `|K_b d + C_b d'|`), the axial load is the preload plus, at the bottom
//!   CB, the face force `F_cz`. They are shared between the rows as the drop model shares
//!   them ([`crate::bearing::ball_stress::split_rows`]) and go with the inner race speed
//!   through the quasi-static model, tabulated lazily
//!   ([`crate::bearing::ball_stress::StressTable`]).
//! * **Stress limit**: `time_above_stress_limit_s` is the time the highest contact stress of
//!   any ball in either CB spends above `catcher_bearing.stress_limit_pa`, with the crossings
//!   interpolated linearly between output samples.
//! * **Fatigue**: the history of each row's highest contact stress (inner or outer) is
//!   rainflow counted ([`crate::bearing::fatigue`]); Miner's rule with the machine's stress-life
//!   curve gives each row's damage, and `stress_damage_per_drop` is the largest over the rows
//!   of both CBs (the first row to fail ends the bearing). `drops_to_failure` is its inverse,
//!   [`NO_DAMAGE_DROPS`] when no cycle reaches the fatigue limit. The stress-life constants
//!   dominate these numbers; the ranking of designs is the robust part.
//! * **Temperature**: per CB the lumped network of [`crate::bearing::thermal`], driven by the
//!   drag heat (into the balls) and the contact heat (its `contact_heat_to_race_share` into
//!   the inner race), integrated over each output interval from the run's heat quadratures.
//!   The inner race's radial growth `alpha r_ir dT` (raceway radius `r_ir = (d_m - D)/2`) is
//!   compared with `catcher_bearing.radial_clearance_m`, with a warning above
//!   `growth_warning_share` of it.

use serde::Serialize;

use super::indices::Indices;
use super::model::Forces;
use super::state::*;
use crate::bearing::ball_stress::{row_pair, RowPeak, StressTable};
use crate::bearing::fatigue::{Rainflow, StressLife};
use crate::bearing::thermal::ThermalNetwork;
use crate::machine::{Machine, RPM};

/// `drops_to_failure` when the drop does no fatigue damage.
pub const NO_DAMAGE_DROPS: f64 = 1e15;

/// What the tracker needs from one output sample.
#[derive(Debug, Clone, Copy, Default)]
pub struct LifeInput {
    /// Radial load between inner and outer race, top / bottom CB, N.
    pub radial_load_n: [f64; 2],
    /// External axial load (the face force), top / bottom CB, N.
    pub axial_external_n: [f64; 2],
    /// Inner race speed, top / bottom, rad/s.
    pub race_speed_rad_s: [f64; 2],
    /// Drag heat so far, top / bottom, J.
    pub drag_heat_j: [f64; 2],
    /// Contact heat so far, top / bottom, J.
    pub contact_heat_j: [f64; 2],
}

/// The tracker's input at a state `y` with forces `f` (module docs).
pub fn input_at(m: &Machine, y: &[f64; N], f: &Forces) -> LifeInput {
    let cb = m.catcher_bearing.radial_damping_n_s_per_m;
    let load = |kb: f64, xi: usize, yi: usize, xo: usize, yo: usize| {
        let fx = kb * (y[xi] - y[xo]) + cb * (y[v(xi)] - y[v(xo)]);
        let fy = kb * (y[yi] - y[yo]) + cb * (y[v(yi)] - y[v(yo)]);
        fx.hypot(fy)
    };
    LifeInput {
        radial_load_n: [load(f.kb[0], XI1, YI1, XO1, YO1), load(f.kb[1], XI2, YI2, XO2, YO2)],
        axial_external_n: [0.0, f.fcz],
        race_speed_rad_s: [y[v(SI1)].abs(), y[v(SI2)].abs()],
        drag_heat_j: [y[Q_DRAG1], y[Q_DRAG2]],
        contact_heat_j: [y[Q_CONT1], y[Q_CONT2]],
    }
}

/// One output sample of the life model (the drop plots' stress and temperature panels).
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct LifeSample {
    /// Time, s.
    pub t_s: f64,
    /// Highest ball contact stress (any row, inner or outer), top CB, Pa.
    pub max_contact_stress_top_pa: f64,
    /// The same, bottom CB, Pa.
    pub max_contact_stress_bottom_pa: f64,
    /// Largest ball load, top CB, N.
    pub max_ball_load_top_n: f64,
    /// Largest ball load, bottom CB, N.
    pub max_ball_load_bottom_n: f64,
    /// Inner race temperature rise, top CB, K.
    pub inner_race_rise_top_k: f64,
    /// Inner race temperature rise, bottom CB, K.
    pub inner_race_rise_bottom_k: f64,
    /// Ball set temperature rise, top CB, K.
    pub balls_rise_top_k: f64,
    /// Ball set temperature rise, bottom CB, K.
    pub balls_rise_bottom_k: f64,
    /// Outer race temperature rise, top CB, K.
    pub outer_race_rise_top_k: f64,
    /// Outer race temperature rise, bottom CB, K.
    pub outer_race_rise_bottom_k: f64,
}

/// What the life model concludes about a drop.
#[derive(Debug, Clone, Default, Serialize)]
pub struct LifeSummary {
    /// Largest contact load on any ball, N.
    pub max_ball_load_n: f64,
    /// Largest inner contact stress, Pa.
    pub max_contact_stress_inner_pa: f64,
    /// Largest outer contact stress, Pa.
    pub max_contact_stress_outer_pa: f64,
    /// Time above `catcher_bearing.stress_limit_pa`, s.
    pub time_above_stress_limit_s: f64,
    /// Miner's damage of the drop (the worst row), 1 = failure.
    pub stress_damage_per_drop: f64,
    /// 1 / damage ([`NO_DAMAGE_DROPS`] for none).
    pub drops_to_failure: f64,
    /// Largest inner race temperature rise, either CB, K.
    pub max_inner_race_temperature_rise_k: f64,
    /// The stress limit used, Pa (`catcher_bearing.stress_limit_pa`).
    pub stress_limit_pa: f64,
    /// Inner race radial growth at that rise, m.
    pub inner_race_growth_m: f64,
    /// That growth as a share of the radial clearance.
    pub growth_share_of_clearance: f64,
    /// Set when the growth exceeds `growth_warning_share` of the clearance.
    pub warning: Option<String>,
    /// Quasi-static solves the stress table needed.
    pub stress_table_nodes: usize,
    /// Of those, solves that failed (their samples are skipped).
    pub failed_solves: usize,
    /// Output samples the tracker saw.
    pub samples: usize,
    /// Wall time spent in the tracker (stress table solves included), s.
    pub wall_seconds: f64,
    /// Of that, wall time of the quasi-static solves, s.
    pub solve_seconds: f64,
}

impl LifeSummary {
    /// Write the summary's numbers that are also outputs into the run's indices.
    pub fn write_indices(&self, ix: &mut Indices) {
        ix.max_ball_load_n = self.max_ball_load_n;
        ix.max_contact_stress_inner_pa = self.max_contact_stress_inner_pa;
        ix.max_contact_stress_outer_pa = self.max_contact_stress_outer_pa;
        ix.time_above_stress_limit_s = self.time_above_stress_limit_s;
        ix.stress_damage_per_drop = self.stress_damage_per_drop;
        ix.drops_to_failure = self.drops_to_failure;
        ix.max_inner_race_temperature_rise_k = self.max_inner_race_temperature_rise_k;
    }
}

/// The life model of one run (module docs).
pub struct LifeTracker {
    table: StressTable,
    rows: usize,
    preload_n: f64,
    limit_pa: f64,
    stress_life: StressLife,
    /// Per CB: the loaded and the mirrored rows' stress histories.
    rain: [[Rainflow; 2]; 2],
    net: ThermalNetwork,
    race_share: f64,
    temps: [[f64; 3]; 2],
    last: Option<(f64, f64, LifeInput)>,
    summary: LifeSummary,
    growth_per_k: f64,
    clearance_m: f64,
    warning_share: f64,
    history: Option<Vec<LifeSample>>,
}

impl LifeTracker {
    /// The tracker of machine `m`; with `keep_history` it records a [`LifeSample`] per feed.
    pub fn new(m: &Machine, keep_history: bool) -> Result<Self, String> {
        let b = m.ball_bearing();
        let cb = &m.catcher_bearing;
        let w_ref =
            (m.initial_spin() * m.simulation.stiffness_table_speed_factor).max(1000.0 * RPM);
        let table = StressTable::new(&b, w_ref).map_err(|e| format!("bearing model: {e}"))?;
        let th = &cb.thermal;
        let balls = (cb.rows * cb.ball_count) as f64 * b.ball_mass_kg();
        let net = ThermalNetwork {
            capacity_j_per_k: [
                cb.inner_race_mass_kg * th.race_specific_heat_j_per_kg_k,
                balls * th.ball_specific_heat_j_per_kg_k,
                cb.outer_race_mass_kg * th.race_specific_heat_j_per_kg_k,
            ],
            conductance_w_per_k: [
                th.inner_to_balls_w_per_k,
                th.balls_to_outer_w_per_k,
                th.outer_to_housing_w_per_k,
            ],
        };
        let f = &cb.fatigue;
        Ok(Self {
            table,
            rows: cb.rows,
            preload_n: cb.preload_n,
            limit_pa: cb.stress_limit_pa,
            stress_life: StressLife {
                exponent: f.stress_life_exponent,
                reference_stress_pa: f.reference_stress_pa,
                reference_cycles: f.reference_cycles,
                fatigue_limit_pa: f.fatigue_limit_pa,
            },
            rain: Default::default(),
            net,
            race_share: th.contact_heat_to_race_share,
            temps: [[0.0; 3]; 2],
            last: None,
            summary: LifeSummary::default(),
            growth_per_k: th.thermal_expansion_per_k
                * 0.5
                * (cb.pitch_diameter_m - cb.ball_diameter_m),
            clearance_m: cb.radial_clearance_m,
            warning_share: th.growth_warning_share,
            history: keep_history.then(Vec::new),
        })
    }

    /// The loaded and the mirrored row of one CB.
    fn cb_rows(&mut self, radial: f64, axial: f64, speed: f64) -> [RowPeak; 2] {
        let (fr, fa_up, fa_down) = row_pair(self.rows, self.preload_n, radial, axial);
        let up = self.table.at(fr, fa_up, speed);
        let down = if fa_down == fa_up { up } else { self.table.at(fr, fa_down, speed) };
        [up, down]
    }

    /// Feeds the sample at time `t`.
    pub fn feed(&mut self, t: f64, x: &LifeInput) {
        let clock = std::time::Instant::now();
        let s = &mut self.summary;
        s.samples += 1;
        let mut peaks = [[RowPeak::default(); 2]; 2];
        for (j, pk) in peaks.iter_mut().enumerate() {
            *pk = self.cb_rows(x.radial_load_n[j], x.axial_external_n[j], x.race_speed_rad_s[j]);
        }
        let s = &mut self.summary;
        let mut sigma = 0.0f64;
        for (j, pk) in peaks.iter().enumerate() {
            for (r, p) in pk.iter().enumerate() {
                s.max_ball_load_n = s.max_ball_load_n.max(p.max_ball_load_n);
                s.max_contact_stress_inner_pa =
                    s.max_contact_stress_inner_pa.max(p.inner_stress_pa);
                s.max_contact_stress_outer_pa =
                    s.max_contact_stress_outer_pa.max(p.outer_stress_pa);
                sigma = sigma.max(p.max_stress_pa());
                self.rain[j][r].push(p.max_stress_pa());
            }
        }
        // Heat of the interval and the time above the limit.
        if let Some((t0, sigma0, x0)) = self.last {
            let dt = t - t0;
            let lim = self.limit_pa;
            s.time_above_stress_limit_s += match (sigma0 > lim, sigma > lim) {
                (true, true) => dt,
                (false, false) => 0.0,
                (true, false) => dt * (sigma0 - lim) / (sigma0 - sigma),
                (false, true) => dt * (sigma - lim) / (sigma - sigma0),
            };
            for j in 0..2 {
                let drag = x.drag_heat_j[j] - x0.drag_heat_j[j];
                let cont = x.contact_heat_j[j] - x0.contact_heat_j[j];
                self.net.step(&mut self.temps[j], [self.race_share * cont, drag, 0.0], dt);
            }
        }
        let s = &mut self.summary;
        for tj in &self.temps {
            s.max_inner_race_temperature_rise_k = s.max_inner_race_temperature_rise_k.max(tj[0]);
        }
        self.last = Some((t, sigma, *x));
        if let Some(h) = &mut self.history {
            let mx = |p: &[RowPeak; 2]| p[0].max_stress_pa().max(p[1].max_stress_pa());
            let ml = |p: &[RowPeak; 2]| p[0].max_ball_load_n.max(p[1].max_ball_load_n);
            h.push(LifeSample {
                t_s: t,
                max_contact_stress_top_pa: mx(&peaks[0]),
                max_contact_stress_bottom_pa: mx(&peaks[1]),
                max_ball_load_top_n: ml(&peaks[0]),
                max_ball_load_bottom_n: ml(&peaks[1]),
                inner_race_rise_top_k: self.temps[0][0],
                inner_race_rise_bottom_k: self.temps[1][0],
                balls_rise_top_k: self.temps[0][1],
                balls_rise_bottom_k: self.temps[1][1],
                outer_race_rise_top_k: self.temps[0][2],
                outer_race_rise_bottom_k: self.temps[1][2],
            });
        }
        self.summary.wall_seconds += clock.elapsed().as_secs_f64();
    }

    /// Ends the run: fatigue damage, thermal growth, the summary and the history.
    pub fn finish(self) -> (LifeSummary, Vec<LifeSample>) {
        let clock = std::time::Instant::now();
        let mut s = self.summary;
        let mut damage = 0.0f64;
        for cb in self.rain {
            for r in cb {
                damage = damage.max(self.stress_life.damage(&r.finish()));
            }
        }
        s.stress_damage_per_drop = damage;
        s.stress_limit_pa = self.limit_pa;
        s.drops_to_failure =
            if damage > 0.0 { (1.0 / damage).min(NO_DAMAGE_DROPS) } else { NO_DAMAGE_DROPS };
        s.inner_race_growth_m = self.growth_per_k * s.max_inner_race_temperature_rise_k;
        s.growth_share_of_clearance = s.inner_race_growth_m / self.clearance_m;
        if s.growth_share_of_clearance > self.warning_share {
            s.warning = Some(format!(
                "the inner race grows {:.2} um radially ({:.0} % of the {:.0} um radial \
                 clearance, above the {:.0} % of catcher_bearing.thermal.growth_warning_share)",
                s.inner_race_growth_m * 1e6,
                100.0 * s.growth_share_of_clearance,
                self.clearance_m * 1e6,
                100.0 * self.warning_share
            ));
        }
        s.stress_table_nodes = self.table.solved_nodes();
        s.failed_solves = self.table.failed_nodes();
        s.solve_seconds = self.table.solve_seconds();
        s.wall_seconds += clock.elapsed().as_secs_f64();
        (s, self.history.unwrap_or_default())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::machine::Overrides;

    fn machine() -> Machine {
        let p = concat!(env!("CARGO_MANIFEST_DIR"), "/studies/reference-machine.toml");
        Machine::load(p, &Overrides::default()).unwrap()
    }

    fn input(radial: f64, face: f64, heat: f64) -> LifeInput {
        LifeInput {
            radial_load_n: [radial, radial],
            axial_external_n: [0.0, face],
            race_speed_rad_s: [1000.0, 1000.0],
            drag_heat_j: [heat; 2],
            contact_heat_j: [heat; 2],
        }
    }

    #[test]
    fn tracker_agrees_with_the_direct_solve_and_counts_time_above_the_limit() {
        let m = machine();
        let mut t = LifeTracker::new(&m, true).unwrap();
        // 0 .. 4 ms: radial load ramps 0 -> 6000 N -> 0 on both CBs, no heat.
        let n = 400;
        for j in 0..=n {
            let x = j as f64 / n as f64;
            let load = 6000.0 * (1.0 - (2.0 * x - 1.0).abs());
            t.feed(4e-3 * x, &input(load, 0.0, 0.0));
        }
        let (s, h) = t.finish();
        assert_eq!(h.len(), n + 1);
        let direct =
            crate::bearing::ball_stress::cb_stress(&m.ball_bearing(), 6000.0, 0.0, 1000.0).unwrap();
        let rel = |a: f64, b: f64| (a - b).abs() / b;
        assert!(rel(s.max_contact_stress_inner_pa, direct.max_contact_stress_inner_pa) < 0.005);
        assert!(rel(s.max_ball_load_n, direct.max_ball_load_n) < 0.01);
        // The stress rises monotonically with the load: above the limit for one window in
        // the middle, of the width where the interpolated stress exceeds it.
        assert!(s.max_contact_stress_inner_pa > m.catcher_bearing.stress_limit_pa);
        let above = h
            .windows(2)
            .filter(|w| {
                w[0].max_contact_stress_top_pa > 4.2e9 && w[1].max_contact_stress_top_pa > 4.2e9
            })
            .count() as f64
            * 1e-5;
        assert!((s.time_above_stress_limit_s - above).abs() < 2.5e-5, "{s:?}");
        // One big cycle per row: damage > 0, drops finite; no heat: ambient throughout.
        assert!(s.stress_damage_per_drop > 0.0 && s.drops_to_failure < NO_DAMAGE_DROPS);
        assert!((s.drops_to_failure * s.stress_damage_per_drop - 1.0).abs() < 1e-12);
        assert_eq!(s.max_inner_race_temperature_rise_k, 0.0);
        assert!(s.warning.is_none() && s.failed_solves == 0);
    }

    #[test]
    fn heat_raises_the_inner_race_and_the_face_force_loads_one_row() {
        let m = machine();
        let mut t = LifeTracker::new(&m, false).unwrap();
        for j in 0..=100 {
            // 100 J of contact heat per CB over 0.1 s (no drag heat), with a face force at
            // the bottom.
            let x = LifeInput { drag_heat_j: [0.0; 2], ..input(100.0, 500.0, j as f64) };
            t.feed(1e-3 * j as f64, &x);
        }
        let (s, h) = t.finish();
        assert!(h.is_empty());
        // Almost adiabatic over 0.1 s: the inner race takes its share of the contact heat.
        let c_i = m.catcher_bearing.inner_race_mass_kg * 475.0;
        let adiabatic = 0.5 * 100.0 / c_i;
        let rise = s.max_inner_race_temperature_rise_k;
        assert!(rise < adiabatic && rise > 0.9 * adiabatic, "{rise} vs {adiabatic}");
        // The bottom CB's loaded row carries the face force: more than the preload alone.
        let top =
            crate::bearing::ball_stress::cb_stress(&m.ball_bearing(), 100.0, 0.0, 1000.0).unwrap();
        assert!(s.max_ball_load_n > 1.2 * top.max_ball_load_n);
        // A flat history does no fatigue damage.
        assert_eq!(s.stress_damage_per_drop, 0.0);
        assert_eq!(s.drops_to_failure, NO_DAMAGE_DROPS);
    }
}
