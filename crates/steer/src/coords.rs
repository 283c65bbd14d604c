//! P. Hall coordinates of the second kind, backward and forward (Eq 3.6–3.8), for any Hall
//! basis built by [`FreeAlgebra`]: the matrix Q(h) of ḣ = Q(h) v, the group element of a set
//! of coordinates, and the change between backward and forward coordinates by exact
//! factorisation in the free nilpotent group (BCH to all orders of the truncation).

use crate::free::FreeAlgebra;

/// Backward product S = e^{h_s B_s} ··· e^{h_2 B_2} e^{h_1 B_1} (Eq 3.6).
pub fn compose_backward(alg: &FreeAlgebra, h: &[f64]) -> Vec<f64> {
    let mut g = alg.one();
    for j in (0..h.len()).rev() {
        if h[j] != 0.0 {
            g = alg.mul(&g, &alg.exp_hall(j, h[j]));
        }
    }
    g
}

/// Forward product S = e^{h̃_1 B_1} e^{h̃_2 B_2} ··· e^{h̃_s B_s} (Eq 3.8).
pub fn compose_forward(alg: &FreeAlgebra, ht: &[f64]) -> Vec<f64> {
    let mut g = alg.one();
    for (j, &c) in ht.iter().enumerate() {
        if c != 0.0 {
            g = alg.mul(&g, &alg.exp_hall(j, c));
        }
    }
    g
}

/// Backward coordinates of a group element: peel e^{h_1 B_1}, e^{h_2 B_2}, … off the right.
/// Exact because, with every element shorter than B_j already removed, the B_j component of
/// log S equals h_j (BCH terms have length ≥ twice the shortest remaining).
pub fn factor_backward(alg: &FreeAlgebra, g: &[f64]) -> Vec<f64> {
    let s = alg.basis().len();
    let mut r = g.to_vec();
    let mut h = vec![0.0; s];
    for j in 0..s {
        let c = alg.log_coords(&r)[j];
        h[j] = c;
        if c != 0.0 {
            r = alg.mul(&r, &alg.exp_hall(j, -c));
        }
    }
    h
}

/// Forward coordinates of a group element: peel e^{h̃_1 B_1}, e^{h̃_2 B_2}, … off the left.
pub fn factor_forward(alg: &FreeAlgebra, g: &[f64]) -> Vec<f64> {
    let s = alg.basis().len();
    let mut r = g.to_vec();
    let mut h = vec![0.0; s];
    for j in 0..s {
        let c = alg.log_coords(&r)[j];
        h[j] = c;
        if c != 0.0 {
            r = alg.mul(&alg.exp_hall(j, -c), &r);
        }
    }
    h
}

/// Forward coordinates from backward ones (Eq 3.8; for m = 2 up to g5 the dissertation's
/// h̃3 = h3 − h1h2, h̃4 = h4 − h1h3 + ½h1²h2, h̃5 = h5 − h2h3 + ½h1h2²).
pub fn backward_to_forward(alg: &FreeAlgebra, h: &[f64]) -> Vec<f64> {
    factor_forward(alg, &compose_backward(alg, h))
}

/// Backward coordinates from forward ones.
pub fn forward_to_backward(alg: &FreeAlgebra, ht: &[f64]) -> Vec<f64> {
    factor_backward(alg, &compose_forward(alg, ht))
}

/// Evaluator of Q(h) for ḣ = Q(h) v (Eq 3.7), with its scratch.
///
/// Differentiating S = e^{h_s B_s} ··· e^{h_1 B_1} gives
/// S⁻¹ Ṡ = Σ_j ḣ_j Ad_{e^{−h_1 B_1}} ··· Ad_{e^{−h_{j−1} B_{j−1}}} B_j; equating with
/// Σ_i v_i B_i (Eq 3.7) gives M(h) ḣ = v with column j of M the Hall coordinates of that
/// conjugate. With ad_i the (nilpotent) matrix of [B_i, ·] in Hall coordinates — the free
/// nilpotent structure constants, computed once — Ad_{e^{−h B_i}} = exp(−h ad_i), a finite
/// sum. M is unit lower triangular in the length-graded order (the conjugate differs from B_j
/// only by longer brackets), so Q(h) = M(h)⁻¹ v is found by forward substitution.
#[derive(Debug, Clone)]
pub struct HallFlow {
    alg: FreeAlgebra,
    /// ad_i, row-major s × s each: (ad_i)[r][c] = coefficient of B_r in [B_i, B_c].
    ad: Vec<Vec<f64>>,
    /// M(h), column-major s × s.
    m: Vec<f64>,
    /// Scratch: the running product and one exponential.
    prod: Vec<f64>,
    e: Vec<f64>,
    t1: Vec<f64>,
    t2: Vec<f64>,
}

