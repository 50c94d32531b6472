//! The paper report's comparison of two machines: the reference machine (the paper's printed
//! values plus assumed ones) and the calibrated one (`studies/reference-machine-calibrated.toml`,
//! fitted to Cases I and III; Case II is the calibration's holdout), each run on the 19 cases
//! of the paper study: how many cells come within 30 % of the paper, the median |ln ratio|,
//! and the paper's trends for each.

use std::fmt::Write as _;
use std::path::Path;

use super::tables::{agreement, Agreement, Lookup, CASE_I, CASE_II, CASE_III, TABLES};
use super::trends::{trends, verdict};
use crate::drop::PI_NAMES;
use crate::study::StudyTable;

/// The command that writes the calibrated machine's run of the paper study.
pub const CALIBRATED_RUN: &str = "cargo run --release -- study studies/paper.toml --machine \
     studies/reference-machine-calibrated.toml --out reports/paper-calibrated";

/// One machine's run of the paper study, as the section reads it.
pub struct MachineRun<'a> {
    /// How the report names it.
    pub label: &'a str,
    /// Its `indices.csv`.
    pub table: &'a StudyTable,
}

impl MachineRun<'_> {
    fn pi(&self, c: &str, pi: usize) -> Option<f64> {
        self.table.value(c, PI_NAMES[pi - 1])
    }
}

/// `n of m (p %)`, the share to one decimal: the thresholds (96 %, 92 %) sit between
/// whole percents, and 33 of 36 (91.7 %) must not print as 92 %.
fn share(a: &Agreement) -> String {
    let pct = 100.0 * a.within_30_percent as f64 / a.cells.max(1) as f64;
    format!("{} of {} ({pct:.1} %)", a.within_30_percent, a.cells)
}

