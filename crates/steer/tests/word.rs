#![allow(clippy::unwrap_used, clippy::expect_used)]
//! Flow words: §5.5's bracket decompositions of g4 and g5, reductions, inverses.

use steer::free::{Bracket, FreeAlgebra};
use steer::word::{bracket_motion, coordinate_motion, FlowWord};

fn g(i: usize) -> Bracket {
    Bracket::Gen(i)
}

fn same(a: &FlowWord, b: &[(usize, f64)]) {
    let p = a.pairs();
    assert_eq!(p.len(), b.len(), "{p:?} vs {b:?}");
    for ((fa, ta), (fb, tb)) in p.iter().zip(b) {
        assert_eq!(fa, fb, "{p:?} vs {b:?}");
        assert!((ta - tb).abs() < 1e-14, "{p:?} vs {b:?}");
    }
}

/// §5.5, read right to left into time order: φ^{g4} = g1(t+√t), g2, −g1, −g2, −g1(t), g2,
/// g1, −g2, −g1 (all √t unless marked); φ^{−g4}, φ^{g5}, φ^{−g5} likewise.
#[test]
fn section_5_5_g4_g5_flow_for_flow() {
    let t: f64 = 0.3;
    let r = t.sqrt();
    let g3 = bracket_motion(&Bracket::br(g(0), g(1)), r);
    let g4 = FlowWord::commutator(&FlowWord::flow(0, t), &g3).simplified(0.0);
    same(
        &g4,
        &[
            (0, t + r),
            (1, r),
            (0, -r),
            (1, -r),
            (0, -t),
            (1, r),
            (0, r),
            (1, -r),
            (0, -r),
        ],
    );
    let mg4 = FlowWord::commutator(&g3, &FlowWord::flow(0, t)).simplified(0.0);
    same(
        &mg4,
        &[
            (0, r),
            (1, r),
            (0, -r),
            (1, -r),
            (0, t),
            (1, r),
            (0, r),
            (1, -r),
            (0, -(t + r)),
        ],
    );
    // the negative is the reversed order, i.e. the inverse word
    same(&g4.inverse().simplified(0.0), &mg4.pairs());
    let g5 = FlowWord::commutator(&FlowWord::flow(1, t), &g3).simplified(0.0);
    same(
        &g5,
        &[
            (1, t),
            (0, r),
            (1, r),
            (0, -r),
            (1, -t),
            (0, r),
            (1, -r),
            (0, -r),
        ],
    );
    let mg5 = FlowWord::commutator(&g3, &FlowWord::flow(1, t)).simplified(0.0);
    same(
        &mg5,
        &[
            (0, r),
            (1, r),
            (0, -r),
            (1, t),
            (0, r),
            (1, -r),
            (0, -r),
            (1, -t),
        ],
    );
    // before simplification g4 has 10 flows, g5 10 (two merges / a three-way cancel)
    assert_eq!(FlowWord::commutator(&FlowWord::flow(0, t), &g3).len(), 10);
}

#[test]
fn reductions_merge_and_cancel() {
    let w = FlowWord::from_pairs(&[(0, 1.0), (0, 0.5), (1, 2.0), (1, -2.0), (0, -1.5), (1, 0.0)]);
    assert!(w.simplified(0.0).is_empty());
    let w = FlowWord::from_pairs(&[(0, 1.0), (1, 1.0), (1, -0.25), (0, 2.0)]);
    same(&w.simplified(0.0), &[(0, 1.0), (1, 0.75), (0, 2.0)]);
}

/// Eq 3.9 and SPEC: g1, g2, −g1, −g2 for ε each moves ε²[g1,g2] + O(ε³), checked in the free
/// group: log of the word's element has [g1,g2]-coordinate exactly ε² and nothing of length 1.
#[test]
fn commutator_moves_along_the_bracket() {
    let alg = FreeAlgebra::new(2, 4).unwrap();
    for &eps in &[0.1, 0.7, 1.3] {
        let w = bracket_motion(&Bracket::br(g(0), g(1)), eps);
        let c = alg.log_coords(&alg.word_element(&w.pairs()));
        assert!(c[0].abs() < 1e-14 && c[1].abs() < 1e-14);
        assert!((c[2] - eps * eps).abs() < 1e-13, "{c:?}");
        // a negative coordinate by reversed order
        let wn = coordinate_motion(&Bracket::br(g(0), g(1)), -eps * eps);
        let cn = alg.log_coords(&alg.word_element(&wn.pairs()));
        assert!((cn[2] + eps * eps).abs() < 1e-13, "{cn:?}");
        assert_eq!(wn.flows[0].field, 1);
    }
    // longer brackets: ε³ [g1,[g1,g2]] and ε³ [g2,[g1,g2]]
    for (j, b) in [
        (3, Bracket::br(g(0), Bracket::br(g(0), g(1)))),
        (4, Bracket::br(g(1), Bracket::br(g(0), g(1)))),
    ] {
        let w = coordinate_motion(&b, 0.2);
        let c = alg.log_coords(&alg.word_element(&w.pairs()));
        for (i, ci) in c.iter().enumerate().take(5) {
            let want = if i == j { 0.2 } else { 0.0 };
            assert!((ci - want).abs() < 1e-13, "{b}: {c:?}");
        }
    }
}
