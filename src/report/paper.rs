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
use crate::drop::run::stiffness_table;
use crate::drop::PI_NAMES;
use crate::study::{StudySpec, StudyTable};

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

/// "Much higher": PI 1 of I-5 at least this many times the largest of I-1..I-4 (the paper's
/// own ratio is 9387 / 3268 = 2.87).
pub const MUCH_HIGHER: f64 = 1.5;

fn check_backward_whirl(f: &Lookup, bw: Option<&Lookup>) -> Option<(bool, String)> {
    let p = series(f, &CASE_I, 1)?;
    let before = p[..4].iter().cloned().fold(f64::MIN, f64::max);
    let at = CASE_I[p[..4].iter().position(|x| *x == before).unwrap_or(0)];
    let ratio = p[4] / before;
    let mut detail = format!(
        "peak force I-5 {} N vs at most {} N ({at}) for I-1..I-4: x{ratio:.3} (needs >= \
         {MUCH_HIGHER})",
        fmt_num(p[4]),
        fmt_num(before),
    );
    // The whirl measure is not published: information only, not part of the verdict, so
    // that the paper column runs the same check.
    if let Some(w) = bw.and_then(|b| series(b, &CASE_I, 0)) {
        let _ = write!(
            detail,
            "; backward-whirl measure (`backward_whirl_rpm`, not in the paper, not judged) {} \
             rpm for I-1..I-5",
            fmt_list(&w)
        );
    }
    Some((ratio >= MUCH_HIGHER, detail))
}

fn check_preload(f: &Lookup, _: Option<&Lookup>) -> Option<(bool, String)> {
    let p1 = series(f, &CASE_II, 1)?;
    let p12 = series(f, &CASE_II, 12)?;
    let up = |v: &[f64]| v.windows(2).all(|w| w[1] > w[0]);
    Some((
        up(&p1) && up(&p12),
        format!(
            "peak force {} N; total heat {} J (II-1, II-2, II-3; both must rise at each step)",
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
        "Friction raises PIs 5-12 (speed drop, race speed, power losses, heat): each higher \
         at I-5 than at I-1",
        "Tables 4, Figs. 23-24",
        check_friction_raises,
    ),
    (
        "As friction rises the peak force and impulse rise and the minimum air gap falls \
         (I-5 against I-1)",
        "Conclusions",
        check_friction_force_gap,
    ),
    (
        "mu_d = 0.3 brings a backward whirl with a much higher peak force (I-5: PI 1 at least \
         1.5 x the largest of I-1..I-4)",
        "Table 4, Figs. 21-22",
        check_backward_whirl,
    ),
    (
        "Preload raises the peak force and the heat (PIs 1 and 12 rise from II-1 to II-2 to \
         II-3)",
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
    (
        "Total power loss (PI 9) is lowest near III-3 (3.5 N s/mm)",
        "Fig. 28(a)",
        check_power_optimum,
    ),
    ("Heat energy (PI 12) is lowest near III-5 (17.5 N s/mm)", "Fig. 28(b)", check_heat_optimum),
    (
        "Side loads lower the peak force, impulse and heat (I-2..I-5 below IV-1..IV-4 at \
         every mu_d compared)",
        "Figs. 29-30, Conclusions",
        check_side_load,
    ),
    (
        "Side loads give less minimum air gap (I-2..I-5 below IV-1..IV-4 at every mu_d \
         compared)",
        "Conclusions",
        check_side_load_gap,
    ),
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

/// What a sensitivity run must show for a stated reason to be supported.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Claim {
    /// "The difference comes from this choice": supported when a run changing it moves the PI
    /// toward the paper by at least [`CLOSE_FRACTION`] of the gap, in a case that differs by
    /// more than 30% (past the paper's value counts: a smaller change would do).
    Closes,
    /// "The PI hardly depends on this choice": supported when every run changing it moves the
    /// PI by less than [`MOVE_FRACTION`] in the reason's cases.
    Insensitive,
    /// "The PI is not a robust number": supported when a purely numerical change (tolerance)
    /// moves it by more than [`MOVE_FRACTION`] in the reason's cases.
    Fragile,
}

/// Fraction of the gap to the paper a run must move a PI toward it to support a
/// [`Claim::Closes`].
pub const CLOSE_FRACTION: f64 = 0.25;
/// Relative change of a PI that counts as "moves it".
pub const MOVE_FRACTION: f64 = 0.10;

/// Why a PI may differ from the paper, for some cases, and how each part is checked.
#[derive(Debug, Clone, Copy)]
pub struct Reason {
    /// PI numbers (1-15).
    pub pis: &'static [usize],
    /// Cases it covers (empty: all).
    pub cases: &'static [&'static str],
    /// The reason, from the current model.
    pub text: &'static str,
    /// (sensitivity factor family, what the runs must show); empty: not checkable by a run.
    pub tests: &'static [(&'static str, Claim)],
}

