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

fn err(text: &str) -> String {
    System::from_toml_str(text, "bad.toml")
        .unwrap_err()
        .to_string()
}

/// Malformed system files give errors that say where: file:line:column, field and component.
#[test]
fn malformed_files_name_the_location() {
    // unknown variable: line 4, column 34 is the 't' of "thetaa"
    let e = err(r#"state = ["x", "y", "theta"]

[[field]]
components = ["cos(theta)", "sin(thetaa)", "0"]
"#);
    assert!(e.starts_with("bad.toml:4:34 (field g1, component 2"), "{e}");
    assert!(e.contains("unknown variable 'thetaa'"), "{e}");

    // bad expression
    let e = err(r#"state = ["x", "y"]
[[field]]
components = ["1", "0"]
[[field]]
components = ["x +* y", "0"]
"#);
    assert!(e.starts_with("bad.toml:5:"), "{e}");
    assert!(e.contains("field g2, component 1"), "{e}");

    // wrong dimension
    let e = err(r#"state = ["x", "y", "z"]
[[field]]
components = ["1", "0"]
"#);
    assert!(e.starts_with("bad.toml:3:14 (field g1)"), "{e}");
    assert!(e.contains("2 components, expected 3"), "{e}");

    // TOML syntax error and unknown keys carry the TOML position
    let e = err("state = [\"x\"\n[[field]]\n");
    assert!(e.starts_with("bad.toml:"), "{e}");
    let e = err("state = [\"x\"]\nsate = 1\n[[field]]\ncomponents = [\"1\"]\n");
    assert!(e.starts_with("bad.toml:2:1") && e.contains("sate"), "{e}");

    // other inconsistencies
    assert!(err("state = []\n[[field]]\ncomponents = []\n").contains("empty"));
    assert!(err("state = [\"x\"]\n").contains("no [[field]]"));
    assert!(
        err("state = [\"x\", \"x\"]\n[[field]]\ncomponents = [\"1\", \"0\"]\n").contains("twice")
    );
    assert!(
        err("state = [\"sin\"]\n[[field]]\ncomponents = [\"1\"]\n").contains("not a usable name")
    );
    assert!(
        err("state = [\"x\"]\nat = [1.0, 2.0]\n[[field]]\ncomponents = [\"1\"]\n").contains("at")
    );
    assert!(err("state = [\"x\"]\ndepth = 0\n[[field]]\ncomponents = [\"1\"]\n").contains("depth"));
    assert!(
        err("state = [\"x\"]\n[params]\nx = 1.0\n[[field]]\ncomponents = [\"1\"]\n")
            .contains("twice")
    );
    assert!(
        err("state = [\"x\"]\n[params]\nk = nan\n[[field]]\ncomponents = [\"k\"]\n")
            .contains("finite")
    );
}

#[test]
fn load_by_name_or_path() {
    assert_eq!(System::load("car").unwrap().name(), "car");
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("systems/brockett.toml");
    assert_eq!(
        System::load(path.to_str().unwrap()).unwrap().name(),
        "brockett"
    );
    let e = System::load("/no/such/file.toml").unwrap_err().to_string();
    assert!(e.contains("unknown system"), "{e}");
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(500))]
    /// No panic on arbitrary text, nor on almost-valid files with random component strings.
    #[test]
    fn system_parser_never_panics(s in "\\PC{0,60}", comp in "[a-z0-9+*/^() .-]{0,20}") {
        let _ = System::from_toml_str(&s, "fuzz");
        let text = format!(
            "state = [\"x\", \"y\"]\n[params]\nl = 2.0\n[[field]]\ncomponents = [{:?}, \"1\"]\n",
            comp
        );
        if let Ok(sys) = System::from_toml_str(&text, "fuzz") {
            let _ = sys.bracket_of(0, 0);
        }
    }
}

/// `[chart]`: open intervals per state variable, numbers or constant expressions; kept
/// through `with_param` and `to_toml`; bad entries name the table and what was expected.
#[test]
fn chart_bounds_from_files() {
    let car = System::builtin("car").unwrap();
    let half = std::f64::consts::FRAC_PI_2;
    assert_eq!(car.chart()[3], Some((-half, half)));
    assert!(car.chart()[..3].iter().all(Option::is_none));
    assert_eq!(car.with_param("l", 0.6).unwrap().chart(), car.chart());
    let again = System::from_toml_str(&car.to_toml(), "round trip").unwrap();
    assert_eq!(again.chart(), car.chart());
    let ss = System::builtin("sphere-sphere").unwrap();
    assert!(ss.chart()[0].is_some() && ss.chart()[2].is_some() && ss.chart()[1].is_none());
    let base = "state = [\"x\", \"y\"]\n[[field]]\ncomponents = [\"1\", \"tan(y)\"]\n[chart]\n";
    let ok = System::from_toml_str(&format!("{base}y = [-1, \"pi/4\"]\n"), "t").unwrap();
    assert_eq!(ok.chart()[1], Some((-1.0, std::f64::consts::FRAC_PI_4)));
    assert_eq!(ok.chart()[0], None);
    for (bad, says) in [
        ("z = [0, 1]", "'z' is not a state variable"),
        ("y = [1, 0]", "lower < upper"),
        ("y = [0]", "expected two finite ends"),
        ("y = [0, \"1/0\"]", "division by zero"),
        ("y = [0, \"x\"]", "'x'"),
    ] {
        let e = System::from_toml_str(&format!("{base}{bad}\n"), "t")
            .unwrap_err()
            .to_string();
        assert!(e.contains("chart y") || e.contains("chart z"), "{bad}: {e}");
        assert!(e.contains(says), "{bad}: {e}");
    }
}
