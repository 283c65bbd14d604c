#![allow(clippy::unwrap_used, clippy::expect_used)]
//! Distributions: the car's closure (§4.1.4, Appendix B), Eq 5.2 and Eq 5.3, rank tolerance,
//! regularity, controllability, Pfaffian constraints (Eq 4.1, §4.1.2, Appendix B.1).

use lie::distribution::{
    determinant, involutive_closure, rank, regularity, Pfaffian, Sampler, DEFAULT_REL_TOL,
};
use lie::expr::Expr;
use lie::field::{Field, VectorField};
use lie::hall::Bracket;
use lie::system::System;

fn b(label: &str) -> Bracket {
    Bracket::parse(label).unwrap()
}

fn eval(f: &Field, x: &[f64]) -> Vec<f64> {
    let mut v = vec![0.0; f.dim()];
    f.eval(x, &mut v).unwrap();
    v
}

/// Random points away from the charts' singularities (|u_f|, |u_o|, |phi| < 1.2).
fn points(n: usize, count: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut s = Sampler::new(seed);
    (0..count).map(|_| s.point(&vec![(-1.2, 1.2); n])).collect()
}

#[test]
fn car_closure_is_g1_g2_g3_g4() {
    let car = System::builtin("car").unwrap();
    let c = involutive_closure(&car, 3, &[0.0; 4], DEFAULT_REL_TOL).unwrap();
    assert_eq!(
        c.basis.labels(),
        ["g1", "g2", "[g1,g2]", "[g1,[g1,g2]]", "[g2,[g1,g2]]"]
    );
    assert_eq!(c.kept_labels(), ["g1", "g2", "[g1,g2]", "[g1,[g1,g2]]"]);
    assert_eq!(c.dropped, [4]);
    assert!(c.controllable());
    // the same at generic points
    for x in points(4, 20, 1) {
        let c = involutive_closure(&car, 3, &x, DEFAULT_REL_TOL).unwrap();
        assert_eq!(c.kept, [0, 1, 2, 3], "at {x:?}");
    }
}

/// Appendix B.2: g5 = 2 tan(phi) g3 (the appendix's row operation "−2 tan φ l R3" is for its
/// g5 without the 1/l factor; with Eq 3.3's g5 the multiplier is 2 tan φ), so {g3, g5} has rank 1 everywhere (regular), and the
/// five fields have rank 4 everywhere.
#[test]
fn car_g5_depends_on_g3_everywhere() {
    let car = System::builtin("car")
        .unwrap()
        .with_param("l", 1.7)
        .unwrap();
    let g3 = car.bracket_field(&b("[g1,g2]")).unwrap();
    let g5 = car.bracket_field(&b("[g2,[g1,g2]]")).unwrap();
    let phi = Expr::var(3);
    let factor = Expr::num(2.0) * phi.tan();
    for (c3, c5) in g3.components().iter().zip(g5.components()) {
        assert_eq!(
            *c5,
            factor.clone() * c3.clone(),
            "g5 = 2 tan(phi) g3 symbolically"
        );
    }
    let region = vec![(-3.0, 3.0), (-3.0, 3.0), (-3.0, 3.0), (-1.4, 1.4)];
    let r = regularity(&car, &[b("[g1,g2]"), b("[g2,[g1,g2]]")], &region, 500, 7).unwrap();
    assert!(r.regular() && r.min_rank == 1, "{r:?}");
    let all: Vec<Bracket> = ["g1", "g2", "[g1,g2]", "[g1,[g1,g2]]", "[g2,[g1,g2]]"]
        .iter()
        .map(|l| b(l))
        .collect();
    let r = regularity(&car, &all, &region, 500, 8).unwrap();
    assert!(r.regular() && r.max_rank == 4, "{r:?}");
    // without g4 the rank drops to 3
    let r = regularity(
        &car,
        &[
            all[0].clone(),
            all[1].clone(),
            all[2].clone(),
            all[4].clone(),
        ],
        &region,
        200,
        9,
    )
    .unwrap();
    assert_eq!((r.min_rank, r.max_rank), (3, 3));
}

