//! Why a verdict cannot be given.

use thiserror::Error;

/// A verdict that cannot be computed from what the earlier stages gave.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum VerdictError {
    /// An option out of its range; names the option (as the CLI flag), the
    /// value and what is allowed.
    #[error("{name} = {value}: allowed: {allowed}")]
    BadOption {
        /// Option name, as the CLI flag.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What is allowed.
        allowed: String,
    },
    /// The build has no pitch push-rod linkage to map the gait's joint
    /// torques to the servo (checks not run).
    #[error("no pitch linkage map: the design checks must run before the verdict")]
    NoLinkage,
}
