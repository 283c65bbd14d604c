//! so(3) and se(3): hat and vee, Rodrigues' formula and its inverse, exponential and logarithm
//! of twists, the adjoint, twists and wrenches, joint twists (Eq 3.13), body and spatial
//! velocities ([MLS94] §2.2–2.4, §3.2, §5.1; [D] §3.5).
//!
//! **Ordering.** A twist is ξ = (v, ω): the first three entries are the linear part v, the last
//! three the angular part ω ([MLS94] order; Lynch–Park put ω first). A wrench is F = (f, τ).
//! With that order the adjoint is Ad_g = [[R, p̂R], [0, R]].
//!
//! Rigid motions at the boundary are [`Isometry3<f64>`]; [`isometry_from_matrix`] checks a 4×4
//! homogeneous matrix and turns it into one, [`to_matrix4`] goes back.

use crate::error::{Result, ScrewError};
use nalgebra::{
    Isometry3, Matrix3, Matrix4, Matrix6, Rotation3, Translation3, UnitQuaternion, Vector3, Vector6,
};

// ---------------------------------------------------------------------------------------------
// so(3)
// ---------------------------------------------------------------------------------------------

/// The skew-symmetric matrix ω̂ with ω̂ x = ω × x ([MLS94] Eq 2.9).
#[inline]
pub fn hat3(w: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -w.z, w.y, w.z, 0.0, -w.x, -w.y, w.x, 0.0)
}

/// The inverse of [`hat3`]: the vector of a skew-symmetric matrix. Only the skew part is read
/// (ω = vee((M − Mᵀ)/2)), so a matrix that is nearly skew gives the nearest ω.
#[inline]
pub fn vee3(m: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(
        0.5 * (m[(2, 1)] - m[(1, 2)]),
        0.5 * (m[(0, 2)] - m[(2, 0)]),
        0.5 * (m[(1, 0)] - m[(0, 1)]),
    )
}

/// sin θ / θ, exact near 0.
#[inline]
fn sinc(t: f64) -> f64 {
    if t.abs() < 1e-4 {
        let t2 = t * t;
        1.0 - t2 / 6.0 + t2 * t2 / 120.0
    } else {
        t.sin() / t
    }
}

/// (1 − cos θ) / θ², exact near 0 (computed as 2 sin²(θ/2)/θ², no cancellation).
#[inline]
fn one_minus_cos_over_t2(t: f64) -> f64 {
    let h = 0.5 * sinc(0.5 * t);
    2.0 * h * h
}

/// (θ − sin θ) / θ³, exact near 0.
#[inline]
fn t_minus_sin_over_t3(t: f64) -> f64 {
    if t.abs() < 2e-2 {
        let t2 = t * t;
        1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0
    } else {
        (t - t.sin()) / (t * t * t)
    }
}

/// Rodrigues' formula: exp(ω̂) = I + (sin θ/θ) ω̂ + ((1 − cos θ)/θ²) ω̂², θ = |ω|
/// ([MLS94] Eq 2.14; [D] §3.5). ω need not be a unit vector: it is the axis times the angle.
/// Exact for θ → 0.
pub fn exp_so3(w: &Vector3<f64>) -> Matrix3<f64> {
    let t = w.norm();
    let wh = hat3(w);
    Matrix3::identity() + wh * sinc(t) + wh * wh * one_minus_cos_over_t2(t)
}

/// Rodrigues' formula for a unit axis ω and an angle θ: I + sin θ ω̂ + (1 − cos θ) ω̂²
/// ([MLS94] Eq 2.14). The axis is not normalised here.
#[inline]
pub fn exp_so3_axis_angle(axis: &Vector3<f64>, theta: f64) -> Matrix3<f64> {
    let (s, c) = theta.sin_cos();
    let wh = hat3(axis);
    Matrix3::identity() + wh * s + wh * wh * (1.0 - c)
}

