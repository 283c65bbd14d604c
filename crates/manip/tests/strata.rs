#![allow(clippy::unwrap_used, clippy::expect_used)]
//! `manip strata`: the decoupling test, the gripper's plan as JSON, bad input exits 2.

mod common;
use common::{assert_bad_input, manip};

const FROM: &str = "0,0,0,1.5707963267948966,-1.5707963267948966,0,0";
const TO: &str = "0.4,-0.3,1.5707963267948966,1.8707963267948966,-1.7707963267948966,0,0";

#[test]
fn gripper_plan_as_json() {
    let out = manip(&[
        "strata", "--system", "gripper", "--from", FROM, "--to", TO, "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["decoupled"], true);
    assert_eq!(v["bottom"], "S12");
    let p = &v["plan"];
    assert!(p["error"].as_f64().unwrap() < 0.01);
    assert!(p["gait_mismatch"].as_f64().unwrap() < 1e-8);
    let strata: Vec<&str> = p["strata"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap())
        .collect();
    assert_eq!(strata.first(), Some(&"S12"));
    assert_eq!(strata.last(), Some(&"S12"));
    assert!(strata.contains(&"S1") && strata.contains(&"S2"));
    assert_eq!(p["final"].as_array().unwrap().len(), 7);
}

#[test]
fn two_robot_text_names_the_failing_brackets() {
    let out = manip(&["strata", "--system", "two-robot"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let s = String::from_utf8_lossy(&out.stdout);
    assert!(s.contains("decoupled: no"), "{s}");
    assert!(s.contains("[A off the line, A joint 1]"), "{s}");
}

#[test]
fn bad_input_exits_2() {
    assert_bad_input(&["strata", "--system", "no-such-system"]);
    assert_bad_input(&["strata", "--system", "gripper", "--from", FROM]);
    assert_bad_input(&["strata", "--system", "gripper", "--from", "0,0", "--to", TO]);
    // Not decoupled: planning refused.
    assert_bad_input(&[
        "strata",
        "--system",
        "two-robot",
        "--from",
        "1.0471975511965976,1.0471975511965976,1.0471975511965976",
        "--to",
        "1.0471975511965976,1.0471975511965976,1.0471975511965976",
    ]);
}
