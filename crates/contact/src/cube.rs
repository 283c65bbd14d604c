//! The cube as one unfolded flat manifold for motion planning (§5.9, Fig 5.14, §6.3.2).
//!
//! The six faces of the cube [−a, a]³ are laid out as one flat chart (the *net*), so a finger's
//! contact point on the object is a point (u, v) of a plane and the sphere-on-plane rolling
//! fields (Eq 5.2; [`crate::rolling::sphere_plane_system`]) plan across faces as if the surface
//! kept its orientation (§5.9). Mapped back onto the real cube, a path that crosses an edge must
//! turn the contact normal by ±90° about the edge (the fold) and the rolling directions change
//! with the face (§6.3.2: on face 5, the net's +u becomes the palm's −x instead of +z).
//!
//! Net layout (Fig 5.14 is not in the extracted text; only faces 2 and 5 are named, §6.3.2):
//! a strip of the four side faces along v, wrapping around the cube's z axis, with the top and
//! bottom attached above and below face 2:
//!
//! ```text
//!             u
//!   3a ┌────┐
//!      │ 5  │                      face 2: +x   face 3: +y   face 4: −x   face 1: −y
//!    a ├────┼────┬────┬────┐       face 5: +z (top)         face 6: −z (bottom)
//!      │ 2  │ 3  │ 4  │ 1  │ (v wraps every 8a: face 1's right edge is face 2's left edge)
//!   −a ├────┼────┴────┴────┘
//!      │ 6  │
//!  −3a └────┘
//!     −a    a   3a   5a   7a   v
//! ```
//!
//! Each face f has a frame R_f = [e_u, e_v, −n_f] (columns, object frame): e_u, e_v the net's
//! directions on that face and −n_f the inward normal, which is the plane chart's Gauss frame
//! (decision 0502: the plane is (u, v, 0) with its normal into the body). On face 2, e_u = +z and
//! e_v = +y, so Eq 5.2's g2 (ω_y, moves u_o) flows along +z and g1 (ω_x, moves v_o) along +y —
//! the palm directions §6.3.2 gives for face 2 — and on face 5, e_u = −x, e_v = +y (§6.3.2:
//! "increasing y-direction and decreasing x-direction").

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};

use crate::error::{ContactError, Result};
use crate::rolling::ContactPair;

/// Face numbers 1..=6 with their outward normals (object frame).
pub const FACE_NORMALS: [(usize, [f64; 3]); 6] = [
    (1, [0.0, -1.0, 0.0]),
    (2, [1.0, 0.0, 0.0]),
    (3, [0.0, 1.0, 0.0]),
    (4, [-1.0, 0.0, 0.0]),
    (5, [0.0, 0.0, 1.0]),
    (6, [0.0, 0.0, -1.0]),
];

/// Faces of the strip in order of increasing v (face 2 at v ∈ [−a, a]).
const STRIP: [usize; 4] = [2, 3, 4, 1];

/// A point on a real face: face number (1..=6) and coordinates (u, v) in that face's frame,
/// |u|, |v| ≤ a, measured from the face centre along e_u, e_v.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FacePoint {
    /// Face number 1..=6.
    pub face: usize,
    /// Coordinate along e_u, in.
    pub u: f64,
    /// Coordinate along e_v, in.
    pub v: f64,
}

/// An edge crossed by a straight net segment (§5.9: where the contact normal turns ±90°).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing {
    /// Fraction of the segment at which the edge is met (0..1).
    pub t: f64,
    /// The net point on the edge.
    pub at: [f64; 2],
    /// Face left.
    pub from: usize,
    /// Face entered.
    pub to: usize,
    /// The fold: R_to = fold · R_from, a rotation by ±90° about the shared edge.
    pub fold: Rotation3<f64>,
    /// Unit direction of the edge (object frame), the fold's axis.
    pub axis: Vector3<f64>,
    /// Fold angle about `axis`, rad (±π/2).
    pub angle: f64,
    /// A point of the edge (object frame).
    pub edge_point: Vector3<f64>,
}

