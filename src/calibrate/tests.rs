use std::path::{Path, PathBuf};

use super::*;

fn case(name: &str) -> String {
    format!("{}/studies/paper/case-{name}.toml", env!("CARGO_MANIFEST_DIR"))
}

/// A fresh directory per call (tests run in parallel, and several call `load_err`).
fn tmp(tag: &str) -> PathBuf {
    static N: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = N.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let d = std::env::temp_dir().join(format!("catcher-cal-{tag}-{}-{n}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A calibration file in `dir` fitting `params` (TOML text of [[parameters]]) to case I-2
/// (fit) and III-3 (holdout) with `csv` as the measurements.
fn write_cal(dir: &Path, params: &str, csv: &str, extra: &str) -> PathBuf {
    let f = dir.join("cal.toml");
    let text = format!(
        "name = \"twin\"\noptimizer = \"nelder-mead\"\nbudget = 45\nseed = 3\nt_end = 0.04\n{extra}\n{params}\n\
         [[cases]]\nname = \"A\"\ncase = \"{}\"\n\n[[cases]]\nname = \"H\"\ncase = \"{}\"\nholdout = true\n\n\
         [measurements]\nfile = \"m.csv\"\n",
        case("I-2"),
        case("III-3")
    );
    std::fs::write(&f, text).unwrap();
    std::fs::write(dir.join("m.csv"), csv).unwrap();
    f
}

const HUB: &str = "[[parameters]]\nkey = \"rotor.flywheel.hub.radial_stiffness_n_per_m\"\nlower = 5.0e6\nupper = 5.0e8\nscale = \"log\"\ninitial = 1.0e7\n";
const F0: &str = "[[parameters]]\nkey = \"catcher_bearing.lubricant.drag_viscous_factor\"\nlower = 0.7\nupper = 4.0\ninitial = 2.0\n";
const OK_CSV: &str = "case,output,value\nA,peak_radial_force_n,2000\nH,peak_radial_force_n,900\n";

fn load_err(params: &str, csv: &str) -> String {
    let d = tmp("err");
    let f = write_cal(&d, params, csv, "");
    let e = Calibration::load(&f, None).err().expect("an error");
    let _ = std::fs::remove_dir_all(&d);
    e.to_string()
}

#[test]
fn bad_calibration_files_name_file_field_and_value() {
    let hub = |from: &str, to: &str| HUB.replace(from, to);
    let m = |rows: &str| format!("case,output,value\n{rows}");
    // (parameters, measurements, what the message must contain)
    let cases: [(String, String, &[&str]); 9] = [
        (
            HUB.into(),
            m("B,peak_radial_force_n,2000\n"),
            &["m.csv", "line 2: case = B", "not a case"],
        ),
        (HUB.into(), m("A,peak_force,2000\n"), &["line 2: output = peak_force", "unknown output"]),
        (
            hub("lower = 5.0e6", "lower = 6.0e8"),
            OK_CSV.into(),
            &["cal.toml", "parameters[0].upper = 500000000", "must exceed lower"],
        ),
        (
            HUB.into(),
            "case,value\nA,2000\n".into(),
            &["header = case,value", "missing column(s) output"],
        ),
        (
            HUB.into(),
            m("A,peak_radial_force_n,2000\nA,peak_radial_force_n,2100\n"),
            &["line 3: case, output = A, peak_radial_force_n", "second row"],
        ),
        (
            HUB.into(),
            m("A,final_whirl_top_rpm,-300\n"),
            &["line 2: value = -300", "positive under the log loss"],
        ),
        // Weight 0 may be negative; a file of holdout and weight-0 rows has nothing to fit.
        (
            HUB.into(),
            "case,output,value,weight\nA,final_whirl_top_rpm,-300,0\nH,peak_radial_force_n,900,1\n"
                .into(),
            &["nothing to fit"],
        ),
        (
            hub(
                "rotor.flywheel.hub.radial_stiffness_n_per_m",
                "rotor.flywheel.hub.radial_stifness",
            ),
            OK_CSV.into(),
            &["parameters[0].key = rotor.flywheel.hub.radial_stifness"],
        ),
        (hub("scale = \"log\"", "scale = \"cubic\""), OK_CSV.into(), &["cal.toml"]),
    ];
    for (params, csv, wants) in &cases {
        let e = load_err(params, csv);
        for w in *wants {
            assert!(e.contains(w), "{w:?} not in: {e}");
        }
    }
}

/// The `residual`/`scale` columns: bad cells name the file, the line, the field and the
/// value; a linear row may measure zero or a negative value; the residuals of log rows are the
/// floored log ratio bit for bit (with or without the new columns), a linear row's is
/// `sqrt(w) (y - m) / scale`, and the report lists the linear rows.
#[test]
fn linear_residual_rows_are_validated_and_enter_the_loss_as_documented() {
    // (row's residual and scale cells, what the error must say besides the file)
    for (cells, needles) in [
        ("cubic,", ["line 2: residual = cubic", "unknown residual form"]),
        ("linear,-0.05", ["line 2: scale = -0.05", "positive"]),
        ("linear,0", ["line 2: scale = 0", "positive"]),
        ("linear,", ["line 2: scale = ", "needs a number"]),
        (",0.05", ["line 2: scale = 0.05", "has no scale"]),
    ] {
        let csv = format!("case,output,value,residual,scale\nA,min_air_gap_mm,0.05,{cells}\n");
        let e = load_err(HUB, &csv);
        assert!(e.contains("m.csv") && needles.iter().all(|n| e.contains(n)), "{cells}: {e}");
    }

    let d = tmp("resid");
    let csv = "case,output,value,weight,residual,scale\n\
               A,peak_radial_force_n,2000,1,,\n\
               A,min_air_gap_mm,-0.01,4,linear,0.05\n\
               A,drag_heat_j,50,2,log,\n\
               H,min_air_gap_mm,0.1,1,linear,0.05\n";
    let cal = Calibration::load(write_cal(&d, HUB, csv, ""), None).unwrap();
    let plain = "case,output,value,weight\nA,peak_radial_force_n,2000,1\nA,drag_heat_j,50,2\n";
    let old = Calibration::load(write_cal(&d, HUB, plain, ""), None).unwrap();
    let sims: BTreeMap<String, BTreeMap<String, f64>> = [(
        "A".to_string(),
        [("peak_radial_force_n", 2345.6), ("min_air_gap_mm", 0.02), ("drag_heat_j", 1.0)]
            .into_iter()
            .map(|(k, v)| (k.to_string(), v))
            .collect(),
    )]
    .into();
    let r = cal.residuals(&sims).unwrap();
    let r_old = old.residuals(&sims).unwrap();
    assert_eq!(r.len(), 3, "the holdout row never enters");
    assert_eq!(r[0].to_bits(), r_old[0].to_bits());
    assert_eq!(r[0].to_bits(), (2345.6f64 / 2000.0).ln().to_bits());
    assert_eq!(r[2].to_bits(), r_old[1].to_bits());
    assert_eq!(r[2].to_bits(), (2f64.sqrt() * (1.0f64 / 50.0).max(RATIO_FLOOR).ln()).to_bits());
    assert!((r[1] - 2.0 * (0.02 - -0.01) / 0.05).abs() < 1e-12, "{}", r[1]);
    // A linear row in the resume key; log rows keep theirs.
    assert_ne!(cal.resume_key(), old.resume_key());
    let _ = std::fs::remove_dir_all(&d);
}

/// Twin experiment: measurements made by catcher at a known Palmgren f0 are recovered from a wrong start; a key that changes no output (the output
/// interval, with continuous peaks) is reported as not identifiable; the holdout never enters
/// the loss. (Hub and face stiffnesses are not used here: over a 40 ms drop the peak forces are
/// rough, non-monotonic functions of them, with local minima a short twin cannot promise to
/// escape; measured: a hub twin from 1e7 stopped at 1.27e7 for a truth of 6e7.)
#[test]
fn twin_experiment_recovers_the_truth_and_flags_the_idle_key() {
    let d = tmp("twin");
    let outputs = ["drag_heat_j", "max_drag_power_w", "total_heat_j"];
    let truth = [3.0];
    let params = format!(
        "{F0}\n[[parameters]]\nkey = \"simulation.output_interval_s\"\nlower = 1.0e-5\nupper = 1.0e-4\nscale = \"log\"\n"
    );
    let f = write_cal(&d, &params, OK_CSV, "");
    let cal = Calibration::load(&f, None).unwrap();
    let sims = cal.simulate_cases(&[truth[0], 4e-5], &[], None).unwrap();
    let mut csv = String::from("case,output,value,weight\n");
    for o in outputs {
        csv += &format!("A,{o},{},1\n", sims["A"][o]);
        csv += &format!("H,{o},{},1\n", sims["H"][o]);
    }
    let f = write_cal(&d, &params, &csv, "");
    let cal = Calibration::load(&f, None).unwrap().with_cache_file(&d.join("cache.jsonl")).unwrap();
    let o = cal.run(None, None).unwrap();
    let rel = (o.fitted[0] / truth[0] - 1.0).abs();
    assert!(rel < 0.05, "f0 {:e} vs truth {:e}", o.fitted[0], truth[0]);
    assert!(
        o.loss_final < 1e-3 && o.loss_final < o.loss_initial,
        "{} {}",
        o.loss_initial,
        o.loss_final
    );
    assert_eq!(o.gn.verdicts[1], "changes no output", "{:?}", o.gn);
    assert!(o
        .gn
        .notes
        .iter()
        .any(|n| n.contains("`simulation.output_interval_s` changes no fitted output")));
    assert_eq!(o.gn.verdicts[0], "determined");
    // The holdout is on the truth as well.
    assert_eq!(cal.stats(&o.fitted_outputs, true).within_30_percent, outputs.len());

    // Change a holdout measurement: the fit is bit-identical (the rerun reads the cache).
    let csv2 = csv.replacen(
        &format!("H,drag_heat_j,{}", sims["H"]["drag_heat_j"]),
        "H,drag_heat_j,123.0",
        1,
    );
    assert_ne!(csv, csv2);
    let f = write_cal(&d, &params, &csv2, "");
    let cal2 =
        Calibration::load(&f, None).unwrap().with_cache_file(&d.join("cache.jsonl")).unwrap();
    let o2 = cal2.run(None, None).unwrap();
    assert_eq!(o2.fitted, o.fitted);
    assert_eq!(o2.loss_history.len(), o.loss_history.len());
    assert!(o2.loss_history.iter().zip(&o.loss_history).all(|(a, b)| a.to_bits() == b.to_bits()));
    assert_eq!(cal2.simulations(), 0, "the rerun must come from the cache");
    assert!(cal2.stats(&o2.fitted_outputs, true).within_30_percent < outputs.len());

    // The report folder: every file, the machine builds, and its base is the case's root.
    let out = d.join("out");
    let m = report::write(&cal, &o, &out, "test").unwrap();
    for f in ["README.md", "fit.csv", "parity.svg", "loss.svg", "calibration.json"] {
        assert!(out.join(f).exists(), "{f}");
    }
    // The README's sections, each once and in this order.
    let readme = std::fs::read_to_string(out.join("README.md")).unwrap();
    let at: Vec<usize> = [
        "# Calibration: twin\n",
        "\n## Regenerate\n",
        "\n## Fitted parameters\n",
        "\n## How well\n",
        "\n## The paper's trends\n",
        "\n## Identifiability (Gauss-Newton at the optimum)\n",
        "\n## Every measurement\n",
    ]
    .iter()
    .map(|h| {
        assert_eq!(readme.matches(h).count(), 1, "{h:?} in\n{readme}");
        readme.find(h).unwrap()
    })
    .collect();
    assert!(at.windows(2).all(|w| w[0] < w[1]), "{at:?}");
    let mach = Machine::load(&m, &crate::machine::Overrides::none()).unwrap();
    assert!((mach.catcher_bearing.lubricant.drag_viscous_factor / o.fitted[0] - 1.0).abs() < 1e-12);
    let j = cal.summary_json(&o, &m);
    for k in
        ["parameters", "loss", "fit", "holdout", "evaluations", "simulations", "calibrated_machine"]
    {
        assert!(j.get(k).is_some(), "{k}");
    }
    // The cold cost, from the times the cache recorded (the rerun above simulated nothing).
    let cached = std::fs::read_to_string(d.join("cache.jsonl")).unwrap().lines().count();
    assert_eq!(j["cache_drops"].as_u64(), Some(cached as u64));
    assert!(j["cache_drop_seconds"].as_f64().unwrap() > 0.0);
    assert!(readme.contains(&format!("This folder's cache holds {cached} drops, which took")));
    assert!(
        j["parameters"]["catcher_bearing.lubricant.drag_viscous_factor"]["std_error"].is_number()
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// The trends section: a machine that reproduces the paper's numbers holds every trend the
/// paper's numbers hold, and a start without cases decides none.
#[test]
fn trends_section_on_the_papers_own_numbers_holds_the_papers_trends() {
    use crate::drop::PI_NAMES;
    use crate::report::paper::{paper_value, trends};
    let mut fitted: BTreeMap<String, BTreeMap<String, f64>> = BTreeMap::new();
    for c in ["I-1", "I-2", "I-3", "I-4", "I-5", "II-1", "II-2", "II-3"]
        .into_iter()
        .chain(["III-1", "III-2", "III-3", "III-4", "III-5", "III-6", "III-7"])
        .chain(["IV-1", "IV-2", "IV-3", "IV-4"])
    {
        for (k, name) in PI_NAMES.iter().enumerate() {
            if let Some(v) = paper_value(c, k + 1) {
                fitted.entry(c.to_string()).or_default().insert(name.to_string(), v);
            }
        }
    }
    let none = |_: &str, _: usize| None;
    let due = trends(&none, &none).iter().filter(|t| t.paper == Some(true)).count();
    assert!(due >= 8, "the paper's numbers hold most of its trends ({due})");
    let mut s = String::new();
    report::trends_section(&mut s, &BTreeMap::new(), &fitted);
    assert!(
        s.contains(&format!(
            "Of the {due} trends that hold on the paper's own numbers, {due} hold"
        )),
        "{s}"
    );
    // Every row: the start column (no cases) is n/a.
    let rows: Vec<&str> =
        s.lines().filter(|l| l.starts_with("| ") && !l.starts_with("| |")).collect();
    assert_eq!(rows.len(), trends(&none, &none).len());
    assert!(rows.iter().all(|r| r.split(" | ").nth(3) == Some("n/a")), "{rows:?}");
}

/// A robust loss keeps an outlier from dragging the fit: twin measurements at a known Palmgren
/// f0 plus one cell corrupted by x2.5 (a misprint, or a cell the model cannot reach). The sum
/// of squares lands between the truth and the outlier (a third of the way in ln f0, weights
/// 2 : 1; measured: f0 = 4.0, the upper bound, for a truth of 3); `soft_l1` with c = 0.02
/// recovers the truth within 5 % (measured 3.1 %: the outlier's pull is capped at about c). The loss reported is the robust one, and bad `robust` keys name file, field, value.
#[test]
fn a_robust_loss_recovers_the_truth_past_an_outlier() {
    let d = tmp("robust");
    let f = write_cal(&d, F0, OK_CSV, "");
    let cal = Calibration::load(&f, None).unwrap();
    let truth = 3.0;
    let sims = cal.simulate_cases(&[truth], &[], None).unwrap();
    let mut csv = String::from("case,output,value,weight\n");
    for (o, factor, w) in [("drag_heat_j", 1.0, 2), ("max_drag_power_w", 2.5, 1)] {
        csv += &format!("A,{o},{},{w}\n", sims["A"][o] * factor);
    }
    csv += &format!("H,drag_heat_j,{},1\n", sims["H"]["drag_heat_j"]);
    let fit = |extra: &str| {
        let f = write_cal(&d, F0, &csv, extra);
        let cal =
            Calibration::load(&f, None).unwrap().with_cache_file(&d.join("cache.jsonl")).unwrap();
        let o = cal.run(None, None).unwrap();
        let r = cal.residuals(&o.fitted_outputs).unwrap();
        assert_eq!(o.loss_final.to_bits(), cal.robust.total(&r).to_bits());
        (o.fitted[0], o.loss_final)
    };
    let (plain, _) = fit("");
    let (robust, loss) = fit("robust = \"soft_l1\"\nrobust_scale = 0.02\n");
    let (e_plain, e_robust) = ((plain / truth - 1.0).abs(), (robust / truth - 1.0).abs());
    assert!(e_robust < 0.05, "soft_l1 f0 {robust} vs truth {truth}");
    assert!(
        e_plain > 3.0 * e_robust,
        "squares {plain} should be dragged off: {e_plain} {e_robust}"
    );
    // Near the truth only the outlier costs: c^2 2 (sqrt(1 + (ln 2.5 / c)^2) - 1) ~ 0.036.
    let out = 0.02f64.powi(2) * 2.0 * ((1.0 + (2.5f64.ln() / 0.02).powi(2)).sqrt() - 1.0);
    assert!(loss > 0.5 * out && loss < 1.5 * out, "{loss} vs {out}");
    for (extra, needles) in [
        ("robust = \"tukey\"\n", ["robust = \"tukey\"", "unknown robust loss", "soft_l1"]),
        ("robust_scale = -1.0\n", ["robust_scale = -1", "positive", "residual size"]),
    ] {
        let f = write_cal(&d, F0, OK_CSV, extra);
        let e = Calibration::load(&f, None).err().expect("an error").to_string();
        assert!(e.contains("cal.toml") && needles.iter().all(|n| e.contains(n)), "{e}");
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// A key the machine derives when unset (the face stiffness K_c, from the paper's formula)
/// starts a calibration at its derived value, not at the middle of its box.
#[test]
fn an_unset_derived_key_starts_at_its_derived_value() {
    let d = tmp("derived");
    let kc = "[[parameters]]\nkey = \"contact.axial_stiffness_n_per_m\"\nlower = 5.0e8\nupper = 5.0e9\nscale = \"log\"\n";
    let cal = Calibration::load(write_cal(&d, kc, OK_CSV, ""), None).unwrap();
    let m = cal.machine(0, &[]).unwrap();
    assert!(m.contact.axial_stiffness_n_per_m.is_none(), "the case leaves K_c to the formula");
    assert_eq!(cal.initial[0], m.face_stiffness());
    assert!((cal.initial[0] / 2.601e9 - 1.0).abs() < 1e-3, "{}", cal.initial[0]);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_robust_override_renames_the_run_and_refuses_unknown_kinds() {
    let f = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/paper-calibration.toml");
    let spec: CalibrationSpec = crate::toml_io::read(&f).expect("reads");
    assert_eq!((spec.name.as_str(), spec.robust.as_str()), ("paper-calibration", "soft_l1"));
    let squares = spec.clone().with_robust("none").expect("a known kind");
    assert_eq!(squares.name, "paper-calibration-robust-none");
    assert_eq!(squares.robust, "none");
    // Everything else is the file's: the parameters, cases, budget and seed.
    assert_eq!(
        CalibrationSpec { name: spec.name.clone(), robust: spec.robust.clone(), ..squares.clone() },
        spec
    );
    let cal = Calibration::from_spec(squares, &f, None).expect("validates");
    assert_eq!(cal.robust.kind, robust::RobustKind::None);
    let e = spec.with_robust("l2").expect_err("unknown kind");
    assert!(e.contains("--robust l2") && e.contains("soft_l1"), "{e}");
}