/// The logarithm of a rotation ([MLS94] §2.2, Prop 2.5): the vector ω = θ ω̄ with exp_so3(ω) = R
/// and θ ∈ [0, π]. θ = atan2(|vee(R − Rᵀ)|/2, (tr R − 1)/2) is accurate over the whole range;
/// for θ > π/2 the axis comes from the symmetric part (R + Rᵀ)/2 − cos θ I = (1 − cos θ) ω̄ω̄ᵀ,
/// so it stays exact at θ = π (where the skew part vanishes); its sign is taken from the skew
/// part. At θ = π exactly, ω and −ω are both logarithms; this returns the one whose largest
/// component is positive. R is assumed to be a rotation (see [`check_rotation`]).
pub fn log_so3(r: &Matrix3<f64>) -> Vector3<f64> {
    let a = vee3(r); // = sin θ · ω̄
    let s = a.norm();
    let c = ((r.trace() - 1.0) * 0.5).clamp(-1.0, 1.0);
    let theta = s.atan2(c);
    if c >= 0.0 {
        // θ ∈ [0, π/2]: ω = a θ / sin θ; θ/s is well conditioned (θ = atan(s/c)).
        let k = if s < 1e-8 {
            // θ/sin θ ≈ 1 + θ²/6 ; θ ≈ s here
            1.0 + s * s / 6.0
        } else {
            theta / s
        };
        a * k
    } else {
        let sym = (r + r.transpose()) * 0.5 - Matrix3::identity() * c;
        // column with the largest diagonal entry: (1 − c) ω̄_k ω̄
        let mut k = 0;
        for i in 1..3 {
            if sym[(i, i)] > sym[(k, k)] {
                k = i;
            }
        }
        let col: Vector3<f64> = sym.column(k).into();
        let n = col.norm();
        if n == 0.0 {
            // cannot happen for a rotation with c < 0; fall back on the skew part
            return if s > 0.0 {
                a * (theta / s)
            } else {
                Vector3::zeros()
            };
        }
        let mut axis = col / n;
        if axis.dot(&a) < 0.0 {
            axis = -axis;
        }
        axis * theta
    }
}

/// Check that a 3×3 matrix is a rotation: RᵀR = I within `tol` (max-abs) and det R > 0.
pub fn check_rotation(r: &Matrix3<f64>, tol: f64) -> Result<()> {
    if r.iter().any(|x| !x.is_finite()) {
        return Err(ScrewError::NotFinite {
            what: "rotation matrix".into(),
        });
    }
    let e = (r.transpose() * r - Matrix3::identity()).abs().max();
    if e > tol {
        return Err(ScrewError::NotRigid {
            what: format!("R^T R differs from I by {e:.3e} (R is not orthogonal)"),
            tol,
        });
    }
    let d = r.determinant();
    if d <= 0.0 {
        return Err(ScrewError::NotRigid {
            what: format!("det R = {d:.6} (a reflection, expected +1)"),
            tol,
        });
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// se(3)
// ---------------------------------------------------------------------------------------------

/// The 4×4 matrix ξ̂ = [[ω̂, v], [0, 0]] of a twist ξ = (v, ω) ([MLS94] Eq 2.29).
pub fn hat6(xi: &Vector6<f64>) -> Matrix4<f64> {
    let w = Vector3::new(xi[3], xi[4], xi[5]);
    let wh = hat3(&w);
    let mut m = Matrix4::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&wh);
    m[(0, 3)] = xi[0];
    m[(1, 3)] = xi[1];
    m[(2, 3)] = xi[2];
    m
}

/// The inverse of [`hat6`]: (v, ω) of ξ̂ (the skew part of the upper-left block is read).
pub fn vee6(m: &Matrix4<f64>) -> Vector6<f64> {
    let r: Matrix3<f64> = m.fixed_view::<3, 3>(0, 0).into();
    let w = vee3(&r);
    Vector6::new(m[(0, 3)], m[(1, 3)], m[(2, 3)], w.x, w.y, w.z)
}

/// The rotation and translation of exp(ξ̂) as a matrix pair (no quaternion), ξ = (v, ω) with
/// θ = |ω| absorbed: p = (I + ((1 − cos θ)/θ²) ω̂ + ((θ − sin θ)/θ³) ω̂²) v
/// ([MLS94] Prop 2.9 written for a non-unit ω; [LP17] Eq 3.88). Exact near θ = 0.
pub fn exp_se3_parts(xi: &Vector6<f64>) -> (Matrix3<f64>, Vector3<f64>) {
    let v = Vector3::new(xi[0], xi[1], xi[2]);
    let w = Vector3::new(xi[3], xi[4], xi[5]);
    let t = w.norm();
    let wh = hat3(&w);
    let wh2 = wh * wh;
    let r = Matrix3::identity() + wh * sinc(t) + wh2 * one_minus_cos_over_t2(t);
    let vm = Matrix3::identity() + wh * one_minus_cos_over_t2(t) + wh2 * t_minus_sin_over_t3(t);
    (r, vm * v)
}

/// The exponential of a twist, exp(ξ̂) ∈ SE(3), ξ = (v, ω) in [MLS94] order (Eq 2.36 / Prop 2.9).
/// For a joint twist ξ and angle θ call `exp_se3(&(xi * theta))` or [`Twist::exp`].
pub fn exp_se3(xi: &Vector6<f64>) -> Isometry3<f64> {
    let (r, p) = exp_se3_parts(xi);
    isometry_from_parts(&r, &p)
}

/// The logarithm of a rigid motion: ξ = (v, ω) with exp(ξ̂) = g and |ω| ∈ [0, π]
/// ([MLS94] Prop 2.9 proof; [LP17] §3.3.3.2). ω = log_so3(R), v = V⁻¹ p with
/// V⁻¹ = I − ½ω̂ + (1/θ²)(1 − (θ/2) cot(θ/2)) ω̂², exact near θ = 0 and regular at θ = π.
pub fn log_se3(g: &Isometry3<f64>) -> Vector6<f64> {
    let r = g.rotation.to_rotation_matrix().into_inner();
    let p = g.translation.vector;
    log_se3_parts(&r, &p)
}

/// [`log_se3`] on a rotation matrix and a translation.
pub fn log_se3_parts(r: &Matrix3<f64>, p: &Vector3<f64>) -> Vector6<f64> {
    let w = log_so3(r);
    let t = w.norm();
    let wh = hat3(&w);
    let k = if t < 1e-3 {
        let t2 = t * t;
        1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0
    } else {
        let h = 0.5 * t;
        (1.0 - h * h.cos() / h.sin()) / (t * t)
    };
    let vinv = Matrix3::identity() - wh * 0.5 + wh * wh * k;
    let v = vinv * p;
    Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z)
}

