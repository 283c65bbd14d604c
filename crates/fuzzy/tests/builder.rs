//! Five-set variables from a range alone (§6.5) reproduce appendix C.11's arrays and the
//! shipped controllers.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fuzzy::builder::{five_sets, slip_controller, SLIP_RULES};
use fuzzy::defuzz::Defuzzifier;
use fuzzy::Shape;

/// (peak, span) of the five sets as fuzzy_ctlr.c defines them.
fn peaks_spans(lo: f64, hi: f64) -> Vec<(f64, f64)> {
    five_sets(lo, hi)
        .unwrap()
        .iter()
        .map(|t| match t.shape {
            Shape::Ramp { start, end } => (end, (end - start).abs()),
            Shape::Triangle { a, b, c } => (b, c - a),
            _ => panic!("unexpected shape"),
        })
        .collect()
}

#[test]
fn arrays_of_fuzzy_ctlr_c() {
    // peak_ball[0], span_ball[0]
    assert_eq!(
        peaks_spans(0.0, 4.0),
        vec![(0.0, 1.0), (1.0, 2.0), (2.0, 2.0), (3.0, 2.0), (4.0, 1.0)]
    );
    // peak_cube[0], span_cube[0]
    assert_eq!(
        peaks_spans(0.0, 5.0),
        vec![
            (0.0, 1.25),
            (1.25, 2.5),
            (2.5, 2.5),
            (3.75, 2.5),
            (5.0, 1.25)
        ]
    );
    // peak[2], span[2] (dx)
    assert_eq!(
        peaks_spans(-1.0, 1.0),
        vec![(-1.0, 0.5), (-0.5, 1.0), (0.0, 1.0), (0.5, 1.0), (1.0, 0.5)]
    );
    // x of the ball: range [28, 31], computed in the code from the range
    assert_eq!(
        peaks_spans(28.0, 31.0),
        vec![
            (28.0, 0.75),
            (28.75, 1.5),
            (29.5, 1.5),
            (30.25, 1.5),
            (31.0, 0.75)
        ]
    );
    assert!(five_sets(1.0, 1.0).is_err());
    assert!(five_sets(0.0, f64::NAN).is_err());
}

#[test]
fn five_sets_are_a_partition_of_unity_inside_the_range() {
    let t = five_sets(28.0, 31.0).unwrap();
    for k in 0..=300 {
        let x = 28.0 + 3.0 * k as f64 / 300.0;
        let sum: f64 = t.iter().map(|t| t.membership(x)).sum();
        assert!((sum - 1.0).abs() < 1e-12, "x = {x}: {sum}");
    }
}

#[test]
fn builder_reproduces_the_shipped_files() {
    for (name, f, x) in [("slip-ball", 4.0, 28.0), ("slip-cube", 5.0, 29.0)] {
        let built = slip_controller(name, (0.0, f), (x, 31.0), (-1.0, 1.0), 1.0).unwrap();
        let file = fuzzy::slip::builtin(name).unwrap();
        for (a, b) in built.inputs().iter().zip(file.inputs()) {
            assert_eq!((&a.name, a.range, &a.terms), (&b.name, b.range, &b.terms));
        }
        let (a, b) = (&built.outputs()[0], &file.outputs()[0]);
        assert_eq!(
            (&a.terms, a.range, &a.defuzzifier),
            (&b.terms, b.range, &b.defuzzifier)
        );
        assert!(matches!(
            a.defuzzifier,
            Defuzzifier::ClippedAreaCentroid {
                weight_input: Some(0),
                ..
            }
        ));
        assert_eq!(built.rule_blocks()[0].rules, file.rule_blocks()[0].rules);
        assert_eq!(built.rule_blocks()[0].rules.len(), 25);
    }
}

#[test]
fn rule_table_is_the_codes_and_symmetric() {
    // SPEC.md's table, and its symmetry: out[f][x] + out[4-x][4-f] = 4 (LN <-> LP)
    assert_eq!(SLIP_RULES[0], [4, 4, 4, 3, 2]);
    assert_eq!(SLIP_RULES[4], [2, 1, 0, 0, 0]);
    for f in 0..5 {
        for x in 0..5 {
            assert_eq!(
                SLIP_RULES[f][x], SLIP_RULES[x][f],
                "symmetric in force and x"
            );
        }
    }
}
