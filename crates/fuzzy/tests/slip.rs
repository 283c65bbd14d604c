//! The slip controllers (appendix C.11) against hand-computed values, against a transcription
//! of `fuzzy_ctlr.c`, and the grasp-adjustment loop of §5.3.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fuzzy::builder::slip_controller;
use fuzzy::slip::{adjust_grasp, AdjustConfig, Finger, FingerError, SlipController, StopReason};
use fuzzy::{Defuzzifier, Engine};

#[path = "common/c_fuzzy_ctlr.rs"]
mod c_ctlr;
use c_ctlr::c_fuzzy_controller;

fn ball() -> SlipController {
    SlipController::ball().unwrap()
}

fn dx(c: &SlipController, f: f64, x: f64) -> f64 {
    let mut s = c.scratch();
    c.dx(f, x, &mut s).unwrap()
}

fn with(c: &SlipController, name: &str) -> SlipController {
    let d = Defuzzifier::from_name(name).unwrap();
    SlipController::new(c.engine().with_defuzzifier(&d).unwrap()).unwrap()
}

const LP_CENTROID: f64 = 1.0 - 0.5 / 3.0; // p - s/3 of the right exterior set

#[test]
fn ball_centre_of_table_is_zero_at_set_boundaries() {
    // force 2 is Z's peak and the feet of N and P; x 29.5 is Z's peak and the feet of N and P:
    // only "force Z and x Z -> Z" fires, with strength 1.
    let c = ball();
    assert_eq!(dx(&c, 2.0, 29.5), 0.0);
    for d in ["centroid", "bisector", "mom"] {
        assert!(dx(&with(&c, d), 2.0, 29.5).abs() < 1e-12, "{d}");
    }
}

#[test]
fn ball_all_rules_into_lp_at_half_strength() {
    // force 0.5: LN = N = 0.5; x 28.375: LN = N = 0.5. All four rules give LP at h = 0.5.
    let c = ball();
    // dissertation: area-weighted unclipped centroids, all the same set -> its centroid
    assert!((dx(&c, 0.5, 28.375) - LP_CENTROID).abs() < 1e-12);
    // exact centroid of LP clipped at 0.5 on [0.5, 1]: triangle 0.5..0.75 (area 1/16, centroid
    // 2/3) plus rectangle 0.75..1 (area 1/8, centroid 7/8): (1/24 + 7/64) / (3/16) = 29/36
    assert!((dx(&with(&c, "centroid"), 0.5, 28.375) - 29.0 / 36.0).abs() < 1e-12);
    // bisector: half area 3/32 lies 1/32 into the rectangle of height 1/2: 0.75 + 1/16
    assert!((dx(&with(&c, "bisector"), 0.5, 28.375) - 0.8125).abs() < 1e-12);
    // plateau [0.75, 1]
    assert!((dx(&with(&c, "mom"), 0.5, 28.375) - 0.875).abs() < 1e-12);
    assert!((dx(&with(&c, "som"), 0.5, 28.375) - 0.75).abs() < 1e-12);
    assert!((dx(&with(&c, "lom"), 0.5, 28.375) - 1.0).abs() < 1e-12);
}

#[test]
fn ball_four_rules_by_hand() {
    // force 1.5: N = Z = 0.5. x 29.2: N = 1 - 2(0.45)/1.5 = 0.4, Z = 1 - 2(0.3)/1.5 = 0.6.
    // (N,N)->LP h=.4 (from x); (N,Z)->P h=.5 (force); (Z,N)->P h=.4 (x); (Z,Z)->Z h=.5 (force).
    // areas ½h(s + s(1-h)): LP .16, P .375, P .32, Z .375; centroids 5/6, .5, .5, 0.
    let num = 0.16 * LP_CENTROID + 0.375 * 0.5 + 0.32 * 0.5;
    let den = 0.16 + 0.375 + 0.32 + 0.375;
    let c = ball();
    assert!((dx(&c, 1.5, 29.2) - num / den).abs() < 1e-12);
    // w = 1.5 on the rules whose strength came from the force (the P at .5 and the Z)
    let w = slip_controller("w", (0.0, 4.0), (28.0, 31.0), (-1.0, 1.0), 1.5).unwrap();
    let cw = SlipController::new(w).unwrap();
    let numw = 0.16 * LP_CENTROID + 1.5 * 0.375 * 0.5 + 0.32 * 0.5;
    let denw = 0.16 + 1.5 * 0.375 + 0.32 + 1.5 * 0.375;
    assert!((dx(&cw, 1.5, 29.2) - numw / denw).abs() < 1e-12);
    assert!(
        (numw / denw - num / den).abs() > 0.03,
        "the weight matters here"
    );
}

