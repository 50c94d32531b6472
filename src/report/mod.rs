//! Reports: CSV files, SVG plots (plotters' SVG backend) and markdown.

pub mod drop;
pub mod paper;
pub mod plot;