/// Eq 5.2 (sphere on a plane): the printed g3, g4, g5 are [g1,g2], [g1,g3], [g2,g3] of g1, g2,
/// and det[g1..g5] = r_f² sec u_f (full rank).
#[test]
fn sphere_plane_eq_5_2() {
    let s = System::builtin("sphere-plane").unwrap();
    let printed = [
        (
            "[g1,g2]",
            [
                "0",
                "sec(u_f)*tan(u_f)",
                "-r_f*sin(psi)*tan(u_f)",
                "-r_f*cos(psi)*tan(u_f)",
                "-sec(u_f)^2",
            ],
        ),
        (
            "[g1,[g1,g2]]",
            ["0", "0", "r_f*cos(psi)", "-r_f*sin(psi)", "0"],
        ),
        (
            "[g2,[g1,g2]]",
            [
                "0",
                "sec(u_f)*(sec(u_f)^2 + tan(u_f)^2)",
                "-2*r_f*sec(u_f)^2*sin(psi)",
                "-2*r_f*cos(psi)*sec(u_f)^2",
                "-2*sec(u_f)^2*tan(u_f)",
            ],
        ),
    ];
    for (label, comps) in printed {
        let derived = s.bracket_field(&b(label)).unwrap();
        let print = s.parse_field(&comps).unwrap();
        for x in points(5, 50, 2) {
            let (d, p) = (eval(&derived, &x), eval(&print, &x));
            for i in 0..5 {
                assert!(
                    (d[i] - p[i]).abs() < 1e-12 * (1.0 + p[i].abs()),
                    "{label}[{i}] at {x:?}"
                );
            }
        }
    }
    // det[g1..g5] = r_f^2 sec u_f, symbolically
    let rows: Vec<Vec<Expr>> = ["g1", "g2", "[g1,g2]", "[g1,[g1,g2]]", "[g2,[g1,g2]]"]
        .iter()
        .map(|l| s.bracket_field(&b(l)).unwrap().components().to_vec())
        .collect();
    let det = determinant(&rows).unwrap();
    let want = s.parse_expr("r_f^2*sec(u_f)").unwrap();
    for x in points(5, 50, 3) {
        let (d, w) = (
            det.eval(&x, s.param_values()),
            want.eval(&x, s.param_values()),
        );
        assert!((d.abs() - w).abs() < 1e-12 * w, "det {d} vs {w}");
    }
    // full rank: the closure at depth 3 is everything
    let c = involutive_closure(&s, 3, &[0.0; 5], DEFAULT_REL_TOL).unwrap();
    assert!(c.controllable() && c.kept.len() == 5);
}

/// Eq 5.3 (sphere on a sphere) as printed does not all follow from its own g1, g2 (SPEC.md).
/// Derive the brackets and list every printed component that differs: this documents the
/// misprints and fails if either the derivation or the transcription changes.
#[test]
fn sphere_sphere_eq_5_3_differences_from_the_print() {
    let s = System::builtin("sphere-sphere").unwrap();
    let k2 = "/(r_o + r_f)^2";
    let k3 = "/(r_o + r_f)^3";
    let printed: [(&str, [String; 5]); 3] = [
        (
            "[g1,g2]",
            [
                "0".into(),
                format!("r_o^2*sec(u_f)*tan(u_f){k2}"),
                format!("-r_f^2*sin(psi)*tan(u_f){k2}"),
                format!("-r_f*r_o*cos(psi)*sec(u_o)*tan(u_f){k2}"),
                format!("(-r_o^2*sec(u_f)^2 + r_f*(r_f + r_o*cos(psi)*tan(u_f)*tan(u_o))){k2}"),
            ],
        ),
        (
            "[g1,[g1,g2]]",
            [
                "0".into(),
                "0".into(),
                format!("r_f*(r_o - r_f)*cos(psi){k2}"),
                format!("r_f*(r_f - r_o)*sec(u_o)*sin(psi){k2}"),
                format!("-r_f*(r_f - r_o)*sin(psi)*tan(u_o){k2}"),
            ],
        ),
        (
            "[g2,[g1,g2]]",
            [
                "0".into(),
                format!("r_o^3*sec(u_f)*(sec(u_f)^2 + tan(u_f)^2){k3}"),
                format!("r_f*(r_f^2 - 2*r_o^2*sec(u_f)^2)*sin(psi){k3}"),
                format!("r_f*cos(psi)*(r_f^2 - 2*r_o^2*sec(u_f)^2)*sec(u_o){k3}"),
                format!("(r_f^2 - 2*r_o^2*sec(u_f)^2)*(r_o*tan(u_f) - r_f*cos(psi)*tan(u_o)){k3}"),
            ],
        ),
    ];
    let mut differ = Vec::new();
    for (label, comps) in &printed {
        let derived = s.bracket_field(&b(label)).unwrap();
        let refs: Vec<&str> = comps.iter().map(String::as_str).collect();
        let print = s.parse_field(&refs).unwrap();
        for i in 0..5 {
            let same = points(5, 40, 4).iter().all(|x| {
                let (d, p) = (eval(&derived, x)[i], eval(&print, x)[i]);
                (d - p).abs() < 1e-12 * (1.0 + p.abs())
            });
            if !same {
                println!(
                    "Eq 5.3 {label} component {} ({}): printed {} | derived {}",
                    i + 1,
                    s.state()[i],
                    comps[i],
                    s.show(&derived)[i]
                );
                differ.push((label.to_string(), i + 1));
            }
        }
    }
    println!("differences: {differ:?}");
    // Only [g1,g2]'s u_o component is misprinted (r_f² for r_f·r_o); the printed v2 and v3 are
    // [g1,[g1,g2]] and [g2,[g1,g2]] of the derived [g1,g2]. (SPEC.md says the printed v3 is
    // not [g2,[g1,g2]]; that holds only if the misprinted g3 is bracketed — checked below.)
    assert_eq!(differ, [("[g1,g2]".to_string(), 3)]);
    let refs: Vec<&str> = printed[0].1.iter().map(String::as_str).collect();
    let g3_print = s.parse_field(&refs).unwrap();
    let g2 = s.field(1).unwrap();
    let from_print = g2.bracket(&g3_print).unwrap();
    let derived = s.bracket_field(&b("[g2,[g1,g2]]")).unwrap();
    let x = [0.3, 0.1, -0.4, 0.2, 0.7];
    let (a, d) = (eval(&from_print, &x), eval(&derived, &x));
    assert!(
        (a[2] - d[2]).abs() > 1e-3,
        "bracketing the misprint changes v3"
    );
}

