//! The `catcher bearing` table: stiffness, mounted contact angles, ball loads and Hertz
//! pressures of the catcher bearing over inner race speed and preload (Fig. 8 of the paper
//! as numbers).
//!
//! Each entry solves one row under pure axial preload with the general load-controlled
//! solver ([`super::quasi_static::RowModel::solve`]; warm-started along the speeds of each
//! preload) and doubles it into the CB ([`super::quasi_static::cb_stiffness`]).

use super::quasi_static::{cb_stiffness, RowModel, RowSolution};
use super::{BallBearing, BearingError};
use serde::Serialize;
use std::fmt::Write as _;

/// The default speeds of the table, rpm: 0 to 40 000 in steps of 5 000.
pub const DEFAULT_SPEEDS_RPM: [f64; 9] =
    [0.0, 5000.0, 10000.0, 15000.0, 20000.0, 25000.0, 30000.0, 35000.0, 40000.0];

/// The default preloads of the table, N (the paper's cases II).
pub const DEFAULT_PRELOADS_N: [f64; 3] = [88.96, 222.41, 355.86];

/// The keys of every `catcher bearing --json` object, in [`BearingRow`]'s field order
/// (scripts depend on them; a row serialises with exactly these).
pub const JSON_KEYS: [&str; 13] = [
    "speed_rpm",
    "preload_n",
    "row_radial_stiffness_n_per_m",
    "row_axial_stiffness_n_per_m",
    "cb_radial_stiffness_n_per_m",
    "cb_axial_stiffness_n_per_m",
    "contact_angle_inner_deg",
    "contact_angle_outer_deg",
    "max_ball_load_n",
    "max_contact_pressure_inner_pa",
    "max_contact_pressure_outer_pa",
    "axial_deflection_m",
    "centrifugal_force_n",
];

/// One line of the table: one speed and one preload.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BearingRow {
    /// Inner race speed, rpm.
    pub speed_rpm: f64,
    /// Axial preload (carried by each row), N.
    pub preload_n: f64,
    /// Radial stiffness K(1,1) of one row, N/m.
    pub row_radial_stiffness_n_per_m: f64,
    /// Axial stiffness K(3,3) of one row, N/m.
    pub row_axial_stiffness_n_per_m: f64,
    /// Radial stiffness of the CB (sum of its rows), N/m.
    pub cb_radial_stiffness_n_per_m: f64,
    /// Axial stiffness of the CB (sum of its rows), N/m.
    pub cb_axial_stiffness_n_per_m: f64,
    /// Mounted inner contact angle, deg.
    pub contact_angle_inner_deg: f64,
    /// Mounted outer contact angle, deg.
    pub contact_angle_outer_deg: f64,
    /// Largest ball contact load (inner or outer), N.
    pub max_ball_load_n: f64,
    /// Largest Hertz pressure at the inner race, Pa.
    pub max_contact_pressure_inner_pa: f64,
    /// Largest Hertz pressure at the outer race, Pa.
    pub max_contact_pressure_outer_pa: f64,
    /// Axial deflection of the inner race relative to the outer under the preload, m.
    pub axial_deflection_m: f64,
    /// Ball centrifugal force, N.
    pub centrifugal_force_n: f64,
}

/// The table over `speeds_rpm` x `preloads_n` (preload-major: all speeds of the first
/// preload, then the next). Errors on a non-finite speed, a non-positive preload or a solve
/// that does not converge (the error names load and speed).
pub fn bearing_table(
    b: &BallBearing,
    speeds_rpm: &[f64],
    preloads_n: &[f64],
) -> Result<Vec<BearingRow>, BearingError> {
    let model = RowModel::new(b)?;
    if let Some(s) = speeds_rpm.iter().find(|s| !s.is_finite()) {
        return Err(BearingError::InvalidInput(format!("speed {s} rpm is not finite")));
    }
    let mut rows = Vec::with_capacity(speeds_rpm.len() * preloads_n.len());
    for &fa in preloads_n {
        if !(fa.is_finite() && fa > 0.0) {
            return Err(BearingError::InvalidInput(format!("preload {fa} N must be positive")));
        }
        let mut prev: Option<RowSolution> = None;
        for &n in speeds_rpm {
            let w = n * std::f64::consts::PI / 30.0;
            let s = model.solve([0.0, 0.0, fa, 0.0, 0.0], w, prev.as_ref())?;
            let (kr, ka) = (s.radial_stiffness(), s.axial_stiffness());
            let (cr, ca) = cb_stiffness(b.rows, kr, ka);
            let (ai, ao) = s.contact_angles();
            rows.push(BearingRow {
                speed_rpm: n,
                preload_n: fa,
                row_radial_stiffness_n_per_m: kr,
                row_axial_stiffness_n_per_m: ka,
                cb_radial_stiffness_n_per_m: cr,
                cb_axial_stiffness_n_per_m: ca,
                contact_angle_inner_deg: ai.to_degrees(),
                contact_angle_outer_deg: ao.to_degrees(),
                max_ball_load_n: s.max_ball_load_n,
                max_contact_pressure_inner_pa: s.max_pressure_inner_pa,
                max_contact_pressure_outer_pa: s.max_pressure_outer_pa,
                axial_deflection_m: s.displacement[2],
                centrifugal_force_n: model.centrifugal_force(w),
            });
            prev = Some(s);
        }
    }
    Ok(rows)
}

