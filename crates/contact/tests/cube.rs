#![allow(clippy::unwrap_used, clippy::expect_used)]
//! The unfolded cube (§5.9, Fig 5.14, §6.3.2): round trips, continuity across edges, the ±90°
//! fold of the contact normal and the rolling directions.

use contact::cube::{CubeNet, FacePoint};
use contact::rolling::ContactPair;
use nalgebra::Vector3;
use proptest::prelude::*;

const A: f64 = 2.875;

#[test]
fn section_6_3_2_rolling_directions() {
    // Face 2: g1 (moves v_o) along +y, g2 (moves u_o) along +z; face 5: +y and −x.
    let (u2, v2) = CubeNet::rolling_directions(2).unwrap();
    assert!((u2 - Vector3::z()).norm() < 1e-15 && (v2 - Vector3::y()).norm() < 1e-15);
    let (u5, v5) = CubeNet::rolling_directions(5).unwrap();
    assert!((u5 + Vector3::x()).norm() < 1e-15 && (v5 - Vector3::y()).norm() < 1e-15);
    // Every face frame is a rotation whose third axis is the inward normal.
    for f in 1..=6 {
        let r = CubeNet::face_rotation(f).unwrap();
        let m = r.matrix();
        assert!((m.transpose() * m - nalgebra::Matrix3::identity()).norm() < 1e-14);
        assert!((m.determinant() - 1.0).abs() < 1e-14);
        assert!((m.column(2) + CubeNet::normal(f).unwrap()).norm() < 1e-15);
    }
    assert!(CubeNet::normal(7).is_err());
}

