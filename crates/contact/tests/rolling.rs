#![allow(clippy::unwrap_used, clippy::expect_used)]
//! Montana's contact equations: against Eq 4.4, 5.2, 5.3, against `lie`'s built-in systems,
//! and against two rigid bodies rolled numerically.

use contact::rolling::ContactPair;
use contact::se3::{adjoint, hat3};
use contact::surface::Surface;
use lie::field::VectorField;
use lie::system::System;
use nalgebra::{Matrix3, Vector3, Vector6};

fn eval(f: &dyn VectorField, x: &[f64; 5]) -> [f64; 5] {
    let mut out = [0.0; 5];
    f.eval(x, &mut out).unwrap();
    out
}

fn close(a: &[f64; 5], b: &[f64; 5], tol: f64) -> bool {
    a.iter()
        .zip(b)
        .all(|(x, y)| (x - y).abs() <= tol * (1.0 + y.abs()))
}

const STATES: [[f64; 5]; 4] = [
    [0.0, 0.0, 0.0, 0.0, 0.0],
    [0.3, -0.7, 0.2, 1.1, 0.4],
    [-0.8, 2.0, -0.5, -2.5, -1.9],
    [1.1, 0.1, 0.9, 0.3, 2.8],
];

#[test]
fn sphere_on_plane_is_eq_4_4() {
    let pair = ContactPair::sphere_plane(1.0).unwrap();
    let sys = pair.full_system("sphere-plane-full").unwrap();
    for x in STATES {
        let (uf, psi) = (x[0], x[4]);
        let (s, c) = psi.sin_cos();
        let sec = 1.0 / uf.cos();
        // Eq 4.4's columns: v_x, v_y, ω_x, ω_y, ω_z.
        let want = [
            [0.0, 0.0, c, -s, 0.0],
            [0.0, 0.0, -s, -c, 0.0],
            [0.0, -sec, s, c, uf.tan()],
            [1.0, 0.0, c, -s, 0.0],
            [0.0, 0.0, 0.0, 0.0, 1.0],
        ];
        for (i, w) in want.iter().enumerate() {
            let got = eval(sys.field(i).unwrap().as_ref(), &x);
            assert!(
                close(&got, w, 1e-12),
                "field {i} at {x:?}: {got:?} vs Eq 4.4 {w:?}"
            );
            let mut vel = [0.0; 6];
            vel[[0, 1, 3, 4, 5][i]] = 1.0;
            let r = pair.rates(&x, &vel).unwrap();
            assert!(close(&r, w, 1e-12), "rates {i}: {r:?}");
        }
    }
}

#[test]
fn sphere_on_plane_is_eq_5_2_with_its_brackets() {
    let rf = 1.375;
    let sys = contact::rolling::sphere_plane_system(rf).unwrap();
    let g3 = sys.bracket_of(0, 1).unwrap();
    let g4 = sys
        .bracket_field(&lie::hall::Bracket::parse("[g1,[g1,g2]]").unwrap())
        .unwrap();
    let g5 = sys
        .bracket_field(&lie::hall::Bracket::parse("[g2,[g1,g2]]").unwrap())
        .unwrap();
    for x in STATES {
        let (uf, psi) = (x[0], x[4]);
        let (s, c) = psi.sin_cos();
        let (sec, tan) = (1.0 / uf.cos(), uf.tan());
        let e52 = [
            [0.0, -sec, rf * s, rf * c, tan],
            [1.0, 0.0, rf * c, -rf * s, 0.0],
            [0.0, sec * tan, -rf * s * tan, -rf * c * tan, -sec * sec],
            [0.0, 0.0, rf * c, -rf * s, 0.0],
            [
                0.0,
                sec * (sec * sec + tan * tan),
                -2.0 * rf * sec * sec * s,
                -2.0 * rf * c * sec * sec,
                -2.0 * sec * sec * tan,
            ],
        ];
        let fields: [&dyn VectorField; 5] = [
            sys.field(0).unwrap().as_ref(),
            sys.field(1).unwrap().as_ref(),
            g3.as_ref(),
            g4.as_ref(),
            g5.as_ref(),
        ];
        for (i, f) in fields.iter().enumerate() {
            let got = eval(*f, &x);
            assert!(
                close(&got, &e52[i], 1e-10),
                "g{} at {x:?}: {got:?} vs Eq 5.2 {:?}",
                i + 1,
                e52[i]
            );
        }
    }
}

