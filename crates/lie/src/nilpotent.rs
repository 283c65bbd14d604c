//! The free nilpotent Lie algebra of step `k` on `m` generators, in a Hall (or Lyndon) basis:
//! its structure constants `[B_i, B_j] = Σ_l c_{ij}^l B_l` (zero when `l(B_i) + l(B_j) > k`,
//! the nilpotency assumption of §3.3 / Def 3.2.9), and brackets of elements in coordinates.
//!
//! The constants are integers (the Hall polynomials form a ℤ-basis of the free Lie ring,
//! [Reu93] ch. 4) and are stored exactly as `i64`. Two independent constructions:
//! [`StructureConstants::new`] projects the tensor-algebra bracket onto the basis (any basis)
//! and rounds, checking that the projection was integral; [`StructureConstants::by_rewriting`]
//! uses the classical Hall rewriting with the Jacobi identity (P. Hall bases only), in exact
//! integer arithmetic. The tests check that they agree.

use std::collections::{BTreeMap, HashMap};

use crate::error::LieError;
use crate::hall::{BasisKind, Bracket, HallBasis};
use crate::tensor::{homogeneous_commutator, HallProjector};

/// A sparse integer combination of basis elements: `(index, coefficient)`, indices increasing.
pub type Combination = Vec<(usize, i64)>;

/// Structure constants of the free nilpotent Lie algebra in a given basis.
#[derive(Debug, Clone)]
pub struct StructureConstants {
    s: usize,
    max_len: usize,
    lengths: Vec<usize>,
    /// `table[i * s + j]` = `[B_i, B_j]` in the basis.
    table: Vec<Combination>,
}

impl StructureConstants {
    /// Structure constants of `basis` (step = `basis.max_len()`), by projecting the
    /// tensor-algebra brackets `P_i P_j − P_j P_i` onto the basis.
    pub fn new(basis: &HallBasis) -> Result<StructureConstants, LieError> {
        let proj = HallProjector::new(basis, basis.max_len())?;
        Self::from_projector(basis, &proj)
    }

    /// As [`new`](Self::new), reusing a projector built for `basis` at degree `basis.max_len()`.
    pub fn from_projector(
        basis: &HallBasis,
        proj: &HallProjector,
    ) -> Result<StructureConstants, LieError> {
        let s = basis.len();
        let k = basis.max_len();
        if proj.algebra().degree() != k || proj.algebra().letters() != basis.generators() {
            return Err(LieError::ShapeMismatch {
                what: format!(
                    "projector for m = {}, k = {}",
                    proj.algebra().letters(),
                    proj.algebra().degree()
                ),
                expected: format!("m = {}, k = {k}", basis.generators()),
            });
        }
        let lengths: Vec<usize> = basis.elements().iter().map(|e| e.length).collect();
        let mut table = vec![Vec::new(); s * s];
        let mut buf = Vec::new();
        for i in 0..s {
            for j in (i + 1)..s {
                let l = lengths[i] + lengths[j];
                if l > k {
                    continue;
                }
                let (pi, pj) = match (proj.polynomial(i), proj.polynomial(j)) {
                    (Some(a), Some(b)) => (a, b),
                    _ => {
                        return Err(LieError::Internal {
                            what: format!("no Hall polynomial for element {i} or {j}"),
                        })
                    }
                };
                let br = homogeneous_commutator(pi, pj);
                let range = basis.range_of_length(l);
                buf.clear();
                buf.resize(range.len(), 0.0);
                proj.coords_of_homogeneous(&br, l, &mut buf)?;
                let mut comb = Vec::new();
                for (r, &x) in buf.iter().enumerate() {
                    let n = x.round();
                    if (x - n).abs() > 1e-6 {
                        return Err(LieError::Internal {
                            what: format!(
                                "structure constant [{}, {}] has non-integral coefficient {x}",
                                basis.elements()[i].label,
                                basis.elements()[j].label
                            ),
                        });
                    }
                    if n != 0.0 {
                        comb.push((range.start + r, n as i64));
                    }
                }
                table[j * s + i] = comb.iter().map(|&(a, c)| (a, -c)).collect();
                table[i * s + j] = comb;
            }
        }
        Ok(StructureConstants {
            s,
            max_len: k,
            lengths,
            table,
        })
    }

