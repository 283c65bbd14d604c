#![allow(clippy::unwrap_used, clippy::expect_used)]
//! The arms: fingertips from joint angles at the stations, joint commands through encoders and
//! wrist coupling, calibration error and dead joints; and the ball held through the arms.

use nalgebra::{Isometry3, Translation3, Vector3};
use testbed::{Arms, Bench, Status, TestbedError, World};

#[test]
fn zero_configuration_puts_the_fingertip_at_23_minus_5_5_9_4() {
    let b = Bench::ball();
    let arms = Arms::new(&b).unwrap();
    for i in 0..4 {
        let a = arms.arm(i).unwrap();
        let local = a.station().inverse() * a.fingertip_at(&[0.0; 6]);
        let p = local.translation.vector;
        assert!((p - Vector3::new(23.0, -5.5, 9.4)).norm() < 1e-9, "{p}");
    }
}

#[test]
fn arms_start_at_the_acquisition_pose_within_encoder_resolution() {
    let b = Bench::ball();
    let arms = Arms::new(&b).unwrap();
    for (i, want) in b.initial_tips().iter().enumerate() {
        let got = arms.arm(i).unwrap().fingertip();
        let e = (got.translation.vector - want.translation.vector).norm();
        let r = (got.rotation * want.rotation.inverse()).angle();
        assert!(e < 5e-3 && r < 5e-4, "arm {i}: {e} in, {r} rad");
    }
}

#[test]
fn the_ball_is_held_and_lifted_through_the_arms() {
    let b = Bench::ball();
    let mut arms = Arms::new(&b).unwrap();
    let mut w = World::new(&b).unwrap();
    w.step(&arms.fingertips(), 0.01).unwrap();
    let c = w.object_pose().translation.vector;
    let tips = b.contact_tips(&c, 0.15);
    for k in 0..=50 {
        let dz = 0.1 * k as f64;
        for (i, t) in tips.iter().enumerate() {
            arms.move_to(i, &(Translation3::new(0.0, 0.0, dz) * t))
                .unwrap();
        }
        w.step(&arms.fingertips(), 0.01).unwrap();
    }
    assert_eq!(w.status(), Status::Held);
    let z = w.object_pose().translation.vector.z;
    assert!((z - 13.25).abs() < 0.2, "ball at {z}");
}

#[test]
fn a_one_degree_zero_offset_moves_the_fingertip_from_where_it_is_believed() {
    let mut b = Bench::ball();
    b.fingers[0].joint_offsets[1] = 1f64.to_radians();
    let arms = Arms::new(&b).unwrap();
    let a = arms.arm(0).unwrap();
    let off = (a.fingertip().translation.vector - a.believed_fingertip().translation.vector).norm();
    println!("1° on joint 2: fingertip {off:.3} in from where the controller believes it");
    assert!(off > 0.2 && off < 1.0, "{off}");
    let clean = Arms::new(&Bench::ball()).unwrap();
    let c = clean.arm(0).unwrap();
    assert!(
        (c.fingertip().translation.vector - c.believed_fingertip().translation.vector).norm()
            < 1e-12
    );
}

#[test]
fn a_dead_joint_stays_put() {
    let mut b = Bench::ball();
    b.fingers[1].dead_joints = vec![4];
    let mut arms = Arms::new(&b).unwrap();
    let before = arms.arm(1).unwrap().true_joints();
    let mut q = before;
    q[4] += 0.2;
    q[0] += 0.05;
    arms.command(1, &q).unwrap();
    let after = arms.arm(1).unwrap().true_joints();
    assert_eq!(after[4], before[4]);
    assert!((after[0] - q[0]).abs() < 1e-3);
}

#[test]
fn out_of_reach_is_an_error_naming_the_arm() {
    let b = Bench::ball();
    let mut arms = Arms::new(&b).unwrap();
    let far = Isometry3::translation(47.0, 47.0, 200.0);
    let e = arms.move_to(2, &far).unwrap_err();
    assert!(matches!(e, TestbedError::Kinematics { arm: 2, .. }), "{e}");
    assert!(arms.command(9, &[0.0; 6]).is_err());
    assert!(arms.command(0, &[f64::NAN; 6]).is_err());
}
