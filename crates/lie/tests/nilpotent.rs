#![allow(clippy::unwrap_used, clippy::expect_used)]
//! Structure constants of the free nilpotent Lie algebra: two constructions agree, and they
//! reproduce the tensor-algebra bracket.

use lie::hall::HallBasis;
use lie::nilpotent::StructureConstants;
use lie::tensor::HallProjector;
use proptest::prelude::*;

#[test]
fn projection_and_rewriting_agree() {
    for (m, k) in [(2, 8), (3, 6), (4, 4)] {
        let b = HallBasis::new(m, k).unwrap();
        let p = StructureConstants::new(&b).unwrap();
        let r = StructureConstants::by_rewriting(&b).unwrap();
        for i in 0..b.len() {
            for j in 0..b.len() {
                assert_eq!(
                    p.bracket_of(i, j),
                    r.bracket_of(i, j),
                    "m={m} k={k} ({i},{j})"
                );
            }
        }
    }
    assert!(StructureConstants::by_rewriting(&HallBasis::lyndon(2, 3).unwrap()).is_err());
}

#[test]
fn constants_reproduce_tensor_bracket() {
    for basis in [
        HallBasis::new(2, 7).unwrap(),
        HallBasis::new(3, 5).unwrap(),
        HallBasis::lyndon(2, 6).unwrap(),
        HallBasis::lyndon(3, 4).unwrap(),
    ] {
        let k = basis.max_len();
        let proj = HallProjector::new(&basis, k).unwrap();
        let sc = StructureConstants::from_projector(&basis, &proj).unwrap();
        let alg = proj.algebra();
        let s = basis.len();
        let t: Vec<_> = basis
            .elements()
            .iter()
            .map(|e| alg.from_bracket(&e.tree).unwrap())
            .collect();
        for i in 0..s {
            for j in 0..s {
                let want = t[i].bracket(&t[j]).unwrap();
                let mut c = vec![0.0; s];
                for &(l, x) in sc.bracket_of(i, j) {
                    c[l] = x as f64;
                }
                let got = proj.tensor(&c).unwrap();
                assert!(
                    got.max_abs_diff(&want).unwrap() < 1e-12,
                    "{} {}",
                    basis.elements()[i].label,
                    basis.elements()[j].label
                );
            }
        }
    }
}

#[test]
fn small_m2_values() {
    let b = HallBasis::new(2, 3).unwrap();
    let sc = StructureConstants::new(&b).unwrap();
    assert_eq!(sc.bracket_of(0, 1), &[(2, 1)]); // [g1,g2] = B3
    assert_eq!(sc.bracket_of(1, 0), &[(2, -1)]);
    assert_eq!(sc.bracket_of(2, 0), &[(3, -1)]); // [B3,g1] = −B4
    assert_eq!(sc.bracket_of(2, 1), &[(4, -1)]); // [[g1,g2],g2] = −B5
    assert!(sc.bracket_of(2, 3).is_empty()); // length 5 > 3: nilpotent
    assert!(sc.bracket_of(0, 0).is_empty());
    // Length 4, m = 2: [B3, B4]... not in range; [g2,[g1,[g1,g2]]] vs [g1,[g2,[g1,g2]]]:
    let b4 = HallBasis::new(2, 4).unwrap();
    let sc4 = StructureConstants::new(&b4).unwrap();
    // [g1,[g2,[g1,g2]]] = [g2,[g1,[g1,g2]]] by Jacobi ([g1,g2] commutes with itself).
    assert_eq!(sc4.bracket_of(0, 4), &[(6, 1)]);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]
    #[test]
    fn jacobi_and_antisymmetry_in_coordinates(v in proptest::collection::vec(-1.0f64..1.0, 3 * 14)) {
        let b = HallBasis::new(2, 5).unwrap();
        let sc = StructureConstants::new(&b).unwrap();
        let s = b.len();
        prop_assert_eq!(s, 14);
        let (x, y, z) = (&v[0..s], &v[s..2 * s], &v[2 * s..3 * s]);
        let br = |a: &[f64], c: &[f64]| { let mut o = vec![0.0; s]; sc.bracket(a, c, &mut o).unwrap(); o };
        let xy = br(x, y);
        let yx = br(y, x);
        for i in 0..s { prop_assert!((xy[i] + yx[i]).abs() < 1e-12); }
        let j1 = br(x, &br(y, z));
        let j2 = br(y, &br(z, x));
        let j3 = br(z, &xy);
        for i in 0..s { prop_assert!((j1[i] + j2[i] + j3[i]).abs() < 1e-12); }
    }
}

#[test]
fn express_arbitrary_brackets() {
    use lie::hall::Bracket;
    let b = HallBasis::new(2, 5).unwrap();
    let sc = StructureConstants::by_rewriting(&b).unwrap();
    let proj = HallProjector::new(&b, 5).unwrap();
    let alg = proj.algebra();
    assert_eq!(
        sc.express(&Bracket::parse("[g2,g1]").unwrap()).unwrap(),
        vec![(2, -1)]
    );
    for label in [
        "[[g1,g2],[g1,[g1,g2]]]",
        "[[g1,[g1,g2]],[g1,g2]]",
        "[[[g1,g2],g1],g2]",
        "[g2,[g2,[g2,[g1,g2]]]]",
        "[[g2,g1],[g2,[g1,g2]]]",
        "[g1,[g1,[g1,[g1,[g1,g2]]]]]",
    ] {
        let t = Bracket::parse(label).unwrap();
        let want = proj.coords(&alg.from_bracket(&t).unwrap()).unwrap();
        let got = sc.express(&t).unwrap();
        let mut dense = vec![0.0; b.len()];
        for (i, c) in got {
            dense[i] = c as f64;
        }
        for i in 0..b.len() {
            assert!((dense[i] - want[i]).abs() < 1e-12, "{label}");
        }
    }
    assert!(sc.express(&Bracket::parse("[g1,g3]").unwrap()).is_err());
}
