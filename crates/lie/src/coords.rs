//! P. Hall coordinates of the first and second kind (§3.3, Eq 3.6–3.8, [LS91]).
//!
//! For a basis `B_1, …, B_s` of the free nilpotent Lie algebra (a [`HallBasis`], step `k`):
//!
//! * **first kind** `c`: `S = exp(c_1 B_1 + … + c_s B_s)`;
//! * **backward** P. Hall coordinates `h` (Eq 3.6): `S = e^{h_s B_s} ··· e^{h_2 B_2} e^{h_1 B_1}`
//!   (`B_1` rightmost);
//! * **forward** P. Hall coordinates `h̃` (Eq 3.8): `S = e^{h̃_1 B_1} e^{h̃_2 B_2} ··· e^{h̃_s B_s}`.
//!
//! Products are in the (truncated) tensor algebra, i.e. in the formal series of [LS91]; `S`
//! solves the extended system Eq 3.7, `Ṡ = S (B_1 v_1 + … + B_s v_s)`, `S(0) = 1`.
//!
//! **Time order.** With `Ṡ = S V`, `S(t + dt) = S(t) e^{V dt}`: a product of exponentials is
//! read left to right in *time*. Flowing `g1` for `a`, then `g2` for `b` is `e^{a b1} e^{b b2}`
//! (and `f(x(t)) = (e^{a g1} e^{b g2} f)(x0)` for the Lie derivatives). So the forward
//! coordinates (Eq 3.8) are the times to flow along `B_1` first, then `B_2`, …, `B_s` last;
//! the backward ones flow along `B_s` first. The group commutator
//! `e^{ε b1} e^{ε b2} e^{−ε b1} e^{−ε b2} = exp(ε² [b1, b2] + O(ε³))` matches SPEC's "flowing g1,
//! g2, −g1, −g2 moves ε²[g1, g2]" with Eq 3.3's `[f, g] = (∂g/∂x) f − (∂f/∂x) g`, since
//! `L_f L_g − L_g L_f = L_{[f,g]}` for that bracket.
//!
//! **Q(h).** Differentiating Eq 3.6 and multiplying by `S^{-1}` on the left gives
//! `Σ_j ḣ_j e^{−h_1 ad B_1} ··· e^{−h_{j−1} ad B_{j−1}} B_j = Σ_i v_i B_i`, i.e. `M(h) ḣ = v`
//! where column `j` of `M` holds the coordinates of `e^{−h_1 ad B_1}···e^{−h_{j−1} ad B_{j−1}} B_j`.
//! `M = I + N` with `N` strictly lower triangular (it only adds longer brackets), so
//! `Q(h) = M(h)^{-1}` is a polynomial matrix, found here by exact forward substitution on
//! sparse polynomials ([`Poly`]) from the [`StructureConstants`]. For `m = 2`, `k = 3` this
//! reproduces [LS91]'s and SPEC's `ḣ3 = h1 v2 + v3`, `ḣ4 = ½h1² v2 + h1 v3 + v4`,
//! `ḣ5 = h1 h2 v2 + h2 v3 + v5`.
//!
//! **Forward ↔ backward.** Computed in the tensor algebra by peeling one length at a time:
//! after the factors of length `< l` are removed, the length-`l` part of `log S` is exactly
//! `Σ_{l(B_i) = l} h_i B_i` (brackets of the remaining factors are longer).

use std::collections::BTreeMap;
use std::fmt;

use crate::error::LieError;
use crate::hall::{BasisKind, HallBasis};
use crate::nilpotent::StructureConstants;
use crate::tensor::{HallProjector, Tensor, TensorAlgebra};

/// A sparse polynomial in `h_1, …, h_s`. A monomial is the sorted list of its variable
/// indices with repetition (0-based; `[0, 0, 1]` = `h1² h2`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Poly {
    terms: BTreeMap<Vec<u16>, f64>,
}

impl Poly {
    /// The zero polynomial.
    pub fn zero() -> Poly {
        Poly::default()
    }

    /// The constant `c`.
    pub fn constant(c: f64) -> Poly {
        let mut p = Poly::zero();
        if c != 0.0 {
            p.terms.insert(Vec::new(), c);
        }
        p
    }

    /// True if no terms.
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    /// The terms `(monomial, coefficient)` in monomial order.
    pub fn terms(&self) -> impl Iterator<Item = (&[u16], f64)> {
        self.terms.iter().map(|(k, &v)| (k.as_slice(), v))
    }

