#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! Wrist coupling (§5.1.1), encoder counts, and the command reduction of §6.4.3.

use screw::drive::*;

#[test]
fn coupling_reference_value_and_inverse() {
    let c = WristCoupling::default();
    // joint 4 still, joint 5 turned 100°, motor 6 still → joint 6 turns −18.1°
    let m0 = c.joint_to_motor(&[0.0; 6]);
    let q1 = c.motor_to_joint(&[m0[0], m0[1], m0[2], m0[3], 100f64.to_radians(), m0[5]]);
    assert!((q1[4] - 100f64.to_radians()).abs() < 1e-15);
    assert!(
        (q1[5].to_degrees() + 18.1).abs() < 1e-12,
        "{}",
        q1[5].to_degrees()
    );
    let q = [0.1, -0.2, 0.3, 0.9, -0.7, 1.3];
    let back = c.motor_to_joint(&c.joint_to_motor(&q));
    assert!((0..6).all(|i| (back[i] - q[i]).abs() < 1e-15));
}

#[test]
fn counts_roundtrip_within_one_count() {
    let e = EncoderMap::puma560();
    let q = [0.1, -0.2, 0.3, 0.9, -0.7, 1.3];
    let c = e.to_counts(&q).unwrap();
    let back = e.to_joints(&c);
    for i in 0..6 {
        assert!(
            (back[i] - q[i]).abs() < 2.0 / e.counts_per_rad[i],
            "joint {i}"
        );
    }
    assert!(e.to_counts(&[f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0]).is_err());
}

#[test]
fn reduction_merges_small_steps() {
    // joint 1 moves 1 count per step for 2000 steps → kept every 500 counts
    let path: Vec<[i64; 6]> = (0..=2000).map(|k| [k, 0, 0, 0, 0, 0]).collect();
    let kept = reduce_commands(&path, 500);
    assert_eq!(kept, vec![0, 500, 1000, 1500, 2000]);
    let rel = relative_commands(&path, &kept);
    assert!(rel.iter().all(|r| r[0] == 500));
    // no kept command moves a joint more than 500 counts (unless one step alone does)
    let path: Vec<[i64; 6]> = (0..300)
        .map(|k| [7 * k, -3 * k, k * k % 50, 0, 11 * k, 0])
        .collect();
    let kept = reduce_commands(&path, 500);
    for w in kept.windows(2) {
        let single = w[1] == w[0] + 1;
        assert!(single || (0..6).all(|i| (path[w[1]][i] - path[w[0]][i]).abs() <= 500));
    }
    assert_eq!(*kept.last().unwrap(), 299);
    // a big single jump is kept
    let path = vec![[0; 6], [1000, 0, 0, 0, 0, 0], [1001, 0, 0, 0, 0, 0]];
    assert_eq!(reduce_commands(&path, 500), vec![0, 1, 2]);
    assert!(reduce_commands(&[], 500).is_empty());
}
