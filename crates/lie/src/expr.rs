//! A small computer algebra system for the components of vector fields: expressions in the state
//! variables and parameters built from constants, `+ − × ÷`, integer powers and
//! `sin cos tan exp ln sqrt`; exact symbolic derivatives; simplification to a canonical
//! sum-of-products form; readable printing; a parser; and a compiler to a flat, allocation-free
//! evaluator ([`Tape`]).
//!
//! Canonical form (kept by every constructor, so structurally equal means equal):
//! - a sum is flat, its terms sorted, like terms collected (`2·x + 3·x = 5·x`), at most one
//!   constant, and `x + 0 = x`;
//! - a product is flat, its factors sorted, like bases collected into integer powers
//!   (`x·x⁻¹ = 1`, `cos φ · cos φ = cos²φ`), at most one leading numeric coefficient
//!   (`x·0 = 0`, `x·1 = x`), and products are expanded over sums with positive powers;
//! - `tan u`, `sec u` are stored as `sin u · cos⁻¹ u` and `cos⁻¹ u` (printing folds them back), so
//!   that derivatives of `tan` collect with derivatives of `sin`/`cos`;
//! - `sin² u + cos² u` with equal cofactors is replaced by the cofactor.
//!
//! This is the machinery behind exact Lie brackets (Eq 3.3): no finite differences anywhere.

use std::cmp::Ordering;
use std::collections::HashMap;
use std::fmt;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// An elementary function of one argument.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Func {
    /// sine
    Sin,
    /// cosine
    Cos,
    /// exponential
    Exp,
    /// natural logarithm
    Ln,
    /// square root
    Sqrt,
}

impl Func {
    fn name(self) -> &'static str {
        match self {
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Exp => "exp",
            Func::Ln => "ln",
            Func::Sqrt => "sqrt",
        }
    }

    fn apply(self, x: f64) -> f64 {
        match self {
            Func::Sin => x.sin(),
            Func::Cos => x.cos(),
            Func::Exp => x.exp(),
            Func::Ln => x.ln(),
            Func::Sqrt => x.sqrt(),
        }
    }
}

/// A symbolic expression in canonical form. Build it with the constructors
/// ([`Expr::num`], [`Expr::var`], [`Expr::par`], [`Expr::sum`], [`Expr::product`],
/// [`Expr::powi`], [`Expr::func`], the operators) or with [`parse`]; never construct the
/// variants directly if you need the canonical form.
#[derive(Debug, Clone)]
pub enum Expr {
    /// A numeric constant.
    Num(f64),
    /// State variable `x_i` (0-based).
    Var(usize),
    /// Parameter `p_i` (0-based): a constant for differentiation, named for printing, given a
    /// value when compiled.
    Par(usize),
    /// A sum of at least two terms.
    Add(Vec<Expr>),
    /// A product of at least two factors; a numeric coefficient, if any, comes first.
    Mul(Vec<Expr>),
    /// An integer power (exponent ∉ {0, 1}) of a base that is not a number, product or power.
    Pow(Box<Expr>, i32),
    /// An elementary function applied to an argument.
    Fun(Func, Box<Expr>),
}

fn rank(e: &Expr) -> u8 {
    match e {
        Expr::Num(_) => 0,
        Expr::Par(_) => 1,
        Expr::Var(_) => 2,
        Expr::Fun(..) => 3,
        Expr::Pow(..) => 4,
        Expr::Mul(_) => 5,
        Expr::Add(_) => 6,
    }
}

fn cmp_slices(a: &[Expr], b: &[Expr]) -> Ordering {
    for (x, y) in a.iter().zip(b) {
        let c = x.cmp(y);
        if c != Ordering::Equal {
            return c;
        }
    }
    a.len().cmp(&b.len())
}

impl Ord for Expr {
    fn cmp(&self, other: &Self) -> Ordering {
        use Expr::*;
        match (self, other) {
            (Num(a), Num(b)) => a.total_cmp(b),
            (Var(a), Var(b)) | (Par(a), Par(b)) => a.cmp(b),
            (Add(a), Add(b)) | (Mul(a), Mul(b)) => cmp_slices(a, b),
            (Pow(a, n), Pow(b, m)) => a.cmp(b).then(n.cmp(m)),
            (Fun(f, a), Fun(g, b)) => f.cmp(g).then_with(|| a.cmp(b)),
            _ => rank(self).cmp(&rank(other)),
        }
    }
}
impl PartialOrd for Expr {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl PartialEq for Expr {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Expr {}

/// Split a term into its numeric coefficient and the rest (`3·x·y → (3, x·y)`).
fn split_coeff(e: Expr) -> (f64, Expr) {
    match e {
        Expr::Num(c) => (c, Expr::Num(1.0)),
        Expr::Mul(mut fs) => {
            if let Some(Expr::Num(c)) = fs.first() {
                let c = *c;
                fs.remove(0);
                if fs.len() == 1 {
                    (c, fs.pop().unwrap_or(Expr::Num(1.0)))
                } else {
                    (c, Expr::Mul(fs))
                }
            } else {
                (1.0, Expr::Mul(fs))
            }
        }
        other => (1.0, other),
    }
}

/// Split a factor into base and exponent (`x³ → (x, 3)`).
fn split_pow(e: Expr) -> (Expr, i32) {
    match e {
        Expr::Pow(b, n) => (*b, n),
        other => (other, 1),
    }
}

fn factors_of(e: &Expr) -> Vec<Expr> {
    match e {
        Expr::Mul(fs) => fs.clone(),
        Expr::Num(c) if *c == 1.0 => Vec::new(),
        other => vec![other.clone()],
    }
}

impl Expr {
    /// The constant `c`.
    pub fn num(c: f64) -> Expr {
        Expr::Num(c)
    }
    /// The zero constant.
    pub fn zero() -> Expr {
        Expr::Num(0.0)
    }
    /// The unit constant.
    pub fn one() -> Expr {
        Expr::Num(1.0)
    }
    /// State variable `i` (0-based).
    pub fn var(i: usize) -> Expr {
        Expr::Var(i)
    }
    /// Parameter `i` (0-based).
    pub fn par(i: usize) -> Expr {
        Expr::Par(i)
    }

    /// Whether this is the constant 0.
    pub fn is_zero(&self) -> bool {
        matches!(self, Expr::Num(c) if *c == 0.0)
    }

    /// The numeric value if this is a constant.
    pub fn as_num(&self) -> Option<f64> {
        match self {
            Expr::Num(c) => Some(*c),
            _ => None,
        }
    }

