//! The optimiser benchmark behind `catcher benchmark optimisers`: test problems with known
//! optima or fronts, the peer tools' published figures, and the runners. The optimisers and
//! their benchmark budgets come from [`crate::optim::catalogue`]; nothing here is used by an
//! optimiser (the optimisers' unit tests use [`problems`] and its test kit).
//!
//! * [`problems`]: single-objective test problems (Branin, Hartmann-6, Gramacy, ...).
//! * [`mo_problems`]: multi-objective test problems with known fronts (ZDT1-3, BNH).
//! * [`peers`]: the peer tools' figures of `shared/peers.md`.
//! * [`single`]: the single-objective runner and table.
//! * [`multi`]: the multi-objective runner and table (hypervolume ratios).

pub mod mo_problems;
pub mod multi;
pub mod peers;
pub mod problems;
pub mod single;
