#![allow(clippy::unwrap_used, clippy::expect_used)]
//! The dissertation's runs as library calls (for the report).

use steer::examples::{car_paths, sphere_twist};
use steer::supci::Strategy;

#[test]
fn car_paths_figs_4_4_to_4_6() {
    let runs = car_paths().unwrap();
    assert_eq!(
        runs.iter().map(|r| r.figure).collect::<Vec<_>>(),
        ["Fig 4.4", "Fig 4.5", "Fig 4.6"]
    );
    assert_eq!(runs[0].report.passes.len(), 1);
    assert_eq!(format!("{:.2}", runs[0].report.final_state[0]), "1.85");
    assert_eq!(format!("{:.2}", runs[0].report.final_state[1]), "0.84");
    assert_eq!(format!("{:.1e}", runs[1].report.error), "2.0e-4");
    assert_eq!(format!("{:.1e}", runs[2].report.error), "8.2e-4");
    // "a reduced copy of the first path" (§4.1.7): the second pass is shorter
    let len = |r: &steer::supci::PassRecord| r.plan.word.total_time();
    assert!(len(&runs[1].report.passes[1]) < 0.5 * len(&runs[1].report.passes[0]));
}

#[test]
fn sphere_twist_fig_4_10() {
    let r = sphere_twist(Strategy::Forward, None).unwrap();
    assert_eq!(r.passes[0].plan.word.len(), 4);
    let r4 = sphere_twist(Strategy::Exact, Some(4)).unwrap();
    assert!(r4.error < r.error);
}