    /// A simplified sum of `terms`.
    pub fn sum(terms: Vec<Expr>) -> Expr {
        let mut flat = Vec::with_capacity(terms.len());
        let mut constant = 0.0;
        let mut constant_abs = 0.0;
        let mut stack = terms;
        while let Some(t) = stack.pop() {
            match t {
                Expr::Add(ts) => stack.extend(ts),
                Expr::Num(c) => {
                    constant += c;
                    constant_abs += c.abs();
                }
                other => flat.push(split_coeff(other)),
            }
        }
        // Cancellation of floating-point coefficients: a sum that is zero up to the round-off
        // of adding its parts (a few ulps of their magnitudes) is zero.
        let negligible = |c: f64, abs: f64| c == 0.0 || c.abs() <= 8.0 * f64::EPSILON * abs;
        if negligible(constant, constant_abs) {
            constant = 0.0;
        }
        flat.sort_by(|a, b| a.1.cmp(&b.1));
        let mut collected: Vec<(f64, Expr, f64)> = Vec::with_capacity(flat.len());
        for (c, r) in flat {
            match collected.last_mut() {
                Some((c0, r0, a0)) if *r0 == r => {
                    *c0 += c;
                    *a0 += c.abs();
                }
                _ => collected.push((c, r, c.abs())),
            }
        }
        collected.retain(|(c, _, a)| !negligible(*c, *a));
        let mut collected: Vec<(f64, Expr)> =
            collected.into_iter().map(|(c, r, _)| (c, r)).collect();
        pythagoras(&mut collected, &mut constant);
        let mut out: Vec<Expr> = Vec::with_capacity(collected.len() + 1);
        if constant != 0.0 {
            out.push(Expr::Num(constant));
        }
        for (c, r) in collected {
            out.push(Expr::scale(c, r));
        }
        match out.len() {
            0 => Expr::Num(0.0),
            1 => out.pop().unwrap_or(Expr::Num(0.0)),
            _ => {
                out.sort();
                Expr::Add(out)
            }
        }
    }

    /// `c · e` for a product/atom `e` without a coefficient.
    fn scale(c: f64, e: Expr) -> Expr {
        if c == 0.0 {
            return Expr::Num(0.0);
        }
        if c == 1.0 {
            return e;
        }
        match e {
            Expr::Num(x) => Expr::Num(c * x),
            Expr::Mul(mut fs) => {
                if let Some(Expr::Num(x)) = fs.first_mut() {
                    *x *= c;
                } else {
                    fs.insert(0, Expr::Num(c));
                }
                Expr::Mul(fs)
            }
            Expr::Add(ts) => Expr::sum(ts.into_iter().map(|t| Expr::scale(c, t)).collect()),
            other => Expr::Mul(vec![Expr::Num(c), other]),
        }
    }

    /// A simplified product of `factors` (expanded over sums with positive powers).
    pub fn product(factors: Vec<Expr>) -> Expr {
        let mut coeff = 1.0;
        let mut flat: Vec<(Expr, i32)> = Vec::with_capacity(factors.len());
        let mut stack = factors;
        while let Some(f) = stack.pop() {
            match f {
                Expr::Mul(fs) => stack.extend(fs),
                Expr::Num(c) => coeff *= c,
                other => flat.push(split_pow(other)),
            }
        }
        if coeff == 0.0 {
            return Expr::Num(0.0);
        }
        flat.sort_by(|a, b| a.0.cmp(&b.0));
        let mut collected: Vec<(Expr, i32)> = Vec::with_capacity(flat.len());
        for (b, n) in flat {
            match collected.last_mut() {
                Some((b0, n0)) if *b0 == b => *n0 = n0.saturating_add(n),
                _ => collected.push((b, n)),
            }
        }
        collected.retain(|(_, n)| *n != 0);
        // Expand over sums raised to small positive powers.
        if let Some(k) = collected
            .iter()
            .position(|(b, n)| matches!(b, Expr::Add(_)) && *n > 0 && *n <= 8)
        {
            let (b, n) = collected.remove(k);
            let rest: Vec<Expr> = collected
                .into_iter()
                .map(|(b, n)| Expr::powi_raw(b, n))
                .chain(std::iter::once(Expr::Num(coeff)))
                .collect();
            let rest = Expr::product(rest);
            let mut acc = rest;
            let terms = match b {
                Expr::Add(ts) => ts,
                other => vec![other],
            };
            for _ in 0..n {
                let mut next = Vec::with_capacity(terms.len());
                for t in &terms {
                    next.push(Expr::product(vec![acc.clone(), t.clone()]));
                }
                acc = Expr::sum(next);
            }
            return acc;
        }
        let mut out: Vec<Expr> = collected
            .into_iter()
            .map(|(b, n)| Expr::powi_raw(b, n))
            .collect();
        // A base could have folded to a number (e.g. a constant sum); fold again.
        let mut extra = 1.0;
        out.retain(|f| match f {
            Expr::Num(c) => {
                extra *= c;
                false
            }
            _ => true,
        });
        coeff *= extra;
        if coeff == 0.0 {
            return Expr::Num(0.0);
        }
        out.sort();
        if coeff != 1.0 || out.is_empty() {
            out.insert(0, Expr::Num(coeff));
        }
        match out.len() {
            1 => out.pop().unwrap_or(Expr::Num(1.0)),
            _ => Expr::Mul(out),
        }
    }

    /// `b^n` without re-expanding (b already canonical and not a product/power).
    fn powi_raw(b: Expr, n: i32) -> Expr {
        match (b, n) {
            (_, 0) => Expr::Num(1.0),
            (b, 1) => b,
            (Expr::Num(c), n) => Expr::Num(c.powi(n)),
            (b, n) => Expr::Pow(Box::new(b), n),
        }
    }

