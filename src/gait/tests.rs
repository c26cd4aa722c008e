//! Tests of the gait model across files.
