//! The paper's published numbers as typed reference values: Table 3 (the 19 simulation
//! cases), Tables 4-6 (the 15 PIs of Cases I-III), the PI labels, the case groups, and how
//! close a set of numbers comes to the tables. Tests that check the paper's numbers use these.

/// One row of the paper's Table 3 (simulation cases).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperCase {
    /// Case name as in Table 3 (`I-1` ...).
    pub name: &'static str,
    /// Static friction coefficient mu_s.
    pub mu_s: f64,
    /// Dynamic friction coefficient mu_d.
    pub mu_d: f64,
    /// Axial preload F_a, N.
    pub preload_n: f64,
    /// Radial support damping C_s, N s/mm (as the paper gives it).
    pub damping_n_s_per_mm: f64,
    /// MB side load F_sl, N.
    pub side_load_n: f64,
}

const fn case(
    name: &'static str,
    mu_s: f64,
    mu_d: f64,
    preload_n: f64,
    damping_n_s_per_mm: f64,
    side_load_n: f64,
) -> PaperCase {
    PaperCase { name, mu_s, mu_d, preload_n, damping_n_s_per_mm, side_load_n }
}

/// The paper's Table 3 ("Simulation cases"), typed from its text.
pub const TABLE3: [PaperCase; 19] = [
    case("I-1", 0.2, 0.05, 88.96, 87.6, 444.82),
    case("I-2", 0.3, 0.1, 88.96, 87.6, 444.82),
    case("I-3", 0.4, 0.2, 88.96, 87.6, 444.82),
    case("I-4", 0.45, 0.25, 88.96, 87.6, 444.82),
    case("I-5", 0.5, 0.3, 88.96, 87.6, 444.82),
    case("II-1", 0.4, 0.2, 88.96, 87.6, 0.0),
    case("II-2", 0.4, 0.2, 222.41, 87.6, 0.0),
    case("II-3", 0.4, 0.2, 355.86, 87.6, 0.0),
    case("III-1", 0.3, 0.1, 88.96, 0.876, 0.0),
    case("III-2", 0.3, 0.1, 88.96, 1.75, 0.0),
    case("III-3", 0.3, 0.1, 88.96, 3.50, 0.0),
    case("III-4", 0.3, 0.1, 88.96, 8.76, 0.0),
    case("III-5", 0.3, 0.1, 88.96, 17.5, 0.0),
    case("III-6", 0.3, 0.1, 88.96, 43.8, 0.0),
    case("III-7", 0.3, 0.1, 88.96, 87.6, 0.0),
    case("IV-1", 0.3, 0.1, 88.96, 87.6, 0.0),
    case("IV-2", 0.4, 0.2, 88.96, 87.6, 0.0),
    case("IV-3", 0.45, 0.25, 88.96, 87.6, 0.0),
    case("IV-4", 0.5, 0.3, 88.96, 87.6, 0.0),
];

/// A published PI table: `values[pi][case]` with PIs 1-15 in the paper's order.
#[derive(Debug, Clone, Copy)]
pub struct PaperTable {
    /// Table number in the paper.
    pub number: u32,
    /// Its caption.
    pub title: &'static str,
    /// The cases (columns).
    pub cases: &'static [&'static str],
    /// PI rows, each with one value per case.
    pub values: [&'static [f64]; 15],
}

/// The paper's Table 4, "Performance indices for Case I", typed from its text.
pub const TABLE4: PaperTable = PaperTable {
    number: 4,
    title: "Performance indices for Case I (friction, with side load)",
    cases: &["I-1", "I-2", "I-3", "I-4", "I-5"],
    values: [
        &[3253.0, 3264.0, 3268.0, 3256.0, 9387.0],
        &[1294.0, 1311.0, 1296.0, 1293.0, 1295.0],
        &[244.15, 243.66, 242.78, 262.61, 471.85],
        &[311.13, 311.16, 311.16, 311.15, 311.48],
        &[4.34, 8.66, 13.52, 15.51, 17.17],
        &[13762.0, 29208.0, 39283.0, 39424.0, 39441.0],
        &[153.4, 538.6, 1042.4, 1303.3, 1522.2],
        &[10509.0, 20993.0, 41783.0, 52018.0, 88698.0],
        &[10684.0, 21170.0, 41965.0, 52204.0, 90096.0],
        &[63.3, 216.7, 575.0, 707.7, 1283.4],
        &[1177.2, 1884.9, 2280.0, 2369.9, 2156.2],
        &[1241.6, 2102.6, 2856.2, 3079.6, 3471.6],
        &[653.0, 607.0, 1100.0, -1839.0, 822.0],
        &[-1222.0, -920.0, -37.0, 638.0, -1776.0],
        &[0.183, 0.182, 0.174, 0.173, 0.139],
    ],
};

