//! The simulated test bed: fixed-point manipulation of the ball (Table 6.1, §6.1), open-loop
//! reconfigurable manipulation (Table 6.4, §6.2), and the replay of one run (issue 8).

use crate::cmd::run::SuiteOptions;
use crate::error::CliError;
use crate::replay::{Fingertip, Frame, Object, ObjectKind, Replay};
use crate::report::{Section, Table};
use serde_json::json;
use testbed::log::RunLog;

/// One experiment of the suite: its file, a label, and the dissertation's result beside it.
struct Row {
    label: &'static str,
    text: String,
    dissertation: &'static str,
}

fn rows(quick: bool) -> Vec<Row> {
    let z = include_str!("../../../../examples/table-6.1-z-rotation.toml");
    let mut v = vec![
        Row {
            label: "fixed point, z rotation to 90°, PCwF",
            text: z.to_string(),
            dissertation: "31° (slip); limited near 45° (robot 3 links 2, 3 in line)",
        },
        Row {
            label: "fixed point, z rotation to its limit (360° asked), PCwF",
            text: z.replace("amount = 90.0", "amount = 360.0"),
            dissertation: "limited near 45°",
        },
        Row {
            label: "fixed point, x rotation, SF",
            text: include_str!("../../../../examples/table-6.1-x-rotation-sf.toml").into(),
            dissertation: "45°",
        },
        Row {
            label: "fixed point, x rotation, CF",
            text: include_str!("../../../../examples/table-6.1-x-rotation-cf.toml").into(),
            dissertation: "53°",
        },
        Row {
            label: "fixed point, y translation 6 in",
            text: include_str!("../../../../examples/table-6.1-y-translation.toml").into(),
            dissertation: "5 in held; 6 in dropped the ball",
        },
    ];
    if !quick {
        v.push(Row {
            label: "reconfigurable z rotation to 90°, 15° steps, open loop",
            text: include_str!("../../../../examples/table-6.4-open-loop-z.toml").into(),
            dissertation: "at most 60°, once, not repeatable",
        });
    }
    v
}

fn run(text: &str) -> Result<(RunLog, testbed::experiment::Outcome), CliError> {
    testbed::experiment::run_experiment(text).map_err(|e| CliError::internal(e.to_string()))
}

/// Tables 6.1 and 6.4 side by side with the dissertation's physical results.
pub fn manipulation(opts: &SuiteOptions) -> Result<Section, CliError> {
    let mut table = Vec::new();
    let mut results = Vec::new();
    for row in rows(opts.quick) {
        let (_, out) = run(&row.text)?;
        let m = &out.metrics;
        let stop = out
            .error
            .clone()
            .or_else(|| m.fixed_point_stop.clone())
            .unwrap_or_else(|| m.stops.last().cloned().unwrap_or_default());
        table.push(vec![
            row.label.to_string(),
            format!("{:.1}°", m.achieved_rotation_deg),
            m.axis_error_deg.map_or("—".into(), |a| format!("{a:.2}°")),
            if m.dropped {
                "dropped".into()
            } else {
                "held".into()
            },
            stop,
            format!("{} → {}", m.commands_before, m.commands_after),
            format!("{:.2} s", m.wall_time),
            row.dissertation.to_string(),
        ]);
        results.push(
            json!({ "experiment": out.name, "label": row.label, "metrics": m, "error": out.error }),
        );
    }
    Ok(Section {
        id: "manipulation".into(),
        title: "Manipulating the ball on the simulated bench (Tables 6.1, 6.4)".into(),
        text: vec![
            "Four PUMA 560s at the stations of §5.1 hold the 4.25-inch ball through compliant \
             contacts with Coulomb and torsional friction (our quasi-static model, \
             docs/decisions/0600); acquisition by the fuzzy controller, a 5-inch lift, then \
             fixed-point motion by Eq 3.20 or reconfiguration by SUPCI rolling (Eq 3.28 with the \
             object still). Every trajectory is safety-checked before it runs (joint limits, \
             neighbouring arms, lift floor)."
                .into(),
            "Differences: the dissertation's z rotation stopped near 45° because robot 3's links \
             2 and 3 came nearly in line; with SPEC.md's geometry and these grasp poses the \
             shoulder-to-wrist distance stays near 26–27 of 34.05 inches, so the rotation goes on \
             until a joint limit or a collision between neighbouring arms stops it. Its 31° \
             stop was slip on a physical ball; the simulated grasp does not slip at that \
             squeeze. Reconfiguration carries the ball past the fixed-point range as the \
             dissertation intended, and further than its 60°; joint-3 limits and the \
             link capsules are our assumptions (docs/decisions/0650)."
                .into(),
        ],
        figures: vec![],
        table: Some(Table {
            header: [
                "experiment",
                "ball rotation",
                "axis error",
                "ball",
                "stop reason",
                "commands (before → after reduction)",
                "wall time",
                "dissertation",
            ]
            .map(String::from)
            .to_vec(),
            rows: table,
        }),
        results: json!({ "experiments": results }),
    })
}