/// An [`Isometry3`] from a rotation matrix and a translation (the rotation is assumed valid).
pub fn isometry_from_parts(r: &Matrix3<f64>, p: &Vector3<f64>) -> Isometry3<f64> {
    let rot = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*r));
    Isometry3::from_parts(Translation3::from(*p), rot)
}

/// The 4×4 homogeneous matrix of a rigid motion.
pub fn to_matrix4(g: &Isometry3<f64>) -> Matrix4<f64> {
    g.to_homogeneous()
}

/// Default tolerance for [`isometry_from_matrix`]: max-abs error of RᵀR − I and of the last row.
pub const RIGID_TOL: f64 = 1e-6;

/// Check a 4×4 homogeneous matrix and convert it: the upper-left block must be a rotation
/// (RᵀR = I within `tol`, det +1), the last row (0, 0, 0, 1), all entries finite. Errors say
/// which condition failed and by how much.
pub fn isometry_from_matrix(m: &Matrix4<f64>, tol: f64) -> Result<Isometry3<f64>> {
    if m.iter().any(|x| !x.is_finite()) {
        return Err(ScrewError::NotFinite {
            what: "4x4 pose matrix".into(),
        });
    }
    let last = [m[(3, 0)], m[(3, 1)], m[(3, 2)], m[(3, 3)] - 1.0];
    let e = last.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    if e > tol {
        return Err(ScrewError::NotRigid {
            what: format!(
                "last row is ({}, {}, {}, {}), expected (0, 0, 0, 1)",
                m[(3, 0)],
                m[(3, 1)],
                m[(3, 2)],
                m[(3, 3)]
            ),
            tol,
        });
    }
    let r: Matrix3<f64> = m.fixed_view::<3, 3>(0, 0).into();
    check_rotation(&r, tol)?;
    let p = Vector3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]);
    Ok(isometry_from_parts(&r, &p))
}

/// The adjoint Ad_g = [[R, p̂R], [0, R]] for twists ξ = (v, ω) ([MLS94] Eq 2.58):
/// Ad_g ξ = (g ξ̂ g⁻¹)∨.
pub fn adjoint(g: &Isometry3<f64>) -> Matrix6<f64> {
    let r = g.rotation.to_rotation_matrix().into_inner();
    adjoint_parts(&r, &g.translation.vector)
}

/// [`adjoint`] on a rotation matrix and a translation.
pub fn adjoint_parts(r: &Matrix3<f64>, p: &Vector3<f64>) -> Matrix6<f64> {
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(r);
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(r);
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(hat3(p) * r));
    m
}

