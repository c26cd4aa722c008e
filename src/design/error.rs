//! The error of design resolution.

use crate::catalog::one_line;
use thiserror::Error;

/// A bad design input: names the field, the value and what is allowed.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum DesignError {
    /// A value outside what is allowed.
    #[error("{} = {}: {allowed}", one_line(field), one_line(value))]
    BadValue {
        /// The design field (flag or design-file key).
        field: String,
        /// The value given.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// The design file could not be read or parsed.
    #[error("design file '{}': {}", one_line(path), one_line(reason))]
    File {
        /// The file.
        path: String,
        /// What went wrong, one line.
        reason: String,
    },
    /// A catalog look-up or catalog file failed.
    #[error(transparent)]
    Catalog(#[from] crate::catalog::CatalogError),
}

impl DesignError {
    /// Shorthand for [`DesignError::BadValue`].
    pub fn bad(field: &str, value: impl ToString, allowed: impl ToString) -> Self {
        DesignError::BadValue {
            field: field.to_string(),
            value: value.to_string(),
            allowed: allowed.to_string(),
        }
    }
}
