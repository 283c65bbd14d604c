//! Executing a plan on the true system: every flow of the word is integrated with the
//! adaptive Dormand–Prince 8(5,3) method of `ode_solvers` (docs/decisions/0400-ode-solver.md),
//! giving the trajectory as samples and the input schedule.

use crate::error::SteerError;
use crate::system::SteerSystem;
use crate::word::{Flow, FlowWord};
use ode_solvers::{Dop853, OutputType};
use serde::Serialize;

type State = ode_solvers::DVector<f64>;

/// Integrator tolerances.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExecOptions {
    /// Relative tolerance of the adaptive step.
    pub rtol: f64,
    /// Absolute tolerance of the adaptive step.
    pub atol: f64,
    /// Keep the samples of the trajectory (otherwise only the end point of each flow).
    pub keep_samples: bool,
}

impl Default for ExecOptions {
    fn default() -> Self {
        ExecOptions {
            rtol: 1e-12,
            atol: 1e-12,
            keep_samples: true,
        }
    }
}

/// One sample of an executed trajectory.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sample {
    /// Time since the start of the plan.
    pub t: f64,
    /// Index of the flow being executed.
    pub flow: usize,
    /// The state.
    pub x: Vec<f64>,
}

/// An executed plan.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Execution {
    /// The samples in time order (first = start, last = end).
    pub samples: Vec<Sample>,
    /// The input schedule that was run.
    pub schedule: Vec<Flow>,
    /// The final state.
    pub final_state: Vec<f64>,
}

struct FlowOde<'a, S: SteerSystem + ?Sized> {
    sys: &'a S,
    field: usize,
    sign: f64,
    xbuf: Vec<f64>,
    left_chart: Option<String>,
}

impl<S: SteerSystem + ?Sized> ode_solvers::System<f64, State> for FlowOde<'_, S> {
    fn system(&self, _t: f64, y: &State, dy: &mut State) {
        self.sys
            .generator(self.field, y.as_slice(), dy.as_mut_slice());
        if self.sign < 0.0 {
            dy.iter_mut().for_each(|d| *d = -*d);
        }
    }
    fn solout(&mut self, _t: f64, y: &State, _dy: &State) -> bool {
        self.xbuf.copy_from_slice(y.as_slice());
        if self.xbuf.iter().any(|v| !v.is_finite()) {
            self.left_chart = Some("the state became non-finite".into());
            return true;
        }
        if let Err(reason) = self.sys.chart(&self.xbuf) {
            self.left_chart = Some(reason);
            return true;
        }
        false
    }
}

/// Integrate the flow of `sign · g_field` for `duration` from `x0`; samples (t, x) appended to
/// `samples` (when given). Returns the end state.
pub fn integrate_flow<S: SteerSystem + ?Sized>(
    sys: &S,
    flow: &Flow,
    x0: &[f64],
    opts: &ExecOptions,
    samples: Option<(&mut Vec<Sample>, f64, usize)>,
) -> Result<Vec<f64>, SteerError> {
    let n = sys.dim();
    if flow.field >= sys.inputs() {
        return Err(crate::error::invalid(
            format!("flow of g{}", flow.field + 1),
            format!("a field g1..g{}", sys.inputs()),
        ));
    }
    let dur = flow.duration();
    if dur == 0.0 {
        return Ok(x0.to_vec());
    }
    if !dur.is_finite() {
        return Err(crate::error::invalid(
            format!("flow duration {dur}"),
            "a finite duration",
        ));
    }
    let ode = FlowOde {
        sys,
        field: flow.field,
        sign: flow.sign(),
        xbuf: vec![0.0; n],
        left_chart: None,
    };
    let y0 = State::from_column_slice(x0);
    let mut solver = Dop853::from_param(
        ode,
        0.0,
        dur,
        dur,
        y0,
        opts.rtol,
        opts.atol,
        0.9,
        0.0,
        0.333,
        6.0,
        dur,
        0.0,
        100_000,
        1000,
        OutputType::Sparse,
    );
    let res = solver.integrate();
    let (ts, ys) = solver.results().get();
    let last = ys
        .last()
        .map(|y| y.as_slice().to_vec())
        .ok_or_else(|| SteerError::Integration("no output".into()))?;
    if let Err(e) = res {
        return Err(SteerError::Integration(format!(
            "flow of {}g{} for {dur} from {x0:?}: {e}",
            if flow.sign() < 0.0 { "-" } else { "" },
            flow.field + 1
        )));
    }
    // The chart check ran in solout; repeat it on the last state.
    if let Err(reason) = sys.chart(&last) {
        return Err(SteerError::OutsideChart {
            system: sys.name().to_string(),
            state: last,
            reason,
        });
    }
    if let Some((out, t0, idx)) = samples {
        for (t, y) in ts.iter().zip(ys.iter()).skip(1) {
            out.push(Sample {
                t: t0 + t,
                flow: idx,
                x: y.as_slice().to_vec(),
            });
        }
    }
    Ok(last)
}

/// Run a whole word from `x0`.
pub fn execute<S: SteerSystem + ?Sized>(
    sys: &S,
    word: &FlowWord,
    x0: &[f64],
    opts: &ExecOptions,
) -> Result<Execution, SteerError> {
    crate::system::check_state(sys, x0)?;
    let mut samples = vec![Sample {
        t: 0.0,
        flow: 0,
        x: x0.to_vec(),
    }];
    let mut x = x0.to_vec();
    let mut t = 0.0;
    for (i, f) in word.flows.iter().enumerate() {
        if opts.keep_samples {
            x = integrate_flow(sys, f, &x, opts, Some((&mut samples, t, i)))?;
        } else {
            x = integrate_flow(sys, f, &x, opts, None)?;
            samples.push(Sample {
                t: t + f.duration(),
                flow: i,
                x: x.clone(),
            });
        }
        t += f.duration();
    }
    Ok(Execution {
        samples,
        schedule: word.flows.clone(),
        final_state: x,
    })
}