/// The rank tolerance is scaled to the fields: multiplying a field by 1e8 or 1e-8 does not
/// change the rank, a tiny relative perturbation of a dependent set does not raise it, and an
/// honest direction does.
#[test]
fn rank_is_scale_invariant() {
    // directions count, sizes do not: a 1e-4 field beside a 1e4 one is independent
    let v = vec![
        vec![1.0, 0.0, 0.0],
        vec![0.0, 1e-4, 0.0],
        vec![1e4, 1e-12, 0.0],
    ];
    assert_eq!(rank(&v, DEFAULT_REL_TOL).unwrap().rank, 2);
    // ... but a vector below rel_tol × the largest norm is round-off, counted as zero
    let v = vec![vec![1.0, 0.0, 0.0], vec![0.0, 1e-14, 0.0]];
    assert_eq!(rank(&v, DEFAULT_REL_TOL).unwrap().rank, 1);
    let w = vec![vec![1.0, 2.0, 3.0], vec![2.0, 4.0, 6.0 + 1e-13]];
    assert_eq!(rank(&w, DEFAULT_REL_TOL).unwrap().rank, 1);
    let w = vec![vec![1.0, 2.0, 3.0], vec![2.0, 4.0, 6.0 + 1e-3]];
    assert_eq!(rank(&w, DEFAULT_REL_TOL).unwrap().rank, 2);
    assert_eq!(rank(&[vec![0.0; 3]], DEFAULT_REL_TOL).unwrap().rank, 0);
    assert!(rank(&[vec![f64::NAN, 0.0]], DEFAULT_REL_TOL).is_err());
    assert!(rank(&[vec![1.0], vec![1.0, 2.0]], DEFAULT_REL_TOL).is_err());
}

#[test]
fn controllability_verdicts() {
    for (name, depth, full) in [
        ("unicycle", 2, true),
        ("brockett", 2, true),
        ("brockett", 1, false),
        ("chained5", 4, true),
        ("chained5", 3, false),
        ("sphere-sphere", 3, true),
    ] {
        let s = System::builtin(name).unwrap();
        let c = involutive_closure(&s, depth, &vec![0.1; s.dim()], DEFAULT_REL_TOL).unwrap();
        assert_eq!(
            c.controllable(),
            full,
            "{name} depth {depth}: {:?}",
            c.kept_labels()
        );
    }
    // a system that is not controllable: two fields tangent to spheres |x| = const in R^3
    let text = r#"
state = ["x", "y", "z"]
[[field]]
components = ["-y", "x", "0"]
[[field]]
components = ["0", "-z", "y"]
"#;
    let s = System::from_toml_str(text, "rot").unwrap();
    let c = involutive_closure(&s, 4, &[0.3, -0.2, 0.5], DEFAULT_REL_TOL).unwrap();
    assert_eq!(c.rank, 2);
    assert!(!c.controllable());
}

fn car_constraints() -> Pfaffian {
    // §4.1.2: no sideways sliding of the front and rear wheels
    Pfaffian::parse(
        &["x", "y", "theta", "phi"],
        &[("l", 1.0)],
        &[
            &["sin(theta + phi)", "-cos(theta + phi)", "-l*cos(phi)", "0"],
            &["sin(theta)", "-cos(theta)", "0", "0"],
        ],
    )
    .unwrap()
}

