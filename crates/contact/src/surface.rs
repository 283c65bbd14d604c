//! Surfaces given by a chart c(u, v) (Fig 3.15) and their local geometry: the Gauss frame, the
//! metric M, curvature K and torsion T (Eq 3.21–3.24; [Mon88]; [MLS94] §5.2.2), all computed
//! from exact derivatives of the chart (the [`Jet2`] forward mode, over `f64` or over
//! `lie::Expr`).
//!
//! Convention (the dissertation's sphere chart, Fig 4.7): the Gauss frame is x = c_u/‖c_u‖,
//! z = n = c_u × c_v/‖c_u × c_v‖, y = z × x. The built-in closed surfaces are charted so that n
//! points into the body (the sphere's K is then −I/r, as §4.2 prints it); two bodies touch with
//! z_f = −z_o. The plane is (u, v, 0) as printed in §4.2 (n = +z).
//!
//! Non-orthogonal charts (the triaxial ellipsoid) are allowed: with y = z × x,
//! M = [[‖c_u‖, x·c_v], [0, y·c_v]] (dc = [x y] M dα), K = −M⁻ᵀ II M⁻¹ with II the second
//! fundamental form n·c_ij, and T = [y·c_uu, y·c_uv] M⁻¹ / ‖c_u‖; for an orthogonal chart these
//! are exactly Eq 3.21, 3.22 and 3.24 (docs/decisions/0502).

use crate::error::{ContactError, Result};
use crate::jet::Jet2;
use lie::expr::{Expr, Func, Scalar};
use nalgebra::{Matrix2, Matrix3, RowVector2, Vector3};
use std::f64::consts::FRAC_PI_2;

/// A user chart: three expressions in u (variable 0) and v (variable 1), with parameter values,
/// and an optional domain box.
#[derive(Debug, Clone, PartialEq)]
pub struct UserChart {
    /// A name for messages.
    pub name: String,
    /// x(u, v), y(u, v), z(u, v).
    pub comps: [Expr; 3],
    /// Values of the parameters the expressions use.
    pub params: Vec<f64>,
    /// Domain (u_min, u_max, v_min, v_max), open; None = all of R².
    pub domain: Option<[f64; 4]>,
}

impl UserChart {
    /// Parse a chart from three formulas in `u`, `v` and the named parameters
    /// (`lie::expr::parse` syntax: `+ - * / ^`, sin cos tan sec exp ln sqrt, pi).
    pub fn parse(
        name: &str,
        comps: [&str; 3],
        params: &[(&str, f64)],
        domain: Option<[f64; 4]>,
    ) -> Result<Self> {
        let vars = vec!["u".to_string(), "v".to_string()];
        let pars: Vec<String> = params.iter().map(|(n, _)| n.to_string()).collect();
        let mut out = Vec::with_capacity(3);
        for c in comps {
            out.push(
                lie::expr::parse(c, &vars, &pars).map_err(|e| {
                    ContactError::Input(format!("chart {name}: component '{c}': {e}"))
                })?,
            );
        }
        let [a, b, c]: [Expr; 3] = out
            .try_into()
            .map_err(|_| ContactError::Input(format!("chart {name}: expected three components")))?;
        Ok(Self {
            name: name.into(),
            comps: [a, b, c],
            params: params.iter().map(|p| p.1).collect(),
            domain,
        })
    }
}

/// Evaluate an expression over any scalar (u, v as the two variables).
fn eval_expr<S: Scalar>(e: &Expr, x: &[S; 2], p: &[f64]) -> S {
    match e {
        Expr::Num(c) => S::cst(*c),
        Expr::Var(i) => x.get(*i).cloned().unwrap_or_else(|| S::cst(f64::NAN)),
        Expr::Par(i) => S::cst(p.get(*i).copied().unwrap_or(f64::NAN)),
        Expr::Add(ts) => {
            let mut it = ts.iter();
            let first = it
                .next()
                .map(|t| eval_expr(t, x, p))
                .unwrap_or_else(|| S::cst(0.0));
            it.fold(first, |acc, t| acc + eval_expr(t, x, p))
        }
        Expr::Mul(fs) => {
            let mut it = fs.iter();
            let first = it
                .next()
                .map(|t| eval_expr(t, x, p))
                .unwrap_or_else(|| S::cst(1.0));
            it.fold(first, |acc, t| acc * eval_expr(t, x, p))
        }
        Expr::Pow(b, n) => eval_expr(b, x, p).powi(*n),
        Expr::Fun(f, a) => {
            let a = eval_expr(a, x, p);
            match f {
                Func::Sin => a.sin(),
                Func::Cos => a.cos(),
                Func::Exp => a.exp(),
                Func::Ln => a.ln(),
                Func::Sqrt => a.sqrt(),
            }
        }
    }
}

