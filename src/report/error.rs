//! Errors of the report stage.

use thiserror::Error;

/// Why the report could not be written.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ReportError {
    /// The PDF library could not save the document.
    #[error("report: the PDF could not be saved: {reason}")]
    Save {
        /// The library's message.
        reason: String,
    },
}
