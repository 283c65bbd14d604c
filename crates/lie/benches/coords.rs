#![allow(clippy::unwrap_used, clippy::expect_used)]
//! P. Hall coordinates: evaluating Q(h) (matrix and matrix-free ḣ = Q(h) v) in an ODE
//! right-hand side, building Q symbolically, and the forward-from-backward change.
//! Compared with: a dense s×s matrix-vector product of the same size (the floor for q_apply).
use criterion::{criterion_group, criterion_main, Criterion};
use lie::coords::PHallCoords;
use lie::hall::HallBasis;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("phall");
    g.sample_size(10);
    for (m, k) in [(2, 3), (2, 5), (2, 8), (3, 6)] {
        let basis = HallBasis::new(m, k).expect("basis");
        g.bench_function(format!("build m={m} k={k}"), |b| {
            b.iter(|| PHallCoords::new(black_box(&basis)))
        });
    }
    g.finish();
    for (m, k) in [(2, 3), (2, 5), (2, 8), (3, 6)] {
        let basis = HallBasis::new(m, k).expect("basis");
        let pc = PHallCoords::new(&basis).expect("coords");
        let s = pc.len();
        let h: Vec<f64> = (0..s).map(|i| (i as f64 * 0.37).sin()).collect();
        let v: Vec<f64> = (0..s).map(|i| (i as f64 * 0.11).cos()).collect();
        let mut q = vec![0.0; s * s];
        let mut hd = vec![0.0; s];
        c.bench_function(
            &format!("q_matrix m={m} k={k} (s={s}, {} terms)", pc.q_term_count()),
            |b| b.iter(|| pc.q_matrix(black_box(&h), black_box(&mut q))),
        );
        c.bench_function(&format!("q_apply m={m} k={k}"), |b| {
            b.iter(|| pc.q_apply(black_box(&h), black_box(&v), black_box(&mut hd)))
        });
        c.bench_function(&format!("dense matvec s={s} (reference)"), |b| {
            b.iter(|| {
                for r in 0..s {
                    let row = &q[r * s..(r + 1) * s];
                    hd[r] = row.iter().zip(&v).map(|(a, x)| a * x).sum();
                }
                black_box(&hd);
            })
        });
        if s <= 80 {
            c.bench_function(&format!("forward_from_backward m={m} k={k}"), |b| {
                b.iter(|| pc.forward_from_backward(black_box(&h)))
            });
        }
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
