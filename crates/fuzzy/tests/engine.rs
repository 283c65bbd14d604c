//! The engine: which rules fired and how strongly, allocation-free evaluation, input errors.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fuzzy::{Defuzzifier, FuzzyError, SlipController};

#[test]
fn fired_rules_and_strengths() {
    // force 1.5 (N = Z = .5), x 29.2 (N = .4, Z = .6)
    let c = SlipController::ball().unwrap();
    let mut s = c.scratch();
    c.dx(1.5, 29.2, &mut s).unwrap();
    let fired = c.engine().fired_rules(&s);
    let got: Vec<(&str, f64)> = fired.iter().map(|f| (f.text.as_str(), f.degree)).collect();
    let want = [
        ("if force is N and x is N then dx is LP", 0.4),
        ("if force is Z and x is N then dx is P", 0.4),
        ("if force is N and x is Z then dx is P", 0.5),
        ("if force is Z and x is Z then dx is Z", 0.5),
    ];
    assert_eq!(got.len(), 4, "{got:?}");
    for ((t, d), (wt, wd)) in got.iter().zip(want) {
        assert_eq!(*t, wt);
        assert!((d - wd).abs() < 1e-12);
    }
    assert_eq!(s.rule_degrees().len(), 25);
    assert_eq!(s.rule_degrees().iter().filter(|d| **d > 0.0).count(), 4);
}

#[test]
fn evaluation_does_not_grow_the_scratch() {
    for name in ["clipped-area-centroid", "centroid", "bisector", "mom"] {
        let base = SlipController::ball().unwrap();
        let e = base
            .engine()
            .with_defuzzifier(&Defuzzifier::from_name(name).unwrap())
            .unwrap();
        let c = SlipController::new(e).unwrap();
        let mut s = c.scratch();
        let before = s.footprint();
        for i in 0..2000 {
            let f = -0.5 + 5.0 * ((i * 7919) % 2000) as f64 / 1999.0;
            let x = 27.5 + 4.0 * ((i * 104_729) % 2000) as f64 / 1999.0;
            c.dx(f, x, &mut s).unwrap();
        }
        assert_eq!(
            s.footprint(),
            before,
            "{name}: a buffer grew (an allocation)"
        );
        eprintln!("{name}: scratch footprint {before} elements");
        assert!(before < 1500, "the scratch is small: {before} elements");
    }
}

#[test]
fn bad_inputs_are_errors_not_nan() {
    let c = SlipController::ball().unwrap();
    let mut s = c.scratch();
    assert!(matches!(
        c.dx(f64::NAN, 29.0, &mut s),
        Err(FuzzyError::Input(_))
    ));
    assert!(matches!(
        c.dx(1.0, f64::INFINITY, &mut s),
        Err(FuzzyError::Input(_))
    ));
    let e = c.engine();
    assert!(matches!(
        e.evaluate(&[1.0], &mut s),
        Err(FuzzyError::Input(_))
    ));
    assert!(e.evaluate_named(&[("force", 1.0)]).is_err());
    assert!(e.evaluate_named(&[("force", 1.0), ("y", 2.0)]).is_err());
    let v = e.evaluate_named(&[("force", 2.0), ("x", 29.5)]).unwrap();
    assert_eq!(v, vec![("dx".to_string(), 0.0)]);
    // a scratch made for another controller is replaced, not trusted
    let other = fuzzy::fll::read(
        "Engine: o\nInputVariable: a\n  range: 0 1\n  term: t Ramp 0 1\nOutputVariable: y\n  range: 0 1\n  defuzzifier: Centroid\n  default: 0\n  term: t Ramp 0 1\nRuleBlock:\n  implication: Minimum\n  rule: if a is t then y is t\n",
    )
    .unwrap();
    let mut wrong = other.scratch();
    assert_eq!(c.dx(2.0, 29.5, &mut wrong).unwrap(), 0.0);
    assert!(matches!(
        fuzzy::slip::builtin("slip-pyramid"),
        Err(FuzzyError::UnknownController(_))
    ));
    assert!(SlipController::new(other).is_err());
}
