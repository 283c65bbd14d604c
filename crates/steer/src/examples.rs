//! The dissertation's steering runs as library calls, for reports and plots: the car's paths of
//! Figs 4.4–4.6 and the sphere's twist of Fig 4.10.

use crate::error::SteerError;
use crate::supci::{steer, SteerOptions, SteerReport, Strategy};
use crate::system::Model;

/// The car's wheelbase that reproduces Figs 4.4–4.6 (one pass to (1.85, 0.84), three passes to
/// 2.0e−4 and 8.2e−4); the dissertation does not state it (docs/decisions/0401-car-wheelbase.md).
pub const CAR_L: f64 = 0.6;

/// One figure's run.
#[derive(Debug, Clone)]
pub struct FigureRun {
    /// "Fig 4.4" etc.
    pub figure: &'static str,
    /// What it shows.
    pub caption: &'static str,
    /// The report (passes, trajectories, inputs).
    pub report: SteerReport,
}

/// Figs 4.4 (one pass), 4.5 (iterative, no critical distance) and 4.6 (critical distance half
/// the start–goal distance): the car from (0,0,0,0) to (1,1,0,0), tolerance 0.01.
pub fn car_paths() -> Result<Vec<FigureRun>, SteerError> {
    let car = Model::car(CAR_L)?;
    let from = [0.0; 4];
    let to = [1.0, 1.0, 0.0, 0.0];
    let one = SteerOptions {
        max_iter: 1,
        ..Default::default()
    };
    let iter = SteerOptions::default();
    let crit = SteerOptions {
        critical_distance: Some(0.5 * 2f64.sqrt()),
        ..Default::default()
    };
    Ok(vec![
        FigureRun {
            figure: "Fig 4.4",
            caption: "one pass from (0,0,0,0) to (1,1,0,0)",
            report: steer(&car, &from, &to, &one)?,
        },
        FigureRun {
            figure: "Fig 4.5",
            caption: "iterative method, no critical distance",
            report: steer(&car, &from, &to, &iter)?,
        },
        FigureRun {
            figure: "Fig 4.6",
            caption: "iterative method, critical distance half the start-goal distance",
            report: steer(&car, &from, &to, &crit)?,
        },
    ])
}

/// Fig 4.10: a 5° twist of ψ for the unit sphere on a plane through [g1, g2], one pass, with
/// the dissertation's uncompensated method (`Strategy::Forward`) or the compensated one.
pub fn sphere_twist(
    strategy: Strategy,
    group_step: Option<usize>,
) -> Result<SteerReport, SteerError> {
    let sp = Model::sphere_plane(1.0)?;
    let opts = SteerOptions {
        max_iter: 1,
        strategy,
        group_step,
        ..Default::default()
    };
    steer(
        &sp,
        &[0.0; 5],
        &[0.0, 0.0, 0.0, 0.0, 5f64.to_radians()],
        &opts,
    )
}
