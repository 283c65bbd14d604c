#![allow(clippy::unwrap_used, clippy::expect_used)]
//! The expression engine: simplification rules, derivatives (vs finite differences), printing
//! and re-parsing, the compiled tape, parser errors and a no-panic property test.

use lie::expr::{parse, Expr, Tape};
use proptest::prelude::*;

fn names(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

fn p(src: &str) -> Expr {
    parse(
        src,
        &names(&["x", "y", "theta", "phi"]),
        &names(&["l", "a"]),
    )
    .unwrap()
}

fn show(e: &Expr) -> String {
    e.display(&names(&["x", "y", "theta", "phi"]), &names(&["l", "a"]))
        .to_string()
}

#[test]
fn simplification_rules() {
    let cases = [
        ("x*0", "0"),
        ("x*1", "x"),
        ("x + 0", "x"),
        ("x + x", "2*x"),
        ("x*x", "x^2"),
        ("x/x", "1"),
        ("2*3 + 1", "7"),
        ("cos(phi)*cos(phi)", "cos(phi)^2"),
        ("1/cos(phi)/cos(phi)", "1/cos(phi)^2"),
        ("sin(x)^2 + cos(x)^2", "1"),
        ("3*sin(x)^2*y + 3*cos(x)^2*y", "3*y"),
        ("1 + tan(x)^2", "1/cos(x)^2"),
        ("sec(x)^2 - tan(x)^2", "1"),
        ("tan(phi)/l", "tan(phi)/l"),
        ("sin(phi)/cos(phi)^3", "tan(phi)/cos(phi)^2"),
        ("(x + 1)*(x - 1)", "x^2 - 1"),
        ("(x^2)^3", "x^6"),
        ("-(-x)", "x"),
        ("x - x", "0"),
        ("2*x*y - y*x*2", "0"),
        ("exp(0) + ln(1) + sin(0) + cos(0)", "2"),
        ("sqrt(4)", "2"),
        ("x^0.5", "sqrt(x)"),
    ];
    for (src, want) in cases {
        assert_eq!(show(&p(src)), want, "{src}");
    }
    // 1/(l·(x + y)) is canonical however the product was formed
    assert_eq!(p("1/(l*(x + y))"), p("1/(l*x + l*y)"));
    assert_eq!(p("a/(l*(x + y))"), p("a/(x*l + y*l)"));
}

#[test]
fn derivatives_exact() {
    let cases = [
        ("tan(phi)", 3, "1/cos(phi)^2"),
        ("tan(phi)/l", 3, "1/(l*cos(phi)^2)"),
        ("-1/(l*cos(phi)^2)", 3, "-2*tan(phi)/(l*cos(phi)^2)"),
        ("x^3*y", 0, "3*x^2*y"),
        ("exp(2*x)", 0, "2*exp(2*x)"),
        ("ln(x)", 0, "1/x"),
        ("sqrt(x)", 0, "0.5/sqrt(x)"),
        ("sin(theta)*cos(theta)", 2, "cos(theta)^2 - sin(theta)^2"),
        ("y", 0, "0"),
        ("l*a", 0, "0"),
    ];
    for (src, var, want) in cases {
        assert_eq!(show(&p(src).diff(var)), want, "d/dx{var} {src}");
    }
}

const SAMPLE: &[&str] = &[
    "cos(theta)*x + sin(phi)^2/(2 + y^2)",
    "tan(phi)/l - exp(x*y/3)",
    "sqrt(2 + sin(x)) * ln(3 + cos(y)*x)",
    "(x + y)^3 / (1 + theta^2)",
    "sec(phi)*tan(theta) + cot(1.5 + 0.1*x)",
    "-2*tan(phi)/(l*cos(phi)^2) + x^-2",
];

#[test]
fn derivatives_match_finite_differences() {
    let pars = [1.3, -0.7];
    for src in SAMPLE {
        let e = p(src);
        for x in [[0.4, 0.9, -0.3, 0.2], [1.1, -0.5, 0.8, -0.6]] {
            for i in 0..4 {
                let d = e.diff(i).eval(&x, &pars);
                let h = 1e-5;
                let (mut xp, mut xm) = (x, x);
                xp[i] += h;
                xm[i] -= h;
                let fd = (e.eval(&xp, &pars) - e.eval(&xm, &pars)) / (2.0 * h);
                assert!(
                    (d - fd).abs() < 1e-6 * (1.0 + d.abs()),
                    "{src} d/dx{i}: {d} vs {fd}"
                );
            }
        }
    }
}

#[test]
fn tape_matches_tree_and_shares_subexpressions() {
    let pars = [1.3, -0.7];
    let exprs: Vec<Expr> = SAMPLE.iter().map(|s| p(s)).collect();
    let tape = Tape::compile(&exprs, 4, &pars);
    let mut out = vec![0.0; exprs.len()];
    let mut scratch = Vec::new();
    for x in [[0.4, 0.9, -0.3, 0.2], [1.1, -0.5, 0.8, -0.6]] {
        tape.eval(&x, &mut out, &mut scratch);
        for (e, o) in exprs.iter().zip(&out) {
            let t = e.eval(&x, &pars);
            assert!((t - o).abs() <= 1e-13 * (1.0 + t.abs()), "{t} vs {o}");
        }
    }
    // g4 of the car: sin θ, cos θ, cos φ and the shared denominator appear once
    let g4 = [
        p("-sin(theta)/(l*cos(phi)^2)"),
        p("cos(theta)/(l*cos(phi)^2)"),
    ];
    let t = Tape::compile(&g4, 4, &[1.0, 0.0]);
    assert!(t.len() <= 10, "tape of car g4 has {} ops", t.len());
}

#[test]
fn printing_reparses_to_the_same_expression() {
    let n = names(&["x", "y", "theta", "phi"]);
    let pa = names(&["l", "a"]);
    for src in SAMPLE {
        let e = p(src);
        let printed = e.display(&n, &pa).to_string();
        let again = parse(&printed, &n, &pa).unwrap();
        let x = [0.4, 0.9, -0.3, 0.2];
        let (u, v) = (e.eval(&x, &[1.3, -0.7]), again.eval(&x, &[1.3, -0.7]));
        assert!(
            (u - v).abs() < 1e-12 * (1.0 + u.abs()),
            "{src} -> {printed}"
        );
    }
}

#[test]
fn parse_errors_name_the_position() {
    let n = names(&["x", "y"]);
    let cases = [
        ("x + thetaa", 4, "unknown variable 'thetaa'"),
        ("foo(x)", 0, "unknown function 'foo'"),
        ("x +", 3, "unexpected end"),
        ("(x + y", 6, "expected ')'"),
        ("x y", 2, "unexpected text"),
        ("x / 0", 4, "division by zero"),
        ("x^y", 2, "exponent must be a numeric constant"),
        ("x^1.5", 2, "not supported"),
        ("x $ y", 2, "unexpected character"),
        ("1e999", 0, "not a finite number"),
        ("", 0, "unexpected end"),
    ];
    for (src, pos, msg) in cases {
        let e = parse(src, &n, &[]).unwrap_err();
        assert_eq!(e.pos, pos, "{src}: {e}");
        assert!(e.message.contains(msg), "{src}: {}", e.message);
    }
    let deep = "(".repeat(500) + "x" + &")".repeat(500);
    assert!(parse(&deep, &n, &[]).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]
    #[test]
    fn parser_never_panics(s in "\\PC{0,40}") {
        let _ = parse(&s, &names(&["x", "y"]), &names(&["l"]));
    }

    #[test]
    fn parser_never_panics_on_token_soup(
        toks in proptest::collection::vec(
            prop::sample::select(vec![
                "x", "y", "l", "1", "0", "2.5", "1e3", "+", "-", "*", "/", "^", "(", ")",
                "sin(", "tan(", "sqrt(", "ln(", "pi", ",", " ", "-2", "^-1", "^2",
            ]),
            0..30,
        )
    ) {
        let s: String = toks.concat();
        if let Ok(e) = parse(&s, &names(&["x", "y"]), &names(&["l"])) {
            // anything that parses can be differentiated, compiled and printed
            let d = e.diff(0);
            let t = Tape::compile(&[e.clone(), d], 2, &[1.0]);
            let mut out = [0.0; 2];
            t.eval(&[0.3, 0.7], &mut out, &mut Vec::new());
            let _ = e.display(&names(&["x", "y"]), &names(&["l"])).to_string();
        }
    }
}
