//! The P. Hall basis (Def 3.2.7–3.2.8) and the Lyndon basis of the free Lie algebra on `m`
//! generators, up to a maximal bracket length `k` ([Reu93] ch. 4, [MLS94] ch. 7–8, [LS91]).
//!
//! # Conventions (read this before indexing into a basis)
//!
//! * **Generators** are 0-based in code (`Bracket::Gen(0)`) and 1-based in labels (`g1`).
//! * **Bracket**: `[A, B]` is the formal Lie bracket; in the tensor algebra it is
//!   `AB − BA` (§3.3, `b3 = [b1, b2] := b1 b2 − b2 b1`). For vector fields the crate's
//!   convention is Eq 3.3, `[f, g] = (∂g/∂x) f − (∂f/∂x) g`.
//! * **Length** (Def 3.2.8): `l(g_i) = 1`, `l([A, B]) = l(A) + l(B)`.
//! * **P. Hall basis order** ([`HallBasis::new`]), from the conditions after Def 3.2.8:
//!   1. `B_i = g_i` for `i = 1..m`, in natural order;
//!   2. shorter brackets come before longer ones;
//!   3. `[B_i, B_j]` is in the basis iff `B_i < B_j` (basis order) and either `B_j` is a
//!      generator or `B_j = [B_l, B_r]` with `B_l ≤ B_i`.
//!
//!   Within one length the elements are listed **left factor first**: ordered by the index of
//!   the left factor `B_i`, then by the index of the right factor `B_j`. For `m = 2` this gives
//!   the dissertation's order `g1, g2, [g1,g2], [g1,[g1,g2]], [g2,[g1,g2]],
//!   [g1,[g1,[g1,g2]]], [g2,[g1,[g1,g2]]], [g2,[g2,[g1,g2]]], …`. Every basis element
//!   `[B_i, B_j]` has its smaller factor on the **left**, so e.g. `[g2,[g1,g2]]` is in the basis
//!   and `[[g1,g2],g2]` (= its negative) is not.
//! * **Lyndon basis order** ([`HallBasis::lyndon`]): by length, then lexicographically by the
//!   Lyndon word (`g1 < g2 < …`); the element of the Lyndon word `w = uv` (standard
//!   factorisation, `v` the longest proper Lyndon suffix) is `[P_u, P_v]`. For `m = 2` it begins
//!   `g1, g2, [g1,g2], [g1,[g1,g2]], [[g1,g2],g2], …` — note the third-length element differs
//!   from the P. Hall basis by a sign.

use std::collections::HashMap;
use std::fmt;

use serde::{Deserialize, Serialize};

use crate::error::LieError;

/// The largest bracket length accepted (the basis grows like `m^k / k`).
pub const MAX_LENGTH: usize = 16;
/// The largest basis size accepted by the constructors (guards against runaway sizes).
pub const MAX_BASIS_SIZE: usize = 2_000_000;

/// A formal bracket expression in the generators `g1, …, gm` (0-based in code).
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Bracket {
    /// The generator `g_{i+1}` (0-based index `i`).
    Gen(usize),
    /// The bracket `[A, B]`.
    Br(Box<Bracket>, Box<Bracket>),
}

impl Bracket {
    /// The bracket `[a, b]`.
    pub fn br(a: Bracket, b: Bracket) -> Bracket {
        Bracket::Br(Box::new(a), Box::new(b))
    }

    /// Length of the bracket (Def 3.2.8): generators count 1, `l([A,B]) = l(A) + l(B)`.
    pub fn length(&self) -> usize {
        match self {
            Bracket::Gen(_) => 1,
            Bracket::Br(a, b) => a.length() + b.length(),
        }
    }

    /// The label, e.g. `[g1,[g1,g2]]` (generators 1-based, no spaces).
    pub fn label(&self) -> String {
        let mut s = String::new();
        self.write_label(&mut s);
        s
    }

    fn write_label(&self, s: &mut String) {
        match self {
            Bracket::Gen(i) => {
                s.push('g');
                s.push_str(&(i + 1).to_string());
            }
            Bracket::Br(a, b) => {
                s.push('[');
                a.write_label(s);
                s.push(',');
                b.write_label(s);
                s.push(']');
            }
        }
    }

