//! How far an experiment gets against the grasp-force target (decision 0770): the file run once
//! with the dissertation's undamped fuzzy loop and then with the damped loop and each target.
//! `cargo run --release -p testbed --example grasp_force_sweep -- examples/FILE.toml 0,0.5,1,2,4`
use testbed::experiment::grasp_force_sweep;
use testbed::Experiment;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let path = args
        .next()
        .ok_or("usage: grasp_force_sweep FILE.toml [F1,F2,...]")?;
    let forces: Vec<f64> = args
        .next()
        .unwrap_or_else(|| "0,0.5,1,2,4".into())
        .split(',')
        .map(str::parse)
        .collect::<Result<_, _>>()?;
    let exp = Experiment::from_toml_str(&std::fs::read_to_string(&path)?)?;
    println!(
        "setting | reached | commanded | dropped | N after lift (lbf) | largest N (lbf) | stops"
    );
    for p in grasp_force_sweep(&exp, &forces)? {
        let m = &p.outcome.metrics;
        println!(
            "{} | {:.2}° | {:.2}° | {} | {:.2?} | {:.2} | {}",
            p.grasp_force
                .map_or("undamped loop".into(), |f| format!("grasp_force {f}")),
            m.achieved_rotation_deg,
            m.commanded_rotation_deg,
            if m.dropped { "yes" } else { "no" },
            p.lift_forces,
            p.peak_force,
            m.stops.join("; ")
        );
    }
    Ok(())
}
