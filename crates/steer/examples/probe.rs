#![allow(clippy::unwrap_used, clippy::expect_used)]
use steer::supci::*;
use steer::system::*;
fn main() {
    let mut l = 0.40;
    while l < 0.75 {
        let car = Model::car(l).unwrap();
        let opts = SteerOptions {
            max_iter: 1,
            ..Default::default()
        };
        let r = steer(&car, &[0.0; 4], &[1.0, 1.0, 0.0, 0.0], &opts).unwrap();
        let o3 = SteerOptions {
            max_iter: 3,
            tol: 1e-12,
            ..Default::default()
        };
        let r3 = steer(&car, &[0.0; 4], &[1.0, 1.0, 0.0, 0.0], &o3).unwrap();
        let oc = SteerOptions {
            max_iter: 3,
            tol: 1e-12,
            critical_distance: Some(0.5 * 2f64.sqrt()),
            ..Default::default()
        };
        let rc = steer(&car, &[0.0; 4], &[1.0, 1.0, 0.0, 0.0], &oc).unwrap();
        println!(
            "l={l:.3} final=({:.4},{:.4},{:.2e},{:.1e}) iter={:?} cd={:?}",
            r.final_state[0],
            r.final_state[1],
            r.final_state[2],
            r.final_state[3],
            r3.errors(),
            rc.errors()
        );
        l += 0.025;
    }
}
