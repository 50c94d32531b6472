//! The population section of an optimisation report (a sampled objective): the statistics
//! at the optimum with their errors, the `[population]` recheck on fresh samples (a table,
//! `ecdf.svg`) and the Sobol indices at the optimum.

use std::fmt::Write as _;
use std::io;
use std::path::Path;

use super::plot::{write_figure, Panel, Series};
use crate::design::optimise::{OptimiseOutcome, OptimiseStudy};

fn fmt_interval(i: (f64, f64)) -> String {
    format!("[{:.4}, {:.4}]", i.0, i.1)
}

/// Append the section to `md` and write `ecdf.svg` into `out` (nothing for an objective
/// without `[uncertainty]`).
pub fn section(
    md: &mut String,
    study: &OptimiseStudy,
    o: &OptimiseOutcome,
    out: &Path,
) -> io::Result<()> {
    let p = &study.problem;
    let Some(sm) = p.sampled() else { return Ok(()) };
    let u = &sm.uncertainty;
    let _ = writeln!(md, "\n## The population of drops\n");
    let _ = writeln!(
        md,
        "Every design ran on the same {} samples ({} sampling, seed {}; common random numbers) of these uncertain inputs:\n",
        u.samples,
        u.sampling.name(),
        u.seed
    );
    let _ = writeln!(md, "| input | distribution |\n|---|---|");
    for i in &u.inputs {
        let _ = writeln!(md, "| `{}` | `{}` |", i.name, i.text);
    }
    for (k, a) in &u.assignments {
        if let crate::uncertainty::Assignment::Offset(i, c) = a {
            let _ = writeln!(md, "| `{k}` | `{}` {c:+} |", u.inputs[*i].name);
        }
    }
    for &(a, b, rho) in &u.correlations {
        let _ = writeln!(
            md,
            "\nCorrelated (normal scores): `{}` and `{}`, rho = {rho}.",
            u.inputs[a].name, u.inputs[b].name
        );
    }
    // The optimum on the optimiser's own samples.
    if let Some(b) = o.run.best_record().filter(|b| b.feasible) {
        if let Ok(e) = &b.result {
            let _ = writeln!(md, "\nAt the optimum, on those samples ({} failed), each statistic with its standard error and {:.0} % interval:\n", e.outputs.get("samples_failed").copied().unwrap_or(0.0), 100.0 * u.confidence);
            let _ = writeln!(md, "| statistic | value | std error | interval |\n|---|---|---|---|");
            let stats = p
                .spec
                .objectives
                .iter()
                .zip(&sm.objectives)
                .map(|(g, (t, _))| (&g.output, t, String::new()))
                .chain(
                    p.spec
                        .constraints
                        .iter()
                        .zip(&sm.constraints)
                        .map(|(c, (t, _))| (&c.output, t, format!(" ({} {})", c.op, c.value))),
                );
            for (out_name, t, bound) in stats {
                let l = crate::objective::sampled::statistic_label(out_name, t);
                let g = |s: &str| e.outputs.get(&format!("{l}{s}")).copied().unwrap_or(f64::NAN);
                let _ = writeln!(
                    md,
                    "| `{l}`{bound} | {:.4} | {:.4} | {} |",
                    g(""),
                    g(".std_error"),
                    fmt_interval((g(".lo"), g(".hi")))
                );
            }
        }
    }
    let Some(pop) = &o.population else { return Ok(()) };
    let _ = writeln!(
        md,
        "\n### On fresh samples\n\nThe designs re-evaluated on {} fresh samples (seed {}, never seen by the optimiser; {} new simulations). Intervals at {:.0} % (bootstrap; Clopper-Pearson for a probability); a constraint *holds at confidence* when its whole interval is on the feasible side:\n",
        pop.samples,
        pop.seed,
        pop.simulations,
        100.0 * u.confidence
    );
    let mut head = String::from("| design | x | failed |");
    let mut rule = String::from("|---|---|---|");
    for (g, (t, _)) in p.spec.objectives.iter().zip(&sm.objectives) {
        head.push_str(&format!(" `{}` {t} (interval) |", g.output));
        rule.push_str("---|");
    }
    for (c, (t, _)) in p.spec.constraints.iter().zip(&sm.constraints) {
        head.push_str(&format!(
            " `{}` {} {} (interval) |",
            crate::objective::sampled::statistic_label(&c.output, t),
            c.op,
            c.value
        ));
        rule.push_str("---|");
    }
    let _ = writeln!(md, "{head}\n{rule}");
    for (name, x, r) in &pop.designs {
        let xs = p
            .variables
            .iter()
            .zip(x)
            .map(|(v, x)| format!("{} {:.4} {}", v.name, x * v.display_factor, v.display_unit))
            .collect::<Vec<_>>()
            .join(", ");
        let mut row = format!("| {name} | {xs} | {} |", r.failed);
        if let Err(e) = &r.evaluation {
            let _ = writeln!(md, "{row} failed: {e} |");
            continue;
        }
        for s in &r.objectives {
            row.push_str(&format!(
                " **{:.1}** {} |",
                s.estimate.value,
                fmt_interval(s.estimate.interval)
            ));
        }
        for s in &r.constraints {
            let point = s.bound.as_ref().is_some_and(|(op, l)| {
                if op == "<=" {
                    s.estimate.value <= *l
                } else {
                    s.estimate.value >= *l
                }
            });
            row.push_str(&format!(
                " {:.4} {}: {} |",
                s.estimate.value,
                fmt_interval(s.estimate.interval),
                match (point, s.holds()) {
                    (_, Some(true)) => "holds at confidence",
                    (true, _) => "holds at the estimate only",
                    _ => "violated",
                }
            ));
        }
        let _ = writeln!(md, "{row}");
    }
    // The optimum against each other design: the first objective's statistic.
    if let Some((_, _, best)) = pop.designs.first().filter(|d| d.0 == "robust optimum") {
        if let Some(b) = best.objectives.first() {
            let g = &p.spec.objectives[0];
            let mut lines = Vec::new();
            for (name, _, r) in pop.designs.iter().skip(1) {
                if let Some(s) = r.objectives.first() {
                    let d = 100.0 * (b.estimate.value - s.estimate.value)
                        / s.estimate.value.abs().max(1e-300);
                    lines.push(format!("{d:+.1} % against the {name} ({:.1})", s.estimate.value));
                }
            }
            let holds = best.constraints.iter().all(|c| c.holds() == Some(true));
            let _ = writeln!(
                md,
                "\nThe robust optimum's `{}` {} on the fresh samples: {:.1}{}; its constraints {} at confidence.",
                g.output,
                b.statistic,
                b.estimate.value,
                if lines.is_empty() { String::new() } else { format!(", {}", lines.join(", ")) },
                if holds { "all hold" } else { "do not all hold" }
            );
        }
    }
    // ECDF of the first objective's output.
    let g = &p.spec.objectives[0].output;
    let mut panel = Panel::new(
        format!("ECDF of {g} on the {} fresh samples", pop.samples),
        super::format::with_unit(g),
        "fraction of drops <= value",
    );
    for (name, _, r) in &pop.designs {
        let mut v: Vec<f64> = r.values(g).into_iter().filter(|v| v.is_finite()).collect();
        v.sort_by(f64::total_cmp);
        let n = v.len() as f64;
        let mut pts = Vec::with_capacity(2 * v.len());
        for (i, x) in v.iter().enumerate() {
            pts.push((*x, i as f64 / n));
            pts.push((*x, (i + 1) as f64 / n));
        }
        panel = panel.with(Series::line(name.clone(), pts));
    }
    write_figure(&out.join("ecdf.svg"), "Population of drops", &[panel], 1)?;
    let _ = writeln!(
        md,
        "\n`ecdf.svg`: the empirical CDF of `{g}` of each design over the fresh samples."
    );
    if let Some((output, names, n, s)) = &pop.sobol {
        let _ =
            writeln!(md, "\n### Which uncertain input drives `{output}` at the robust optimum\n");
        match s {
            Ok(s) => {
                let _ = writeln!(
                    md,
                    "Sobol indices from a Saltelli design (base size {n}, {} drops, {} complete rows; first order: Saltelli 2010, total: Jansen 1999; standard errors by bootstrap over the rows). The variance of `{output}` over the samples is {:.4e}.\n",
                    n * (names.len() + 2),
                    s.rows,
                    s.variance
                );
                let _ = writeln!(md, "| input | first order S_i | total ST_i |\n|---|---|---|");
                for (i, name) in names.iter().enumerate() {
                    let _ = writeln!(
                        md,
                        "| `{name}` | {:.3} +- {:.3} | {:.3} +- {:.3} |",
                        s.first[i].value,
                        s.first[i].std_error,
                        s.total[i].value,
                        s.total[i].std_error
                    );
                }
            }
            Err(e) => {
                let _ = writeln!(md, "No indices: {e}.");
            }
        }
    }
    Ok(())
}
