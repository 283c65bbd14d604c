//! Inferences per second of the slip controller (appendix C.11) with each defuzzifier.
//! Compared with (measured elsewhere, per inference): scikit-fuzzy ~1.3 ms, pyfuzzylite ~5 ms,
//! the fuzzylite C++ command line ~38 µs; and here with appendix C.11's code transcribed
//! literally. Targets: < 0.2 µs with the dissertation's defuzzifier, < 1 µs with the exact
//! centroid. On a shared machine see also `cargo run --release --example throughput` (CPU time).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use fuzzy::{Defuzzifier, SlipController};

#[path = "../tests/common/c_fuzzy_ctlr.rs"]
mod c_ctlr;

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
    // floor: appendix C.11 transcribed literally (no data model, no trace, no file format)
    let mut k0 = 0usize;
    g.bench_function("fuzzy_ctlr.c transcription", |b| {
        b.iter(|| {
            let (f, x) = pts[k0 & 63];
            k0 = k0.wrapping_add(1);
            black_box(c_ctlr::c_fuzzy_controller(
                black_box(f),
                black_box(x),
                false,
                1.0,
            ))
        })
    });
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
