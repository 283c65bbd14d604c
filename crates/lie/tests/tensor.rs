#![allow(clippy::unwrap_used, clippy::expect_used)]
//! Tests of the truncated tensor algebra: products, exp/log, bracket, BCH, Hall projection.

use lie::hall::{Bracket, HallBasis};
use lie::tensor::{HallProjector, Tensor, TensorAlgebra};
use lie::LieError;
use proptest::prelude::*;

fn tensor_from(alg: &TensorAlgebra, vals: &[f64], zero_constant: bool) -> Tensor {
    let mut c: Vec<f64> = (0..alg.dim())
        .map(|i| vals[i % vals.len()] * (1.0 + i as f64).sin())
        .collect();
    if zero_constant {
        c[0] = 0.0;
    }
    alg.from_coeffs(c).unwrap()
}

fn lie_from(p: &HallProjector, vals: &[f64], s: usize) -> Tensor {
    let c: Vec<f64> = (0..s)
        .map(|i| vals[i % vals.len()] * (0.7 + i as f64).cos())
        .collect();
    p.tensor(&c).unwrap()
}

#[test]
fn b4_expansion_of_section_3_3() {
    // §3.3: b4 = [b1,[b1,b2]] = b1² b2 + b2 b1² − 2 b1 b2 b1.
    let alg = TensorAlgebra::new(2, 4).unwrap();
    let t = alg
        .from_bracket(&Bracket::parse("[g1,[g1,g2]]").unwrap())
        .unwrap();
    let mut want = alg.word(&[0, 0, 1], 1.0).unwrap();
    want.axpy(1.0, &alg.word(&[1, 0, 0], 1.0).unwrap()).unwrap();
    want.axpy(-2.0, &alg.word(&[0, 1, 0], 1.0).unwrap())
        .unwrap();
    assert_eq!(t, want);
    assert_eq!(t.to_string(), "b1b1b2 - 2*b1b2b1 + b2b1b1");
    assert_eq!(alg.zero().to_string(), "0");
    assert_eq!(alg.one().to_string(), "1");
    // Longer than k: truncated to zero.
    let alg2 = TensorAlgebra::new(2, 2).unwrap();
    assert_eq!(
        alg2.from_bracket(&Bracket::parse("[g1,[g1,g2]]").unwrap())
            .unwrap(),
        alg2.zero()
    );
}

#[test]
fn word_layout_and_product() {
    let alg = TensorAlgebra::new(3, 3).unwrap();
    assert_eq!(alg.dim(), 1 + 3 + 9 + 27);
    assert_eq!(alg.word_index(&[2, 0]), Some(4 + 6));
    let a = alg.word(&[2], 2.0).unwrap();
    let b = alg.word(&[0, 1], 3.0).unwrap();
    assert_eq!(a.mul(&b).unwrap().coeff(&[2, 0, 1]), Some(6.0));
    assert_eq!(b.mul(&a).unwrap().coeff(&[0, 1, 2]), Some(6.0));
    // Degree 4 falls off.
    assert_eq!(b.mul(&b).unwrap(), alg.zero());
}

#[test]
fn shape_and_domain_errors() {
    let a = TensorAlgebra::new(2, 3).unwrap();
    let b = TensorAlgebra::new(3, 3).unwrap();
    assert!(matches!(
        a.one().mul(&b.one()),
        Err(LieError::ShapeMismatch { .. })
    ));
    assert!(matches!(a.zero().log(), Err(LieError::LogUndefined { .. })));
    assert!(a.one().scale(-1.0).log().is_err());
    assert!(a.generator(2).is_err());
    assert!(TensorAlgebra::new(0, 3).is_err());
    assert!(TensorAlgebra::new(10, 12).is_err());
    assert!(a.from_coeffs(vec![f64::NAN; a.dim()]).is_err());
    // b1 b2 is not a Lie polynomial.
    let basis = HallBasis::new(2, 3).unwrap();
    let not_lie = a.word(&[0, 1], 1.0).unwrap();
    assert!(matches!(
        not_lie.to_hall_coords(&basis),
        Err(LieError::NotLieElement { .. })
    ));
    assert!(a.one().to_hall_coords(&basis).is_err());
}

