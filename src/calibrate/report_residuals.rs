//! The report's section on the rows with a linear residual (CSV `residual = linear`): which
//! cells, their scale, and their residual at the start and at the optimum. Empty when every
//! row has the default log residual, so such a report reads as before.

use std::fmt::Write;

use super::report::get;
use super::residual::Residual;
use super::{Calibration, Outcome};

/// The section (markdown, starting with a blank line), or "" when no row is linear.
pub fn residuals_section(cal: &Calibration, o: &Outcome) -> String {
    let rows: Vec<_> = cal
        .measurements
        .iter()
        .filter_map(|m| match m.residual {
            Residual::Linear { scale } => Some((m, scale)),
            Residual::Log => None,
        })
        .collect();
    if rows.is_empty() {
        return String::new();
    }
    let mut s = String::new();
    let _ = writeln!(
        s,
        "\n## Linear residuals\n\n{} rows (of outputs that can reach zero or change sign) enter the loss as \
         weight x ((simulated - measured) / scale)^2 in place of the log ratio: smooth through zero, where the \
         log ratio sits on its floor ln({}). Within 30 % and the median |ln ratio| count them like every other cell.\n",
        rows.len(),
        super::RATIO_FLOOR
    );
    let _ = writeln!(
        s,
        "| case | set | output | weight | scale | measured | initial | residual | fitted | residual |\n|---|---|---|---:|---:|---:|---:|---:|---:|---:|"
    );
    for (m, scale) in rows {
        let (a, b) = (
            get(&o.initial_outputs, &m.case, &m.output),
            get(&o.fitted_outputs, &m.case, &m.output),
        );
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {:.4} | {:.4} | {:+.3} | {:.4} | {:+.3} |",
            m.case,
            if m.holdout { "holdout" } else { "fit" },
            m.output,
            m.weight,
            scale,
            m.value,
            a,
            m.residual.of(a, m.value),
            b,
            m.residual.of(b, m.value)
        );
    }
    s.push('\n');
    s
}