    /// `self^n` for an integer `n`.
    pub fn powi(self, n: i32) -> Expr {
        match (self, n) {
            (_, 0) => Expr::Num(1.0),
            (b, 1) => b,
            (Expr::Num(c), n) => Expr::Num(c.powi(n)),
            (Expr::Pow(b, m), n) => match m.checked_mul(n) {
                Some(k) => b.powi(k),
                None => Expr::Pow(Box::new(Expr::Pow(b, m)), n),
            },
            (Expr::Mul(fs), n) => Expr::product(fs.into_iter().map(|f| f.powi(n)).collect()),
            (Expr::Add(ts), n) if n < 0 => {
                // (C·S)^n = C^n·S^n with the common monomial C factored out, so that
                // 1/(a·(b + c)) is canonical however the product was formed.
                let (common, rest) = factor_common(ts);
                match rest {
                    Expr::Add(ts) => {
                        Expr::product(vec![common.powi(n), Expr::Pow(Box::new(Expr::Add(ts)), n)])
                    }
                    other => Expr::product(vec![common.powi(n), other.powi(n)]),
                }
            }
            (Expr::Add(ts), n) if n > 0 && n <= 8 => Expr::product(vec![Expr::Add(ts); n as usize]),
            (b, n) => Expr::Pow(Box::new(b), n),
        }
    }

    /// `f(arg)`, folding constants.
    pub fn func(f: Func, arg: Expr) -> Expr {
        if let Expr::Num(c) = arg {
            let v = f.apply(c);
            if c == 0.0 || v.fract() == 0.0 {
                // exact values only (sin 0, cos 0, exp 0, ln 1, sqrt 4)
                return Expr::Num(v);
            }
        }
        if let (Func::Sqrt, Expr::Pow(b, 2)) = (f, &arg) {
            // sqrt(b²) is |b|; we do not simplify it, keep as is.
            return Expr::Fun(f, Box::new(Expr::Pow(b.clone(), 2)));
        }
        Expr::Fun(f, Box::new(arg))
    }

    /// `sin(self)`
    pub fn sin(self) -> Expr {
        Expr::func(Func::Sin, self)
    }
    /// `cos(self)`
    pub fn cos(self) -> Expr {
        Expr::func(Func::Cos, self)
    }
    /// `tan(self)`, stored as `sin · cos⁻¹`.
    pub fn tan(self) -> Expr {
        Expr::product(vec![self.clone().sin(), self.cos().powi(-1)])
    }
    /// `exp(self)`
    pub fn exp(self) -> Expr {
        Expr::func(Func::Exp, self)
    }
    /// `ln(self)`
    pub fn ln(self) -> Expr {
        Expr::func(Func::Ln, self)
    }
    /// `sqrt(self)`
    pub fn sqrt(self) -> Expr {
        Expr::func(Func::Sqrt, self)
    }

    /// Whether the expression depends on state variable `i`.
    pub fn depends_on(&self, i: usize) -> bool {
        match self {
            Expr::Num(_) | Expr::Par(_) => false,
            Expr::Var(j) => *j == i,
            Expr::Add(v) | Expr::Mul(v) => v.iter().any(|e| e.depends_on(i)),
            Expr::Pow(b, _) => b.depends_on(i),
            Expr::Fun(_, a) => a.depends_on(i),
        }
    }

    /// The exact partial derivative with respect to state variable `i`.
    pub fn diff(&self, i: usize) -> Expr {
        if !self.depends_on(i) {
            return Expr::zero();
        }
        match self {
            Expr::Num(_) | Expr::Par(_) => Expr::zero(),
            Expr::Var(j) => Expr::Num(if *j == i { 1.0 } else { 0.0 }),
            Expr::Add(ts) => Expr::sum(ts.iter().map(|t| t.diff(i)).collect()),
            Expr::Mul(fs) => {
                let mut terms = Vec::new();
                for k in 0..fs.len() {
                    let d = fs[k].diff(i);
                    if d.is_zero() {
                        continue;
                    }
                    let mut p: Vec<Expr> = Vec::with_capacity(fs.len());
                    for (j, f) in fs.iter().enumerate() {
                        p.push(if j == k { d.clone() } else { f.clone() });
                    }
                    terms.push(Expr::product(p));
                }
                Expr::sum(terms)
            }
            Expr::Pow(b, n) => Expr::product(vec![
                Expr::Num(f64::from(*n)),
                (**b).clone().powi(n.saturating_sub(1)),
                b.diff(i),
            ]),
            Expr::Fun(f, a) => {
                let da = a.diff(i);
                let a = (**a).clone();
                let outer = match f {
                    Func::Sin => a.cos(),
                    Func::Cos => -a.sin(),
                    Func::Exp => a.exp(),
                    Func::Ln => a.powi(-1),
                    Func::Sqrt => Expr::product(vec![Expr::Num(0.5), a.sqrt().powi(-1)]),
                };
                Expr::product(vec![outer, da])
            }
        }
    }

    /// Evaluate by walking the tree (slow; for checks — use [`Tape`] in loops).
    pub fn eval(&self, x: &[f64], p: &[f64]) -> f64 {
        match self {
            Expr::Num(c) => *c,
            Expr::Var(i) => x.get(*i).copied().unwrap_or(f64::NAN),
            Expr::Par(i) => p.get(*i).copied().unwrap_or(f64::NAN),
            Expr::Add(ts) => ts.iter().map(|t| t.eval(x, p)).sum(),
            Expr::Mul(fs) => fs.iter().map(|f| f.eval(x, p)).product(),
            Expr::Pow(b, n) => b.eval(x, p).powi(*n),
            Expr::Fun(f, a) => f.apply(a.eval(x, p)),
        }
    }

    /// Replace every parameter by its value (for comparing expressions numerically).
    pub fn substitute_params(&self, p: &[f64]) -> Expr {
        match self {
            Expr::Par(i) => Expr::Num(p.get(*i).copied().unwrap_or(f64::NAN)),
            Expr::Num(_) | Expr::Var(_) => self.clone(),
            Expr::Add(ts) => Expr::sum(ts.iter().map(|t| t.substitute_params(p)).collect()),
            Expr::Mul(fs) => Expr::product(fs.iter().map(|f| f.substitute_params(p)).collect()),
            Expr::Pow(b, n) => b.substitute_params(p).powi(*n),
            Expr::Fun(f, a) => Expr::func(*f, a.substitute_params(p)),
        }
    }

    /// Whether any numeric constant in the expression is infinite or NaN.
    pub fn has_non_finite(&self) -> bool {
        match self {
            Expr::Num(c) => !c.is_finite(),
            Expr::Var(_) | Expr::Par(_) => false,
            Expr::Add(v) | Expr::Mul(v) => v.iter().any(Expr::has_non_finite),
            Expr::Pow(b, _) => b.has_non_finite(),
            Expr::Fun(_, a) => a.has_non_finite(),
        }
    }

