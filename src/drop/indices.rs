//! The paper's 15 performance indices (section 4), plus a smooth backward-whirl measure and
//! the catcher bearing's stress, fatigue and temperature outputs (`drop::life`).

use serde::{Deserialize, Serialize};

/// The 15 PIs by their machine-readable names, and the extra measures.
///
/// * `final_whirl_top_rpm` / `final_whirl_bottom_rpm` (PIs 13/14): the whirl rate
///   d(alpha_j)/dt of the rotor in that CB **at t_end**, as the paper reports them ("these
///   results are for the end of the 1-s transient simulation"): one sample of a signal that
///   oscillates by hundreds to thousands of rpm; negative is backward whirl (against the spin).
/// * `mean_whirl_top_rpm` / `mean_whirl_bottom_rpm`: the smooth measure for design, the mean
///   whirl rate over the **last 50 ms** of the run (the whole run if shorter), from the
///   unwrapped contact angle.
/// * `backward_whirl_rpm`: a backward-whirl measure an optimiser can minimise smoothly:
///   the time average over the run and over both CBs of `max(0, -d(alpha)/dt) (r/c)^2`,
///   where `r` is the rotor's eccentricity in the CB and `c` the clearance. Weighting by
///   `(r/c)^2` makes it continuous (it is `max(0, -(dx dy' - dy dx'))/c^2`, no division by
///   `r`) and counts whirl only where the rotor is near the race. Zero means no backward
///   whirl; a fully developed backward whirl at rate W in contact gives about W.
/// * `contact_time_fraction`: fraction of the run with either CB in radial contact.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct Indices {
    /// PI 1: peak radial normal contact force, either CB, N.
    pub peak_radial_force_n: f64,
    /// PI 2: peak axial normal contact force (bottom CB), N.
    pub peak_axial_force_n: f64,
    /// PI 3: radial impulse, the larger CB's time integral of F_n, N s.
    pub radial_impulse_ns: f64,
    /// PI 4: axial impulse, N s.
    pub axial_impulse_ns: f64,
    /// PI 5: shaft speed decrease, rpm.
    pub shaft_speed_drop_rpm: f64,
    /// PI 6: final inner race speed (the faster race), rpm.
    pub final_race_speed_rpm: f64,
    /// PI 7: maximum drag power loss (both CBs), W.
    pub max_drag_power_w: f64,
    /// PI 8: maximum contact friction power loss (both CBs), W.
    pub max_contact_power_w: f64,
    /// PI 9: maximum total power loss, W.
    pub max_total_power_w: f64,
    /// PI 10: drag heat, J.
    pub drag_heat_j: f64,
    /// PI 11: contact heat, J.
    pub contact_heat_j: f64,
    /// PI 12: total heat, J.
    pub total_heat_j: f64,
    /// PI 13: whirl rate at the top CB at t_end, rpm.
    pub final_whirl_top_rpm: f64,
    /// PI 14: whirl rate at the bottom CB at t_end, rpm.
    pub final_whirl_bottom_rpm: f64,
    /// PI 15: minimum MB air gap, mm (negative: the rotor hit the MB stator).
    pub min_air_gap_mm: f64,
    /// Smooth backward-whirl measure, rpm (see the type's docs).
    pub backward_whirl_rpm: f64,
    /// Fraction of the run in radial contact.
    pub contact_time_fraction: f64,
    /// Peak radial normal force at the top CB, N (PI 1 is the larger of the two).
    pub peak_radial_force_top_n: f64,
    /// Peak radial normal force at the bottom CB, N.
    pub peak_radial_force_bottom_n: f64,
    /// When PI 1 occurred (the end of the integrator step that holds it), s.
    pub peak_radial_force_time_s: f64,
    /// Largest contact load on any ball of either CB, N (`drop::life`).
    pub max_ball_load_n: f64,
    /// Largest ball/inner race Hertz contact stress, Pa.
    pub max_contact_stress_inner_pa: f64,
    /// Largest ball/outer race Hertz contact stress, Pa.
    pub max_contact_stress_outer_pa: f64,
    /// Time any contact stress spends above `catcher_bearing.stress_limit_pa`, s.
    pub time_above_stress_limit_s: f64,
    /// Fatigue damage of the drop (Miner, worst row; 1 = failure).
    pub stress_damage_per_drop: f64,
    /// Drops the bearing can take, 1 / damage.
    pub drops_to_failure: f64,
    /// Largest inner race temperature rise over ambient, either CB, K.
    pub max_inner_race_temperature_rise_k: f64,
    /// Mean whirl rate at the top CB over the last 50 ms, rpm.
    pub mean_whirl_top_rpm: f64,
    /// Mean whirl rate at the bottom CB over the last 50 ms, rpm.
    pub mean_whirl_bottom_rpm: f64,
}

/// The 15 PI names in the paper's order.
pub const PI_NAMES: [&str; 15] = [
    "peak_radial_force_n",
    "peak_axial_force_n",
    "radial_impulse_ns",
    "axial_impulse_ns",
    "shaft_speed_drop_rpm",
    "final_race_speed_rpm",
    "max_drag_power_w",
    "max_contact_power_w",
    "max_total_power_w",
    "drag_heat_j",
    "contact_heat_j",
    "total_heat_j",
    "final_whirl_top_rpm",
    "final_whirl_bottom_rpm",
    "min_air_gap_mm",
];

