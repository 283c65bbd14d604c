//! The few SE(3) operations this crate needs ([MLS94] §2.4): the adjoint of a rigid motion on
//! twists ξ = (v, ω) and its inverse. (Kept here, minimal, so `contact` builds independently of
//! the `screw` crate's schedule; the conventions are the same: twist (v, ω), wrench (f, τ).)

use nalgebra::{Isometry3, Matrix3, Matrix6, Vector3};

/// ω̂: the skew matrix with ω̂ x = ω × x ([MLS94] §2.2).
pub fn hat3(w: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -w.z, w.y, w.z, 0.0, -w.x, -w.y, w.x, 0.0)
}

/// Ad_g = [[R, p̂R], [0, R]] acting on twists (v, ω) ([MLS94] Eq 2.58; §3.9.2).
pub fn adjoint(g: &Isometry3<f64>) -> Matrix6<f64> {
    let r = g.rotation.to_rotation_matrix().into_inner();
    let p = g.translation.vector;
    let mut a = Matrix6::zeros();
    a.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
    a.fixed_view_mut::<3, 3>(0, 3).copy_from(&(hat3(&p) * r));
    a.fixed_view_mut::<3, 3>(3, 3).copy_from(&r);
    a
}

/// Ad_g⁻¹ = Ad_{g⁻¹} = [[Rᵀ, −Rᵀp̂], [0, Rᵀ]] ([MLS94] §2.4).
pub fn adjoint_inv(g: &Isometry3<f64>) -> Matrix6<f64> {
    let rt = g.rotation.to_rotation_matrix().into_inner().transpose();
    let p = g.translation.vector;
    let mut a = Matrix6::zeros();
    a.fixed_view_mut::<3, 3>(0, 0).copy_from(&rt);
    a.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-rt * hat3(&p)));
    a.fixed_view_mut::<3, 3>(3, 3).copy_from(&rt);
    a
}

/// An isometry from a rotation matrix (columns = the frame's axes) and an origin. The matrix is
/// re-orthonormalised, so a frame built from computed Gauss axes is exact to rounding.
pub fn frame(r: &Matrix3<f64>, p: &Vector3<f64>) -> Isometry3<f64> {
    let rot = nalgebra::Rotation3::from_matrix(r);
    Isometry3::from_parts(
        nalgebra::Translation3::from(*p),
        nalgebra::UnitQuaternion::from_rotation_matrix(&rot),
    )
}