const CASE_III_1_6: [&str; 6] = ["III-1", "III-2", "III-3", "III-4", "III-5", "III-6"];

/// The reasons, first match wins (so case-specific ones come before general ones).
pub const REASONS: [Reason; 13] = [
    Reason {
        pis: &[1, 3],
        cases: &["I-4"],
        text: "our rotor falls into the violent backward whirl already at mu_d = 0.25 (I-4; the \
               paper's only at 0.3, I-5); where the onset lies depends on the rotor's \
               flexibility (hub stiffnesses, A values) and on the initial lateral velocity",
        tests: &[("hubs-radial", Claim::Closes), ("v0", Claim::Closes)],
    },
    Reason {
        pis: &[1, 3],
        cases: &CASE_II,
        text: "preload acts here through the CB stiffness (the bearing table: x1.8 from II-1 \
               to II-3 at speed) and the drag; the CB is in series with the 3.5e6 N/m support, \
               so a stiffer CB (x2) hardly changes the peak force or the impulse; other choices \
               that could raise our values are tested too",
        tests: &[
            ("cb-radial-x2", Claim::Insensitive),
            ("hubs-radial", Claim::Closes),
            ("contact-k", Claim::Closes),
            ("v0", Claim::Closes),
        ],
    },
    Reason {
        pis: &[1],
        cases: &CASE_III_1_6,
        text: "at low support damping the peak is a hit of the rotor on the race; its size \
               follows the shaft-to-race contact constant K (an A value from Harris' line \
               contact) and the hubs' flexibility (A values), not the CB radial stiffness (in \
               series with the 3.5e6 N/m support)",
        tests: &[
            ("contact-k", Claim::Closes),
            ("hubs-radial", Claim::Closes),
            ("cb-radial", Claim::Insensitive),
        ],
    },
    Reason {
        pis: &[2],
        cases: &[],
        text: "the peak is the impact of the shaft on the bottom CB's inner race face, set by the \
               axial face contact stiffness K_c (Timoshenko's formula with A radii, 2.6e9 N/m), \
               not by the CB axial stiffness and not the spring-mass peak of all 31.75 kg on \
               K_sa (1.27 kN); reference-machine.md instead expects the axial support damper \
               C_sa to explain it (about 2.2 kN with it)",
        tests: &[
            ("no-axial-damping", Claim::Closes),
            ("hubs-axial", Claim::Closes),
            ("face-k", Claim::Closes),
            ("cb-axial", Claim::Insensitive),
        ],
    },
    Reason {
        pis: &[3],
        cases: &CASE_III,
        text: "near the damping optimum the rotor leaves the race early; the small impulse \
               (65-89 N s in the paper) follows how long it still touches, set by the initial \
               lateral velocity, the hubs and the contact constant",
        tests: &[
            ("v0", Claim::Closes),
            ("hubs-radial", Claim::Closes),
            ("contact-k", Claim::Closes),
        ],
    },
    Reason {
        pis: &[4],
        cases: &[],
        text: "(none expected: the axial impulse is the weight times the time)",
        tests: &[],
    },
    Reason {
        pis: &[5, 6],
        cases: &[],
        text: "the race spin-up depends on the friction torque, the Palmgren drag (f0, f1 \
               assumed) and the race inertia",
        tests: &[("drag-f0", Claim::Closes)],
    },
    Reason {
        pis: &[7, 10],
        cases: &[],
        text: "Palmgren factors f0 = 2.0 and f1 = 0.0004 are assumed (the paper does not give \
               them), and F_beta is our reading; the viscous drag is proportional to f0",
        tests: &[("drag-f0", Claim::Closes)],
    },
    Reason {
        pis: &[8, 9],
        cases: &CASE_III,
        text: "with mu_d = 0.1 the maximum is the axial face friction at the axial impact, \
               mu_d x 9.5 mm (Eq. 13's radius) x F_cz x shaft speed, so it follows the peak \
               axial force (PI 2; with the paper's 1.31 kN the formula gives 5.2 kW, its Case \
               III values) and the face contact stiffness",
        tests: &[("face-k", Claim::Closes), ("no-axial-damping", Claim::Closes)],
    },
    Reason {
        pis: &[8, 9],
        cases: &[],
        text: "the maximum is a spike at the first radial hits while the race is still at rest \
               (slip about R_r w = 34.5 m/s): mu_d x first-hit force x slip speed; the \
               first-hit force follows the lateral impact speed, the hubs and the contact \
               constant",
        tests: &[
            ("v0", Claim::Closes),
            ("hubs-radial", Claim::Closes),
            ("contact-k", Claim::Closes),
        ],
    },
    Reason {
        pis: &[11, 12],
        cases: &[],
        text: "heat integrates the slip power; it follows how long the contact slides before the \
               race catches up",
        tests: &[("drag-f0", Claim::Closes)],
    },
    Reason {
        pis: &[13, 14],
        cases: &[],
        text: "PIs 13-14 are, as the paper's, the whirl rate at t_end: one sample of a signal \
               that swings by hundreds to thousands of rpm within the last 50 ms (the 50 ms \
               means are the outputs `mean_whirl_top_rpm` / `mean_whirl_bottom_rpm`), so not \
               robust numbers; their sign changes between neighbouring cases in the paper too",
        tests: &[("rtol", Claim::Fragile), ("slide-band", Claim::Fragile)],
    },
    Reason {
        pis: &[15],
        cases: &[],
        text: "at the lowest support damping the orbit exceeds the MB clearance (negative gap: \
               the model has no MB contact); its amplitude follows the hubs and the contact \
               constant",
        tests: &[("hubs-radial", Claim::Closes), ("contact-k", Claim::Closes)],
    },
];

