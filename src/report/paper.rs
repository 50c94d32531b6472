//! The paper report: our 15 PIs for the 19 cases of the paper's Table 3 beside the
//! published Tables 4-6, the plots of Figs. 23-30 with the paper's points on the same axes,
//! and a checklist of the trends the paper states, computed from the numbers.
//!
//! Input: `reports/paper/indices.csv` (from `catcher study studies/paper.toml`), and if
//! present `reports/paper-sensitivity/indices.csv` (from `studies/paper-sensitivity.toml`).
//! Output: `README.md` and `fig23.svg` ... `fig30.svg` in the study folder.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::plot::{write_figure, Panel, Series};
use crate::drop::PI_NAMES;
use crate::study::StudyTable;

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

/// A source of PI values: `(case, pi 1-15) -> value`.
type Lookup<'a> = dyn Fn(&str, usize) -> Option<f64> + 'a;

/// One trend of the paper and whether it holds for a set of numbers.
#[derive(Debug, Clone)]
pub struct Trend {
    /// The claim, as the paper states it.
    pub claim: String,
    /// Where the paper says it.
    pub source: &'static str,
    /// Holds for our numbers (None: cannot be decided from them).
    pub ours: Option<bool>,
    /// Holds for the paper's own published numbers (None: not all published).
    pub paper: Option<bool>,
    /// The numbers behind our verdict.
    pub detail: String,
}

fn series(f: &Lookup, cases: &[&str], pi: usize) -> Option<Vec<f64>> {
    cases.iter().map(|c| f(c, pi)).collect()
}

fn argmin(v: &[f64]) -> usize {
    let mut k = 0;
    for (i, x) in v.iter().enumerate() {
        if *x < v[k] {
            k = i;
        }
    }
    k
}

fn fmt_list(v: &[f64]) -> String {
    v.iter().map(|x| fmt_num(*x)).collect::<Vec<_>>().join(", ")
}

/// A number with about four significant digits.
pub fn fmt_num(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    let a = x.abs();
    if a >= 1000.0 {
        format!("{x:.0}")
    } else if a >= 100.0 {
        format!("{x:.1}")
    } else if a >= 1.0 {
        format!("{x:.2}")
    } else {
        format!("{x:.3}")
    }
}

const CASE_I: [&str; 5] = ["I-1", "I-2", "I-3", "I-4", "I-5"];
const CASE_II: [&str; 3] = ["II-1", "II-2", "II-3"];
const CASE_III: [&str; 7] = ["III-1", "III-2", "III-3", "III-4", "III-5", "III-6", "III-7"];
const CASE_IV: [&str; 4] = ["IV-1", "IV-2", "IV-3", "IV-4"];
/// Case I cases with the mu_d of IV-1..IV-4 (with side load).
const CASE_I_SL: [&str; 4] = ["I-2", "I-3", "I-4", "I-5"];

/// Evaluate one claim on a lookup: `(holds, detail)` or None when a value is missing.
type Check = fn(&Lookup, Option<&Lookup>) -> Option<(bool, String)>;

fn check_friction_raises(f: &Lookup, _: Option<&Lookup>) -> Option<(bool, String)> {
    let mut rising = Vec::new();
    let mut not = Vec::new();
    for pi in 5..=12 {
        let v = series(f, &CASE_I, pi)?;
        if v[4] > v[0] {
            rising.push(pi);
        } else {
            not.push(pi);
        }
    }
    Some((
        not.is_empty(),
        format!(
            "I-5 above I-1 for PIs {:?}{}",
            rising,
            if not.is_empty() { String::new() } else { format!("; not for PIs {not:?}") }
        ),
    ))
}

fn check_backward_whirl(f: &Lookup, bw: Option<&Lookup>) -> Option<(bool, String)> {
    let p = series(f, &CASE_I, 1)?;
    let before = p[..4].iter().cloned().fold(f64::MIN, f64::max);
    let force = p[4] >= 1.5 * before;
    let mut detail = format!(
        "peak force I-5 {} N vs at most {} N for I-1..I-4 (x{:.2}, needs >= 1.5)",
        fmt_num(p[4]),
        fmt_num(before),
        p[4] / before
    );
    let whirl = match bw {
        Some(b) => {
            let w = series(b, &CASE_I, 0)?;
            let wb = w[..4].iter().cloned().fold(f64::MIN, f64::max);
            let _ = write!(
                detail,
                "; backward_whirl_rpm I-5 {} vs at most {} for I-1..I-4 (needs x1.5)",
                fmt_num(w[4]),
                fmt_num(wb)
            );
            w[4] >= 1.5 * wb
        }
        None => true,
    };
    Some((force && whirl, detail))
}

