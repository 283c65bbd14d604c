#![allow(clippy::unwrap_used, clippy::expect_used)]
//! Evaluating compiled bracket fields: the car's g4 = [g1,[g1,g2]] (target ≥ 1e6 points/s) and a
//! depth-4 bracket of the sphere-on-sphere system (Eq 5.3). Compared with a hand-written Rust
//! function for the same g4 (the floor) and with walking the expression tree (what compiling
//! buys).

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use lie::field::VectorField;
use lie::hall::Bracket;
use lie::system::System;

const POINTS: usize = 1024;

fn points(n: usize) -> Vec<Vec<f64>> {
    (0..POINTS)
        .map(|k| {
            (0..n)
                .map(|i| ((k * 7 + i * 13) % 97) as f64 / 97.0 * 2.0 - 1.0)
                .collect()
        })
        .collect()
}

fn bench_fields(c: &mut Criterion) {
    let mut g = c.benchmark_group("field_eval");
    g.throughput(Throughput::Elements(POINTS as u64));

    let car = System::builtin("car").expect("car");
    let g4 = car
        .bracket_field(&Bracket::parse("[g1,[g1,g2]]").expect("label"))
        .expect("g4");
    let xs = points(4);
    let mut out = vec![0.0; 4];
    let mut scratch = Vec::new();
    g.bench_function(BenchmarkId::new("car_g4", "tape"), |b| {
        b.iter(|| {
            for x in &xs {
                g4.eval_with(black_box(x), &mut out, &mut scratch)
                    .expect("eval");
            }
            black_box(&out);
        })
    });
    g.bench_function(BenchmarkId::new("car_g4", "tape_thread_local"), |b| {
        b.iter(|| {
            for x in &xs {
                g4.eval(black_box(x), &mut out).expect("eval");
            }
            black_box(&out);
        })
    });
    let l = 1.0;
    g.bench_function(BenchmarkId::new("car_g4", "hand_written"), |b| {
        b.iter(|| {
            for x in &xs {
                let x = black_box(x);
                let c = x[3].cos();
                let d = l * c * c;
                out[0] = -x[2].sin() / d;
                out[1] = x[2].cos() / d;
                out[2] = 0.0;
                out[3] = 0.0;
            }
            black_box(&out);
        })
    });
    g.bench_function(BenchmarkId::new("car_g4", "tree_walk"), |b| {
        b.iter(|| {
            for x in &xs {
                for (o, e) in out.iter_mut().zip(g4.components()) {
                    *o = e.eval(black_box(x), car.param_values());
                }
            }
            black_box(&out);
        })
    });

    let ss = System::builtin("sphere-sphere").expect("sphere-sphere");
    let xs5 = points(5);
    let mut out5 = vec![0.0; 5];
    for label in ["[g1,[g1,[g1,g2]]]", "[g2,[g2,[g1,g2]]]"] {
        let f = ss
            .bracket_field(&Bracket::parse(label).expect("label"))
            .expect("bracket");
        eprintln!(
            "sphere-sphere {label}: tape of {} instructions, {} expression nodes",
            f.tape().len(),
            f.components().iter().map(|e| e.size()).sum::<usize>()
        );
        g.bench_function(BenchmarkId::new("sphere_sphere_depth4", label), |b| {
            b.iter(|| {
                for x in &xs5 {
                    f.eval_with(black_box(x), &mut out5, &mut scratch)
                        .expect("eval");
                }
                black_box(&out5);
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench_fields);
criterion_main!(benches);
