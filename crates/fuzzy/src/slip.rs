//! The slip / acquisition controllers of §5.3 and appendix C.11, shipped as data
//! (`controllers/slip-ball.fll`, `controllers/slip-cube.fll`), and the grasp-adjustment loop:
//! move Δx along the finger's x-axis until |Δx| < 0.05 (§5.3).

use crate::engine::{Engine, Scratch};
use crate::error::{FuzzyError, Result};

const SLIP_BALL: &str = include_str!("../controllers/slip-ball.fll");
const SLIP_CUBE: &str = include_str!("../controllers/slip-cube.fll");

/// Names of the built-in controllers.
pub const BUILTIN_NAMES: [&str; 2] = ["slip-ball", "slip-cube"];

/// FLL text of a built-in controller.
pub fn builtin_source(name: &str) -> Option<&'static str> {
    match name {
        "slip-ball" => Some(SLIP_BALL),
        "slip-cube" => Some(SLIP_CUBE),
        _ => None,
    }
}

/// A built-in controller by name.
pub fn builtin(name: &str) -> Result<Engine> {
    let src = builtin_source(name).ok_or_else(|| FuzzyError::UnknownController(name.into()))?;
    crate::fll::read(src)
}

/// A controller with inputs `force` and `x` and output `dx` (any defuzzifier).
#[derive(Debug, Clone)]
pub struct SlipController {
    engine: Engine,
    force: usize,
    x: usize,
    dx: usize,
}

impl SlipController {
    /// Wrap an engine that has inputs `force`, `x` (and no others) and an output `dx`.
    pub fn new(engine: Engine) -> Result<Self> {
        let need = |i: Option<usize>, what: &str| {
            i.ok_or_else(|| {
                FuzzyError::Invalid(format!(
                    "a slip controller needs {what} (controller '{}')",
                    engine.name()
                ))
            })
        };
        let force = need(engine.input_index("force"), "an input named 'force'")?;
        let x = need(engine.input_index("x"), "an input named 'x'")?;
        let dx = need(engine.output_index("dx"), "an output named 'dx'")?;
        if engine.inputs().len() != 2 {
            return Err(FuzzyError::Invalid(format!(
                "a slip controller takes exactly the inputs force and x, '{}' has {}",
                engine.name(),
                engine.inputs().len()
            )));
        }
        Ok(SlipController {
            engine,
            force,
            x,
            dx,
        })
    }

    /// The ball controller (appendix C.11, object = ball).
    pub fn ball() -> Result<Self> {
        Self::new(builtin("slip-ball")?)
    }

    /// The cube controller (appendix C.11, object = cube).
    pub fn cube() -> Result<Self> {
        Self::new(builtin("slip-cube")?)
    }

    /// The engine.
    pub fn engine(&self) -> &Engine {
        &self.engine
    }

    /// A scratch for [`SlipController::dx`].
    pub fn scratch(&self) -> Scratch {
        self.engine.scratch()
    }

    /// Δx (inches) for a contact force (volts) and fingertip x (inches, station frame).
    #[inline]
    pub fn dx(&self, force: f64, x: f64, scratch: &mut Scratch) -> Result<f64> {
        let mut v = [0.0; 2];
        v[self.force] = force;
        v[self.x] = x;
        let out = self.engine.evaluate(&v, scratch)?;
        Ok(out[self.dx])
    }
}

/// An error a finger reports.
pub type FingerError = Box<dyn std::error::Error + Send + Sync>;

/// What the grasp-adjustment loop needs from a finger (the test bed implements it).
pub trait Finger {
    /// Current maximum contact force (volts) and fingertip x (inches, station frame).
    fn sense(&mut self) -> std::result::Result<(f64, f64), FingerError>;
    /// Move the fingertip by `dx` inches along its x-axis (first column of R_sf, §5.3).
    fn move_along_x(&mut self, dx: f64) -> std::result::Result<(), FingerError>;
}

/// Settings of [`adjust_grasp`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdjustConfig {
    /// Stop once |Δx| < tolerance (§5.3: 0.05 in).
    pub tolerance: f64,
    /// Give up after this many iterations.
    pub max_iterations: usize,
}

impl Default for AdjustConfig {
    fn default() -> Self {
        AdjustConfig {
            tolerance: 0.05,
            max_iterations: 100,
        }
    }
}

/// Why the loop stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum StopReason {
    /// |Δx| fell below the tolerance.
    Converged,
    /// The iteration cap was reached first.
    IterationLimit,
}

/// One iteration of the loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdjustStep {
    /// Sensed force (V).
    pub force: f64,
    /// Sensed x (in).
    pub x: f64,
    /// Commanded Δx (in).
    pub dx: f64,
}

/// What the loop did.
#[derive(Debug, Clone, PartialEq)]
pub struct AdjustReport {
    /// Iterations run (= steps.len()).
    pub iterations: usize,
    /// Why it stopped.
    pub stop: StopReason,
    /// Every iteration.
    pub steps: Vec<AdjustStep>,
}

/// §5.3 / appendix C.8, C.10: sense, compute Δx, move Δx along the finger's x-axis, and stop when
/// |Δx| < tolerance. As in `slip.c`, the last (small) Δx is executed too.
pub fn adjust_grasp<F: Finger + ?Sized>(
    controller: &SlipController,
    finger: &mut F,
    config: &AdjustConfig,
) -> Result<AdjustReport> {
    if !(config.tolerance.is_finite() && config.tolerance > 0.0) || config.max_iterations == 0 {
        return Err(FuzzyError::Input(format!(
            "adjust_grasp: tolerance must be finite and > 0 and max_iterations >= 1, got {} and {}",
            config.tolerance, config.max_iterations
        )));
    }
    let mut scratch = controller.scratch();
    let mut steps = Vec::new();
    for iteration in 0..config.max_iterations {
        let (force, x) = finger
            .sense()
            .map_err(|source| FuzzyError::Finger { iteration, source })?;
        let dx = controller.dx(force, x, &mut scratch)?;
        finger
            .move_along_x(dx)
            .map_err(|source| FuzzyError::Finger { iteration, source })?;
        steps.push(AdjustStep { force, x, dx });
        if dx.abs() < config.tolerance {
            return Ok(AdjustReport {
                iterations: steps.len(),
                stop: StopReason::Converged,
                steps,
            });
        }
    }
    Ok(AdjustReport {
        iterations: steps.len(),
        stop: StopReason::IterationLimit,
        steps,
    })
}
