#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! Tests of so(3)/se(3): exp∘log = id (including near θ = 0 and θ = π), Ad of a product,
//! Ad⁻¹, hat/vee, velocities against finite differences, and bad input.

use nalgebra::{Isometry3, Matrix3, Matrix4, Vector3, Vector6};
use proptest::prelude::*;
use screw::*;
use std::f64::consts::PI;

fn unit(x: f64, y: f64, z: f64) -> Vector3<f64> {
    let v = Vector3::new(x, y, z);
    let n = v.norm();
    if n < 1e-6 {
        Vector3::x()
    } else {
        v / n
    }
}

fn rot_dist(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    (a - b).abs().max()
}

/// Angles concentrated at the hard places: 0, tiny, near π, π, and anywhere.
fn angle() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        (1e-12..1e-6f64),
        (1e-6..1e-2f64),
        (0.0..PI),
        (PI - 1e-6..PI),
        (PI - 1e-12..PI),
        Just(PI),
    ]
}

fn axis() -> impl Strategy<Value = Vector3<f64>> {
    (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64).prop_map(|(x, y, z)| unit(x, y, z))
}

fn iso() -> impl Strategy<Value = Isometry3<f64>> {
    (
        axis(),
        angle(),
        -10.0..10.0f64,
        -10.0..10.0f64,
        -10.0..10.0f64,
    )
        .prop_map(|(a, t, x, y, z)| {
            let r = exp_so3(&(a * t));
            isometry_from_parts(&r, &Vector3::new(x, y, z))
        })
}

#[test]
fn hat_vee_roundtrip_and_cross() {
    let w = Vector3::new(0.3, -1.2, 2.0);
    let x = Vector3::new(-0.7, 0.4, 1.1);
    assert!((hat3(&w) * x - w.cross(&x)).norm() < 1e-15);
    assert_eq!(vee3(&hat3(&w)), w);
    let xi = Vector6::new(1.0, 2.0, 3.0, 0.1, 0.2, 0.3);
    assert_eq!(vee6(&hat6(&xi)), xi);
}

#[test]
fn rodrigues_reference_values() {
    // 90° about z
    let r = exp_so3(&Vector3::new(0.0, 0.0, PI / 2.0));
    let e = Matrix3::new(0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0);
    assert!(rot_dist(&r, &e) < 1e-15);
    // π about x: diag(1, -1, -1); log must give ±π x exactly
    let r = exp_so3(&Vector3::new(PI, 0.0, 0.0));
    assert!(rot_dist(&r, &Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, -1.0))) < 1e-15);
    let w = log_so3(&r);
    assert!((w.x.abs() - PI).abs() < 1e-15 && w.y.abs() < 1e-15 && w.z.abs() < 1e-15);
    // exact π with a general axis
    let a = unit(1.0, 2.0, -2.0);
    let r = exp_so3(&(a * PI));
    let w = log_so3(&r);
    assert!((w.norm() - PI).abs() < 1e-14);
    assert!(rot_dist(&exp_so3(&w), &r) < 1e-14);
    // identity
    assert_eq!(log_so3(&Matrix3::identity()), Vector3::zeros());
}

#[test]
fn screw_motion_reference() {
    // [MLS94] Ex 2.? : a revolute twist about z through (1,0,0) by π maps origin to (2,0,0).
    let xi = revolute_twist(&Vector3::z(), &Vector3::new(1.0, 0.0, 0.0)).unwrap();
    let g = xi.exp(PI);
    let p = g.transform_point(&nalgebra::Point3::origin());
    assert!((p.coords - Vector3::new(2.0, 0.0, 0.0)).norm() < 1e-14);
    // prismatic: pure translation
    let xi = prismatic_twist(&Vector3::y()).unwrap();
    let g = xi.exp(2.5);
    assert!((g.translation.vector - Vector3::new(0.0, 2.5, 0.0)).norm() < 1e-15);
    assert_eq!(xi.pitch(), f64::INFINITY);
}

#[test]
fn bad_input_is_an_error() {
    assert!(revolute_twist(&Vector3::new(0.0, 0.0, 2.0), &Vector3::zeros()).is_err());
    assert!(prismatic_twist(&Vector3::new(f64::NAN, 0.0, 0.0)).is_err());
    let mut m = Matrix4::identity();
    m[(0, 0)] = 2.0;
    let e = isometry_from_matrix(&m, RIGID_TOL).unwrap_err();
    assert!(e.to_string().contains("not orthogonal"), "{e}");
    let mut m = Matrix4::identity();
    m[(3, 0)] = 1.0;
    assert!(isometry_from_matrix(&m, RIGID_TOL)
        .unwrap_err()
        .to_string()
        .contains("last row"));
    let m = Matrix4::from_diagonal(&nalgebra::Vector4::new(1.0, 1.0, -1.0, 1.0));
    assert!(isometry_from_matrix(&m, RIGID_TOL)
        .unwrap_err()
        .to_string()
        .contains("reflection"));
}