/// The table as aligned text for a terminal, in engineering units (N/um, GPa, um).
pub fn format_table(rows: &[BearingRow]) -> String {
    let head = [
        "speed rpm",
        "preload N",
        "row Kr N/um",
        "row Ka N/um",
        "CB Kr N/um",
        "CB Ka N/um",
        "a_i deg",
        "a_o deg",
        "Qmax N",
        "p_i GPa",
        "p_o GPa",
        "d_a um",
        "Fc N",
    ];
    let cells: Vec<[String; 13]> = rows
        .iter()
        .map(|r| {
            [
                format!("{:.0}", r.speed_rpm),
                format!("{:.2}", r.preload_n),
                format!("{:.2}", r.row_radial_stiffness_n_per_m * 1e-6),
                format!("{:.2}", r.row_axial_stiffness_n_per_m * 1e-6),
                format!("{:.2}", r.cb_radial_stiffness_n_per_m * 1e-6),
                format!("{:.2}", r.cb_axial_stiffness_n_per_m * 1e-6),
                format!("{:.3}", r.contact_angle_inner_deg),
                format!("{:.3}", r.contact_angle_outer_deg),
                format!("{:.2}", r.max_ball_load_n),
                format!("{:.3}", r.max_contact_pressure_inner_pa * 1e-9),
                format!("{:.3}", r.max_contact_pressure_outer_pa * 1e-9),
                format!("{:.3}", r.axial_deflection_m * 1e6),
                format!("{:.3}", r.centrifugal_force_n),
            ]
        })
        .collect();
    let mut width: Vec<usize> = head.iter().map(|h| h.len()).collect();
    for c in &cells {
        for (w, s) in width.iter_mut().zip(c) {
            *w = (*w).max(s.len());
        }
    }
    let mut out = String::new();
    let line = |out: &mut String, items: &mut dyn Iterator<Item = &str>| {
        let parts: Vec<String> =
            items.zip(&width).map(|(s, w)| format!("{s:>w$}", w = *w)).collect();
        let _ = writeln!(out, "{}", parts.join("  ").trim_end());
    };
    line(&mut out, &mut head.iter().copied());
    for c in &cells {
        line(&mut out, &mut c.iter().map(String::as_str));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stiffness_rises_with_preload_and_falls_with_speed() {
        let b = BallBearing::reference();
        let rows = bearing_table(&b, &DEFAULT_SPEEDS_RPM, &DEFAULT_PRELOADS_N).unwrap();
        assert_eq!(rows.len(), 27);
        let at = |p: usize, s: usize| rows[p * 9 + s];
        for p in 0..3 {
            for s in 1..9 {
                let (a, b) = (at(p, s - 1), at(p, s));
                assert!(b.cb_radial_stiffness_n_per_m < a.cb_radial_stiffness_n_per_m);
                assert!(b.cb_axial_stiffness_n_per_m < a.cb_axial_stiffness_n_per_m);
                assert!(b.contact_angle_inner_deg > a.contact_angle_inner_deg);
                assert!(b.contact_angle_outer_deg < a.contact_angle_outer_deg);
            }
            if p > 0 {
                for s in 0..9 {
                    let (lo, hi) = (at(p - 1, s), at(p, s));
                    assert!(hi.cb_radial_stiffness_n_per_m > lo.cb_radial_stiffness_n_per_m);
                    assert!(hi.cb_axial_stiffness_n_per_m > lo.cb_axial_stiffness_n_per_m);
                    assert!(hi.max_ball_load_n > lo.max_ball_load_n);
                }
            }
        }
        let r = at(0, 0);
        assert_eq!(r.cb_radial_stiffness_n_per_m, 2.0 * r.row_radial_stiffness_n_per_m);
        assert!((r.contact_angle_inner_deg - r.contact_angle_outer_deg).abs() < 1e-9);
    }

    #[test]
    fn table_keys_and_text() {
        let b = BallBearing::reference();
        let rows = bearing_table(&b, &[0.0, 40000.0], &[88.96]).unwrap();
        let v = serde_json::to_value(rows[0]).unwrap();
        let mut keys: Vec<&str> = v.as_object().unwrap().keys().map(|k| k.as_str()).collect();
        keys.sort();
        let mut want = JSON_KEYS.to_vec();
        want.sort();
        assert_eq!(keys, want, "a row serialises with exactly the documented keys");
        let text = format_table(&rows);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 3);
        assert!(lines[0].contains("CB Kr N/um") && lines[2].trim_start().starts_with("40000"));
        assert!(bearing_table(&b, &[f64::NAN], &[88.96]).is_err());
        assert!(bearing_table(&b, &[0.0], &[0.0]).is_err());
    }
}
