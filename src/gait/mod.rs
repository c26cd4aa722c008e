//! Stage: gait (being written).