#[test]
fn velocities_match_finite_differences() {
    // g(t) = g0 exp(ξ t): body velocity ξ, spatial velocity Ad_g0 ξ.
    let g0 = isometry_from_parts(
        &exp_so3(&Vector3::new(0.4, -0.2, 1.0)),
        &Vector3::new(1.0, 2.0, 3.0),
    );
    let xi = Vector6::new(0.3, -0.5, 0.8, 0.2, 0.7, -0.4);
    let h = 1e-6;
    let gp = (g0 * exp_se3(&(xi * h))).to_homogeneous();
    let gm = (g0 * exp_se3(&(xi * -h))).to_homogeneous();
    let gdot = (gp - gm) / (2.0 * h);
    let g = g0.to_homogeneous();
    let vb = body_velocity(&g, &gdot);
    assert!((vb.to_vector() - xi).norm() < 1e-8);
    let vs = spatial_velocity(&g, &gdot);
    assert!((vs.to_vector() - adjoint(&g0) * xi).norm() < 1e-8);
    assert!((body_to_spatial(&g0, &vb).to_vector() - vs.to_vector()).norm() < 1e-8);
    assert!((spatial_to_body(&g0, &vs).to_vector() - vb.to_vector()).norm() < 1e-8);
}

#[test]
fn wrench_power_is_invariant() {
    let g = isometry_from_parts(
        &exp_so3(&Vector3::new(0.4, -0.2, 1.0)),
        &Vector3::new(1.0, 2.0, 3.0),
    );
    let fb = Wrench::new(Vector3::new(1.0, -2.0, 0.5), Vector3::new(0.3, 0.1, -0.7));
    let vb = Twist::new(Vector3::new(0.2, 0.1, 0.0), Vector3::new(-0.3, 0.5, 0.9));
    let fa = fb.transformed(&g);
    let va = vb.transformed(&g);
    assert!((fa.power(&va) - fb.power(&vb)).abs() < 1e-12);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn exp_log_so3_roundtrip(a in axis(), t in angle()) {
        let r = exp_so3(&(a * t));
        let w = log_so3(&r);
        prop_assert!(w.norm() <= PI + 1e-15);
        prop_assert!(rot_dist(&exp_so3(&w), &r) < 1e-14, "θ = {t}");
        // log∘exp = id for θ < π (away from the ±ω ambiguity at π)
        if t < PI - 1e-6 {
            prop_assert!((w - a * t).norm() < 1e-12 * (1.0 + 1.0 / (PI - t)), "θ = {t}, got {w}");
        }
    }

    #[test]
    fn exp_log_se3_roundtrip(g in iso()) {
        let xi = log_se3(&g);
        let g2 = exp_se3(&xi);
        let d = (g2.to_homogeneous() - g.to_homogeneous()).abs().max();
        prop_assert!(d < 1e-12, "d = {d}");
    }

    #[test]
    fn log_exp_se3_near_zero(a in axis(), t in 0.0..1e-5f64, v in (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64)) {
        let xi = Vector6::new(v.0, v.1, v.2, a.x * t, a.y * t, a.z * t);
        let back = log_se3(&exp_se3(&xi));
        prop_assert!((back - xi).norm() < 1e-14);
    }

    #[test]
    fn exp_se3_matches_hat_series(xi in (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64, -2.0..2.0f64, -2.0..2.0f64, -2.0..2.0f64)) {
        let x = Vector6::new(xi.0, xi.1, xi.2, xi.3, xi.4, xi.5);
        // matrix exponential by Taylor series of ξ̂ (converges fast for |ξ| < 4)
        let m = hat6(&x);
        let mut term = Matrix4::identity();
        let mut sum = Matrix4::identity();
        for k in 1..40 {
            term = term * m / (k as f64);
            sum += term;
        }
        let d = (exp_se3(&x).to_homogeneous() - sum).abs().max();
        prop_assert!(d < 1e-12, "d = {d}");
    }

    #[test]
    fn adjoint_of_product(g1 in iso(), g2 in iso()) {
        let a = adjoint(&(g1 * g2));
        let b = adjoint(&g1) * adjoint(&g2);
        prop_assert!((a - b).abs().max() < 1e-10 * (1.0 + a.abs().max()));
    }

    #[test]
    fn adjoint_inverse(g in iso(), xi in (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64)) {
        let p = adjoint(&g) * adjoint_inv(&g);
        prop_assert!((p - nalgebra::Matrix6::identity()).abs().max() < 1e-12);
        prop_assert!((adjoint_inv(&g) - adjoint(&g.inverse())).abs().max() < 1e-12);
        // Ad_g ξ = (g ξ̂ g⁻¹)∨
        let x = Vector6::new(xi.0, xi.1, xi.2, xi.3, xi.4, xi.5);
        let lhs = adjoint(&g) * x;
        let gm = g.to_homogeneous();
        let rhs = vee6(&(gm * hat6(&x) * g.inverse().to_homogeneous()));
        prop_assert!((lhs - rhs).norm() < 1e-12 * (1.0 + lhs.norm()));
        prop_assert!((Twist::from_vector(&x).transformed(&g).to_vector() - lhs).norm() < 1e-12 * (1.0 + lhs.norm()));
    }

    #[test]
    fn ad_is_the_bracket(a in (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64),
                         b in (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64)) {
        let x = Vector6::new(a.0, a.1, a.2, a.3, a.4, a.5);
        let y = Vector6::new(b.0, b.1, b.2, b.3, b.4, b.5);
        let br = vee6(&(hat6(&x) * hat6(&y) - hat6(&y) * hat6(&x)));
        prop_assert!((ad_se3(&x) * y - br).norm() < 1e-14);
    }
}
