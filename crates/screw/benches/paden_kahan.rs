//! The three Paden–Kahan subproblems ([MLS94] §3.3.2) on PUMA-like data: the building blocks
//! of the analytic IK (no peer: they are the inner loop of ik/screw_analytic_all8).

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;
use screw::paden_kahan::*;
use screw::Twist;

fn bench(c: &mut Criterion) {
    let w = Vector3::z();
    let r = Vector3::new(1.0, 0.0, 0.0);
    let xi = Twist::new(-w.cross(&r), w);
    let p = Vector3::new(2.0, 0.5, 0.3);
    let q = xi.exp(0.7).transform_point(&p.into()).coords;
    c.bench_function("paden_kahan/subproblem1", |b| {
        b.iter(|| {
            black_box(subproblem1_axis(
                &w,
                &r,
                black_box(&p),
                black_box(&q),
                PK_TOL,
            ))
        })
    });
    let w2 = Vector3::y();
    let x2 = Twist::new(-w2.cross(&r), w2);
    let q2 = xi
        .exp(0.7)
        .transform_point(&x2.exp(-0.4).transform_point(&p.into()))
        .coords;
    c.bench_function("paden_kahan/subproblem2", |b| {
        b.iter(|| {
            black_box(subproblem2_axes(
                &w,
                &w2,
                &r,
                black_box(&p),
                black_box(&q2),
                PK_TOL,
            ))
        })
    });
    let d = Vector3::new(0.0, 3.0, 1.0);
    let delta = (q - d).norm();
    c.bench_function("paden_kahan/subproblem3", |b| {
        b.iter(|| {
            black_box(subproblem3_axis(
                &w,
                &r,
                black_box(&p),
                &d,
                black_box(delta),
                PK_TOL,
            ))
        })
    });
    c.bench_function("paden_kahan/subproblem2_checked", |b| {
        b.iter(|| black_box(subproblem2(&xi, &x2, black_box(&p), black_box(&q2), PK_TOL)))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
