//! Inferences per second of the slip controller (appendix C.11) with each defuzzifier.
//! Compared with (measured elsewhere, per inference): scikit-fuzzy ~1.3 ms, pyfuzzylite ~5 ms,
//! the fuzzylite C++ command line ~38 µs. Targets: < 0.2 µs with the dissertation's
//! defuzzifier, < 1 µs with the exact centroid.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use fuzzy::{Defuzzifier, SlipController};

fn bench(c: &mut Criterion) {
    let base = SlipController::ball().unwrap();
    // a fixed set of points over the universe, so every branch is exercised
    let pts: Vec<(f64, f64)> = (0..64)
        .map(|i| {
            let f = 4.2 * ((i * 37) % 64) as f64 / 63.0;
            let x = 27.9 + 3.2 * ((i * 11) % 64) as f64 / 63.0;
            (f, x)
        })
        .collect();
    let mut g = c.benchmark_group("slip_ball_inference");
    for name in ["clipped-area-centroid", "centroid", "bisector", "mom"] {
        let def = Defuzzifier::from_name(name).unwrap();
        let ctrl = SlipController::new(base.engine().with_defuzzifier(&def).unwrap()).unwrap();
        let mut s = ctrl.scratch();
        let mut k = 0usize;
        g.bench_function(name, |b| {
            b.iter(|| {
                let (f, x) = pts[k & 63];
                k = k.wrapping_add(1);
                black_box(ctrl.dx(black_box(f), black_box(x), &mut s).unwrap())
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
