//! Distributions spanned by vector fields (Def 3.2.11–3.2.14): rank at a point, the involutive
//! closure built from a P. Hall basis (§3.3 step 4), regularity sampled over a region, the
//! controllability verdict (rank condition, §3.3), and Pfaffian constraints ω_i(x)·ẋ = 0: the
//! integrability test (Eq 4.1, Frobenius) and the fields that annihilate them (§4.1.2).
//!
//! # Rank tolerance
//! Fields are compared by direction, not size: every nonzero vector is scaled to unit length
//! before the singular value decomposition, so a bracket that is large (1/cos²φ near φ = π/2)
//! or small does not distort the verdict. A vector whose norm is at most `rel_tol × (largest
//! norm in the set)` counts as zero, and a singular value counts when it exceeds
//! `rel_tol × max(n, k) × σ_max` of the scaled matrix. The default `rel_tol = 1e-9` sits far
//! above f64 round-off of exactly computed brackets (~1e-15) and far below any genuine
//! independence met in the built-in systems.

use std::sync::Arc;

use nalgebra::DMatrix;

use crate::error::LieError;
use crate::expr::{Expr, Func};
use crate::field::{Field, VectorField};
use crate::hall::{Bracket, HallBasis};
use crate::system::System;

/// Default relative rank tolerance (see the module documentation).
pub const DEFAULT_REL_TOL: f64 = 1e-9;

/// The rank of a set of vectors with the tolerance that decided it.
#[derive(Debug, Clone, PartialEq)]
pub struct RankReport {
    /// The numerical rank.
    pub rank: usize,
    /// Singular values of the matrix of unit-scaled vectors, descending.
    pub singular_values: Vec<f64>,
    /// The threshold a singular value had to exceed.
    pub threshold: f64,
    /// The norms of the vectors before scaling.
    pub norms: Vec<f64>,
}

/// The rank of `vectors` (each of length n) at relative tolerance `rel_tol`.
pub fn rank(vectors: &[Vec<f64>], rel_tol: f64) -> Result<RankReport, LieError> {
    let k = vectors.len();
    let n = vectors.first().map_or(0, Vec::len);
    if let Some(v) = vectors.iter().find(|v| v.len() != n) {
        return Err(LieError::Dimension {
            what: "rank of a set of vectors".into(),
            expected: n,
            found: v.len(),
        });
    }
    if vectors.iter().flatten().any(|x| !x.is_finite()) {
        return Err(LieError::Degenerate(
            "a field is not finite at this point (singular chart?)".into(),
        ));
    }
    if !(rel_tol.is_finite() && rel_tol > 0.0) {
        return Err(LieError::System(format!(
            "rank tolerance {rel_tol} (expected a positive number)"
        )));
    }
    let norms: Vec<f64> = vectors
        .iter()
        .map(|v| v.iter().map(|x| x * x).sum::<f64>().sqrt())
        .collect();
    if k == 0 || n == 0 {
        return Ok(RankReport {
            rank: 0,
            singular_values: Vec::new(),
            threshold: 0.0,
            norms,
        });
    }
    let max_norm = norms.iter().cloned().fold(0.0, f64::max);
    let mut m = DMatrix::<f64>::zeros(n, k);
    for (j, v) in vectors.iter().enumerate() {
        if norms[j] > rel_tol * max_norm && norms[j] > 0.0 {
            for i in 0..n {
                m[(i, j)] = v[i] / norms[j];
            }
        }
    }
    let mut sv: Vec<f64> = m.singular_values().iter().copied().collect();
    sv.sort_by(|a, b| b.total_cmp(a));
    let smax = sv.first().copied().unwrap_or(0.0);
    let threshold = rel_tol * (n.max(k) as f64) * smax;
    let rank = sv.iter().filter(|s| **s > threshold && **s > 0.0).count();
    Ok(RankReport {
        rank,
        singular_values: sv,
        threshold,
        norms,
    })
}