    /// Number of terms.
    pub fn n_terms(&self) -> usize {
        self.terms.len()
    }

    /// `self += c · other`.
    pub fn add_scaled(&mut self, other: &Poly, c: f64) {
        for (mono, &v) in &other.terms {
            let add = c * v;
            let e = self.terms.entry(mono.clone()).or_insert(0.0);
            let old = *e;
            *e += add;
            // Drop exact zeros and cancellations down to rounding (relative test: the
            // coefficients are rationals like 1/n!, which can be tiny but are never noise).
            if e.abs() <= 1e-13 * old.abs().max(add.abs()) {
                self.terms.remove(mono);
            }
        }
    }

    /// `c · h_var · self`.
    pub fn mul_var(&self, var: u16, c: f64) -> Poly {
        let terms = self
            .terms
            .iter()
            .map(|(mono, &v)| {
                let mut m2 = mono.clone();
                let pos = m2.partition_point(|&x| x <= var);
                m2.insert(pos, var);
                (m2, c * v)
            })
            .collect();
        Poly { terms }
    }

    /// `self · other`.
    pub fn mul(&self, other: &Poly) -> Poly {
        let mut out = Poly::zero();
        for (ma, &a) in &self.terms {
            for (mb, &b) in &other.terms {
                let mut m = Vec::with_capacity(ma.len() + mb.len());
                let (mut i, mut j) = (0, 0);
                while i < ma.len() || j < mb.len() {
                    if j >= mb.len() || (i < ma.len() && ma[i] <= mb[j]) {
                        m.push(ma[i]);
                        i += 1;
                    } else {
                        m.push(mb[j]);
                        j += 1;
                    }
                }
                *out.terms.entry(m).or_insert(0.0) += a * b;
            }
        }
        out.terms.retain(|_, v| *v != 0.0);
        out
    }

    /// The value at `h` (variables beyond `h.len()` count as 0).
    pub fn eval(&self, h: &[f64]) -> f64 {
        self.terms
            .iter()
            .map(|(mono, &c)| {
                mono.iter()
                    .fold(c, |p, &v| p * h.get(v as usize).copied().unwrap_or(0.0))
            })
            .sum()
    }
}

impl fmt::Display for Poly {
    /// E.g. `0.5*h1^2*h2 + h3` (1-based variable names).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.terms.is_empty() {
            return f.write_str("0");
        }
        let mut first = true;
        for (mono, &c) in &self.terms {
            let (sign, a) = if c < 0.0 { ("-", -c) } else { ("+", c) };
            if first {
                if sign == "-" {
                    f.write_str("-")?;
                }
            } else {
                write!(f, " {sign} ")?;
            }
            first = false;
            let mut parts: Vec<String> = Vec::new();
            if (a - 1.0).abs() > 1e-12 || mono.is_empty() {
                parts.push(format!("{a}"));
            }
            let mut i = 0;
            while i < mono.len() {
                let v = mono[i];
                let mut p = 1;
                while i + p < mono.len() && mono[i + p] == v {
                    p += 1;
                }
                parts.push(if p == 1 {
                    format!("h{}", v + 1)
                } else {
                    format!("h{}^{p}", v + 1)
                });
                i += p;
            }
            f.write_str(&parts.join("*"))?;
        }
        Ok(())
    }
}

/// `(−h_i / n) ad_{B_i} x` for `x` with polynomial coefficients; `None` if it vanishes.
fn ad_step(sc: &StructureConstants, i: usize, x: &[Poly], n: f64) -> Option<Vec<Poly>> {
    let mut next: Vec<Poly> = vec![Poly::zero(); x.len()];
    let mut any = false;
    for (a, pa) in x.iter().enumerate() {
        if pa.is_zero() {
            continue;
        }
        for &(b, c) in sc.bracket_of(i, a) {
            next[b].add_scaled(&pa.mul_var(i as u16, -(c as f64) / n), 1.0);
            any = true;
        }
    }
    if any && next.iter().any(|p| !p.is_zero()) {
        Some(next)
    } else {
        None
    }
}

/// One term `coeff · Π h[vars] ` of `Q[row][col]` in the compiled evaluation table.
#[derive(Debug, Clone, Copy)]
struct QTerm {
    row: u32,
    col: u32,
    coeff: f64,
    vstart: u32,
    vend: u32,
}

