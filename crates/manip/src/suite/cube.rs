//! The cube (issue #9): fixed-point manipulation with face and edge grasps beside Table 6.2
//! (§6.1.2, §6.3.1), and the edge-detection rule's rates over noisy approaches (§6.3.2,
//! Fig 6.18).

use crate::cmd::run::SuiteOptions;
use crate::error::CliError;
use crate::report::{Section, Table};
use crate::suite::testbed::{header, outcome_cells, run, stop_reason};
use serde_json::json;
use testbed::edge::{
    approach_traces, edge_rates, judge_rates, mean_min_max, side_rates_from, ApproachConfig,
    CentroidRule, EdgeRule, EdgeSide, Judge, SideRule,
};
use testbed::Bench;

/// Table 6.2's trials: the file and the dissertation's result.
const ROWS: [(&str, &str, &str); 6] = [
    (
        "1: x translation, rigid fingers, face grasp",
        include_str!("../../../../examples/table-6.2-1-x-translation-rigid-plane.toml"),
        "1.5 in",
    ),
    (
        "2: z rotation, rigid fingers, face grasp",
        include_str!("../../../../examples/table-6.2-2-z-rotation-rigid-plane.toml"),
        "49°",
    ),
    (
        "3: z translation, rigid fingers, edge grasp",
        include_str!("../../../../examples/table-6.2-3-z-translation-rigid-edge.toml"),
        "could not acquire",
    ),
    (
        "4: z rotation, compliant fingers, face grasp",
        include_str!("../../../../examples/table-6.2-4-z-rotation-compliant-plane.toml"),
        "46°",
    ),
    (
        "5: x translation, compliant fingers, edge grasp",
        include_str!("../../../../examples/table-6.2-5-x-translation-compliant-edge.toml"),
        "done (no amount)",
    ),
    (
        "6: x rotation, compliant fingers, edge grasp",
        include_str!("../../../../examples/table-6.2-6-x-rotation-compliant-edge.toml"),
        "done (no amount)",
    ),
];