/// The first reason covering a PI in a case.
pub fn reason_for(pi: usize, case: &str) -> Option<&'static Reason> {
    REASONS.iter().find(|r| r.pis.contains(&pi) && (r.cases.is_empty() || r.cases.contains(&case)))
}

/// One sensitivity factor: the ending of its case names in the sensitivity study
/// (`<paper case>-<ending>`) and a label. The family of a factor is the ending up to its last
/// `-` (`cb-radial-x2` is in `cb-radial`); reasons name families.
pub const FACTORS: [(&str, &str); 18] = [
    ("cb-table-const", "CB stiffness constant at the table's 40 000 rpm value"),
    ("cb-radial-x0.5", "CB radial stiffness constant, table value x0.5"),
    ("cb-radial-x2", "CB radial stiffness constant, table value x2"),
    ("cb-axial-x0.5", "CB axial stiffness constant, table value x0.5"),
    ("cb-axial-x2", "CB axial stiffness constant, table value x2"),
    ("contact-k-x0.5", "contact constant K x0.5"),
    ("contact-k-x2", "contact constant K x2"),
    ("slide-band-1e-4", "sliding band 1e-3 -> 1e-4 m/s"),
    ("slide-band-1e-2", "sliding band 1e-3 -> 1e-2 m/s"),
    ("roll-band-1e-3", "rolling band 1e-4 -> 1e-3 m/s"),
    ("rtol-1e-7", "relative tolerance 1e-6 -> 1e-7"),
    ("no-axial-damping", "axial support damping 1.75e4 -> 0 N s/m"),
    ("hubs-radial-x5", "hub radial stiffnesses x5"),
    ("hubs-axial-x5", "hub axial stiffnesses x5"),
    ("hubs-axial-x0.2", "hub axial stiffnesses x0.2"),
    ("face-k-x0.1", "axial face contact stiffness x0.1"),
    ("v0-0.035", "initial lateral velocity 0.05 -> 0.0354 m/s in X and Y"),
    ("drag-f0-3", "Palmgren f0 2.0 -> 3.0"),
];