#[test]
fn sphere_on_sphere_is_eq_5_3_g1_g2_and_the_derived_bracket() {
    let (rf, ro) = (1.375, 4.25);
    let sys = contact::rolling::sphere_sphere_system(rf, ro).unwrap();
    let g3 = sys.bracket_of(0, 1).unwrap();
    let k = 1.0 / (ro + rf);
    for x in STATES {
        let (uf, uo, psi) = (x[0], x[2], x[4]);
        let (s, c) = psi.sin_cos();
        let (secf, tanf, seco, tano) = (1.0 / uf.cos(), uf.tan(), 1.0 / uo.cos(), uo.tan());
        let g1 = [
            0.0,
            -ro * secf * k,
            rf * s * k,
            rf * c * seco * k,
            (ro * tanf - rf * c * tano) * k,
        ];
        let g2 = [
            ro * k,
            0.0,
            rf * c * k,
            -rf * seco * s * k,
            rf * s * tano * k,
        ];
        assert!(
            close(&eval(sys.field(0).unwrap().as_ref(), &x), &g1, 1e-12),
            "g1 at {x:?}"
        );
        assert!(
            close(&eval(sys.field(1).unwrap().as_ref(), &x), &g2, 1e-12),
            "g2 at {x:?}"
        );
        // [g1, g2]: Eq 5.3's print with the third component's r_f² read as r_f r_o (SPEC.md).
        let k2 = k * k;
        let want = [
            0.0,
            ro * ro * secf * tanf * k2,
            -rf * ro * s * tanf * k2,
            -rf * ro * c * seco * tanf * k2,
            (-ro * ro * secf * secf + rf * (rf + ro * c * tanf * tano)) * k2,
        ];
        let got = eval(g3.as_ref(), &x);
        assert!(
            close(&got, &want, 1e-10),
            "[g1,g2] at {x:?}: {got:?} vs {want:?}"
        );
    }
}

#[test]
fn the_lie_built_ins_agree_with_the_derived_systems() {
    let ours = [
        contact::rolling::sphere_plane_system(1.375).unwrap(),
        contact::rolling::sphere_sphere_system(1.375, 4.25).unwrap(),
    ];
    for (name, o) in ["sphere-plane", "sphere-sphere"].iter().zip(&ours) {
        let b = System::builtin(name).unwrap();
        for x in STATES {
            for i in 0..2 {
                let a = eval(o.field(i).unwrap().as_ref(), &x);
                let c = eval(b.field(i).unwrap().as_ref(), &x);
                assert!(close(&a, &c, 1e-12), "{name} g{}: {a:?} vs {c:?}", i + 1);
            }
        }
    }
}

#[test]
fn singular_curvature_and_off_chart_are_errors() {
    // A plane on a plane: K_f + K̃_o = 0.
    let pp = ContactPair::new(Surface::Plane, Surface::Plane).unwrap();
    assert!(pp
        .rates(&[0.0; 5], &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0])
        .is_err());
    let sp = ContactPair::sphere_plane(1.0).unwrap();
    assert!(sp
        .rates(&[1.6, 0.0, 0.0, 0.0, 0.0], &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0])
        .is_err());
}

// ---------------------------------------------------------------------------------------------
// Rigid bodies rolled numerically.

