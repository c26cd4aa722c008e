//! Design inputs: built-in defaults, a TOML design file and command-line
//! overrides, resolved against the catalog into one validated
//! [`ResolvedDesign`] before any geometry is built.
//!
//! # Purpose and design
//! Two stages, as in ripgrep: [`DesignInput`] is raw (every field optional,
//! as written in a file or given as a flag); [`resolve`] layers defaults,
//! file and flags, looks up the catalog and checks every value, returning
//! the first problem as a [`DesignError`] that names the field, the value
//! and what is allowed.

mod error;
mod input;
mod resolve;

pub use error::DesignError;
pub use input::{DesignInput, REFERENCE};
pub use resolve::{resolve, HardwareUse, ResolvedDesign, MODULE_HARDWARE};
