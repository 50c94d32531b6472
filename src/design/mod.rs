//! Design studies from files: `catcher optimise` (one objective, any optimiser, with a dense
//! sweep for comparison) and `catcher pareto` (multi-objective trade studies).
//!
//! Every run leaves what reproduces it in its output folder: the resolved study, the
//! history (JSON for resume, CSV for people), the evaluation cache.

pub mod history;
pub mod optimise;
pub mod pareto;
