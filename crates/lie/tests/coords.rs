#![allow(clippy::unwrap_used, clippy::expect_used)]
//! P. Hall coordinates (§3.3, Eq 3.6–3.8): Q(h) against the print and against integration in
//! the tensor algebra; the forward/backward change against the print.

use lie::coords::PHallCoords;
use lie::hall::HallBasis;
use lie::tensor::Tensor;
use proptest::prelude::*;

fn coords(m: usize, k: usize) -> PHallCoords {
    PHallCoords::new(&HallBasis::new(m, k).unwrap()).unwrap()
}

fn pseudo(n: usize, seed: f64) -> Vec<f64> {
    (0..n)
        .map(|i| (seed * (i as f64 + 1.3)).sin() * 0.9)
        .collect()
}

/// SPEC / [LS91] for m = 2, basis g1, g2, [g1,g2], [g1,[g1,g2]], [g2,[g1,g2]]:
/// ḣ1 = v1, ḣ2 = v2, ḣ3 = h1 v2 + v3, ḣ4 = ½h1² v2 + h1 v3 + v4, ḣ5 = h1h2 v2 + h2 v3 + v5.
fn q_printed(h: &[f64], v: &[f64]) -> [f64; 5] {
    [
        v[0],
        v[1],
        h[0] * v[1] + v[2],
        0.5 * h[0] * h[0] * v[1] + h[0] * v[2] + v[3],
        h[0] * h[1] * v[1] + h[1] * v[2] + v[4],
    ]
}

#[test]
fn q_m2_k3_matches_print_symbolically() {
    let c = coords(2, 3);
    let rows: Vec<String> = (0..5).map(|r| c.q_row_string(r)).collect();
    assert_eq!(
        rows,
        [
            "ḣ1 = v1",
            "ḣ2 = v2",
            "ḣ3 = h1*v2 + v3",
            "ḣ4 = 0.5*h1^2*v2 + h1*v3 + v4",
            "ḣ5 = h1*h2*v2 + h2*v3 + v5",
        ]
    );
}

#[test]
fn q_m2_matches_print_numerically_at_higher_step() {
    // The length-≤3 rows do not change when the step grows (the algebra is graded), but
    // Q(h) now also has rows for the length-4.. elements.
    for k in [3, 4, 6] {
        let c = coords(2, k);
        let s = c.len();
        for seed in [0.3, 1.7, 2.9] {
            let h = pseudo(s, seed);
            let v = pseudo(s, seed + 0.5);
            let mut hd = vec![0.0; s];
            c.q_apply(&h, &v, &mut hd).unwrap();
            let want = q_printed(&h, &v);
            for i in 0..5 {
                assert!((hd[i] - want[i]).abs() < 1e-13, "k={k} row {i}");
            }
            let mut q = vec![0.0; s * s];
            c.q_matrix(&h, &mut q).unwrap();
            let mut qc = vec![0.0; s * s];
            c.q_matrix_col_major(&h, &mut qc).unwrap();
            for r in 0..s {
                let x: f64 = (0..s).map(|j| q[r * s + j] * v[j]).sum();
                assert!((x - hd[r]).abs() < 1e-12);
                for j in 0..s {
                    assert_eq!(q[r * s + j], qc[j * s + r]);
                }
            }
        }
    }
}

#[test]
fn m_times_q_is_identity() {
    for (m, k) in [(2, 5), (3, 4)] {
        let c = coords(m, k);
        let s = c.len();
        let h = pseudo(s, 0.77);
        let mut q = vec![0.0; s * s];
        c.q_matrix(&h, &mut q).unwrap();
        for r in 0..s {
            for col in 0..s {
                let x: f64 = (0..s)
                    .map(|t| c.m_entry(r, t).eval(&h) * q[t * s + col])
                    .sum();
                let want = if r == col { 1.0 } else { 0.0 };
                assert!((x - want).abs() < 1e-12, "m={m} k={k} ({r},{col}) {x}");
            }
        }
    }
}

