#![allow(clippy::unwrap_used, clippy::expect_used)]
use steer::supci::*;
use steer::system::*;
fn main() {
    let d = 5f64.to_radians();
    for strat in [Strategy::Forward, Strategy::Exact] {
        let sp = Model::sphere_plane(1.0).unwrap();
        let opts = SteerOptions {
            strategy: strat,
            max_iter: 1,
            ..Default::default()
        };
        let r = steer(&sp, &[0.0; 5], &[0.0, 0.0, 0.0, 0.0, d], &opts).unwrap();
        let p = &r.passes[0];
        println!(
            "sphere {strat:?}: closure {:?} h={:?} final={:?} ang err {:.3}% word {:?}",
            p.plan.closure,
            p.plan.h_backward,
            r.final_state,
            100.0 * (r.final_state[4] - d).abs() / d,
            p.plan.word.pairs()
        );
    }
    for name in ["chained4", "brockett", "chained5"] {
        let sys = builtin(name).unwrap();
        let n = sys.dim();
        let a: Vec<f64> = (0..n).map(|i| 0.3 * (i as f64 + 1.0).sin()).collect();
        let b: Vec<f64> = (0..n)
            .map(|i| -0.5 * (i as f64 * 1.7 + 0.3).cos())
            .collect();
        for strat in [Strategy::Forward, Strategy::Exact] {
            let opts = SteerOptions {
                strategy: strat,
                max_iter: 1,
                ..Default::default()
            };
            let r = steer(sys.as_ref(), &a, &b, &opts).unwrap();
            if r.passes.is_empty() {
                println!("{name}: {:?}", r.stop);
                continue;
            }
            println!(
                "{name} {strat:?}: err {:.3e} closure {:?} flows {}",
                r.error,
                r.passes[0].plan.closure,
                r.passes[0].plan.word.len()
            );
        }
    }
}
