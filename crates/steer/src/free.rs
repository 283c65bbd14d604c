//! The free nilpotent Lie algebra and group on `m` generators, truncated at step `k`, as the
//! planner needs it: a P. Hall basis, the truncated tensor algebra (product, exp, log) and the
//! projection of a Lie element onto the Hall basis (§3.3, [LS91], [Reu93]).
//!
//! This is steer's own small implementation, written while `lie::hall`/`lie::tensor` were
//! still being built; it follows the same conventions (generators 0-based, Hall elements
//! ordered by length, m = 2 order g1, g2, [g1,g2], [g1,[g1,g2]], [g2,[g1,g2]]), so it can be
//! swapped for the `lie` crate's types later.
//!
//! Conventions. A word of flows in *time order* X_1 (t_1), X_2 (t_2), … corresponds to the
//! product e^{t_1 X_1} e^{t_2 X_2} ··· (first flow on the left), the Chen–Fliess convention of
//! Eq 3.7 (Ṡ = S·Σ b_i v_i). The bracket is the commutator [a, b] = ab − ba (§3.3), which a
//! vector-field realisation turns into [f, g] = (∂g/∂x) f − (∂f/∂x) g (Eq 3.3).

use crate::error::{invalid, SteerError};
use nalgebra::DMatrix;
use std::fmt;

/// A bracket expression over generators (0-based): `Gen(0)` is g1, `Br(a, b)` is [a, b].
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Bracket {
    /// A generator g_{i+1}.
    Gen(usize),
    /// The Lie bracket [left, right].
    Br(Box<Bracket>, Box<Bracket>),
}

impl Bracket {
    /// [a, b].
    pub fn br(a: Bracket, b: Bracket) -> Bracket {
        Bracket::Br(Box::new(a), Box::new(b))
    }

    /// Number of generators in the expression.
    pub fn len(&self) -> usize {
        match self {
            Bracket::Gen(_) => 1,
            Bracket::Br(a, b) => a.len() + b.len(),
        }
    }

    /// Always false (a bracket has at least one generator); present for clippy's sake.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The label in the dissertation's notation, "[g1,[g1,g2]]".
    pub fn label(&self) -> String {
        self.to_string()
    }
}

impl fmt::Display for Bracket {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Bracket::Gen(i) => write!(f, "g{}", i + 1),
            Bracket::Br(a, b) => write!(f, "[{a},{b}]"),
        }
    }
}

/// One element of a P. Hall basis.
#[derive(Debug, Clone, PartialEq)]
pub struct HallElement {
    /// The bracket tree.
    pub tree: Bracket,
    /// Its length (number of generators).
    pub length: usize,
    /// Index of the left factor in the basis (None for generators).
    pub left: Option<usize>,
    /// Index of the right factor in the basis (None for generators).
    pub right: Option<usize>,
}

/// A P. Hall basis of the free Lie algebra on `m` generators up to length `k` ([MLS94] §7.2,
/// [Reu93]): generators first; elements ordered by length; [B_i, B_j] belongs to the basis when
/// B_i < B_j and either B_j is a generator or B_j = [B_l, B_r] with B_l ≤ B_i.
#[derive(Debug, Clone, PartialEq)]
pub struct HallBasis {
    m: usize,
    k: usize,
    elements: Vec<HallElement>,
}

impl HallBasis {
    /// Build the basis. `m ≥ 1`, `k ≥ 1`.
    pub fn new(m: usize, k: usize) -> Result<Self, SteerError> {
        if m == 0 || k == 0 || k > 12 || m > 8 {
            return Err(invalid(
                format!("Hall basis with m = {m} generators, length {k}"),
                "1 ≤ m ≤ 8 and 1 ≤ k ≤ 12",
            ));
        }
        let words: usize = (0..=k).map(|l| m.pow(l as u32)).sum();
        if words > 1 << 16 {
            return Err(invalid(
                format!("free algebra with m = {m}, length {k}: {words} tensor words"),
                "at most 65536 words (e.g. m = 2 up to length 15, m = 3 up to length 10)",
            ));
        }
        let mut elements: Vec<HallElement> = (0..m)
            .map(|i| HallElement {
                tree: Bracket::Gen(i),
                length: 1,
                left: None,
                right: None,
            })
            .collect();
        for len in 2..=k {
            let snapshot = elements.clone();
            // within a length: by left factor, then right factor (the `lie` crate's order)
            for (i, ei) in snapshot.iter().enumerate() {
                for (j, ej) in snapshot.iter().enumerate() {
                    if ei.length + ej.length != len || i >= j {
                        continue;
                    }
                    let ok = match ej.left {
                        None => true,
                        Some(l) => l <= i,
                    };
                    if ok {
                        elements.push(HallElement {
                            tree: Bracket::br(ei.tree.clone(), ej.tree.clone()),
                            length: len,
                            left: Some(i),
                            right: Some(j),
                        });
                    }
                }
            }
        }
        Ok(HallBasis { m, k, elements })
    }

