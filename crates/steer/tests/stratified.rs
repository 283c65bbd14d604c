#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! Stratified planning (§3.4, Eq 3.10–3.11, [GB02]; issue #10): the decoupling test, the
//! gripper of Fig 3.2 steered on its lowest stratum, the gait expansion.

use std::f64::consts::{FRAC_PI_2, PI};

use steer::stratified::{default_options, CheckKind, StratifiedSystem};
use steer::SteerError;

#[test]
fn the_gripper_is_strata_decoupled_exactly() {
    let g = StratifiedSystem::builtin("gripper").unwrap();
    assert_eq!(g.bottom().name, "S12");
    let d = g.decoupling().unwrap();
    assert!(d.decoupled, "{:?}", d.failures);
    assert!(d.failures.is_empty());
    assert_eq!(d.borrowed_from, ["S1", "S2", "S0"]);
    // [lift finger 2, pivot about finger 1] = 0 symbolically, and so on for every pair.
    let commutes: Vec<_> = d
        .checks
        .iter()
        .filter(|c| c.kind == CheckKind::Commutes)
        .collect();
    assert_eq!(commutes.len(), 2 + 2 + 2 * 2);
    assert!(commutes
        .iter()
        .all(|c| c.holds && c.exact && c.max_abs == 0.0));
    // Fig 3.2: S0 has dimension 7, S1 and S2 6, S12 5.
    let dims: Vec<usize> = d.dimensions.iter().map(|x| x.1).collect();
    assert_eq!(dims, [5, 6, 6, 7]);
}

#[test]
fn a_lift_that_tilts_the_disc_is_not_decoupled_and_the_bracket_is_named() {
    // The gripper with finger 2's lift also turning the disc: [lift, pivot about finger 1] ≠ 0.
    let text = StratifiedSystem::builtin_toml("gripper").unwrap().replacen(
        "transitions = [{ name = \"lift finger 2\", components = [\"0\", \"0\", \"0\", \"0\", \"0\", \"0\", \"1\"] }]",
        "transitions = [{ name = \"lift finger 2\", components = [\"0\", \"0\", \"0.3\", \"0\", \"0\", \"0\", \"1\"] }]",
        1,
    );
    let g = StratifiedSystem::from_toml_str(&text, "coupled").unwrap();
    let d = g.decoupling().unwrap();
    assert!(!d.decoupled);
    assert_eq!(d.failures, ["S1: [lift finger 2, pivot about finger 1]"]);
    let c = d.checks.iter().find(|c| !c.holds).unwrap();
    assert!(c.max_abs > 0.1, "{c:?}");
    assert!(
        c.expression.iter().any(|e| e.contains("cos")),
        "{:?}",
        c.expression
    );
    // Planning refuses and says why.
    let x0 = [0.0, 0.0, 0.0, FRAC_PI_2, -FRAC_PI_2, 0.0, 0.0];
    match g.plan(&x0, &x0, &default_options()) {
        Err(SteerError::NotDecoupled { failures, .. }) => {
            assert_eq!(failures, ["S1: [lift finger 2, pivot about finger 1]"])
        }
        other => panic!("expected NotDecoupled, got {other:?}"),
    }
}

#[test]
fn the_two_robots_of_fig_3_12_are_not_decoupled() {
    let t = StratifiedSystem::builtin("two-robot").unwrap();
    let d = t.decoupling().unwrap();
    assert!(!d.decoupled);
    // §3.8.3: S0 dimension 3, S_A 2, S_B 2, S_AB 1 (the text says "codimension" for these).
    let dims: Vec<(String, usize)> = d.dimensions.clone();
    assert_eq!(
        dims,
        [
            ("S_AB".to_string(), 1),
            ("S_A".into(), 2),
            ("S_B".into(), 2),
            ("S0".into(), 3)
        ]
    );
    // Breaking A's contact along the gradient of Eq 3.17 does not commute with A's joints.
    for f in [
        "S_B: [A off the line, A joint 1]",
        "S_B: [A off the line, A joint 2]",
        "S_B: L(A joint 1) gap(A)",
        "S_A: L(B joint) gap(B)",
    ] {
        assert!(
            d.failures.iter().any(|x| x == f),
            "{f} not in {:?}",
            d.failures
        );
    }
    // A along the line keeps both contacts (L = sin t2·(−sin t1) − sin t1·(−sin t2) = 0).
    assert!(d
        .checks
        .iter()
        .any(|c| c.label == "L(A along the line) gap(A)" && c.holds && c.exact));
}

