//! Errors of the cost stage: bad rates and quantities, named for the user.

use crate::catalog::one_line;
use thiserror::Error;

/// Why the cost could not be computed.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum CostError {
    /// A catalog rate that the cost model does not know.
    #[error("rate '{}': unknown rate; known: {known}", one_line(name))]
    UnknownRate {
        /// The rate's name as given.
        name: String,
        /// Comma-separated known rate names.
        known: String,
    },
    /// A rate the cost model needs is not in the catalog.
    #[error("rate '{name}': missing from the catalog; give it as a [[rate]] entry")]
    MissingRate {
        /// The rate's name.
        name: &'static str,
    },
    /// A rate outside its allowed range.
    #[error("rate '{name}' = {value}: allowed: {allowed}")]
    BadRate {
        /// The rate's name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What is allowed.
        allowed: &'static str,
    },
    /// A production quantity of zero.
    #[error("quantity = {value}: allowed: a whole number of modules, at least 1")]
    BadQuantity {
        /// The quantity given.
        value: u64,
    },
}
