//! Face switching on the cube (§6.3.2, Fig 6.16): fingertip 3 on the cube's vertical face 2
//! (+x), resting on its table (held: 50 lb), rolls up to the top edge, its contact normal is
//! turned −90° about the edge onto the top face 5, and it rolls on there; IK pruned so the
//! wrist does not flip (§6.4.4). `cargo run --release -p testbed --example face_switch`.

use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use testbed::cube::{ik_pruned, switch_face, CubeHand, IkPruning};
use testbed::{Bench, Loop, ProcedureOptions, Sim};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut bench = Bench::cube();
    bench.object.mass = 50.0;
    let opts = ProcedureOptions {
        steer_passes: 400,
        steer_critical_distance: Some(0.02),
        ..ProcedureOptions::default()
    };
    let mut sim = Sim::new(&bench, opts)?;
    // Finger 3 to face 2, 0.6 in below the top edge, 0.1 in into it (station frame).
    let a = bench.object.size;
    let top = bench.object.position[2] + a;
    let st = sim.arms.arm(2)?.station();
    let to = st
        * Isometry3::from_parts(
            Translation3::new(33.0 - a + 0.1, 0.0, top - 0.6),
            UnitQuaternion::identity(),
        );
    // Move there by a straight path through pruned IK.
    let from = sim.arms.arm(2)?.believed_fingertip();
    let n = 80;
    let mut q = sim.arms.arm(2)?.joints();
    let mut path = vec![q];
    for k in 1..=n {
        let s = k as f64 / n as f64;
        let p = from.translation.vector.lerp(&to.translation.vector, s);
        let r = from.rotation.slerp(&to.rotation, s);
        let g = Isometry3::from_parts(Translation3::from(p), r);
        let loose = IkPruning {
            max_wrist_step: 1.0,
            max_step: 1.0,
            ..IkPruning::default()
        };
        q = ik_pruned(sim.arms.arm(2)?, 2, &g, &q, &loose)?.0;
        path.push(q);
    }
    let mut paths: Vec<Option<Vec<[f64; 6]>>> = vec![None; 4];
    paths[2] = Some(path);
    sim.execute("approach face 2", &paths)?;
    let hand = CubeHand::from_grasp(&sim)?;
    let cur = hand.contact(&sim, 2, &[0.0; 5])?;
    println!(
        "start: face {} state {:.3?}, contact active {} N = {:.2} lbf",
        cur.face,
        cur.state,
        sim.world.contacts()[2].active,
        sim.world.contacts()[2].normal_force
    );
    // Target on the top face, 0.8 in in from the edge with face 2, same lateral place (face 5's
    // u runs along −x, away from face 2's edge at u = −a).
    let r = match switch_face(
        &mut sim,
        &hand,
        2,
        cur,
        5,
        [-a + 0.8, cur.state[3]],
        Loop::Closed,
    ) {
        Ok(r) => r,
        Err(e) => {
            for ev in sim.log.events.iter().rev().take(6).rev() {
                println!("  {ev}");
            }
            println!("face switch failed: {e}");
            return Ok(());
        }
    };
    let c = sim.world.contacts()[2];
    let end = hand.contact(&sim, 2, &[0.0; 5])?;
    println!(
        "switched {:?}, edge rule {:?} (called at {:?} in from the edge), IK prunes {}, refined {}, max joint step {:.2}°, interpolation deviation {:.4} in, pre-turn {:?}°, margin {:?}°, steering error {:.2e}",
        r.switched, r.edge_call, r.edge_called_at, r.pruned, r.refined, r.max_step.to_degrees(), r.interp_deviation,
        r.pre_turn.map(|t| t.map(f64::to_degrees)), r.turn_margin.map(f64::to_degrees), r.error
    );
    println!(
        "end: face {} state {:.3?}; contact active {} N = {:.2} lbf, normal {:.3?}, dropped {}",
        end.face,
        end.state,
        c.active,
        c.normal_force,
        c.normal.as_slice(),
        sim.world.dropped()
    );
    Ok(())
}
