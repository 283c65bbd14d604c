#![allow(clippy::unwrap_used, clippy::expect_used)]
//! `lie` systems (built-ins and TOML files) steer like steer's own models, and the two
//! independent bracket derivations (lie's symbolic engine, steer's sympy-generated models)
//! agree.

use steer::free::HallBasis;
use steer::lie_system::LieSystem;
use steer::supci::{steer, SteerOptions};
use steer::system::{Model, SteerSystem};

#[test]
fn brackets_agree_with_steer_models() {
    let pairs: Vec<(LieSystem, Box<dyn SteerSystem>)> = vec![
        (
            LieSystem::new(
                lie::system::System::builtin("car")
                    .unwrap()
                    .with_param("l", 0.6)
                    .unwrap(),
            )
            .unwrap(),
            Box::new(Model::car(0.6).unwrap()),
        ),
        (
            LieSystem::load("sphere-sphere").unwrap(),
            Box::new(Model::sphere_sphere(1.375, 4.25).unwrap()),
        ),
    ];
    for (l, m) in &pairs {
        let n = m.dim();
        let x: Vec<f64> = (0..n).map(|i| 0.1 + 0.11 * i as f64).collect();
        let hb = HallBasis::new(2, m.max_bracket_len().min(4)).unwrap();
        for e in hb.elements() {
            let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
            l.bracket(&e.tree, &x, &mut a).unwrap();
            m.bracket(&e.tree, &x, &mut b).unwrap();
            for i in 0..n {
                assert!(
                    (a[i] - b[i]).abs() < 1e-12 * (1.0 + b[i].abs()),
                    "{} {}: {a:?} vs {b:?}",
                    m.name(),
                    e.tree
                );
            }
        }
    }
}

#[test]
fn lie_car_reproduces_fig_4_5() {
    let car = LieSystem::new(
        lie::system::System::builtin("car")
            .unwrap()
            .with_param("l", 0.6)
            .unwrap(),
    )
    .unwrap()
    .with_bound(3, -1.5, 1.5);
    let r = steer(
        &car,
        &[0.0; 4],
        &[1.0, 1.0, 0.0, 0.0],
        &SteerOptions::default(),
    )
    .unwrap();
    assert!(r.converged() && r.passes.len() == 3);
    assert_eq!(format!("{:.1e}", r.error), "2.0e-4");
    let e = steer(
        &car,
        &[0.0; 4],
        &[1.0, 1.0, 0.0, 1.6],
        &SteerOptions::default(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("phi"), "{e}");
}

#[test]
fn toml_file_system_lands_in_one_pass() {
    // Brockett's integrator written as a system file
    let dir = std::env::temp_dir().join(format!("steer-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("brockett2.toml");
    std::fs::write(
        &path,
        "name = \"brockett2\"\nstate = [\"a\", \"b\", \"c\"]\n\n[[field]]\ncomponents = [\"1\", \"0\", \"-b\"]\n\n[[field]]\ncomponents = [\"0\", \"1\", \"a\"]\n",
    )
    .unwrap();
    let sys = LieSystem::load(path.to_str().unwrap()).unwrap();
    let opts = SteerOptions {
        max_iter: 1,
        tol: 1e-9,
        ..Default::default()
    };
    let r = steer(&sys, &[0.2, -0.4, 0.1], &[-0.5, 0.3, 0.9], &opts).unwrap();
    assert!(r.error < 1e-8, "{}", r.error);
    let chained = LieSystem::load("chained4").unwrap();
    let r = steer(
        &chained,
        &[0.1, 0.2, -0.3, 0.4],
        &[-0.2, 0.5, 0.3, -0.1],
        &opts,
    )
    .unwrap();
    assert!(r.error < 1e-8, "{}", r.error);
    std::fs::remove_dir_all(&dir).ok();
}
