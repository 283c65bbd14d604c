//! Face switching on the cube (§6.3.2, Figs 6.16–6.17): fingertip 3 on the cube's vertical face
//! 2 (+x), the cube resting on its table (held: 50 lb), a bracket motion there, the roll up to
//! the top edge, the contact normal turned −90° about the edge onto the top face 5, the roll
//! on, and the same bracket motion on face 5; IK pruned so the wrist does not flip (§6.4.4).
//! `cargo run --release -p testbed --example face_switch [to-face [start-below]]` (the same as
//! `examples/section-6.3.2-face-switch.toml`; `3` or `1`: across a vertical edge instead).

use testbed::face_switch::{face_switch, face_switch_record, FaceSwitchSpec};
use testbed::{Bench, ProcedureOptions, Sim};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut bench = Bench::cube();
    bench.object.mass = 50.0;
    let opts = ProcedureOptions {
        steer_passes: 400,
        steer_critical_distance: Some(0.02),
        reduce_counts: 100,
        ..ProcedureOptions::default()
    };
    let mut sim = Sim::new(&bench, opts)?;
    let t0 = std::time::Instant::now();
    // Optional argument: the face to switch to (5: the top, §6.3.2; 3 or 1: across a vertical
    // edge).
    let mut spec = FaceSwitchSpec::default();
    if let Some(to) = std::env::args().nth(1) {
        spec.to = to.parse()?;
    }
    if let Some(b) = std::env::args().nth(2) {
        spec.start_below = b.parse()?;
    }
    let r = face_switch(&mut sim, &spec)?;
    for ev in sim.log.events.iter().filter(|e| e.starts_with("cube")) {
        println!("  {ev}");
    }
    phases(&sim);
    let rec = face_switch_record(&r);
    println!("{}", rec.stop);
    for n in &rec.notes {
        println!("  {n}");
    }
    println!(
        "  wrist path: {} points; wall {:.1} s",
        r.wrist_path.len(),
        t0.elapsed().as_secs_f64()
    );
    Ok(())
}
/// Per phase of the run: world steps, steps without contact, smallest normal force (finger 3).
fn phases(sim: &Sim) {
    let mut last = String::new();
    let (mut n, mut off, mut minn) = (0, 0, f64::INFINITY);
    for s in &sim.log.steps {
        if s.phase != last {
            if n > 0 {
                println!("    phase {last}: {n} steps, {off} inactive, min N {minn:.3}");
            }
            last = s.phase.clone();
            n = 0;
            off = 0;
            minn = f64::INFINITY;
        }
        n += 1;
        if !s.contacts[2].active {
            off += 1;
        }
        minn = minn.min(s.contacts[2].normal_force);
    }
    println!("    phase {last}: {n} steps, {off} inactive, min N {minn:.3}");
}
