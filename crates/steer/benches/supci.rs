//! Plan + execute with SUPCI: the car of Figs 4.4–4.5 (one pass, and the whole iteration to
//! 0.01) and the fingertip sphere (r_f = 1.375) on the ball (r_o = 4.25) for a 5° twist plus a
//! small roll. No peer to compare with: the dissertation gives no timings for these (its
//! Matlab runs took minutes per 15° step, §6.4.3).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use steer::supci::{steer, SteerOptions};
use steer::system::Model;

fn bench(c: &mut Criterion) {
    let car = Model::car(0.6).unwrap();
    let goal = [1.0, 1.0, 0.0, 0.0];
    let one = SteerOptions {
        max_iter: 1,
        ..Default::default()
    };
    let all = SteerOptions::default();
    c.bench_function("car one pass (plan+execute)", |b| {
        b.iter(|| steer(&car, black_box(&[0.0; 4]), &goal, &one).unwrap())
    });
    c.bench_function("car iterative to 0.01 (3 passes)", |b| {
        b.iter(|| steer(&car, black_box(&[0.0; 4]), &goal, &all).unwrap())
    });
    let ss = Model::sphere_sphere(1.375, 4.25).unwrap();
    let sgoal = [0.05, 0.03, -0.02, 0.04, 5f64.to_radians()];
    let all_s = SteerOptions {
        tol: 1e-4,
        ..Default::default()
    };
    let r = steer(&ss, &[0.0; 5], &sgoal, &all_s).unwrap();
    assert!(r.converged(), "{:?}", r.errors());
    c.bench_function("sphere-sphere one pass (plan+execute)", |b| {
        b.iter(|| steer(&ss, black_box(&[0.0; 5]), &sgoal, &one).unwrap())
    });
    c.bench_function(
        &format!(
            "sphere-sphere iterative to 1e-4 ({} passes)",
            r.passes.len()
        ),
        |b| b.iter(|| steer(&ss, black_box(&[0.0; 5]), &sgoal, &all_s).unwrap()),
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
