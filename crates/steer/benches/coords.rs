//! ḣ = Q(h) v (Eq 3.7) for the m = 2, step-3 basis (the car's) and m = 2, step 4: the inner
//! loop of the P. Hall integration. Compared with nothing external (no peer implements Q(h)
//! for arbitrary Hall bases); the m = 2 step-3 closed form is 10 multiplications.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use steer::coords::HallFlow;
use steer::free::FreeAlgebra;

fn bench(c: &mut Criterion) {
    for k in [3usize, 4] {
        let alg = FreeAlgebra::new(2, k).unwrap();
        let s = alg.basis().len();
        let mut q = HallFlow::new(alg);
        let h: Vec<f64> = (0..s).map(|i| 0.1 * i as f64).collect();
        let v: Vec<f64> = (0..s).map(|i| 1.0 - 0.05 * i as f64).collect();
        let mut out = vec![0.0; s];
        c.bench_function(&format!("Q(h) v, m = 2, step {k} (s = {s})"), |b| {
            b.iter(|| q.hdot(black_box(&h), black_box(&v), &mut out))
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