    /// Structure constants of a P. Hall basis by the classical rewriting algorithm
    /// ([Reu93] ch. 4; M. Hall's collection): for `a < b` with `b = [x, y]`, `x > a`, use the
    /// Jacobi identity `[a,[x,y]] = [[a,x],y] + [x,[a,y]]` and recurse; exact integers.
    pub fn by_rewriting(basis: &HallBasis) -> Result<StructureConstants, LieError> {
        if basis.kind() != BasisKind::PHall {
            return Err(LieError::InvalidSize {
                what: "rewriting asked for a Lyndon basis".to_string(),
                expected: "a P. Hall basis (use StructureConstants::new for others)".to_string(),
            });
        }
        let s = basis.len();
        let el = basis.elements();
        let lengths: Vec<usize> = el.iter().map(|e| e.length).collect();
        let mut pair: HashMap<(usize, usize), usize> = HashMap::new();
        for (idx, e) in el.iter().enumerate() {
            if let (Some(a), Some(b)) = (e.left, e.right) {
                pair.insert((a, b), idx);
            }
        }
        let mut rw = Rewriter {
            k: basis.max_len(),
            lengths: &lengths,
            left: el.iter().map(|e| e.left).collect(),
            right: el.iter().map(|e| e.right).collect(),
            pair,
            memo: HashMap::new(),
        };
        let mut table = vec![Vec::new(); s * s];
        for i in 0..s {
            for j in 0..s {
                let c = rw.expand(i, j, 0)?;
                table[i * s + j] = c.into_iter().filter(|&(_, c)| c != 0).collect();
            }
        }
        Ok(StructureConstants {
            s,
            max_len: basis.max_len(),
            lengths,
            table,
        })
    }

    /// Number of basis elements `s`.
    pub fn len(&self) -> usize {
        self.s
    }

    /// Always false.
    pub fn is_empty(&self) -> bool {
        self.s == 0
    }

    /// The nilpotency step (largest nonzero bracket length).
    pub fn step(&self) -> usize {
        self.max_len
    }

    /// Length of basis element `i` (0 if out of range).
    pub fn length(&self, i: usize) -> usize {
        self.lengths.get(i).copied().unwrap_or(0)
    }

    /// `[B_i, B_j]` as an integer combination (empty if zero or out of range).
    pub fn bracket_of(&self, i: usize, j: usize) -> &[(usize, i64)] {
        if i >= self.s || j >= self.s {
            return &[];
        }
        &self.table[i * self.s + j]
    }

    fn check_len(&self, what: &str, n: usize) -> Result<(), LieError> {
        if n != self.s {
            return Err(LieError::LengthMismatch {
                what: what.to_string(),
                got: n,
                expected: self.s,
            });
        }
        Ok(())
    }

    /// Any bracket expression (not necessarily a basis element, e.g. `[g2,g1]` or
    /// `[[g1,g2],[g1,[g1,g2]]]`) expanded in the basis with integer coefficients; brackets
    /// longer than the step are 0. Error if it uses a generator beyond `m`.
    pub fn express(&self, tree: &Bracket) -> Result<Combination, LieError> {
        match tree {
            Bracket::Gen(i) => {
                let m = self.lengths.iter().take_while(|&&l| l == 1).count();
                if *i >= m {
                    return Err(LieError::ShapeMismatch {
                        what: format!("generator g{}", i + 1),
                        expected: format!("generators g1..g{m}"),
                    });
                }
                Ok(vec![(*i, 1)])
            }
            Bracket::Br(a, b) => {
                let ca = self.express(a)?;
                let cb = self.express(b)?;
                let mut acc: BTreeMap<usize, i64> = BTreeMap::new();
                for &(i, x) in &ca {
                    for &(j, y) in &cb {
                        for &(l, c) in self.bracket_of(i, j) {
                            *acc.entry(l).or_insert(0) += x * y * c;
                        }
                    }
                }
                Ok(acc.into_iter().filter(|&(_, c)| c != 0).collect())
            }
        }
    }