/// P. Hall coordinates for one basis: `Q(h)` (Eq 3.7) precompiled, and the changes between
/// backward, forward and first-kind coordinates (Eq 3.6, 3.8).
///
/// Model/data split: build once (`new`), then `q_matrix` / `q_apply` evaluate without
/// allocating (suitable for an ODE right-hand side).
///
/// ```
/// use lie::coords::PHallCoords;
/// use lie::hall::HallBasis;
/// # fn main() -> Result<(), lie::LieError> {
/// // m = 2 inputs, brackets up to length 3: g1, g2, [g1,g2], [g1,[g1,g2]], [g2,[g1,g2]].
/// let pc = PHallCoords::new(&HallBasis::new(2, 3)?)?;
/// assert_eq!(pc.q_row_string(3), "ḣ4 = 0.5*h1^2*v2 + h1*v3 + v4");
/// let h = [0.5, 0.2, 0.0, 0.0, 0.0];
/// let mut hdot = [0.0; 5];
/// pc.q_apply(&h, &[0.0, 1.0, 0.0, 0.0, 0.0], &mut hdot)?; // v = e2
/// assert!((hdot[2] - 0.5).abs() < 1e-15); // ḣ3 = h1 v2
/// // Forward coordinates (Eq 3.8) of the same group element: h̃3 = h3 − h1 h2.
/// let fwd = pc.forward_from_backward(&h)?;
/// assert!((fwd[2] + 0.1).abs() < 1e-12);
/// # Ok(())
/// # }
/// ```
#[derive(Debug, Clone)]
pub struct PHallCoords {
    basis: HallBasis,
    sc: StructureConstants,
    proj: HallProjector,
    alg: TensorAlgebra,
    /// The Hall polynomials as full tensors.
    polys: Vec<Tensor>,
    /// Symbolic `Q`: rows of `(col, poly)`.
    q: Vec<Vec<(usize, Poly)>>,
    /// Symbolic `M` (`M ḣ = v`): rows of `(col, poly)`.
    m: Vec<Vec<(usize, Poly)>>,
    terms: Vec<QTerm>,
    vars: Vec<u16>,
}

impl PHallCoords {
    /// Builds the structure constants (exact Hall rewriting for a P. Hall basis, projection
    /// otherwise), projector, `M(h)` and `Q(h)` for `basis` (step = `basis.max_len()`).
    pub fn new(basis: &HallBasis) -> Result<PHallCoords, LieError> {
        let k = basis.max_len();
        let proj = HallProjector::new(basis, k)?;
        let sc = match basis.kind() {
            BasisKind::PHall => StructureConstants::by_rewriting(basis)?,
            _ => StructureConstants::from_projector(basis, &proj)?,
        };
        Self::with_constants(basis, proj, sc)
    }

