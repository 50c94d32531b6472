//! The paper's numbers typed into catcher agree with each other: the case files
//! (`studies/paper/case-*.toml`) carry Table 3's inputs, and the calibration's measurements
//! (`studies/paper-measurements.csv`) are Tables 4-6 cell by cell. Both are checked against the
//! typed reference values in `catcher::report::paper` (`tables.rs`), so a typo in either
//! place fails here.

use catcher::drop::PI_NAMES;
use catcher::report::paper::{paper_value, TABLE3, TABLES};

fn repo(p: &str) -> String {
    format!("{}/{p}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn case_files_carry_table_3() {
    for c in TABLE3 {
        let path = repo(&format!("studies/paper/case-{}.toml", c.name));
        let t: toml::Table = std::fs::read_to_string(&path).unwrap().parse().unwrap();
        let get = |sec: &str, key: &str| {
            t.get(sec)
                .and_then(|s| s.get(key))
                .and_then(|v| v.as_float())
                .unwrap_or_else(|| panic!("{path}: no [{sec}] {key}"))
        };
        // Table 3 prints rounded values (88.96 N for 20 lbf = 88.964 N): compare to 1e-3.
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-3 * b.abs().max(1.0);
        let pairs = [
            ("static_friction", get("contact", "static_friction"), c.mu_s),
            ("dynamic_friction", get("contact", "dynamic_friction"), c.mu_d),
            ("preload_n", get("catcher_bearing", "preload_n"), c.preload_n),
            (
                "radial_damping (N s/mm)",
                get("support", "radial_damping_n_s_per_m") / 1000.0,
                c.damping_n_s_per_mm,
            ),
            ("side_load_x_n", get("magnetic_bearing", "side_load_x_n"), c.side_load_n),
        ];
        for (key, file, table) in pairs {
            assert!(close(file, table), "{path}: {key} = {file}, Table 3 says {table}");
        }
    }
}

#[test]
fn measurements_are_tables_4_to_6() {
    let path = repo("studies/paper-measurements.csv");
    let text = std::fs::read_to_string(&path).unwrap();
    let mut seen = 0;
    for line in text.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let pi = PI_NAMES.iter().position(|n| *n == f[1]).map(|i| i + 1);
        let pi = pi.unwrap_or_else(|| panic!("{path}: output {} is not a PI", f[1]));
        let value: f64 = f[2].parse().unwrap();
        assert_eq!(paper_value(f[0], pi), Some(value), "{path}: {line}");
        seen += 1;
    }
    // Every cell of the three tables once: 15 cases x 15 PIs.
    let cells: usize = TABLES.iter().map(|t| t.cases.len() * 15).sum();
    assert_eq!((seen, cells), (225, 225));
}
