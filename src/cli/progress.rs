//! The progress bars of the commands: on a terminal (and without `--json`), a bar on
//! stderr ([`terminal_bar`]); for `optimise`, `pareto` and `calibrate` one counting
//! evaluations, told of each by the run's progress callback ([`Bar`]).

use std::io::IsTerminal;

use indicatif::{ProgressBar, ProgressStyle};

/// A bar of `len` steps drawn with the indicatif `template` on stderr when it is a terminal
/// and `json` is off; otherwise none.
pub fn terminal_bar(len: u64, template: &str, json: bool) -> Option<ProgressBar> {
    (!json && std::io::stderr().is_terminal()).then(|| {
        let b = ProgressBar::new(len);
        b.set_style(ProgressStyle::with_template(template).unwrap());
        b
    })
}

/// A progress callback for a run of `len` evaluations (`what`: "designs" or "evaluations"),
/// or none; the bar is cleared when the value is dropped after the run.
pub struct Bar(Option<ProgressBar>);

impl Bar {
    /// A bar on stderr when it is a terminal and `json` is off.
    pub fn new(len: usize, what: &str, json: bool) -> Bar {
        let template =
            format!("{{bar:40}} {{pos}}/{{len}} {what}, {{elapsed}} elapsed, ETA {{eta}}");
        Bar(terminal_bar(len as u64, &template, json))
    }

    /// The callback the library's run takes (`None` without a bar).
    pub fn callback(&self) -> Option<Box<dyn Fn(usize) + Send>> {
        self.0.clone().map(|b| {
            Box::new(move |n: usize| b.set_position(n as u64)) as Box<dyn Fn(usize) + Send>
        })
    }

    /// Clear the bar (the run has ended).
    pub fn finish(&self) {
        if let Some(b) = &self.0 {
            b.finish_and_clear();
        }
    }
}
