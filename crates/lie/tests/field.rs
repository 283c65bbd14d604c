#![allow(clippy::unwrap_used, clippy::expect_used)]
//! Fields and brackets: antisymmetry and the Jacobi identity on random fields at random points,
//! brackets against finite differences (a check only), Rust-coded systems traced exactly.

use lie::expr::{Expr, Scalar};
use lie::field::{CodeSystem, Field, VectorField};
use lie::hall::Bracket;
use lie::system::System;
use rand::{rngs::StdRng, Rng, SeedableRng};

const N: usize = 3;

/// A random smooth expression in x0..x2: a sum of three random terms.
fn random_expr(rng: &mut StdRng) -> Expr {
    let mut terms = Vec::new();
    for _ in 0..3 {
        let c = Expr::num(rng.gen_range(-2.0..2.0));
        let i = rng.gen_range(0..N);
        let j = rng.gen_range(0..N);
        let (xi, xj) = (Expr::var(i), Expr::var(j));
        let t = match rng.gen_range(0..6) {
            0 => c * xi,
            1 => c * xi.sin(),
            2 => c * xi * xj,
            3 => c * xi.cos() * xj,
            4 => c * (Expr::num(0.3) * xi).exp(),
            _ => c / (Expr::num(2.0) + xi.powi(2)),
        };
        terms.push(t);
    }
    Expr::sum(terms)
}

fn random_field(rng: &mut StdRng) -> Field {
    Field::new((0..N).map(|_| random_expr(rng)).collect(), Vec::new())
}

fn eval(f: &Field, x: &[f64]) -> Vec<f64> {
    let mut v = vec![0.0; f.dim()];
    f.eval(x, &mut v).unwrap();
    v
}

#[test]
fn antisymmetry_symbolic_and_numeric() {
    let mut rng = StdRng::seed_from_u64(11);
    for _ in 0..30 {
        let (f, g) = (random_field(&mut rng), random_field(&mut rng));
        let fg = f.bracket(&g).unwrap();
        let gf = g.bracket(&f).unwrap();
        let sum = Field::combination(&[(1.0, &fg), (1.0, &gf)]).unwrap();
        assert!(sum.is_zero(), "[f,g] + [g,f] is 0 symbolically");
        let x: Vec<f64> = (0..N).map(|_| rng.gen_range(-1.5..1.5)).collect();
        let (a, b) = (eval(&fg, &x), eval(&gf, &x));
        for i in 0..N {
            assert!((a[i] + b[i]).abs() < 1e-12 * (1.0 + a[i].abs()));
        }
        assert!(f.bracket(&f).unwrap().is_zero(), "[f,f] = 0");
    }
}

#[test]
fn jacobi_identity_at_random_points() {
    let mut rng = StdRng::seed_from_u64(12);
    for _ in 0..20 {
        let (f, g, h) = (
            random_field(&mut rng),
            random_field(&mut rng),
            random_field(&mut rng),
        );
        let a = f.bracket(&g.bracket(&h).unwrap()).unwrap();
        let b = h.bracket(&f.bracket(&g).unwrap()).unwrap();
        let c = g.bracket(&h.bracket(&f).unwrap()).unwrap();
        for _ in 0..5 {
            let x: Vec<f64> = (0..N).map(|_| rng.gen_range(-1.5..1.5)).collect();
            let (va, vb, vc) = (eval(&a, &x), eval(&b, &x), eval(&c, &x));
            for i in 0..N {
                let scale = 1.0 + va[i].abs() + vb[i].abs() + vc[i].abs();
                assert!(
                    (va[i] + vb[i] + vc[i]).abs() < 1e-11 * scale,
                    "Jacobi at {x:?}: {} {} {}",
                    va[i],
                    vb[i],
                    vc[i]
                );
            }
        }
    }
}

/// Eq 3.3 by central differences of the numeric fields (h = 1e-5: truncation ~h², round-off
/// ~1e-16/h), as a check of the exact bracket only.
#[test]
fn brackets_match_finite_differences() {
    let mut rng = StdRng::seed_from_u64(13);
    let fd_bracket = |f: &Field, g: &Field, x: &[f64]| {
        let h = 1e-5;
        let (fx, gx) = (eval(f, x), eval(g, x));
        let mut out = vec![0.0; N];
        for j in 0..N {
            let (mut xp, mut xm) = (x.to_vec(), x.to_vec());
            xp[j] += h;
            xm[j] -= h;
            let (fp, fm, gp, gm) = (eval(f, &xp), eval(f, &xm), eval(g, &xp), eval(g, &xm));
            for i in 0..N {
                out[i] += (gp[i] - gm[i]) / (2.0 * h) * fx[j] - (fp[i] - fm[i]) / (2.0 * h) * gx[j];
            }
        }
        out
    };
    for _ in 0..30 {
        let (f, g) = (random_field(&mut rng), random_field(&mut rng));
        let x: Vec<f64> = (0..N).map(|_| rng.gen_range(-1.5..1.5)).collect();
        let exact = eval(&f.bracket(&g).unwrap(), &x);
        let fd = fd_bracket(&f, &g, &x);
        for i in 0..N {
            assert!((exact[i] - fd[i]).abs() < 1e-6 * (1.0 + exact[i].abs()));
        }
    }
    // and on the car's g4 = [g1, g3]
    let car = System::builtin("car").unwrap();
    let g1 = car.field(0).unwrap();
    let g3 = car.bracket_of(0, 1).unwrap();
    let g4 = car
        .bracket_field(&Bracket::parse("[g1,[g1,g2]]").unwrap())
        .unwrap();
    let x = [0.2, -0.4, 0.7, 0.3];
    let h = 1e-5;
    let mut fd = [0.0; 4];
    let (a, c) = (eval(g1, &x), eval(&g3, &x));
    for j in 0..4 {
        let (mut xp, mut xm) = (x, x);
        xp[j] += h;
        xm[j] -= h;
        let (ap, am, cp, cm) = (eval(g1, &xp), eval(g1, &xm), eval(&g3, &xp), eval(&g3, &xm));
        for i in 0..4 {
            fd[i] += (cp[i] - cm[i]) / (2.0 * h) * a[j] - (ap[i] - am[i]) / (2.0 * h) * c[j];
        }
    }
    let exact = eval(&g4, &x);
    for i in 0..4 {
        assert!((exact[i] - fd[i]).abs() < 1e-7);
    }
}