    /// Number of nodes (a size measure for reports and tests).
    pub fn size(&self) -> usize {
        match self {
            Expr::Num(_) | Expr::Var(_) | Expr::Par(_) => 1,
            Expr::Add(v) | Expr::Mul(v) => 1 + v.iter().map(Expr::size).sum::<usize>(),
            Expr::Pow(b, _) => 1 + b.size(),
            Expr::Fun(_, a) => 1 + a.size(),
        }
    }

    /// A displayable form using the given variable and parameter names.
    pub fn display<'a>(&'a self, vars: &'a [String], pars: &'a [String]) -> ExprDisplay<'a> {
        ExprDisplay {
            expr: self,
            vars,
            pars,
        }
    }
}

/// Split a sum into its common monomial (with the first term's coefficient) and the quotient
/// sum: `2·x·y + 4·x = 2·x·(y + 2)`.
fn factor_common(ts: Vec<Expr>) -> (Expr, Expr) {
    let split: Vec<(f64, Vec<(Expr, i32)>)> = ts
        .iter()
        .map(|t| {
            let (c, r) = split_coeff(t.clone());
            (c, factors_of(&r).into_iter().map(split_pow).collect())
        })
        .collect();
    let Some((c0, first)) = split.first() else {
        return (Expr::one(), Expr::sum(ts));
    };
    let mut common: Vec<(Expr, i32)> = Vec::new();
    for (b, n0) in first {
        let mut e = *n0;
        let mut ok = true;
        for (_, fs) in &split[1..] {
            match fs.iter().find(|(b2, _)| b2 == b) {
                Some((_, n)) if (*n > 0) == (e > 0) => {
                    e = if e > 0 { e.min(*n) } else { e.max(*n) };
                }
                _ => {
                    ok = false;
                    break;
                }
            }
        }
        if ok {
            common.push((b.clone(), e));
        }
    }
    let c0 = if *c0 == 0.0 { 1.0 } else { *c0 };
    if common.is_empty() && c0 == 1.0 {
        return (Expr::one(), Expr::Add(ts));
    }
    let mut cf: Vec<Expr> = common.into_iter().map(|(b, n)| b.powi(n)).collect();
    cf.push(Expr::Num(c0));
    let c = Expr::product(cf);
    let inv = c.clone().powi(-1);
    let rest = Expr::sum(
        ts.into_iter()
            .map(|t| Expr::product(vec![t, inv.clone()]))
            .collect(),
    );
    (c, rest)
}

/// `a·sin²u + a·cos²u → a` inside a collected sum (the identity sin² + cos² = 1).
fn pythagoras(terms: &mut Vec<(f64, Expr)>, constant: &mut f64) {
    let mut changed = true;
    while changed {
        changed = false;
        'outer: for i in 0..terms.len() {
            let fs = factors_of(&terms[i].1);
            for (k, f) in fs.iter().enumerate() {
                let Expr::Pow(b, 2) = f else { continue };
                let Expr::Fun(Func::Sin, u) = &**b else {
                    continue;
                };
                let mut partner = fs.clone();
                partner[k] = Expr::Pow(Box::new(Expr::Fun(Func::Cos, u.clone())), 2);
                let partner = Expr::product(partner);
                let cofactor: Vec<Expr> = fs
                    .iter()
                    .enumerate()
                    .filter(|(j, _)| *j != k)
                    .map(|(_, f)| f.clone())
                    .collect();
                // b·X − b·X·sin²u = b·X·cos²u when X holds a negative power of cos u
                // (sec² − tan² = 1 and kin).
                let x = Expr::product(cofactor.clone());
                let x_has_sec = factors_of(&x).iter().any(|g| {
                    matches!(g, Expr::Pow(b, n) if *n < 0
                        && matches!(&**b, Expr::Fun(Func::Cos, v) if **v == **u))
                });
                if x_has_sec {
                    if let Some(j) = (0..terms.len())
                        .find(|&j| j != i && terms[j].1 == x && terms[j].0 == -terms[i].0)
                    {
                        let b = terms[j].0;
                        let (hi, lo) = if i > j { (i, j) } else { (j, i) };
                        terms.remove(hi);
                        terms.remove(lo);
                        let cos2 = Expr::Pow(Box::new(Expr::Fun(Func::Cos, u.clone())), 2);
                        let (c2, r) = split_coeff(Expr::scale(b, Expr::product(vec![x, cos2])));
                        if let Expr::Num(one) = r {
                            *constant += c2 * one;
                        } else {
                            match terms.iter_mut().find(|(_, r0)| *r0 == r) {
                                Some(t) => t.0 += c2,
                                None => terms.push((c2, r)),
                            }
                            terms.retain(|(c, _)| *c != 0.0);
                            terms.sort_by(|a, b| a.1.cmp(&b.1));
                        }
                        changed = true;
                        break 'outer;
                    }
                }
                if partner == Expr::Num(1.0) && *constant == terms[i].0 {
                    // c + c·sin²u·cos⁻²u = c·cos⁻²u  (1 + tan² = sec²)
                    let c = terms[i].0;
                    terms.remove(i);
                    *constant -= c;
                    let (c2, r) = split_coeff(Expr::scale(c, Expr::product(cofactor)));
                    match terms.iter_mut().find(|(_, r0)| *r0 == r) {
                        Some(t) => t.0 += c2,
                        None => terms.push((c2, r)),
                    }
                    terms.retain(|(c, _)| *c != 0.0);
                    terms.sort_by(|a, b| a.1.cmp(&b.1));
                    changed = true;
                    break 'outer;
                }
                for j in 0..terms.len() {
                    if j != i && terms[j].1 == partner && terms[j].0 == terms[i].0 {
                        let c = terms[i].0;
                        let cof = Expr::product(cofactor);
                        let (hi, lo) = if i > j { (i, j) } else { (j, i) };
                        terms.remove(hi);
                        terms.remove(lo);
                        let (c2, r) = split_coeff(Expr::scale(c, cof));
                        if let Expr::Num(one) = r {
                            *constant += c2 * one;
                        } else {
                            match terms.iter_mut().find(|(_, r0)| *r0 == r) {
                                Some(t) => t.0 += c2,
                                None => terms.push((c2, r)),
                            }
                            terms.retain(|(c, _)| *c != 0.0);
                            terms.sort_by(|a, b| a.1.cmp(&b.1));
                        }
                        changed = true;
                        break 'outer;
                    }
                }
            }
        }
    }
}

impl From<f64> for Expr {
    fn from(c: f64) -> Self {
        Expr::Num(c)
    }
}

