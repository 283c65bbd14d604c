//! Contact coordinates from geometry and measurement (§5.4, Eq 5.1).

use crate::error::{bad, ContactError, Result};
use nalgebra::{Isometry3, Point3, Rotation3, Translation3, Unit, Vector3};

/// The contact point on the object in the object frame, Eq 5.1:
/// g_ol = g_{s_i o}⁻¹ g_{s_i f} g_{Ff}⁻¹ g_{Fl}, with g_Ff = [I | (r_f, 0, 0)] and the finger's
/// measured contact point p_Fl (from the force sensors) in the finger frame F. Only the origin
/// of g_ol is needed (§5.4), so this returns p̃_ol.
pub fn object_contact_point(
    g_so: &Isometry3<f64>,
    g_sf: &Isometry3<f64>,
    r_f: f64,
    p_fl: &Vector3<f64>,
) -> Vector3<f64> {
    let g_ff = Isometry3::from_parts(
        Translation3::new(r_f, 0.0, 0.0),
        nalgebra::UnitQuaternion::identity(),
    );
    let g = g_so.inverse() * g_sf * g_ff.inverse();
    (g * Point3::from(*p_fl)).coords
}

/// Rotate back by the object's accumulated rotation (§5.4): p_ol = R_ω(θ)ᵀ p̃_ol, the rotation
/// being θ about the unit axis ω. Errors on a zero axis.
pub fn unrotate(p: &Vector3<f64>, axis: &Vector3<f64>, theta: f64) -> Result<Vector3<f64>> {
    let n = axis.norm();
    if !(n.is_finite() && n > 1e-12 && theta.is_finite()) {
        return Err(bad(
            "rotation axis norm",
            n,
            "a non-zero axis and a finite angle",
        ));
    }
    let r = Rotation3::from_axis_angle(&Unit::new_normalize(*axis), theta);
    Ok(r.transpose() * p)
}

/// The object's sphere-chart coordinates of a contact point p_ol (§5.4):
/// u = asin(z_o / r_o), v = atan2(y_o, x_o). The point must lie on the sphere to within
/// `tol` (relative); the poles (x = y = 0) are off the chart (Fig 4.7).
pub fn sphere_coords(p: &Vector3<f64>, r_o: f64, tol: f64) -> Result<(f64, f64)> {
    if !(r_o.is_finite() && r_o > 0.0) {
        return Err(bad("r_o", r_o, "a radius > 0"));
    }
    let dist = p.norm();
    if (dist - r_o).abs() > tol * r_o {
        return Err(ContactError::Projection {
            surface: format!("sphere of radius {r_o}"),
            why: format!("the point is {dist} from the centre (tolerance {tol} relative)"),
        });
    }
    let s = (p.z / r_o).clamp(-1.0, 1.0);
    if p.x.hypot(p.y) < 1e-12 * r_o {
        return Err(ContactError::OffChart {
            surface: "sphere".into(),
            u: s.asin(),
            v: 0.0,
            why: "a pole: the chart (cos u cos v, cos u sin v, sin u) excludes u = ±π/2".into(),
        });
    }
    Ok((s.asin(), p.y.atan2(p.x)))
}

/// The contact angle ψ = atan2(−G_o^x·G_F^y, G_o^x·G_F^x) (§5.4) from the object's Gauss x-axis
/// and the finger's Gauss x- and y-axes, all in one frame. It is the ψ of the contact equations
/// (the rotation R_ψ between the two contact frames, §3.9.3).
pub fn contact_angle(gx_o: &Vector3<f64>, gx_f: &Vector3<f64>, gy_f: &Vector3<f64>) -> f64 {
    (-gx_o.dot(gy_f)).atan2(gx_o.dot(gx_f))
}