/// The car written as Rust code, generic over the scalar: evaluated in f64 and traced into
/// expressions, its brackets equal those of the text system.
struct Car {
    l: f64,
}

impl CodeSystem for Car {
    fn dim(&self) -> usize {
        4
    }
    fn num_fields(&self) -> usize {
        2
    }
    fn field<S: Scalar>(&self, i: usize, x: &[S], out: &mut [S]) {
        let (theta, phi) = (x[2].clone(), x[3].clone());
        if i == 0 {
            out[0] = theta.clone().cos();
            out[1] = theta.sin();
            out[2] = phi.tan() / S::cst(self.l);
            out[3] = S::cst(0.0);
        } else {
            for o in out.iter_mut().take(3) {
                *o = S::cst(0.0);
            }
            out[3] = S::cst(1.0);
        }
    }
}

#[test]
fn code_system_is_traced_exactly() {
    let code = System::from_code("car-code", &["x", "y", "theta", "phi"], &Car { l: 1.0 }).unwrap();
    let text = System::builtin("car").unwrap();
    for label in [
        "[g1,g2]",
        "[g1,[g1,g2]]",
        "[g2,[g1,g2]]",
        "[g1,[g1,[g1,g2]]]",
    ] {
        let b = Bracket::parse(label).unwrap();
        let (fc, ft) = (
            code.bracket_field(&b).unwrap(),
            text.bracket_field(&b).unwrap(),
        );
        let x = [0.1, 0.2, 0.3, 0.4];
        let (a, c) = (eval(&fc, &x), eval(&ft, &x));
        for i in 0..4 {
            assert!((a[i] - c[i]).abs() < 1e-14, "{label}");
        }
    }
    // the generic code also runs on f64 directly
    let mut out = [0.0; 4];
    Car { l: 2.0 }.field(0, &[0.0, 0.0, 0.0, 0.5], &mut out);
    assert!((out[2] - 0.5_f64.tan() / 2.0).abs() < 1e-15);
    assert!(System::from_code("bad", &["x"], &Car { l: 1.0 }).is_err());
}

#[test]
fn evaluation_checks_lengths() {
    let car = System::builtin("car").unwrap();
    let g1 = car.field(0).unwrap();
    let mut out = [0.0; 4];
    assert!(g1.eval(&[0.0; 3], &mut out).is_err());
    assert!(g1.eval(&[0.0; 4], &mut [0.0; 5]).is_err());
    let other = System::builtin("unicycle").unwrap();
    assert!(g1.bracket(other.field(0).unwrap()).is_err());
}

#[test]
fn field_set_evaluates_the_extended_matrix() {
    let car = System::builtin("car").unwrap();
    let labels = ["g1", "g2", "[g1,g2]", "[g1,[g1,g2]]"];
    let bs: Vec<Bracket> = labels.iter().map(|l| Bracket::parse(l).unwrap()).collect();
    let set = car.field_set(&bs).unwrap();
    assert_eq!((set.dim(), set.len()), (4, 4));
    let x = [0.3, -0.1, 0.6, 0.25];
    let mut m = vec![0.0; 16];
    set.eval_with(&x, &mut m, &mut Vec::new()).unwrap();
    for (j, b) in bs.iter().enumerate() {
        let v = eval(&car.bracket_field(b).unwrap(), &x);
        assert_eq!(&m[4 * j..4 * j + 4], &v[..]);
    }
    assert!(set.eval_with(&x, &mut [0.0; 15], &mut Vec::new()).is_err());
}

#[test]
fn fields_and_systems_are_send_and_sync() {
    fn check<T: Send + Sync>() {}
    check::<Field>();
    check::<lie::field::FieldSet>();
    check::<System>();
}

#[test]
fn non_finite_values_are_errors() {
    let text = "state = [\"x\"]\n[[field]]\ncomponents = [\"ln(x)\"]\n";
    let s = System::from_toml_str(text, "ln").unwrap();
    let f = s.field(0).unwrap();
    let mut out = [0.0];
    assert!(f.eval(&[-1.0], &mut out).is_err());
    assert!(f.eval_with(&[0.0], &mut out, &mut Vec::new()).is_err());
    assert!(f.eval(&[2.0], &mut out).is_ok());
}