/// Evaluate fields at `x`.
pub fn values_at(fields: &[&dyn VectorField], x: &[f64]) -> Result<Vec<Vec<f64>>, LieError> {
    fields
        .iter()
        .map(|f| {
            let mut out = vec![0.0; f.dim()];
            f.eval(x, &mut out)?;
            Ok(out)
        })
        .collect()
}

/// The involutive closure of a system at a point (§3.3 steps 3–4): the P. Hall basis up to a
/// depth, evaluated at the point, kept in basis order (lower-order brackets first) when
/// independent of those already kept.
#[derive(Debug, Clone)]
pub struct Closure {
    /// The Hall basis used.
    pub basis: HallBasis,
    /// The value of every basis element at the point (basis order).
    pub values: Vec<Vec<f64>>,
    /// Indices (into the basis) of the kept elements.
    pub kept: Vec<usize>,
    /// Indices of the elements dropped as dependent on earlier ones.
    pub dropped: Vec<usize>,
    /// Rank of the kept set (= its size).
    pub rank: usize,
    /// State dimension.
    pub dim: usize,
    /// The point.
    pub at: Vec<f64>,
}

impl Closure {
    /// Whether the rank condition holds: the closure spans the tangent space (§3.3: then the
    /// system is small-time locally controllable at the point).
    pub fn controllable(&self) -> bool {
        self.rank == self.dim
    }

    /// Labels of the kept elements (`g1`, `[g1,g2]`, …).
    pub fn kept_labels(&self) -> Vec<String> {
        self.kept
            .iter()
            .filter_map(|&i| self.basis.get(i).map(|e| e.label.clone()))
            .collect()
    }

    /// Bracket trees of the kept elements.
    pub fn kept_brackets(&self) -> Vec<Bracket> {
        self.kept
            .iter()
            .filter_map(|&i| self.basis.get(i).map(|e| e.tree.clone()))
            .collect()
    }
}

/// The involutive closure of `sys` at `at` from its P. Hall basis up to length `depth`
/// (§3.3 step 4; the car of §4.1.4 keeps g1, g2, g3, g4 and drops g5).
pub fn involutive_closure(
    sys: &System,
    depth: usize,
    at: &[f64],
    rel_tol: f64,
) -> Result<Closure, LieError> {
    let n = sys.dim();
    if at.len() != n {
        return Err(LieError::Dimension {
            what: format!("evaluation point for system {}", sys.name()),
            expected: n,
            found: at.len(),
        });
    }
    let basis = HallBasis::new(sys.num_fields(), depth)?;
    let mut values = Vec::with_capacity(basis.len());
    let mut kept: Vec<usize> = Vec::new();
    let mut kept_vals: Vec<Vec<f64>> = Vec::new();
    let mut dropped = Vec::new();
    let mut scratch = Vec::new();
    for (idx, e) in basis.elements().iter().enumerate() {
        let f = sys.bracket_field(&e.tree)?;
        let mut v = vec![0.0; n];
        if f.eval_with(at, &mut v, &mut scratch).is_err() || v.iter().any(|x| !x.is_finite()) {
            return Err(LieError::Degenerate(format!(
                "{} is not finite at {:?} (the chart is singular there)",
                e.label, at
            )));
        }
        if kept.len() < n {
            kept_vals.push(v.clone());
            let r = rank(&kept_vals, rel_tol)?.rank;
            if r > kept.len() {
                kept.push(idx);
            } else {
                kept_vals.pop();
                dropped.push(idx);
            }
        } else {
            dropped.push(idx);
        }
        values.push(v);
    }
    Ok(Closure {
        basis,
        values,
        rank: kept.len(),
        kept,
        dropped,
        dim: n,
        at: at.to_vec(),
    })
}

/// The controllability verdict at a point: the rank condition on the closure up to `depth`.
pub fn is_controllable_at(sys: &System, depth: usize, at: &[f64]) -> Result<bool, LieError> {
    Ok(involutive_closure(sys, depth, at, DEFAULT_REL_TOL)?.controllable())
}

/// A small deterministic generator (SplitMix64) for sampling regions.
#[derive(Debug, Clone)]
pub struct Sampler(u64);

