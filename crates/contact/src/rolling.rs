//! Montana's contact equations (Eq 3.25; [Mon88]; [MLS94] §5.2.2) for any pair of surfaces,
//! and the rolling control fields as `lie` vector fields (Eq 4.4, Eq 5.2, Eq 5.3).
//!
//! State α = (u_f, v_f, u_o, v_o, ψ): the contact point on the finger's chart, on the object's
//! chart, and the contact angle. Input: the relative body velocity of the finger's local
//! contact frame with respect to the object's, V^b_{l_o l_f} = (v_x, v_y, v_z, ω_x, ω_y, ω_z),
//! expressed in l_f (§3.9.4, Eq 3.27). The local frames are the Gauss frames at the contact,
//! related by g_{l_o l_f} = (R_ψ, 0), R_ψ = [[cos ψ, −sin ψ, 0], [−sin ψ, −cos ψ, 0], [0, 0, −1]].
//!
//! α̇_f = M_f⁻¹ (K_f + K̃_o)⁻¹ ([−ω_y, ω_x]ᵀ − K̃_o [v_x, v_y]ᵀ)
//! α̇_o = M_o⁻¹ R_ψ (K_f + K̃_o)⁻¹ ([−ω_y, ω_x]ᵀ + K_f [v_x, v_y]ᵀ)
//! ψ̇ = ω_z + T_f M_f α̇_f + T_o M_o α̇_o,   v_z = 0,   K̃_o = R_ψ K_o R_ψ (2×2 R_ψ).

use crate::error::{ContactError, Result};
use crate::se3::frame;
use crate::surface::Surface;
use lie::expr::Scalar;
use lie::field::CodeSystem;
use lie::system::System;
use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion};

type M2<S> = [[S; 2]; 2];

/// The state names used for every contact pair (as in `lie`'s built-in systems).
pub const STATE_NAMES: [&str; 5] = ["u_f", "v_f", "u_o", "v_o", "psi"];

fn mm<S: Scalar>(a: &M2<S>, b: &M2<S>) -> M2<S> {
    let e =
        |i: usize, j: usize| a[i][0].clone() * b[0][j].clone() + a[i][1].clone() * b[1][j].clone();
    [[e(0, 0), e(0, 1)], [e(1, 0), e(1, 1)]]
}
fn mv<S: Scalar>(a: &M2<S>, v: &[S; 2]) -> [S; 2] {
    [
        a[0][0].clone() * v[0].clone() + a[0][1].clone() * v[1].clone(),
        a[1][0].clone() * v[0].clone() + a[1][1].clone() * v[1].clone(),
    ]
}
/// Solve M a = z for upper-triangular M.
fn upper_solve<S: Scalar>(m: &M2<S>, z: &[S; 2]) -> [S; 2] {
    let a2 = z[1].clone() / m[1][1].clone();
    let a1 = (z[0].clone() - m[0][1].clone() * a2.clone()) / m[0][0].clone();
    [a1, a2]
}

/// Eq 3.25 over any scalar, from the two surfaces' M, K, T at the contact, ψ, and the
/// relative velocity (v_x, v_y, v_z, ω_x, ω_y, ω_z) (v_z is ignored: rigid contact keeps
/// v_z = 0). Returns (u̇_f, v̇_f, u̇_o, v̇_o, ψ̇) and det(K_f + K̃_o).
#[allow(clippy::type_complexity)]
pub fn contact_equations<S: Scalar>(
    finger: (&M2<S>, &M2<S>, &[S; 2]),
    object: (&M2<S>, &M2<S>, &[S; 2]),
    psi: S,
    vel: &[S; 6],
) -> ([S; 5], S) {
    let (mf, kf, tf) = finger;
    let (mo, ko, to) = object;
    let (c, s) = (psi.clone().cos(), psi.sin());
    let r: M2<S> = [[c.clone(), -s.clone()], [-s, -c]];
    let kot = mm(&mm(&r, ko), &r);
    let a: M2<S> = [
        [
            kf[0][0].clone() + kot[0][0].clone(),
            kf[0][1].clone() + kot[0][1].clone(),
        ],
        [
            kf[1][0].clone() + kot[1][0].clone(),
            kf[1][1].clone() + kot[1][1].clone(),
        ],
    ];
    let det = a[0][0].clone() * a[1][1].clone() - a[0][1].clone() * a[1][0].clone();
    let inv_det = S::cst(1.0) / det.clone();
    let ainv: M2<S> = [
        [
            a[1][1].clone() * inv_det.clone(),
            -(a[0][1].clone() * inv_det.clone()),
        ],
        [
            -(a[1][0].clone() * inv_det.clone()),
            a[0][0].clone() * inv_det,
        ],
    ];
    let w = [-vel[4].clone(), vel[3].clone()];
    let vv = [vel[0].clone(), vel[1].clone()];
    let kv_o = mv(&kot, &vv);
    let kv_f = mv(kf, &vv);
    let bf = [
        w[0].clone() - kv_o[0].clone(),
        w[1].clone() - kv_o[1].clone(),
    ];
    let bo = [
        w[0].clone() + kv_f[0].clone(),
        w[1].clone() + kv_f[1].clone(),
    ];
    let zf = mv(&ainv, &bf); // = M_f α̇_f
    let zo = mv(&r, &mv(&ainv, &bo)); // = M_o α̇_o
    let af = upper_solve(mf, &zf);
    let ao = upper_solve(mo, &zo);
    let psid = vel[5].clone()
        + tf[0].clone() * zf[0].clone()
        + tf[1].clone() * zf[1].clone()
        + to[0].clone() * zo[0].clone()
        + to[1].clone() * zo[1].clone();
    let [af0, af1] = af;
    let [ao0, ao1] = ao;
    ([af0, af1, ao0, ao1, psid], det)
}

