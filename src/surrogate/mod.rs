//! surrogate (to be written).
