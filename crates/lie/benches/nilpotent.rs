#![allow(clippy::unwrap_used, clippy::expect_used)]
//! Structure constants of the free nilpotent Lie algebra (m = 2, k = 8 and m = 3, k = 6):
//! projection of tensor brackets onto the basis, compared with exact Hall rewriting.
use criterion::{criterion_group, criterion_main, Criterion};
use lie::hall::HallBasis;
use lie::nilpotent::StructureConstants;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("structure_constants");
    g.sample_size(10);
    for (m, k) in [(2, 8), (3, 6)] {
        let basis = HallBasis::new(m, k).expect("basis");
        g.bench_function(format!("projection m={m} k={k}"), |b| {
            b.iter(|| StructureConstants::new(black_box(&basis)))
        });
        g.bench_function(format!("rewriting m={m} k={k}"), |b| {
            b.iter(|| StructureConstants::by_rewriting(black_box(&basis)))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