    /// As [`new`](Self::new) with given structure constants and projector (e.g. from
    /// [`StructureConstants::by_rewriting`]).
    pub fn with_constants(
        basis: &HallBasis,
        proj: HallProjector,
        sc: StructureConstants,
    ) -> Result<PHallCoords, LieError> {
        let s = basis.len();
        if sc.len() != s || s > u16::MAX as usize {
            return Err(LieError::ShapeMismatch {
                what: format!("structure constants for {} elements", sc.len()),
                expected: format!("{s} elements (at most {})", u16::MAX),
            });
        }
        let alg = proj.algebra();
        let mut polys = Vec::with_capacity(s);
        for i in 0..s {
            let mut e = vec![0.0; s];
            e[i] = 1.0;
            polys.push(proj.tensor(&e)?);
        }
        // Columns of M: e^{−h_1 ad B_1} ··· e^{−h_{j−1} ad B_{j−1}} B_j.
        let mut mcols: Vec<Vec<Poly>> = Vec::with_capacity(s);
        for j in 0..s {
            let mut x: Vec<Poly> = vec![Poly::zero(); s];
            x[j] = Poly::constant(1.0);
            for i in (0..j).rev() {
                // x ← e^{−h_i ad B_i} x = Σ_n (−h_i)^n / n! ad_{B_i}^n x (finite: nilpotent).
                let mut term = match ad_step(&sc, i, &x, 1.0) {
                    Some(t) => t,
                    None => continue,
                };
                let mut n = 2.0;
                loop {
                    for (xa, ta) in x.iter_mut().zip(&term) {
                        if !ta.is_zero() {
                            xa.add_scaled(ta, 1.0);
                        }
                    }
                    match ad_step(&sc, i, &term, n) {
                        Some(t) => term = t,
                        None => break,
                    }
                    n += 1.0;
                }
            }
            mcols.push(x);
        }
        // Rows of M and N = M − I.
        let mut m_rows: Vec<Vec<(usize, Poly)>> = vec![Vec::new(); s];
        for (j, col) in mcols.iter().enumerate() {
            for (r, p) in col.iter().enumerate() {
                if !p.is_zero() {
                    m_rows[r].push((j, p.clone()));
                }
            }
        }
        // Q = M^{-1} by forward substitution: Q_r = e_r − Σ_{t<r} N_{rt} Q_t.
        let mut q: Vec<Vec<(usize, Poly)>> = Vec::with_capacity(s);
        for r in 0..s {
            let mut row: BTreeMap<usize, Poly> = BTreeMap::new();
            row.insert(r, Poly::constant(1.0));
            for (t, n_rt) in &m_rows[r] {
                if *t == r {
                    continue;
                }
                if *t > r {
                    return Err(LieError::Internal {
                        what: format!("M({r},{t}) above the diagonal"),
                    });
                }
                for (c, q_tc) in &q[*t] {
                    let prod: Poly = n_rt.mul(q_tc);
                    row.entry(*c).or_default().add_scaled(&prod, -1.0);
                }
            }
            q.push(row.into_iter().filter(|(_, p)| !p.is_zero()).collect());
        }
        let mut terms = Vec::new();
        let mut vars: Vec<u16> = Vec::new();
        for (r, row) in q.iter().enumerate() {
            for (c, p) in row {
                for (mono, coeff) in p.terms() {
                    let vstart = vars.len() as u32;
                    vars.extend_from_slice(mono);
                    terms.push(QTerm {
                        row: r as u32,
                        col: *c as u32,
                        coeff,
                        vstart,
                        vend: vars.len() as u32,
                    });
                }
            }
        }
        Ok(PHallCoords {
            basis: basis.clone(),
            sc,
            proj,
            alg,
            polys,
            q,
            m: m_rows,
            terms,
            vars,
        })
    }

    /// The basis.
    pub fn basis(&self) -> &HallBasis {
        &self.basis
    }

    /// The structure constants used.
    pub fn structure_constants(&self) -> &StructureConstants {
        &self.sc
    }

    /// The projector onto the basis.
    pub fn projector(&self) -> &HallProjector {
        &self.proj
    }

    /// The tensor algebra (degree = step).
    pub fn algebra(&self) -> TensorAlgebra {
        self.alg
    }

    /// Number of coordinates `s`.
    pub fn len(&self) -> usize {
        self.polys.len()
    }

    /// Always false.
    pub fn is_empty(&self) -> bool {
        self.polys.is_empty()
    }

    /// The symbolic entry `Q(h)[row][col]` (zero polynomial if absent).
    pub fn q_entry(&self, row: usize, col: usize) -> Poly {
        self.q
            .get(row)
            .and_then(|r| r.iter().find(|(c, _)| *c == col))
            .map(|(_, p)| p.clone())
            .unwrap_or_default()
    }

    /// The symbolic entry `M(h)[row][col]` of `M(h) ḣ = v` (`M = Q^{-1}`).
    pub fn m_entry(&self, row: usize, col: usize) -> Poly {
        self.m
            .get(row)
            .and_then(|r| r.iter().find(|(c, _)| *c == col))
            .map(|(_, p)| p.clone())
            .unwrap_or_default()
    }

    /// Row `r` of `ḣ = Q(h) v` as text, e.g. `ḣ4 = 0.5*h1^2*v2 + h1*v3 + v4`.
    pub fn q_row_string(&self, r: usize) -> String {
        let mut parts = Vec::new();
        if let Some(row) = self.q.get(r) {
            for (c, p) in row {
                let ps = p.to_string();
                if ps == "1" {
                    parts.push(format!("v{}", c + 1));
                } else if p.n_terms() == 1 {
                    parts.push(format!("{ps}*v{}", c + 1));
                } else {
                    parts.push(format!("({ps})*v{}", c + 1));
                }
            }
        }
        format!(
            "ḣ{} = {}",
            r + 1,
            if parts.is_empty() {
                "0".into()
            } else {
                parts.join(" + ")
            }
        )
    }

