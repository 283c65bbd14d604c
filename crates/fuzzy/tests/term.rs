//! Membership functions: Eq 3.31's peak/span sets and fuzzylite's shapes.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fuzzy::{Shape, Term};
use proptest::prelude::*;

proptest! {
    #[test]
    fn eq_3_31_interior(p in -10.0f64..10.0, s in 0.1f64..5.0, x in -20.0f64..20.0) {
        let t = Term::interior("t", p, s);
        let want = if (x - p).abs() <= s / 2.0 { 1.0 - 2.0 * (x - p).abs() / s } else { 0.0 };
        prop_assert!((t.membership(x) - want).abs() < 1e-12);
    }

    #[test]
    fn eq_3_31_exterior(p in -10.0f64..10.0, s in 0.1f64..5.0, x in -20.0f64..20.0) {
        // appendix C.11: 1 beyond the peak, (1/s)(p - x) + 1 down to 0 at p + s (left set)
        let l = Term::exterior_left("l", p, s);
        let want_l = if x < p { 1.0 } else if x <= p + s { (p - x) / s + 1.0 } else { 0.0 };
        prop_assert!((l.membership(x) - want_l).abs() < 1e-12);
        let r = Term::exterior_right("r", p, s);
        let want_r = if x < p - s { 0.0 } else if x <= p { (x - p) / s + 1.0 } else { 1.0 };
        prop_assert!((r.membership(x) - want_r).abs() < 1e-12);
    }

    #[test]
    fn memberships_stay_in_unit_interval(x in -1e3f64..1e3) {
        let shapes = [
            Shape::Triangle { a: -1.0, b: 0.0, c: 2.0 },
            Shape::Trapezoid { a: f64::NEG_INFINITY, b: f64::NEG_INFINITY, c: 0.0, d: 1.0 },
            Shape::Trapezoid { a: -1.0, b: 0.0, c: 1.0, d: f64::INFINITY },
            Shape::Ramp { start: 1.0, end: -1.0 },
            Shape::Rectangle { start: -1.0, end: 1.0 },
            Shape::Gaussian { mean: 0.5, sd: 0.3 },
            Shape::Discrete(vec![(-1.0, 0.2), (0.0, 1.0), (1.0, 0.0)]),
        ];
        for s in &shapes {
            let m = s.membership(x);
            prop_assert!((0.0..=1.0).contains(&m), "{s:?} at {x}: {m}");
        }
    }
}

#[test]
fn fuzzylite_shapes_at_chosen_points() {
    let tri = Shape::Triangle {
        a: 0.0,
        b: 1.0,
        c: 3.0,
    };
    assert_eq!(tri.membership(0.5), 0.5);
    assert_eq!(tri.membership(2.0), 0.5);
    assert_eq!(tri.membership(1.0), 1.0);
    assert_eq!(tri.membership(3.5), 0.0);
    let tr = Shape::Trapezoid {
        a: 0.0,
        b: 1.0,
        c: 2.0,
        d: 4.0,
    };
    assert_eq!(tr.membership(1.5), 1.0);
    assert_eq!(tr.membership(3.0), 0.5);
    let sh = Shape::Trapezoid {
        a: f64::NEG_INFINITY,
        b: f64::NEG_INFINITY,
        c: 0.0,
        d: 1.0,
    };
    assert_eq!(sh.membership(-1e9), 1.0);
    assert_eq!(sh.membership(0.25), 0.75);
    assert_eq!(
        Shape::Ramp {
            start: 0.0,
            end: 2.0
        }
        .membership(0.5),
        0.25
    );
    assert_eq!(
        Shape::Ramp {
            start: 2.0,
            end: 0.0
        }
        .membership(0.5),
        0.75
    );
    assert_eq!(
        Shape::Ramp {
            start: 1.0,
            end: 1.0
        }
        .membership(1.0),
        0.0
    );
    let g = Shape::Gaussian { mean: 1.0, sd: 2.0 };
    assert!((g.membership(3.0) - (-0.5f64).exp()).abs() < 1e-15);
    let d = Shape::Discrete(vec![(0.0, 0.0), (1.0, 1.0), (3.0, 0.0)]);
    assert_eq!(d.membership(0.5), 0.5);
    assert_eq!(d.membership(2.0), 0.5);
    assert_eq!(d.membership(-5.0), 0.0);
    let h = Term {
        name: "h".into(),
        shape: tri.clone(),
        height: 0.5,
    };
    assert_eq!(h.membership(1.0), 0.5);
}

#[test]
fn level_crossings_are_where_the_membership_equals_the_level() {
    let shapes = [
        Shape::Triangle {
            a: -1.0,
            b: 0.3,
            c: 2.0,
        },
        Shape::Trapezoid {
            a: -1.0,
            b: 0.0,
            c: 1.0,
            d: 3.0,
        },
        Shape::Ramp {
            start: 1.0,
            end: -1.0,
        },
        Shape::Gaussian { mean: 0.5, sd: 0.3 },
        Shape::Discrete(vec![(-1.0, 0.2), (0.0, 1.0), (1.0, 0.0)]),
    ];
    for s in &shapes {
        for level in [0.1, 0.5, 0.9] {
            let mut v = Vec::new();
            s.level_crossings(level, &mut v);
            assert!(!v.is_empty(), "{s:?}");
            for x in v {
                assert!((s.membership(x) - level).abs() < 1e-12, "{s:?} {level} {x}");
            }
        }
    }
}

#[test]
fn bad_fll_parameters_are_rejected() {
    assert!(Shape::from_fll("Triangle", &[2.0, 1.0, 3.0]).is_err());
    assert!(Shape::from_fll("Gaussian", &[0.0, 0.0]).is_err());
    assert!(Shape::from_fll("Discrete", &[1.0, 0.0, 0.0, 1.0]).is_err());
    assert!(Shape::from_fll("Trapezoid", &[0.0, 1.0, 2.0]).is_err());
    let (s, h) = Shape::from_fll("Ramp", &[0.0, 1.0, 0.5]).unwrap();
    assert_eq!(
        (s, h),
        (
            Shape::Ramp {
                start: 0.0,
                end: 1.0
            },
            0.5
        )
    );
}
