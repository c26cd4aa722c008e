//! Errors of the molds stage.

use crate::geometry::GeometryError;
use thiserror::Error;

/// Why the molds could not be built.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum MoldError {
    /// A mold option or design parameter is out of range: names the field,
    /// the value and what is allowed.
    #[error("{field} = {value}: {allowed}")]
    BadOption {
        /// The option (flag or design-file key).
        field: &'static str,
        /// The value given.
        value: f64,
        /// What is allowed.
        allowed: String,
    },
    /// The geometry kernel failed on a piece.
    #[error("mold '{mold}': {source}")]
    Geometry {
        /// The mold.
        mold: String,
        /// The kernel's error.
        source: GeometryError,
    },
    /// The parts ask for tooling this stage cannot build (e.g. a pull
    /// direction that is not +z).
    #[error("mold '{mold}': {reason}")]
    Unsupported {
        /// The mold.
        mold: String,
        /// Why.
        reason: String,
    },
}
