//! Regression snapshot of the drop simulator: Cases I-2 and III-3 over 0.2 s, every output
//! and the solver counters pinned against `tests/snapshots/drop_regression.json`.
//!
//! A change that moves a number or makes the integrator work harder fails here. When the
//! change is meant (a new integrator, a model fix), bump `objective::SIMULATOR_VERSION`
//! (it invalidates every evaluation cache) and rewrite the snapshot with
//! `CATCHER_UPDATE_SNAPSHOT=1 cargo test --release --test drop_regression`. The rewrite refuses
//! to store moved numbers under the version already recorded, so a silent change of results
//! cannot keep old cache entries alive.
//!
//! Tolerances: outputs to a relative 1e-6 (a refactor that reorders floating-point operations
//! moves them at the rounding level, far below this); accepted steps and RHS evaluations to
//! 1 % (a slowdown of the integrator shows as more work, never as a timed assertion).

use std::collections::BTreeMap;

use catcher::drop::{simulate, RunOptions, OUTPUT_NAMES};
use catcher::machine::{Machine, Overrides};
use catcher::objective::SIMULATOR_VERSION;
use serde::{Deserialize, Serialize};

const SNAPSHOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/snapshots/drop_regression.json");
const T_END: f64 = 0.2;
const OUTPUT_RTOL: f64 = 1e-6;
const WORK_RTOL: f64 = 0.01;

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
struct CaseSnapshot {
    outputs: BTreeMap<String, f64>,
    steps: u64,
    rejected_steps: u64,
    rhs_evaluations: u64,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
struct Snapshot {
    simulator_version: String,
    t_end_s: f64,
    cases: BTreeMap<String, CaseSnapshot>,
}

fn run_case(file: &str) -> CaseSnapshot {
    let path = format!("{}/studies/paper/{file}", env!("CARGO_MANIFEST_DIR"));
    let m = Machine::load(&path, &Overrides::default()).unwrap();
    let r = simulate(&m, &RunOptions { t_end: Some(T_END), ..Default::default() }).unwrap();
    assert!(r.completed(), "{file}: {:?}", r.status);
    let mut outputs = BTreeMap::new();
    for name in OUTPUT_NAMES {
        // Timing is not a result.
        if name == "wall_seconds" {
            continue;
        }
        let value = match name {
            "energy_residual_percent" => r.energy.residual_percent,
            _ => r.indices.get(name).unwrap_or_else(|| panic!("output {name} has no value")),
        };
        outputs.insert(name.to_string(), value);
    }
    CaseSnapshot {
        outputs,
        steps: r.solver.steps,
        rejected_steps: r.solver.rejected_steps,
        rhs_evaluations: r.solver.rhs_evaluations,
    }
}

fn current() -> BTreeMap<String, CaseSnapshot> {
    ["case-I-2.toml", "case-III-3.toml"]
        .into_iter()
        .map(|f| (f.trim_end_matches(".toml").to_string(), run_case(f)))
        .collect()
}

/// Every difference beyond the tolerances, one line each.
fn differences(
    old: &BTreeMap<String, CaseSnapshot>,
    new: &BTreeMap<String, CaseSnapshot>,
) -> Vec<String> {
    let mut out = Vec::new();
    for (case, n) in new {
        let Some(o) = old.get(case) else {
            out.push(format!("{case}: not in the snapshot"));
            continue;
        };
        for (name, &v) in &n.outputs {
            match o.outputs.get(name) {
                None => out.push(format!("{case}: {name} = {v} is not in the snapshot")),
                Some(&w) => {
                    let scale = w.abs().max(v.abs()).max(1e-9);
                    if (v - w).abs() > OUTPUT_RTOL * scale {
                        out.push(format!("{case}: {name} = {v}, snapshot {w}"));
                    }
                }
            }
        }
        for (what, a, b) in
            [("steps", n.steps, o.steps), ("rhs_evaluations", n.rhs_evaluations, o.rhs_evaluations)]
        {
            if (a as f64 - b as f64).abs() > WORK_RTOL * b as f64 {
                out.push(format!("{case}: {what} = {a}, snapshot {b}"));
            }
        }
    }
    out
}

#[test]
fn drop_outputs_and_solver_work_match_the_snapshot() {
    let new = current();
    let update = std::env::var_os("CATCHER_UPDATE_SNAPSHOT").is_some();
    let old: Option<Snapshot> = std::fs::read_to_string(SNAPSHOT).ok().map(|s| {
        serde_json::from_str(&s).expect("tests/snapshots/drop_regression.json does not parse")
    });
    if update {
        if let Some(old) = &old {
            let diff = differences(&old.cases, &new);
            assert!(
                diff.is_empty() || old.simulator_version != SIMULATOR_VERSION,
                "the numbers moved but SIMULATOR_VERSION is still {SIMULATOR_VERSION}: bump it \
                 (caches hold the old results) before rewriting the snapshot:\n{}",
                diff.join("\n")
            );
        }
        let snap = Snapshot {
            simulator_version: SIMULATOR_VERSION.to_string(),
            t_end_s: T_END,
            cases: new,
        };
        std::fs::create_dir_all(std::path::Path::new(SNAPSHOT).parent().unwrap()).unwrap();
        std::fs::write(SNAPSHOT, serde_json::to_string_pretty(&snap).unwrap() + "\n").unwrap();
        return;
    }
    let old = old.expect("no snapshot: run with CATCHER_UPDATE_SNAPSHOT=1 to write one");
    assert_eq!(old.t_end_s, T_END);
    let diff = differences(&old.cases, &new);
    assert!(
        diff.is_empty(),
        "the drop moved against tests/snapshots/drop_regression.json (snapshot of {}):\n{}\n\
         If this is meant, bump SIMULATOR_VERSION and rerun with CATCHER_UPDATE_SNAPSHOT=1.",
        old.simulator_version,
        diff.join("\n")
    );
    assert_eq!(
        old.simulator_version, SIMULATOR_VERSION,
        "SIMULATOR_VERSION changed but the snapshot was not rewritten: rerun with CATCHER_UPDATE_SNAPSHOT=1"
    );
}

#[test]
fn differences_catch_a_moved_output_and_extra_work() {
    let mut outputs = BTreeMap::new();
    outputs.insert("peak_radial_force_n".to_string(), 1000.0);
    let a = CaseSnapshot { outputs, steps: 1000, rejected_steps: 0, rhs_evaluations: 6000 };
    let mut old = BTreeMap::new();
    old.insert("c".to_string(), a.clone());
    assert!(differences(&old, &old).is_empty());
    let mut b = a.clone();
    b.outputs.insert("peak_radial_force_n".to_string(), 1000.01);
    let mut new = BTreeMap::new();
    new.insert("c".to_string(), b);
    assert_eq!(differences(&old, &new).len(), 1);
    let mut c = a.clone();
    c.steps = 1020;
    new.insert("c".to_string(), c);
    assert_eq!(differences(&old, &new), vec!["c: steps = 1020, snapshot 1000".to_string()]);
}
