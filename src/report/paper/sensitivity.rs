//! Why our PIs may differ from the paper's, and how the sensitivity study tests each reason:
//! the reasons, the sensitivity factors, each run's effect on a PI and the verdicts.

use super::tables::{CASE_II, CASE_III, TABLE3};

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
    ("slide-band-3e-4", "sliding band 3e-3 -> 3e-4 m/s"),
    ("slide-band-3e-2", "sliding band 3e-3 -> 3e-2 m/s"),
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
pub fn in_family(end: &str, family: &str) -> bool {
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
#[cfg(test)]
mod tests {
    use super::*;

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
}