/// The paper's Table 5, "Performance indices for Case II", typed from its text.
pub const TABLE5: PaperTable = PaperTable {
    number: 5,
    title: "Performance indices for Case II (axial preload)",
    cases: &["II-1", "II-2", "II-3"],
    values: [
        &[4917.0, 5810.0, 6324.0],
        &[1316.0, 1461.0, 1518.0],
        &[550.74, 554.12, 560.53],
        &[311.16, 311.17, 311.16],
        &[16.93, 17.07, 17.25],
        &[39708.0, 39699.0, 39688.0],
        &[1389.0, 1446.3, 1512.6],
        &[38992.0, 40593.0, 40812.0],
        &[39502.0, 41172.0, 41415.0],
        &[1228.1, 1266.4, 1316.3],
        &[2105.1, 2112.0, 2119.6],
        &[3357.4, 3403.6, 3460.9],
        &[-2143.9, -1729.6, -1218.4],
        &[-2249.1, -1148.2, -3346.7],
        &[0.22, 0.222, 0.23],
    ],
};

/// The paper's Table 6, "Performance indices for Case III", typed from its text.
pub const TABLE6: PaperTable = PaperTable {
    number: 6,
    title: "Performance indices for Case III (support damping)",
    cases: &["III-1", "III-2", "III-3", "III-4", "III-5", "III-6", "III-7"],
    values: [
        &[1078.5, 834.9, 813.7, 996.7, 1242.4, 1710.3, 2012.6],
        &[1310.2, 1325.7, 1313.9, 1319.5, 1323.4, 1324.8, 1321.5],
        &[665.0, 454.0, 283.0, 88.5, 65.3, 244.4, 467.5],
        &[311.16, 311.16, 311.16, 311.16, 311.16, 311.16, 311.16],
        &[15.17, 12.72, 9.88, 5.70, 5.18, 8.63, 13.03],
        &[38793.0, 38794.0, 33923.0, 22548.0, 21266.0, 29549.0, 39392.0],
        &[1295.8, 997.4, 686.3, 290.3, 258.2, 550.4, 1057.8],
        &[5692.9, 5363.9, 5120.1, 5144.6, 6851.2, 9480.9, 11933.0],
        &[5699.9, 5368.2, 5122.1, 5146.2, 6919.1, 9545.1, 11998.0],
        &[634.1, 415.2, 243.1, 123.1, 106.3, 183.8, 451.4],
        &[2310.9, 2236.5, 1991.3, 1347.1, 1242.1, 1874.7, 2201.6],
        &[2953.6, 2658.0, 2238.4, 1471.6, 1349.3, 2062.5, 2662.6],
        &[-2913.0, -1319.0, -3389.0, 288.0, -945.0, -1869.0, -3427.0],
        &[-1459.0, -2874.0, -590.0, -1247.0, 32.0, -4299.0, -2028.0],
        &[0.05, 0.073, 0.126, 0.176, 0.202, 0.220, 0.227],
    ],
};

/// The three published tables.
pub const TABLES: [PaperTable; 3] = [TABLE4, TABLE5, TABLE6];

/// Short labels of the 15 PIs (with units).
pub const PI_LABELS: [&str; 15] = [
    "peak radial force, N",
    "peak axial force, N",
    "radial impulse, N s",
    "axial impulse, N s",
    "shaft speed drop, rpm",
    "final race speed, rpm",
    "max drag power, W",
    "max contact power, W",
    "max total power, W",
    "drag heat, J",
    "contact heat, J",
    "total heat, J",
    "final whirl top, rpm",
    "final whirl bottom, rpm",
    "min MB air gap, mm",
];

/// The paper's published value of PI `pi` (1-15) for a case. Case IV has no table; its
/// IV-1 and IV-2 have the inputs of III-7 and II-1 (Table 3), whose values are used.
pub fn paper_value(case: &str, pi: usize) -> Option<f64> {
    let case = match case {
        "IV-1" => "III-7",
        "IV-2" => "II-1",
        c => c,
    };
    TABLES.iter().find_map(|t| {
        let j = t.cases.iter().position(|c| *c == case)?;
        Some(t.values[pi - 1][j])
    })
}

