//! Spatial Jacobian of the PUMA 560 (§3.6.3, §5.6): the generic `Chain` (model/data, includes
//! the FK it needs) against `k::jacobian` (after `update_transforms`). Target ≤ 0.3 µs; `k` was
//! measured at about 1.7 µs.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use screw::puma::{Puma560, PumaTool};

const URDF: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/data/puma560.urdf");
const Q: [f64; 6] = [0.3, -0.4, 0.5, 0.6, 0.7, 0.8];

fn bench(c: &mut Criterion) {
    let puma = Puma560::new(PumaTool::Finger);
    let chain = puma.chain().clone();
    let mut data = chain.data();
    c.bench_function("jacobian/screw_spatial", |b| {
        b.iter(|| {
            let _ = black_box(chain.jacobian_spatial(black_box(&Q), &mut data));
        })
    });
    c.bench_function("jacobian/screw_body", |b| {
        b.iter(|| {
            let _ = black_box(chain.jacobian_body(black_box(&Q), &mut data));
        })
    });
    let kc = k::Chain::<f64>::from_urdf_file(URDF).unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(1)
    });
    let arm = k::SerialChain::new_unchecked(kc);
    c.bench_function("jacobian/k_jacobian", |b| {
        b.iter(|| {
            arm.set_joint_positions_unchecked(black_box(&Q));
            arm.update_transforms();
            black_box(k::jacobian(&arm))
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