/// The inverse adjoint Ad_g⁻¹ = Ad_{g⁻¹} = [[Rᵀ, −Rᵀp̂], [0, Rᵀ]] ([MLS94] Eq 2.59), formed
/// directly, without inverting a 6×6.
pub fn adjoint_inv(g: &Isometry3<f64>) -> Matrix6<f64> {
    let r = g.rotation.to_rotation_matrix().into_inner();
    adjoint_inv_parts(&r, &g.translation.vector)
}

/// [`adjoint_inv`] on a rotation matrix and a translation.
pub fn adjoint_inv_parts(r: &Matrix3<f64>, p: &Vector3<f64>) -> Matrix6<f64> {
    let rt = r.transpose();
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&rt);
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(&rt);
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-rt * hat3(p)));
    m
}

/// The Lie bracket matrix ad_ξ = [[ω̂, v̂], [0, ω̂]] of se(3): ad_ξ η = [ξ, η]
/// = (ξ̂η̂ − η̂ξ̂)∨ ([MLS94] §2.4 exercise; [LP17] Def 8.2 in (v, ω) order).
pub fn ad_se3(xi: &Vector6<f64>) -> Matrix6<f64> {
    let v = Vector3::new(xi[0], xi[1], xi[2]);
    let w = Vector3::new(xi[3], xi[4], xi[5]);
    let wh = hat3(&w);
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&wh);
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(&wh);
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(&hat3(&v));
    m
}

// ---------------------------------------------------------------------------------------------
// Twists and wrenches
// ---------------------------------------------------------------------------------------------

/// A twist ξ = (v, ω) ([MLS94] §2.3; [D] §3.5). As a velocity it is a spatial or body velocity;
/// as a joint it generates exp(ξ̂θ).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Twist {
    /// Linear part v.
    pub v: Vector3<f64>,
    /// Angular part ω.
    pub w: Vector3<f64>,
}

impl Twist {
    /// A twist from its linear and angular parts.
    pub fn new(v: Vector3<f64>, w: Vector3<f64>) -> Self {
        Twist { v, w }
    }

    /// The zero twist.
    pub fn zero() -> Self {
        Twist {
            v: Vector3::zeros(),
            w: Vector3::zeros(),
        }
    }

    /// From ξ = (v, ω).
    pub fn from_vector(xi: &Vector6<f64>) -> Self {
        Twist {
            v: Vector3::new(xi[0], xi[1], xi[2]),
            w: Vector3::new(xi[3], xi[4], xi[5]),
        }
    }

    /// As ξ = (v, ω).
    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(self.v.x, self.v.y, self.v.z, self.w.x, self.w.y, self.w.z)
    }

    /// ξ̂ (4×4).
    pub fn hat(&self) -> Matrix4<f64> {
        hat6(&self.to_vector())
    }

    /// exp(ξ̂θ) ([MLS94] Prop 2.9).
    pub fn exp(&self, theta: f64) -> Isometry3<f64> {
        exp_se3(&(self.to_vector() * theta))
    }

    /// Ad_g ξ: the twist seen from the frame g maps into ([MLS94] Eq 2.58).
    pub fn transformed(&self, g: &Isometry3<f64>) -> Twist {
        let w = g.rotation * self.w;
        let v = g.rotation * self.v + g.translation.vector.cross(&w);
        Twist { v, w }
    }

    /// The pitch h = ωᵀv / |ω|² (∞ for a pure translation) ([MLS94] §2.3.2).
    pub fn pitch(&self) -> f64 {
        let n2 = self.w.norm_squared();
        if n2 == 0.0 {
            f64::INFINITY
        } else {
            self.w.dot(&self.v) / n2
        }
    }
}

/// A wrench F = (f, τ): force then moment, in [MLS94] order (§5.1), dual to the twist (v, ω):
/// the power is Fᵀξ.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Wrench {
    /// Force f.
    pub f: Vector3<f64>,
    /// Moment τ.
    pub tau: Vector3<f64>,
}

impl Wrench {
    /// A wrench from its force and moment.
    pub fn new(f: Vector3<f64>, tau: Vector3<f64>) -> Self {
        Wrench { f, tau }
    }

    /// From F = (f, τ).
    pub fn from_vector(x: &Vector6<f64>) -> Self {
        Wrench {
            f: Vector3::new(x[0], x[1], x[2]),
            tau: Vector3::new(x[3], x[4], x[5]),
        }
    }