impl Add for Expr {
    type Output = Expr;
    fn add(self, rhs: Expr) -> Expr {
        Expr::sum(vec![self, rhs])
    }
}
impl Sub for Expr {
    type Output = Expr;
    fn sub(self, rhs: Expr) -> Expr {
        Expr::sum(vec![self, -rhs])
    }
}
impl Mul for Expr {
    type Output = Expr;
    fn mul(self, rhs: Expr) -> Expr {
        Expr::product(vec![self, rhs])
    }
}
impl Div for Expr {
    type Output = Expr;
    fn div(self, rhs: Expr) -> Expr {
        Expr::product(vec![self, rhs.powi(-1)])
    }
}
impl Neg for Expr {
    type Output = Expr;
    fn neg(self) -> Expr {
        Expr::product(vec![Expr::Num(-1.0), self])
    }
}

// ---------------------------------------------------------------------------------------------
// Printing

/// An expression with names for its variables and parameters, for `Display`.
#[derive(Debug, Clone, Copy)]
pub struct ExprDisplay<'a> {
    expr: &'a Expr,
    vars: &'a [String],
    pars: &'a [String],
}

fn fmt_num(c: f64) -> String {
    if c.fract() == 0.0 && c.abs() < 1e15 {
        format!("{}", c as i64)
    } else {
        format!("{c}")
    }
}

/// A printable factor: `base^exp`, or `tan(base)^exp` when `tan` is set.
struct PFactor<'a> {
    base: &'a Expr,
    exp: i32,
    tan: bool,
}

impl<'a> ExprDisplay<'a> {
    fn with(&self, e: &'a Expr) -> ExprDisplay<'a> {
        ExprDisplay {
            expr: e,
            vars: self.vars,
            pars: self.pars,
        }
    }

    fn name(list: &[String], prefix: &str, i: usize) -> String {
        list.get(i)
            .cloned()
            .unwrap_or_else(|| format!("{prefix}{}", i + 1))
    }

    fn atom(&self, e: &'a Expr) -> String {
        match e {
            Expr::Add(_) | Expr::Mul(_) | Expr::Pow(..) => format!("({})", self.with(e)),
            Expr::Num(c) if *c < 0.0 || c.fract() != 0.0 => format!("({})", fmt_num(*c)),
            _ => format!("{}", self.with(e)),
        }
    }

    fn factor_str(&self, f: &PFactor<'a>, n: i32) -> String {
        let base = if f.tan {
            format!("tan({})", self.with(f.base))
        } else {
            self.atom(f.base)
        };
        if n == 1 {
            base
        } else {
            format!("{base}^{n}")
        }
    }

    /// Print a product `coeff · Π factors` with numerator/denominator split and
    /// `sin^a u · cos^-b u` folded into `tan u` powers.
    fn product(&self, fs: &'a [Expr], f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (coeff, rest) = match fs.first() {
            Some(Expr::Num(c)) => (*c, &fs[1..]),
            _ => (1.0, fs),
        };
        let mut items: Vec<PFactor<'a>> = rest
            .iter()
            .map(|e| match e {
                Expr::Pow(b, n) => PFactor {
                    base: b,
                    exp: *n,
                    tan: false,
                },
                other => PFactor {
                    base: other,
                    exp: 1,
                    tan: false,
                },
            })
            .collect();
        items.sort_by(|a, b| a.base.cmp(b.base));
        let mut extra: Vec<PFactor<'a>> = Vec::new();
        for i in 0..items.len() {
            let (Expr::Fun(Func::Sin, u), a) = (items[i].base, items[i].exp) else {
                continue;
            };
            if a <= 0 {
                continue;
            }
            for j in 0..items.len() {
                if let (Expr::Fun(Func::Cos, v), b) = (items[j].base, items[j].exp) {
                    if b < 0 && **v == **u {
                        let t = a.min(-b);
                        items[i].exp = a - t;
                        items[j].exp = b + t;
                        extra.push(PFactor {
                            base: u,
                            exp: t,
                            tan: true,
                        });
                        break;
                    }
                }
            }
        }
        items.extend(extra);
        let mut num: Vec<String> = Vec::new();
        let mut den: Vec<String> = Vec::new();
        for it in &items {
            if it.exp > 0 {
                num.push(self.factor_str(it, it.exp));
            } else if it.exp < 0 {
                den.push(self.factor_str(it, -it.exp));
            }
        }
        let sign = if coeff < 0.0 { "-" } else { "" };
        let c = coeff.abs();
        if c != 1.0 {
            num.insert(0, fmt_num(c));
        }
        let numer = if num.is_empty() {
            "1".to_string()
        } else {
            num.join("*")
        };
        if den.is_empty() {
            write!(f, "{sign}{numer}")
        } else if den.len() == 1 {
            write!(f, "{sign}{numer}/{}", den[0])
        } else {
            write!(f, "{sign}{numer}/({})", den.join("*"))
        }
    }
}

impl fmt::Display for ExprDisplay<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.expr {
            Expr::Num(c) => write!(f, "{}", fmt_num(*c)),
            Expr::Var(i) => write!(f, "{}", Self::name(self.vars, "x", *i)),
            Expr::Par(i) => write!(f, "{}", Self::name(self.pars, "p", *i)),
            Expr::Fun(g, a) => write!(f, "{}({})", g.name(), self.with(a)),
            Expr::Mul(fs) => self.product(fs, f),
            Expr::Pow(..) => self.product(std::slice::from_ref(self.expr), f),
            Expr::Add(ts) => {
                // constant last, reads better: "x + 1"
                let mut order: Vec<&Expr> = ts.iter().filter(|t| t.as_num().is_none()).collect();
                order.extend(ts.iter().filter(|t| t.as_num().is_some()));
                for (k, t) in order.iter().enumerate() {
                    let s = format!("{}", self.with(t));
                    if k == 0 {
                        write!(f, "{s}")?;
                    } else if let Some(stripped) = s.strip_prefix('-') {
                        write!(f, " - {stripped}")?;
                    } else {
                        write!(f, " + {s}")?;
                    }
                }
                Ok(())
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Parsing

/// A parse failure: `pos` is the character offset (0-based) in the parsed text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ParseError {
    /// Character offset of the problem in the input.
    pub pos: usize,
    /// What was wrong and what was expected.
    pub message: String,
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "at character {}: {}", self.pos + 1, self.message)
    }
}

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Num(f64),
    Ident(String),
    Op(char),
}

const MAX_DEPTH: usize = 200;