/// out = ab for row-major s × s matrices, skipping zeros (the ad matrices are sparse).
fn matmul(s: usize, a: &[f64], b: &[f64], out: &mut [f64]) {
    out.iter_mut().for_each(|v| *v = 0.0);
    for r in 0..s {
        for k in 0..s {
            let x = a[r * s + k];
            if x == 0.0 {
                continue;
            }
            let (row, brow) = (&mut out[r * s..(r + 1) * s], &b[k * s..(k + 1) * s]);
            for (o, y) in row.iter_mut().zip(brow) {
                *o += x * y;
            }
        }
    }
}

impl HallFlow {
    /// For the given algebra (computes its structure constants).
    pub fn new(alg: FreeAlgebra) -> Self {
        let s = alg.basis().len();
        let mut ad = Vec::with_capacity(s);
        for i in 0..s {
            let mut a = vec![0.0; s * s];
            for c in 0..s {
                let br = alg.commutator(alg.hall_element(i), alg.hall_element(c));
                let coef = alg.hall_coords(&br);
                for r in 0..s {
                    a[r * s + c] = coef[r];
                }
            }
            ad.push(a);
        }
        HallFlow {
            alg,
            ad,
            m: vec![0.0; s * s],
            prod: vec![0.0; s * s],
            e: vec![0.0; s * s],
            t1: vec![0.0; s * s],
            t2: vec![0.0; s * s],
        }
    }

    /// The algebra.
    pub fn algebra(&self) -> &FreeAlgebra {
        &self.alg
    }

    /// exp(c · ad_i) into self.e (nilpotent: the series stops at the algebra's step).
    fn exp_ad(&mut self, i: usize, c: f64) {
        let s = self.alg.basis().len();
        let k = self.alg.step();
        self.e.iter_mut().for_each(|v| *v = 0.0);
        for d in 0..s {
            self.e[d * s + d] = 1.0;
        }
        // term = (c ad)^n / n!
        self.t1.copy_from_slice(&self.ad[i]);
        self.t1.iter_mut().for_each(|v| *v *= c);
        for n in 1..k {
            for (e, t) in self.e.iter_mut().zip(&self.t1) {
                *e += t;
            }
            if n + 1 < k {
                matmul(s, &self.t1, &self.ad[i], &mut self.t2);
                let f = c / (n + 1) as f64;
                for (a, b) in self.t1.iter_mut().zip(&self.t2) {
                    *a = b * f;
                }
            }
        }
    }

    /// Fill M(h) (column-major) and return it.
    pub fn m_matrix(&mut self, h: &[f64]) -> &[f64] {
        let s = self.alg.basis().len();
        self.prod.iter_mut().for_each(|v| *v = 0.0);
        for d in 0..s {
            self.prod[d * s + d] = 1.0;
        }
        for j in 0..s {
            // column j = (E_0 ··· E_{j−1}) e_j
            for r in 0..s {
                self.m[j * s + r] = self.prod[r * s + j];
            }
            if h[j] != 0.0 && j + 1 < s {
                self.exp_ad(j, -h[j]);
                matmul(s, &self.prod, &self.e, &mut self.t2);
                self.prod.copy_from_slice(&self.t2);
            }
        }
        &self.m
    }

    /// ḣ = Q(h) v into `hdot` (all of length s, the size of the Hall basis).
    pub fn hdot(&mut self, h: &[f64], v: &[f64], hdot: &mut [f64]) {
        let s = self.alg.basis().len();
        self.m_matrix(h);
        // forward substitution: M unit lower triangular
        for r in 0..s {
            let mut acc = v[r];
            for c in 0..r {
                acc -= self.m[c * s + r] * hdot[c];
            }
            hdot[r] = acc / self.m[r * s + r];
        }
    }

    /// Q(h) as a dense row-major s × s matrix (for inspection and tests).
    pub fn q_matrix(&mut self, h: &[f64]) -> Vec<Vec<f64>> {
        let s = self.alg.basis().len();
        let mut q = vec![vec![0.0; s]; s];
        let mut e = vec![0.0; s];
        let mut col = vec![0.0; s];
        for c in 0..s {
            e.iter_mut().for_each(|v| *v = 0.0);
            e[c] = 1.0;
            self.hdot(h, &e, &mut col);
            for r in 0..s {
                q[r][c] = col[r];
            }
        }
        q
    }
}
