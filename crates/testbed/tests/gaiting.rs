#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! Finger gaiting (issue #10) on the simulated bench: one small gait step (the 90° and 360° runs
//! are the experiment files examples/gaiting-z-90.toml, gaiting-z-360.toml).

use contact::ContactModel;
use nalgebra::Vector3;
use testbed::{Bench, ProcedureOptions, ProcedureSpec, Sim};

#[test]
fn one_five_degree_gait_step_turns_the_ball_and_returns_every_finger() {
    let mut sim = Sim::new(&Bench::ball(), ProcedureOptions::default()).unwrap();
    let rec = sim.acquire().unwrap();
    assert!(rec.stop.starts_with("lifted"), "{}", rec.stop);
    let tips0: Vec<_> = (0..4)
        .map(|i| sim.arms.arm(i).unwrap().believed_fingertip())
        .collect();
    let q0 = sim.world.object_pose().rotation;
    let r = 5f64.to_radians();
    let rec = sim
        .gaiting(&Vector3::z(), r, r, ContactModel::Pcwf, 1.0)
        .unwrap();
    assert_eq!(rec.stop, "reached the target", "{rec:?}");
    assert!(!sim.world.dropped());
    assert!((rec.achieved - r).abs() < 1e-9);
    // Four stratum visits (one per finger), each noted with the world's status while lifted.
    assert_eq!(rec.notes.len(), 4, "{:?}", rec.notes);
    assert!(rec.notes.iter().all(|n| n.contains("lifted")));
    assert!(rec.commands_after > 0 && rec.commands_after <= rec.commands_before);
    // The true ball turned about z by roughly the commanded step (the compliant world lets it
    // creep while one finger is off).
    let turn = sim.world.object_pose().rotation * q0.inverse();
    let angle = turn.angle().to_degrees();
    assert!(angle > 2.0 && angle < 10.0, "ball turned {angle}°");
    let axis = turn.axis().unwrap();
    assert!(axis.z.abs() > 0.9, "axis {axis:?}");
    // Every finger is back at its grasp location (the fuzzy re-squeeze moves it along x only).
    for (i, t0) in tips0.iter().enumerate() {
        let t = sim.arms.arm(i).unwrap().believed_fingertip();
        let d = (t.translation.vector - t0.translation.vector).norm();
        assert!(
            d < 0.3,
            "finger {} is {d} in from its grasp location",
            i + 1
        );
        assert!(
            sim.world.contacts()[i].active,
            "finger {} off the ball",
            i + 1
        );
    }
}

#[test]
fn a_gait_needs_a_grasp_and_a_positive_retract() {
    let mut sim = Sim::new(&Bench::ball(), ProcedureOptions::default()).unwrap();
    let e = sim.gait_finger(0, 1.0).unwrap_err().to_string();
    assert!(e.contains("acquire the object first"), "{e}");
    let e = sim.gait_finger(0, -1.0).unwrap_err().to_string();
    assert!(e.contains("positive"), "{e}");
}

#[test]
fn the_experiment_kind_parses_with_defaults() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/gaiting-z-90.toml"
    ))
    .unwrap();
    let e = testbed::Experiment::from_toml_str(&text).unwrap();
    assert!(matches!(
        e.procedures[1],
        ProcedureSpec::Gaiting { target, step, retract, .. }
            if target == 90.0 && step == 15.0 && retract == 1.0
    ));
    let e = testbed::Experiment::from_toml_str(
        "name = \"g\"\n[[procedure]]\nkind = \"gaiting\"\naxis = [0, 0, 1]\ntarget = 30.0\n",
    )
    .unwrap();
    assert!(matches!(
        e.procedures[0],
        ProcedureSpec::Gaiting { step, retract, .. } if step == 15.0 && retract == 1.0
    ));
}