/// A surface: a built-in chart or a user chart.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Surface {
    /// Sphere of radius r: c = r (cos u cos v, cos u sin v, sin u), |u| < π/2 (Fig 4.7, §4.2).
    Sphere {
        /// Radius.
        r: f64,
    },
    /// Plane c = (u, v, 0) (§4.2).
    Plane,
    /// Cylinder of radius r about z: c = (r cos v, r sin v, u).
    Cylinder {
        /// Radius.
        r: f64,
    },
    /// Ellipsoid c = (a cos u cos v, b cos u sin v, c sin u), |u| < π/2 (non-orthogonal unless
    /// a = b).
    Ellipsoid {
        /// Semi-axis along x.
        a: f64,
        /// Semi-axis along y.
        b: f64,
        /// Semi-axis along z.
        c: f64,
    },
    /// Torus about z: c = ((R + r cos u) cos v, (R + r cos u) sin v, r sin u), R > r.
    Torus {
        /// Distance from the axis to the tube's centre.
        big: f64,
        /// Tube radius.
        small: f64,
    },
    /// Face `face` of the cube [−h, h]³: 0..6 = +x, −x, +y, −y, +z, −z; c = h n + u t₁ + v t₂
    /// with t₁ × t₂ = −n (Gauss normal into the cube), |u|, |v| ≤ h.
    CubeFace {
        /// Half the edge (the face distance, 2.875 in for the test-bed cube).
        half: f64,
        /// Face index 0..6.
        face: usize,
    },
    /// Any chart given by formulas.
    User(Box<UserChart>),
}

/// Local geometry at a point, generic over the scalar.
#[derive(Debug, Clone)]
pub struct Geometry<S> {
    /// The point c(u, v).
    pub p: [S; 3],
    /// Gauss frame axes x, y, z (z = n).
    pub frame: [[S; 3]; 3],
    /// Metric M (row-major 2×2).
    pub m: [[S; 2]; 2],
    /// Curvature K (row-major 2×2).
    pub k: [[S; 2]; 2],
    /// Torsion T (1×2).
    pub t: [S; 2],
}

fn dot<S: Scalar>(a: &[S; 3], b: &[S; 3]) -> S {
    a[0].clone() * b[0].clone() + a[1].clone() * b[1].clone() + a[2].clone() * b[2].clone()
}
fn cross<S: Scalar>(a: &[S; 3], b: &[S; 3]) -> [S; 3] {
    [
        a[1].clone() * b[2].clone() - a[2].clone() * b[1].clone(),
        a[2].clone() * b[0].clone() - a[0].clone() * b[2].clone(),
        a[0].clone() * b[1].clone() - a[1].clone() * b[0].clone(),
    ]
}
fn scale<S: Scalar>(a: &[S; 3], s: S) -> [S; 3] {
    [
        a[0].clone() * s.clone(),
        a[1].clone() * s.clone(),
        a[2].clone() * s,
    ]
}