/// RK4 of the coupled system: Montana's state α and the finger pose g_of = (R, p), driven by
/// the relative velocity `vel` of l_f w.r.t. l_o: V^b_of = Ad_{g_{f l_f}} vel.
fn roll(
    pair: &ContactPair,
    a0: [f64; 5],
    vel: [f64; 6],
    t: f64,
    steps: usize,
) -> ([f64; 5], Matrix3<f64>, Vector3<f64>) {
    let g0 = pair.relative_pose(&a0).unwrap();
    let mut a = a0;
    let mut r = g0.rotation.to_rotation_matrix().into_inner();
    let mut p = g0.translation.vector;
    let f = |a: &[f64; 5], r: &Matrix3<f64>| {
        let ad = pair.rates(a, &vel).unwrap();
        let (_, g_flf) = pair.contact_frames(a).unwrap();
        let vb = adjoint(&g_flf) * Vector6::from_column_slice(&vel);
        let v = Vector3::new(vb[0], vb[1], vb[2]);
        let w = Vector3::new(vb[3], vb[4], vb[5]);
        (ad, r * hat3(&w), r * v)
    };
    let h = t / steps as f64;
    let add = |a: &[f64; 5], d: &[f64; 5], s: f64| {
        let mut o = *a;
        for i in 0..5 {
            o[i] += s * d[i];
        }
        o
    };
    for _ in 0..steps {
        let (k1a, k1r, k1p) = f(&a, &r);
        let (k2a, k2r, k2p) = f(&add(&a, &k1a, h / 2.0), &(r + k1r * (h / 2.0)));
        let (k3a, k3r, k3p) = f(&add(&a, &k2a, h / 2.0), &(r + k2r * (h / 2.0)));
        let (k4a, k4r, k4p) = f(&add(&a, &k3a, h), &(r + k3r * h));
        for i in 0..5 {
            a[i] += h / 6.0 * (k1a[i] + 2.0 * k2a[i] + 2.0 * k3a[i] + k4a[i]);
        }
        r += (k1r + k2r * 2.0 + k3r * 2.0 + k4r) * (h / 6.0);
        p += (k1p + k2p * 2.0 + k3p * 2.0 + k4p) * (h / 6.0);
    }
    (a, r, p)
}

fn wrap(x: f64) -> f64 {
    let t = std::f64::consts::TAU;
    x - t * (x / t).round()
}

/// Contact angle from the Gauss frames (§5.4's formula), object frame.
fn psi_of(pair: &ContactPair, af: (f64, f64), ao: (f64, f64), r: &Matrix3<f64>) -> f64 {
    let gf = pair.finger.geometry(af.0, af.1).unwrap().frame;
    let go = pair.object.geometry(ao.0, ao.1).unwrap().frame;
    let xo = go.column(0).into_owned();
    let (xf, yf) = (r * gf.column(0), r * gf.column(1));
    contact::coords::contact_angle(&xo, &xf, &yf)
}

fn compare(
    pair: &ContactPair,
    a: &[f64; 5],
    af: (f64, f64),
    ao: (f64, f64),
    r: &Matrix3<f64>,
    tol: f64,
) {
    let psi = psi_of(pair, af, ao, r);
    let geo = [af.0, af.1, ao.0, ao.1, psi];
    for i in 0..5 {
        let d = if i == 1 || i == 4 || (i == 3 && !matches!(pair.object, Surface::Plane)) {
            wrap(a[i] - geo[i])
        } else {
            a[i] - geo[i]
        };
        assert!(
            d.abs() < tol,
            "component {i}: integrated {a:?} vs geometric {geo:?}"
        );
    }
}

const VEL: [f64; 6] = [0.2, -0.3, 0.0, 0.7, -0.5, 0.4];

#[test]
fn sphere_on_plane_rolled_as_rigid_bodies() {
    let rf = 1.375;
    let pair = ContactPair::sphere_plane(rf).unwrap();
    let a0 = [0.1, 0.2, 0.5, -0.3, 0.3];
    let (a, r, p) = roll(&pair, a0, VEL, 1.0, 400);
    // The sphere's centre is the finger frame's origin: the contact is its foot on z = 0.
    assert!((p.z.abs() - rf).abs() < 1e-8, "left the plane: centre {p}");
    let q = Vector3::new(p.x, p.y, 0.0);
    let qf = r.transpose() * (q - p);
    let af = pair.finger.inverse(&qf, (a[0], a[1])).unwrap();
    compare(&pair, &a, af, (q.x, q.y), &r, 1e-8);
    // and the motion was not trivial
    assert!((a[2] - a0[2]).abs() > 0.1 && (a[0] - a0[0]).abs() > 0.1);
}

