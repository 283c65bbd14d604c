//! FLL: write -> read is the identity (controllers and outputs), files in fuzzylite's own
//! export style load, and malformed files fail with line and column.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fuzzy::fll::{read, write};
use fuzzy::{Engine, FuzzyError};

/// fuzzylite 6's example `mamdani/ObstacleAvoidance.fll`, as its FllExporter writes it.
const OBSTACLE: &str = "\
Engine: ObstacleAvoidance
InputVariable: obstacle
  enabled: true
  range: 0.000 1.000
  lock-range: false
  term: left Ramp 1.000 0.000
  term: right Ramp 0.000 1.000
OutputVariable: mSteer
  enabled: true
  range: 0.000 1.000
  lock-range: false
  aggregation: Maximum
  defuzzifier: Centroid 100
  default: nan
  lock-previous: false
  term: left Ramp 1.000 0.000
  term: right Ramp 0.000 1.000
RuleBlock: mamdani
  enabled: true
  conjunction: none
  disjunction: none
  implication: AlgebraicProduct
  activation: General
  rule: if obstacle is left then mSteer is right
  rule: if obstacle is right then mSteer is left
";

/// Everything the reader knows, in one file (comments, FLL 5 keys, hedges, parentheses, or,
/// weights, heights, Gaussians, Discrete, two outputs, two blocks).
const KITCHEN: &str = "\
# a comment line
Engine: kitchen   # trailing comment
description: every feature at once
InputVariable: temp
  description: degrees
  enabled: true
  range: -10 40.5
  lock-range: true
  term: cold Trapezoid -inf -inf 0 10
  term: mild Gaussian 15 5 0.8
  term: hot Discrete 20 0 30 1 40.5 1
InputVariable: hum
  enabled: false
  range: 0 100
  lock-range: false
  term: dry Rectangle 0 30
  term: wet Triangle 30 100 100
OutputVariable: fan
  enabled: true
  range: 0 1
  lock-range: true
  accumulation: AlgebraicSum
  defuzzifier: Bisector 500
  default: 0.25
  lock-valid: true
  term: off Ramp 0.5 0
  term: on Ramp 0.5 1 0.9
OutputVariable: heat
  enabled: true
  range: 0 1
  lock-range: false
  aggregation: BoundedSum
  defuzzifier: MeanOfMaximum 100
  default: nan
  lock-previous: false
  term: low Triangle 0 0 0.5
  term: high Triangle 0.5 1 1
RuleBlock: one
  enabled: true
  conjunction: AlgebraicProduct
  disjunction: AlgebraicSum
  activation: Minimum
  rule: if temp is very hot or temp is somewhat mild and hum is not wet then fan is on with 0.75
  rule: if (temp is cold or temp is mild) and hum is any then fan is off and heat is very high
  rule: if temp is cold and (hum is dry and temp is not hot) then heat is high
RuleBlock:
  enabled: false
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  rule: if temp is extremely seldom hot then heat is low
";

fn roundtrip(e: &Engine) {
    let text = write(e);
    let back = read(&text).unwrap_or_else(|err| panic!("{err}\n{text}"));
    assert_eq!(&back, e, "write -> read changed the controller:\n{text}");
    assert_eq!(write(&back), text, "writing is not stable");
}

fn outputs(e: &Engine, x: &[f64]) -> Vec<Result<Vec<f64>, String>> {
    let mut s = e.scratch();
    (0..3)
        .map(|_| {
            e.evaluate(x, &mut s)
                .map(|v| v.to_vec())
                .map_err(|e| e.to_string())
        })
        .collect()
}

#[test]
fn builtins_roundtrip() {
    for name in fuzzy::slip::BUILTIN_NAMES {
        let e = fuzzy::slip::builtin(name).unwrap();
        roundtrip(&e);
        let back = read(&write(&e)).unwrap();
        for k in 0..50 {
            let x = [
                5.0 * k as f64 / 49.0 - 0.5,
                27.5 + 4.0 * ((k * 7) % 50) as f64 / 49.0,
            ];
            assert_eq!(outputs(&e, &x), outputs(&back, &x));
        }
    }
}

#[test]
fn fuzzylite_style_files_load_and_roundtrip() {
    let e = read(OBSTACLE).unwrap();
    roundtrip(&e);
    // product implication of two ramps: y = 0.25 -> right at 0.25, left at 0.75
    let mut s = e.scratch();
    let v = e.evaluate(&[0.25], &mut s).unwrap()[0];
    // centroid of 0.75*ramp_up + max with 0.25*ramp_down, checked against brute force
    let f = |y: f64| (0.75 * y).max(0.25 * (1.0 - y));
    let n = 200_000;
    let (mut a, mut m) = (0.0, 0.0);
    for i in 0..n {
        let y = (i as f64 + 0.5) / n as f64;
        a += f(y);
        m += y * f(y);
    }
    assert!((v - m / a).abs() < 1e-8);

    let k = read(KITCHEN).unwrap();
    roundtrip(&k);
    assert_eq!(k.inputs()[0].range, (-10.0, 40.5));
    assert_eq!(k.rule_blocks()[0].implication, fuzzy::norm::TNorm::Minimum);
    assert_eq!(k.rule_blocks()[0].rules[0].weight, 0.75);
    let back = read(&write(&k)).unwrap();
    for t in [-20.0, 0.0, 12.5, 25.0, 50.0] {
        assert_eq!(outputs(&k, &[t, 50.0]), outputs(&back, &[t, 50.0]));
    }
}

