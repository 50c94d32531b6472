//! The machine description (to be written).
