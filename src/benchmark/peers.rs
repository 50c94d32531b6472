//! The peer tools' published figures (`shared/peers.md`, seeds 1-5, medians) that the
//! benchmark tables stand beside ours: evaluations to the target on the single-objective
//! problems, hypervolume ratios on the multi-objective ones. The optimisers name the peer
//! they are compared with in [`crate::optim::catalogue`].

use serde::Serialize;

/// A measured peer result from `shared/peers.md`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PeerResult {
    /// Problem name, as [`Problem::name`](crate::optim::Problem::name) gives it.
    pub problem: &'static str,
    /// The peer method.
    pub method: &'static str,
    /// Median evaluations to the target (`None`: not reached by a majority).
    pub median_evals: Option<f64>,
    /// What the table says, verbatim in short.
    pub note: &'static str,
}

/// The single-objective peer numbers of `shared/peers.md` (seeds 1-5, medians).
pub fn peers() -> Vec<PeerResult> {
    type PerProblem = [(Option<f64>, &'static str); 3];
    let rows: [(&str, PerProblem); 9] = [
        (
            "egobox Egor",
            [(Some(25.0), "25"), (None, "not reached (2/5)"), (Some(20.0), "20 (4/5)")],
        ),
        (
            "egobox Egor + TREGO",
            [(Some(15.0), "15"), (None, "not reached (1/5)"), (Some(17.0), "17")],
        ),
        ("scipy Nelder-Mead", [(Some(39.0), "39"), (Some(274.0), "274"), (Some(48.0), "48")]),
        (
            "scipy differential evolution",
            [(Some(350.0), "350"), (None, "not reached in 2000 (2/5)"), (Some(485.0), "485")],
        ),
        (
            "optuna TPE",
            [(Some(291.0), "291 (4/5)"), (None, "not reached (0/5)"), (Some(1491.0), "1491 (4/5)")],
        ),
        ("pycma CMA-ES", [(Some(150.0), "150"), (Some(353.0), "353 (4/5)"), (None, "1 of 5")]),
        ("nlopt BOBYQA", [(Some(20.0), "20"), (Some(58.0), "58"), (None, "-")]),
        ("nlopt COBYLA", [(Some(30.0), "30"), (Some(49.0), "49"), (None, "stuck at 0.75")]),
        (
            "random search",
            [(None, "not reached in 2000"), (None, "not reached"), (None, "not reached")],
        ),
    ];
    let problems = ["branin", "hartmann6", "gramacy"];
    rows.iter()
        .flat_map(|(m, vals)| {
            problems.iter().zip(vals).map(move |(p, (v, note))| PeerResult {
                problem: p,
                method: m,
                median_evals: *v,
                note,
            })
        })
        .collect()
}

/// The multi-objective peer figures of `shared/peers.md`: `(problem, peer, budget, median
/// hypervolume ratio)`. pymoo's NSGA-II figures are of its final population.
pub const MO_PEERS: [(&str, &str, usize, f64); 14] = [
    ("ZDT1-30d", "pymoo NSGA-II (pop 100)", 1000, 0.000),
    ("ZDT1-30d", "pymoo NSGA-II (pop 100)", 10_000, 0.969),
    ("ZDT2-30d", "pymoo NSGA-II (pop 100)", 1000, 0.000),
    ("ZDT2-30d", "pymoo NSGA-II (pop 100)", 10_000, 0.910),
    ("ZDT3-30d", "pymoo NSGA-II (pop 100)", 1000, 0.041),
    ("ZDT3-30d", "pymoo NSGA-II (pop 100)", 10_000, 0.976),
    ("BNH", "pymoo NSGA-II (pop 100)", 500, 0.991),
    ("BNH", "pymoo NSGA-II (pop 100)", 2000, 0.995),
    ("ZDT1-6d", "egobox ParEGO", 100, 0.953),
    ("ZDT1-6d", "egobox ParEGO", 200, 0.961),
    ("ZDT1-6d", "NSGA-II pop 20", 100, 0.000),
    ("ZDT1-6d", "NSGA-II pop 20", 200, 0.159),
    ("ZDT1-6d", "random sampling", 100, 0.000),
    ("ZDT1-6d", "random sampling", 200, 0.000),
];

/// The peer's median hypervolume ratio on `problem` at `budget`, if `shared/peers.md`
/// gives one.
pub fn mo_peer(problem: &str, peer: &str, budget: usize) -> Option<f64> {
    MO_PEERS.iter().find(|(p, m, b, _)| *p == problem && *m == peer && *b == budget).map(|r| r.3)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn peer_tables() {
        let p = peers();
        assert_eq!(p.len(), 27);
        let nm = p.iter().find(|p| p.method == "scipy Nelder-Mead" && p.problem == "hartmann6");
        assert_eq!(nm.unwrap().median_evals, Some(274.0));
        assert_eq!(mo_peer("ZDT3-30d", "pymoo NSGA-II (pop 100)", 1000), Some(0.041));
        assert_eq!(mo_peer("ZDT1-6d", "egobox ParEGO", 200), Some(0.961));
        assert_eq!(mo_peer("ZDT1-6d", "pymoo NSGA-II (pop 100)", 200), None);
        assert_eq!(mo_peer("BNH", "egobox ParEGO", 500), None);
    }
}
