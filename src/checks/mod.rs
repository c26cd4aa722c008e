//! Stage: checks (being written).