impl Sampler {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Sampler {
        Sampler(seed)
    }
    /// Uniform in [0, 1).
    pub fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
    /// A point uniform in the box `region` (one (lo, hi) per coordinate).
    pub fn point(&mut self, region: &[(f64, f64)]) -> Vec<f64> {
        region
            .iter()
            .map(|(lo, hi)| lo + (hi - lo) * self.next_f64())
            .collect()
    }
}

/// Regularity of a set of fields over a region (Def 3.2.14), by sampling.
#[derive(Debug, Clone, PartialEq)]
pub struct Regularity {
    /// Smallest rank seen.
    pub min_rank: usize,
    /// Largest rank seen.
    pub max_rank: usize,
    /// A point where the smallest rank was seen.
    pub min_at: Vec<f64>,
    /// Points sampled with finite field values.
    pub samples: usize,
    /// Points skipped because a field was not finite there.
    pub singular: usize,
}

impl Regularity {
    /// Whether the rank was the same at every sampled point.
    pub fn regular(&self) -> bool {
        self.samples > 0 && self.min_rank == self.max_rank
    }
}

/// Sample the rank of `brackets` of `sys` at `samples` points uniform in `region`.
pub fn regularity(
    sys: &System,
    brackets: &[Bracket],
    region: &[(f64, f64)],
    samples: usize,
    seed: u64,
) -> Result<Regularity, LieError> {
    if region.len() != sys.dim() {
        return Err(LieError::Dimension {
            what: "sampling region (one (lo, hi) per state variable)".into(),
            expected: sys.dim(),
            found: region.len(),
        });
    }
    if region
        .iter()
        .any(|(a, b)| !a.is_finite() || !b.is_finite() || a > b)
    {
        return Err(LieError::System(
            "sampling region: each interval must be finite with lo <= hi".into(),
        ));
    }
    let fields: Vec<Arc<Field>> = brackets
        .iter()
        .map(|b| sys.bracket_field(b))
        .collect::<Result<_, _>>()?;
    let mut rng = Sampler::new(seed);
    let mut out = Regularity {
        min_rank: usize::MAX,
        max_rank: 0,
        min_at: Vec::new(),
        samples: 0,
        singular: 0,
    };
    let mut scratch = Vec::new();
    for _ in 0..samples {
        let x = rng.point(region);
        let mut vals = Vec::with_capacity(fields.len());
        let mut ok = true;
        for f in &fields {
            let mut v = vec![0.0; sys.dim()];
            ok &= f.eval_with(&x, &mut v, &mut scratch).is_ok();
            vals.push(v);
        }
        if !ok || vals.iter().flatten().any(|v| !v.is_finite()) {
            out.singular += 1;
            continue;
        }
        let r = rank(&vals, DEFAULT_REL_TOL)?.rank;
        out.samples += 1;
        if r < out.min_rank {
            out.min_rank = r;
            out.min_at = x.clone();
        }
        out.max_rank = out.max_rank.max(r);
    }
    if out.samples == 0 {
        out.min_rank = 0;
    }
    Ok(out)
}

// ---------------------------------------------------------------------------------------------
// Pfaffian constraints

/// Expand `sin(a + b)`, `cos(a + b)` into products (for simplifying constraint algebra).
pub fn expand_trig(e: &Expr) -> Expr {
    match e {
        Expr::Num(_) | Expr::Var(_) | Expr::Par(_) => e.clone(),
        Expr::Add(ts) => Expr::sum(ts.iter().map(expand_trig).collect()),
        Expr::Mul(fs) => Expr::product(fs.iter().map(expand_trig).collect()),
        Expr::Pow(b, n) => expand_trig(b).powi(*n),
        Expr::Fun(f, a) => {
            let a = expand_trig(a);
            match (f, &a) {
                (Func::Sin | Func::Cos, Expr::Add(ts)) if ts.len() >= 2 => {
                    let first = ts[0].clone();
                    let rest = Expr::sum(ts[1..].to_vec());
                    let (sa, ca) = (first.clone().sin(), first.cos());
                    let (sb, cb) = (expand_trig(&rest.clone().sin()), expand_trig(&rest.cos()));
                    if *f == Func::Sin {
                        sa * cb.clone() + ca * sb
                    } else {
                        ca * cb - sa * sb
                    }
                }
                _ => Expr::func(*f, a),
            }
        }
    }
}

