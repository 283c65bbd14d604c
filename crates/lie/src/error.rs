//! The crate's error type.

use thiserror::Error;

/// Everything that can go wrong in the `lie` crate.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum LieError {
    // --- free Lie algebra (hall, tensor) ---
    /// A Hall basis or tensor algebra was asked for with an unusable size.
    #[error("invalid algebra size: {what} (expected {expected})")]
    InvalidSize {
        /// What was wrong.
        what: String,
        /// What was expected.
        expected: String,
    },

    // --- vector fields (expr, field, system, distribution) ---
    /// A system description could not be parsed or is inconsistent.
    #[error("system definition: {0}")]
    System(String),
}
