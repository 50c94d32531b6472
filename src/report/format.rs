//! Numbers in reports: one formatter with a few house styles (markdown tables, plot axes,
//! calibration and Pareto tables), so that each report states its style once.

/// How [`format_number`] writes a number: checked in this order, non-finite, zero,
/// scientific, then the first fixed tier whose threshold |v| reaches.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NumberStyle {
    /// Text for NaN and infinities (None: Rust's own `NaN`, `inf`).
    pub non_finite: Option<&'static str>,
    /// Magnitudes below this are written as `0` (0.0: never; `f64::from_bits(1)`: exact zero).
    pub zero_below: f64,
    /// Non-zero magnitudes outside `[lo, hi)` in scientific notation with this many decimals.
    pub scientific: Option<(f64, f64, usize)>,
    /// `(threshold, decimals)`, largest threshold first: |v| >= threshold gets those decimals.
    pub fixed: &'static [(f64, usize)],
    /// Decimals below every threshold.
    pub small: usize,
}

/// Write `v` in style `s`.
pub fn format_number(v: f64, s: &NumberStyle) -> String {
    let a = v.abs();
    if !v.is_finite() {
        return s.non_finite.map_or_else(|| format!("{v}"), str::to_string);
    }
    if a < s.zero_below {
        return "0".into();
    }
    if let Some((lo, hi, d)) = s.scientific {
        if a != 0.0 && !(lo..hi).contains(&a) {
            return format!("{v:.d$e}");
        }
    }
    let d = s.fixed.iter().find(|(t, _)| a >= *t).map_or(s.small, |x| x.1);
    format!("{v:.d$}")
}

/// About four significant digits, never scientific: the paper report's tables.
pub const TABLE_STYLE: NumberStyle = NumberStyle {
    non_finite: None,
    zero_below: 0.0,
    scientific: None,
    fixed: &[(1000.0, 0), (100.0, 1), (1.0, 2)],
    small: 3,
};

/// Design tables (Pareto fronts, calibrations): scientific outside 1e-3 .. 1e6, `-` for a
/// missing value.
pub const DESIGN_STYLE: NumberStyle = NumberStyle {
    non_finite: Some("-"),
    zero_below: 0.0,
    scientific: Some((1e-3, 1e6, 3)),
    fixed: &[(100.0, 0), (1.0, 3)],
    small: 4,
};

/// Calibration tables: [`DESIGN_STYLE`] with an exact zero as `0` and NaN as `NaN`.
pub const CALIBRATION_STYLE: NumberStyle =
    NumberStyle { non_finite: None, zero_below: f64::from_bits(1), ..DESIGN_STYLE };

/// Plot axis labels: short, scientific outside 1e-3 .. 1e5, tiny values as 0.
pub const AXIS_STYLE: NumberStyle = NumberStyle {
    non_finite: None,
    zero_below: 1e-12,
    scientific: Some((1e-3, 1e5, 2)),
    fixed: &[(100.0, 0), (1.0, 2)],
    small: 4,
};

/// A number with about four significant digits ([`TABLE_STYLE`]).
pub fn fmt_num(x: f64) -> String {
    format_number(x, &TABLE_STYLE)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn machine_sentence_names_the_chain_to_its_root_and_the_simulator() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let case = dir.join("studies/paper/../paper/case-I-2.toml");
        let s = machine_sentence(&case);
        let clean = crate::util::lexical_clean(&case);
        assert!(s.starts_with(&format!("Machine `{}` (base chain `", clean.display())), "{s}");
        assert!(
            s.contains("case-I-2.toml` -> `") && s.contains("/studies/reference-machine.toml`)"),
            "{s}"
        );
        assert!(
            s.ends_with(&format!("simulator `{}`.", crate::objective::SIMULATOR_VERSION)),
            "{s}"
        );
        // A root replaced: the chain ends on the given machine (and its own chain).
        let cal = dir.join("studies/reference-machine-calibrated.toml");
        let chain = crate::machine::base_chain(&case, Some(&cal));
        assert_eq!(chain.len(), 3, "{chain:?}");
        assert_eq!(chain[1], cal);
        assert!(chain[2].ends_with("reference-machine.toml"), "{chain:?}");
    }

    #[test]
    fn styles_write_what_each_report_wrote() {
        let t = |v| format_number(v, &TABLE_STYLE);
        assert_eq!([t(9387.4), t(243.66), t(4.344), t(0.1834)], ["9387", "243.7", "4.34", "0.183"]);
        assert_eq!(t(f64::NAN), "NaN");
        let d = |v| format_number(v, &DESIGN_STYLE);
        assert_eq!(
            [d(2.5e6), d(1234.4), d(3.17), d(0.5), d(0.0)],
            ["2.500e6", "1234", "3.170", "0.5000", "0.0000"]
        );
        assert_eq!([d(-1e-4), d(f64::INFINITY)], ["-1.000e-4", "-"]);
        let exact_zero =
            NumberStyle { non_finite: None, zero_below: f64::from_bits(1), ..DESIGN_STYLE };
        assert_eq!(
            [format_number(0.0, &exact_zero), format_number(f64::NAN, &exact_zero)],
            ["0", "NaN"]
        );
        assert_eq!(format_number(1e-300, &exact_zero), "1.000e-300");
        let x = |v| format_number(v, &AXIS_STYLE);
        assert_eq!(
            [x(1e-13), x(2.0e5), x(150.0), x(2.5), x(0.01)],
            ["0", "2.00e5", "150", "2.50", "0.0100"]
        );
    }
}

