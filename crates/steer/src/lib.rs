//! `steer`: SUPCI, Steering Using Piecewise Constant Inputs ([LS91], §3.3, §4.1, §5.5), made
//! general (any number of inputs, any bracket length) and exact where the theory allows
//! (one pass for systems nilpotent at the chosen step), plus the iterative method (§4.1.7), a
//! steering function for sampling-based planners and an RRT over a 2-D obstacle map.
//!
//! Layout: [`free`] (Hall basis, truncated tensor algebra), [`coords`] (P. Hall coordinates,
//! Q(h), forward ↔ backward), [`word`] (flow words, bracket motions, §5.5 reductions),
//! [`system`] (what a system must provide, built-in models), [`exec`] (ODE execution),
//! [`supci`] (extended system, fictitious inputs, passes, iteration), [`local`] (the steering
//! function), [`rrt`] (a planner using it), [`examples`] (the dissertation's runs).

pub mod coords;
pub mod error;
pub mod examples;
pub mod exec;
pub mod free;
pub mod lie_system;
pub mod local;
mod models_gen;
pub mod rrt;
pub mod supci;
pub mod system;
pub mod word;

pub use error::SteerError;
pub use free::{Bracket, FreeAlgebra, HallBasis};
pub use supci::{steer, Nominal, SteerOptions, SteerReport, StopReason, Strategy};
pub use system::{builtin, SteerSystem};
pub use word::{Flow, FlowWord};