struct Parser<'a> {
    toks: Vec<(Tok, usize)>,
    k: usize,
    end: usize,
    vars: &'a [String],
    pars: &'a [String],
    depth: usize,
}

fn lex(src: &str) -> Result<(Vec<(Tok, usize)>, usize), ParseError> {
    let chars: Vec<char> = src.chars().collect();
    let mut toks = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c.is_whitespace() {
            i += 1;
        } else if c.is_ascii_digit()
            || (c == '.' && chars.get(i + 1).is_some_and(|d| d.is_ascii_digit()))
        {
            let start = i;
            while i < chars.len() && (chars[i].is_ascii_digit() || chars[i] == '.') {
                i += 1;
            }
            if i < chars.len() && (chars[i] == 'e' || chars[i] == 'E') {
                let save = i;
                i += 1;
                if i < chars.len() && (chars[i] == '+' || chars[i] == '-') {
                    i += 1;
                }
                if i < chars.len() && chars[i].is_ascii_digit() {
                    while i < chars.len() && chars[i].is_ascii_digit() {
                        i += 1;
                    }
                } else {
                    i = save;
                }
            }
            let s: String = chars[start..i].iter().collect();
            match s.parse::<f64>() {
                Ok(v) if v.is_finite() => toks.push((Tok::Num(v), start)),
                _ => {
                    return Err(ParseError {
                        pos: start,
                        message: format!("'{s}' is not a finite number"),
                    })
                }
            }
        } else if c.is_alphabetic() || c == '_' {
            let start = i;
            while i < chars.len() && (chars[i].is_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            toks.push((Tok::Ident(chars[start..i].iter().collect()), start));
        } else if "+-*/^(),".contains(c) {
            toks.push((Tok::Op(c), i));
            i += 1;
        } else {
            return Err(ParseError {
                pos: i,
                message: format!(
                    "unexpected character '{c}' (expected a number, a name, + - * / ^ or parentheses)"
                ),
            });
        }
    }
    Ok((toks, chars.len()))
}

const FUNCS: &[&str] = &[
    "sin", "cos", "tan", "sec", "csc", "cot", "exp", "ln", "log", "sqrt",
];

impl Parser<'_> {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.k).map(|t| &t.0)
    }
    fn pos(&self) -> usize {
        self.toks.get(self.k).map_or(self.end, |t| t.1)
    }
    fn err<T>(&self, message: String) -> Result<T, ParseError> {
        Err(ParseError {
            pos: self.pos(),
            message,
        })
    }
    fn is_op(&self, c: char) -> bool {
        matches!(self.peek(), Some(Tok::Op(d)) if *d == c)
    }

    fn expr(&mut self) -> Result<Expr, ParseError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return self.err(format!("expression nested deeper than {MAX_DEPTH} levels"));
        }
        let mut acc = self.term()?;
        loop {
            if self.is_op('+') {
                self.k += 1;
                acc = acc + self.term()?;
            } else if self.is_op('-') {
                self.k += 1;
                acc = acc - self.term()?;
            } else {
                break;
            }
        }
        self.depth -= 1;
        Ok(acc)
    }

    fn term(&mut self) -> Result<Expr, ParseError> {
        let mut acc = self.unary()?;
        loop {
            if self.is_op('*') {
                self.k += 1;
                acc = acc * self.unary()?;
            } else if self.is_op('/') {
                self.k += 1;
                let at = self.pos();
                let d = self.unary()?;
                if d.is_zero() {
                    return Err(ParseError {
                        pos: at,
                        message: "division by zero".into(),
                    });
                }
                acc = acc / d;
            } else {
                break;
            }
        }
        Ok(acc)
    }

    fn unary(&mut self) -> Result<Expr, ParseError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return self.err(format!("expression nested deeper than {MAX_DEPTH} levels"));
        }
        let r = if self.is_op('-') {
            self.k += 1;
            Ok(-self.unary()?)
        } else if self.is_op('+') {
            self.k += 1;
            self.unary()
        } else {
            self.power()
        };
        self.depth -= 1;
        r
    }

    fn power(&mut self) -> Result<Expr, ParseError> {
        let base = self.atom()?;
        if self.is_op('^') {
            self.k += 1;
            let at = self.pos();
            let ex = self.unary()?;
            let Some(n) = ex.as_num() else {
                return Err(ParseError {
                    pos: at,
                    message: "exponent must be a numeric constant".into(),
                });
            };
            if n == 0.5 {
                return Ok(base.sqrt());
            }
            if n == -0.5 {
                return Ok(base.sqrt().powi(-1));
            }
            if n.fract() != 0.0 || n.abs() > 64.0 {
                return Err(ParseError {
                    pos: at,
                    message: format!(
                        "exponent {n} not supported (expected an integer in -64..=64, or ±0.5)"
                    ),
                });
            }
            if n < 0.0 && base.is_zero() {
                return Err(ParseError {
                    pos: at,
                    message: "zero raised to a negative power".into(),
                });
            }
            return Ok(base.powi(n as i32));
        }
        Ok(base)
    }

    fn atom(&mut self) -> Result<Expr, ParseError> {
        let at = self.pos();
        match self.peek().cloned() {
            Some(Tok::Num(v)) => {
                self.k += 1;
                Ok(Expr::Num(v))
            }
            Some(Tok::Op('(')) => {
                self.k += 1;
                let e = self.expr()?;
                if !self.is_op(')') {
                    return self.err("expected ')'".into());
                }
                self.k += 1;
                Ok(e)
            }
            Some(Tok::Ident(name)) => {
                self.k += 1;
                if self.is_op('(') {
                    if !FUNCS.contains(&name.as_str()) {
                        return Err(ParseError {
                            pos: at,
                            message: format!(
                                "unknown function '{name}' (expected one of {})",
                                FUNCS.join(", ")
                            ),
                        });
                    }
                    self.k += 1;
                    let arg = self.expr()?;
                    if !self.is_op(')') {
                        return self.err(format!("expected ')' closing {name}("));
                    }
                    self.k += 1;
                    return Ok(match name.as_str() {
                        "sin" => arg.sin(),
                        "cos" => arg.cos(),
                        "tan" => arg.tan(),
                        "sec" => arg.cos().powi(-1),
                        "csc" => arg.sin().powi(-1),
                        "cot" => Expr::product(vec![arg.clone().cos(), arg.sin().powi(-1)]),
                        "exp" => arg.exp(),
                        "ln" | "log" => arg.ln(),
                        _ => arg.sqrt(),
                    });
                }
                if let Some(i) = self.vars.iter().position(|v| *v == name) {
                    return Ok(Expr::var(i));
                }
                if let Some(i) = self.pars.iter().position(|v| *v == name) {
                    return Ok(Expr::par(i));
                }
                if name == "pi" {
                    return Ok(Expr::num(std::f64::consts::PI));
                }
                let mut known: Vec<&str> = self.vars.iter().map(String::as_str).collect();
                known.extend(self.pars.iter().map(String::as_str));
                Err(ParseError {
                    pos: at,
                    message: format!(
                        "unknown variable '{name}' (expected one of: {}, pi)",
                        known.join(", ")
                    ),
                })
            }
            Some(Tok::Op(c)) => self.err(format!(
                "unexpected '{c}' (expected a number, a name or '(')"
            )),
            None => {
                self.err("unexpected end of expression (expected a number, a name or '(')".into())
            }
        }
    }
}

