//! The `lie` crate: the free Lie algebra on m generators (P. Hall basis, truncated tensor
//! algebra, BCH, free nilpotent structure constants) and vector fields on R^n with exact Lie
//! brackets, distributions and controllability (§3.2–3.3, [Reu93], [LS91]).

pub mod error;

// The free Lie algebra (algebraic half).
pub mod coords;
pub mod hall;
pub mod nilpotent;
pub mod tensor;

// Vector fields (geometric half).
pub mod distribution;
pub mod expr;
pub mod field;
pub mod system;

pub use error::LieError;
