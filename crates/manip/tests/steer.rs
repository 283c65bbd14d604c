#![allow(clippy::unwrap_used, clippy::expect_used)]
//! `manip steer`: the JSON contract (DESIGN.md), the plot, and exit code 2 on bad input.

use std::process::Command;

fn manip(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_manip"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn car_json_contract_and_plot() {
    let svg = std::env::temp_dir().join(format!("manip-steer-{}.svg", std::process::id()));
    let out = manip(&[
        "steer",
        "--system",
        "car",
        "--from",
        "0,0,0,0",
        "--to",
        "1,1,0,0",
        "--json",
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let err = v["error"].as_f64().unwrap();
    assert!(err < 0.01);
    assert_eq!(v["final"].as_array().unwrap().len(), 4);
    let it = v["iterations"].as_array().unwrap();
    assert_eq!(it.len(), 3);
    assert!(it[0]["error"].as_f64().unwrap() > 0.5);
    let inputs = v["inputs"].as_array().unwrap();
    assert_eq!(inputs[0]["field"], "g1");
    assert!(inputs.iter().all(|f| f["time"].as_f64().is_some()));
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") || text.contains("<svg"));
    assert!(text.matches("<polyline").count() > 20, "outlines drawn");
    std::fs::remove_file(&svg).ok();
}

#[test]
fn critical_distance_and_files() {
    let out = manip(&[
        "steer",
        "--system",
        "car",
        "--from",
        "0,0,0,0",
        "--to",
        "1,1,0,0",
        "--critical-distance",
        "0.70710678",
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["iterations"].as_array().unwrap().len(), 3);
    assert!(v["error"].as_f64().unwrap() < 0.01);
    let out = manip(&[
        "steer",
        "--system",
        "chained4",
        "--from",
        "0,0,0,0",
        "--to",
        "0.3,-0.2,0.4,0.1",
        "--max-iter",
        "1",
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["error"].as_f64().unwrap() < 1e-8);
}

#[test]
fn bad_input_exits_2() {
    for args in [
        vec![
            "steer", "--system", "car", "--from", "0,0,0,0", "--to", "1,1,0,2",
        ],
        vec![
            "steer", "--system", "car", "--from", "0,0,0", "--to", "1,1,0,0",
        ],
        vec!["steer", "--system", "nosuch", "--from", "0", "--to", "1"],
        vec![
            "steer", "--system", "car", "--from", "0,0,0,0", "--to", "1,1,0,0", "--tol", "-1",
        ],
    ] {
        let out = manip(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(!out.stderr.is_empty());
        assert!(out.stdout.is_empty());
    }
}
