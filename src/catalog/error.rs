//! Errors of catalog loading and look-up.

use thiserror::Error;

/// A catalog problem, phrased for the user.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum CatalogError {
    /// A catalog file could not be read.
    #[error("catalog: cannot read '{path}': {reason}")]
    Read {
        /// The file.
        path: String,
        /// The operating system's message.
        reason: String,
    },
    /// A catalog file is not valid TOML or does not match the schema.
    #[error("catalog: '{path}' is malformed: {reason}")]
    Malformed {
        /// The file (or `built-in`).
        path: String,
        /// The parser's message, one line.
        reason: String,
    },
    /// An entry has a bad value.
    #[error("catalog: {kind} '{name}': field '{field}' = {value}: {allowed}")]
    BadValue {
        /// servo, battery, …
        kind: &'static str,
        /// Entry name.
        name: String,
        /// Field name.
        field: String,
        /// The value as written.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// No entry of that name.
    #[error("{field}: unknown {kind} '{name}'; known: {known}")]
    Unknown {
        /// The design field that named it (e.g. `servo`).
        field: &'static str,
        /// servo, battery, …
        kind: &'static str,
        /// The name asked for.
        name: String,
        /// Comma-separated known names.
        known: String,
    },
}
