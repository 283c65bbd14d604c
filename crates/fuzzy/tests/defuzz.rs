//! The exact integral defuzzifiers against brute-force numerical integration of the same
//! aggregated set, on random systems (properties) and hand cases.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fuzzy::norm::{SNorm, TNorm};
use fuzzy::{Defuzzifier, Engine, Term};
use proptest::prelude::*;

/// An engine whose input k sets the activation of output term k directly (Ramp 0 1 on [0, 1]).
fn engine(terms: &[(String, String)], imp: TNorm, agg: SNorm, def: &str) -> Engine {
    let mut s = String::from("Engine: t\n");
    for k in 0..terms.len() {
        s += &format!("InputVariable: a{k}\n  range: 0 1\n  term: on Ramp 0 1\n");
    }
    s += &format!(
        "OutputVariable: y\n  range: -1 1\n  aggregation: {}\n  defuzzifier: {def} 100\n  default: nan\n",
        agg.fll_name()
    );
    for (n, t) in terms {
        s += &format!("  term: {n} {t}\n");
    }
    s += &format!(
        "RuleBlock: b\n  conjunction: Minimum\n  disjunction: Maximum\n  implication: {}\n",
        imp.fll_name()
    );
    for (k, (n, _)) in terms.iter().enumerate() {
        s += &format!("  rule: if a{k} is on then y is {n}\n");
    }
    fuzzy::fll::read(&s).unwrap()
}

/// The aggregated set, evaluated pointwise the way fuzzylite does.
fn aggregated(e: &Engine, h: &[f64], imp: TNorm, agg: SNorm) -> impl Fn(f64) -> f64 {
    let terms: Vec<Term> = e.outputs()[0].terms.clone();
    let h = h.to_vec();
    move |x| {
        terms
            .iter()
            .zip(&h)
            .filter(|(_, &d)| d > 0.0)
            .fold(0.0, |acc, (t, &d)| {
                agg.apply(acc, imp.apply(t.membership(x), d))
            })
    }
}

/// Midpoint rule with n cells: (area, moment).
fn brute(f: &dyn Fn(f64) -> f64, lo: f64, hi: f64, n: usize) -> (f64, f64) {
    let dx = (hi - lo) / n as f64;
    let (mut a, mut m) = (0.0, 0.0);
    for i in 0..n {
        let x = lo + (i as f64 + 0.5) * dx;
        let y = f(x);
        a += y * dx;
        m += x * y * dx;
    }
    (a, m)
}

fn term_strategy() -> impl Strategy<Value = String> {
    let v = -1.2f64..1.2;
    prop_oneof![
        (v.clone(), v.clone(), v.clone()).prop_map(|(a, b, c)| {
            let mut p = [a, b, c];
            p.sort_by(f64::total_cmp);
            format!("Triangle {} {} {}", p[0], p[1], p[2])
        }),
        (v.clone(), v.clone(), v.clone(), v.clone()).prop_map(|(a, b, c, d)| {
            let mut p = [a, b, c, d];
            p.sort_by(f64::total_cmp);
            format!("Trapezoid {} {} {} {}", p[0], p[1], p[2], p[3])
        }),
        (v.clone(), v.clone()).prop_map(|(a, b)| format!("Ramp {a} {b}")),
        (v.clone(), v.clone(), 0.0f64..1.0, 0.0f64..1.0, 0.0f64..1.0).prop_map(
            |(a, b, y0, y1, y2)| {
                let (a, b) = if a < b { (a, b) } else { (b, a) };
                format!("Discrete {a} {y0} {} {y1} {b} {y2}", 0.5 * (a + b))
            }
        ),
    ]
}

