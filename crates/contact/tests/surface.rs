#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! Surface geometry: §4.2's printed M, K, T; exact derivatives against finite differences;
//! errors off the chart.

use contact::surface::{Surface, UserChart};
use contact::ContactError;
use nalgebra::Vector3;
use proptest::prelude::*;

const TOL: f64 = 1e-12;

#[test]
fn sphere_m_k_t_as_printed_in_4_2() {
    // M = diag(1, cos u_f), K = −I, T = [0, −tan u_f] for the unit sphere (§4.2).
    let s = Surface::Sphere { r: 1.0 };
    for &(u, v) in &[(0.0, 0.0), (0.3, -1.2), (-1.1, 2.9), (1.4, 0.5)] {
        let g = s.geometry(u, v).unwrap();
        let want_m = nalgebra::Matrix2::new(1.0, 0.0, 0.0, f64::cos(u));
        assert!((g.m - want_m).abs().max() < TOL, "M at {u},{v}: {}", g.m);
        assert!(
            (g.k - nalgebra::Matrix2::new(-1.0, 0.0, 0.0, -1.0))
                .abs()
                .max()
                < TOL,
            "K {}",
            g.k
        );
        assert!(
            (g.t - nalgebra::RowVector2::new(0.0, -u.tan())).abs().max() < 1e-11,
            "T {}",
            g.t
        );
    }
    // Gauss frame at (0, 0): [[0,0,−1],[0,1,0],[1,0,0]] (§4.2, G_f(0,0)).
    let g = s.geometry(0.0, 0.0).unwrap();
    let want = nalgebra::Matrix3::new(0.0, 0.0, -1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0);
    assert!((g.frame - want).abs().max() < TOL, "{}", g.frame);
}

#[test]
fn plane_m_k_t_as_printed_in_4_2() {
    let g = Surface::Plane.geometry(0.7, -3.0).unwrap();
    assert!((g.m - nalgebra::Matrix2::identity()).abs().max() < TOL);
    assert!(g.k.abs().max() < TOL && g.t.abs().max() < TOL);
    assert!((g.frame - nalgebra::Matrix3::identity()).abs().max() < TOL);
}

#[test]
fn sphere_of_radius_r_and_closed_forms_agree_with_the_jet() {
    for s in [
        Surface::Sphere { r: 4.25 },
        Surface::Plane,
        Surface::Cylinder { r: 2.0 },
    ] {
        for &(u, v) in &[(0.2, 0.1), (-0.9, 2.0)] {
            let g = s.geometry(u, v).unwrap();
            let (m, k, t) = s.closed_form(u, v).unwrap();
            for i in 0..2 {
                assert!((t[i] - g.t[i]).abs() < 1e-12, "{s:?} T");
                for j in 0..2 {
                    assert!((m[i][j] - g.m[(i, j)]).abs() < 1e-12, "{s:?} M");
                    assert!((k[i][j] - g.k[(i, j)]).abs() < 1e-12, "{s:?} K");
                }
            }
        }
    }
}

#[test]
fn the_poles_are_off_the_sphere_chart() {
    let s = Surface::Sphere { r: 1.0 };
    for u in [
        std::f64::consts::FRAC_PI_2,
        -std::f64::consts::FRAC_PI_2,
        2.0,
    ] {
        match s.geometry(u, 0.3) {
            Err(ContactError::OffChart { why, .. }) => assert!(why.contains("poles"), "{why}"),
            other => panic!("expected OffChart at u = {u}, got {other:?}"),
        }
    }
    assert!(matches!(
        s.geometry(f64::NAN, 0.0),
        Err(ContactError::OffChart { .. })
    ));
    assert!(Surface::CubeFace { half: 1.0, face: 0 }
        .geometry(1.5, 0.0)
        .is_err());
    assert!(Surface::Sphere { r: -1.0 }.geometry(0.0, 0.0).is_err());
}

