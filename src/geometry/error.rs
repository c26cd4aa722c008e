//! Errors of the geometry kernel.

use thiserror::Error;

/// What can go wrong building a solid.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum GeometryError {
    /// A primitive was asked for with a non-positive or non-finite size.
    #[error("{what} must be a positive finite size, got {value} mm")]
    BadDimension {
        /// Which dimension.
        what: &'static str,
        /// The value given, in millimetres.
        value: f64,
    },
    /// The boolean kernel rejected an operand or produced no solid.
    #[error("boolean {op} failed: {reason}")]
    Boolean {
        /// union, difference or intersection.
        op: &'static str,
        /// The kernel's own message.
        reason: String,
    },
    /// A solid that should be closed and outward-oriented is not.
    #[error("solid '{name}' is not watertight: {detail}")]
    NotWatertight {
        /// The solid's name.
        name: String,
        /// Which property failed.
        detail: String,
    },
}