/// Split a sensitivity case name into (paper case, factor ending, label).
pub fn parse_sensitivity_case(name: &str) -> Option<(&str, &'static str, &'static str)> {
    FACTORS.iter().find_map(|(end, label)| {
        let base = name.strip_suffix(end)?.strip_suffix('-')?;
        TABLE3.iter().any(|c| c.name == base).then_some((base, *end, *label))
    })
}

/// Does a factor ending belong to a family named by a reason?
fn in_family(end: &str, family: &str) -> bool {
    end.strip_prefix(family).is_some_and(|rest| rest.is_empty() || rest.starts_with('-'))
}

/// One sensitivity run's effect on one PI.
#[derive(Debug, Clone)]
pub struct Effect {
    /// Paper case it changes.
    pub base: String,
    /// Factor ending.
    pub factor: &'static str,
    /// Relative change against the paper study's value for the base case.
    pub rel: f64,
    /// How far it moves the PI toward the paper's value, as a fraction of the gap (1: onto
    /// it, above 1: past it, negative: away); None without a paper value or without a gap.
    pub closes: Option<f64>,
}

/// The effect of a run (value `a`) against the base case (ours `b`, paper `p`).
pub fn effect(a: f64, b: f64, p: Option<f64>) -> (f64, Option<f64>) {
    let rel = if b != 0.0 { a / b - 1.0 } else { f64::NAN };
    let closes = p.and_then(|p| (p != b).then(|| (a - b) / (p - b)));
    (rel, closes)
}

/// Verdict of one test of a reason: `(Some(supported) or None when untested, evidence)`.
pub fn judge(
    claim: Claim,
    family: &str,
    effects: &[Effect],
    cases: &[&str],
    differing: &[&str],
) -> (Option<bool>, String) {
    let runs: Vec<&Effect> = effects
        .iter()
        .filter(|e| in_family(e.factor, family))
        .filter(|e| match claim {
            Claim::Closes => differing.contains(&e.base.as_str()),
            _ => cases.is_empty() || cases.contains(&e.base.as_str()),
        })
        .filter(|e| e.rel.is_finite())
        .collect();
    if runs.is_empty() {
        return (None, "no run in these cases".into());
    }
    let pct = |x: f64| format!("{:+.0}%", 100.0 * x);
    match claim {
        Claim::Closes => {
            let best = runs
                .iter()
                .max_by(|a, b| {
                    a.closes.unwrap_or(f64::MIN).total_cmp(&b.closes.unwrap_or(f64::MIN))
                })
                .expect("non-empty");
            let c = best.closes.unwrap_or(f64::NAN);
            (
                Some(c >= CLOSE_FRACTION),
                format!(
                    "best of {} run(s): {} at {} moves it {}, {:.0}% of the gap toward the paper",
                    runs.len(),
                    best.factor,
                    best.base,
                    pct(best.rel),
                    100.0 * c
                ),
            )
        }
        Claim::Insensitive | Claim::Fragile => {
            let most =
                runs.iter().max_by(|a, b| a.rel.abs().total_cmp(&b.rel.abs())).expect("non-empty");
            let moved = most.rel.abs() > MOVE_FRACTION;
            (
                Some(if claim == Claim::Fragile { moved } else { !moved }),
                format!(
                    "largest change of {} run(s): {} at {}, {}",
                    runs.len(),
                    most.factor,
                    most.base,
                    pct(most.rel)
                ),
            )
        }
    }
}