fn gripper_plan() -> (
    StratifiedSystem,
    steer::stratified::StratifiedPlan,
    Vec<f64>,
) {
    let g = StratifiedSystem::builtin("gripper").unwrap();
    // Antipodal grasp; move the disc by (0.4, −0.3), turn it 90°, move both fingers on the rim.
    let from = [0.0, 0.0, 0.0, FRAC_PI_2, -FRAC_PI_2, 0.0, 0.0];
    let to = vec![
        0.4,
        -0.3,
        FRAC_PI_2,
        FRAC_PI_2 + 0.3,
        -FRAC_PI_2 - 0.2,
        0.0,
        0.0,
    ];
    let p = g.plan(&from, &to, &default_options()).unwrap();
    (g, p, to)
}

#[test]
fn the_gripper_is_steered_between_given_states_through_a_gait() {
    let (g, p, to) = gripper_plan();
    assert!(p.report.converged(), "{:?}", p.report.stop);
    assert!(p.error < 0.01, "error {}", p.error);
    // The plan visits both one-finger strata and comes back to S12 between visits.
    let s = &p.strata;
    assert_eq!(s.first().map(String::as_str), Some("S12"));
    assert_eq!(s.last().map(String::as_str), Some("S12"));
    assert!(
        s.iter().any(|x| x == "S1") && s.iter().any(|x| x == "S2"),
        "{s:?}"
    );
    for w in s.windows(2) {
        assert!(
            w[0] == "S12" || w[1] == "S12",
            "{w:?}: strata change through S12"
        );
    }
    // At the end both fingers are down again and the disc is where it was sent.
    assert!(p.final_gap < 1e-9, "gap {}", p.final_gap);
    for (i, v) in to.iter().enumerate().take(5) {
        assert!(
            (p.final_state[i] - v).abs() < 0.01,
            "{i}: {:?}",
            p.final_state
        );
    }
    // While a finger was up it stayed the lift height away from the disc.
    let c = p.min_clearance.unwrap();
    assert!((c - g.lift_time()).abs() < 1e-9, "clearance {c}");
}

#[test]
fn the_gait_reproduces_the_lowest_stratum_plan_end_state() {
    let (_, p, _) = gripper_plan();
    // Eq 3.10 = Eq 3.11: lifts and put-downs cancel because the fields commute.
    assert!(p.gait_mismatch < 1e-8, "mismatch {}", p.gait_mismatch);
    // Every visit to a higher stratum starts with a lift and ends with the put-down.
    for v in p.gait.visits.iter().filter(|v| v.stratum != "S12") {
        assert!(v.flows.first().unwrap().transition, "{v:?}");
        assert!(v.flows.last().unwrap().transition, "{v:?}");
        let lift: f64 = v
            .flows
            .iter()
            .filter(|f| f.transition)
            .map(|f| f.time)
            .sum();
        assert!(lift.abs() < 1e-12);
    }
    // The lowest-stratum word and the gait's motions are the same flows in the same order.
    let motions: Vec<f64> = p
        .gait
        .visits
        .iter()
        .flat_map(|v| v.flows.iter().filter(|f| !f.transition).map(|f| f.time))
        .collect();
    let word: Vec<f64> = p.report.inputs().flows.iter().map(|f| f.time).collect();
    assert_eq!(motions, word);
}

#[test]
fn bad_files_and_states_are_refused_with_reasons() {
    let e = StratifiedSystem::from_toml_str("state = []\n", "t").unwrap_err();
    assert!(e.to_string().contains("state list is empty"), "{e}");
    let bad = StratifiedSystem::builtin_toml("gripper").unwrap().replacen(
        "contacts = [\"finger 1\"]",
        "contacts = [\"finger 3\"]",
        1,
    );
    let e = StratifiedSystem::from_toml_str(&bad, "t").unwrap_err();
    assert!(e.to_string().contains("finger 3"), "{e}");
    let g = StratifiedSystem::builtin("gripper").unwrap();
    let off = [0.0, 0.0, 0.0, 0.0, PI, 0.5, 0.0];
    let e = g.plan(&off, &off, &default_options()).unwrap_err();
    assert!(e.to_string().contains("off the lowest stratum"), "{e}");
    // The two robots have no coordinate chart on S_AB to plan in.
    let t = StratifiedSystem::builtin("two-robot").unwrap();
    assert!(t
        .reduced()
        .unwrap_err()
        .to_string()
        .contains("not a state variable"));
}
