#![allow(clippy::unwrap_used, clippy::expect_used)]
use nalgebra::{Isometry3, Translation3, Vector3};
use testbed::bench::{TorsionSpec, STATIONS, rows_to_isometry};
use testbed::{Bench, World};

fn tips(bench: &Bench, fingers: &[usize], squeeze: f64, z: f64) -> Vec<Isometry3<f64>> {
    let r = bench.object.size;
    fingers.iter().map(|&i| {
        let s = rows_to_isometry(&STATIONS[i]);
        s * Isometry3::from_parts(Translation3::new(33.0 - r + squeeze, 0.0, z), Default::default())
    }).collect()
}

fn main() {
    let mut bench = Bench::ball();
    let fingers: Vec<usize> = std::env::args().nth(1).map(|a| a.split(',').map(|x| x.parse().unwrap()).collect()).unwrap_or(vec![0,1]);
    let squeeze: f64 = std::env::args().nth(2).map(|a| a.parse().unwrap()).unwrap_or(0.1);
    let f0 = bench.fingers[0].clone();
    bench.fingers = fingers.iter().map(|&i| { let mut f = f0.clone(); f.station = STATIONS[i]; f }).collect();
    bench.object.torsion = TorsionSpec::Fixed { mu_t: 0.2 };
    let mut w = World::new(&bench).unwrap();
    let z0 = bench.object.position[2];
    // settle with fingers away
    let t = tips(&bench, &fingers, -1.0, z0);
    let r = w.step(&t, 0.01).unwrap();
    println!("settle {:?} z={:.5}", r, w.object_pose().translation.vector.z);
    let zc = w.object_pose().translation.vector.z;
    let t = tips(&bench, &fingers, squeeze, zc);
    let r = w.step(&t, 0.01).unwrap();
    println!("squeeze {:?} z={:.5} N={:?}", r, w.object_pose().translation.vector.z, w.contacts().iter().map(|c| c.normal_force).collect::<Vec<_>>());
    for k in 1..=40 {
        let t = tips(&bench, &fingers, squeeze, zc + 0.05 * k as f64);
        let start = std::time::Instant::now();
        let r = w.step(&t, 0.01).unwrap();
        let el = start.elapsed();
        if k % 5 == 0 || r.dynamic_time > 0.0 {
        println!("lift {k} {:?} z={:.5} N={:?} Ft={:?} {:?}", r, w.object_pose().translation.vector.z - zc,
            w.contacts().iter().map(|c| c.normal_force).collect::<Vec<_>>(), w.contacts().iter().map(|c| c.tangential.norm()).collect::<Vec<_>>(), el);
        }
    }
    let _ = Vector3::<f64>::zeros();
}