#[test]
fn precedence_and_parentheses_survive() {
    let k = read(KITCHEN).unwrap();
    let text = write(&k);
    assert!(text.contains(
        "rule: if temp is very hot or temp is somewhat mild and hum is not wet then fan is on with 0.75"
    ));
    assert!(text.contains("rule: if (temp is cold or temp is mild) and hum is any then"));
    assert!(text.contains("rule: if temp is cold and (hum is dry and temp is not hot) then"));
}

fn parse_err(text: &str) -> (usize, usize, String) {
    match read(text) {
        Err(FuzzyError::Parse {
            line,
            column,
            message,
        }) => (line, column, message),
        other => panic!("expected a parse error, got {other:?}"),
    }
}

#[test]
fn malformed_files_report_line_and_column() {
    let cases: &[(&str, &str, usize, usize, &str)] = &[
        ("range: 0.000 1.000", "range: 0.000 x1", 4, 16, "'x1' is not a number"),
        ("term: left Ramp 1.000 0.000", "term: left Ramp 1.000", 6, 14, "Ramp takes 2"),
        ("term: left Ramp 1.000 0.000", "term: left Sigmoid 1 0", 6, 14, "not supported"),
        ("lock-range: false\n  term: left", "lokc-range: false\n  term: left", 5, 3, "unknown key 'lokc-range'"),
        ("then mSteer is right", "then mSteer is rihgt", 24, 44, "'rihgt' is not a term"),
        ("if obstacle is left then", "if obstacle si left then", 24, 21, "expected 'is'"),
        ("aggregation: Maximum", "aggregation: Maxmum", 12, 16, "not an S-norm"),
        ("enabled: true\n  range: 0.000 1.000\n  lock-range: false\n  term: left Ramp 1.000 0.000\n  term: right Ramp 0.000 1.000\nOutputVariable",
         "enabled: yes\n  range: 0.000 1.000\n  lock-range: false\n  term: left Ramp 1.000 0.000\n  term: right Ramp 0.000 1.000\nOutputVariable", 3, 12, "true or false"),
    ];
    for (from, to, line, col, msg) in cases {
        assert!(OBSTACLE.contains(from), "{from}");
        let bad = OBSTACLE.replacen(from, to, 1);
        let (l, c, m) = parse_err(&bad);
        assert_eq!((l, c), (*line, *col), "{to}: {m}");
        assert!(m.contains(msg), "{to}: {m}");
        // and the Display names both
        let shown = read(&bad).unwrap_err().to_string();
        assert!(
            shown.contains(&format!("line {line}, column {col}")),
            "{shown}"
        );
    }
    let (l, _, m) = parse_err("InputVariable: a\n  range: 0 1\n");
    assert_eq!(l, 1);
    assert!(
        m.contains("before any section") || m.contains("Engine"),
        "{m}"
    );
    let (l, c, m) = parse_err("Engine: e\n  description: x\nbogus line\n");
    assert_eq!((l, c), (3, 1));
    assert!(m.contains("key: value"), "{m}");
    let (l, c, m) = parse_err(
        &fuzzy::slip::builtin_source("slip-ball")
            .unwrap()
            .replace("weight force 1", "weight forse 1"),
    );
    assert!(m.contains("'forse' is not an input"), "{m}");
    assert!(l > 40 && c > 40);
}

#[test]
fn extension_is_a_comment_to_fuzzylite() {
    // The file's standard line is what fuzzylite uses; ours is the '#@' line.
    let src = fuzzy::slip::builtin_source("slip-ball").unwrap();
    let e = read(src).unwrap();
    let out = &e.outputs()[0];
    assert!(matches!(
        out.defuzzifier,
        fuzzy::Defuzzifier::ClippedAreaCentroid { weight_input: Some(0), weight } if weight == 1.0
    ));
    assert_eq!(
        out.fll_defuzzifier,
        Some(fuzzy::Defuzzifier::Centroid { resolution: 1000 })
    );
    // without the extension line the same file is a plain centroid controller
    let plain: String = src
        .lines()
        .filter(|l| !l.contains("#@"))
        .map(|l| format!("{l}\n"))
        .collect();
    let p = read(&plain).unwrap();
    assert_eq!(
        p.outputs()[0].defuzzifier,
        fuzzy::Defuzzifier::Centroid { resolution: 1000 }
    );
    assert_eq!(p.outputs()[0].fll_defuzzifier, None);
}