fn check_preload(f: &Lookup, _: Option<&Lookup>) -> Option<(bool, String)> {
    let p1 = series(f, &CASE_II, 1)?;
    let p12 = series(f, &CASE_II, 12)?;
    let up = |v: &[f64]| v.windows(2).all(|w| w[1] > w[0]);
    Some((
        up(&p1) && up(&p12),
        format!(
            "peak force {} N; total heat {} J (II-1, II-2, II-3; both must rise)",
            fmt_list(&p1),
            fmt_list(&p12)
        ),
    ))
}

fn check_optimum(f: &Lookup, pi: usize, at: usize) -> Option<(bool, String)> {
    let v = series(f, &CASE_III, pi)?;
    let k = argmin(&v);
    let interior = k > 0 && k + 1 < v.len();
    let near = k.abs_diff(at) <= 1;
    Some((
        interior && near,
        format!(
            "minimum at {} (C_s = {} N s/mm) of {} (needs: not at an end, within one step of {})",
            CASE_III[k],
            TABLE3[8 + k].damping_n_s_per_mm,
            fmt_list(&v),
            CASE_III[at]
        ),
    ))
}

fn check_force_optimum(f: &Lookup, _: Option<&Lookup>) -> Option<(bool, String)> {
    check_optimum(f, 1, 2)
}

fn check_impulse_optimum(f: &Lookup, _: Option<&Lookup>) -> Option<(bool, String)> {
    check_optimum(f, 3, 4)
}

fn check_power_optimum(f: &Lookup, _: Option<&Lookup>) -> Option<(bool, String)> {
    check_optimum(f, 9, 2)
}

fn check_heat_optimum(f: &Lookup, _: Option<&Lookup>) -> Option<(bool, String)> {
    check_optimum(f, 12, 4)
}

fn check_air_gap(f: &Lookup, _: Option<&Lookup>) -> Option<(bool, String)> {
    let v = series(f, &CASE_III, 15)?;
    let grows = v.windows(2).all(|w| w[1] >= w[0] - 1e-3);
    let total = v[6] - v[0];
    let last = v[6] - v[5];
    let levels = total > 0.0 && last <= 0.1 * total;
    Some((
        grows && levels,
        format!(
            "gap {} mm; III-6 to III-7 adds {:.1}% of the III-1 to III-7 rise (needs <= 10%)",
            fmt_list(&v),
            100.0 * last / total
        ),
    ))
}

fn check_side_load(f: &Lookup, _: Option<&Lookup>) -> Option<(bool, String)> {
    let mut all = true;
    let mut detail = Vec::new();
    let mut pairs = 0;
    for (pi, what) in [(1, "peak force"), (3, "impulse"), (12, "heat")] {
        let mut lower = 0;
        let mut n = 0;
        for (w, wo) in CASE_I_SL.iter().zip(CASE_IV) {
            let (Some(a), Some(b)) = (f(w, pi), f(wo, pi)) else { continue };
            n += 1;
            if a < b {
                lower += 1;
            }
        }
        pairs += n;
        all &= lower == n;
        detail.push(format!("{what} lower with side load in {lower} of {n} mu_d"));
    }
    (pairs > 0).then(|| (all, detail.join("; ")))
}

fn check_side_load_gap(f: &Lookup, _: Option<&Lookup>) -> Option<(bool, String)> {
    let mut lower = 0;
    let mut n = 0;
    for (w, wo) in CASE_I_SL.iter().zip(CASE_IV) {
        let (Some(a), Some(b)) = (f(w, 15), f(wo, 15)) else { continue };
        n += 1;
        if a < b {
            lower += 1;
        }
    }
    (n > 0).then(|| (lower == n, format!("air gap lower with side load in {lower} of {n} mu_d")))
}

