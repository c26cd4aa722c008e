//! Errors of the check stage. A failed check is not an error; these are the
//! cases where a check cannot be computed at all.

use thiserror::Error;

/// Why the checks could not run.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum CheckError {
    /// A check option is out of range.
    #[error("{name} = {value}: allowed: {allowed}")]
    BadOption {
        /// Option name (the JSON / flag name).
        name: &'static str,
        /// The value given.
        value: f64,
        /// What is allowed.
        allowed: String,
    },
    /// A mesh could not be turned into a collision shape.
    #[error("mesh '{body}' cannot be used for collision queries: {reason}")]
    BadMesh {
        /// The body's name.
        body: String,
        /// Why.
        reason: String,
    },
    /// The collision library does not support a pair of shapes.
    #[error("collision query between '{a}' and '{b}' is not supported")]
    UnsupportedQuery {
        /// First body.
        a: String,
        /// Second body.
        b: String,
    },
}
