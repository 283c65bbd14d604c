//! `manip fuzzy`: the JSON contract, exit codes, and the surface SVG.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;
use common::manip;

#[test]
fn json_outputs_and_fired_rules() {
    let o = manip(&[
        "fuzzy",
        "--controller",
        "slip-ball",
        "--input",
        "force=2",
        "--input",
        "x=29.5",
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["outputs"]["dx"], 0.0);
    assert_eq!(v["fired"].as_array().unwrap().len(), 1);
    // all four rules into LP at 0.5: exact centroid 29/36
    let o = manip(&[
        "fuzzy",
        "--controller",
        "slip-ball",
        "--input",
        "force=0.5",
        "--input",
        "x=28.375",
        "--json",
        "--defuzzifier",
        "centroid",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!((v["outputs"]["dx"].as_f64().unwrap() - 29.0 / 36.0).abs() < 1e-12);
    let o = manip(&[
        "fuzzy",
        "--controller",
        "slip-ball",
        "--at",
        "2,29.5",
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["outputs"]["dx"], 0.0);
    assert_eq!(
        manip(&["fuzzy", "--controller", "slip-ball", "--at", "2"])
            .status
            .code(),
        Some(2)
    );
}

#[test]
fn bad_input_exits_2() {
    for args in [
        vec![
            "fuzzy",
            "--controller",
            "slip-ball",
            "--input",
            "force=x",
            "--input",
            "x=29",
        ],
        vec!["fuzzy", "--controller", "slip-ball", "--input", "force=1"],
        vec![
            "fuzzy",
            "--controller",
            "slip-ball",
            "--input",
            "forse=1",
            "--input",
            "x=29",
        ],
        vec![
            "fuzzy",
            "--controller",
            "no-such-controller",
            "--input",
            "force=1",
        ],
        vec![
            "fuzzy",
            "--controller",
            "slip-ball",
            "--input",
            "force=1",
            "--input",
            "x=29",
            "--defuzzifier",
            "wavg",
        ],
        vec![
            "fuzzy",
            "--controller",
            "slip-ball",
            "--input",
            "force=nan",
            "--input",
            "x=29",
        ],
    ] {
        common::assert_bad_input(&args);
    }
    let dir = std::env::temp_dir().join(format!("manip-fuzzy-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.fll");
    std::fs::write(&bad, "Engine: e\nInputVariable: a\n  range: 0 one\n").unwrap();
    let o = manip(&[
        "fuzzy",
        "--controller",
        bad.to_str().unwrap(),
        "--input",
        "a=1",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("line 3, column 12"));
}

#[test]
fn surface_svg_is_written() {
    let dir = std::env::temp_dir().join(format!("manip-fuzzy-svg-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let svg = dir.join("surface.svg");
    let o = manip(&[
        "fuzzy",
        "--controller",
        "slip-cube",
        "--surface",
        svg.to_str().unwrap(),
        "--grid",
        "20",
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") && text.trim_end().ends_with("</svg>"));
    assert!(
        text.matches("<polyline").count() > 15,
        "membership curves drawn"
    );
    assert!(text.matches("<rect").count() > 400, "heat map cells drawn");
    // no temporary file left behind
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .collect();
    assert_eq!(left.len(), 1);
}
