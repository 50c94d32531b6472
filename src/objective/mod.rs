//! objective (to be written).
