#![allow(clippy::unwrap_used, clippy::expect_used)]
//! P. Hall coordinates: Q(h) against the m = 2 formulas of §3.3, forward ↔ backward (Eq 3.8).

use proptest::prelude::*;
use steer::coords::*;
use steer::free::{FreeAlgebra, HallBasis};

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
    assert!(HallBasis::new(8, 12).is_err()); // too big: an error, not an allocation failure
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    /// §3.3: ḣ1 = v1, ḣ2 = v2, ḣ3 = h1 v2 + v3, ḣ4 = ½h1² v2 + h1 v3 + v4,
    /// ḣ5 = h1h2 v2 + h2 v3 + v5 — derived here from the algebra, checked against the table.
    #[test]
    fn q_matches_the_m2_formulas(h in prop::collection::vec(-2.0f64..2.0, 5),
                                 v in prop::collection::vec(-2.0f64..2.0, 5)) {
        let mut q = HallFlow::new(FreeAlgebra::new(2, 3).unwrap());
        let mut hd = vec![0.0; 5];
        q.hdot(&h, &v, &mut hd);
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
        let alg = FreeAlgebra::new(2, 3).unwrap();
        let ht = backward_to_forward(&alg, &h);
        let want = [h[0], h[1], h[2] - h[0] * h[1],
                    h[3] - h[0] * h[2] + 0.5 * h[0] * h[0] * h[1],
                    h[4] - h[1] * h[2] + 0.5 * h[0] * h[1] * h[1]];
        for i in 0..5 { prop_assert!((ht[i] - want[i]).abs() < 1e-12, "{:?} vs {:?}", ht, want); }
        let alg3 = FreeAlgebra::new(3, 4).unwrap();
        prop_assert_eq!(alg3.basis().len(), 32);
        let back = forward_to_backward(&alg3, &backward_to_forward(&alg3, &h3));
        for i in 0..32 { prop_assert!((back[i] - h3[i]).abs() < 1e-10); }
    }

    /// S(h(t)) solves Ṡ = S·Σ v_i B_i (Eq 3.7): integrate ḣ = Q(h)v with RK4 for constant v
    /// and compare with exp(t Σ v_i B_i), for m = 3, length 3 (no table exists for it).
    #[test]
    fn q_integrates_to_the_exponential(v in prop::collection::vec(-1.0f64..1.0, 14)) {
        let alg = FreeAlgebra::new(3, 3).unwrap();
        prop_assert_eq!(alg.basis().len(), 14);
        let mut q = HallFlow::new(alg.clone());
        let mut h = vec![0.0; 14];
        let n = 200; let dt = 1.0 / n as f64;
        let (mut k1, mut k2, mut k3, mut k4) = (vec![0.0; 14], vec![0.0; 14], vec![0.0; 14], vec![0.0; 14]);
        for _ in 0..n {
            q.hdot(&h, &v, &mut k1);
            let a: Vec<f64> = h.iter().zip(&k1).map(|(x, k)| x + 0.5 * dt * k).collect();
            q.hdot(&a, &v, &mut k2);
            let b: Vec<f64> = h.iter().zip(&k2).map(|(x, k)| x + 0.5 * dt * k).collect();
            q.hdot(&b, &v, &mut k3);
            let c: Vec<f64> = h.iter().zip(&k3).map(|(x, k)| x + dt * k).collect();
            q.hdot(&c, &v, &mut k4);
            for i in 0..14 { h[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]); }
        }
        let s = compose_backward(&alg, &h);
        let e = alg.exp(&alg.lie_from_hall(&v));
        for (a, b) in s.iter().zip(&e) { prop_assert!((a - b).abs() < 1e-9); }
    }
}