fn check_friction_force_gap(f: &Lookup, _: Option<&Lookup>) -> Option<(bool, String)> {
    let p1 = series(f, &CASE_I, 1)?;
    let p3 = series(f, &CASE_I, 3)?;
    let p15 = series(f, &CASE_I, 15)?;
    Some((
        p1[4] > p1[0] && p3[4] > p3[0] && p15[4] < p15[0],
        format!(
            "I-1 to I-5: peak force {} to {} N, impulse {} to {} N s, air gap {} to {} mm",
            fmt_num(p1[0]),
            fmt_num(p1[4]),
            fmt_num(p3[0]),
            fmt_num(p3[4]),
            fmt_num(p15[0]),
            fmt_num(p15[4])
        ),
    ))
}

/// The trends the paper states (section 4 and the conclusions; reference-machine.md lists
/// them), each as a computed check.
const CHECKS: [(&str, &str, Check); 11] = [
    (
        "Friction raises PIs 5-12 (speed drop, race speed, power losses, heat)",
        "Tables 4, Figs. 23-24",
        check_friction_raises,
    ),
    (
        "As friction rises the peak force and impulse rise and the minimum air gap falls",
        "Conclusions",
        check_friction_force_gap,
    ),
    (
        "mu_d = 0.3 brings a backward whirl with a much higher peak force (I-5)",
        "Table 4, Figs. 21-22",
        check_backward_whirl,
    ),
    (
        "Preload raises the peak force and the heat (and the CB stiffness)",
        "Table 5, Figs. 25-26",
        check_preload,
    ),
    (
        "Support damping has an optimum for the peak force near 3.5 N s/mm",
        "Table 6, Fig. 27(a)",
        check_force_optimum,
    ),
    (
        "Support damping has an optimum for the impulse near 17.5 N s/mm",
        "Table 6, Fig. 27(b)",
        check_impulse_optimum,
    ),
    (
        "The air gap grows with damping and levels off above about 40 N s/mm",
        "Table 6, Fig. 27(c)",
        check_air_gap,
    ),
    ("Total power loss is lowest near III-3", "Fig. 28(a)", check_power_optimum),
    ("Heat energy is lowest near III-5", "Fig. 28(b)", check_heat_optimum),
    (
        "Side loads lower the peak force, impulse and heat",
        "Figs. 29-30, Conclusions",
        check_side_load,
    ),
    ("Side loads give less minimum air gap (soft support)", "Conclusions", check_side_load_gap),
];

/// Evaluate every trend on our numbers and on the paper's.
pub fn trends(ours: &Lookup, ours_bw: &Lookup) -> Vec<Trend> {
    let paper = |c: &str, pi: usize| paper_value(c, pi);
    CHECKS
        .iter()
        .map(|(claim, source, check)| {
            let o = check(ours, Some(ours_bw));
            let p = check(&paper, None);
            Trend {
                claim: claim.to_string(),
                source,
                ours: o.as_ref().map(|x| x.0),
                paper: p.map(|x| x.0),
                detail: o.map(|x| x.1).unwrap_or_else(|| "missing values".into()),
            }
        })
        .collect()
}

/// Why a PI may differ from the paper: (PI numbers, reason, sensitivity factor checked or
/// None for a hypothesis).
const REASONS: [(&[usize], &str, Option<&str>); 9] = [
    (&[1, 3], "the placeholder constant CB stiffness (2e7 N/m radial) instead of the speed- and preload-dependent table of the bearing model (Fig. 8): the peak force and how long the rotor rides on the race follow the CB stiffness", Some("cb-radial")),
    (&[2], "the peak is the short impact spike of the light inner race (0.104 kg) on the stiff face contact, shaped by the placeholder axial CB stiffness (1e7 N/m), not the quasi-static spring-mass peak of all 31.75 kg on K_sa (1.27 kN); reference-machine.md puts the known difference on the axial support damper C_sa (tested too: removing it raises the peak)", Some("cb-axial")),
    (&[4], "(none expected: the axial impulse is weight x time)", None),
    (&[5, 6], "the race spin-up depends on the friction torque, the Palmgren drag (f0, f1 assumed, not in the paper) and the race inertia; the slow race of the side-load cases rolls at a lower speed", None),
    (&[7, 10], "Palmgren factors f0 = 2.0 and f1 = 0.0004 are assumed (the paper does not give them), and F_beta is our reading; drag scales with race speed to the 2/3", None),
    (&[8, 9], "the maximum power is a short spike (friction force x slip speed at the first hits); it follows the peak force, hence the CB stiffness", Some("cb-radial")),
    (&[11, 12], "heat integrates the slip power; it follows how long the contact slides before the race catches up", None),
    (&[13, 14], "final whirl rates are 50 ms means of an oscillating orbit (their sign changes between neighbouring cases in the paper too); the orbit follows the support and CB stiffness", Some("cb-radial")),
    (&[15], "the air gap follows the whirl amplitude, hence the support and CB stiffness", Some("cb-radial")),
];