/// Table 6.2 beside the dissertation, and the edge rule's false-positive / false-negative rates.
pub fn cube(opts: &SuiteOptions) -> Result<Section, CliError> {
    let mut rows = Vec::new();
    let mut results = Vec::new();
    for (label, text, dissertation) in ROWS {
        let (_, out) = run(text)?;
        let m = &out.metrics;
        let stop = stop_reason(&out);
        let mut cells = outcome_cells(label, m, stop);
        let t = m.translation;
        cells.push(format!(
            "{:.2} in",
            (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt()
        ));
        cells.push(dissertation.to_string());
        rows.push(cells);
        results.push(
            json!({ "experiment": out.name, "label": label, "metrics": m, "error": out.error }),
        );
    }
    let approaches = if opts.quick { 10 } else { 100 };
    let rule = EdgeRule::default();
    let mut rates = Vec::new();
    let mut rate_text = Vec::new();
    for noise in [0.005, 0.05, 0.2, 0.5] {
        let config = ApproachConfig {
            approaches,
            noise,
            ..ApproachConfig::default()
        };
        let r = edge_rates(&Bench::cube(), rule, config)
            .map_err(|e| CliError::internal(e.to_string()))?;
        let n = r.detect_distance.len().max(1) as f64;
        let mean = r.detect_distance.iter().sum::<f64>() / n;
        rate_text.push(format!(
            "σ = {noise} V: {} false positives, {} false negatives of {approaches}, called {mean:.3} in \
             from the edge on average",
            r.false_positives, r.false_negatives
        ));
        rates.push(json!({
            "noise_v": noise, "approaches": approaches,
            "false_positives": r.false_positives, "false_negatives": r.false_negatives,
            "fp_rate": r.fp_rate, "fn_rate": r.fn_rate, "mean_detect_distance_in": mean,
            "sample_fp": [r.sample_fp.0, r.sample_fp.1], "sample_fn": [r.sample_fn.0, r.sample_fn.1],
        }));
    }
    // The general rule (any side; decision 0760) on approaches towards each edge of the face.
    let side_rule = SideRule::default();
    let model = testbed::SensorModel::new(&Bench::cube().sensors)
        .map_err(|e| CliError::internal(e.to_string()))?;
    let mut side_rates = Vec::new();
    let mut side_text = Vec::new();
    for side in EdgeSide::ALL {
        let base = ApproachConfig {
            approaches,
            ..ApproachConfig::default()
        };
        let traces = approach_traces(&Bench::cube(), &base, side)
            .map_err(|e| CliError::internal(e.to_string()))?;
        let mut cells = Vec::new();
        for noise in [0.005, 0.05, 0.2, 0.5] {
            let r = side_rates_from(&traces, &model, side_rule, ApproachConfig { noise, ..base })
                .map_err(|e| CliError::internal(e.to_string()))?;
            let d = mean_min_max(&r.detect_distance);
            cells.push(format!(
                "σ {noise} V: {}/{}/{} FP/FN/wrong, {}",
                r.false_positives,
                r.false_negatives,
                r.wrong_direction,
                d.map_or("none called".into(), |d| format!(
                    "{:.3} in ({:.3}–{:.3})",
                    d[0], d[1], d[2]
                ))
            ));
            side_rates.push(json!({
                "edge": side.name(), "beyond_face": traces.first().map(|t| t.beyond),
                "noise_v": noise, "approaches": approaches,
                "false_positives": r.false_positives, "false_negatives": r.false_negatives,
                "wrong_direction": r.wrong_direction, "detected": r.detected,
                "detect_distance_in": d.map(|d| json!({"mean": d[0], "min": d[1], "max": d[2]})),
                "sample_fp": [r.sample_fp.0, r.sample_fp.1], "sample_fn": [r.sample_fn.0, r.sample_fn.1],
            }));
        }
        side_text.push(format!("{} edge — {}", side.name(), cells.join("; ")));
    }
    // Contacts off the grid's centre (fingertips tilted up to 5°, as after rolling), σ 0.05 V:
    // the centred shares against the centroid offset from the plan's full patch.
    let mut tilt_text = Vec::new();
    for side in EdgeSide::ALL {
        let config = ApproachConfig {
            approaches,
            tilt: 5f64.to_radians(),
            ..ApproachConfig::default()
        };
        let traces = approach_traces(&Bench::cube(), &config, side)
            .map_err(|e| CliError::internal(e.to_string()))?;
        let mut cells = Vec::new();
        for judge in [
            Judge::Shares(side_rule),
            Judge::CentroidAtChart(CentroidRule::default()),
        ] {
            let r = judge_rates(&traces, &model, judge, config)
                .map_err(|e| CliError::internal(e.to_string()))?;
            cells.push(format!(
                "{} {}/{}/{}",
                judge.name(),
                r.false_positives,
                r.false_negatives,
                r.wrong_direction
            ));
            side_rates.push(json!({
                "edge": side.name(), "judge": judge.name(), "tilt_deg": 5.0,
                "noise_v": config.noise, "approaches": approaches,
                "false_positives": r.false_positives, "false_negatives": r.false_negatives,
                "wrong_direction": r.wrong_direction, "detected": r.detected,
            }));
        }
        tilt_text.push(format!("{}: {}", side.name(), cells.join(", ")));
    }
    Ok(Section {
        id: "cube".into(),
        title: "The cube: face and edge grasps (Table 6.2) and edge detection (Fig 6.18)".into(),
        text: vec![
            "The balsa cube (face distance 2.875 in, appendix C.1) on its table, PCwF; \"rigid\" \
             fingers are 2.25-inch racquet balls at 200 lbf/in, compliant ones the sensing \
             fingertips; edge grasps turn the cube 45° about z first (§6.3.1). Each trial asks \
             for 1.5 in or 90° to find the limit. The fuzzy loop is the dissertation's, undamped: \
             with the step halving the ball's closed loop uses (decision 0660) it settles at \
             ≈0.6 lbf per finger on the rigid cube, the face rotations drop it (69.5°, 36.5°) and \
             the edge grasps do not lift it; undamped it squeezes ≈4 lbf."
                .into(),
            "Differences: our fingertips are placed exactly and move in step, so the cube is not \
             pushed out of the grasp as the physical one was; the limits are joint limits or the \
             target instead of the dissertation's 49° and 46°, and the edge grasp with rigid \
             fingers, which the dissertation could not acquire, is held."
                .into(),
            format!(
                "Edge detection (§6.3.2): fingertip 3 approaches the top edge of the +x face from \
                 random depths, offsets, heights and rolls; the rule calls an edge when the \
                 readings total at least {} V and the top sensors (1, 2, 6) carry under {:.0} % \
                 of it, {} readings in a row (decision 0680). {}.",
                rule.min_total,
                rule.top_fraction * 100.0,
                rule.persist,
                rate_text.join("; ")
            ),
            format!(
                "Edge direction (decision 0760): the same approaches towards each edge of the +x \
                 face ({approaches} per edge and noise level). A side of the grid — the top row \
                 (1, 2, 6), the bottom row (3, 4, 5) or a side column (2, 3 or 5, 6) — is unloaded \
                 when its share of its pair (rows of the total, columns of the two columns, \
                 compared only above {} V) is under {:.0} %, for {} readings in a row (rows) or \
                 {} (columns); the called side gives the face to fold onto. The columns sit at \
                 the patch's rim, so side edges are called earlier (≈ 0.1–0.2 in out) but are \
                 the ones noise disturbs. Per edge: FP/FN/wrong-direction and the distance from \
                 the edge at the correct calls (mean, min–max). {}.",
                side_rule.min_pair,
                side_rule.fraction * 100.0,
                side_rule.persist,
                side_rule.column_persist,
                side_text.join(". ")
            ),
            format!(
                "With the contact off the grid's centre (fingertips tilted up to 5°, the contact up \
                 to 0.12 in off, as after rolling; σ 0.05 V; FP/FN/wrong of {approaches} per \
                 edge): the centred shares against the centroid offset from the centroid of the \
                 plan's full patch (CentroidRule: |Δu| > {} in, |Δv| > {} in, {} readings): {}.",
                CentroidRule::default().shift_u,
                CentroidRule::default().shift_v,
                CentroidRule::default().persist,
                tilt_text.join("; ")
            ),
        ],
        figures: vec![],
        table: Some(Table {
            header: header(&["translation", "dissertation"]),
            rows,
        }),
        results: json!({
            "experiments": results, "edge_rates": rates, "edge_side_rates": side_rates,
        }),
    })
}