/// §3.3's coordinate change, derived with the general machinery and compared with the print:
/// h̃3 = h3 − h1h2, h̃4 = h4 − h1h3 + ½h1²h2, h̃5 = h5 − h2h3 + ½h1h2². FINDING: the printed
/// formulas are right for the dissertation's conventions (S = e^{h5 b5}···e^{h1 b1} backward,
/// e^{h̃1 b1}···e^{h̃5 b5} forward, [b1,b2] = b1b2 − b2b1, order g1, g2, [g1,g2], [g1,[g1,g2]],
/// [g2,[g1,g2]]). The intermediate expansions printed as "1 + h̃1 b1 + …" are the
/// *logarithms* of the products (first-kind coordinates), not the products themselves; their
/// coefficients are right and are checked below.
#[test]
fn forward_from_backward_matches_print() {
    for k in [3, 5] {
        let c = coords(2, k);
        let s = c.len();
        for seed in [0.4, 1.1, 2.3, 3.7] {
            let h = pseudo(s, seed);
            let f = c.forward_from_backward(&h).unwrap();
            let (h1, h2, h3, h4, h5) = (h[0], h[1], h[2], h[3], h[4]);
            let want = [
                h1,
                h2,
                h3 - h1 * h2,
                h4 - h1 * h3 + 0.5 * h1 * h1 * h2,
                h5 - h2 * h3 + 0.5 * h1 * h2 * h2,
            ];
            for i in 0..5 {
                assert!(
                    (f[i] - want[i]).abs() < 1e-12,
                    "k={k} i={i}: {} vs {}",
                    f[i],
                    want[i]
                );
            }
            // The printed logarithm of the backward product (coefficients of b3, b4, b5).
            let first = c.first_kind_from_backward(&h).unwrap();
            let log_b = [
                h3 - 0.5 * h1 * h2,
                h4 - 0.5 * h1 * h3 + h1 * h1 * h2 / 12.0,
                h5 - 0.5 * h2 * h3 - h1 * h2 * h2 / 12.0,
            ];
            for i in 0..3 {
                assert!((first[2 + i] - log_b[i]).abs() < 1e-12);
            }
            // And of the forward product.
            let (f1, f2, f3, f4, f5) = (f[0], f[1], f[2], f[3], f[4]);
            let log_f = [
                f3 + 0.5 * f1 * f2,
                f4 + 0.5 * f1 * f3 + f1 * f1 * f2 / 12.0,
                f5 + 0.5 * f2 * f3 - f1 * f2 * f2 / 12.0,
            ];
            for i in 0..3 {
                assert!((first[2 + i] - log_f[i]).abs() < 1e-12);
            }
        }
    }
}

/// The print would NOT hold with the product orders swapped (a test that can fail): reading
/// Eq 3.6 as e^{h1 b1}···e^{h5 b5} gives h̃3 = h3 + h1h2 instead.
#[test]
fn swapped_order_gives_other_signs() {
    let c = coords(2, 3);
    let h = [0.5, 0.8, 0.1, 0.2, 0.3];
    // Treat h as forward coordinates and ask for the "backward" ones of the same element.
    let b = c.backward_from_forward(&h).unwrap();
    assert!((b[2] - (h[2] + h[0] * h[1])).abs() < 1e-12);
    assert!((b[2] - (h[2] - h[0] * h[1])).abs() > 0.5);
}

#[test]
fn coordinate_changes_round_trip() {
    for (m, k) in [(2, 6), (3, 4), (4, 3)] {
        let c = coords(m, k);
        let s = c.len();
        let h = pseudo(s, 0.91);
        let f = c.forward_from_backward(&h).unwrap();
        let back = c.backward_from_forward(&f).unwrap();
        let first = c.first_kind_from_backward(&h).unwrap();
        let back2 = c.backward_from_first_kind(&first).unwrap();
        for i in 0..s {
            assert!((back[i] - h[i]).abs() < 1e-11, "m={m} k={k} i={i}");
            assert!((back2[i] - h[i]).abs() < 1e-11);
        }
        // Length-one coordinates agree in all kinds (end of §3.3).
        for i in 0..m {
            assert!((f[i] - h[i]).abs() < 1e-14 && (first[i] - h[i]).abs() < 1e-14);
        }
        // A non-group-like tensor is rejected.
        let alg = c.algebra();
        let bad = alg.one().add(&alg.word(&[0, 0], 1.0).unwrap()).unwrap();
        assert!(c.backward_from_group(&bad).is_err());
    }
}