    /// The largest generator index used (0-based).
    pub fn max_generator(&self) -> usize {
        match self {
            Bracket::Gen(i) => *i,
            Bracket::Br(a, b) => a.max_generator().max(b.max_generator()),
        }
    }

    /// The foliage: the generators read left to right (0-based letters).
    pub fn foliage(&self) -> Vec<usize> {
        let mut w = Vec::with_capacity(self.length());
        self.push_foliage(&mut w);
        w
    }

    fn push_foliage(&self, w: &mut Vec<usize>) {
        match self {
            Bracket::Gen(i) => w.push(*i),
            Bracket::Br(a, b) => {
                a.push_foliage(w);
                b.push_foliage(w);
            }
        }
    }

    /// Parses a label such as `[g1,[g1,g2]]` (spaces allowed). Generators are `g1, g2, …`.
    pub fn parse(text: &str) -> Result<Bracket, LieError> {
        let chars: Vec<char> = text.chars().filter(|c| !c.is_whitespace()).collect();
        let mut pos = 0;
        let b = parse_bracket(&chars, &mut pos, text)?;
        if pos != chars.len() {
            return Err(LieError::Parse {
                text: text.to_string(),
                reason: format!("unexpected trailing input at character {pos}"),
            });
        }
        Ok(b)
    }
}

fn parse_bracket(c: &[char], pos: &mut usize, text: &str) -> Result<Bracket, LieError> {
    let err = |reason: String| LieError::Parse {
        text: text.to_string(),
        reason,
    };
    match c.get(*pos) {
        Some('g') => {
            *pos += 1;
            let start = *pos;
            while c.get(*pos).is_some_and(|ch| ch.is_ascii_digit()) {
                *pos += 1;
            }
            let digits: String = c[start..*pos].iter().collect();
            let n: usize = digits
                .parse()
                .map_err(|_| err(format!("expected a generator number after 'g' at {start}")))?;
            if n == 0 {
                return Err(err("generators are numbered from g1".to_string()));
            }
            Ok(Bracket::Gen(n - 1))
        }
        Some('[') => {
            *pos += 1;
            let a = parse_bracket(c, pos, text)?;
            if c.get(*pos) != Some(&',') {
                return Err(err(format!("expected ',' at character {pos}")));
            }
            *pos += 1;
            let b = parse_bracket(c, pos, text)?;
            if c.get(*pos) != Some(&']') {
                return Err(err(format!("expected ']' at character {pos}")));
            }
            *pos += 1;
            Ok(Bracket::br(a, b))
        }
        _ => Err(err(format!("expected 'g<n>' or '[' at character {pos}"))),
    }
}

impl fmt::Display for Bracket {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.label())
    }
}

/// One element of a basis: its tree, length, factor indices and label.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct HallElement {
    /// The bracket tree.
    pub tree: Bracket,
    /// Its length (Def 3.2.8).
    pub length: usize,
    /// Index (into the basis) of the left factor; `None` for a generator.
    pub left: Option<usize>,
    /// Index (into the basis) of the right factor; `None` for a generator.
    pub right: Option<usize>,
    /// The label, e.g. `[g1,[g1,g2]]`.
    pub label: String,
}

/// Which construction produced a basis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum BasisKind {
    /// The P. Hall basis of Def 3.2.7 (the dissertation's, [MLS94] ch. 7–8).
    PHall,
    /// The Lyndon basis (standard bracketing of Lyndon words, [Reu93] ch. 5).
    Lyndon,
}

/// A basis of the free Lie algebra on `m` generators, truncated at length `max_len`.
///
/// Elements are ordered by length; see the module documentation for the order within a length.
#[derive(Debug, Clone)]
pub struct HallBasis {
    m: usize,
    max_len: usize,
    kind: BasisKind,
    elements: Vec<HallElement>,
    /// `starts[l]` = index of the first element of length `l` (`starts.len() == max_len + 2`).
    starts: Vec<usize>,
    index: HashMap<Bracket, usize>,
}