/// Pfaffian constraints ω_i(x)·ẋ = 0 on R^n (§4.1.2): each row is one 1-form's coefficients.
#[derive(Debug, Clone)]
pub struct Pfaffian {
    state: Vec<String>,
    param_names: Vec<String>,
    param_values: Vec<f64>,
    forms: Vec<Vec<Expr>>,
}

/// Outcome of an integrability test.
#[derive(Debug, Clone, PartialEq)]
pub struct Integrability {
    /// Whether the constraints are integrable (holonomic).
    pub integrable: bool,
    /// The conditions that did not vanish: a description and the simplified expression.
    pub witnesses: Vec<(String, Expr)>,
}

impl Pfaffian {
    /// Constraints from expression strings in the named state variables and parameters.
    pub fn parse(
        state: &[&str],
        params: &[(&str, f64)],
        forms: &[&[&str]],
    ) -> Result<Pfaffian, LieError> {
        let state: Vec<String> = state.iter().map(|s| s.to_string()).collect();
        let param_names: Vec<String> = params.iter().map(|p| p.0.to_string()).collect();
        let param_values: Vec<f64> = params.iter().map(|p| p.1).collect();
        let n = state.len();
        let mut rows = Vec::with_capacity(forms.len());
        for (i, row) in forms.iter().enumerate() {
            if row.len() != n {
                return Err(LieError::SystemParse {
                    location: format!("constraint ω{}", i + 1),
                    message: format!("{} coefficients, expected {n}", row.len()),
                });
            }
            let mut r = Vec::with_capacity(n);
            for (j, s) in row.iter().enumerate() {
                let e = crate::expr::parse(s, &state, &param_names).map_err(|e| {
                    LieError::SystemParse {
                        location: format!("constraint ω{}, coefficient {} '{s}'", i + 1, j + 1),
                        message: e.to_string(),
                    }
                })?;
                r.push(e);
            }
            rows.push(r);
        }
        Ok(Pfaffian {
            state,
            param_names,
            param_values,
            forms: rows,
        })
    }

    /// The forms' coefficient expressions.
    pub fn forms(&self) -> &[Vec<Expr>] {
        &self.forms
    }

    /// State names.
    pub fn state(&self) -> &[String] {
        &self.state
    }

    /// Parameter names.
    pub fn param_names(&self) -> &[String] {
        &self.param_names
    }

    /// Eq 4.1 for form `k` and the triple (ν, μ, λ) = (a, b, c):
    /// X_ν(∂X_μ/∂x_λ − ∂X_λ/∂x_μ) + X_μ(∂X_λ/∂x_ν − ∂X_ν/∂x_λ) + X_λ(∂X_ν/∂x_μ − ∂X_μ/∂x_ν).
    pub fn eq_4_1(&self, k: usize, a: usize, b: usize, c: usize) -> Option<Expr> {
        let x = self.forms.get(k)?;
        let n = x.len();
        if a >= n || b >= n || c >= n {
            return None;
        }
        let (nu, mu, la) = (a, b, c);
        let d = |i: usize, j: usize| x[i].diff(j);
        let e = x[nu].clone() * (d(mu, la) - d(la, mu))
            + x[mu].clone() * (d(la, nu) - d(nu, la))
            + x[la].clone() * (d(nu, mu) - d(mu, nu));
        Some(expand_trig(&e))
    }

