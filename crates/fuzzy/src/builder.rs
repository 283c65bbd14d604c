//! Controllers from ranges alone (§6.5: "software was developed to build a fuzzy inference
//! system with only the range of the input and output variables provided"), following the
//! construction of appendix C.11 (`fuzzy_ctlr.c`).

use crate::defuzz::Defuzzifier;
use crate::engine::{Engine, InputVariable, OutputVariable};
use crate::error::{FuzzyError, Result};
use crate::norm::{SNorm, TNorm};
use crate::rule::{Activation, Rule, RuleBlock};
use crate::term::Term;

/// Labels of the five sets, appendix C.11: LN, N, Z, P, LP.
pub const FIVE_SET_NAMES: [&str; 5] = ["LN", "N", "Z", "P", "LP"];

/// The slip controller's rule table, appendix C.11 (`rules[][]`): `SLIP_RULES[force][x]` is the
/// output set (0..4 = LN..LP). Fig 5.9 prints the same table with other labels.
pub const SLIP_RULES: [[usize; 5]; 5] = [
    [4, 4, 4, 3, 2],
    [4, 4, 3, 2, 1],
    [4, 3, 2, 1, 0],
    [3, 2, 1, 0, 0],
    [2, 1, 0, 0, 0],
];

/// Five sets over `[lo, hi]` (appendix C.11, SPEC "The fuzzy controller"): exterior sets with
/// peaks at the ends and span range/4 (Eq 3.31, a = 1), interior sets with peaks at range/4
/// steps and span range/2 (Eq 3.31, a = 2).
pub fn five_sets(lo: f64, hi: f64) -> Result<Vec<Term>> {
    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
        return Err(FuzzyError::Input(format!(
            "five-set range must be finite with lo < hi, got [{lo}, {hi}]"
        )));
    }
    let range = hi - lo;
    let mut t = Vec::with_capacity(5);
    t.push(Term::exterior_left(FIVE_SET_NAMES[0], lo, range / 4.0));
    for i in 1..4 {
        t.push(Term::interior(
            FIVE_SET_NAMES[i],
            lo + (i as f64 * range) / 4.0,
            range / 2.0,
        ));
    }
    t.push(Term::exterior_right(FIVE_SET_NAMES[4], hi, range / 4.0));
    Ok(t)
}

/// An input variable with [`five_sets`].
pub fn five_set_input(name: &str, lo: f64, hi: f64) -> Result<InputVariable> {
    Ok(InputVariable {
        name: name.into(),
        description: String::new(),
        enabled: true,
        range: (lo, hi),
        lock_range: false,
        terms: five_sets(lo, hi)?,
    })
}

/// An output variable with [`five_sets`], max aggregation, the dissertation's defuzzifier and
/// output 0 when no rule fires (appendix C.11: `dx = 0` when `atot == 0`).
pub fn five_set_output(name: &str, lo: f64, hi: f64) -> Result<OutputVariable> {
    Ok(OutputVariable {
        name: name.into(),
        description: String::new(),
        enabled: true,
        range: (lo, hi),
        lock_range: false,
        aggregation: SNorm::Maximum,
        defuzzifier: Defuzzifier::ClippedAreaCentroid {
            weight_input: None,
            weight: 1.0,
        },
        fll_defuzzifier: Some(Defuzzifier::Centroid { resolution: 1000 }),
        default: 0.0,
        lock_previous: false,
        terms: five_sets(lo, hi)?,
    })
}

/// The slip / acquisition controller of §5.3 and appendix C.11 from ranges alone: inputs
/// `force` (volts) and `x` (inches, station frame), output `dx` (inches), the rule table
/// [`SLIP_RULES`], AND = min, and the dissertation's defuzzifier with weight `force_weight` on
/// rules whose strength came from the force (appendix C.11 `wgt`; 1.0, §6.4.2 tried 1.5).
pub fn slip_controller(
    name: &str,
    force: (f64, f64),
    x: (f64, f64),
    dx: (f64, f64),
    force_weight: f64,
) -> Result<Engine> {
    let inputs = vec![
        five_set_input("force", force.0, force.1)?,
        five_set_input("x", x.0, x.1)?,
    ];
    let mut out = five_set_output("dx", dx.0, dx.1)?;
    out.defuzzifier = Defuzzifier::ClippedAreaCentroid {
        weight_input: Some(0),
        weight: force_weight,
    };
    let outputs = vec![out];
    let rules = crate::engine::with_vocabulary(&inputs, &outputs, |vocab| {
        let mut rules = Vec::with_capacity(25);
        // appendix C.11 order: x outer, force inner
        for xi in 0..5 {
            for (fi, row) in SLIP_RULES.iter().enumerate() {
                let text = format!(
                    "if force is {} and x is {} then dx is {}",
                    FIVE_SET_NAMES[fi], FIVE_SET_NAMES[xi], FIVE_SET_NAMES[row[xi]]
                );
                rules.push(Rule::parse(&text, vocab).map_err(|(_, m)| FuzzyError::Invalid(m))?);
            }
        }
        Ok::<_, FuzzyError>(rules)
    })?;
    let block = RuleBlock {
        name: "slip".into(),
        description: String::new(),
        enabled: true,
        conjunction: Some(TNorm::Minimum),
        disjunction: Some(SNorm::Maximum),
        implication: TNorm::Minimum,
        activation: Activation::General,
        activation_written: true,
        rules,
    };
    Engine::new(name, "", inputs, outputs, vec![block])
}