fn agg_strategy() -> impl Strategy<Value = SNorm> {
    prop_oneof![
        Just(SNorm::Maximum),
        Just(SNorm::BoundedSum),
        Just(SNorm::UnboundedSum),
        Just(SNorm::AlgebraicSum),
        Just(SNorm::EinsteinSum),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn centroid_and_bisector_match_brute_force(
        ts in proptest::collection::vec(term_strategy(), 1..5),
        hs in proptest::collection::vec(0.05f64..1.0, 5),
        product in any::<bool>(),
        agg in agg_strategy(),
    ) {
        let named: Vec<(String, String)> = ts.iter().enumerate().map(|(i, t)| (format!("T{i}"), t.clone())).collect();
        let imp = if product { TNorm::AlgebraicProduct } else { TNorm::Minimum };
        let h = &hs[..named.len()];
        let e = engine(&named, imp, agg, "Centroid");
        let f = aggregated(&e, h, imp, agg);
        let (a, m) = brute(&f, -1.0, 1.0, 400_000);
        let mut s = e.scratch();
        match e.evaluate(h, &mut s) {
            Ok(out) => {
                prop_assert!(a > 1e-9, "we found area where brute force found none");
                let c = out[0];
                prop_assert!((c - m / a).abs() < 1e-6 * (1.0 + 1.0 / a), "centroid {c} vs {}", m / a);
                let eb = e.with_defuzzifier(&Defuzzifier::Bisector { resolution: 100 }).unwrap();
                let mut sb = eb.scratch();
                let b = eb.evaluate(h, &mut sb).unwrap()[0];
                let (left, _) = brute(&f, -1.0, b, 200_000);
                prop_assert!((left - 0.5 * a).abs() < 1e-6, "bisector {b}: left {left}, half {}", 0.5 * a);
            }
            Err(fuzzy::FuzzyError::NoRuleFired { .. }) => prop_assert!(a < 1e-6, "no area found but brute force has {a}"),
            Err(e) => prop_assert!(false, "{e}"),
        }
    }
}

#[test]
fn gaussians_match_brute_force() {
    let named = vec![
        ("A".to_string(), "Gaussian -0.4 0.2".to_string()),
        ("B".to_string(), "Gaussian 0.1 0.3".to_string()),
        ("C".to_string(), "Triangle 0.2 0.6 0.9".to_string()),
    ];
    for imp in [TNorm::Minimum, TNorm::AlgebraicProduct] {
        for agg in [SNorm::Maximum, SNorm::AlgebraicSum] {
            let h = [0.7, 0.4, 0.9];
            let e = engine(&named, imp, agg, "Centroid");
            let f = aggregated(&e, &h, imp, agg);
            let (a, m) = brute(&f, -1.0, 1.0, 1_000_000);
            let mut s = e.scratch();
            let c = e.evaluate(&h, &mut s).unwrap()[0];
            assert!(
                (c - m / a).abs() < 1e-8,
                "{imp:?} {agg:?}: {c} vs {}",
                m / a
            );
        }
    }
}

#[test]
fn maxima_on_plateaus_and_peaks() {
    // two triangles clipped at different heights: the higher plateau alone is the maximum
    let named = vec![
        ("A".to_string(), "Triangle -1 -0.5 0".to_string()),
        ("B".to_string(), "Triangle 0 0.5 1".to_string()),
    ];
    let e = engine(&named, TNorm::Minimum, SNorm::Maximum, "MeanOfMaximum");
    let mut s = e.scratch();
    // B clipped at 0.5: plateau [0.25, 0.75]
    let v = e.evaluate(&[0.3, 0.5], &mut s).unwrap()[0];
    assert!((v - 0.5).abs() < 1e-12);
    let som = e
        .with_defuzzifier(&Defuzzifier::from_name("som").unwrap())
        .unwrap();
    let mut s2 = som.scratch();
    assert!((som.evaluate(&[0.3, 0.5], &mut s2).unwrap()[0] - 0.25).abs() < 1e-12);
    // equal plateaus on both sides: mean of both is 0
    assert!(e.evaluate(&[0.5, 0.5], &mut s).unwrap()[0].abs() < 1e-12);
    // product implication: isolated peaks at -0.5 (0.3) and 0.5 (0.5): the higher one
    let ep = engine(
        &named,
        TNorm::AlgebraicProduct,
        SNorm::Maximum,
        "MeanOfMaximum",
    );
    let mut sp = ep.scratch();
    assert!((ep.evaluate(&[0.3, 0.5], &mut sp).unwrap()[0] - 0.5).abs() < 1e-12);
}

#[test]
fn clipped_area_centroid_needs_triangles_or_ramps() {
    let named = vec![("A".to_string(), "Gaussian 0 0.3".to_string())];
    let e = engine(&named, TNorm::Minimum, SNorm::Maximum, "Centroid");
    let d = Defuzzifier::from_name("clipped-area-centroid").unwrap();
    assert!(matches!(
        e.with_defuzzifier(&d),
        Err(fuzzy::FuzzyError::Invalid(_))
    ));
}

#[test]
fn sum_aggregation_by_hand() {
    // two full overlapping triangles, unbounded sum: set = A + B, centroid of the sum
    // A: Triangle -1 0 1 (area 1, centroid 0), B: Triangle 0 0.5 1 (area 0.5, centroid 0.5)
    let named = vec![
        ("A".to_string(), "Triangle -1 0 1".to_string()),
        ("B".to_string(), "Triangle 0 0.5 1".to_string()),
    ];
    let e = engine(&named, TNorm::Minimum, SNorm::UnboundedSum, "Centroid");
    let mut s = e.scratch();
    let c = e.evaluate(&[1.0, 1.0], &mut s).unwrap()[0];
    assert!((c - 0.25 / 1.5).abs() < 1e-12);
}