/// SPEC: flowing g1, g2, −g1, −g2 for ε each (time order = left-to-right product under
/// Ṡ = S V) moves ε²[g1, g2] + O(ε³).
#[test]
fn group_commutator_gives_bracket() {
    let basis = HallBasis::new(2, 3).unwrap();
    let p = HallProjector::new(&basis, 3).unwrap();
    let alg = p.algebra();
    let eps = 1e-2;
    let a = alg.generator(0).unwrap().scale(eps);
    let b = alg.generator(1).unwrap().scale(eps);
    let z = alg
        .bch(&[a.clone(), b.clone(), a.scale(-1.0), b.scale(-1.0)])
        .unwrap();
    let c = p.coords(&z).unwrap();
    assert!(c[0].abs() < 1e-15 && c[1].abs() < 1e-15);
    assert!((c[2] - eps * eps).abs() < 1e-15);
    // The cubic terms: ½ε³([g1,[g1,g2]] + [g2,[g1,g2]])... exactly, at this truncation:
    assert!(
        (c[3] - 0.5 * eps.powi(3)).abs() < 1e-16 && (c[4] - 0.5 * eps.powi(3)).abs() < 1e-16,
        "{c:?}"
    );
}

/// §3.2 prints the Jacobi identity as [f,[g,h]] + [h,[f,g]] + [g,[f,h]] = 0; the last term
/// has the wrong sign (it should be [g,[h,f]]): the printed sum equals 2[g,[f,h]] ≠ 0.
#[test]
fn printed_jacobi_form_is_wrong() {
    let alg = TensorAlgebra::new(3, 3).unwrap();
    let (f, g, h) = (
        alg.generator(0).unwrap(),
        alg.generator(1).unwrap(),
        alg.generator(2).unwrap(),
    );
    let printed = f
        .bracket(&g.bracket(&h).unwrap())
        .unwrap()
        .add(&h.bracket(&f.bracket(&g).unwrap()).unwrap())
        .unwrap()
        .add(&g.bracket(&f.bracket(&h).unwrap()).unwrap())
        .unwrap();
    let two_gfh = g.bracket(&f.bracket(&h).unwrap()).unwrap().scale(2.0);
    assert!(printed.norm_inf() > 0.5);
    assert!(printed.max_abs_diff(&two_gfh).unwrap() < 1e-15);
}

#[test]
fn bch_low_orders() {
    // log(e^a e^b) = a + b + ½[a,b] + 1/12([a,[a,b]] + [b,[b,a]]) − 1/24 [b,[a,[a,b]]] + O(5).
    let alg = TensorAlgebra::new(2, 4).unwrap();
    let a = alg.generator(0).unwrap().scale(0.7);
    let b = alg.generator(1).unwrap().scale(-1.3);
    let ab = a.bracket(&b).unwrap();
    let mut want = a.add(&b).unwrap();
    want.axpy(0.5, &ab).unwrap();
    want.axpy(1.0 / 12.0, &a.bracket(&ab).unwrap()).unwrap();
    want.axpy(1.0 / 12.0, &b.bracket(&b.bracket(&a).unwrap()).unwrap())
        .unwrap();
    want.axpy(-1.0 / 24.0, &b.bracket(&a.bracket(&ab).unwrap()).unwrap())
        .unwrap();
    let got = alg.bch(&[a, b]).unwrap();
    assert!(got.max_abs_diff(&want).unwrap() < 1e-14, "{got:?}");
}

