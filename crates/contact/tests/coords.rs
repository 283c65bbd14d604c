#![allow(clippy::unwrap_used, clippy::expect_used)]
//! §5.4: object contact coordinates from the finger's pose and its measured contact point.

use contact::coords::{contact_angle, object_contact_point, sphere_coords, unrotate};
use contact::rolling::ContactPair;
use nalgebra::{Isometry3, Rotation3, Translation3, UnitQuaternion, Vector3};

#[test]
fn eq_5_1_recovers_the_contact_coordinates() {
    let (rf, ro) = (1.375, 4.25);
    let pair = ContactPair::sphere_sphere(rf, ro).unwrap();
    let state = [0.2, -0.4, 0.3, 1.2, 0.5];
    let g_of = pair.relative_pose(&state).unwrap(); // finger centre frame F in O
    let g_so = Isometry3::new(Vector3::new(33.0, 0.0, 13.25), Vector3::new(0.0, 0.0, 0.4));
    let g_ff = Isometry3::from_parts(Translation3::new(rf, 0.0, 0.0), UnitQuaternion::identity());
    let g_sf = g_so * g_of * g_ff; // the fingertip frame from forward kinematics
    let p_fl = pair.finger.geometry(state[0], state[1]).unwrap().point; // sensed, in F
    let p = object_contact_point(&g_so, &g_sf, rf, &p_fl);
    let (u, v) = sphere_coords(&p, ro, 1e-9).unwrap();
    assert!(
        (u - state[2]).abs() < 1e-12 && (v - state[3]).abs() < 1e-12,
        "{u} {v}"
    );
    // ψ from the Gauss frames, all in O.
    let go = pair.object.geometry(u, v).unwrap().frame;
    let gf = g_of.rotation.to_rotation_matrix()
        * pair.finger.geometry(state[0], state[1]).unwrap().frame;
    let psi = contact_angle(
        &go.column(0).into_owned(),
        &gf.column(0).into_owned(),
        &gf.column(1).into_owned(),
    );
    assert!((psi - state[4]).abs() < 1e-12, "{psi}");
}

#[test]
fn rotating_back_by_the_objects_rotation() {
    let axis = Vector3::new(1.0, 1.0, 1.0);
    let theta = 0.4;
    let p_true = Vector3::new(0.0, -4.25, 0.0);
    // The object turned by θ about ω while g_so in Eq 5.1 stayed fixed: p̃ = R p.
    let r = Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), theta);
    let p = unrotate(&(r * p_true), &axis, theta).unwrap();
    assert!((p - p_true).norm() < 1e-12);
    assert!(unrotate(&p, &Vector3::zeros(), 1.0).is_err());
}

#[test]
fn poles_and_points_off_the_ball_are_errors() {
    assert!(sphere_coords(&Vector3::new(0.0, 0.0, 4.25), 4.25, 1e-6).is_err());
    assert!(sphere_coords(&Vector3::new(5.0, 0.0, 0.0), 4.25, 1e-6).is_err());
    let (u, v) = sphere_coords(&Vector3::new(0.0, -4.25, 0.0), 4.25, 1e-6).unwrap();
    assert!(u.abs() < 1e-15 && (v + std::f64::consts::FRAC_PI_2).abs() < 1e-15);
}