#[test]
fn saturation_beyond_the_ranges() {
    let c = ball();
    // exterior sets are 1 beyond their peaks: force 10 V, x 35 -> (LP, LP) -> LN, h = 1
    assert!((dx(&c, 10.0, 35.0) + LP_CENTROID).abs() < 1e-12);
    assert!((dx(&c, -1.0, 20.0) - LP_CENTROID).abs() < 1e-12);
    // the full LN triangle's exact centroid is also p + s/3
    assert!((dx(&with(&c, "centroid"), 10.0, 35.0) + LP_CENTROID).abs() < 1e-12);
}

#[test]
fn cube_by_hand() {
    let c = SlipController::cube().unwrap();
    assert_eq!(dx(&c, 2.5, 30.0), 0.0);
    // force 0.625: LN = 1 - 0.625/1.25 = .5, N = 1 - 2(.625)/2.5 = .5; x 30.25: Z = P = .5.
    // (LN,Z)->LP, (N,Z)->P, (LN,P)->P, (N,P)->Z, all h = .5.
    let lp = 0.5 * 0.5 * (0.5 + 0.25);
    let p = 0.5 * 0.5 * (1.0 + 0.5);
    let want = (lp * LP_CENTROID + 2.0 * p * 0.5) / (lp + 3.0 * p);
    assert!((dx(&c, 0.625, 30.25) - want).abs() < 1e-12);
}

#[test]
fn no_rule_firing_gives_the_stated_policy() {
    // The full table covers every finite input (see the property below), so use a partial one.
    let src = fuzzy::slip::builtin_source("slip-ball").unwrap();
    let keep: String = src
        .lines()
        .filter(|l| !l.trim_start().starts_with("rule:") || l.contains("force is LP and x is LP"))
        .map(|l| format!("{l}\n"))
        .collect();
    let e = fuzzy::fll::read(&keep).unwrap();
    let c = SlipController::new(e.clone()).unwrap();
    let mut s = c.scratch();
    assert_eq!(
        c.dx(0.0, 28.0, &mut s).unwrap(),
        0.0,
        "default: 0 (appendix C.11)"
    );
    assert!(e.fired_rules(&s).is_empty());
    // default nan -> error
    let e2 = fuzzy::fll::read(&keep.replace("default: 0", "default: nan")).unwrap();
    let c2 = SlipController::new(e2).unwrap();
    let mut s2 = c2.scratch();
    assert!(matches!(
        c2.dx(0.0, 28.0, &mut s2),
        Err(fuzzy::FuzzyError::NoRuleFired { .. })
    ));
    // lock-previous -> last value
    let e3 =
        fuzzy::fll::read(&keep.replace("lock-previous: false", "lock-previous: true")).unwrap();
    let c3 = SlipController::new(e3).unwrap();
    let mut s3 = c3.scratch();
    let v = c3.dx(4.0, 31.0, &mut s3).unwrap();
    assert!((v + LP_CENTROID).abs() < 1e-12);
    assert_eq!(c3.dx(0.0, 28.0, &mut s3).unwrap(), v);
    // for every defuzzifier
    for d in ["centroid", "bisector", "mom", "som", "lom"] {
        let cd = with(&c, d);
        assert_eq!(dx(&cd, 0.0, 28.0), 0.0, "{d}");
    }
}

#[test]
fn matches_fuzzy_ctlr_c_on_a_grid_with_all_boundaries() {
    for (cube, fr, xr) in [
        (false, (0.0, 4.0), (28.0, 31.0)),
        (true, (0.0, 5.0), (29.0, 31.0)),
    ] {
        for wgt in [1.0, 1.5] {
            let e: Engine = slip_controller("t", fr, xr, (-1.0, 1.0), wgt).unwrap();
            let c = SlipController::new(e).unwrap();
            let mut s = c.scratch();
            // steps of range/16 hit every peak, foot and half-way point; go beyond both ends
            for i in -4..=20 {
                for j in -4..=20 {
                    let f = fr.0 + (fr.1 - fr.0) * i as f64 / 16.0;
                    let x = xr.0 + (xr.1 - xr.0) * j as f64 / 16.0;
                    let got = c.dx(f, x, &mut s).unwrap();
                    let want = c_fuzzy_controller(f, x, cube, wgt);
                    assert!(
                        (got - want).abs() < 1e-12,
                        "cube={cube} w={wgt} f={f} x={x}: {got} vs {want}"
                    );
                }
            }
        }
    }
    // and the shipped files equal the builder's controllers
    for (name, cube) in [("slip-ball", false), ("slip-cube", true)] {
        let c = SlipController::new(fuzzy::slip::builtin(name).unwrap()).unwrap();
        let mut s = c.scratch();
        for k in 0..200 {
            let f = -0.5 + 6.0 * ((k * 37) % 200) as f64 / 199.0;
            let x = 27.5 + 4.0 * ((k * 53) % 200) as f64 / 199.0;
            let got = c.dx(f, x, &mut s).unwrap();
            assert!((got - c_fuzzy_controller(f, x, cube, 1.0)).abs() < 1e-12);
        }
    }
}