fn reason_of(pi: usize) -> &'static str {
    REASONS.iter().find(|(p, _, _)| p.contains(&pi)).map(|(_, r, _)| *r).unwrap_or("")
}

/// The sensitivity factor (case-name suffix prefix) that tests a PI's stated reason.
fn reason_factor(pi: usize) -> Option<&'static str> {
    REASONS.iter().find(|(p, _, _)| p.contains(&pi)).and_then(|(_, _, f)| *f)
}

/// One sensitivity factor: the suffix of its case names in the sensitivity study and a
/// label.
const FACTORS: [(&str, &str); 5] = [
    ("cb-radial-5e7", "constant CB stiffness radial 2e7 -> 5e7 N/m"),
    ("cb-axial-5e7", "constant CB stiffness axial 1e7 -> 5e7 N/m"),
    ("band-1e-3", "rolling band 1e-4 -> 1e-3 m/s"),
    ("rtol-1e-7", "relative tolerance 1e-6 -> 1e-7"),
    ("no-axial-damping", "axial support damping 1.75e4 -> 0 N s/m"),
];

fn pi_col(pi: usize) -> &'static str {
    PI_NAMES[pi - 1]
}

/// Write `README.md` and `fig23.svg` ... `fig30.svg` into `study_dir` from its
/// `indices.csv`; the sensitivity study's CSV is used if it exists. Returns the files.
pub fn write_report(study_dir: &Path, sensitivity_dir: &Path) -> Result<Vec<PathBuf>, String> {
    let csv = study_dir.join("indices.csv");
    let t = StudyTable::read(&csv).map_err(|e| e.to_string())?;
    let sens = StudyTable::read(&sensitivity_dir.join("indices.csv")).ok();
    let ours = |c: &str, pi: usize| t.value(c, pi_col(pi));
    let ours_bw = |c: &str, _: usize| t.value(c, "backward_whirl_rpm");
    for c in TABLE3 {
        if t.row(c.name).is_none() {
            return Err(format!(
                "{}: no row for case {}: run `catcher study studies/paper.toml` first",
                csv.display(),
                c.name
            ));
        }
    }
    let mut files = Vec::new();
    let mut md = String::new();
    let run: Option<serde_json::Value> = std::fs::read_to_string(study_dir.join("run.json"))
        .ok()
        .and_then(|s| serde_json::from_str(&s).ok());
    let status_col = t.column("status").ok_or("indices.csv has no status column")?;
    let failed: Vec<String> =
        t.rows.iter().filter(|r| r[status_col] != "ok").map(|r| r[0].clone()).collect();

    let _ = writeln!(md, "# The paper's parameter studies, reproduced\n");
    let _ = writeln!(
        md,
        "The 19 cases of the catcher-bearing paper's Table 3 (Cases I-IV: friction, preload, \
         support damping, side load), each a 1 s drop of the reference machine \
         (`studies/reference-machine.toml`, `/work/shared/reference-machine.md`), beside the \
         paper's Tables 4-6 and Figs. 23-30. Every verdict below is computed from \
         `indices.csv` by `catcher report paper`; nothing is typed in but the paper's own \
         numbers (`src/report/paper.rs`).\n"
    );
    let _ = writeln!(
        md,
        "**Simulator state.** The drop simulator still uses a placeholder constant CB \
         stiffness (radial 2e7 N/m, axial 1e7 N/m) instead of the speed- and \
         preload-dependent table of the bearing model. Preload therefore acts only through \
         the drag torque here, and every PI that follows the CB stiffness (peak force, \
         impulse, air gap) is expected to move when the table lands.\n"
    );
    let _ = writeln!(md, "## Regenerate\n");
    let _ = writeln!(
        md,
        "```sh\ncargo run --release -- study studies/paper.toml --fresh \\\n  && \
         cargo run --release -- study studies/paper-sensitivity.toml --fresh \\\n  && cargo run \
         --release -- report paper\n```\n"
    );
    let _ = writeln!(
        md,
        "`--fresh` reruns every case. Without it the study resumes: cases whose resolved \
         machine and t_end (hash in `machine_hash`) are unchanged are not run again, which is \
         right after an interruption but wrong after a change of the simulator itself. The \
         benchmark of 1 vs 2 threads: `cargo run --release -- study studies/paper.toml --bench \
         1,2`."
    );
    let sens_run: Option<serde_json::Value> =
        std::fs::read_to_string(sensitivity_dir.join("run.json"))
            .ok()
            .and_then(|s| serde_json::from_str(&s).ok());
    for (what, r) in [("paper study", &run), ("sensitivity study", &sens_run)] {
        if let Some(r) = r {
            let _ = writeln!(
                md,
                "\nLast run of the {what}: {} cases run, {} reused, {:.1} s wall on {} threads \
                 (sum of the cases' own wall times {:.1} s); load average at its end {} on a \
                 shared 2-core machine.",
                r["ran"],
                r["skipped"],
                r["wall_seconds"].as_f64().unwrap_or(f64::NAN),
                r["threads"],
                r["sum_case_wall_seconds"].as_f64().unwrap_or(f64::NAN),
                r["load_average_at_end"].as_str().unwrap_or("unknown"),
            );
        }
    }
    let bench: Option<serde_json::Value> = std::fs::read_to_string(study_dir.join("bench.json"))
        .ok()
        .and_then(|s| serde_json::from_str(&s).ok());
    if let Some(b) = bench {
        let runs: Vec<(u64, f64)> = b["runs"]
            .as_array()
            .map(|a| {
                a.iter()
                    .filter_map(|r| Some((r["jobs"].as_u64()?, r["wall_seconds"].as_f64()?)))
                    .collect()
            })
            .unwrap_or_default();
        if let (Some(first), Some(last)) = (runs.first(), runs.last()) {
            let _ = writeln!(
                md,
                "\nBenchmark (`--bench {}`): {}; speed-up {:.2}; load average at its end {} \
                 (other builds share the 2 cores, so this understates the speed-up).",
                runs.iter().map(|r| r.0.to_string()).collect::<Vec<_>>().join(","),
                runs.iter()
                    .map(|r| format!("--jobs {} {:.1} s", r.0, r.1))
                    .collect::<Vec<_>>()
                    .join(", "),
                first.1 / last.1,
                b["load_average_at_end"].as_str().unwrap_or("unknown"),
            );
        }
    }
    let _ = writeln!(
        md,
        "\nThe report itself takes milliseconds; a release build from clean adds about 70 s \
         (style.md). These times come from `run.json` and `bench.json`, written by `catcher study`."
    );
    if failed.is_empty() {
        let _ = writeln!(md, "\nAll 19 cases completed.\n");
    } else {
        let _ =
            writeln!(md, "\nFailed cases (see `status` in indices.csv): {}\n", failed.join(", "));
    }
    // Same inputs must give the same numbers.
    let same = [("IV-1", "III-7"), ("IV-2", "II-1")]
        .iter()
        .all(|(a, b)| (1..=15).all(|pi| ours(a, pi) == ours(b, pi)));
    let _ = writeln!(
        md,
        "Check: IV-1 and III-7 have the same inputs, as do IV-2 and II-1; our 15 PIs for them \
         are {}.\n",
        if same { "identical" } else { "NOT identical (the simulator is not deterministic)" }
    );

    // ---- Trends -----------------------------------------------------------------------
    let tr = trends(&ours, &ours_bw);
    let _ = writeln!(md, "## The paper's trends\n");
    let _ = writeln!(
        md,
        "`ours` is computed from our numbers, `paper` by the same check on the paper's \
         published numbers (Case IV: only IV-1 = III-7 and IV-2 = II-1 are published as \
         numbers).\n"
    );
    let _ = writeln!(
        md,
        "| | trend | source | ours | paper | our numbers |\n|---|---|---|---|---|---|"
    );
    let verdict = |v: Option<bool>| match v {
        Some(true) => "holds",
        Some(false) => "does not hold",
        None => "n/a",
    };
    for (i, x) in tr.iter().enumerate() {
        let _ = writeln!(
            md,
            "| {} | {} | {} | **{}** | {} | {} |",
            i + 1,
            x.claim,
            x.source,
            verdict(x.ours),
            verdict(x.paper),
            x.detail
        );
    }
    let _ = writeln!(
        md,
        "\nTrend 10 fails on the paper's own numbers too: at mu_d = 0.1, I-2 (with side load) \
         has PI 1 = 3264 N and IV-1 (= III-7, without) 2012.6 N; the paper's Fig. 29(a) text \
         says the peak force with side loads is almost constant before the backward whirl, \
         so the claim holds only at higher friction."
    );
    let _ = writeln!(
        md,
        "\nThe CB stiffness rising with preload (Fig. 8) is not an output of a drop; with the \
         placeholder constant stiffness it cannot hold here, and trend 4 tests peak force and \
         heat only.\n"
    );

    // ---- Tables -------------------------------------------------------------------------
    let mut big: Vec<(usize, String, f64, f64)> = Vec::new();
    for tab in TABLES {
        let _ = writeln!(md, "## Table {}: {}\n", tab.number, tab.title);
        let _ = write!(md, "| PI |");
        for c in tab.cases {
            let _ = write!(md, " {c} ours | paper | ratio |");
        }
        let _ = write!(md, "\n|---|");
        for _ in tab.cases {
            let _ = write!(md, "---:|---:|---:|");
        }
        let _ = writeln!(md);
        for pi in 1..=15 {
            let _ = write!(md, "| {pi} {} |", PI_LABELS[pi - 1]);
            for (j, c) in tab.cases.iter().enumerate() {
                let p = tab.values[pi - 1][j];
                match ours(c, pi) {
                    Some(o) => {
                        let ratio = o / p;
                        let flag = if (ratio - 1.0).abs() > 0.3 { " *" } else { "" };
                        if (ratio - 1.0).abs() > 0.3 || !ratio.is_finite() {
                            big.push((pi, c.to_string(), o, p));
                        }
                        let _ =
                            write!(md, " {} | {} | {:.2}{flag} |", fmt_num(o), fmt_num(p), ratio);
                    }
                    None => {
                        let _ = write!(md, " - | {} | - |", fmt_num(p));
                    }
                }
            }
            let _ = writeln!(md);
        }
        let _ = writeln!(md, "\n`*`: ours differs from the paper's by more than 30%.\n");
    }
    let _ = writeln!(md, "Case IV (no side load) has no table in the paper; ours:\n");
    let _ = writeln!(md, "| PI | IV-1 | IV-2 | IV-3 | IV-4 |\n|---|---:|---:|---:|---:|");
    for pi in 1..=15 {
        let _ = write!(md, "| {pi} {} |", PI_LABELS[pi - 1]);
        for c in CASE_IV {
            let _ = write!(md, " {} |", ours(c, pi).map(fmt_num).unwrap_or("-".into()));
        }
        let _ = writeln!(md);
    }

    // ---- Differences and reasons -------------------------------------------------------
    let _ = writeln!(md, "\n## Where ours differ from the paper by more than 30%\n");
    let _ = writeln!(md, "| PI | cases (ours/paper) | most likely reason |\n|---|---|---|");
    for pi in 1..=15 {
        let cases: Vec<String> = big
            .iter()
            .filter(|b| b.0 == pi)
            .map(|b| format!("{} ({:.2})", b.1, b.2 / b.3))
            .collect();
        if !cases.is_empty() {
            let _ = writeln!(
                md,
                "| {pi} {} | {} | {} |",
                PI_LABELS[pi - 1],
                cases.join(", "),
                reason_of(pi)
            );
        }
    }
    let _ = writeln!(md, "\n### Which reasons were checked by a sensitivity run\n");
    match &sens {
        None => {
            let _ = writeln!(
                md,
                "No sensitivity study found in {}: every reason above is a hypothesis.",
                sensitivity_dir.display()
            );
        }
        Some(s) => {
            let _ = writeln!(
                md,
                "`studies/paper-sensitivity.toml` reruns paper cases with one modelling choice \
                 changed. Relative change of each PI against the same case in the paper study \
                 (PIs moving by more than 10% in bold):\n"
            );
            let _ = write!(md, "| run | factor |");
            for pi in 1..=15 {
                let _ = write!(md, " {pi} |");
            }
            let _ = write!(md, "\n|---|---|");
            for _ in 1..=15 {
                let _ = write!(md, "---:|");
            }
            let _ = writeln!(md);
            let mut moved: Vec<Vec<(String, f64, Option<bool>)>> = vec![Vec::new(); 16];
            // Per PI: (factor, moved toward the paper) of every sensitivity run.
            let mut tested: Vec<Vec<(&str, bool)>> = vec![Vec::new(); 16];
            for r in &s.rows {
                let name = &r[0];
                let Some((factor, label)) = FACTORS.iter().find(|f| name.ends_with(f.0)) else {
                    continue;
                };
                let base = name.trim_end_matches(factor).trim_end_matches('-');
                let _ = write!(md, "| {name} | {label} |");
                for (pi, moved_pi) in moved.iter_mut().enumerate().skip(1) {
                    let (Some(a), Some(b)) = (s.value(name, pi_col(pi)), ours(base, pi)) else {
                        let _ = write!(md, " - |");
                        continue;
                    };
                    let rel = if b != 0.0 { a / b - 1.0 } else { f64::NAN };
                    // Toward the paper by a tenth of the change or more.
                    let closer = paper_value(base, pi)
                        .is_some_and(|p| (a - p).abs() < (b - p).abs() && rel.abs() > 0.1);
                    tested[pi].push((factor, closer));
                    if rel.abs() > 0.1 {
                        // Toward the paper: closer to its value for the same case.
                        let toward = paper_value(base, pi).map(|p| (a - p).abs() < (b - p).abs());
                        moved_pi.push((format!("{label} ({base})"), rel, toward));
                        let _ = write!(md, " **{:+.0}%** |", 100.0 * rel);
                    } else {
                        let _ = write!(md, " {:+.0}% |", 100.0 * rel);
                    }
                }
                let _ = writeln!(md);
            }
            let _ = writeln!(md, "\nFor each PI that differs from the paper:\n");
            for pi in 1..=15 {
                if !big.iter().any(|b| b.0 == pi) {
                    continue;
                }
                let list: Vec<String> = moved[pi]
                    .iter()
                    .map(|(l, r, toward)| {
                        let dir = match toward {
                            Some(true) => "toward the paper",
                            Some(false) => "away from the paper",
                            None => "no paper value",
                        };
                        format!("{l}: {:+.0}%, {dir}", 100.0 * r)
                    })
                    .collect();
                let moves = if list.is_empty() {
                    "no sensitivity run moves it by more than 10%".to_string()
                } else {
                    format!("moves with {}", list.join("; "))
                };
                let runs: Vec<bool> = reason_factor(pi)
                    .map(|f| {
                        tested[pi].iter().filter(|(g, _)| g.starts_with(f)).map(|x| x.1).collect()
                    })
                    .unwrap_or_default();
                let verdict = if runs.is_empty() {
                    "The stated reason was not tested: a **hypothesis**"
                } else if runs.iter().any(|x| *x) {
                    "The stated reason is **supported by a sensitivity run** (that change moves \
                     it toward the paper)"
                } else {
                    "The stated reason was tested and is **not supported** (that change does \
                     not move it toward the paper): the cause is open"
                };
                let checked = format!("{moves}. {verdict}");
                let _ = writeln!(md, "* PI {pi} ({}): {checked}.", PI_LABELS[pi - 1]);
            }
            let _ = writeln!(
                md,
                "\nThe `cb-*` runs replace the placeholder constant CB stiffness by a stiffer \
                 constant (`cb_stiffness` in the study file): they test whether a PI follows the \
                 CB stiffness at all; the speed- and preload-dependent table itself is tested \
                 only when it lands."
            );
        }
    }

    // ---- Figures -----------------------------------------------------------------------
    let _ = writeln!(md, "\n## Figures 23-30\n");
    let _ = writeln!(
        md,
        "Lines: ours; points: the paper's published values (Tables 4-6; for Case IV only IV-1 \
         and IV-2, whose inputs equal III-7 and II-1).\n"
    );
    let x_of = |c: &str, key: &str, scale: f64| t.value(c, key).map(|x| x * scale);
    let mu = ("contact.dynamic_friction", 1.0, "mu_d", false);
    let fa = ("catcher_bearing.preload_n", 1.0, "axial preload F_a, N", false);
    let cs = ("support.radial_damping_n_s_per_m", 1e-3, "support damping C_s, N s/mm (log)", true);
    let paper_x = |c: &str, key: &str| {
        let p = TABLE3.iter().find(|p| p.name == c)?;
        Some(match key {
            "contact.dynamic_friction" => p.mu_d,
            "catcher_bearing.preload_n" => p.preload_n,
            _ => p.damping_n_s_per_mm,
        })
    };
    let line = |name: &str, cases: &[&str], x: (&str, f64, &str, bool), pi: usize| {
        let pts = cases
            .iter()
            .filter_map(|c| Some((x_of(c, x.0, x.1)?, ours(c, pi)?)))
            .collect::<Vec<_>>();
        Series::line(name, pts)
    };
    let dots = |name: &str, cases: &[&str], x: (&str, f64, &str, bool), pi: usize| {
        let pts = cases
            .iter()
            .filter_map(|c| Some((paper_x(c, x.0)?, paper_value(c, pi)?)))
            .collect::<Vec<_>>();
        Series::points(name, pts)
    };
    type Fig<'a> = (u32, &'a str, &'a [&'a str], (&'a str, f64, &'a str, bool), &'a [usize], bool);
    let figs: [Fig; 8] = [
        (23, "Case I: friction (with side load)", &CASE_I, mu, &[1, 3, 15], false),
        (24, "Case I: friction (with side load)", &CASE_I, mu, &[9, 12], false),
        (25, "Case II: axial preload", &CASE_II, fa, &[1, 3, 15], false),
        (26, "Case II: axial preload", &CASE_II, fa, &[9, 12], false),
        (27, "Case III: support damping", &CASE_III, cs, &[1, 3, 15], false),
        (28, "Case III: support damping", &CASE_III, cs, &[9, 12], false),
        (29, "Case IV: with and without side load", &CASE_IV, mu, &[1, 3, 15], true),
        (30, "Case IV: with and without side load", &CASE_IV, mu, &[9, 12], true),
    ];
    for (num, title, cases, x, pis, side) in figs {
        let panels: Vec<Panel> = pis
            .iter()
            .map(|&pi| {
                let mut p = Panel::new(PI_LABELS[pi - 1], x.2, PI_LABELS[pi - 1]);
                p.x_log = x.3;
                if side {
                    p = p
                        .with(line("ours, with side load (I-2..I-5)", &CASE_I_SL, x, pi))
                        .with(line("ours, without (IV-1..IV-4)", cases, x, pi))
                        .with(dots("paper, with side load", &CASE_I_SL, x, pi))
                        .with(dots("paper, without (IV-1, IV-2)", cases, x, pi));
                } else {
                    p = p.with(line("ours", cases, x, pi)).with(dots("paper", cases, x, pi));
                }
                p
            })
            .collect();
        let file = study_dir.join(format!("fig{num}.svg"));
        write_figure(&file, &format!("Fig. {num}. {title}"), &panels, pis.len())
            .map_err(|e| format!("{}: {e}", file.display()))?;
        let _ = writeln!(md, "![Fig. {num}](fig{num}.svg)\n");
        files.push(file);
    }
    let readme = study_dir.join("README.md");
    std::fs::write(&readme, md).map_err(|e| format!("{}: {e}", readme.display()))?;
    files.push(readme);
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;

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

    #[test]
    fn paper_numbers_show_the_paper_trends() {
        // The checks, run on the paper's own numbers, must confirm what the paper says
        // (where its numbers are published); otherwise a check is wrong.
        let none = |_: &str, _: usize| None;
        let ours = |c: &str, pi: usize| paper_value(c, pi);
        for t in trends(&ours, &none) {
            if t.claim.starts_with("Side loads lower") {
                // The paper's own numbers do not support this at mu_d = 0.1: I-2 (with side
                // load) has PI 1 = 3264 N, IV-1 (= III-7, without) 2012.6 N.
                assert_eq!(t.paper, Some(false), "{}", t.claim);
            } else {
                assert_ne!(t.paper, Some(false), "{}: {}", t.claim, t.detail);
            }
        }
    }
}
