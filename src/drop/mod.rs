//! drop (to be written).