    /// Number of generators.
    pub fn generators(&self) -> usize {
        self.m
    }

    /// Longest length.
    pub fn max_len(&self) -> usize {
        self.k
    }

    /// Number of elements.
    pub fn len(&self) -> usize {
        self.elements.len()
    }

    /// True if the basis has no elements (never, for a valid basis).
    pub fn is_empty(&self) -> bool {
        self.elements.is_empty()
    }

    /// The elements in order.
    pub fn elements(&self) -> &[HallElement] {
        &self.elements
    }

    /// Index of an element by its tree.
    pub fn index_of(&self, b: &Bracket) -> Option<usize> {
        self.elements.iter().position(|e| &e.tree == b)
    }
}

/// The truncated tensor algebra T_k(m): noncommutative polynomials in m letters with all words
/// of length > k set to zero, plus the Hall basis and its projection. Elements are dense
/// coefficient vectors indexed by word (length-graded, base-m within a length).
#[derive(Debug, Clone)]
pub struct FreeAlgebra {
    m: usize,
    k: usize,
    offsets: Vec<usize>,
    dim: usize,
    basis: HallBasis,
    /// Tensor expansion of each Hall element.
    expansions: Vec<Vec<f64>>,
    /// Per length ℓ: (indices of Hall elements of length ℓ, pseudo-inverse mapping the
    /// length-ℓ block of a Lie element to their coefficients).
    projectors: Vec<(Vec<usize>, DMatrix<f64>)>,
}

impl FreeAlgebra {
    /// The algebra on `m` generators truncated at step `k`.
    pub fn new(m: usize, k: usize) -> Result<Self, SteerError> {
        let basis = HallBasis::new(m, k)?;
        let mut offsets = Vec::with_capacity(k + 2);
        let mut acc = 0usize;
        for len in 0..=k {
            offsets.push(acc);
            acc += m.pow(len as u32);
        }
        offsets.push(acc);
        let mut alg = FreeAlgebra {
            m,
            k,
            offsets,
            dim: acc,
            basis,
            expansions: Vec::new(),
            projectors: Vec::new(),
        };
        let mut expansions: Vec<Vec<f64>> = Vec::with_capacity(alg.basis.len());
        for e in alg.basis.elements() {
            let v = match (e.left, e.right, &e.tree) {
                (_, _, Bracket::Gen(i)) => alg.generator(*i),
                (Some(l), Some(r), _) => alg.commutator(&expansions[l], &expansions[r]),
                _ => return Err(invalid("malformed Hall element", "generator or bracket")),
            };
            expansions.push(v);
        }
        alg.expansions = expansions;
        let mut projectors = Vec::with_capacity(k + 1);
        projectors.push((Vec::new(), DMatrix::zeros(0, 0)));
        for len in 1..=k {
            let idx: Vec<usize> = (0..alg.basis.len())
                .filter(|&j| alg.basis.elements()[j].length == len)
                .collect();
            let lo = alg.offsets[len];
            let hi = alg.offsets[len + 1];
            let a = DMatrix::from_fn(hi - lo, idx.len(), |r, c| alg.expansions[idx[c]][lo + r]);
            let pinv = a
                .pseudo_inverse(1e-12)
                .map_err(|e| invalid(format!("Hall projector: {e}"), "full column rank"))?;
            projectors.push((idx, pinv));
        }
        alg.projectors = projectors;
        Ok(alg)
    }

    /// Number of generators.
    pub fn generators(&self) -> usize {
        self.m
    }

    /// Truncation step.
    pub fn step(&self) -> usize {
        self.k
    }

    /// Dimension of the tensor space (all words up to length k).
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// The Hall basis.
    pub fn basis(&self) -> &HallBasis {
        &self.basis
    }

    /// The zero element.
    pub fn zero(&self) -> Vec<f64> {
        vec![0.0; self.dim]
    }

    /// The unit 1 (empty word).
    pub fn one(&self) -> Vec<f64> {
        let mut v = self.zero();
        v[0] = 1.0;
        v
    }

    /// The letter b_{i+1}.
    pub fn generator(&self, i: usize) -> Vec<f64> {
        let mut v = self.zero();
        if i < self.m && self.k >= 1 {
            v[self.offsets[1] + i] = 1.0;
        }
        v
    }

    /// Tensor expansion of Hall element `j`.
    pub fn hall_element(&self, j: usize) -> &[f64] {
        &self.expansions[j]
    }

    /// The truncated product ab.
    pub fn mul(&self, a: &[f64], b: &[f64]) -> Vec<f64> {
        let mut out = self.zero();
        self.mul_into(a, b, &mut out);
        out
    }

