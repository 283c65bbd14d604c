//! One world step with four fingertip contacts on the held ball (Table 6.3 contacts, lifted
//! 5 in): holding still, and following a 0.01 in lift (one sub-step, one equilibrium solve).
//! Compared with: the robots' one command period; the dissertation gives no simulation timing.

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{Isometry3, Translation3};
use std::hint::black_box;
use testbed::{Bench, World};

fn held() -> Option<(World, Vec<Isometry3<f64>>)> {
    let b = Bench::ball();
    let mut w = World::new(&b).ok()?;
    let c = w.object_pose().translation.vector;
    w.step(&b.contact_tips(&c, -1.0), 0.01).ok()?;
    let c = w.object_pose().translation.vector;
    let tips = b.contact_tips(&c, 0.15);
    w.step(&tips, 0.01).ok()?;
    let mut t = tips.clone();
    for k in 1..=100 {
        t = tips
            .iter()
            .map(|x| Translation3::new(0.0, 0.0, 0.05 * k as f64) * x)
            .collect();
        w.step(&t, 0.01).ok()?;
    }
    Some((w, t))
}

fn bench_world_step(c: &mut Criterion) {
    let Some((world, tips)) = held() else {
        eprintln!("could not set up the held ball");
        return;
    };
    c.bench_function("world_step_hold_4_contacts", |bch| {
        let mut w = world.clone();
        bch.iter(|| {
            let _ = black_box(w.step(black_box(&tips), 0.01));
        })
    });
    let up: Vec<Isometry3<f64>> = tips
        .iter()
        .map(|x| Translation3::new(0.0, 0.0, 0.01) * x)
        .collect();
    c.bench_function("world_step_lift_0.01in_4_contacts", |bch| {
        bch.iter_batched(
            || world.clone(),
            |mut w| {
                let _ = black_box(w.step(black_box(&up), 0.01));
                w
            },
            criterion::BatchSize::SmallInput,
        )
    });
}

criterion_group!(benches, bench_world_step);
criterion_main!(benches);