/// M, K, T of a surface at (u, v): the closed form where the chart has one (sphere, plane,
/// cylinder; as §4.2 prints them), else from the chart's exact derivatives.
#[allow(clippy::type_complexity)]
pub fn mkt<S: Scalar>(s: &Surface, u: S, v: S) -> (M2<S>, M2<S>, [S; 2]) {
    if let Some(x) = s.closed_form(u.clone(), v.clone()) {
        return x;
    }
    let g = s.geometry_generic(u, v);
    (g.m, g.k, g.t)
}

/// R_ψ of §3.9.3 as a 3×3 rotation: the orientation of l_f relative to l_o (and of l_o
/// relative to l_f: it is symmetric and its own inverse).
pub fn r_psi(psi: f64) -> Matrix3<f64> {
    let (s, c) = psi.sin_cos();
    Matrix3::new(c, -s, 0.0, -s, -c, 0.0, 0.0, 0.0, -1.0)
}

/// A finger surface touching an object surface (the model; states are passed in).
#[derive(Debug, Clone, PartialEq)]
pub struct ContactPair {
    /// The finger's surface, in the finger frame F.
    pub finger: Surface,
    /// The object's surface, in the object frame O.
    pub object: Surface,
}

impl ContactPair {
    /// A pair of surfaces (parameters checked).
    pub fn new(finger: Surface, object: Surface) -> Result<Self> {
        finger.validate()?;
        object.validate()?;
        Ok(Self { finger, object })
    }

    /// Sphere (finger, radius r_f) on a plane (§4.2, §5.8).
    pub fn sphere_plane(r_f: f64) -> Result<Self> {
        Self::new(Surface::Sphere { r: r_f }, Surface::Plane)
    }

    /// Sphere (finger, radius r_f) on a sphere (object, radius r_o) (§5.8).
    pub fn sphere_sphere(r_f: f64, r_o: f64) -> Result<Self> {
        Self::new(Surface::Sphere { r: r_f }, Surface::Sphere { r: r_o })
    }

    /// Eq 3.25, numerically: (u̇_f, v̇_f, u̇_o, v̇_o, ψ̇) at `state` for the relative velocity
    /// `vel` = (v_x, v_y, v_z, ω_x, ω_y, ω_z). Errors off either chart and where
    /// K_f + K̃_o is singular.
    pub fn rates(&self, state: &[f64; 5], vel: &[f64; 6]) -> Result<[f64; 5]> {
        self.finger.check(state[0], state[1])?;
        self.object.check(state[2], state[3])?;
        if !state[4].is_finite() || vel.iter().any(|x| !x.is_finite()) {
            return Err(ContactError::Input(format!(
                "state {state:?} and velocity {vel:?} must be finite"
            )));
        }
        let (mf, kf, tf) = mkt(&self.finger, state[0], state[1]);
        let (mo, ko, to) = mkt(&self.object, state[2], state[3]);
        let (out, det) = contact_equations((&mf, &kf, &tf), (&mo, &ko, &to), state[4], vel);
        let scale = kf
            .iter()
            .chain(ko.iter())
            .flatten()
            .map(|x| x.abs())
            .fold(0.0, f64::max)
            .powi(2);
        if det.abs().partial_cmp(&(1e-12 * scale.max(1e-300))) != Some(std::cmp::Ordering::Greater)
            || out.iter().any(|x| !x.is_finite())
        {
            return Err(ContactError::CurvatureSingular {
                det,
                at: format!("{state:?}"),
            });
        }
        Ok(out)
    }