    /// Number of monomial terms in the compiled `Q(h)`.
    pub fn q_term_count(&self) -> usize {
        self.terms.len()
    }

    fn check(&self, what: &str, n: usize) -> Result<(), LieError> {
        if n != self.len() {
            return Err(LieError::LengthMismatch {
                what: what.to_string(),
                got: n,
                expected: self.len(),
            });
        }
        Ok(())
    }

    /// Writes `Q(h)` (Eq 3.7, `ḣ = Q(h) v`) row-major into `out` (`s × s`), without allocating.
    pub fn q_matrix(&self, h: &[f64], out: &mut [f64]) -> Result<(), LieError> {
        self.fill_q(h, out, "Q(h) output (row-major s×s)", |row, col, s| {
            row * s + col
        })
    }

    /// As [`q_matrix`](Self::q_matrix) but column-major (the storage order of nalgebra's
    /// `DMatrix`, so `pc.q_matrix_col_major(h, m.as_mut_slice())` fills an `s × s` `DMatrix`).
    pub fn q_matrix_col_major(&self, h: &[f64], out: &mut [f64]) -> Result<(), LieError> {
        self.fill_q(h, out, "Q(h) output (column-major s×s)", |row, col, s| {
            col * s + row
        })
    }

    /// Evaluate the compiled Q(h) terms into `out`, placing entry (row, col) at `index(row, col, s)`.
    fn fill_q(
        &self,
        h: &[f64],
        out: &mut [f64],
        what: &str,
        index: impl Fn(usize, usize, usize) -> usize,
    ) -> Result<(), LieError> {
        let s = self.len();
        self.check_finite("h", h)?;
        if out.len() != s * s {
            return Err(LieError::LengthMismatch {
                what: what.to_string(),
                got: out.len(),
                expected: s * s,
            });
        }
        out.iter_mut().for_each(|x| *x = 0.0);
        for t in &self.terms {
            let mut p = t.coeff;
            for &v in &self.vars[t.vstart as usize..t.vend as usize] {
                p *= h[v as usize];
            }
            out[index(t.row as usize, t.col as usize, s)] += p;
        }
        Ok(())
    }

    /// `hdot = Q(h) v` (Eq 3.7) without forming the matrix and without allocating.
    /// Error on wrong lengths or non-finite `h`, `v`.
    pub fn q_apply(&self, h: &[f64], v: &[f64], hdot: &mut [f64]) -> Result<(), LieError> {
        self.check_finite("h", h)?;
        self.check_finite("v", v)?;
        self.check("hdot", hdot.len())?;
        hdot.iter_mut().for_each(|x| *x = 0.0);
        for t in &self.terms {
            let vc = v[t.col as usize];
            if vc == 0.0 {
                continue;
            }
            let mut p = t.coeff * vc;
            for &var in &self.vars[t.vstart as usize..t.vend as usize] {
                p *= h[var as usize];
            }
            hdot[t.row as usize] += p;
        }
        Ok(())
    }

    fn check_finite(&self, what: &str, x: &[f64]) -> Result<(), LieError> {
        self.check(what, x.len())?;
        if x.iter().any(|v| !v.is_finite()) {
            return Err(LieError::NonFinite {
                what: what.to_string(),
            });
        }
        Ok(())
    }

    fn factor(&self, i: usize, c: f64) -> Result<Tensor, LieError> {
        self.polys[i].scale(c).exp()
    }

    /// `S = e^{h_s B_s} ··· e^{h_1 B_1}` (Eq 3.6) in the tensor algebra.
    pub fn group_from_backward(&self, h: &[f64]) -> Result<Tensor, LieError> {
        self.check_finite("backward coordinates h", h)?;
        let mut s = self.alg.one();
        for i in (0..self.len()).rev() {
            if h[i] != 0.0 {
                s = s.mul(&self.factor(i, h[i])?)?;
            }
        }
        Ok(s)
    }

    /// `S = e^{h̃_1 B_1} ··· e^{h̃_s B_s}` (Eq 3.8) in the tensor algebra.
    pub fn group_from_forward(&self, h: &[f64]) -> Result<Tensor, LieError> {
        self.check_finite("forward coordinates h̃", h)?;
        let mut s = self.alg.one();
        for i in 0..self.len() {
            if h[i] != 0.0 {
                s = s.mul(&self.factor(i, h[i])?)?;
            }
        }
        Ok(s)
    }