    /// out = ab (truncated); `out` must not alias `a` or `b`.
    pub fn mul_into(&self, a: &[f64], b: &[f64], out: &mut [f64]) {
        out.iter_mut().for_each(|o| *o = 0.0);
        for la in 0..=self.k {
            let (a_lo, a_hi) = (self.offsets[la], self.offsets[la + 1]);
            for lb in 0..=(self.k - la) {
                let (b_lo, b_hi) = (self.offsets[lb], self.offsets[lb + 1]);
                let shift = self.m.pow(lb as u32);
                let o_lo = self.offsets[la + lb];
                for ia in a_lo..a_hi {
                    let ca = a[ia];
                    if ca == 0.0 {
                        continue;
                    }
                    let base = o_lo + (ia - a_lo) * shift;
                    for ib in b_lo..b_hi {
                        let cb = b[ib];
                        if cb != 0.0 {
                            out[base + (ib - b_lo)] += ca * cb;
                        }
                    }
                }
            }
        }
    }

    /// The commutator ab − ba.
    pub fn commutator(&self, a: &[f64], b: &[f64]) -> Vec<f64> {
        let ab = self.mul(a, b);
        let ba = self.mul(b, a);
        ab.iter().zip(&ba).map(|(x, y)| x - y).collect()
    }

    /// exp(X) = Σ X^n / n! for X without constant term (the constant is ignored).
    pub fn exp(&self, x: &[f64]) -> Vec<f64> {
        let mut xn = x.to_vec();
        xn[0] = 0.0;
        let x0 = xn.clone();
        let mut out = self.one();
        let mut fact = 1.0;
        let mut tmp = self.zero();
        for n in 1..=self.k {
            fact *= n as f64;
            for (o, v) in out.iter_mut().zip(&xn) {
                *o += v / fact;
            }
            if n < self.k {
                self.mul_into(&xn, &x0, &mut tmp);
                std::mem::swap(&mut xn, &mut tmp);
            }
        }
        out
    }

    /// log(G) = Σ (−1)^{n+1} (G − 1)^n / n for G with constant term 1.
    pub fn log(&self, g: &[f64]) -> Vec<f64> {
        let mut y = g.to_vec();
        y[0] = 0.0;
        let y0 = y.clone();
        let mut out = self.zero();
        let mut tmp = self.zero();
        for n in 1..=self.k {
            let s = if n % 2 == 1 { 1.0 } else { -1.0 } / n as f64;
            for (o, v) in out.iter_mut().zip(&y) {
                *o += s * v;
            }
            if n < self.k {
                self.mul_into(&y, &y0, &mut tmp);
                std::mem::swap(&mut y, &mut tmp);
            }
        }
        out
    }

    /// exp(c · B_j) for Hall element `j`.
    pub fn exp_hall(&self, j: usize, c: f64) -> Vec<f64> {
        let x: Vec<f64> = self.expansions[j].iter().map(|v| v * c).collect();
        self.exp(&x)
    }

    /// The Lie element Σ c_j B_j.
    pub fn lie_from_hall(&self, c: &[f64]) -> Vec<f64> {
        let mut out = self.zero();
        for (j, cj) in c.iter().enumerate() {
            if *cj != 0.0 {
                for (o, v) in out.iter_mut().zip(&self.expansions[j]) {
                    *o += cj * v;
                }
            }
        }
        out
    }

    /// Hall coordinates of a Lie element (least squares per length; exact for Lie elements).
    pub fn hall_coords(&self, lie: &[f64]) -> Vec<f64> {
        let mut c = vec![0.0; self.basis.len()];
        for len in 1..=self.k {
            let (idx, pinv) = &self.projectors[len];
            let lo = self.offsets[len];
            let hi = self.offsets[len + 1];
            for (row, &j) in idx.iter().enumerate() {
                let mut s = 0.0;
                for col in 0..(hi - lo) {
                    s += pinv[(row, col)] * lie[lo + col];
                }
                c[j] = s;
            }
        }
        c
    }

    /// Hall coordinates of log(G) (coordinates of the first kind).
    pub fn log_coords(&self, g: &[f64]) -> Vec<f64> {
        self.hall_coords(&self.log(g))
    }

    /// Inverse of a group element: exp(−log G).
    pub fn inverse(&self, g: &[f64]) -> Vec<f64> {
        let l: Vec<f64> = self.log(g).iter().map(|v| -v).collect();
        self.exp(&l)
    }

    /// Group element of a time-ordered word of generator flows: e^{t_1 b_{f_1}} e^{t_2 b_{f_2}} ···
    /// (Eq 3.7 convention: first flow leftmost).
    pub fn word_element(&self, flows: &[(usize, f64)]) -> Vec<f64> {
        let mut g = self.one();
        let mut tmp = self.zero();
        for &(f, t) in flows {
            let mut x = self.generator(f);
            x.iter_mut().for_each(|v| *v *= t);
            let e = self.exp(&x);
            self.mul_into(&g, &e, &mut tmp);
            std::mem::swap(&mut g, &mut tmp);
        }
        g
    }
}