proptest::proptest! {
    #[test]
    fn full_table_always_fires_and_stays_in_range(f in -5.0f64..15.0, x in 20.0f64..40.0) {
        let c = ball();
        let mut s = c.scratch();
        for d in ["clipped-area-centroid", "centroid", "bisector", "mom"] {
            let cd = with(&c, d);
            let mut sd = cd.scratch();
            let v = cd.dx(f, x, &mut sd).unwrap();
            proptest::prop_assert!((-1.0..=1.0).contains(&v));
            proptest::prop_assert!(!cd.engine().fired_rules(&sd).is_empty());
        }
        let _ = c.dx(f, x, &mut s).unwrap();
    }
}

/// A finger pressing a ball: the force grows like a spring once x passes the surface.
struct SpringFinger {
    x: f64,
    surface: f64,
    k: f64,
    moves: usize,
}

impl Finger for SpringFinger {
    fn sense(&mut self) -> Result<(f64, f64), FingerError> {
        Ok((self.k * (self.x - self.surface).max(0.0), self.x))
    }
    fn move_along_x(&mut self, dx: f64) -> Result<(), FingerError> {
        self.x += dx;
        self.moves += 1;
        Ok(())
    }
}

#[test]
fn grasp_loop_converges_on_a_soft_spring() {
    // surface at 28.5, 1 V per inch: the loop walks in with large steps, then settles where the
    // controller's output crosses zero (force between N and Z, x between Z and P).
    let c = ball();
    let mut f = SpringFinger {
        x: 28.0,
        surface: 28.5,
        k: 1.0,
        moves: 0,
    };
    let r = adjust_grasp(&c, &mut f, &AdjustConfig::default()).unwrap();
    assert_eq!(r.stop, StopReason::Converged);
    assert_eq!(r.iterations, r.steps.len());
    assert_eq!(
        f.moves, r.iterations,
        "every dx is executed, the last one too (slip.c)"
    );
    assert!(r.steps.last().unwrap().dx.abs() < 0.05);
    assert!(r.steps[..r.iterations - 1]
        .iter()
        .all(|s| s.dx.abs() >= 0.05));
    assert!(
        (r.steps[0].dx - LP_CENTROID).abs() < 1e-12,
        "no contact, x LN: dx = LP centroid"
    );
    assert!(
        f.x > 29.5 && f.x < 30.25,
        "settles between Z and P of x, got x = {}",
        f.x
    );
}

#[test]
fn grasp_loop_limit_cycle_on_a_stiff_spring() {
    // 2 V per inch: one step of the (unit-gain) controller overshoots the zero and the loop
    // alternates between about +-0.3 in; the cap ends it and the report says so.
    let c = ball();
    let mut f = SpringFinger {
        x: 28.0,
        surface: 28.5,
        k: 2.0,
        moves: 0,
    };
    let cfg = AdjustConfig {
        tolerance: 0.05,
        max_iterations: 30,
    };
    let r = adjust_grasp(&c, &mut f, &cfg).unwrap();
    assert_eq!(r.stop, StopReason::IterationLimit);
    assert_eq!(r.iterations, 30);
    let tail = &r.steps[20..];
    assert!(tail
        .windows(2)
        .all(|w| w[0].dx * w[1].dx < 0.0 && w[0].dx.abs() > 0.2));
}

struct StuckFinger;
impl Finger for StuckFinger {
    fn sense(&mut self) -> Result<(f64, f64), FingerError> {
        Ok((0.0, 28.0))
    }
    fn move_along_x(&mut self, _dx: f64) -> Result<(), FingerError> {
        Ok(())
    }
}

struct BrokenFinger(usize);
impl Finger for BrokenFinger {
    fn sense(&mut self) -> Result<(f64, f64), FingerError> {
        if self.0 == 0 {
            return Err("sensor offline".into());
        }
        self.0 -= 1;
        Ok((0.0, 28.0))
    }
    fn move_along_x(&mut self, _dx: f64) -> Result<(), FingerError> {
        Ok(())
    }
}

#[test]
fn grasp_loop_stops_at_the_cap_and_reports_finger_errors() {
    let c = ball();
    let cfg = AdjustConfig {
        tolerance: 0.05,
        max_iterations: 7,
    };
    let r = adjust_grasp(&c, &mut StuckFinger, &cfg).unwrap();
    assert_eq!(r.stop, StopReason::IterationLimit);
    assert_eq!(r.iterations, 7);
    assert!(r.steps.iter().all(|s| (s.dx - LP_CENTROID).abs() < 1e-12));
    match adjust_grasp(&c, &mut BrokenFinger(3), &cfg) {
        Err(fuzzy::FuzzyError::Finger { iteration, .. }) => assert_eq!(iteration, 3),
        other => panic!("expected a finger error, got {other:?}"),
    }
    let bad = AdjustConfig {
        tolerance: 0.0,
        max_iterations: 7,
    };
    assert!(adjust_grasp(&c, &mut StuckFinger, &bad).is_err());
}