/// Parse `src` into a canonical [`Expr`], resolving names against the state variables `vars`
/// and the parameters `pars` (and the constant `pi`). Functions: `sin cos tan sec csc cot exp
/// ln log sqrt`; `^` takes an integer constant exponent (or ±0.5 for square roots).
pub fn parse(src: &str, vars: &[String], pars: &[String]) -> Result<Expr, ParseError> {
    let (toks, end) = lex(src)?;
    let mut p = Parser {
        toks,
        k: 0,
        end,
        vars,
        pars,
        depth: 0,
    };
    let e = p.expr()?;
    if p.k < p.toks.len() {
        return p.err("unexpected text after the expression (expected an operator)".into());
    }
    if e.has_non_finite() {
        return Err(ParseError {
            pos: 0,
            message: "the expression evaluates to a non-finite constant".into(),
        });
    }
    Ok(e)
}

// ---------------------------------------------------------------------------------------------
// Compilation to a flat evaluator

/// One instruction of a [`Tape`]; operands are slot indices.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Op {
    /// A constant.
    Const(f64),
    /// State variable.
    Var(u32),
    /// a + b
    Add(u32, u32),
    /// a − b
    Sub(u32, u32),
    /// a · b
    Mul(u32, u32),
    /// a / b
    Div(u32, u32),
    /// −a
    Neg(u32),
    /// aⁿ
    Powi(u32, i32),
    /// f(a)
    Fun(Func, u32),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum OpKey {
    Const(u64),
    Var(u32),
    Add(u32, u32),
    Sub(u32, u32),
    Mul(u32, u32),
    Div(u32, u32),
    Neg(u32),
    Powi(u32, i32),
    Fun(Func, u32),
}

fn key(op: Op) -> OpKey {
    match op {
        Op::Const(c) => OpKey::Const(c.to_bits()),
        Op::Var(i) => OpKey::Var(i),
        Op::Add(a, b) => OpKey::Add(a.min(b), a.max(b)),
        Op::Sub(a, b) => OpKey::Sub(a, b),
        Op::Mul(a, b) => OpKey::Mul(a.min(b), a.max(b)),
        Op::Div(a, b) => OpKey::Div(a, b),
        Op::Neg(a) => OpKey::Neg(a),
        Op::Powi(a, n) => OpKey::Powi(a, n),
        Op::Fun(f, a) => OpKey::Fun(f, a),
    }
}

/// A compiled list of expressions: a straight-line program with common subexpressions shared
/// and constants folded. Evaluating it allocates nothing (given a scratch buffer).
#[derive(Debug, Clone, PartialEq)]
pub struct Tape {
    ops: Vec<Op>,
    outputs: Vec<u32>,
    n_vars: usize,
}

struct Compiler<'a> {
    ops: Vec<Op>,
    memo: HashMap<OpKey, u32>,
    params: &'a [f64],
}

impl Compiler<'_> {
    fn push(&mut self, op: Op) -> u32 {
        // constant folding
        let c = |s: u32, ops: &Vec<Op>| match ops.get(s as usize) {
            Some(Op::Const(v)) => Some(*v),
            _ => None,
        };
        let folded = match op {
            Op::Add(a, b) => c(a, &self.ops).zip(c(b, &self.ops)).map(|(x, y)| x + y),
            Op::Sub(a, b) => c(a, &self.ops).zip(c(b, &self.ops)).map(|(x, y)| x - y),
            Op::Mul(a, b) => c(a, &self.ops).zip(c(b, &self.ops)).map(|(x, y)| x * y),
            Op::Div(a, b) => c(a, &self.ops).zip(c(b, &self.ops)).map(|(x, y)| x / y),
            Op::Neg(a) => c(a, &self.ops).map(|x| -x),
            Op::Powi(a, n) => c(a, &self.ops).map(|x| x.powi(n)),
            Op::Fun(f, a) => c(a, &self.ops).map(|x| f.apply(x)),
            _ => None,
        };
        // x·1 = x, x/1 = x
        let is_one =
            |s: u32, ops: &Vec<Op>| matches!(ops.get(s as usize), Some(Op::Const(v)) if *v == 1.0);
        match op {
            Op::Mul(a, b) if folded.is_none() && is_one(a, &self.ops) => return b,
            Op::Mul(a, b) | Op::Div(a, b) if folded.is_none() && is_one(b, &self.ops) => return a,
            _ => {}
        }
        let op = folded.map_or(op, Op::Const);
        let k = key(op);
        if let Some(&s) = self.memo.get(&k) {
            return s;
        }
        let s = self.ops.len() as u32;
        self.ops.push(op);
        self.memo.insert(k, s);
        s
    }

    fn powi(&mut self, b: u32, n: i32) -> u32 {
        match n {
            1 => b,
            2 => self.push(Op::Mul(b, b)),
            _ => self.push(Op::Powi(b, n)),
        }
    }

    fn compile(&mut self, e: &Expr) -> u32 {
        match e {
            Expr::Num(c) => self.push(Op::Const(*c)),
            Expr::Var(i) => self.push(Op::Var(*i as u32)),
            Expr::Par(i) => {
                let v = self.params.get(*i).copied().unwrap_or(f64::NAN);
                self.push(Op::Const(v))
            }
            Expr::Fun(f, a) => {
                let a = self.compile(a);
                self.push(Op::Fun(*f, a))
            }
            Expr::Pow(b, n) => {
                let b = self.compile(b);
                if *n < 0 {
                    let one = self.push(Op::Const(1.0));
                    let p = self.powi(b, n.saturating_neg());
                    self.push(Op::Div(one, p))
                } else {
                    self.powi(b, *n)
                }
            }
            Expr::Mul(fs) => {
                let (coeff, rest) = match fs.first() {
                    Some(Expr::Num(c)) => (*c, &fs[1..]),
                    _ => (1.0, &fs[..]),
                };
                let mut num: Option<u32> = None;
                let mut den: Option<u32> = None;
                for f in rest {
                    let (b, n) = match f {
                        Expr::Pow(b, n) => (&**b, *n),
                        other => (other, 1),
                    };
                    let s = self.compile(b);
                    let p = self.powi(s, n.saturating_abs());
                    let slot = if n > 0 { &mut num } else { &mut den };
                    *slot = Some(match *slot {
                        None => p,
                        Some(q) => self.push(Op::Mul(q, p)),
                    });
                }
                let mut r = match num {
                    Some(n) => n,
                    None => self.push(Op::Const(1.0)),
                };
                if coeff.abs() != 1.0 {
                    let c = self.push(Op::Const(coeff.abs()));
                    r = self.push(Op::Mul(c, r));
                }
                if let Some(d) = den {
                    r = self.push(Op::Div(r, d));
                }
                if coeff < 0.0 {
                    r = self.push(Op::Neg(r));
                }
                r
            }
            Expr::Add(ts) => {
                let mut acc: Option<u32> = None;
                for t in ts {
                    let (neg, s) = match t {
                        Expr::Mul(fs) if matches!(fs.first(), Some(Expr::Num(c)) if *c < 0.0) => {
                            (true, self.compile(&-t.clone()))
                        }
                        Expr::Num(c) if *c < 0.0 => (true, self.push(Op::Const(-c))),
                        _ => (false, self.compile(t)),
                    };
                    acc = Some(match (acc, neg) {
                        (None, false) => s,
                        (None, true) => self.push(Op::Neg(s)),
                        (Some(a), false) => self.push(Op::Add(a, s)),
                        (Some(a), true) => self.push(Op::Sub(a, s)),
                    });
                }
                acc.unwrap_or_else(|| self.push(Op::Const(0.0)))
            }
        }
    }
}

