//! Stage: mass (being written).
