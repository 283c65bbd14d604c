#![allow(clippy::unwrap_used, clippy::expect_used)]
//! steer's free algebra against the `lie` crate's (independent implementations): the same
//! P. Hall basis order, the same Q(h), the same forward coordinates; and word/group properties.

use proptest::prelude::*;
use steer::coords::{backward_to_forward, HallFlow};
use steer::free::{FreeAlgebra, HallBasis};
use steer::word::FlowWord;

#[test]
fn same_hall_basis_as_lie() {
    for (m, k) in [(2, 5), (3, 4), (4, 3)] {
        let ours: Vec<String> = HallBasis::new(m, k)
            .unwrap()
            .elements()
            .iter()
            .map(|e| e.tree.label())
            .collect();
        let theirs = lie::hall::HallBasis::new(m, k).unwrap().labels();
        assert_eq!(ours, theirs, "m = {m}, k = {k}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn same_q_and_forward_coordinates_as_lie(h in prop::collection::vec(-1.0f64..1.0, 14),
                                             v in prop::collection::vec(-1.0f64..1.0, 14)) {
        for (m, k) in [(2usize, 4usize), (3, 3)] {
            let alg = FreeAlgebra::new(m, k).unwrap();
            let s = alg.basis().len();
            let (h, v) = (&h[..s.min(14)], &v[..s.min(14)]);
            prop_assume!(h.len() == s);
            let pc = lie::coords::PHallCoords::new(&lie::hall::HallBasis::new(m, k).unwrap()).unwrap();
            let mut ours = vec![0.0; s];
            HallFlow::new(alg.clone()).hdot(h, v, &mut ours);
            let mut theirs = vec![0.0; s];
            pc.q_apply(h, v, &mut theirs).unwrap();
            for i in 0..s { prop_assert!((ours[i] - theirs[i]).abs() < 1e-11, "Q: {:?} vs {:?}", ours, theirs); }
            let f1 = backward_to_forward(&alg, h);
            let f2 = pc.forward_from_backward(h).unwrap();
            for i in 0..s { prop_assert!((f1[i] - f2[i]).abs() < 1e-10, "fwd: {:?} vs {:?}", f1, f2); }
        }
    }

    /// A word times its inverse is the identity; §5.5's reductions keep the group element.
    #[test]
    fn inverse_and_simplification_keep_the_element(
        w in prop::collection::vec((0usize..3, -1.0f64..1.0), 1..12)) {
        let alg = FreeAlgebra::new(3, 4).unwrap();
        let mut pairs = w.clone();
        // force some adjacent equal fields
        if pairs.len() > 2 { pairs[1].0 = pairs[0].0; }
        let word = FlowWord::from_pairs(&pairs);
        let g = alg.word_element(&word.pairs());
        let gi = alg.word_element(&word.inverse().pairs());
        let id = alg.mul(&g, &gi);
        for (i, c) in id.iter().enumerate() {
            let want = if i == 0 { 1.0 } else { 0.0 };
            prop_assert!((c - want).abs() < 1e-12);
        }
        let gs = alg.word_element(&word.simplified(0.0).pairs());
        for (a, b) in g.iter().zip(&gs) { prop_assert!((a - b).abs() < 1e-12); }
        // log ∘ exp = id on the Lie part
        let l = alg.log(&g);
        let e = alg.exp(&l);
        for (a, b) in g.iter().zip(&e) { prop_assert!((a - b).abs() < 1e-12); }
    }
}
