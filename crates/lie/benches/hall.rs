#![allow(clippy::unwrap_used, clippy::expect_used)]
//! Building the P. Hall and Lyndon bases (m = 2, k = 8 and m = 3, k = 6). Compared with: the
//! Lyndon construction (Duval's algorithm) on the same sizes.
use criterion::{criterion_group, criterion_main, Criterion};
use lie::hall::HallBasis;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    for (m, k) in [(2, 8), (3, 6)] {
        c.bench_function(&format!("hall_basis m={m} k={k}"), |b| {
            b.iter(|| HallBasis::new(black_box(m), black_box(k)))
        });
        c.bench_function(&format!("lyndon_basis m={m} k={k}"), |b| {
            b.iter(|| HallBasis::lyndon(black_box(m), black_box(k)))
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
