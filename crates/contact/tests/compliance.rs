#![allow(clippy::unwrap_used, clippy::expect_used)]
//! Shared space (Eq 3.29), cap height (Eq 5.4) and the compliance index.

use contact::compliance::{
    cap_height, cap_height_flat, compliance_index, shared_space, ObjectShape,
};
use nalgebra::Vector3;

const RF: f64 = 1.375;

#[test]
fn zero_out_of_contact_one_at_full_envelopment() {
    for shape in [ObjectShape::Flat, ObjectShape::Sphere { radius: 4.25 }] {
        assert_eq!(shared_space(-0.3, RF, shape).unwrap(), 0.0);
        assert_eq!(shared_space(0.0, RF, shape).unwrap(), 0.0);
        assert!(
            (shared_space(2.0 * RF, RF, shape).unwrap() - 1.0).abs() < 1e-12,
            "{shape:?}"
        );
        assert_eq!(shared_space(5.0 * RF, RF, shape).unwrap(), 1.0);
        let mut last = 0.0;
        for k in 1..=20 {
            let s = shared_space(k as f64 * 0.1 * RF, RF, shape).unwrap();
            assert!(s > last, "not increasing at {k}");
            last = s;
        }
    }
    // Half the finger inside a flat face: one half of its volume.
    assert!((shared_space(RF, RF, ObjectShape::Flat).unwrap() - 0.5).abs() < 1e-12);
    assert!(shared_space(0.1, -1.0, ObjectShape::Flat).is_err());
}

#[test]
fn sphere_lens_against_a_grid_count() {
    let ro = 4.25;
    for h in [0.4, 1.0, 2.0] {
        let d = ro + RF - h; // finger centre at (d, 0, 0), object at 0
        let n = 120;
        let (mut inside, mut total) = (0usize, 0usize);
        for i in 0..n {
            for j in 0..n {
                for k in 0..n {
                    let p = Vector3::new(
                        (i as f64 + 0.5) / n as f64 * 2.0 - 1.0,
                        (j as f64 + 0.5) / n as f64 * 2.0 - 1.0,
                        (k as f64 + 0.5) / n as f64 * 2.0 - 1.0,
                    ) * RF;
                    if p.norm() <= RF {
                        total += 1;
                        if (p + Vector3::new(d, 0.0, 0.0)).norm() <= ro {
                            inside += 1;
                        }
                    }
                }
            }
        }
        let grid = inside as f64 / total as f64;
        let exact = shared_space(h, RF, ObjectShape::Sphere { radius: ro }).unwrap();
        assert!(
            (grid - exact).abs() < 5e-3,
            "h {h}: grid {grid} exact {exact}"
        );
    }
}

#[test]
fn cap_height_eq_5_4() {
    let po = Vector3::new(47.0, 47.0, 13.25);
    let pf = Vector3::new(47.0 - 5.5, 47.0, 13.25);
    assert!((cap_height(&po, &pf, 4.25, RF) - 0.125).abs() < 1e-12);
    assert!(
        (cap_height_flat(&po, &pf, &Vector3::new(-1.0, 0.0, 0.0), 4.25, RF) - 0.125).abs() < 1e-12
    );
    assert!(cap_height(&po, &(pf - Vector3::new(1.0, 0.0, 0.0)), 4.25, RF) < 0.0);
}

#[test]
fn compliance_index_orders_soft_and_stiff_objects() {
    // Simulated acquisition: penetration = force / stiffness (volts → inches), four fingers.
    let sample =
        |k: f64| -> Vec<(f64, f64)> { [1.0, 1.5, 2.0, 2.5].iter().map(|&f| (f, f / k)).collect() };
    for shape in [ObjectShape::Flat, ObjectShape::Sphere { radius: 4.25 }] {
        let soft = compliance_index(&sample(2.0), RF, shape).unwrap();
        let mid = compliance_index(&sample(5.0), RF, shape).unwrap();
        let stiff = compliance_index(&sample(40.0), RF, shape).unwrap();
        assert!(
            soft > mid && mid > stiff && stiff > 0.0,
            "{soft} {mid} {stiff}"
        );
    }
    assert_eq!(
        compliance_index(&[(1.0, -0.2)], RF, ObjectShape::Flat).unwrap(),
        0.0
    );
    assert!(compliance_index(&[], RF, ObjectShape::Flat).is_err());
    assert!(compliance_index(&[(f64::NAN, 0.1)], RF, ObjectShape::Flat).is_err());
}
