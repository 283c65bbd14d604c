#![allow(clippy::unwrap_used, clippy::expect_used)]
//! Building bracket fields symbolically (differentiate, simplify, compile): all P. Hall basis
//! elements up to length 4 of the car and of the sphere-on-sphere system, from a cold cache.
//! Done once per system in practice; compared between the two systems (the sphere's fields are
//! far larger).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use lie::hall::HallBasis;
use lie::system::System;

fn bench_brackets(c: &mut Criterion) {
    let mut g = c.benchmark_group("bracket_build");
    g.sample_size(10);
    for name in ["car", "sphere-sphere"] {
        let base = System::builtin(name).expect("system");
        let basis = HallBasis::new(base.num_fields(), 4).expect("basis");
        g.bench_function(BenchmarkId::new("hall_depth4", name), |b| {
            b.iter(|| {
                let sys = base.clone(); // a clone starts with an empty bracket cache
                for e in basis.elements() {
                    sys.bracket_field(&e.tree).expect("bracket");
                }
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench_brackets);
criterion_main!(benches);
