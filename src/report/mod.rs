//! report (to be written).

/// CSV and SVG plot of the `catcher bearing` table.
pub mod bearing;
