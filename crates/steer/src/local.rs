//! The steering function other planners call: given two states, a plan that lands within
//! tolerance, or the reason why not — SUPCI as the local planner of a sampling-based planner
//! (§4.1.7 suggests choosing the nominal to avoid obstacles; [LS91]).

use crate::error::SteerError;
use crate::supci::{steer, SteerOptions};
use crate::system::SteerSystem;
use crate::word::FlowWord;
use serde::Serialize;

/// A connection found by the local planner.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LocalPath {
    /// The input schedule (all passes).
    pub word: FlowWord,
    /// The executed trajectory's states, start to end.
    pub samples: Vec<Vec<f64>>,
    /// Where it ended.
    pub reached: Vec<f64>,
    /// Distance from `reached` to the requested goal.
    pub error: f64,
    /// Number of passes used.
    pub passes: usize,
}

/// Anything that can connect two states.
pub trait LocalPlanner {
    /// State dimension.
    fn dim(&self) -> usize;
    /// A path from `a` to (within tolerance of) `b`, or why not.
    fn connect(&self, a: &[f64], b: &[f64]) -> Result<LocalPath, SteerError>;
}

/// Steer from `a` to `b` with the iterative method; a plan only if it converged.
pub fn steer_between<S: SteerSystem + ?Sized>(
    sys: &S,
    a: &[f64],
    b: &[f64],
    opts: &SteerOptions,
) -> Result<LocalPath, SteerError> {
    let r = steer(sys, a, b, opts)?;
    if !r.converged() {
        return Err(SteerError::NoPath(format!(
            "SUPCI from {a:?} to {b:?} stopped ({:?}) at distance {:.3e} > tolerance {:.3e} \
             after {} passes",
            r.stop,
            r.error,
            opts.tol,
            r.passes.len()
        )));
    }
    let mut samples = Vec::new();
    for p in &r.passes {
        let skip = usize::from(!samples.is_empty());
        samples.extend(p.execution.samples.iter().skip(skip).map(|s| s.x.clone()));
    }
    if samples.is_empty() {
        samples.push(a.to_vec());
    }
    Ok(LocalPath {
        word: r.inputs(),
        samples,
        reached: r.final_state.clone(),
        error: r.error,
        passes: r.passes.len(),
    })
}

/// SUPCI as a [`LocalPlanner`].
#[derive(Debug, Clone)]
pub struct SupciPlanner<S> {
    /// The system.
    pub sys: S,
    /// Options of each connection.
    pub opts: SteerOptions,
}

impl<S: SteerSystem> LocalPlanner for SupciPlanner<S> {
    fn dim(&self) -> usize {
        self.sys.dim()
    }
    fn connect(&self, a: &[f64], b: &[f64]) -> Result<LocalPath, SteerError> {
        steer_between(&self.sys, a, b, &self.opts)
    }
}