/// An output's axis label with its unit in parentheses, read from the name's unit suffix (the
/// project's naming rule: `peak_radial_force_n` -> `peak_radial_force_n (N)`); a name without
/// a known suffix is returned as it is. Longer suffixes are tried first (`_ns` before `_n`).
pub fn with_unit(output: &str) -> String {
    const SUFFIXES: [(&str, &str); 12] = [
        ("_n_s_per_m", "N s/m"),
        ("_percent", "%"),
        ("_rpm", "rpm"),
        ("_ns", "N s"),
        ("_mm", "mm"),
        ("_pa", "Pa"),
        ("_n", "N"),
        ("_j", "J"),
        ("_w", "W"),
        ("_k", "K"),
        ("_s", "s"),
        ("_m", "m"),
    ];
    match SUFFIXES.iter().find(|(s, _)| output.ends_with(s)) {
        Some((_, unit)) => format!("{output} ({unit})"),
        None => output.to_string(),
    }
}

#[cfg(test)]
mod unit_tests {
    use super::with_unit;

    #[test]
    fn axis_labels_carry_the_unit_of_the_names_suffix() {
        assert_eq!(with_unit("peak_radial_force_n"), "peak_radial_force_n (N)");
        assert_eq!(with_unit("radial_impulse_ns"), "radial_impulse_ns (N s)");
        assert_eq!(with_unit("total_heat_j"), "total_heat_j (J)");
        assert_eq!(with_unit("backward_whirl_rpm"), "backward_whirl_rpm (rpm)");
        assert_eq!(with_unit("min_air_gap_mm"), "min_air_gap_mm (mm)");
        assert_eq!(with_unit("max_contact_stress_inner_pa"), "max_contact_stress_inner_pa (Pa)");
        assert_eq!(with_unit("energy_residual_percent"), "energy_residual_percent (%)");
        assert_eq!(with_unit("contact_time_fraction"), "contact_time_fraction");
        assert_eq!(with_unit("loss"), "loss");
    }
}

/// One sentence naming the machine a run used: the objective's (or study's) machine file, its
/// base chain down to the root (replaced by `--machine` when one was given) and the simulator
/// version, so a report says which machine its numbers are of.
pub fn machine_sentence(machine_file: &std::path::Path) -> String {
    let root = crate::machine::machine_root();
    let chain: Vec<String> = crate::machine::base_chain(machine_file, root.as_deref())
        .iter()
        .map(|p| format!("`{}`", crate::util::lexical_clean(p).display()))
        .collect();
    let via = match chain.len() {
        0 | 1 => String::new(),
        _ => format!(" (base chain {})", chain.join(" -> ")),
    };
    let over = root.map_or(String::new(), |r| {
        format!(", its root replaced by `--machine {}`", crate::util::lexical_clean(&r).display())
    });
    format!(
        "Machine {}{via}{over}; simulator `{}`.",
        chain.first().cloned().unwrap_or_else(|| format!("`{}`", machine_file.display())),
        crate::objective::SIMULATOR_VERSION
    )
}
