#![allow(clippy::unwrap_used, clippy::expect_used)]
//! Truncated tensor algebra: product, exp, log and a 3-factor BCH (m = 2, k = 8; m = 3, k = 6).
//! Compared with: one product (exp and log cost about k products each).
use criterion::{criterion_group, criterion_main, Criterion};
use lie::tensor::TensorAlgebra;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    for (m, k) in [(2, 8), (3, 6)] {
        let alg = TensorAlgebra::new(m, k).expect("alg");
        let x = alg
            .from_coeffs(
                (0..alg.dim())
                    .map(|i| if i == 0 { 0.0 } else { (i as f64).sin() * 0.3 })
                    .collect(),
            )
            .expect("x");
        let y = alg
            .from_coeffs(
                (0..alg.dim())
                    .map(|i| if i == 0 { 0.0 } else { (i as f64).cos() * 0.3 })
                    .collect(),
            )
            .expect("y");
        let mut out = alg.zero();
        c.bench_function(&format!("tensor mul m={m} k={k}"), |b| {
            b.iter(|| x.mul_into(black_box(&y), &mut out))
        });
        c.bench_function(&format!("tensor exp m={m} k={k}"), |b| {
            b.iter(|| black_box(&x).exp())
        });
        let e = x.exp().expect("exp");
        c.bench_function(&format!("tensor log m={m} k={k}"), |b| {
            b.iter(|| black_box(&e).log())
        });
        c.bench_function(&format!("bch of 3 m={m} k={k}"), |b| {
            b.iter(|| alg.bch(black_box(&[x.clone(), y.clone(), x.clone()])))
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
