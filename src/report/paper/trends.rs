//! The trends the paper states (section 4 and the conclusions), each a computed check that
//! runs the same way on our numbers and on the paper's published ones.

use std::fmt::Write as _;

use super::tables::{paper_value, Lookup, CASE_I, CASE_II, CASE_III, CASE_IV, CASE_I_SL, TABLE3};
use crate::report::format::fmt_num;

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
/// A trend verdict as the report writes it.
pub fn verdict(v: Option<bool>) -> &'static str {
    match v {
        Some(true) => "holds",
        Some(false) => "does not hold",
        None => "n/a",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
