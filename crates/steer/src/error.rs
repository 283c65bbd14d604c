//! The crate's error type.

use thiserror::Error;

/// Everything that can go wrong while steering.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum SteerError {
    /// A state, option or algebra size had the wrong shape or an unusable value.
    #[error("invalid input: {what} (expected {expected})")]
    InvalidInput {
        /// What was wrong.
        what: String,
        /// What was expected.
        expected: String,
    },
    /// A state lies outside the coordinate chart of the system.
    #[error("state {state:?} is outside the chart of '{system}': {reason}")]
    OutsideChart {
        /// The system's name.
        system: String,
        /// The offending state.
        state: Vec<f64>,
        /// Which chart condition failed.
        reason: String,
    },
    /// The Lie brackets up to the requested length do not span the state space.
    #[error(
        "'{system}' is not controllable at {at:?} with brackets up to length {max_len}: \
         rank {rank}, state dimension {dim}"
    )]
    NotControllable {
        /// The system's name.
        system: String,
        /// Where the rank was evaluated.
        at: Vec<f64>,
        /// The rank reached.
        rank: usize,
        /// The state dimension.
        dim: usize,
        /// The longest bracket tried.
        max_len: usize,
    },
    /// The extended-system matrix B(x) = [B_1 .. B_s] is singular on the nominal trajectory.
    #[error(
        "extended system is singular at {at:?} (nominal time {time}): smallest singular value \
         {sigma_min:e}, below {threshold:e}"
    )]
    SingularBasis {
        /// The point on the nominal trajectory.
        at: Vec<f64>,
        /// The nominal time of that point.
        time: f64,
        /// The smallest singular value found.
        sigma_min: f64,
        /// The threshold it had to exceed.
        threshold: f64,
    },
    /// A vector field could not be evaluated (unknown bracket, non-finite value, ...).
    #[error("vector field: {0}")]
    Field(String),
    /// The ODE integrator failed.
    #[error("integration failed: {0}")]
    Integration(String),
    /// A planner (RRT) found no path.
    #[error("no path: {0}")]
    NoPath(String),
    /// A stratified system file or model is unusable (what is wrong, where).
    #[error("stratified system {0}")]
    Stratified(String),
    /// The strata-decoupling test (Eq 3.10–3.11) failed: planning on the lowest stratum with
    /// borrowed fields is not valid.
    #[error(
        "'{system}' is not strata-decoupled (Eq 3.10-3.11 need these to hold): {}",
        failures.join("; ")
    )]
    NotDecoupled {
        /// The system's name.
        system: String,
        /// The failing checks (stratum: bracket or derivative).
        failures: Vec<String>,
    },
    /// The free-algebra computation in `lie` failed (basis too large, not a group element, …).
    #[error("free Lie algebra: {0}")]
    Lie(#[from] lie::LieError),
}

/// Shorthand for an invalid-input error.
pub(crate) fn invalid(what: impl Into<String>, expected: impl Into<String>) -> SteerError {
    SteerError::InvalidInput {
        what: what.into(),
        expected: expected.into(),
    }
}