/// The unfolded cube of face distance (half edge) `a` (§5.9, Fig 5.14).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CubeNet {
    a: f64,
}

fn vec3(x: [f64; 3]) -> Vector3<f64> {
    Vector3::new(x[0], x[1], x[2])
}

impl CubeNet {
    /// The net of the cube [−a, a]³ (a = 2.875 in for the test-bed cube, appendix C.1).
    pub fn new(a: f64) -> Result<Self> {
        if !(a.is_finite() && a > 0.0) {
            return Err(crate::error::bad("a", a, "a positive face distance"));
        }
        Ok(Self { a })
    }

    /// The face distance a.
    pub fn half(&self) -> f64 {
        self.a
    }

    /// Outward unit normal of face `face` (object frame).
    pub fn normal(face: usize) -> Result<Vector3<f64>> {
        FACE_NORMALS
            .iter()
            .find(|(f, _)| *f == face)
            .map(|(_, n)| vec3(*n))
            .ok_or_else(|| crate::error::bad("face", face as f64, "a face number 1..=6"))
    }

    /// The rolling directions (e_u, e_v) of face `face` in the object frame: where the net's +u
    /// and +v point on the real face (§6.3.2: they change from face to face).
    pub fn rolling_directions(face: usize) -> Result<(Vector3<f64>, Vector3<f64>)> {
        let n = Self::normal(face)?;
        let e_v = match face {
            2 => Vector3::y(),
            3 => -Vector3::x(),
            4 => -Vector3::y(),
            1 => Vector3::x(),
            _ => Vector3::y(), // top and bottom continue face 2's +v
        };
        // e_u × e_v = −n (the plane chart's Gauss normal points into the cube).
        let e_u = n.cross(&e_v);
        Ok((e_u, e_v))
    }

