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
    /// A bracket label could not be parsed.
    #[error("cannot parse bracket {text:?}: {reason} (expected labels like [g1,[g1,g2]])")]
    Parse {
        /// The text given.
        text: String,
        /// What was wrong.
        reason: String,
    },
    /// Two algebra objects of different shapes were combined.
    #[error("shape mismatch: {what} (expected {expected})")]
    ShapeMismatch {
        /// What came.
        what: String,
        /// What was expected.
        expected: String,
    },
    /// A vector argument had the wrong length.
    #[error("{what}: got length {got}, expected {expected}")]
    LengthMismatch {
        /// Which argument.
        what: String,
        /// Its length.
        got: usize,
        /// The length expected.
        expected: usize,
    },
    /// A tensor that should be a Lie polynomial is not one.
    #[error("not a Lie element: {what} (residual {residual:e} after projecting onto the basis)")]
    NotLieElement {
        /// What was wrong.
        what: String,
        /// The size of the part outside the Lie algebra.
        residual: f64,
    },
    /// The logarithm of a tensor whose constant term is not positive was asked for.
    #[error("logarithm undefined: constant term {constant} (expected a positive constant term)")]
    LogUndefined {
        /// The constant term found.
        constant: f64,
    },
    /// A non-finite number (NaN or infinity) was given or produced.
    #[error("non-finite value in {what}")]
    NonFinite {
        /// Where.
        what: String,
    },
    /// An internal consistency check failed (a bug, please report).
    #[error("internal error in the free Lie algebra: {what}")]
    Internal {
        /// What failed.
        what: String,
    },

    // --- vector fields (expr, field, system, distribution) ---
    /// A system description could not be parsed or is inconsistent.
    #[error("system definition: {0}")]
    System(String),
    /// A system file or expression did not parse; `location` names where (file:line:column,
    /// field and component).
    #[error("{location}: {message}")]
    SystemParse {
        /// Where: `file:line:column (field g1, component 3)` or similar.
        location: String,
        /// What was wrong and what was expected.
        message: String,
    },
    /// Sizes disagree (a point of the wrong dimension, fields on different spaces).
    #[error("{what}: expected dimension {expected}, found {found}")]
    Dimension {
        /// What was being done.
        what: String,
        /// The dimension expected.
        expected: usize,
        /// The dimension found.
        found: usize,
    },
    /// A field is unusable (non-finite constant, …).
    #[error("field {field}: {message}")]
    InvalidField {
        /// Which field.
        field: String,
        /// What was wrong.
        message: String,
    },
    /// No built-in system has this name and no file exists at this path.
    #[error("unknown system '{name}' (expected a file or one of: {known})")]
    UnknownSystem {
        /// The name given.
        name: String,
        /// The built-in names.
        known: String,
    },
    /// A file could not be read.
    #[error("cannot read {path}: {message}")]
    Io {
        /// The path.
        path: String,
        /// The OS message.
        message: String,
    },
    /// A bracket names a generator the system does not have.
    #[error("bracket {bracket} uses generator g{index}, but the system has {count} fields")]
    UnknownGenerator {
        /// The bracket, printed.
        bracket: String,
        /// The 1-based generator index.
        index: usize,
        /// Number of fields of the system.
        count: usize,
    },
    /// A computation is degenerate at the given point (dependent constraints, zero pivot).
    #[error("degenerate: {0}")]
    Degenerate(String),
}
