//! Stage: export (being written).