    /// The face frame R_f = [e_u, e_v, −n] (columns, object frame): the plane chart's Gauss frame
    /// on that face.
    pub fn face_rotation(face: usize) -> Result<Rotation3<f64>> {
        let (e_u, e_v) = Self::rolling_directions(face)?;
        let n = Self::normal(face)?;
        Ok(Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[
            e_u, e_v, -n,
        ])))
    }

    /// The face's plane frame as an isometry (object frame): origin at the face centre a·n,
    /// axes R_f. A plane-chart point (u, v, 0) in this frame is the face point (u, v).
    pub fn face_frame(&self, face: usize) -> Result<Isometry3<f64>> {
        let r = Self::face_rotation(face)?;
        let c = Self::normal(face)? * self.a;
        Ok(Isometry3::from_parts(
            Translation3::from(c),
            UnitQuaternion::from_rotation_matrix(&r),
        ))
    }

    /// Where face `face`'s centre sits in the net.
    fn centre(&self, face: usize) -> Result<[f64; 2]> {
        let a = self.a;
        match face {
            5 => Ok([2.0 * a, 0.0]),
            6 => Ok([-2.0 * a, 0.0]),
            f => STRIP
                .iter()
                .position(|s| *s == f)
                .map(|k| [0.0, 2.0 * a * k as f64])
                .ok_or_else(|| crate::error::bad("face", f as f64, "a face number 1..=6")),
        }
    }

    /// v brought into [−a, 7a) (the strip wraps around the cube's z axis every 8a).
    pub fn wrap_v(&self, v: f64) -> f64 {
        let p = 8.0 * self.a;
        (v + self.a).rem_euclid(p) - self.a
    }

    /// Net point → real face point (Fig 5.14). Points of an edge belong to the strip face (or
    /// face 2 for the top and bottom edges); points outside the net are an error.
    pub fn to_face(&self, u: f64, v: f64) -> Result<FacePoint> {
        if !(u.is_finite() && v.is_finite()) {
            return Err(off(u, v, "coordinates must be finite"));
        }
        let a = self.a;
        let tol = 1e-12 * a;
        let v = self.wrap_v(v);
        if u.abs() <= a + tol {
            let k = (((v + a) / (2.0 * a)).floor() as usize).min(3);
            let face = STRIP[k];
            return Ok(FacePoint {
                face,
                u: u.clamp(-a, a),
                v: (v - 2.0 * a * k as f64).clamp(-a, a),
            });
        }
        let v = if v > 6.0 * a { v - 8.0 * a } else { v };
        if v.abs() > a + tol || u.abs() > 3.0 * a + tol {
            return Err(off(
                u,
                v,
                "outside the net (top and bottom faces attach to face 2 only)",
            ));
        }
        let (face, uc) = if u > 0.0 { (5, 2.0 * a) } else { (6, -2.0 * a) };
        Ok(FacePoint {
            face,
            u: (u - uc).clamp(-a, a),
            v: v.clamp(-a, a),
        })
    }

    /// Real face point → net point (inverse of [`CubeNet::to_face`]).
    pub fn to_net(&self, p: &FacePoint) -> Result<[f64; 2]> {
        let a = self.a;
        if !(p.u.is_finite() && p.v.is_finite()) || p.u.abs() > a * (1.0 + 1e-12) {
            return Err(off(p.u, p.v, "face coordinates must lie within ±a"));
        }
        if p.v.abs() > a * (1.0 + 1e-12) {
            return Err(off(p.u, p.v, "face coordinates must lie within ±a"));
        }
        let c = self.centre(p.face)?;
        Ok([c[0] + p.u, c[1] + p.v])
    }

    /// The point of the cube (object frame) at net point (u, v).
    pub fn point(&self, u: f64, v: f64) -> Result<Vector3<f64>> {
        let fp = self.to_face(u, v)?;
        self.face_point(&fp)
    }

    /// The point of the cube (object frame) at a face point.
    pub fn face_point(&self, p: &FacePoint) -> Result<Vector3<f64>> {
        let g = self.face_frame(p.face)?;
        Ok((g * nalgebra::Point3::new(p.u, p.v, 0.0)).coords)
    }

    /// The real face point nearest a point `x` of the object frame outside the cube: the
    /// clamped point and the face whose outward normal points most along x − clamp(x). `None`
    /// for a point inside the cube.
    pub fn nearest(&self, x: &Vector3<f64>) -> Option<FacePoint> {
        let a = self.a;
        let q = Vector3::new(x.x.clamp(-a, a), x.y.clamp(-a, a), x.z.clamp(-a, a));
        let d = x - q;
        if d.norm() < 1e-12 {
            return None;
        }
        let (face, n) = FACE_NORMALS
            .iter()
            .map(|(f, n)| (*f, vec3(*n)))
            .max_by(|p, r| p.1.dot(&d).total_cmp(&r.1.dot(&d)))?;
        let (e_u, e_v) = Self::rolling_directions(face).ok()?;
        let rel = q - n * a;
        Some(FacePoint {
            face,
            u: rel.dot(&e_u).clamp(-a, a),
            v: rel.dot(&e_v).clamp(-a, a),
        })
    }

    /// The fold between two faces that share an edge: R_to = fold · R_from, a rotation by ±90°
    /// about the shared edge; its axis (unit, object frame) and angle. §5.9: "the contact normal
    /// must be rotated ±90° to move the finger onto the new face".
    pub fn fold(from: usize, to: usize) -> Result<(Rotation3<f64>, Vector3<f64>, f64)> {
        let na = Self::normal(from)?;
        let nb = Self::normal(to)?;
        if Unit::try_new(na.cross(&nb), 1e-9).is_none() {
            return Err(ContactError::Input(format!(
                "faces {from} and {to} share no edge (normals parallel); expected adjacent faces"
            )));
        }
        let fold = Self::face_rotation(to)? * Self::face_rotation(from)?.inverse();
        // The edge direction: the rolling direction both faces share (e_v across the top and
        // bottom edges, e_u across the side edges), else the normals' cross product.
        let (ua, va) = Self::rolling_directions(from)?;
        let (ub, vb) = Self::rolling_directions(to)?;
        let axis = if (ua - ub).norm() < 1e-9 {
            ua
        } else if (va - vb).norm() < 1e-9 {
            va
        } else {
            na.cross(&nb)
        };
        let angle = fold.angle() * fold.axis().map_or(1.0, |ax| ax.dot(&axis).signum());
        Ok((fold, axis, angle))
    }

    /// The first edge met by the straight net segment from → to (None if it stays on one face).
    pub fn crossing(&self, from: [f64; 2], to: [f64; 2]) -> Result<Option<Crossing>> {
        let start = self.to_face(from[0], from[1])?;
        let c = self.centre(start.face)?;
        // Work in the unwrapped square of the start face (the displacement is kept).
        let v0 = c[1] + start.v;
        let to = [to[0], v0 + (to[1] - from[1])];
        let from = [c[0] + start.u, v0];
        let a = self.a;
        // Leave the face square [c ± a]² along the segment.
        let d = [to[0] - from[0], to[1] - from[1]];
        let mut t_exit = f64::INFINITY;
        for k in 0..2 {
            if d[k].abs() > 1e-15 {
                for side in [-1.0, 1.0] {
                    let t = (c[k] + side * a - from[k]) / d[k];
                    if t > 1e-12 && t < t_exit {
                        t_exit = t;
                    }
                }
            }
        }
        if t_exit.is_nan() || t_exit > 1.0 {
            return Ok(None);
        }
        let at = [from[0] + t_exit * d[0], from[1] + t_exit * d[1]];
        let len = (d[0] * d[0] + d[1] * d[1]).sqrt();
        let eps = 1e-9 * a / len;
        let beyond = [at[0] + eps * d[0], at[1] + eps * d[1]];
        let next = self.to_face(beyond[0], beyond[1])?;
        if next.face == start.face {
            return Ok(None);
        }
        let (fold, axis, angle) = Self::fold(start.face, next.face)?;
        let edge_point = self.point(at[0], at[1])?;
        Ok(Some(Crossing {
            t: t_exit,
            at: [at[0], self.wrap_v(at[1])],
            from: start.face,
            to: next.face,
            fold,
            axis,
            angle,
            edge_point,
        }))
    }

    /// The finger's pose in the object frame for a sphere-on-plane contact state
    /// α = (u_f, v_f, u, v, ψ) whose object coordinates (u, v) are a net point: the plane pair's
    /// relative pose (Eq 3.25 frames, decision 0502) placed on the real face the net point
    /// lies on. Across an edge the same α gives a pose turned by the fold about the edge.
    pub fn finger_pose(&self, pair: &ContactPair, state: &[f64; 5]) -> Result<Isometry3<f64>> {
        let fp = self.to_face(state[2], state[3])?;
        self.finger_pose_on(pair, state, fp.face)
    }

    /// As [`CubeNet::finger_pose`], with the net point read on face `face` (whose net square
    /// must contain it, edges included): at an edge this picks the face explicitly.
    pub fn finger_pose_on(
        &self,
        pair: &ContactPair,
        state: &[f64; 5],
        face: usize,
    ) -> Result<Isometry3<f64>> {
        let c = self.centre(face)?;
        // v relative to the face centre, taken modulo the strip's period 8a into [−4a, 4a).
        let p = 8.0 * self.a;
        let lv = (state[3] - c[1] + 0.5 * p).rem_euclid(p) - 0.5 * p;
        let lu = state[2] - c[0];
        let a = self.a * (1.0 + 1e-9);
        if lu.abs() > a || lv.abs() > a {
            return Err(off(state[2], state[3], &format!("not on face {face}")));
        }
        let local = [state[0], state[1], lu, lv, state[4]];
        let g = pair.relative_pose(&local)?;
        Ok(self.face_frame(face)? * g)
    }
}

fn off(u: f64, v: f64, why: &str) -> ContactError {
    ContactError::OffChart {
        surface: "cube net".into(),
        u,
        v,
        why: why.into(),
    }
}