#[test]
fn face_2_to_face_5_fold_is_minus_90_about_y() {
    let (fold, axis, angle) = CubeNet::fold(2, 5).unwrap();
    assert!((axis - Vector3::y()).norm() < 1e-15);
    assert!((angle + std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    // The fold takes face 2's normal to face 5's.
    let n = fold * CubeNet::normal(2).unwrap();
    assert!((n - CubeNet::normal(5).unwrap()).norm() < 1e-12);
    assert!(CubeNet::fold(2, 4).is_err());
}

#[test]
fn crossing_from_face_2_over_the_top_edge() {
    let net = CubeNet::new(A).unwrap();
    let c = net
        .crossing([A - 0.5, 0.3], [A + 0.5, 0.3])
        .unwrap()
        .unwrap();
    assert_eq!((c.from, c.to), (2, 5));
    assert!((c.t - 0.5).abs() < 1e-12);
    assert!((c.edge_point - Vector3::new(A, 0.3, A)).norm() < 1e-12);
    // No crossing inside a face.
    assert!(net.crossing([0.0, 0.0], [1.0, 1.0]).unwrap().is_none());
    // Around the strip: face 1's right edge is face 2's left edge.
    let c = net
        .crossing([0.0, 6.5 * A], [0.0, 7.5 * A])
        .unwrap()
        .unwrap();
    assert_eq!((c.from, c.to), (1, 2));
    assert!(net.to_face(4.0 * A, 2.0 * A).is_err()); // off the net
    assert!(CubeNet::new(-1.0).is_err());
}

#[test]
fn finger_pose_turns_by_the_fold_at_an_edge() {
    // A sphere fingertip at the top edge of face 2: the same contact state read on face 2 and on
    // face 5 gives poses related by the fold about the edge (the ±90° turn of §5.9); the contact
    // point (on the edge) is common to both.
    let net = CubeNet::new(A).unwrap();
    let pair = ContactPair::sphere_plane(1.375).unwrap();
    let s = [0.1, -0.2, A, 0.4, 0.3];
    let g2 = net.finger_pose_on(&pair, &s, 2).unwrap();
    let g5 = net.finger_pose_on(&pair, &s, 5).unwrap();
    let c = net
        .crossing([A - 0.1, 0.4], [A + 0.1, 0.4])
        .unwrap()
        .unwrap();
    let p = c.edge_point;
    // g5 = fold about the edge line through p ∘ g2.
    let turn = nalgebra::Isometry3::from_parts(
        nalgebra::Translation3::from(p - c.fold * p),
        nalgebra::UnitQuaternion::from_rotation_matrix(&c.fold),
    );
    let d = (turn * g2).inverse() * g5;
    assert!(d.translation.vector.norm() < 1e-12 && d.rotation.angle() < 1e-12);
    // The fingertip centre is r_f from the edge point both ways.
    for g in [g2, g5] {
        assert!(((g.translation.vector - p).norm() - 1.375).abs() < 1e-12);
    }
}

fn net_point() -> impl Strategy<Value = [f64; 2]> {
    prop_oneof![
        (-A..A, -A..7.0 * A).prop_map(|(u, v)| [u, v]),
        (A..3.0 * A, -A..A).prop_map(|(u, v)| [u, v]),
        (-3.0 * A..-A, -A..A).prop_map(|(u, v)| [u, v]),
    ]
}

proptest! {
    #[test]
    fn net_face_round_trip(p in net_point()) {
        let net = CubeNet::new(A).unwrap();
        let f = net.to_face(p[0], p[1]).unwrap();
        let q = net.to_net(&f).unwrap();
        prop_assert!((q[0] - p[0]).abs() < 1e-12 && (net.wrap_v(q[1]) - net.wrap_v(p[1])).abs() < 1e-12);
        // The point lies on the cube's surface, on face f.
        let x = net.point(p[0], p[1]).unwrap();
        prop_assert!((x.amax() - A).abs() < 1e-12);
        prop_assert!((x.dot(&CubeNet::normal(f.face).unwrap()) - A).abs() < 1e-12);
        // nearest() of a point just outside gives the face point back.
        let out = x + CubeNet::normal(f.face).unwrap() * 0.5;
        let back = net.nearest(&out).unwrap();
        let fp = FacePoint { face: back.face, u: back.u, v: back.v };
        prop_assert!((net.face_point(&fp).unwrap() - x).norm() < 1e-12);
    }

    #[test]
    fn continuity_across_edges(p in net_point(), dir in 0.0..std::f64::consts::TAU, len in 0.1..3.0f64) {
        let net = CubeNet::new(A).unwrap();
        let q = [p[0] + len * dir.cos(), p[1] + len * dir.sin()];
        let Ok(Some(c)) = net.crossing(p, q) else { return Ok(()); };
        // Points just before and after the edge are close in 3-D (the surface is continuous),
        // and the fold turns the normal by 90° about the edge.
        let e = 1e-7;
        let d = [q[0] - p[0], q[1] - p[1]];
        let tb = c.t - e / len;
        let ta = c.t + e / len;
        let before = [p[0] + tb * d[0], p[1] + tb * d[1]];
        let after = [p[0] + ta * d[0], p[1] + ta * d[1]];
        if let (Ok(xb), Ok(xa)) = (net.point(before[0], before[1]), net.point(after[0], after[1])) {
            prop_assert!((xb - xa).norm() < 3.0 * e);
            prop_assert!((xb - c.edge_point).norm() < 2.0 * e);
        }
        prop_assert!((c.angle.abs() - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        let na = CubeNet::normal(c.from).unwrap();
        let nb = CubeNet::normal(c.to).unwrap();
        prop_assert!((c.fold * na - nb).norm() < 1e-12);
        // Rolling directions: the one along the edge is kept, the one across it folds.
        let (ua, va) = CubeNet::rolling_directions(c.from).unwrap();
        let (ub, vb) = CubeNet::rolling_directions(c.to).unwrap();
        prop_assert!((c.fold * ua - ub).norm() < 1e-12 && (c.fold * va - vb).norm() < 1e-12);
        prop_assert!(c.axis.dot(&na).abs() < 1e-12 && c.axis.dot(&nb).abs() < 1e-12);
    }
}