#[test]
fn a_user_chart_of_the_sphere_matches_the_built_in() {
    let uc = UserChart::parse(
        "my sphere",
        ["r*cos(u)*cos(v)", "r*cos(u)*sin(v)", "r*sin(u)"],
        &[("r", 2.0)],
        Some([-1.5, 1.5, -4.0, 4.0]),
    )
    .unwrap();
    let user = Surface::User(Box::new(uc));
    let builtin = Surface::Sphere { r: 2.0 };
    let (a, b) = (
        user.geometry(0.4, 1.0).unwrap(),
        builtin.geometry(0.4, 1.0).unwrap(),
    );
    assert!(
        (a.k - b.k).abs().max() < 1e-12
            && (a.t - b.t).abs().max() < 1e-12
            && (a.m - b.m).abs().max() < 1e-12
    );
    assert!(user.geometry(1.6, 0.0).is_err());
    let p = builtin.geometry(0.4, 1.0).unwrap().point;
    let (u, v) = user.inverse(&p, (0.3, 0.9)).unwrap();
    assert!((u - 0.4).abs() < 1e-10 && (v - 1.0).abs() < 1e-10);
}

fn fd_geometry(
    s: &Surface,
    u: f64,
    v: f64,
) -> (
    nalgebra::Matrix2<f64>,
    nalgebra::Matrix2<f64>,
    nalgebra::RowVector2<f64>,
) {
    // Independent route: finite differences of the chart and of the Gauss frame.
    let h = 1e-5;
    let c = |u: f64, v: f64| Vector3::from(s.chart(u, v));
    let cu = (c(u + h, v) - c(u - h, v)) / (2.0 * h);
    let cv = (c(u, v + h) - c(u, v - h)) / (2.0 * h);
    let frame = |u: f64, v: f64| {
        let cu = (c(u + h, v) - c(u - h, v)) / (2.0 * h);
        let cv = (c(u, v + h) - c(u, v - h)) / (2.0 * h);
        let x = cu.normalize();
        let n = cu.cross(&cv).normalize();
        (x, n.cross(&x), n)
    };
    let (x, y, _) = frame(u, v);
    let m = nalgebra::Matrix2::new(cu.norm(), x.dot(&cv), 0.0, y.dot(&cv));
    let hh = 1e-4;
    let (xu_p, _, nu_p) = frame(u + hh, v);
    let (xu_m, _, nu_m) = frame(u - hh, v);
    let (xv_p, _, nv_p) = frame(u, v + hh);
    let (xv_m, _, nv_m) = frame(u, v - hh);
    let nu = (nu_p - nu_m) / (2.0 * hh);
    let nv = (nv_p - nv_m) / (2.0 * hh);
    let xu = (xu_p - xu_m) / (2.0 * hh);
    let xv = (xv_p - xv_m) / (2.0 * hh);
    let mi = m.try_inverse().unwrap();
    // dz = [x y] K M dα ; dx·y = T M dα
    let a = nalgebra::Matrix2::new(x.dot(&nu), x.dot(&nv), y.dot(&nu), y.dot(&nv));
    let k = a * mi;
    let t = nalgebra::RowVector2::new(y.dot(&xu), y.dot(&xv)) * mi;
    (m, k, t)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn exact_geometry_matches_finite_differences(u in -1.2f64..1.2, v in -3.0f64..3.0, which in 0usize..5) {
        let s = [
            Surface::Sphere { r: 1.7 },
            Surface::Ellipsoid { a: 3.0, b: 2.0, c: 1.5 },
            Surface::Torus { big: 3.0, small: 1.0 },
            Surface::Cylinder { r: 0.8 },
            Surface::CubeFace { half: 2.875, face: 3 },
        ][which].clone();
        let (u, v) = if which == 4 { (u, v.clamp(-2.8, 2.8)) } else { (u, v) };
        let g = s.geometry(u, v).unwrap();
        let (m, k, t) = fd_geometry(&s, u, v);
        prop_assert!((g.m - m).abs().max() < 1e-6, "M {} vs {}", g.m, m);
        prop_assert!((g.k - k).abs().max() < 1e-5, "K {} vs {}", g.k, k);
        prop_assert!((g.t - t).abs().max() < 1e-5, "T {} vs {}", g.t, t);
        // The shape operator is symmetric in an orthonormal frame.
        prop_assert!((g.k[(0, 1)] - g.k[(1, 0)]).abs() < 1e-9);
        // inverse ∘ chart = id
        let (uu, vv) = s.inverse(&g.point, (u, v)).unwrap();
        prop_assert!((uu - u).abs() < 1e-9 && ((vv - v).abs() < 1e-9));
    }
}