    /// As F = (f, τ).
    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(
            self.f.x, self.f.y, self.f.z, self.tau.x, self.tau.y, self.tau.z,
        )
    }

    /// The same wrench written in frame a, given g_ab and the wrench in frame b:
    /// F_a = Ad_{g_ab}⁻ᵀ F_b = (R f, p × R f + R τ) ([MLS94] Eq 5.3).
    pub fn transformed(&self, g_ab: &Isometry3<f64>) -> Wrench {
        let f = g_ab.rotation * self.f;
        let tau = g_ab.translation.vector.cross(&f) + g_ab.rotation * self.tau;
        Wrench { f, tau }
    }

    /// The power Fᵀξ against a twist.
    pub fn power(&self, xi: &Twist) -> f64 {
        self.f.dot(&xi.v) + self.tau.dot(&xi.w)
    }
}

/// The twist of a revolute joint with unit axis ω through the point q: ξ = (−ω × q, ω)
/// (Eq 3.13; [MLS94] Eq 3.13). Errors if ω is not a unit vector (within 1e-9).
pub fn revolute_twist(w: &Vector3<f64>, q: &Vector3<f64>) -> Result<Twist> {
    if w.iter().chain(q.iter()).any(|x| !x.is_finite()) {
        return Err(ScrewError::NotFinite {
            what: "revolute joint axis or point".into(),
        });
    }
    let n = w.norm();
    if (n - 1.0).abs() > 1e-9 {
        return Err(ScrewError::BadAxis {
            joint: 0,
            what: format!("revolute axis must be a unit vector, |ω| = {n}"),
        });
    }
    Ok(Twist {
        v: -w.cross(q),
        w: *w,
    })
}

/// The twist of a prismatic joint along the unit direction v: ξ = (v, 0) (Eq 3.13;
/// [MLS94] Eq 3.13). Errors if v is not a unit vector (within 1e-9).
pub fn prismatic_twist(v: &Vector3<f64>) -> Result<Twist> {
    if v.iter().any(|x| !x.is_finite()) {
        return Err(ScrewError::NotFinite {
            what: "prismatic joint direction".into(),
        });
    }
    let n = v.norm();
    if (n - 1.0).abs() > 1e-9 {
        return Err(ScrewError::BadAxis {
            joint: 0,
            what: format!("prismatic direction must be a unit vector, |v| = {n}"),
        });
    }
    Ok(Twist {
        v: *v,
        w: Vector3::zeros(),
    })
}

/// The spatial velocity V^s = (ġ g⁻¹)∨ of a motion g(t) with derivative ġ ([MLS94] Eq 2.53).
pub fn spatial_velocity(g: &Matrix4<f64>, gdot: &Matrix4<f64>) -> Twist {
    let r: Matrix3<f64> = g.fixed_view::<3, 3>(0, 0).into();
    let p = Vector3::new(g[(0, 3)], g[(1, 3)], g[(2, 3)]);
    let rd: Matrix3<f64> = gdot.fixed_view::<3, 3>(0, 0).into();
    let pd = Vector3::new(gdot[(0, 3)], gdot[(1, 3)], gdot[(2, 3)]);
    // ġ g⁻¹ = [[Ṙ Rᵀ, −Ṙ Rᵀ p + ṗ], [0, 0]]
    let wh = rd * r.transpose();
    let w = vee3(&wh);
    let v = pd - wh * p;
    Twist { v, w }
}

/// The body velocity V^b = (g⁻¹ ġ)∨ ([MLS94] Eq 2.55).
pub fn body_velocity(g: &Matrix4<f64>, gdot: &Matrix4<f64>) -> Twist {
    let r: Matrix3<f64> = g.fixed_view::<3, 3>(0, 0).into();
    let rd: Matrix3<f64> = gdot.fixed_view::<3, 3>(0, 0).into();
    let pd = Vector3::new(gdot[(0, 3)], gdot[(1, 3)], gdot[(2, 3)]);
    // g⁻¹ ġ = [[Rᵀ Ṙ, Rᵀ ṗ], [0, 0]]
    let w = vee3(&(r.transpose() * rd));
    let v = r.transpose() * pd;
    Twist { v, w }
}

/// The spatial velocity from the body velocity: V^s = Ad_g V^b ([MLS94] Eq 2.57).
pub fn body_to_spatial(g: &Isometry3<f64>, vb: &Twist) -> Twist {
    vb.transformed(g)
}

/// The body velocity from the spatial velocity: V^b = Ad_g⁻¹ V^s ([MLS94] Eq 2.57).
pub fn spatial_to_body(g: &Isometry3<f64>, vs: &Twist) -> Twist {
    vs.transformed(&g.inverse())
}