/// Eq 4.1 on the car's constraints: over (x, y, theta) both give exactly 1 (§4.1.2), so neither
/// is integrable.
#[test]
fn car_constraints_are_nonholonomic_eq_4_1() {
    let p = car_constraints();
    for k in 0..2 {
        assert_eq!(p.eq_4_1(k, 0, 1, 2).unwrap(), Expr::one(), "ω{}", k + 1);
    }
    let region = vec![(-3.0, 3.0); 4];
    let each = p.integrable_each(&region, 50).unwrap();
    assert!(each.iter().all(|r| !r.integrable));
    assert!(!p.frobenius(&[0.0; 4], &region, 50).unwrap().integrable);
}

/// §4.1.2 / Appendix B.1: g1 and g2 annihilate the constraints; the computed annihilators span
/// the same distribution as {g1, g2}.
#[test]
fn car_annihilators_span_g1_g2() {
    let p = car_constraints();
    let car = System::builtin("car").unwrap();
    for i in 0..2 {
        for g in car.fields() {
            assert_eq!(p.contract(i, g).unwrap(), Expr::zero(), "Appendix B.1");
        }
    }
    let xs = p.annihilators(&[0.0; 4]).unwrap();
    assert_eq!(xs.len(), 2);
    for x in &xs {
        for i in 0..2 {
            assert_eq!(p.contract(i, x).unwrap(), Expr::zero());
        }
        println!("annihilator {:?}", x.to_strings(p.state(), p.param_names()));
    }
    assert_eq!(
        xs[0].to_strings(p.state(), p.param_names()),
        ["1", "tan(theta)", "tan(phi)/(l*cos(theta))", "0"]
    );
    for pt in points(4, 20, 5) {
        let mut vals: Vec<Vec<f64>> = xs.iter().map(|x| eval(x, &pt)).collect();
        vals.extend(car.fields().iter().map(|g| eval(g, &pt)));
        assert_eq!(rank(&vals, DEFAULT_REL_TOL).unwrap().rank, 2);
    }
}

/// An integrable constraint: x dx + y dy + z dz = 0 (spheres) passes Eq 4.1 and Frobenius;
/// so does the holonomic pair dz = 0, dx − y·... (a foliation by lines).
#[test]
fn holonomic_constraints_pass() {
    let p = Pfaffian::parse(&["x", "y", "z"], &[], &[&["x", "y", "z"]]).unwrap();
    let region = vec![(-2.0, 2.0); 3];
    assert!(p.integrable_each(&region, 50).unwrap()[0].integrable);
    assert!(
        p.frobenius(&[1.0, 0.5, 0.2], &region, 50)
            .unwrap()
            .integrable
    );
    // exp(x)·(dy − y dx)... d(y e^{-x}) = e^{-x}(dy − y dx): integrable with an integrating factor
    let p = Pfaffian::parse(&["x", "y", "z"], &[], &[&["-y", "1", "0"]]).unwrap();
    assert!(p.integrable_each(&region, 50).unwrap()[0].integrable);
    // dz − y dx is the contact form: not integrable
    let p = Pfaffian::parse(&["x", "y", "z"], &[], &[&["-y", "0", "1"]]).unwrap();
    assert!(!p.integrable_each(&region, 50).unwrap()[0].integrable);
    assert!(!p.frobenius(&[0.0; 3], &region, 50).unwrap().integrable);
}

/// §3.3 steps 1–4 end to end: the car's constraints → annihilating fields → a system whose
/// closure spans R^4.
#[test]
fn constraints_to_controllable_system() {
    let p = car_constraints();
    let sys = p.to_system("car-from-constraints", &[0.0; 4]).unwrap();
    assert_eq!(sys.num_fields(), 2);
    let c = involutive_closure(&sys, 3, &[0.1, 0.2, 0.3, 0.4], DEFAULT_REL_TOL).unwrap();
    assert!(c.controllable(), "{:?}", c.kept_labels());
    // from_fields checks its input
    let bad = System::from_fields("bad", &["x".to_string()], &[], vec![vec![Expr::var(1)]]);
    assert!(bad.is_err());
    let bad = System::from_fields("bad", &["x".to_string()], &[], vec![vec![Expr::par(0)]]);
    assert!(bad.is_err());
    let ok = System::from_fields(
        "ok",
        &["x".to_string()],
        &[("k".into(), 2.0)],
        vec![vec![Expr::par(0)]],
    );
    assert!(ok.is_ok());
}
