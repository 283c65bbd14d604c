#![allow(clippy::unwrap_used, clippy::expect_used)]
//! Systems: built-ins, TOML files, the car's brackets (§4.1.4), errors with locations.

use lie::field::VectorField;
use lie::hall::Bracket;
use lie::system::System;

fn b(label: &str) -> Bracket {
    Bracket::parse(label).unwrap()
}

/// §4.1.4: g3 = [g1,g2], g4 = [g1,g3], g5 = [g2,g3] of the car, exactly (as canonical
/// expressions, compared structurally with the printed forms of SPEC.md).
#[test]
fn car_g3_g4_g5_exact() {
    let car = System::builtin("car").unwrap();
    let expect = [
        ("[g1,g2]", ["0", "0", "-1/(l*cos(phi)^2)", "0"]),
        (
            "[g1,[g1,g2]]",
            [
                "-sin(theta)/(l*cos(phi)^2)",
                "cos(theta)/(l*cos(phi)^2)",
                "0",
                "0",
            ],
        ),
        // Eq 3.3 gives a factor 1/l the dissertation's g5 omits (equal for l = 1).
        (
            "[g2,[g1,g2]]",
            ["0", "0", "-2*tan(phi)/(l*cos(phi)^2)", "0"],
        ),
    ];
    for (label, comps) in expect {
        let f = car.bracket_field(&b(label)).unwrap();
        let want = car.parse_field(&comps).unwrap();
        assert_eq!(f.components(), want.components(), "{label}");
        assert_eq!(
            car.show(&f),
            comps.map(String::from),
            "{label} prints readably"
        );
    }
}

#[test]
fn car_at_other_wheelbase() {
    let car = System::builtin("car")
        .unwrap()
        .with_param("l", 2.5)
        .unwrap();
    let g4 = car.bracket_field(&b("[g1,[g1,g2]]")).unwrap();
    let (th, ph) = (0.3_f64, -0.4_f64);
    let mut out = [0.0; 4];
    g4.eval(&[1.0, 2.0, th, ph], &mut out).unwrap();
    let d = 2.5 * ph.cos().powi(2);
    assert!((out[0] + th.sin() / d).abs() < 1e-14);
    assert!((out[1] - th.cos() / d).abs() < 1e-14);
    assert_eq!(&out[2..], &[0.0, 0.0]);
}

#[test]
fn builtins_load_and_round_trip_through_toml() {
    for name in [
        "car",
        "unicycle",
        "sphere-plane",
        "sphere-sphere",
        "brockett",
        "chained3",
        "chained7",
    ] {
        let s = System::builtin(name).unwrap();
        let again = System::from_toml_str(&s.to_toml(), name).unwrap();
        assert_eq!(s.dim(), again.dim());
        for (f, g) in s.fields().iter().zip(again.fields()) {
            assert_eq!(f.components(), g.components(), "{name}");
        }
    }
    assert!(System::builtin("chained2").is_err());
    assert!(System::builtin("chained").is_err());
    assert!(System::builtin("boat").is_err());
}

#[test]
fn shipped_files_match_builtins() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("systems");
    for name in [
        "car",
        "unicycle",
        "sphere-plane",
        "sphere-sphere",
        "brockett",
    ] {
        let s = System::from_file(&dir.join(format!("{name}.toml"))).unwrap();
        assert_eq!(s.name(), name);
        assert_eq!(s.fields(), System::builtin(name).unwrap().fields());
    }
}

#[test]
fn chained_form_brackets() {
    // chained5: ad_{g1}^k g2 = (-1)^k e_{k+2}
    let s = System::builtin("chained5").unwrap();
    let mut tree = Bracket::Gen(1);
    for k in 1..=3 {
        tree = Bracket::br(Bracket::Gen(0), tree);
        let f = s.bracket_field(&tree).unwrap();
        let mut v = [0.0; 5];
        f.eval(&[0.3, -0.2, 0.5, 1.0, 2.0], &mut v).unwrap();
        let mut e = [0.0; 5];
        e[k + 1] = if k % 2 == 0 { 1.0 } else { -1.0 };
        assert_eq!(v, e, "ad^{k}");
    }
}

#[test]
fn unknown_generator_is_an_error() {
    let car = System::builtin("car").unwrap();
    assert!(car.bracket_field(&b("[g1,g3]")).is_err());
}