fn pi_col(pi: usize) -> &'static str {
    PI_NAMES[pi - 1]
}

/// The simulator's CB stiffness and friction regularisation as the paper study's machines
/// have them (from `study.toml` in the study folder, as `catcher study` wrote it): a
/// paragraph for the report, so that it states what the runs used.
fn model_state(study_dir: &Path) -> Result<String, String> {
    let spec = StudySpec::load(study_dir.join("study.toml")).map_err(|e| e.to_string())?;
    let cases = spec.resolve();
    let machine = |name: &str| {
        cases
            .iter()
            .find(|c| c.name == name)
            .ok_or_else(|| format!("no case {name} in study.toml"))
            .and_then(|c| c.machine.clone())
    };
    let mut stiff = Vec::new();
    for name in CASE_II {
        let m = machine(name)?;
        let tab = stiffness_table(&m)?;
        let (r0, a0) = tab.at(0.0);
        let (r1, a1) = tab.at(m.initial_spin());
        stiff.push(format!(
            "{} N: radial {:.3e} N/m at rest, {:.3e} at {:.0} rpm; axial {:.3e}, {:.3e}",
            fmt_num(m.catcher_bearing.preload_n),
            r0,
            r1,
            m.initial_spin() * 60.0 / (2.0 * std::f64::consts::PI),
            a0,
            a1
        ));
    }
    let m = machine("III-3")?;
    Ok(format!(
        "**Model state.** The CB stiffness is the speed- and preload-dependent table of the \
         quasi-static ball bearing model (paper section 3; `catcher bearing \
         studies/reference-machine.toml`), per CB at the preloads of Case II: {}. Friction \
         (`src/drop/contact.rs`): a contact rolls while its spin slip is inside the rolling band \
         {:.0e} m/s, otherwise it slides with mu_d F_n sat(v_rel / v_s), sliding band v_s = \
         {:.0e} m/s. These numbers are read from the study's machines when the report is \
         written.",
        stiff.join("; "),
        m.contact.rolling_band_m_per_s,
        m.contact.sliding_band_m_per_s
    ))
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
         `indices.csv` and the sensitivity study's CSV by `catcher report paper`; typed in \
         (`src/report/paper.rs`) are only the paper's own numbers and the wording of the \
         reasons.\n"
    );
    match model_state(study_dir) {
        Ok(text) => {
            let _ = writeln!(md, "{text}\n");
        }
        Err(e) => {
            let _ = writeln!(md, "**Model state.** Could not be read from the study: {e}.\n");
        }
    }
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
        "\nThe report itself takes well under a second (including the bearing tables of the \
         three Case II machines); a release build from clean adds about 70 s on an idle machine \
         (style.md), several minutes on the shared one. The study times come from `run.json` \
         and `bench.json`, written by `catcher study`."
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
        "\nThe CB stiffness rising with preload (Fig. 8) is not an output of a drop; it is in \
         the bearing table (see Model state), and trend 4 tests peak force and heat only.\n"
    );
    if let Some(s) = &sens {
        let runs: Vec<String> = s
            .rows
            .iter()
            .filter_map(|r| {
                let (base, factor, label) = parse_sensitivity_case(&r[0])?;
                (CASE_II.contains(&base) && factor.starts_with("cb-radial")).then_some(())?;
                let (rel, _) = effect(s.value(&r[0], pi_col(1))?, ours(base, 1)?, None);
                Some(format!("{label} at {base}: PI 1 {:+.1}%", 100.0 * rel))
            })
            .collect();
        if !runs.is_empty() {
            let _ = writeln!(
                md,
                "How much the CB stiffness can do for the peak force in Case II (sensitivity \
                 runs): {}. The paper's II-1 to II-3 rise of PI 1 is {:+.0}%, ours {:+.0}%.",
                runs.join("; "),
                100.0 * (TABLE5.values[0][2] / TABLE5.values[0][0] - 1.0),
                100.0
                    * (ours("II-3", 1).unwrap_or(f64::NAN) / ours("II-1", 1).unwrap_or(f64::NAN)
                        - 1.0)
            );
        }
    }
    let _ = writeln!(md);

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
    // Every sensitivity run's effect on every PI.
    let mut effects: Vec<Vec<Effect>> = vec![Vec::new(); 16];
    if let Some(s) = &sens {
        for r in &s.rows {
            let Some((base, factor, _)) = parse_sensitivity_case(&r[0]) else { continue };
            for (pi, e) in effects.iter_mut().enumerate().skip(1) {
                let (Some(a), Some(b)) = (s.value(&r[0], pi_col(pi)), ours(base, pi)) else {
                    continue;
                };
                let (rel, closes) = effect(a, b, paper_value(base, pi));
                e.push(Effect { base: base.to_string(), factor, rel, closes });
            }
        }
    }
    let _ = writeln!(md, "\n## Where ours differ from the paper by more than 30%\n");
    let _ = writeln!(
        md,
        "Each reason is a hypothesis from the current model; the `check` column tests it \
         against `studies/paper-sensitivity.toml` (table below), computed by the report:\n\n\
         * *closes the gap*: supported if a run changing that choice moves the PI toward the \
         paper's value by at least {:.0}% of the gap in a case of the row (past it counts: a \
         smaller change would do);\n\
         * *insensitive*: supported if no run changing that choice moves the PI by more than \
         {:.0}% in the reason's cases (so that choice cannot explain a > 30% difference);\n\
         * *not robust*: supported if a numerical change (tolerance, friction regularisation) \
         moves the PI by more than {:.0}%;\n\
         * otherwise **refuted**, or **untested** when no run covers those cases.\n",
        100.0 * CLOSE_FRACTION,
        100.0 * MOVE_FRACTION,
        100.0 * MOVE_FRACTION
    );
    let _ =
        writeln!(md, "| PI | cases (ours/paper) | most likely reason | check |\n|---|---|---|---|");
    // (pi, reason text) -> cases, to list other factors that close the gap afterwards.
    let mut rows_out: Vec<(usize, Option<&Reason>, Vec<String>)> = Vec::new();
    for pi in 1..=15 {
        for b in big.iter().filter(|b| b.0 == pi) {
            let r = reason_for(pi, &b.1);
            match rows_out
                .iter_mut()
                .find(|x| x.0 == pi && x.1.map(|y| y.text) == r.map(|y| y.text))
            {
                Some(x) => x.2.push(b.1.clone()),
                None => rows_out.push((pi, r, vec![b.1.clone()])),
            }
        }
    }
    for (pi, r, cases) in &rows_out {
        let listed: Vec<String> = cases
            .iter()
            .filter_map(|c| big.iter().find(|b| b.0 == *pi && &b.1 == c))
            .map(|b| format!("{} ({:.2})", b.1, b.2 / b.3))
            .collect();
        let differing: Vec<&str> = cases.iter().map(|c| c.as_str()).collect();
        let (text, check) = match r {
            None => ("(no reason stated)".to_string(), "untested".to_string()),
            Some(r) => {
                let mut parts = Vec::new();
                for (family, claim) in r.tests {
                    let (v, why) = judge(*claim, family, &effects[*pi], r.cases, &differing);
                    let what = match claim {
                        Claim::Closes => "closes the gap",
                        Claim::Insensitive => "insensitive",
                        Claim::Fragile => "not robust",
                    };
                    let v = match v {
                        Some(true) => "**supported**",
                        Some(false) => "**refuted**",
                        None => "**untested**",
                    };
                    parts.push(format!("`{family}` {what}: {v} ({why})"));
                }
                if parts.is_empty() {
                    parts.push("not checkable by a run".into());
                }
                (r.text.to_string(), parts.join("; "))
            }
        };
        let _ = writeln!(
            md,
            "| {pi} {} | {} | {text} | {check} |",
            PI_LABELS[pi - 1],
            listed.join(", ")
        );
    }
    // Factors outside a reason that close the gap anyway: the data may point elsewhere.
    let mut others = Vec::new();
    for (pi, r, cases) in &rows_out {
        let named = |f: &str| r.is_some_and(|r| r.tests.iter().any(|(fam, _)| in_family(f, fam)));
        let mut hits: Vec<String> = effects[*pi]
            .iter()
            .filter(|e| cases.contains(&e.base) && !named(e.factor))
            .filter(|e| e.closes.is_some_and(|c| c >= CLOSE_FRACTION))
            .map(|e| {
                format!(
                    "{} at {} ({:+.0}%, {:.0}% of the gap)",
                    e.factor,
                    e.base,
                    100.0 * e.rel,
                    100.0 * e.closes.unwrap_or(f64::NAN)
                )
            })
            .collect();
        hits.dedup();
        if !hits.is_empty() {
            others.push(format!("* PI {pi} ({}): {}", cases.join(", "), hits.join("; ")));
        }
    }
    if sens.is_some() {
        let _ = writeln!(
            md,
            "\nRuns of choices the reason does not name that also move a PI toward the paper by \
             at least {:.0}% of the gap:\n",
            100.0 * CLOSE_FRACTION
        );
        if others.is_empty() {
            let _ = writeln!(md, "none.");
        } else {
            let _ = writeln!(md, "{}", others.join("\n"));
        }
    }
    let _ = writeln!(md, "\n### The sensitivity runs\n");
    match &sens {
        None => {
            let _ = writeln!(
                md,
                "No sensitivity study found in {}: every reason above is untested.",
                sensitivity_dir.display()
            );
        }
        Some(s) => {
            let _ = writeln!(
                md,
                "`studies/paper-sensitivity.toml` reruns paper cases with one modelling choice \
                 changed (the file says why each). Relative change of each PI against the same \
                 case in the paper study (moves of more than {:.0}% in bold). The `cb-*` runs \
                 replace the bearing model's speed- and preload-dependent stiffness table by a \
                 constant (`cb_stiffness` in the study file); `cb-table-const` holds it at the \
                 table's own 40 000 rpm value, so it shows what the speed dependence does.\n",
                100.0 * MOVE_FRACTION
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
            for r in &s.rows {
                let name = &r[0];
                let Some((base, _, label)) = parse_sensitivity_case(name) else {
                    let _ = writeln!(md, "| {name} | (unknown factor: not used) |");
                    continue;
                };
                let _ = write!(md, "| {name} | {label} |");
                for pi in 1..=15 {
                    let (Some(a), Some(b)) = (s.value(name, pi_col(pi)), ours(base, pi)) else {
                        let _ = write!(md, " - |");
                        continue;
                    };
                    let (rel, _) = effect(a, b, None);
                    if rel.abs() > MOVE_FRACTION {
                        let _ = write!(md, " **{:+.0}%** |", 100.0 * rel);
                    } else {
                        let _ = write!(md, " {:+.0}% |", 100.0 * rel);
                    }
                }
                let _ = writeln!(md);
            }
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

    #[test]
    fn effect_measures_the_move_toward_the_paper() {
        // ours 200, paper 100: a run at 150 moves half the gap, at 50 past it, at 250 away.
        assert_eq!(effect(150.0, 200.0, Some(100.0)), (-0.25, Some(0.5)));
        assert_eq!(effect(50.0, 200.0, Some(100.0)).1, Some(1.5));
        assert_eq!(effect(250.0, 200.0, Some(100.0)).1, Some(-0.5));
        assert_eq!(effect(250.0, 200.0, None).1, None);
        assert_eq!(effect(250.0, 200.0, Some(200.0)).1, None);
    }

    #[test]
    fn sensitivity_names_parse_into_case_and_factor() {
        assert_eq!(
            parse_sensitivity_case("III-3-cb-radial-x2"),
            Some(("III-3", "cb-radial-x2", "CB radial stiffness constant, table value x2"))
        );
        assert_eq!(parse_sensitivity_case("I-5-roll-band-1e-3").map(|x| x.0), Some("I-5"));
        assert_eq!(parse_sensitivity_case("I-5-unknown"), None);
        assert!(in_family("cb-radial-x2", "cb-radial"));
        assert!(in_family("cb-radial-x2", "cb-radial-x2"));
        assert!(!in_family("cb-radial-x0.5", "cb-radial-x2"));
        assert!(!in_family("contact-k-x2", "cb-radial"));
    }

    #[test]
    fn every_sensitivity_case_and_reason_test_has_a_factor() {
        // A case whose name the report cannot parse would be dropped silently, and a reason
        // naming a family no factor has would stay untested forever.
        let text = std::fs::read_to_string("studies/paper-sensitivity.toml").unwrap();
        let t: toml::Table = text.parse().unwrap();
        let cases = t["case"].as_array().unwrap();
        assert!(!cases.is_empty());
        for c in cases {
            let name = c["name"].as_str().unwrap();
            assert!(parse_sensitivity_case(name).is_some(), "{name}");
        }
        for r in REASONS {
            for (family, _) in r.tests {
                assert!(FACTORS.iter().any(|(end, _)| in_family(end, family)), "{family}");
            }
        }
    }

    #[test]
    fn judge_supports_refutes_or_leaves_untested() {
        let e = |base: &str, factor: &'static str, rel: f64, closes: Option<f64>| Effect {
            base: base.into(),
            factor,
            rel,
            closes,
        };
        let effects = [
            e("III-3", "contact-k-x0.5", -0.3, Some(0.9)),
            e("III-3", "contact-k-x2", 0.4, Some(-1.2)),
            e("III-3", "cb-radial-x2", -0.03, Some(0.05)),
            e("II-1", "rtol-1e-7", 0.2, None),
        ];
        let differing = ["III-3"];
        assert_eq!(judge(Claim::Closes, "contact-k", &effects, &[], &differing).0, Some(true));
        assert_eq!(judge(Claim::Closes, "cb-radial", &effects, &[], &differing).0, Some(false));
        assert_eq!(judge(Claim::Closes, "v0", &effects, &[], &differing).0, None);
        // Only runs in the differing cases count for a gap.
        assert_eq!(judge(Claim::Closes, "contact-k", &effects, &[], &["II-1"]).0, None);
        assert_eq!(judge(Claim::Insensitive, "cb-radial", &effects, &[], &differing).0, Some(true));
        assert_eq!(
            judge(Claim::Insensitive, "contact-k", &effects, &[], &differing).0,
            Some(false)
        );
        assert_eq!(judge(Claim::Fragile, "rtol", &effects, &["II-1"], &[]).0, Some(true));
        assert_eq!(judge(Claim::Fragile, "rtol", &effects, &["III-3"], &[]).0, None);
    }

    #[test]
    fn backward_whirl_check_is_the_same_for_ours_and_the_paper() {
        // The verdict uses PI 1 only; the unpublished whirl measure must not change it.
        let paper = |c: &str, pi: usize| paper_value(c, pi);
        let zero = |_: &str, _: usize| Some(0.0);
        let a = check_backward_whirl(&paper, None).unwrap();
        let b = check_backward_whirl(&paper, Some(&zero)).unwrap();
        assert!(a.0 && b.0, "{} / {}", a.1, b.1);
        // 9387 / 3268 = 2.87 >= MUCH_HIGHER.
        assert!(a.1.contains("x2.872"), "{}", a.1);
    }
}