    /// The local contact frames at `state`: (g_{o l_o}, g_{f l_f}), the Gauss frames at the
    /// contact point on each body (§3.9.3 "Object Frames").
    pub fn contact_frames(&self, state: &[f64; 5]) -> Result<(Isometry3<f64>, Isometry3<f64>)> {
        let go = self.object.geometry(state[2], state[3])?;
        let gf = self.finger.geometry(state[0], state[1])?;
        Ok((frame(&go.frame, &go.point), frame(&gf.frame, &gf.point)))
    }

    /// The finger's pose in the object frame, g_of = g_{o l_o} (R_ψ, 0) g_{f l_f}⁻¹, that puts
    /// the two surfaces in contact at `state`.
    pub fn relative_pose(&self, state: &[f64; 5]) -> Result<Isometry3<f64>> {
        let (g_olo, g_flf) = self.contact_frames(state)?;
        let rp = Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(
                r_psi(state[4]),
            )),
        );
        Ok(g_olo * rp * g_flf.inverse())
    }

    /// The pure-rolling system: g1 = the field of ω_x, g2 = that of ω_y (v_x = v_y = ω_z = 0),
    /// as a `lie::System` whose fields are exact expressions, so brackets and SUPCI apply.
    /// For the sphere on a plane this is Eq 5.2's g1, g2 (Eq 4.4 for r_f = 1); for a sphere on
    /// a sphere, Eq 5.3's g1, g2.
    pub fn rolling_system(&self, name: &str) -> Result<System> {
        let code = PairCode {
            pair: self,
            inputs: vec![[0, 0, 0, 1, 0, 0], [0, 0, 0, 0, 1, 0]],
        };
        System::from_code(name, &STATE_NAMES, &code).map_err(|e| ContactError::Lie(e.to_string()))
    }

    /// All five fields of Eq 4.4 (inputs v_x, v_y, ω_x, ω_y, ω_z, in that order) as a
    /// `lie::System`.
    pub fn full_system(&self, name: &str) -> Result<System> {
        let code = PairCode {
            pair: self,
            inputs: vec![
                [1, 0, 0, 0, 0, 0],
                [0, 1, 0, 0, 0, 0],
                [0, 0, 0, 1, 0, 0],
                [0, 0, 0, 0, 1, 0],
                [0, 0, 0, 0, 0, 1],
            ],
        };
        System::from_code(name, &STATE_NAMES, &code).map_err(|e| ContactError::Lie(e.to_string()))
    }
}

/// A contact pair as a `lie` code system (fields traced into expressions).
struct PairCode<'a> {
    pair: &'a ContactPair,
    inputs: Vec<[i8; 6]>,
}

impl CodeSystem for PairCode<'_> {
    fn dim(&self) -> usize {
        5
    }
    fn num_fields(&self) -> usize {
        self.inputs.len()
    }
    fn field<S: Scalar>(&self, i: usize, x: &[S], out: &mut [S]) {
        let inp = self.inputs.get(i).copied().unwrap_or([0; 6]);
        let vel = inp.map(|k| S::cst(k as f64));
        let (mf, kf, tf) = mkt(&self.pair.finger, x[0].clone(), x[1].clone());
        let (mo, ko, to) = mkt(&self.pair.object, x[2].clone(), x[3].clone());
        let (r, _) = contact_equations((&mf, &kf, &tf), (&mo, &ko, &to), x[4].clone(), &vel);
        for (o, v) in out.iter_mut().zip(r) {
            *o = v;
        }
    }
}

/// The sphere-on-plane rolling system (Eq 5.2's g1, g2) for a finger of radius r_f, as the
/// `lie` built-in `sphere-plane` should be.
pub fn sphere_plane_system(r_f: f64) -> Result<System> {
    ContactPair::sphere_plane(r_f)?.rolling_system("sphere-plane")
}

/// The sphere-on-sphere rolling system (Eq 5.3's g1, g2), finger r_f on object r_o, as the
/// `lie` built-in `sphere-sphere` should be.
pub fn sphere_sphere_system(r_f: f64, r_o: f64) -> Result<System> {
    ContactPair::sphere_sphere(r_f, r_o)?.rolling_system("sphere-sphere")
}
