//! Errors of the gait stage: bad parameters and bad controls.

use thiserror::Error;

/// A bad gait input: names the field, the value and what is allowed.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum GaitError {
    /// A parameter outside what is allowed.
    #[error("{field} = {value}: {allowed}")]
    BadValue {
        /// The parameter (flag or feed key).
        field: String,
        /// The value given.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// A controls document that does not fit the gait.
    #[error("controls {location}: {reason}")]
    Controls {
        /// Where in the document (e.g. `steps[0].controls[1][0]`).
        location: String,
        /// What is wrong and what is allowed, one line.
        reason: String,
    },
}

impl GaitError {
    /// A [`GaitError::BadValue`].
    pub fn bad(field: &str, value: impl ToString, allowed: &str) -> Self {
        GaitError::BadValue {
            field: field.to_string(),
            value: value.to_string(),
            allowed: allowed.to_string(),
        }
    }
}