/// The section "The reference and the calibrated machine": the agreement with Tables 4-6 per
/// machine (all cells, the fitted Cases I and III, the holdout Case II) and the trends table
/// with a column per machine. `calibrated_dir` is named in the text.
pub fn section(md: &mut String, machines: &[MachineRun], calibrated_dir: &Path) {
    let _ = writeln!(md, "## The reference and the calibrated machine\n");
    let _ = writeln!(
        md,
        "The same 19 cases on the calibrated machine (`studies/reference-machine-calibrated.toml`, \
         from `reports/paper-calibration/`: fitted to Cases I and III, Case II is its holdout), \
         read from `{}/indices.csv` (written by `{CALIBRATED_RUN}`). Cells: PIs 1-3, 5-12 and \
         15 of Tables 4-6 (PI 4 is the weight times the time, PIs 13/14 one sample of an \
         oscillating whirl rate); a cell is within 30 % when |ours - paper| <= 0.3 |paper|.\n",
        calibrated_dir.display()
    );
    let all: Vec<&str> = TABLES.iter().flat_map(|t| t.cases.iter().copied()).collect();
    let fit: Vec<&str> = CASE_I.iter().chain(&CASE_III).copied().collect();
    let groups: [(&str, &[&str]); 3] =
        [("Tables 4-6", &all), ("Cases I and III (fitted)", &fit), ("Case II (holdout)", &CASE_II)];
    let _ = write!(md, "| cells |");
    for m in machines {
        let _ = write!(md, " {} within 30 % | median abs ln ratio |", m.label);
    }
    let _ = write!(md, "\n|---|");
    for _ in machines {
        let _ = write!(md, "---:|---:|");
    }
    let _ = writeln!(md);
    for (name, cases) in groups {
        let _ = write!(md, "| {name} |");
        for m in machines {
            let a = agreement(&|c: &str, pi: usize| m.pi(c, pi), cases);
            let _ = write!(md, " {} | {:.3} |", share(&a), a.median_abs_log_ratio);
        }
        let _ = writeln!(md);
    }
    let _ = writeln!(
        md,
        "\nThe paper's trends on each machine (the checks of the trends table below):\n"
    );
    let each: Vec<_> = machines
        .iter()
        .map(|m| {
            let pi = |c: &str, p: usize| m.pi(c, p);
            let bw = |c: &str, _: usize| m.table.value(c, "backward_whirl_rpm");
            trends(&pi as &Lookup, &bw)
        })
        .collect();
    let _ = write!(md, "| | trend | paper |");
    for m in machines {
        let _ = write!(md, " {} |", m.label);
    }
    let last = machines.last().map_or("", |m| m.label);
    let _ = write!(md, " numbers ({last}) |\n|---|---|---|");
    for _ in machines {
        let _ = write!(md, "---|");
    }
    let _ = writeln!(md, "---|");
    let Some(first) = each.first() else { return };
    for (i, t) in first.iter().enumerate() {
        let _ = write!(md, "| {} | {} | {} |", i + 1, t.claim, verdict(t.paper));
        for e in &each {
            let _ = write!(md, " **{}** |", verdict(e[i].ours));
        }
        let _ = writeln!(md, " {} |", each.last().map_or("", |e| e[i].detail.as_str()));
    }
    let _ = writeln!(md);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::paper::{paper_value, TABLE3};

    /// A fake `indices.csv`: the 19 cases with every PI the paper's value times `factor(case)`
    /// (Case IV without a published value gets I-2's).
    fn fake(dir: &Path, factor: impl Fn(&str) -> f64) -> StudyTable {
        let mut csv = format!("case,status,backward_whirl_rpm,{}\n", PI_NAMES.join(","));
        for c in TABLE3 {
            let v: Vec<String> = (1..=15)
                .map(|pi| {
                    let p = paper_value(c.name, pi).or(paper_value("I-2", pi)).unwrap();
                    format!("{}", p * factor(c.name))
                })
                .collect();
            let _ = writeln!(csv, "{},ok,0,{}", c.name, v.join(","));
        }
        std::fs::create_dir_all(dir).unwrap();
        let path = dir.join("indices.csv");
        std::fs::write(&path, csv).unwrap();
        StudyTable::read(&path).unwrap()
    }

    #[test]
    fn both_machines_side_by_side_from_two_fake_studies() {
        let root = std::env::temp_dir().join(format!("catcher-machines-{}", std::process::id()));
        // Reference: Case II twice the paper (outside), the rest 1.2 x (inside); calibrated:
        // the paper's own numbers.
        let reference = fake(&root.join("ref"), |c| if c.starts_with("II-") { 2.0 } else { 1.2 });
        let calibrated = fake(&root.join("cal"), |_| 1.0);
        let mut md = String::new();
        let runs = [
            MachineRun { label: "reference", table: &reference },
            MachineRun { label: "calibrated", table: &calibrated },
        ];
        section(&mut md, &runs, &root.join("cal"));
        std::fs::remove_dir_all(&root).ok();
        let row = |name: &str| md.lines().find(|l| l.starts_with(&format!("| {name} |"))).unwrap();
        let ln12 = format!("{:.3}", 1.2f64.ln());
        assert_eq!(
            row("Tables 4-6"),
            format!("| Tables 4-6 | 144 of 180 (80.0 %) | {ln12} | 180 of 180 (100.0 %) | 0.000 |")
        );
        assert!(row("Cases I and III (fitted)").contains("144 of 144 (100.0 %)"), "{md}");
        assert_eq!(
            row("Case II (holdout)"),
            format!(
                "| Case II (holdout) | 0 of 36 (0.0 %) | {:.3} | 36 of 36 (100.0 %) | 0.000 |",
                2f64.ln()
            )
        );
        // On the paper's own numbers the calibrated column repeats the paper's verdicts (Case
        // IV's unpublished IV-3/IV-4 aside: the side-load trends 10-11 compare more pairs).
        let trend_rows: Vec<&str> = md.lines().filter(|l| l.contains(" | **")).collect();
        assert_eq!(trend_rows.len(), 11, "{md}");
        for r in &trend_rows[..9] {
            let cols: Vec<&str> = r.split(" | ").collect();
            assert_eq!(cols[4], format!("**{}**", cols[2]), "{r}");
        }
    }
}