#[test]
fn hall_polynomials_independent_m2_k8_m3_k6_and_lyndon() {
    for (m, k) in [(2, 8), (3, 6), (4, 4)] {
        for basis in [
            HallBasis::new(m, k).unwrap(),
            HallBasis::lyndon(m, k).unwrap(),
        ] {
            let p = HallProjector::new(&basis, k).unwrap();
            let c: Vec<f64> = (0..basis.len())
                .map(|i| ((i * 7 + 3) % 11) as f64 - 5.0)
                .collect();
            let back = p.coords(&p.tensor(&c).unwrap()).unwrap();
            let err = c
                .iter()
                .zip(&back)
                .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
            assert!(err < 1e-9, "m = {m}, k = {k}: {err}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn product_is_associative(v in proptest::collection::vec(-1.0f64..1.0, 7)) {
        let alg = TensorAlgebra::new(2, 5).unwrap();
        let a = tensor_from(&alg, &v[0..3], false);
        let b = tensor_from(&alg, &v[3..5], false);
        let c = tensor_from(&alg, &v[5..7], false);
        let l = a.mul(&b).unwrap().mul(&c).unwrap();
        let r = a.mul(&b.mul(&c).unwrap()).unwrap();
        prop_assert!(l.max_abs_diff(&r).unwrap() < 1e-12);
    }

    #[test]
    fn bracket_antisymmetric_and_jacobi(v in proptest::collection::vec(-1.0f64..1.0, 9)) {
        let alg = TensorAlgebra::new(3, 4).unwrap();
        let f = tensor_from(&alg, &v[0..3], false);
        let g = tensor_from(&alg, &v[3..6], false);
        let h = tensor_from(&alg, &v[6..9], false);
        let fg = f.bracket(&g).unwrap();
        let gf = g.bracket(&f).unwrap();
        prop_assert!(fg.add(&gf).unwrap().norm_inf() < 1e-12);
        // Jacobi in the dissertation's form: [f,[g,h]] + [h,[f,g]] + [g,[h,f]] = 0.
        let j = f.bracket(&g.bracket(&h).unwrap()).unwrap()
            .add(&h.bracket(&fg).unwrap()).unwrap()
            .add(&g.bracket(&h.bracket(&f).unwrap()).unwrap()).unwrap();
        prop_assert!(j.norm_inf() < 1e-11);
    }

    #[test]
    fn exp_log_inverse(v in proptest::collection::vec(-1.0f64..1.0, 5)) {
        let alg = TensorAlgebra::new(2, 6).unwrap();
        let x = tensor_from(&alg, &v, true);
        let e = x.exp().unwrap();
        prop_assert!(e.log().unwrap().max_abs_diff(&x).unwrap() < 1e-11);
        let y = tensor_from(&alg, &v[1..], false).add(&alg.one().scale(2.0)).unwrap();
        prop_assert!(y.log().unwrap().exp().unwrap().max_abs_diff(&y).unwrap() < 1e-11);
        let yi = y.inverse().unwrap();
        prop_assert!(y.mul(&yi).unwrap().max_abs_diff(&alg.one()).unwrap() < 1e-12);
        // e^{-x} e^{x} = 1
        let p = x.scale(-1.0).exp().unwrap().mul(&e).unwrap();
        prop_assert!(p.max_abs_diff(&alg.one()).unwrap() < 1e-12);
    }

    /// BCH of Lie elements is a Lie element (Campbell–Baker–Hausdorff theorem), it is
    /// associative, and e^{bch(x, y, z)} equals the product of the truncated exponentials.
    #[test]
    fn bch_against_products_of_exponentials(v in proptest::collection::vec(-1.0f64..1.0, 6)) {
        let basis = HallBasis::new(2, 6).unwrap();
        let p = HallProjector::new(&basis, 6).unwrap();
        let s = basis.len();
        let alg = p.algebra();
        let x = lie_from(&p, &v[0..2], s);
        let y = lie_from(&p, &v[2..4], s);
        let z = lie_from(&p, &v[4..6], s);
        let xyz = alg.bch(&[x.clone(), y.clone(), z.clone()]).unwrap();
        // Lie element: projection succeeds and reproduces it.
        let c = p.coords(&xyz).unwrap();
        prop_assert!(p.tensor(&c).unwrap().max_abs_diff(&xyz).unwrap() < 1e-10);
        let prod = x.exp().unwrap().mul(&y.exp().unwrap()).unwrap().mul(&z.exp().unwrap()).unwrap();
        prop_assert!(xyz.exp().unwrap().max_abs_diff(&prod).unwrap() < 1e-10);
        let left = alg.bch(&[alg.bch(&[x.clone(), y.clone()]).unwrap(), z.clone()]).unwrap();
        let right = alg.bch(&[x.clone(), alg.bch(&[y.clone(), z.clone()]).unwrap()]).unwrap();
        prop_assert!(left.max_abs_diff(&right).unwrap() < 1e-10);
        prop_assert!(left.max_abs_diff(&xyz).unwrap() < 1e-10);
        // bch(x, −x) = 0 and bch(x, y) = −bch(−y, −x).
        prop_assert!(alg.bch(&[x.clone(), x.scale(-1.0)]).unwrap().norm_inf() < 1e-12);
        let xy = alg.bch(&[x.clone(), y.clone()]).unwrap();
        let myx = alg.bch(&[y.scale(-1.0), x.scale(-1.0)]).unwrap();
        prop_assert!(xy.add(&myx).unwrap().norm_inf() < 1e-10);
    }
}