/// Every output name an objective may use: the 15 PIs, the extra measures and the energy
/// residual.
pub const OUTPUT_NAMES: [&str; 31] = concat_names(PI_NAMES, EXTRA_NAMES);

/// The outputs beyond the 15 PIs, in the order of [`OUTPUT_NAMES`] (`energy_residual_percent`
/// and `wall_seconds`, which the run adds itself, stay last).
const EXTRA_NAMES: [&str; 16] = [
    "backward_whirl_rpm",
    "contact_time_fraction",
    "peak_radial_force_top_n",
    "peak_radial_force_bottom_n",
    "peak_radial_force_time_s",
    "max_ball_load_n",
    "max_contact_stress_inner_pa",
    "max_contact_stress_outer_pa",
    "time_above_stress_limit_s",
    "stress_damage_per_drop",
    "drops_to_failure",
    "max_inner_race_temperature_rise_k",
    "mean_whirl_top_rpm",
    "mean_whirl_bottom_rpm",
    "energy_residual_percent",
    "wall_seconds",
];

/// `a` then `b` (a compile error unless `C = A + B`).
const fn concat_names<const A: usize, const B: usize, const C: usize>(
    a: [&'static str; A],
    b: [&'static str; B],
) -> [&'static str; C] {
    assert!(A + B == C, "OUTPUT_NAMES: wrong length");
    let mut out = [""; C];
    let mut i = 0;
    while i < A {
        out[i] = a[i];
        i += 1;
    }
    let mut j = 0;
    while j < B {
        out[A + j] = b[j];
        j += 1;
    }
    out
}

impl Indices {
    /// The value of an index by name.
    pub fn get(&self, name: &str) -> Option<f64> {
        Some(match name {
            "peak_radial_force_n" => self.peak_radial_force_n,
            "peak_axial_force_n" => self.peak_axial_force_n,
            "radial_impulse_ns" => self.radial_impulse_ns,
            "axial_impulse_ns" => self.axial_impulse_ns,
            "shaft_speed_drop_rpm" => self.shaft_speed_drop_rpm,
            "final_race_speed_rpm" => self.final_race_speed_rpm,
            "max_drag_power_w" => self.max_drag_power_w,
            "max_contact_power_w" => self.max_contact_power_w,
            "max_total_power_w" => self.max_total_power_w,
            "drag_heat_j" => self.drag_heat_j,
            "contact_heat_j" => self.contact_heat_j,
            "total_heat_j" => self.total_heat_j,
            "final_whirl_top_rpm" => self.final_whirl_top_rpm,
            "final_whirl_bottom_rpm" => self.final_whirl_bottom_rpm,
            "min_air_gap_mm" => self.min_air_gap_mm,
            "backward_whirl_rpm" => self.backward_whirl_rpm,
            "contact_time_fraction" => self.contact_time_fraction,
            "peak_radial_force_top_n" => self.peak_radial_force_top_n,
            "peak_radial_force_bottom_n" => self.peak_radial_force_bottom_n,
            "peak_radial_force_time_s" => self.peak_radial_force_time_s,
            "max_ball_load_n" => self.max_ball_load_n,
            "max_contact_stress_inner_pa" => self.max_contact_stress_inner_pa,
            "max_contact_stress_outer_pa" => self.max_contact_stress_outer_pa,
            "time_above_stress_limit_s" => self.time_above_stress_limit_s,
            "stress_damage_per_drop" => self.stress_damage_per_drop,
            "drops_to_failure" => self.drops_to_failure,
            "max_inner_race_temperature_rise_k" => self.max_inner_race_temperature_rise_k,
            "mean_whirl_top_rpm" => self.mean_whirl_top_rpm,
            "mean_whirl_bottom_rpm" => self.mean_whirl_bottom_rpm,
            _ => return None,
        })
    }

    /// (name, value) pairs of the 15 PIs in order.
    pub fn pis(&self) -> Vec<(&'static str, f64)> {
        PI_NAMES.iter().map(|n| (*n, self.get(n).expect("known name"))).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn output_names_are_the_pis_then_the_extras_each_once() {
        assert_eq!(OUTPUT_NAMES[..PI_NAMES.len()], PI_NAMES);
        let mut names = OUTPUT_NAMES.to_vec();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), OUTPUT_NAMES.len(), "a name twice");
        // Every output but the two the run adds itself is an index.
        let ix = Indices { peak_radial_force_bottom_n: 7.0, ..Default::default() };
        for n in OUTPUT_NAMES {
            let run_adds = ["energy_residual_percent", "wall_seconds"].contains(&n);
            assert_eq!(ix.get(n).is_some(), !run_adds, "{n}");
        }
        assert_eq!(ix.get("peak_radial_force_bottom_n"), Some(7.0));
        assert_eq!(ix.get("energy_residual_percent"), None);
    }
}
