#![allow(clippy::unwrap_used, clippy::expect_used)]
//! Eq 3.28 with the PUMA 560's spatial Jacobian (from `screw`), checked against its forward
//! kinematics: pure rolling leaves the finger's contact point still and turns the finger about
//! the commanded axis; ξ = 0 moves the fingertip with the object.

use contact::grasp::rolling_joint_rates;
use contact::se3::frame;
use contact::surface::Surface;
use nalgebra::{Isometry3, Matrix6, Translation3, UnitQuaternion, Vector3, Vector6};
use screw::puma::{Puma560, PumaTool};

const RF: f64 = 1.375;

fn setup() -> (Puma560, [f64; 6], Matrix6<f64>) {
    let puma = Puma560::new(PumaTool::Finger);
    let q = [0.1, -0.3, 0.2, 0.4, 0.5, 0.3];
    let chain = puma.chain();
    let mut data = chain.data();
    let j = chain.jacobian_spatial(&q, &mut data).unwrap();
    let j6 = Matrix6::from_fn(|r, c| j[(r, c)]);
    (puma, q, j6)
}

fn g_s_finger_centre(puma: &Puma560, q: &[f64; 6]) -> Isometry3<f64> {
    let g_sf = puma.fk(q).to_isometry();
    g_sf * Isometry3::from_parts(Translation3::new(-RF, 0.0, 0.0), UnitQuaternion::identity())
}

fn step(q: &[f64; 6], td: &Vector6<f64>, h: f64) -> [f64; 6] {
    let mut o = *q;
    for i in 0..6 {
        o[i] += h * td[i];
    }
    o
}

#[test]
fn pure_rolling_on_the_puma_keeps_the_contact_point_still() {
    let (puma, q, j) = setup();
    let g_sf_c = g_s_finger_centre(&puma, &q);
    let geo = Surface::Sphere { r: RF }.geometry(0.2, -0.4).unwrap();
    let g_flf = frame(&geo.frame, &geo.point);
    let g_slf = g_sf_c * g_flf;
    let g_ps = Isometry3::new(
        Vector3::new(47.0, 14.0, 0.0),
        Vector3::new(0.0, 0.0, std::f64::consts::FRAC_PI_2),
    );
    let xi = Vector6::new(0.0, 0.0, 0.0, 0.3, -0.2, 0.0);
    let td = rolling_joint_rates(&j, &g_ps, &g_slf, &Vector6::zeros(), &xi).unwrap();
    let h = 1e-5;
    let pc = |q: &[f64; 6]| g_s_finger_centre(&puma, q) * nalgebra::Point3::from(geo.point);
    let vel = (pc(&step(&q, &td, h)) - pc(&step(&q, &td, -h))) / (2.0 * h);
    assert!(vel.norm() < 1e-6, "contact point moves at {vel}");
    // Angular velocity in S: R_slf (ω_x, ω_y, 0).
    let r = |q: &[f64; 6]| {
        g_s_finger_centre(&puma, q)
            .rotation
            .to_rotation_matrix()
            .into_inner()
    };
    let rd = (r(&step(&q, &td, h)) - r(&step(&q, &td, -h))) / (2.0 * h);
    let w_hat = rd * r(&q).transpose();
    let w = Vector3::new(w_hat[(2, 1)], w_hat[(0, 2)], w_hat[(1, 0)]);
    let want = g_slf.rotation * Vector3::new(0.3, -0.2, 0.0);
    assert!((w - want).norm() < 1e-6, "{w} vs {want}");
}

#[test]
fn fixed_point_rotation_moves_the_fingertip_with_the_object() {
    let (puma, q, j) = setup();
    let g_ps = Isometry3::new(
        Vector3::new(47.0, 14.0, 0.0),
        Vector3::new(0.0, 0.0, std::f64::consts::FRAC_PI_2),
    );
    let g_slf = g_s_finger_centre(&puma, &q) * Isometry3::translation(RF, 0.0, 0.0);
    // Object turning about the palm's z-axis through (47, 47, 13.25).
    let w = Vector3::new(0.0, 0.0, 0.2);
    let c = Vector3::new(47.0, 47.0, 13.25);
    let v = -w.cross(&c);
    let vpo = Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z);
    let td = rolling_joint_rates(&j, &g_ps, &g_slf, &vpo, &Vector6::zeros()).unwrap();
    let h = 1e-5;
    let tip = |q: &[f64; 6]| (g_ps * puma.fk(q).to_isometry()).translation.vector;
    let vel = (tip(&step(&q, &td, h)) - tip(&step(&q, &td, -h))) / (2.0 * h);
    let p = tip(&q);
    let want = v + w.cross(&p);
    assert!((vel - want).norm() < 1e-6, "{vel} vs {want}");
}