    /// `out = [x, y]` for Lie elements given by basis coordinates (no allocation).
    pub fn bracket(&self, x: &[f64], y: &[f64], out: &mut [f64]) -> Result<(), LieError> {
        self.check_len("x", x.len())?;
        self.check_len("y", y.len())?;
        self.check_len("out", out.len())?;
        out.iter_mut().for_each(|o| *o = 0.0);
        for (i, &xi) in x.iter().enumerate() {
            if xi == 0.0 {
                continue;
            }
            for (j, &yj) in y.iter().enumerate() {
                if yj == 0.0 {
                    continue;
                }
                for &(l, c) in &self.table[i * self.s + j] {
                    out[l] += xi * yj * c as f64;
                }
            }
        }
        Ok(())
    }

    /// `out = ad_{B_i} x = [B_i, x]` (no allocation).
    pub fn ad(&self, i: usize, x: &[f64], out: &mut [f64]) -> Result<(), LieError> {
        self.check_len("x", x.len())?;
        self.check_len("out", out.len())?;
        if i >= self.s {
            return Err(LieError::LengthMismatch {
                what: "basis index for ad".to_string(),
                got: i,
                expected: self.s,
            });
        }
        out.iter_mut().for_each(|o| *o = 0.0);
        for (j, &xj) in x.iter().enumerate() {
            if xj != 0.0 {
                for &(l, c) in &self.table[i * self.s + j] {
                    out[l] += xj * c as f64;
                }
            }
        }
        Ok(())
    }
}

struct Rewriter<'a> {
    k: usize,
    lengths: &'a [usize],
    left: Vec<Option<usize>>,
    right: Vec<Option<usize>>,
    pair: HashMap<(usize, usize), usize>,
    memo: HashMap<(usize, usize), Combination>,
}

impl Rewriter<'_> {
    fn expand(&mut self, a: usize, b: usize, depth: usize) -> Result<Combination, LieError> {
        if depth > 4096 {
            return Err(LieError::Internal {
                what: "Hall rewriting did not terminate".to_string(),
            });
        }
        if a == b || self.lengths[a] + self.lengths[b] > self.k {
            return Ok(Vec::new());
        }
        if let Some(c) = self.memo.get(&(a, b)) {
            return Ok(c.clone());
        }
        let result: Combination = if a > b {
            self.expand(b, a, depth + 1)?
                .into_iter()
                .map(|(i, c)| (i, -c))
                .collect()
        } else {
            match (self.left[b], self.right[b]) {
                (Some(x), Some(y)) if x > a => {
                    // [a,[x,y]] = [[a,x],y] + [x,[a,y]]
                    let mut acc: BTreeMap<usize, i64> = BTreeMap::new();
                    for (c, ca) in self.expand(a, x, depth + 1)? {
                        for (d, cd) in self.expand(c, y, depth + 1)? {
                            *acc.entry(d).or_insert(0) += ca * cd;
                        }
                    }
                    for (c, ca) in self.expand(a, y, depth + 1)? {
                        for (d, cd) in self.expand(x, c, depth + 1)? {
                            *acc.entry(d).or_insert(0) += ca * cd;
                        }
                    }
                    acc.into_iter().filter(|&(_, c)| c != 0).collect()
                }
                _ => match self.pair.get(&(a, b)) {
                    Some(&idx) => vec![(idx, 1)],
                    None => {
                        return Err(LieError::Internal {
                            what: format!("Hall pair ({a}, {b}) missing from the basis"),
                        })
                    }
                },
            }
        };
        self.memo.insert((a, b), result.clone());
        Ok(result)
    }
}
