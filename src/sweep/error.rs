//! Errors of the sweep stage: a bad grid, shard or merge input. A design
//! that fails inside the grid is not an error but a row with its reason.

use crate::catalog::one_line;
use thiserror::Error;

/// Bad sweep input; each names the field, the value and what is allowed.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SweepError {
    /// A parameter outside what is allowed.
    #[error("{} = {}: {allowed}", one_line(field), one_line(value))]
    BadValue {
        /// The flag or grid-file key.
        field: String,
        /// The value given.
        value: String,
        /// What is allowed.
        allowed: String,
    },
}

impl SweepError {
    /// A [`SweepError::BadValue`].
    pub fn bad(field: &str, value: impl ToString, allowed: &str) -> Self {
        SweepError::BadValue {
            field: field.to_string(),
            value: value.to_string(),
            allowed: allowed.to_string(),
        }
    }
}
