//! The crate's one error type.

/// Everything that can go wrong building, reading or evaluating a fuzzy controller.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FuzzyError {
    /// A `.fll` file did not parse; `line` and `column` are 1-based.
    #[error("FLL line {line}, column {column}: {message}")]
    Parse {
        /// 1-based line of the offending token.
        line: usize,
        /// 1-based column of the offending token.
        column: usize,
        /// What was wrong and what was expected.
        message: String,
    },
    /// A controller is structurally wrong (checked when it is built or read).
    #[error("invalid controller: {0}")]
    Invalid(String),
    /// An input value was not given, not finite, or named a variable the controller lacks.
    #[error("bad input: {0}")]
    Input(String),
    /// No rule fired for an output whose no-fire policy is an error (`default: nan` in FLL).
    #[error("no rule fired for output '{output}' and its default is nan (no-fire policy: error)")]
    NoRuleFired {
        /// Name of the output variable.
        output: String,
    },
    /// The finger of a grasp-adjustment loop reported a failure.
    #[error("finger failed at iteration {iteration}: {source}")]
    Finger {
        /// Iteration (0-based) at which the finger failed.
        iteration: usize,
        /// The finger's own error.
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// A controller name that is not in the built-in library.
    #[error("unknown controller '{0}' (built in: slip-ball, slip-cube)")]
    UnknownController(String),
}

/// Shorthand for results of this crate.
pub type Result<T> = std::result::Result<T, FuzzyError>;
