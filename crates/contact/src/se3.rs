//! The SE(3) operations this crate uses: the `screw` crate's adjoints and ω̂ (twists (v, ω),
//! wrenches (f, τ); [MLS94] §2.4), plus a frame-from-axes helper.

pub use screw::se3::{adjoint, adjoint_inv, hat3};

use nalgebra::{Isometry3, Matrix3, Vector3};

/// An isometry from a rotation matrix (columns = the frame's axes) and an origin. The matrix is
/// re-orthonormalised, so a frame built from computed Gauss axes is exact to rounding.
pub fn frame(r: &Matrix3<f64>, p: &Vector3<f64>) -> Isometry3<f64> {
    let rot = nalgebra::Rotation3::from_matrix(r);
    Isometry3::from_parts(
        nalgebra::Translation3::from(*p),
        nalgebra::UnitQuaternion::from_rotation_matrix(&rot),
    )
}