/// Case I (friction, with side load).
pub const CASE_I: [&str; 5] = ["I-1", "I-2", "I-3", "I-4", "I-5"];
/// Case II (axial preload).
pub const CASE_II: [&str; 3] = ["II-1", "II-2", "II-3"];
/// Case III (support damping).
pub const CASE_III: [&str; 7] = ["III-1", "III-2", "III-3", "III-4", "III-5", "III-6", "III-7"];
/// Case IV (friction, without side load).
pub const CASE_IV: [&str; 4] = ["IV-1", "IV-2", "IV-3", "IV-4"];
/// Case I cases with the mu_d of IV-1..IV-4 (with side load).
pub const CASE_I_SL: [&str; 4] = ["I-2", "I-3", "I-4", "I-5"];

/// A source of PI values: `(case, pi 1-15) -> value`.
pub type Lookup<'a> = dyn Fn(&str, usize) -> Option<f64> + 'a;

/// The PIs whose cells are counted when a set of numbers is compared with Tables 4-6: all but
/// PI 4 (the axial impulse is the weight times the time in every case) and PIs 13/14 (one
/// sample of an oscillating whirl rate at t_end, their sign flips), as in the calibration.
pub const COMPARED_PIS: [usize; 12] = [1, 2, 3, 5, 6, 7, 8, 9, 10, 11, 12, 15];

/// How close a set of numbers comes to the paper's tables over some cells.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Agreement {
    /// Cells compared (a published value for each).
    pub cells: usize,
    /// Cells within 30 % of the paper's value.
    pub within_30_percent: usize,
    /// Median over the cells of |ln(ours / paper)|; a missing value or a ratio <= 0 counts as
    /// infinitely far.
    pub median_abs_log_ratio: f64,
}

/// Compare `ours` with the paper on PIs [`COMPARED_PIS`] of `cases` (those with a published
/// value; a missing one of ours counts as a cell outside 30 %).
pub fn agreement(ours: &Lookup, cases: &[&str]) -> Agreement {
    let mut logs = Vec::new();
    let mut within = 0;
    for c in cases {
        for pi in COMPARED_PIS {
            let Some(p) = paper_value(c, pi) else { continue };
            let o = ours(c, pi).unwrap_or(f64::NAN);
            within += usize::from(((o - p) / p).abs() <= 0.3);
            let r = o / p;
            logs.push(if r > 0.0 { r.ln().abs() } else { f64::INFINITY });
        }
    }
    logs.sort_by(f64::total_cmp);
    let n = logs.len();
    let median = if n == 0 { f64::NAN } else { 0.5 * (logs[(n - 1) / 2] + logs[n / 2]) };
    Agreement { cells: n, within_30_percent: within, median_abs_log_ratio: median }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn agreement_counts_cells_and_takes_the_median() {
        // The paper against itself: every cell, all within, median 0.
        let paper = |c: &str, pi: usize| paper_value(c, pi);
        let all: Vec<&str> = TABLES.iter().flat_map(|t| t.cases.iter().copied()).collect();
        let a = agreement(&paper, &all);
        assert_eq!((a.cells, a.within_30_percent, a.median_abs_log_ratio), (180, 180, 0.0));
        // Case II at x1.5 but PI 1 at x1.2: 3 of 36 within; the median is ln 1.5.
        let off = |c: &str, pi: usize| Some(paper_value(c, pi)? * if pi == 1 { 1.2 } else { 1.5 });
        let a = agreement(&off, &CASE_II);
        assert_eq!((a.cells, a.within_30_percent), (36, 3));
        assert!((a.median_abs_log_ratio - 1.5f64.ln()).abs() < 1e-12);
        // Missing or sign-flipped values are outside, infinitely far; IV-3 has no paper cell.
        let flip = |c: &str, pi: usize| if pi < 12 { None } else { Some(-paper_value(c, pi)?) };
        let a = agreement(&flip, &["I-1", "IV-3"]);
        assert_eq!((a.cells, a.within_30_percent, a.median_abs_log_ratio), (12, 0, f64::INFINITY));
    }

    #[test]
    fn paper_lookup_and_case_iv_aliases() {
        assert_eq!(paper_value("I-5", 1), Some(9387.0));
        assert_eq!(paper_value("III-3", 15), Some(0.126));
        assert_eq!(paper_value("IV-1", 1), paper_value("III-7", 1));
        assert_eq!(paper_value("IV-3", 1), None);
        for t in TABLES {
            for row in t.values {
                assert_eq!(row.len(), t.cases.len(), "table {}", t.number);
            }
        }
    }
}
