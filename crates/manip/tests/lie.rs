#![allow(clippy::unwrap_used, clippy::expect_used)]
//! `manip lie`: the JSON contract (DESIGN.md) and exit code 2 on bad input.

mod common;
use common::manip;

#[test]
fn car_json_contract() {
    let out = manip(&["lie", "--system", "car", "--json"]);
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let basis = v["basis"].as_array().unwrap();
    let labels: Vec<&str> = basis.iter().map(|b| b["label"].as_str().unwrap()).collect();
    assert_eq!(
        labels,
        ["g1", "g2", "[g1,g2]", "[g1,[g1,g2]]", "[g2,[g1,g2]]"]
    );
    assert_eq!(basis[3]["length"], 3);
    assert_eq!(basis[3]["value"], serde_json::json!([0.0, 1.0, 0.0, 0.0]));
    assert_eq!(v["rank"], 4);
    assert_eq!(v["controllable"], true);
    assert_eq!(
        v["closure"],
        serde_json::json!(["g1", "g2", "[g1,g2]", "[g1,[g1,g2]]"])
    );
}

#[test]
fn depth_at_param_and_files() {
    let out = manip(&[
        "lie",
        "--system",
        "car",
        "--depth",
        "4",
        "--at",
        "0,0,0.5,-0.3",
        "--param",
        "l=2",
        "--json",
    ]);
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["basis"].as_array().unwrap().len(), 8);
    let g3 = v["basis"][2]["value"][2].as_f64().unwrap();
    assert!((g3 + 1.0 / (2.0 * 0.3_f64.cos().powi(2))).abs() < 1e-14);
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../lie/systems/sphere-plane.toml"
    );
    let out = manip(&["lie", "--system", file]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("rank 5 of 5"), "{text}");
}

#[test]
fn bad_input_exits_2() {
    for args in [
        &["lie", "--system", "nope"][..],
        &["lie", "--system", "car", "--at", "1,2"],
        &["lie", "--system", "car", "--at", "a,b,c,d"],
        &["lie", "--system", "car", "--depth", "0"],
        &["lie", "--system", "car", "--depth", "99"],
        &["lie", "--system", "car", "--param", "k=1"],
        &["lie", "--system", "car", "--param", "l"],
    ] {
        let out = manip(args);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(out.stdout.is_empty());
    }
}

/// Output into a pipe that is already closed (`manip … | head` after head exits) ends the
/// program quietly, without a panic message.
#[test]
fn closed_stdout_is_not_a_panic() {
    use std::process::{Command, Stdio};
    let mut child = Command::new(env!("CARGO_BIN_EXE_manip"))
        .args(["lie", "--system", "sphere-sphere", "--depth", "4"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take()); // the reader goes away before anything is written
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
}