fn check_size(m: usize, max_len: usize) -> Result<(), LieError> {
    if m == 0 {
        return Err(LieError::InvalidSize {
            what: "number of generators m = 0".to_string(),
            expected: "m ≥ 1".to_string(),
        });
    }
    if max_len == 0 || max_len > MAX_LENGTH {
        return Err(LieError::InvalidSize {
            what: format!("maximal bracket length k = {max_len}"),
            expected: format!("1 ≤ k ≤ {MAX_LENGTH}"),
        });
    }
    let total: f64 = (1..=max_len).map(|l| witt_dimension_f64(m, l)).sum();
    if total > MAX_BASIS_SIZE as f64 {
        return Err(LieError::InvalidSize {
            what: format!("basis for m = {m}, k = {max_len} would have about {total:.0} elements"),
            expected: format!("at most {MAX_BASIS_SIZE} elements"),
        });
    }
    Ok(())
}

fn mobius(n: usize) -> i64 {
    let mut n = n;
    let mut result = 1;
    let mut p = 2;
    while p * p <= n {
        if n % p == 0 {
            n /= p;
            if n % p == 0 {
                return 0;
            }
            result = -result;
        }
        p += 1;
    }
    if n > 1 {
        result = -result;
    }
    result
}

fn witt_dimension_f64(m: usize, len: usize) -> f64 {
    let mut s = 0.0;
    for d in 1..=len {
        if len % d == 0 {
            s += mobius(d) as f64 * (m as f64).powi((len / d) as i32);
        }
    }
    s / len as f64
}

/// Witt's formula ([Reu93]): the dimension of the length-`len` part of the free Lie
/// algebra on `m` generators, `(1/len) Σ_{d | len} μ(d) m^{len/d}`. Returns `None` on overflow.
pub fn witt_dimension(m: usize, len: usize) -> Option<usize> {
    if len == 0 {
        return Some(0);
    }
    let m = i128::try_from(m).ok()?;
    let mut s: i128 = 0;
    for d in 1..=len {
        if len % d == 0 {
            let e = u32::try_from(len / d).ok()?;
            let p = m.checked_pow(e)?;
            s = s.checked_add(i128::from(mobius(d)).checked_mul(p)?)?;
        }
    }
    usize::try_from(s / len as i128).ok()
}

impl HallBasis {
    /// The P. Hall basis (Def 3.2.7–3.2.8) on `m` generators up to length `max_len`, in the
    /// order described in the module documentation.
    ///
    /// Errors: `m = 0`, `max_len = 0`, `max_len > MAX_LENGTH`, or a basis larger than
    /// `MAX_BASIS_SIZE`.
    pub fn new(m: usize, max_len: usize) -> Result<HallBasis, LieError> {
        check_size(m, max_len)?;
        let mut elements: Vec<HallElement> = (0..m)
            .map(|i| {
                let tree = Bracket::Gen(i);
                HallElement {
                    label: tree.label(),
                    tree,
                    length: 1,
                    left: None,
                    right: None,
                }
            })
            .collect();
        let mut starts = vec![0, 0, m];
        for len in 2..=max_len {
            let before = elements.len();
            // Condition 3 after Def 3.2.8, left factor first.
            for i in 0..before {
                let li = elements[i].length;
                if li >= len {
                    break;
                }
                for j in (i + 1)..before {
                    if li + elements[j].length != len {
                        continue;
                    }
                    let ok = match elements[j].left {
                        None => true,
                        Some(l) => l <= i,
                    };
                    if ok {
                        let tree = Bracket::br(elements[i].tree.clone(), elements[j].tree.clone());
                        elements.push(HallElement {
                            label: tree.label(),
                            tree,
                            length: len,
                            left: Some(i),
                            right: Some(j),
                        });
                    }
                }
            }
            starts.push(elements.len());
        }
        Ok(Self::finish(m, max_len, BasisKind::PHall, elements, starts))
    }