/// Eq 3.21–3.24 (generalised to non-orthogonal charts, module doc) from the 2-jet of a chart.
pub fn geometry_from_jet<S: Scalar>(c: &[Jet2<S>; 3]) -> Geometry<S> {
    let g = |f: &dyn Fn(&Jet2<S>) -> S| [f(&c[0]), f(&c[1]), f(&c[2])];
    let p = g(&|j| j.v.clone());
    let cu = g(&|j| j.d[0].clone());
    let cv = g(&|j| j.d[1].clone());
    let cuu = g(&|j| j.h[0].clone());
    let cuv = g(&|j| j.h[1].clone());
    let cvv = g(&|j| j.h[2].clone());
    let ncu = dot(&cu, &cu).sqrt();
    let x = scale(&cu, S::cst(1.0) / ncu.clone());
    let nn = cross(&cu, &cv);
    let n = scale(&nn, S::cst(1.0) / dot(&nn, &nn).sqrt());
    let y = cross(&n, &x);
    let m11 = ncu.clone();
    let m12 = dot(&x, &cv);
    let m22 = dot(&y, &cv);
    // M⁻¹ = [[1/m11, −m12/(m11 m22)], [0, 1/m22]]
    let i11 = S::cst(1.0) / m11.clone();
    let i22 = S::cst(1.0) / m22.clone();
    let i12 = -(m12.clone() * i11.clone() * i22.clone());
    let (l11, l12, l22) = (dot(&n, &cuu), dot(&n, &cuv), dot(&n, &cvv));
    // K = −M⁻ᵀ II M⁻¹; with Mi upper-triangular: (II Mi) then Miᵀ (·).
    let a11 = l11.clone() * i11.clone();
    let a12 = l11 * i12.clone() + l12.clone() * i22.clone();
    let a21 = l12.clone() * i11.clone();
    let a22 = l12 * i12.clone() + l22 * i22.clone();
    let k11 = -(i11.clone() * a11.clone());
    let k12 = -(i11.clone() * a12.clone());
    let k21 = -(i12.clone() * a11 + i22.clone() * a21);
    let k22 = -(i12.clone() * a12 + i22.clone() * a22);
    let (yuu, yuv) = (dot(&y, &cuu) / ncu.clone(), dot(&y, &cuv) / ncu);
    let t1 = yuu.clone() * i11.clone();
    let t2 = yuu * i12 + yuv * i22;
    Geometry {
        p,
        frame: [x, y, n],
        m: [[m11, m12], [S::cst(0.0), m22]],
        k: [[k11, k12], [k21, k22]],
        t: [t1, t2],
    }
}

/// Numeric local geometry (nalgebra types).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalGeometry {
    /// c(u, v).
    pub point: Vector3<f64>,
    /// Gauss frame, columns x, y, z (z = n).
    pub frame: Matrix3<f64>,
    /// Metric M (Eq 3.21).
    pub m: Matrix2<f64>,
    /// Curvature K (Eq 3.22).
    pub k: Matrix2<f64>,
    /// Torsion T (Eq 3.24).
    pub t: RowVector2<f64>,
}

impl Surface {
    /// A name for messages.
    pub fn name(&self) -> String {
        match self {
            Surface::Sphere { r } => format!("sphere (r = {r})"),
            Surface::Plane => "plane".into(),
            Surface::Cylinder { r } => format!("cylinder (r = {r})"),
            Surface::Ellipsoid { a, b, c } => format!("ellipsoid ({a}, {b}, {c})"),
            Surface::Torus { big, small } => format!("torus (R = {big}, r = {small})"),
            Surface::CubeFace { half, face } => format!("cube face {face} (half-edge {half})"),
            Surface::User(u) => format!("chart {}", u.name),
        }
    }

