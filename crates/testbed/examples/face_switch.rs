//! Face switching on the cube (§6.3.2, Fig 6.16): fingertip 3 on the cube's vertical face 2
//! (+x), resting on its table (held: 50 lb), rolls up to the top edge, its contact normal is
//! turned −90° about the edge onto the top face 5, and it rolls on there; IK pruned so the
//! wrist does not flip (§6.4.4). `cargo run --release -p testbed --example face_switch`.

use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use testbed::cube::{ik_pruned, reconfigure_to, CubeContact, CubeHand, IkPruning};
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
        "start: face {} state {:.3?}, contact active {}",
        cur.face,
        cur.state,
        sim.world.contacts()[2].active
    );
    // Target on the top face, 1 in in from the edge with face 2, same lateral place.
    let target = CubeContact {
        face: 5,
        state: [
            cur.state[0],
            cur.state[1],
            -a + 1.0,
            cur.state[3],
            cur.state[4],
        ],
    };
    let r = match reconfigure_to(&mut sim, &hand, 2, cur, target, Loop::Closed) {
        Ok(r) => r,
        Err(e) => {
            println!("face switch failed: {e}");
            return Ok(());
        }
    };
    let c = sim.world.contacts()[2];
    println!(
        "switched {:?}, edge rule {:?}, IK prunes {}, steering error {:.2e}, contact active {} N = {:.2} lbf, normal {:.3?}, dropped {}",
        r.switched, r.edge_call, r.pruned, r.error, c.active, c.normal_force, c.normal.as_slice(), sim.world.dropped()
    );
    Ok(())
}
