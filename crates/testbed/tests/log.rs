#![allow(clippy::unwrap_used, clippy::expect_used)]
//! The run log records every step and survives JSON.

use testbed::{Bench, RunLog, Sensors, World};

#[test]
fn log_records_steps_and_round_trips() {
    let b = Bench::ball();
    let mut w = World::new(&b).unwrap();
    let mut s = Sensors::new(&b.sensors).unwrap();
    let mut log = RunLog::new(&b);
    let c = w.object_pose().translation.vector;
    for (phase, squeeze) in [("approach", -1.0), ("acquire", 0.1)] {
        let tips = b.contact_tips(&c, squeeze);
        let r = w.step(&tips, 0.01).unwrap();
        let readings: Vec<[f64; 6]> = w
            .contacts()
            .iter()
            .enumerate()
            .map(|(i, ct)| s.read(i, ct))
            .collect();
        log.record(phase, &w, &r, &readings, &[]);
    }
    assert_eq!(log.steps.len(), 2);
    assert_eq!(log.steps[1].phase, "acquire");
    assert_eq!(log.steps[1].contacts.len(), 4);
    assert!(log.steps[1]
        .contacts
        .iter()
        .all(|c| c.active && c.normal_force > 0.0));
    assert!(log.steps[0].contacts.iter().all(|c| !c.active));
    assert!(log.steps[1].sensors[0].iter().any(|v| *v > 0.0));
    assert!(log.first_drop().is_none());
    let text = log.to_json().unwrap();
    let back = RunLog::from_json(&text).unwrap();
    assert_eq!(back, log);
}
