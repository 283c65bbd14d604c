#![allow(clippy::unwrap_used, clippy::expect_used)]
//! Contact-field evaluation: the traced `lie` field (compiled tape) against the direct numeric
//! Eq 3.25 (`ContactPair::rates`), for the sphere on a sphere and the ellipsoid on a plane.

use contact::rolling::ContactPair;
use contact::surface::Surface;
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use lie::field::VectorField;

fn bench(c: &mut Criterion) {
    let x = [0.3, -0.7, 0.2, 1.1, 0.4];
    let vel = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0];
    let ss = ContactPair::sphere_sphere(1.375, 4.25).unwrap();
    let sys = ss.rolling_system("ss").unwrap();
    let g1 = sys.field(0).unwrap().clone();
    let g3 = sys.bracket_of(0, 1).unwrap();
    let mut out = [0.0; 5];
    c.bench_function("sphere-sphere g1, lie tape", |b| {
        b.iter(|| g1.eval(black_box(&x), &mut out).unwrap())
    });
    c.bench_function("sphere-sphere [g1,g2], lie tape", |b| {
        b.iter(|| g3.eval(black_box(&x), &mut out).unwrap())
    });
    c.bench_function("sphere-sphere Eq 3.25 numeric (rates)", |b| {
        b.iter(|| ss.rates(black_box(&x), &vel).unwrap())
    });
    let ep = ContactPair::new(
        Surface::Ellipsoid {
            a: 2.0,
            b: 1.4,
            c: 1.0,
        },
        Surface::Plane,
    )
    .unwrap();
    let esys = ep.rolling_system("ep").unwrap();
    let e1 = esys.field(0).unwrap().clone();
    c.bench_function("ellipsoid-plane g1, lie tape", |b| {
        b.iter(|| e1.eval(black_box(&x), &mut out).unwrap())
    });
    c.bench_function("ellipsoid-plane Eq 3.25 numeric (2-jets)", |b| {
        b.iter(|| ep.rates(black_box(&x), &vel).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
