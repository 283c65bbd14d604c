//! The crate's one error type.

use thiserror::Error;

/// Everything that can go wrong in `screw`: bad input (a matrix that is not rigid, a pose out of
/// reach, a joint vector of the wrong length, a URDF that is not a serial chain) or a numerical
/// method that did not finish. Messages say what was expected and what came.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ScrewError {
    /// A 4×4 (or 3×3) matrix that should be a rigid motion is not one.
    #[error("not a rigid transformation: {what} (tolerance {tol:e})")]
    NotRigid {
        /// What is wrong (e.g. "R^T R differs from I by 3.2e-2").
        what: String,
        /// Tolerance used for the check.
        tol: f64,
    },
    /// A number that must be finite is not.
    #[error("{what} is not finite")]
    NotFinite {
        /// Which input.
        what: String,
    },
    /// A vector or list has the wrong length.
    #[error("{what}: expected {expected} values, got {got}")]
    WrongLength {
        /// Which input.
        what: String,
        /// Expected length.
        expected: usize,
        /// Given length.
        got: usize,
    },
    /// A pose the arm cannot reach; says by how much.
    #[error("pose unreachable: {what}; out of reach by {by:.6} {unit}")]
    Unreachable {
        /// What fails (e.g. "wrist centre 53.1 in from the shoulder axis, arm reaches 34.1").
        what: String,
        /// Distance (or angle) by which it misses.
        by: f64,
        /// Unit of `by`.
        unit: &'static str,
    },
    /// A joint axis that must be a unit vector is not (or a revolute axis is zero).
    #[error("bad joint axis for joint {joint}: {what}")]
    BadAxis {
        /// Joint index (0-based).
        joint: usize,
        /// What is wrong.
        what: String,
    },
    /// A URDF file that cannot be read, parsed, or turned into a serial chain.
    #[error("URDF: {0}")]
    Urdf(String),
    /// A Paden–Kahan subproblem whose data is inconsistent (e.g. points at different
    /// distances from the axis).
    #[error("Paden–Kahan subproblem {problem}: {what}")]
    Subproblem {
        /// 1, 2 or 3.
        problem: u8,
        /// What is wrong.
        what: String,
    },
    /// An unknown name (robot, tool, rule).
    #[error("unknown {kind} '{name}' (expected one of: {expected})")]
    Unknown {
        /// What kind of name.
        kind: &'static str,
        /// The name given.
        name: String,
        /// The accepted names.
        expected: String,
    },
}

/// Result alias for the crate.
pub type Result<T> = std::result::Result<T, ScrewError>;
