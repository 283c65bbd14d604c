#![allow(clippy::unwrap_used, clippy::expect_used)]
//! The joint-rate solves: Eq 3.28 for four fingers (6 × 6 LU each) and the fixed-contact
//! Eq 3.20 for four soft fingers (16 × 24 SVD).

use contact::grasp::{fixed_contact_rates, rolling_joint_rates_hand, Finger};
use contact::table63::table_6_3;
use contact::ContactModel;
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use nalgebra::{DMatrix, Isometry3, Matrix6, Vector3, Vector6};

fn jac(seed: u64) -> Matrix6<f64> {
    let mut s = seed;
    Matrix6::from_fn(|i, j| {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((s >> 11) as f64 / (1u64 << 53) as f64) - 0.5 + if i == j { 2.0 } else { 0.0 }
    })
}

fn bench(c: &mut Criterion) {
    let js = [jac(1), jac(2), jac(3), jac(4)];
    let gps: Vec<Isometry3<f64>> = (0..4)
        .map(|i| {
            Isometry3::new(
                Vector3::new(47.0, 14.0, 0.0),
                Vector3::new(0.0, 0.0, i as f64),
            )
        })
        .collect();
    let gsl: Vec<Isometry3<f64>> = (0..4)
        .map(|i| {
            Isometry3::new(
                Vector3::new(28.0, 0.1 * i as f64, 8.5),
                Vector3::new(0.1, 0.2, 0.3),
            )
        })
        .collect();
    let xi = [Vector6::new(0.0, 0.0, 0.0, 0.3, -0.2, 0.0); 4];
    let v = Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.1);
    let mut out = [Vector6::zeros(); 4];
    c.bench_function("Eq 3.28 joint rates, four fingers", |b| {
        b.iter(|| rolling_joint_rates_hand(black_box(&js), &gps, &gsl, &v, &xi, &mut out).unwrap())
    });
    let contacts = table_6_3(ContactModel::Sf);
    let fingers: Vec<Finger> = contacts
        .iter()
        .enumerate()
        .map(|(i, ct)| Finger {
            g_sc: gps[i] * ct.g_oc,
            model: ContactModel::Sf,
            jacobian: DMatrix::from_column_slice(6, 6, js[i].as_slice()),
        })
        .collect();
    let goc: Vec<Isometry3<f64>> = contacts.iter().map(|c| c.g_oc).collect();
    c.bench_function("Eq 3.20 fixed-contact rates, four SF fingers (SVD)", |b| {
        b.iter(|| fixed_contact_rates(black_box(&fingers), &goc, &v).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
