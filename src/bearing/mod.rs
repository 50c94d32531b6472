//! bearing (to be written).