    /// The Lyndon basis on `m` generators up to length `max_len` (standard bracketing of the
    /// Lyndon words, [Reu93] ch. 5), ordered by length then lexicographically.
    pub fn lyndon(m: usize, max_len: usize) -> Result<HallBasis, LieError> {
        check_size(m, max_len)?;
        // Duval's algorithm: all Lyndon words of length ≤ max_len in lexicographic order.
        let mut words: Vec<Vec<usize>> = Vec::new();
        let mut w: Vec<usize> = vec![0];
        while !w.is_empty() {
            words.push(w.clone());
            let n = w.len();
            while w.len() < max_len {
                let c = w[w.len() - n];
                w.push(c);
            }
            while w.last().is_some_and(|&c| c == m - 1) {
                w.pop();
            }
            if let Some(last) = w.last_mut() {
                *last += 1;
            }
        }
        words.sort_by(|a, b| a.len().cmp(&b.len()).then_with(|| a.cmp(b)));
        let mut word_index: HashMap<Vec<usize>, usize> = HashMap::new();
        let mut elements: Vec<HallElement> = Vec::with_capacity(words.len());
        let mut starts = vec![0, 0];
        for len in 1..=max_len {
            for word in words.iter().filter(|w| w.len() == len) {
                let (tree, left, right) = if len == 1 {
                    (Bracket::Gen(word[0]), None, None)
                } else {
                    // Standard factorisation: right factor = longest proper Lyndon suffix.
                    let mut split = None;
                    for s in 1..len {
                        if word_index.contains_key(&word[s..]) {
                            split = Some(s);
                            break;
                        }
                    }
                    let s = split.ok_or_else(|| LieError::Internal {
                        what: format!("Lyndon word {word:?} has no standard factorisation"),
                    })?;
                    let (l, r) = match (word_index.get(&word[..s]), word_index.get(&word[s..])) {
                        (Some(&l), Some(&r)) => (l, r),
                        _ => {
                            return Err(LieError::Internal {
                                what: format!("Lyndon factors of {word:?} missing"),
                            })
                        }
                    };
                    let tree = Bracket::br(elements[l].tree.clone(), elements[r].tree.clone());
                    (tree, Some(l), Some(r))
                };
                word_index.insert(word.clone(), elements.len());
                elements.push(HallElement {
                    label: tree.label(),
                    tree,
                    length: len,
                    left,
                    right,
                });
            }
            starts.push(elements.len());
        }
        Ok(Self::finish(
            m,
            max_len,
            BasisKind::Lyndon,
            elements,
            starts,
        ))
    }

    fn finish(
        m: usize,
        max_len: usize,
        kind: BasisKind,
        elements: Vec<HallElement>,
        starts: Vec<usize>,
    ) -> HallBasis {
        let index = elements
            .iter()
            .enumerate()
            .map(|(i, e)| (e.tree.clone(), i))
            .collect();
        HallBasis {
            m,
            max_len,
            kind,
            elements,
            starts,
            index,
        }
    }

    /// Number of generators `m`.
    pub fn generators(&self) -> usize {
        self.m
    }

    /// The maximal bracket length `k`.
    pub fn max_len(&self) -> usize {
        self.max_len
    }

    /// Which construction built this basis.
    pub fn kind(&self) -> BasisKind {
        self.kind
    }

    /// Number of basis elements `s`.
    pub fn len(&self) -> usize {
        self.elements.len()
    }

    /// Always false (a basis has at least the `m ≥ 1` generators).
    pub fn is_empty(&self) -> bool {
        self.elements.is_empty()
    }

    /// The elements in basis order.
    pub fn elements(&self) -> &[HallElement] {
        &self.elements
    }

    /// The element at `i`, if any.
    pub fn get(&self, i: usize) -> Option<&HallElement> {
        self.elements.get(i)
    }

    /// The index range of the elements of length `len` (empty if `len` is 0 or > `max_len`).
    pub fn range_of_length(&self, len: usize) -> std::ops::Range<usize> {
        if len == 0 || len > self.max_len {
            return 0..0;
        }
        self.starts[len]..self.starts[len + 1]
    }

    /// The number of elements of each length `1..=max_len`.
    pub fn counts_by_length(&self) -> Vec<usize> {
        (1..=self.max_len)
            .map(|l| self.range_of_length(l).len())
            .collect()
    }

    /// The index of a bracket tree, if it is literally an element of this basis.
    pub fn index_of(&self, tree: &Bracket) -> Option<usize> {
        self.index.get(tree).copied()
    }

    /// The index of the element with this label (e.g. `"[g1,[g1,g2]]"`), if any.
    pub fn index_of_label(&self, label: &str) -> Option<usize> {
        Bracket::parse(label).ok().and_then(|b| self.index_of(&b))
    }

    /// The labels in basis order.
    pub fn labels(&self) -> Vec<String> {
        self.elements.iter().map(|e| e.label.clone()).collect()
    }
}