/// §4.1.6: the car, v = (1, 0, 0, l) on g1, g2, g3, g4 (g5 unused) gives h = (1, 0, 0, l).
#[test]
fn car_example_section_4_1_6() {
    let c = coords(2, 3);
    let l = 0.7;
    let v = [1.0, 0.0, 0.0, l, 0.0];
    let h = c.backward_from_constant_input(&v).unwrap();
    let want = [1.0, 0.0, 0.0, l, 0.0];
    for i in 0..5 {
        assert!((h[i] - want[i]).abs() < 1e-13);
    }
    let h_rk = integrate_q(&c, &|_| v.to_vec(), 50);
    for i in 0..5 {
        assert!((h_rk[i] - want[i]).abs() < 1e-12);
    }
}

#[test]
fn length_errors() {
    let c = coords(2, 3);
    let mut out = vec![0.0; 24];
    assert!(c.q_matrix(&[0.0; 5], &mut out).is_err());
    assert!(c.q_apply(&[0.0; 4], &[0.0; 5], &mut [0.0; 5]).is_err());
    assert!(c.forward_from_backward(&[0.0; 3]).is_err());
    assert!(c.forward_from_backward(&[f64::NAN; 5]).is_err());
}

/// RK4 on ḣ = Q(h) v(t), h(0) = 0, over t ∈ [0, 1].
fn integrate_q(c: &PHallCoords, v: &dyn Fn(f64) -> Vec<f64>, steps: usize) -> Vec<f64> {
    let s = c.len();
    let dt = 1.0 / steps as f64;
    let mut h = vec![0.0; s];
    let f = |h: &[f64], t: f64| {
        let mut o = vec![0.0; s];
        c.q_apply(h, &v(t), &mut o).unwrap();
        o
    };
    for n in 0..steps {
        let t = n as f64 * dt;
        let k1 = f(&h, t);
        let y2: Vec<f64> = (0..s).map(|i| h[i] + 0.5 * dt * k1[i]).collect();
        let k2 = f(&y2, t + 0.5 * dt);
        let y3: Vec<f64> = (0..s).map(|i| h[i] + 0.5 * dt * k2[i]).collect();
        let k3 = f(&y3, t + 0.5 * dt);
        let y4: Vec<f64> = (0..s).map(|i| h[i] + dt * k3[i]).collect();
        let k4 = f(&y4, t + dt);
        for i in 0..s {
            h[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    h
}

/// RK4 on Ṡ = S V(t) (Eq 3.7) in the tensor algebra.
fn integrate_s(c: &PHallCoords, v: &dyn Fn(f64) -> Vec<f64>, steps: usize) -> Tensor {
    let p = c.projector();
    let dt = 1.0 / steps as f64;
    let mut s = c.algebra().one();
    let f = |s: &Tensor, t: f64| s.mul(&p.tensor(&v(t)).unwrap()).unwrap();
    for n in 0..steps {
        let t = n as f64 * dt;
        let k1 = f(&s, t);
        let mut y = s.clone();
        y.axpy(0.5 * dt, &k1).unwrap();
        let k2 = f(&y, t + 0.5 * dt);
        let mut y = s.clone();
        y.axpy(0.5 * dt, &k2).unwrap();
        let k3 = f(&y, t + 0.5 * dt);
        let mut y = s.clone();
        y.axpy(dt, &k3).unwrap();
        let k4 = f(&y, t + dt);
        s.axpy(dt / 6.0, &k1).unwrap();
        s.axpy(dt / 3.0, &k2).unwrap();
        s.axpy(dt / 3.0, &k3).unwrap();
        s.axpy(dt / 6.0, &k4).unwrap();
    }
    s
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    /// ḣ = Q(h) v integrated numerically reproduces S(1) of Eq 3.7 (integrated in the tensor
    /// algebra) through Eq 3.6, for random time-varying v(t) = a + b t + c sin 3t.
    #[test]
    fn q_integration_matches_tensor_flow(
        a in proptest::collection::vec(-1.0f64..1.0, 14),
        b in proptest::collection::vec(-1.0f64..1.0, 14),
        cc in proptest::collection::vec(-1.0f64..1.0, 14),
        pick in 0usize..3,
    ) {
        let (m, k) = [(2, 5), (3, 3), (2, 4)][pick];
        let c = if pick == 2 {
            PHallCoords::new(&HallBasis::lyndon(m, k).unwrap()).unwrap()
        } else {
            coords(m, k)
        };
        let s = c.len();
        let v = |t: f64| (0..s).map(|i| a[i % 14] + b[i % 14] * t + cc[i % 14] * (3.0 * t).sin()).collect::<Vec<f64>>();
        let h = integrate_q(&c, &v, 200);
        let s_q = c.group_from_backward(&h).unwrap();
        let s_t = integrate_s(&c, &v, 200);
        let err = s_q.max_abs_diff(&s_t).unwrap();
        prop_assert!(err < 1e-8, "m={} k={} err={}", m, k, err);
        // And the coordinates read back from the tensor flow agree with the integrated h.
        let h_t = c.backward_from_group(&s_t).unwrap();
        for i in 0..s { prop_assert!((h_t[i] - h[i]).abs() < 1e-8); }
    }

    /// For constant v, h(1) = backward coordinates of exp(Σ v_i B_i).
    #[test]
    fn constant_input_exact(v in proptest::collection::vec(-1.0f64..1.0, 14)) {
        let c = coords(2, 5);
        let h = integrate_q(&c, &|_| v.clone(), 100);
        let exact = c.backward_from_constant_input(&v).unwrap();
        for i in 0..14 { prop_assert!((h[i] - exact[i]).abs() < 1e-9); }
    }
}

#[test]
fn one_generator_is_abelian() {
    let c = coords(1, 4);
    assert_eq!(c.len(), 1);
    let mut q = [0.0];
    c.q_matrix(&[0.3], &mut q).unwrap();
    assert_eq!(q, [1.0]);
    assert_eq!(c.forward_from_backward(&[0.3]).unwrap(), vec![0.3]);
}

/// Q(h) is weighted-homogeneous: with weight l(B_i) for h_i, Q[r][c] has weight l(B_r) − l(B_c).
#[test]
fn q_is_weighted_homogeneous() {
    let c = coords(2, 6);
    let len: Vec<usize> = c.basis().elements().iter().map(|e| e.length).collect();
    let mut nonzero = 0;
    for r in 0..c.len() {
        for col in 0..c.len() {
            let p = c.q_entry(r, col);
            for (mono, _) in p.terms() {
                let w: usize = mono.iter().map(|&v| len[v as usize]).sum();
                assert_eq!(w + len[col], len[r], "Q[{r}][{col}]");
                nonzero += 1;
            }
        }
    }
    assert_eq!(nonzero, c.q_term_count());
}

/// The largest case named in the brief: m = 2, k = 8 (71 coordinates), one random input.
#[test]
fn q_integration_m2_k8() {
    let c = coords(2, 8);
    let s = c.len();
    let a = pseudo(s, 0.37);
    let b = pseudo(s, 1.91);
    let v = |t: f64| {
        (0..s)
            .map(|i| 0.6 * a[i] + 0.4 * b[i] * t)
            .collect::<Vec<f64>>()
    };
    let h = integrate_q(&c, &v, 100);
    let s_t = integrate_s(&c, &v, 100);
    let err = c
        .group_from_backward(&h)
        .unwrap()
        .max_abs_diff(&s_t)
        .unwrap();
    assert!(err < 1e-8, "{err}");
}
