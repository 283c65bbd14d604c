#![allow(clippy::unwrap_used, clippy::expect_used)]
//! `lie` systems (built-ins with their charts, and TOML files) as steer systems.

use steer::lie_system::LieSystem;
use steer::supci::{steer, SteerOptions};
use steer::system::SteerSystem;

/// The built-ins carry their charts: the car's |φ| < π/2, the spheres' |u| < π/2.
#[test]
fn builtin_charts() {
    let car = LieSystem::builtin("car").unwrap();
    assert!(car.chart(&[0.0, 0.0, 0.0, 1.5]).is_ok());
    let e = car.chart(&[0.0, 0.0, 0.0, 1.58]).unwrap_err();
    assert!(e.contains("phi"), "{e}");
    // with_param keeps the chart and changes the fields
    let car6 = car.with_param("l", 0.6).unwrap();
    assert!(car6.chart(&[0.0, 0.0, 0.0, 1.58]).is_err());
    let mut g = [0.0; 4];
    car6.generator(0, &[0.0, 0.0, 0.0, 0.3], &mut g);
    assert!((g[2] - 0.3f64.tan() / 0.6).abs() < 1e-14, "{g:?}");
    let ss = LieSystem::load("sphere-sphere").unwrap();
    assert!(ss
        .chart(&[0.0, 0.0, 1.58, 0.0, 0.0])
        .unwrap_err()
        .contains("u_o"));
    assert!(LieSystem::builtin("no-such-system").is_err());
    assert!(LieSystem::builtin("car")
        .unwrap()
        .with_param("r", 1.0)
        .is_err());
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

/// A user's system file carries its own chart: steering stops inside it.
#[test]
fn user_file_chart_is_respected() {
    let text = "name = \"tan\"\nstate = [\"x\", \"y\"]\n[[field]]\ncomponents = [\"1\", \"0\"]\n\
                [[field]]\ncomponents = [\"0\", \"1\"]\n[chart]\ny = [\"-pi/4\", \"pi/4\"]\n";
    let sys = LieSystem::new(lie::system::System::from_toml_str(text, "t").unwrap()).unwrap();
    assert!(sys.chart(&[0.0, 0.7]).is_ok());
    let e = sys.chart(&[0.0, 0.8]).unwrap_err();
    assert!(e.contains("y = 0.8"), "{e}");
}