    /// Check the surface's parameters.
    pub fn validate(&self) -> Result<()> {
        let pos = |n: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(crate::error::bad(n, v, "a finite length > 0"))
            }
        };
        match self {
            Surface::Sphere { r } | Surface::Cylinder { r } => pos("r", *r),
            Surface::Plane => Ok(()),
            Surface::Ellipsoid { a, b, c } => pos("a", *a).and(pos("b", *b)).and(pos("c", *c)),
            Surface::Torus { big, small } => {
                pos("r", *small)?;
                if big.is_finite() && *big > *small {
                    Ok(())
                } else {
                    Err(crate::error::bad("R", *big, "R > r (a ring torus)"))
                }
            }
            Surface::CubeFace { half, face } => {
                pos("half", *half)?;
                if *face < 6 {
                    Ok(())
                } else {
                    Err(crate::error::bad("face", *face as f64, "a face index 0..6"))
                }
            }
            Surface::User(_) => Ok(()),
        }
    }

    /// The chart c(u, v), over any scalar.
    pub fn chart<S: Scalar>(&self, u: S, v: S) -> [S; 3] {
        match self {
            Surface::Sphere { r } => {
                let r = S::cst(*r);
                let cu = u.clone().cos();
                [
                    r.clone() * cu.clone() * v.clone().cos(),
                    r.clone() * cu * v.sin(),
                    r * u.sin(),
                ]
            }
            Surface::Plane => [u, v, S::cst(0.0)],
            Surface::Cylinder { r } => [S::cst(*r) * v.clone().cos(), S::cst(*r) * v.sin(), u],
            Surface::Ellipsoid { a, b, c } => {
                let cu = u.clone().cos();
                [
                    S::cst(*a) * cu.clone() * v.clone().cos(),
                    S::cst(*b) * cu * v.sin(),
                    S::cst(*c) * u.sin(),
                ]
            }
            Surface::Torus { big, small } => {
                let ring = S::cst(*big) + S::cst(*small) * u.clone().cos();
                [
                    ring.clone() * v.clone().cos(),
                    ring * v.sin(),
                    S::cst(*small) * u.sin(),
                ]
            }
            Surface::CubeFace { half, face } => {
                let (n, t1, t2) = cube_axes(*face);
                let mut out = [S::cst(0.0), S::cst(0.0), S::cst(0.0)];
                for i in 0..3 {
                    out[i] =
                        S::cst(half * n[i]) + u.clone() * S::cst(t1[i]) + v.clone() * S::cst(t2[i]);
                }
                out
            }
            Surface::User(uc) => {
                let x = [u, v];
                [
                    eval_expr(&uc.comps[0], &x, &uc.params),
                    eval_expr(&uc.comps[1], &x, &uc.params),
                    eval_expr(&uc.comps[2], &x, &uc.params),
                ]
            }
        }
    }

    /// The local geometry over any scalar by exact forward differentiation of the chart.
    pub fn geometry_generic<S: Scalar>(&self, u: S, v: S) -> Geometry<S> {
        let c = self.chart(Jet2::variable(u, 0), Jet2::variable(v, 1));
        geometry_from_jet(&c)
    }

    /// Closed-form M, K, T where the chart has them as printed (§4.2: the sphere and the plane;
    /// also the cylinder); used to build tidy symbolic rolling fields. `None` for others.
    #[allow(clippy::type_complexity)]
    pub fn closed_form<S: Scalar>(
        &self,
        u: S,
        _v: S,
    ) -> Option<([[S; 2]; 2], [[S; 2]; 2], [S; 2])> {
        let z = || S::cst(0.0);
        match self {
            Surface::Sphere { r } => Some((
                [[S::cst(*r), z()], [z(), S::cst(*r) * u.clone().cos()]],
                [[S::cst(-1.0 / r), z()], [z(), S::cst(-1.0 / r)]],
                [z(), -(u.tan() / S::cst(*r))],
            )),
            Surface::Plane => Some((
                [[S::cst(1.0), z()], [z(), S::cst(1.0)]],
                [[z(), z()], [z(), z()]],
                [z(), z()],
            )),
            Surface::Cylinder { r } => Some((
                [[S::cst(1.0), z()], [z(), S::cst(*r)]],
                [[z(), z()], [z(), S::cst(-1.0 / r)]],
                [z(), z()],
            )),
            _ => None,
        }
    }

    /// Check that (u, v) is on the chart: finite, inside the domain, and with independent
    /// tangents (c_u × c_v ≠ 0). The sphere's and ellipsoid's poles u = ±π/2 are off the chart.
    pub fn check(&self, u: f64, v: f64) -> Result<()> {
        self.validate()?;
        let off = |why: String| ContactError::OffChart {
            surface: self.name(),
            u,
            v,
            why,
        };
        if !(u.is_finite() && v.is_finite()) {
            return Err(off("coordinates must be finite".into()));
        }
        match self {
            Surface::Sphere { .. } | Surface::Ellipsoid { .. } if u.abs() >= FRAC_PI_2 - 1e-9 => {
                return Err(off(
                    "|u| must be < π/2: the chart excludes the poles (Fig 4.7)".into(),
                ));
            }
            Surface::CubeFace { half, .. } if u.abs() > *half || v.abs() > *half => {
                return Err(off(format!(
                    "|u|, |v| must be ≤ {half}: the point is off the face"
                )));
            }
            Surface::User(uc) => {
                if let Some([a, b, c, d]) = uc.domain {
                    if !(u > a && u < b && v > c && v < d) {
                        return Err(off(format!(
                            "outside the chart's domain ({a}, {b}) × ({c}, {d})"
                        )));
                    }
                }
            }
            _ => {}
        }
        let j = self.chart(Jet2::variable(u, 0), Jet2::variable(v, 1));
        let cu = Vector3::new(j[0].d[0], j[1].d[0], j[2].d[0]);
        let cv = Vector3::new(j[0].d[1], j[1].d[1], j[2].d[1]);
        let n = cu.cross(&cv).norm();
        let s = cu.norm() * cv.norm();
        if !(n.is_finite() && n > 1e-10 * s.max(1e-300)) {
            return Err(off(format!("degenerate tangents: ‖c_u × c_v‖ = {n:e}")));
        }
        Ok(())
    }

    /// Numeric local geometry at (u, v): Gauss frame, M, K, T (Eq 3.21–3.24), or an error off
    /// the chart.
    pub fn geometry(&self, u: f64, v: f64) -> Result<LocalGeometry> {
        self.check(u, v)?;
        let g = self.geometry_generic(u, v);
        let [x, y, n] = g.frame;
        let out = LocalGeometry {
            point: Vector3::from(g.p),
            frame: Matrix3::from_columns(&[Vector3::from(x), Vector3::from(y), Vector3::from(n)]),
            m: Matrix2::new(g.m[0][0], g.m[0][1], g.m[1][0], g.m[1][1]),
            k: Matrix2::new(g.k[0][0], g.k[0][1], g.k[1][0], g.k[1][1]),
            t: RowVector2::new(g.t[0], g.t[1]),
        };
        if out
            .point
            .iter()
            .chain(out.frame.iter())
            .chain(out.m.iter())
            .chain(out.k.iter())
            .chain(out.t.iter())
            .any(|x| !x.is_finite())
        {
            return Err(ContactError::OffChart {
                surface: self.name(),
                u,
                v,
                why: "geometry is not finite here".into(),
            });
        }
        Ok(out)
    }

    /// The chart coordinates of a point on (or near) the surface: closed form for the built-in
    /// charts, Newton's method on ‖c(u, v) − p‖² (from `guess`) for user charts.
    pub fn inverse(&self, p: &Vector3<f64>, guess: (f64, f64)) -> Result<(f64, f64)> {
        self.validate()?;
        let (u, v) = match self {
            Surface::Sphere { r } => ((p.z / r).clamp(-1.0, 1.0).asin(), p.y.atan2(p.x)),
            Surface::Plane => (p.x, p.y),
            Surface::Cylinder { .. } => (p.z, p.y.atan2(p.x)),
            Surface::Ellipsoid { a, b, c } => {
                ((p.z / c).clamp(-1.0, 1.0).asin(), (p.y / b).atan2(p.x / a))
            }
            Surface::Torus { big, .. } => (p.z.atan2(p.x.hypot(p.y) - big), p.y.atan2(p.x)),
            Surface::CubeFace { face, .. } => {
                let (_, t1, t2) = cube_axes(*face);
                (p.dot(&Vector3::from(t1)), p.dot(&Vector3::from(t2)))
            }
            Surface::User(_) => return self.newton_inverse(p, guess),
        };
        self.check(u, v)?;
        Ok((u, v))
    }

    fn newton_inverse(&self, p: &Vector3<f64>, guess: (f64, f64)) -> Result<(f64, f64)> {
        let (mut u, mut v) = guess;
        for _ in 0..50 {
            let j = self.chart(Jet2::variable(u, 0), Jet2::variable(v, 1));
            let c = Vector3::new(j[0].v, j[1].v, j[2].v);
            let cu = Vector3::new(j[0].d[0], j[1].d[0], j[2].d[0]);
            let cv = Vector3::new(j[0].d[1], j[1].d[1], j[2].d[1]);
            let r = c - p;
            let a = Matrix2::new(cu.dot(&cu), cu.dot(&cv), cu.dot(&cv), cv.dot(&cv));
            let b = nalgebra::Vector2::new(-cu.dot(&r), -cv.dot(&r));
            let Some(step) = a.lu().solve(&b) else {
                return Err(ContactError::Projection {
                    surface: self.name(),
                    why: "singular metric".into(),
                });
            };
            u += step.x;
            v += step.y;
            if step.norm() < 1e-13 * (1.0 + u.abs() + v.abs()) {
                self.check(u, v)?;
                return Ok((u, v));
            }
        }
        Err(ContactError::Projection {
            surface: self.name(),
            why: "Newton did not converge in 50 steps".into(),
        })
    }
}

/// Outward normal n and tangents t₁, t₂ (t₁ × t₂ = −n) of cube face `face`.
fn cube_axes(face: usize) -> ([f64; 3], [f64; 3], [f64; 3]) {
    let k = (face / 2) % 3;
    let s = if face % 2 == 0 { 1.0 } else { -1.0 };
    let mut n = [0.0; 3];
    n[k] = s;
    let mut t1 = [0.0; 3];
    t1[(k + 1) % 3] = 1.0;
    let mut t2 = [0.0; 3];
    t2[(k + 2) % 3] = -s;
    (n, t1, t2)
}
