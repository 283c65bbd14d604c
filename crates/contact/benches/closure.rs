#![allow(clippy::unwrap_used, clippy::expect_used)]
//! Grasp quality (rank, force closure, ε) of the Table 6.3 grasp under each model.

use contact::closure::{grasp_quality, QualityOptions};
use contact::table63::{table_6_3, BALL_RADIUS};
use contact::ContactModel;
use criterion::{criterion_group, criterion_main, Criterion};

fn bench(c: &mut Criterion) {
    let o = QualityOptions {
        torque_scale: BALL_RADIUS,
        ..Default::default()
    };
    for m in [ContactModel::Pcwf, ContactModel::Sf, ContactModel::Cf] {
        let cs = table_6_3(m);
        c.bench_function(&format!("grasp_quality table-6.3 {m:?} (8 edges)"), |b| {
            b.iter(|| grasp_quality(&cs, &o).unwrap())
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
