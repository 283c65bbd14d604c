//! Appendix C.11's `fuzzy_ctlr.c`, transcribed literally into Rust: the independent oracle of
//! tests/slip.rs and the "no data model" floor of benches/engine.rs. Shared via `#[path]`.
#![allow(dead_code)]

/// `fuzzy_ctlr.c` (appendix C.11) transcribed literally (in f64; the original is f32), as an
/// independent oracle.
pub fn c_fuzzy_controller(contact_force: f64, current_x: f64, cube: bool, wgt: f64) -> f64 {
    let rules: [[usize; 3]; 25] = [
        [0, 0, 4],
        [1, 0, 4],
        [2, 0, 4],
        [3, 0, 3],
        [4, 0, 2],
        [0, 1, 4],
        [1, 1, 4],
        [2, 1, 3],
        [3, 1, 2],
        [4, 1, 1],
        [0, 2, 4],
        [1, 2, 3],
        [2, 2, 2],
        [3, 2, 1],
        [4, 2, 0],
        [0, 3, 3],
        [1, 3, 2],
        [2, 3, 1],
        [3, 3, 0],
        [4, 3, 0],
        [0, 4, 2],
        [1, 4, 1],
        [2, 4, 0],
        [3, 4, 0],
        [4, 4, 0],
    ];
    let mut peak = if cube {
        [
            [0.0, 1.25, 2.5, 3.75, 5.0],
            [0.0; 5],
            [-1.0, -0.5, 0.0, 0.5, 1.0],
        ]
    } else {
        [
            [0.0, 1.0, 2.0, 3.0, 4.0],
            [0.0; 5],
            [-1.0, -0.5, 0.0, 0.5, 1.0],
        ]
    };
    let mut span = if cube {
        [
            [1.25, 2.5, 2.5, 2.5, 1.25],
            [0.0; 5],
            [0.5, 1.0, 1.0, 1.0, 0.5],
        ]
    } else {
        [
            [1.0, 2.0, 2.0, 2.0, 1.0],
            [0.0; 5],
            [0.5, 1.0, 1.0, 1.0, 0.5],
        ]
    };
    let r = if cube { [29.0, 31.0] } else { [28.0, 31.0] };
    let range = r[1] - r[0];
    peak[1][0] = r[0];
    peak[1][4] = r[1];
    span[1][0] = range / 4.;
    span[1][4] = range / 4.;
    for i in 1..4 {
        peak[1][i] = r[0] + ((i as f64 * range) / 4.);
        span[1][i] = range / 2.;
    }
    let mu = |v: f64, k: usize, j: usize| -> f64 {
        let (p, s) = (peak[k][j], span[k][j]);
        match j {
            0 => {
                if v < p {
                    1.0
                } else if v <= p + s {
                    (1. / s) * (p - v) + 1.
                } else {
                    0.
                }
            }
            4 => {
                if v < p - s {
                    0.
                } else if v <= p {
                    (1. / s) * (v - p) + 1.
                } else {
                    1.0
                }
            }
            _ => {
                if v < p - s / 2. || v > p + s / 2. {
                    0.
                } else if v <= p {
                    (2. / s) * (v - p) + 1.
                } else {
                    (2. / s) * (-v + p) + 1.
                }
            }
        }
    };
    let (mut watot, mut atot) = (0.0, 0.0);
    for rule in rules {
        let mu_force = mu(contact_force, 0, rule[0]);
        let mu_xpos = mu(current_x, 1, rule[1]);
        let implication = mu_force.min(mu_xpos);
        if implication != 0. {
            let o = rule[2];
            let intersect = span[2][o] * (1. - implication);
            let area = (1. / 2.) * implication * (intersect + span[2][o]);
            let c = match o {
                0 => peak[2][0] + span[2][0] / 3.,
                4 => peak[2][4] - span[2][4] / 3.,
                _ => peak[2][o],
            };
            let (mut n, mut d) = (area * c, area);
            if implication == mu_force {
                n *= wgt;
                d *= wgt;
            }
            watot += n;
            atot += d;
        }
    }
    if atot != 0. {
        watot / atot
    } else {
        0.
    }
}