    /// The integrability test of Eq 4.1 for each single form: all ½(n−1)(n−2)… conditions over
    /// triples a < b < c must vanish identically. A condition the simplifier cannot reduce to
    /// 0 is checked numerically at `samples` points in `region` (a box per coordinate).
    pub fn integrable_each(
        &self,
        region: &[(f64, f64)],
        samples: usize,
    ) -> Result<Vec<Integrability>, LieError> {
        let n = self.state.len();
        let mut out = Vec::with_capacity(self.forms.len());
        for k in 0..self.forms.len() {
            let mut witnesses = Vec::new();
            for a in 0..n {
                for b in a + 1..n {
                    for c in b + 1..n {
                        let Some(e) = self.eq_4_1(k, a, b, c) else {
                            continue;
                        };
                        if !self.vanishes(&e, region, samples)? {
                            witnesses.push((
                                format!(
                                    "ω{} over ({}, {}, {})",
                                    k + 1,
                                    self.state[a],
                                    self.state[b],
                                    self.state[c]
                                ),
                                e,
                            ));
                        }
                    }
                }
            }
            out.push(Integrability {
                integrable: witnesses.is_empty(),
                witnesses,
            });
        }
        Ok(out)
    }

    fn vanishes(&self, e: &Expr, region: &[(f64, f64)], samples: usize) -> Result<bool, LieError> {
        if e.is_zero() {
            return Ok(true);
        }
        if region.len() != self.state.len() {
            return Err(LieError::Dimension {
                what: "sampling region".into(),
                expected: self.state.len(),
                found: region.len(),
            });
        }
        let mut rng = Sampler::new(0x5eed);
        let scale = 1.0
            + self
                .param_values
                .iter()
                .map(|v| v.abs())
                .fold(0.0, f64::max);
        for _ in 0..samples {
            let x = rng.point(region);
            let v = e.eval(&x, &self.param_values);
            if v.is_finite() && v.abs() > 1e-9 * scale {
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// Fields spanning the null space of the constraints (§4.1.2, "vector fields which
    /// annihilate the constraints"): pivot variables are chosen where the constraint matrix is
    /// best conditioned at `at`; each free variable x_j gives the field with ẋ_j = 1 and the pivot
    /// velocities solved by Cramer's rule. Valid where the pivot minor does not vanish.
    pub fn annihilators(&self, at: &[f64]) -> Result<Vec<Field>, LieError> {
        let n = self.state.len();
        let k = self.forms.len();
        if at.len() != n {
            return Err(LieError::Dimension {
                what: "point for choosing pivots".into(),
                expected: n,
                found: at.len(),
            });
        }
        // numeric pivoting at `at`
        let mut m: Vec<Vec<f64>> = self
            .forms
            .iter()
            .map(|r| r.iter().map(|e| e.eval(at, &self.param_values)).collect())
            .collect();
        let mut pivots = Vec::with_capacity(k);
        for row in 0..k {
            let mut best = (0.0, n);
            for (j, v) in m[row].iter().enumerate() {
                if !pivots.contains(&j) && v.abs() > best.0 {
                    best = (v.abs(), j);
                }
            }
            if best.1 == n || best.0 < 1e-12 {
                return Err(LieError::Degenerate(format!(
                    "the constraints are dependent at {at:?} (row {} has no pivot)",
                    row + 1
                )));
            }
            let p = best.1;
            pivots.push(p);
            let pr = m[row].clone();
            for r2 in m.iter_mut().skip(row + 1) {
                let f = r2[p] / pr[p];
                for j in 0..n {
                    r2[j] -= f * pr[j];
                }
            }
        }
        let a: Vec<Vec<Expr>> = self
            .forms
            .iter()
            .map(|r| pivots.iter().map(|&p| r[p].clone()).collect())
            .collect();
        let det_a = expand_trig(&det(&a));
        if det_a.is_zero() {
            return Err(LieError::Degenerate(
                "the pivot minor of the constraints is identically zero".into(),
            ));
        }
        let mut fields = Vec::new();
        for j in (0..n).filter(|j| !pivots.contains(j)) {
            let mut comps = vec![Expr::zero(); n];
            comps[j] = Expr::one();
            for (pi, &p) in pivots.iter().enumerate() {
                let mut ai = a.clone();
                for (r, row) in ai.iter_mut().enumerate() {
                    row[pi] = -self.forms[r][j].clone();
                }
                let num = expand_trig(&det(&ai));
                comps[p] = num / det_a.clone();
            }
            fields.push(Field::new(comps, self.param_values.clone()));
        }
        Ok(fields)
    }

    /// The driftless system whose fields are [`Pfaffian::annihilators`] at `at` (§3.3 steps
    /// 1–2: from the velocity constraints to the control fields).
    pub fn to_system(&self, name: &str, at: &[f64]) -> Result<System, LieError> {
        let fields = self.annihilators(at)?;
        let params: Vec<(String, f64)> = self
            .param_names
            .iter()
            .cloned()
            .zip(self.param_values.iter().copied())
            .collect();
        System::from_fields(
            name,
            &self.state,
            &params,
            fields.iter().map(|f| f.components().to_vec()).collect(),
        )
    }

    /// The Frobenius test for the whole system: the distribution annihilated by the forms is
    /// involutive iff every ω_i·[X_a, X_b] vanishes for its annihilating fields X (checked
    /// symbolically, then numerically at `samples` points in `region`).
    pub fn frobenius(
        &self,
        at: &[f64],
        region: &[(f64, f64)],
        samples: usize,
    ) -> Result<Integrability, LieError> {
        let xs = self.annihilators(at)?;
        let mut witnesses = Vec::new();
        for a in 0..xs.len() {
            for b in a + 1..xs.len() {
                let br = xs[a].bracket(&xs[b])?;
                for (i, w) in self.forms.iter().enumerate() {
                    let e = expand_trig(&Expr::sum(
                        w.iter()
                            .zip(br.components())
                            .map(|(wi, ci)| wi.clone() * ci.clone())
                            .collect(),
                    ));
                    if !self.vanishes(&e, region, samples)? {
                        witnesses.push((format!("ω{}·[X{}, X{}]", i + 1, a + 1, b + 1), e));
                    }
                }
            }
        }
        Ok(Integrability {
            integrable: witnesses.is_empty(),
            witnesses,
        })
    }

    /// `ω_i · g` for a field `g` (simplified), e.g. to check Appendix B.1.
    pub fn contract(&self, i: usize, g: &Field) -> Option<Expr> {
        let w = self.forms.get(i)?;
        if w.len() != g.components().len() {
            return None;
        }
        Some(expand_trig(&Expr::sum(
            w.iter()
                .zip(g.components())
                .map(|(a, b)| a.clone() * b.clone())
                .collect(),
        )))
    }
}

/// Symbolic determinant by cofactor expansion (small matrices).
fn det(a: &[Vec<Expr>]) -> Expr {
    let k = a.len();
    match k {
        0 => Expr::one(),
        1 => a[0][0].clone(),
        2 => a[0][0].clone() * a[1][1].clone() - a[0][1].clone() * a[1][0].clone(),
        _ => {
            let mut terms = Vec::with_capacity(k);
            for c in 0..k {
                if a[0][c].is_zero() {
                    continue;
                }
                let minor: Vec<Vec<Expr>> = a[1..]
                    .iter()
                    .map(|row| {
                        row.iter()
                            .enumerate()
                            .filter(|(j, _)| *j != c)
                            .map(|(_, e)| e.clone())
                            .collect()
                    })
                    .collect();
                let t = a[0][c].clone() * det(&minor);
                terms.push(if c % 2 == 0 { t } else { -t });
            }
            Expr::sum(terms)
        }
    }
}

/// The symbolic determinant of a square matrix of expressions (cofactor expansion).
pub fn determinant(a: &[Vec<Expr>]) -> Result<Expr, LieError> {
    if a.iter().any(|r| r.len() != a.len()) {
        return Err(LieError::Dimension {
            what: "determinant of a non-square matrix".into(),
            expected: a.len(),
            found: a.iter().map(Vec::len).find(|l| *l != a.len()).unwrap_or(0),
        });
    }
    Ok(det(a))
}
