#![allow(clippy::unwrap_used, clippy::expect_used)]
//! The conventions steer relies on, pinned on the `lie` types it uses (`lie::hall`,
//! `lie::tensor`, `lie::coords`): the P. Hall basis order, Q(h) against the m = 2 formulas of
//! §3.3, forward ↔ backward (Eq 3.8), Ṡ = S·Σ v_i B_i (Eq 3.7), and a word's group element
//! (time order = product order left to right, decision 0202).

use lie::coords::PHallCoords;
use lie::hall::HallBasis;
use proptest::prelude::*;
use steer::word::FlowWord;

fn coords(m: usize, k: usize) -> PHallCoords {
    PHallCoords::new(&HallBasis::new(m, k).unwrap()).unwrap()
}

#[test]
fn hall_basis_order_and_witt_counts() {
    let hb = HallBasis::new(2, 5).unwrap();
    let labels: Vec<String> = hb.elements().iter().map(|e| e.tree.label()).collect();
    assert_eq!(
        &labels[..5],
        &["g1", "g2", "[g1,g2]", "[g1,[g1,g2]]", "[g2,[g1,g2]]"]
    );
    // Witt: 2, 1, 2, 3, 6 for m = 2; 3, 3, 8, 18 for m = 3
    let count = |hb: &HallBasis, l: usize| hb.elements().iter().filter(|e| e.length == l).count();
    assert_eq!(
        (1..=5).map(|l| count(&hb, l)).collect::<Vec<_>>(),
        vec![2, 1, 2, 3, 6]
    );
    let hb3 = HallBasis::new(3, 4).unwrap();
    assert_eq!(
        (1..=4).map(|l| count(&hb3, l)).collect::<Vec<_>>(),
        vec![3, 3, 8, 18]
    );
    assert!(HallBasis::new(0, 3).is_err());
    assert!(HallBasis::new(8, 16).is_err()); // too big: an error, not an allocation failure
                                             // and steer's closure asks for a basis that large as an error, not a panic
    let sys = steer::builtin("car").unwrap();
    let opts = steer::SteerOptions {
        max_len: 40,
        ..Default::default()
    };
    assert!(steer::supci::closure(&sys, &[0.0; 4], opts.max_len, 1e-9).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    /// §3.3: ḣ1 = v1, ḣ2 = v2, ḣ3 = h1 v2 + v3, ḣ4 = ½h1² v2 + h1 v3 + v4,
    /// ḣ5 = h1h2 v2 + h2 v3 + v5 — derived here from the algebra, checked against the table.
    #[test]
    fn q_matches_the_m2_formulas(h in prop::collection::vec(-2.0f64..2.0, 5),
                                 v in prop::collection::vec(-2.0f64..2.0, 5)) {
        let q = coords(2, 3);
        let mut hd = vec![0.0; 5];
        q.q_apply(&h, &v, &mut hd).unwrap();
        let want = [v[0], v[1], h[0] * v[1] + v[2],
                    0.5 * h[0] * h[0] * v[1] + h[0] * v[2] + v[3],
                    h[0] * h[1] * v[1] + h[1] * v[2] + v[4]];
        for i in 0..5 { prop_assert!((hd[i] - want[i]).abs() < 1e-12, "{:?} vs {:?}", hd, want); }
    }

    /// Eq 3.8: h̃3 = h3 − h1h2, h̃4 = h4 − h1h3 + ½h1²h2, h̃5 = h5 − h2h3 + ½h1h2²;
    /// and the round trip for a bigger basis (m = 3, length 4).
    #[test]
    fn forward_backward(h in prop::collection::vec(-1.5f64..1.5, 5),
                        h3 in prop::collection::vec(-1.0f64..1.0, 32)) {
        let ht = coords(2, 3).forward_from_backward(&h).unwrap();
        let want = [h[0], h[1], h[2] - h[0] * h[1],
                    h[3] - h[0] * h[2] + 0.5 * h[0] * h[0] * h[1],
                    h[4] - h[1] * h[2] + 0.5 * h[0] * h[1] * h[1]];
        for i in 0..5 { prop_assert!((ht[i] - want[i]).abs() < 1e-12, "{:?} vs {:?}", ht, want); }
        let c3 = steer::supci::hall_coords(3, 4).unwrap();
        prop_assert_eq!(c3.len(), 32);
        let back = c3.backward_from_forward(&c3.forward_from_backward(&h3).unwrap()).unwrap();
        for i in 0..32 { prop_assert!((back[i] - h3[i]).abs() < 1e-10); }
    }

    /// S(h(t)) solves Ṡ = S·Σ v_i B_i (Eq 3.7): integrate ḣ = Q(h)v with RK4 for constant v
    /// and compare with exp(t Σ v_i B_i), for m = 3, length 3 (no table exists for it).
    #[test]
    fn q_integrates_to_the_exponential(v in prop::collection::vec(-1.0f64..1.0, 14)) {
        let q = coords(3, 3);
        prop_assert_eq!(q.len(), 14);
        let mut h = vec![0.0; 14];
        let n = 200; let dt = 1.0 / n as f64;
        let (mut k1, mut k2, mut k3, mut k4) = (vec![0.0; 14], vec![0.0; 14], vec![0.0; 14], vec![0.0; 14]);
        for _ in 0..n {
            q.q_apply(&h, &v, &mut k1).unwrap();
            let a: Vec<f64> = h.iter().zip(&k1).map(|(x, k)| x + 0.5 * dt * k).collect();
            q.q_apply(&a, &v, &mut k2).unwrap();
            let b: Vec<f64> = h.iter().zip(&k2).map(|(x, k)| x + 0.5 * dt * k).collect();
            q.q_apply(&b, &v, &mut k3).unwrap();
            let c: Vec<f64> = h.iter().zip(&k3).map(|(x, k)| x + dt * k).collect();
            q.q_apply(&c, &v, &mut k4).unwrap();
            for i in 0..14 { h[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]); }
        }
        let s = q.group_from_backward(&h).unwrap();
        let e = q.group_from_first_kind(&v).unwrap();
        prop_assert!(s.max_abs_diff(&e).unwrap() < 1e-9);
    }

    /// A word times its inverse is the identity; §5.5's reductions keep the group element;
    /// a single flow of g_i for t is exp(t b_i) and the first flow stands leftmost.
    #[test]
    fn inverse_and_simplification_keep_the_element(
        w in prop::collection::vec((0usize..3, -1.0f64..1.0), 1..12)) {
        let alg = lie::tensor::TensorAlgebra::new(3, 4).unwrap();
        let mut pairs = w.clone();
        // force some adjacent equal fields
        if pairs.len() > 2 { pairs[1].0 = pairs[0].0; }
        let word = FlowWord::from_pairs(&pairs);
        let g = word.group_element(&alg).unwrap();
        let gi = word.inverse().group_element(&alg).unwrap();
        prop_assert!(g.mul(&gi).unwrap().max_abs_diff(&alg.one()).unwrap() < 1e-12);
        let gs = word.simplified(0.0).group_element(&alg).unwrap();
        prop_assert!(g.max_abs_diff(&gs).unwrap() < 1e-12);
        let (f0, t0) = pairs[0];
        let rest = FlowWord::from_pairs(&pairs[1..]).group_element(&alg).unwrap();
        let first = alg.generator(f0).unwrap().scale(t0).exp().unwrap();
        prop_assert!(first.mul(&rest).unwrap().max_abs_diff(&g).unwrap() < 1e-12);
        prop_assert!(FlowWord::flow(3, 1.0).group_element(&alg).is_err());
    }
}
