//! The cube (issue #9): fixed-point manipulation with face and edge grasps beside Table 6.2
//! (§6.1.2, §6.3.1), and the edge-detection rule's rates over noisy approaches (§6.3.2,
//! Fig 6.18).

use crate::cmd::run::SuiteOptions;
use crate::error::CliError;
use crate::figure::{self, Plot, Series};
use crate::report::{Figure, Section, Table};
use crate::suite::testbed::{header, outcome_cells, run, stop_reason};
use serde_json::json;
use testbed::edge::{edge_rates, ApproachConfig, EdgeRule};
use testbed::Bench;

/// §6.3.2's face switch (Figs 6.16–6.17).
const FACE_SWITCH: &str = include_str!("../../../../examples/section-6.3.2-face-switch.toml");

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
    let (switch, figures) = face_switch_figures()?;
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
                "Face switching (§6.3.2, §6.4.4; decision 0750): finger 3 from face 2 over the top \
                 edge onto face 5, a [g1, g2] bracket motion before and after. Switched: {}; final \
                 face {}; contact {:.3} in from its goal; fingertip turned {:?}° (yaw, pitch) \
                 before the edge so the turn keeps ||θ5| − 90°| ≥ {:.0}° (square to the face the \
                 wrist passes within 7° of its singularity and θ4 runs into its limit); largest \
                 joint step {:.2}°; IK prunes {}; edge rule first called the edge {} from the \
                 geometric edge; contact kept throughout: {} ({} of {} world steps without, \
                 during the SUPCI reorientation on face 2; min N {:.2} lbf); dropped: {}.",
                switch["switched"],
                switch["final_face"],
                switch["final_contact_error"].as_f64().unwrap_or(f64::NAN),
                switch["pre_turn_deg"],
                switch["turn_margin_deg"].as_f64().unwrap_or(f64::NAN),
                switch["max_joint_step_deg"].as_f64().unwrap_or(f64::NAN),
                switch["ik_prunes"],
                switch["edge_called_at"]
                    .as_f64()
                    .map_or("never".to_string(), |d| format!("{d:.2} in")),
                switch["contact_kept"],
                switch["steps"][1],
                switch["steps"][0],
                switch["min_normal_force"].as_f64().unwrap_or(f64::NAN),
                switch["dropped"],
            ),
        ],
        figures,
        table: Some(Table {
            header: header(&["translation", "dissertation"]),
            rows,
        }),
        results: json!({ "experiments": results, "edge_rates": rates, "face_switch": switch }),
    })
}

/// The face switch of `examples/section-6.3.2-face-switch.toml` (about 4 s, also in quick
/// mode): its report and Fig 6.17 remade, the wrist centre in the palm frame seen along x
/// (the bracket on face 2) and from above (the bracket on face 5).
fn face_switch_figures() -> Result<(serde_json::Value, Vec<Figure>), CliError> {
    let internal = |e: testbed::TestbedError| CliError::internal(e.to_string());
    let (mut sim, spec) = testbed::face_switch::from_experiment(FACE_SWITCH).map_err(internal)?;
    let r = testbed::face_switch::face_switch(&mut sim, &spec).map_err(internal)?;
    let parts = [
        "bracket on face 2",
        "roll, turn, roll on",
        "bracket on face 5",
    ];
    let view = |title: &str, x: usize, y: usize, xl: &str, yl: &str| {
        figure::render(&Plot {
            title: title.into(),
            x_label: xl.into(),
            y_label: yl.into(),
            series: (0..3u8)
                .map(|k| {
                    Series::line(
                        parts[k as usize],
                        r.wrist_path
                            .iter()
                            .filter(|p| p.0 == k)
                            .map(|p| (p.1[x], p.1[y]))
                            .collect(),
                        k as usize,
                    )
                })
                .filter(|s| !s.points.is_empty())
                .collect(),
            equal_aspect: true,
        })
    };
    let side = view(
        "Fig 6.17: wrist centre during the face switch, seen along x",
        1,
        2,
        "y in the palm frame (in)",
        "z (in)",
    )?;
    let top = view(
        "Fig 6.17: wrist centre during the face switch, seen from above",
        0,
        1,
        "x in the palm frame (in)",
        "y (in)",
    )?;
    let figures = vec![
        Figure {
            file: "fig-6-17-wrist-side.svg".into(),
            svg: side,
            caption: "Fig 6.17 remade (side view): robot 3's wrist centre in the palm frame \
                      during the bracket motion on face 2, the switch onto face 5 and the \
                      bracket motion there (§6.3.2)."
                .into(),
        },
        Figure {
            file: "fig-6-17-wrist-top.svg".into(),
            svg: top,
            caption: "Fig 6.17 remade (top view): the same wrist path seen from above.".into(),
        },
    ];
    let mut v = serde_json::to_value(&r).map_err(|e| CliError::internal(e.to_string()))?;
    // The wrist path is in the figures; results.json keeps its length.
    if let Some(o) = v.as_object_mut() {
        o.insert("wrist_path".into(), json!(r.wrist_path.len()));
    }
    Ok((v, figures))
}
