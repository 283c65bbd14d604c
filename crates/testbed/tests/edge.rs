#![allow(clippy::unwrap_used, clippy::expect_used)]
//! Edge detection (§6.3.2, Fig 6.18): the rule on hand-made readings, the clipped patch, and a
//! handful of noisy approaches.

use testbed::edge::{edge_rates, ApproachConfig, EdgeCall, EdgeDetector, EdgeRule};
use testbed::Bench;

#[test]
fn rule_on_readings() {
    let rule = EdgeRule::default();
    // All six loaded: a face (Fig 6.18 a).
    assert_eq!(
        rule.classify(&[1.0, 0.8, 0.9, 1.1, 0.8, 0.7]),
        EdgeCall::Face
    );
    // Top sensors 1, 2, 6 empty: an edge (Fig 6.18 b).
    assert_eq!(
        rule.classify(&[0.0, 0.05, 1.2, 1.5, 1.1, 0.0]),
        EdgeCall::Edge
    );
    assert_eq!(rule.classify(&[0.0; 6]), EdgeCall::NoContact);
    let mut d = EdgeDetector::new(rule);
    assert!(!d.update(&[0.0, 0.0, 1.0, 1.0, 1.0, 0.0]));
    assert!(d.update(&[0.0, 0.0, 1.0, 1.0, 1.0, 0.0])); // persist = 2
    assert!(!d.update(&[1.0; 6]));
}

#[test]
fn a_few_noisy_approaches() {
    let cfg = ApproachConfig {
        approaches: 6,
        noise: 0.05,
        ..ApproachConfig::default()
    };
    let r = edge_rates(&Bench::cube(), EdgeRule::default(), cfg).unwrap();
    assert_eq!(r.detected + r.false_positives + r.false_negatives, 6);
    // At low noise every approach is called within `near` of the edge, none early.
    assert_eq!(r.detected, 6, "{r:?}");
    assert!(r.detect_distance.iter().all(|d| *d < cfg.near));
    // With no edge in sight (rule that never fires) every approach is a false negative.
    let never = EdgeRule {
        top_fraction: 0.0,
        ..EdgeRule::default()
    };
    let r = edge_rates(&Bench::cube(), never, cfg).unwrap();
    assert_eq!(r.false_negatives, 6);
}