/// Positions along one arm, palm frame: base, shoulder, elbow, wrist, fingertip.
fn arm_points(
    puma: &screw::puma::Puma560,
    station: &nalgebra::Isometry3<f64>,
    q: &[f64; 6],
    tip: nalgebra::Vector3<f64>,
) -> Vec<[f64; 3]> {
    let joints = puma.chain().joints();
    let mut g = screw::Rigid::identity();
    let mut pts = vec![station.transform_point(&nalgebra::Point3::origin()).coords];
    for (k, j) in joints.iter().enumerate() {
        // The points on the axes of joints 2 (shoulder), 3 (elbow) and 5 (wrist), §5.11.
        if k == 1 || k == 2 || k == 4 {
            let p = g.transform_point(&j.point);
            pts.push(station.transform_point(&nalgebra::Point3::from(p)).coords);
        }
        g = g.mul(&j.exp(q[k]));
    }
    pts.push(tip);
    pts.iter().map(|p| [p.x, p.y, p.z]).collect()
}

/// The replay of the fixed-point z rotation to 90°, at most 240 frames.
pub fn replay(_opts: &SuiteOptions) -> Result<Replay, CliError> {
    let z = include_str!("../../../../examples/table-6.1-z-rotation.toml");
    let (log, _) = run(z)?;
    let bench = log
        .bench
        .clone()
        .ok_or_else(|| CliError::internal("the run log has no bench"))?;
    let puma = screw::puma::Puma560::new(screw::puma::PumaTool::Finger);
    let stations: Vec<nalgebra::Isometry3<f64>> =
        bench.fingers.iter().map(|f| f.station_pose()).collect();
    let every = log.steps.len().div_ceil(240).max(1);
    let mut frames = Vec::new();
    for s in log.steps.iter().step_by(every) {
        let mut arms = Vec::new();
        let mut tips = Vec::new();
        for (i, f) in bench.fingers.iter().enumerate() {
            let Some(c) = s.commanded.get(i) else {
                continue;
            };
            let x_axis = nalgebra::Vector3::new(c[0][0], c[1][0], c[2][0]);
            let p = nalgebra::Vector3::new(c[0][3], c[1][3], c[2][3]);
            let centre = p - f.radius * x_axis;
            tips.push(Fingertip {
                centre: [centre.x, centre.y, centre.z],
                radius: f.radius,
            });
            if let (Some(q), Some(st)) = (s.joints.get(i), stations.get(i)) {
                arms.push(arm_points(&puma, st, q, p));
            }
        }
        let o = &s.object;
        let kind = match bench.object.kind {
            testbed::bench::ObjectKind::Ball => ObjectKind::Ball,
            testbed::bench::ObjectKind::Cube => ObjectKind::Cube,
        };
        let size = match kind {
            ObjectKind::Ball => bench.object.size,
            ObjectKind::Cube => 2.0 * bench.object.size,
        };
        frames.push(Frame {
            t: s.time,
            arms,
            fingertips: tips,
            object: Object {
                kind,
                centre: [o[0][3], o[1][3], o[2][3]],
                rotation: [
                    [o[0][0], o[0][1], o[0][2]],
                    [o[1][0], o[1][1], o[1][2]],
                    [o[2][0], o[2][1], o[2][2]],
                ],
                size,
            },
            note: Some(s.phase.clone()),
        });
    }
    Ok(Replay {
        title: "Acquire, lift and turn the ball 90° about z (fixed point, PCwF)".into(),
        units: "in".into(),
        frames,
    })
}
