#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! The procedures end to end on the simulated bench (short versions; the long runs are the
//! experiment files, `manip experiment`).

use contact::ContactModel;
use nalgebra::Vector3;
use testbed::{Bench, Motion, ProcedureOptions, Sim, Status};

fn acquired() -> Sim {
    let mut sim = Sim::new(&Bench::ball(), ProcedureOptions::default()).unwrap();
    let rec = sim.acquire().unwrap();
    assert!(rec.stop.starts_with("lifted"), "{}", rec.stop);
    sim
}

#[test]
fn acquire_converges_and_lifts_the_ball_five_inches() {
    let sim = acquired();
    assert_eq!(sim.world.status(), Status::Held);
    assert!(!sim.world.dropped());
    let z = sim.world.object_pose().translation.vector.z;
    // Rests at 8.25, lifted 5 (less its sag in the grasp).
    assert!((z - 13.25).abs() < 0.2, "ball at z = {z}");
    // Every fingertip ended between the ball's surface (28.75) and the controller's range.
    for i in 0..4 {
        let a = sim.arms.arm(i).unwrap();
        let x = (a.station().inverse() * a.believed_fingertip())
            .translation
            .vector
            .x;
        assert!(x > 28.75 && x < 29.5, "finger {i} at x = {x}");
        assert!(sim.world.contacts()[i].active);
    }
    // The fuzzy loop ran on the sensors: every finger logged its rounds.
    assert!(
        sim.log
            .events
            .iter()
            .filter(|e| e.contains("round"))
            .count()
            >= 4
    );
}

#[test]
fn fixed_point_rotation_about_z_turns_the_ball_by_the_commanded_angle() {
    let mut sim = acquired();
    let r0 = sim.world.object_pose().rotation;
    let rec = sim
        .fixed_point(
            Motion::Rotation,
            &Vector3::z(),
            20f64.to_radians(),
            ContactModel::Pcwf,
        )
        .unwrap();
    assert!(
        (rec.achieved - 20f64.to_radians()).abs() < 1e-9,
        "{}",
        rec.stop
    );
    let turned = sim.world.object_pose().rotation * r0.inverse();
    let axis = turned.axis().unwrap();
    assert!(
        (turned.angle().to_degrees() - 20.0).abs() < 1.5,
        "{}",
        turned.angle().to_degrees()
    );
    assert!(axis.z > 0.99);
    assert!(!sim.world.dropped());
    assert!(rec.commands_after < rec.commands_before);
    let m = testbed::metrics(&sim.log);
    assert!((m.commanded_rotation_deg - 20.0).abs() < 1e-6);
    assert!(m.axis_error_deg.unwrap() < 1.0);
}

#[test]
fn compliant_finger_rotation_stops_at_a_joint_limit_with_the_reason() {
    // The CF constraint turns each finger rigidly with the ball; about z that drives a joint 3
    // into its limit before 90° (it happens near 59°).
    let mut sim = acquired();
    let rec = sim
        .fixed_point(
            Motion::Rotation,
            &Vector3::z(),
            90f64.to_radians(),
            ContactModel::Cf,
        )
        .unwrap();
    assert!(rec.achieved < 90f64.to_radians());
    assert!(
        rec.stop.contains("robot") && (rec.stop.contains("limit") || rec.stop.contains("singular")),
        "{}",
        rec.stop
    );
    assert!(!sim.world.dropped());
}

#[test]
fn one_finger_rolls_back_to_its_grasp_pose_by_a_bracket_plan() {
    let mut sim = acquired();
    sim.fixed_point(
        Motion::Rotation,
        &Vector3::z(),
        15f64.to_radians(),
        ContactModel::Pcwf,
    )
    .unwrap();
    let i = 2; // finger 3
    let v_before = sim.world.contacts()[i].object_chart[1];
    let (before, after, err, stop) = sim.reconfigure_finger(i, testbed::Loop::Open).unwrap();
    assert!(err < 1e-3, "{stop} {err}");
    assert!(after < before);
    assert!(!sim.world.dropped());
    // The finger rolled 15° back along the ball's equator (true contact, §5.4).
    let v_after = sim.world.contacts()[i].object_chart[1];
    let dv = (v_after - v_before).to_degrees();
    // The model rolls it 15°; the compliant contact (squeezed radii, the ball giving a little
    // under the rolling finger) carries the true contact about 11° (see docs/architecture/testbed.md).
    println!("true contact moved {dv:.2}° on the ball");
    assert!(dv < -8.0 && dv > -17.0, "contact moved {dv}° on the ball");
    assert!(sim.world.contacts()[i].active);
}