impl Tape {
    /// Compile `exprs` (in `n_vars` state variables) with parameter values `params`.
    pub fn compile(exprs: &[Expr], n_vars: usize, params: &[f64]) -> Tape {
        let mut c = Compiler {
            ops: Vec::new(),
            memo: HashMap::new(),
            params,
        };
        let outputs = exprs.iter().map(|e| c.compile(e)).collect();
        Tape {
            ops: c.ops,
            outputs,
            n_vars,
        }
    }

    /// Number of instructions.
    pub fn len(&self) -> usize {
        self.ops.len()
    }

    /// Whether the tape has no instructions.
    pub fn is_empty(&self) -> bool {
        self.ops.is_empty()
    }

    /// Number of outputs.
    pub fn n_outputs(&self) -> usize {
        self.outputs.len()
    }

    /// Number of state variables the tape reads.
    pub fn n_vars(&self) -> usize {
        self.n_vars
    }

    /// Evaluate at `x` into `out`, using `scratch` (grown on first use, then reused).
    /// Lengths are the caller's responsibility: `x.len() >= n_vars`, `out.len() >= n_outputs`;
    /// missing variables read as NaN, surplus outputs are left untouched.
    #[inline]
    pub fn eval(&self, x: &[f64], out: &mut [f64], scratch: &mut Vec<f64>) {
        if scratch.len() < self.ops.len() {
            scratch.resize(self.ops.len(), 0.0);
        }
        let s = &mut scratch[..self.ops.len()];
        for k in 0..self.ops.len() {
            let v = match self.ops[k] {
                Op::Const(c) => c,
                Op::Var(i) => x.get(i as usize).copied().unwrap_or(f64::NAN),
                Op::Add(a, b) => s[a as usize] + s[b as usize],
                Op::Sub(a, b) => s[a as usize] - s[b as usize],
                Op::Mul(a, b) => s[a as usize] * s[b as usize],
                Op::Div(a, b) => s[a as usize] / s[b as usize],
                Op::Neg(a) => -s[a as usize],
                Op::Powi(a, n) => s[a as usize].powi(n),
                Op::Fun(f, a) => f.apply(s[a as usize]),
            };
            s[k] = v;
        }
        for (o, &slot) in out.iter_mut().zip(&self.outputs) {
            *o = s[slot as usize];
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Scalars: write a field once, evaluate it in f64 or trace it into Expr

/// The arithmetic a vector field written in Rust may use. Implemented by `f64` (numbers) and by
/// [`Expr`] (tracing: the same code builds the symbolic field, whose brackets are then exact).
/// Branching on values (`if x > 0.0`) cannot be traced; write such fields as text or keep them
/// smooth.
pub trait Scalar:
    Clone
    + fmt::Debug
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// A constant.
    fn cst(c: f64) -> Self;
    /// sine
    fn sin(self) -> Self;
    /// cosine
    fn cos(self) -> Self;
    /// tangent
    fn tan(self) -> Self;
    /// exponential
    fn exp(self) -> Self;
    /// natural logarithm
    fn ln(self) -> Self;
    /// square root
    fn sqrt(self) -> Self;
    /// integer power
    fn powi(self, n: i32) -> Self;
}

impl Scalar for f64 {
    fn cst(c: f64) -> Self {
        c
    }
    fn sin(self) -> Self {
        f64::sin(self)
    }
    fn cos(self) -> Self {
        f64::cos(self)
    }
    fn tan(self) -> Self {
        f64::tan(self)
    }
    fn exp(self) -> Self {
        f64::exp(self)
    }
    fn ln(self) -> Self {
        f64::ln(self)
    }
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    fn powi(self, n: i32) -> Self {
        f64::powi(self, n)
    }
}

impl Scalar for Expr {
    fn cst(c: f64) -> Self {
        Expr::Num(c)
    }
    fn sin(self) -> Self {
        Expr::sin(self)
    }
    fn cos(self) -> Self {
        Expr::cos(self)
    }
    fn tan(self) -> Self {
        Expr::tan(self)
    }
    fn exp(self) -> Self {
        Expr::exp(self)
    }
    fn ln(self) -> Self {
        Expr::ln(self)
    }
    fn sqrt(self) -> Self {
        Expr::sqrt(self)
    }
    fn powi(self, n: i32) -> Self {
        Expr::powi(self, n)
    }
}