    /// `S = exp(Σ c_i B_i)` (coordinates of the first kind).
    pub fn group_from_first_kind(&self, c: &[f64]) -> Result<Tensor, LieError> {
        self.check_finite("first-kind coordinates", c)?;
        self.proj.tensor(c)?.exp()
    }

    /// First-kind coordinates of a group-like `S`: the basis coordinates of `log S`.
    pub fn first_kind_from_group(&self, s: &Tensor) -> Result<Vec<f64>, LieError> {
        self.proj.coords(&s.log()?)
    }

    /// Backward coordinates (Eq 3.6) of a group-like element `S` (error if `S` is not the
    /// exponential of a Lie element).
    pub fn backward_from_group(&self, s: &Tensor) -> Result<Vec<f64>, LieError> {
        let n = self.len();
        let mut h = vec![0.0; n];
        let mut t = s.clone();
        for l in 1..=self.basis.max_len().min(self.alg.degree()) {
            let range = self.basis.range_of_length(l);
            let y = t.log()?;
            self.proj.coords_of_degree(&y, l, &mut h[range.clone()])?;
            // Peel the length-l block off the right: T ← T · (e^{h_last B} ··· e^{h_first B})^{-1}.
            for i in range {
                if h[i] != 0.0 {
                    t = t.mul(&self.factor(i, -h[i])?)?;
                }
            }
        }
        // What is left must be 1.
        let r = t.max_abs_diff(&self.alg.one())?;
        if r > 1e-8 * (1.0 + s.norm_inf()) {
            return Err(LieError::NotLieElement {
                what: "tensor is not the exponential of a Lie element".to_string(),
                residual: r,
            });
        }
        Ok(h)
    }

    /// Forward coordinates (Eq 3.8) of a group-like element `S`.
    pub fn forward_from_group(&self, s: &Tensor) -> Result<Vec<f64>, LieError> {
        let n = self.len();
        let mut h = vec![0.0; n];
        let mut t = s.clone();
        for l in 1..=self.basis.max_len().min(self.alg.degree()) {
            let range = self.basis.range_of_length(l);
            let y = t.log()?;
            self.proj.coords_of_degree(&y, l, &mut h[range.clone()])?;
            // Peel off the left: T ← (e^{h_first B} ··· e^{h_last B})^{-1} · T.
            for i in range {
                if h[i] != 0.0 {
                    t = self.factor(i, -h[i])?.mul(&t)?;
                }
            }
        }
        let r = t.max_abs_diff(&self.alg.one())?;
        if r > 1e-8 * (1.0 + s.norm_inf()) {
            return Err(LieError::NotLieElement {
                what: "tensor is not the exponential of a Lie element".to_string(),
                residual: r,
            });
        }
        Ok(h)
    }

    /// Forward coordinates `h̃` with `e^{h̃_1 B_1}···e^{h̃_s B_s} = e^{h_s B_s}···e^{h_1 B_1}` (§3.3).
    pub fn forward_from_backward(&self, h: &[f64]) -> Result<Vec<f64>, LieError> {
        self.forward_from_group(&self.group_from_backward(h)?)
    }

    /// Backward coordinates `h` from forward coordinates `h̃` (inverse of
    /// [`forward_from_backward`](Self::forward_from_backward)).
    pub fn backward_from_forward(&self, h_fwd: &[f64]) -> Result<Vec<f64>, LieError> {
        self.backward_from_group(&self.group_from_forward(h_fwd)?)
    }

    /// First-kind coordinates from backward coordinates.
    pub fn first_kind_from_backward(&self, h: &[f64]) -> Result<Vec<f64>, LieError> {
        self.first_kind_from_group(&self.group_from_backward(h)?)
    }

    /// Backward coordinates from first-kind coordinates.
    pub fn backward_from_first_kind(&self, c: &[f64]) -> Result<Vec<f64>, LieError> {
        self.backward_from_group(&self.group_from_first_kind(c)?)
    }

    /// The exact solution `h(1)` of `ḣ = Q(h) v`, `h(0) = 0` for a constant input `v`
    /// (Eq 3.7 gives `S(1) = exp(Σ v_i B_i)`): `h = backward_from_first_kind(v)`.
    pub fn backward_from_constant_input(&self, v: &[f64]) -> Result<Vec<f64>, LieError> {
        self.backward_from_first_kind(v)
    }
}