#[test]
fn sphere_on_sphere_rolled_as_rigid_bodies() {
    let (rf, ro) = (1.375, 4.25);
    let pair = ContactPair::sphere_sphere(rf, ro).unwrap();
    let a0 = [0.1, -0.2, 0.3, 0.8, -0.6];
    let (a, r, p) = roll(&pair, a0, VEL, 1.0, 400);
    assert!(
        (p.norm() - (ro + rf)).abs() < 1e-8,
        "centres {} apart",
        p.norm()
    );
    let q = p * (ro / p.norm());
    let ao = pair.object.inverse(&q, (a[2], a[3])).unwrap();
    let af = pair
        .finger
        .inverse(&(r.transpose() * (q - p)), (a[0], a[1]))
        .unwrap();
    compare(&pair, &a, af, ao, &r, 1e-8);
}

#[test]
fn ellipsoid_on_plane_rolled_as_rigid_bodies() {
    let (ea, eb, ec) = (2.0, 1.4, 1.0);
    let pair = ContactPair::new(
        Surface::Ellipsoid {
            a: ea,
            b: eb,
            c: ec,
        },
        Surface::Plane,
    )
    .unwrap();
    let a0 = [0.2, 0.4, 0.0, 0.0, 0.7];
    let (a, r, p) = roll(&pair, a0, VEL, 1.0, 800);
    // Lowest point of the ellipsoid towards the plane: the support point in direction d.
    let side = if p.z > 0.0 { -1.0 } else { 1.0 };
    let d = r.transpose() * Vector3::new(0.0, 0.0, side);
    let a2 = Vector3::new(ea * ea * d.x, eb * eb * d.y, ec * ec * d.z);
    let xf = a2 / (d.dot(&a2)).sqrt();
    let q = r * xf + p;
    assert!(q.z.abs() < 1e-8, "ellipsoid left the plane: gap {}", q.z);
    let af = pair.finger.inverse(&xf, (a[0], a[1])).unwrap();
    compare(&pair, &a, af, (q.x, q.y), &r, 1e-7);
}

#[test]
fn eq_5_3_printed_g4_g5_are_the_derived_brackets() {
    // Eq 5.3's v_2 and v_3 fields as printed equal [g1,[g1,g2]] and [g2,[g1,g2]] of its g1, g2;
    // only the print of [g1,g2] is off (third component r_f² for r_f r_o, checked above).
    let (rf, ro) = (1.375, 4.25);
    let sys = contact::rolling::sphere_sphere_system(rf, ro).unwrap();
    let g4 = sys
        .bracket_field(&lie::hall::Bracket::parse("[g1,[g1,g2]]").unwrap())
        .unwrap();
    let g5 = sys
        .bracket_field(&lie::hall::Bracket::parse("[g2,[g1,g2]]").unwrap())
        .unwrap();
    for x in STATES {
        let (uf, uo, psi) = (x[0], x[2], x[4]);
        let (s, c) = psi.sin_cos();
        let (secf, tanf, seco, tano) = (1.0 / uf.cos(), uf.tan(), 1.0 / uo.cos(), uo.tan());
        let k2 = 1.0 / (ro + rf).powi(2);
        let k3 = 1.0 / (ro + rf).powi(3);
        let v2 = [
            0.0,
            0.0,
            rf * (ro - rf) * c * k2,
            rf * (rf - ro) * seco * s * k2,
            -rf * (rf - ro) * s * tano * k2,
        ];
        let a = rf * rf - 2.0 * ro * ro * secf * secf;
        let v3 = [
            0.0,
            ro.powi(3) * secf * (secf * secf + tanf * tanf) * k3,
            rf * a * s * k3,
            rf * c * a * seco * k3,
            a * (ro * tanf - rf * c * tano) * k3,
        ];
        assert!(close(&eval(g4.as_ref(), &x), &v2, 1e-10), "g4 at {x:?}");
        assert!(close(&eval(g5.as_ref(), &x), &v3, 1e-10), "g5 at {x:?}");
    }
}
