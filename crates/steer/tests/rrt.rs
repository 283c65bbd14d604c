#![allow(clippy::unwrap_used, clippy::expect_used)]
//! The RRT with SUPCI as local planner finds a collision-free path for the car.

use steer::local::{steer_between, LocalPlanner};
use steer::rrt::{example_car_problem, rrt};
use steer::supci::SteerOptions;
use steer::system::Model;

#[test]
fn rrt_car_around_a_disc() {
    let (map, start, goal, opts, planner) = example_car_problem().unwrap();
    // the straight line is blocked
    assert!(!map.free(2.0, 0.0));
    let path = rrt(&planner, &map, &start, &goal, &opts).unwrap();
    assert!(map.path_free(&path.samples));
    let end = path.samples.last().unwrap();
    let d: f64 = end
        .iter()
        .zip(&goal)
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!(d < opts.goal_tol, "{end:?}");
    // the path went around the obstacle
    assert!(path.samples.iter().any(|s| s[1].abs() > 0.6));
    // re-running the schedule on the car reproduces the end (the plan is the real input)
    let ex = steer::exec::execute(&planner.sys, &path.word, &start, &Default::default()).unwrap();
    let e: f64 = ex
        .final_state
        .iter()
        .zip(end)
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!(e < 1e-5, "{e}");
}

#[test]
fn steering_function_plan_or_reason() {
    let car = Model::car(0.6).unwrap();
    let p = steer_between(
        &car,
        &[0.0; 4],
        &[0.3, 0.2, 0.1, 0.0],
        &SteerOptions::default(),
    )
    .unwrap();
    assert!(p.error < 0.01 && !p.word.is_empty());
    // one pass cannot reach far: a reason, not a plan
    let opts = SteerOptions {
        max_iter: 1,
        tol: 1e-6,
        ..Default::default()
    };
    let e = steer_between(&car, &[0.0; 4], &[1.0, 1.0, 0.0, 0.0], &opts).unwrap_err();
    assert!(e.to_string().contains("tolerance"), "{e}");
    let planner = steer::local::SupciPlanner {
        sys: car,
        opts: SteerOptions::default(),
    };
    assert_eq!(planner.dim(), 4);
}
