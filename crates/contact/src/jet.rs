//! Second-order forward-mode differentiation in two variables over any [`Scalar`]: a value,
//! its gradient and its Hessian, propagated exactly by the chain rule. Over `f64` it gives the
//! exact (to rounding) derivatives of a numeric chart without allocation; over `lie::Expr` it
//! gives the symbolic derivatives, so the same chart code yields exact rolling fields
//! (docs/decisions/0500).

use lie::expr::Scalar;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// A 2-jet: f, (f_u, f_v), (f_uu, f_uv, f_vv).
#[derive(Debug, Clone)]
pub struct Jet2<S> {
    /// Value.
    pub v: S,
    /// Gradient (∂/∂u, ∂/∂v).
    pub d: [S; 2],
    /// Hessian (uu, uv, vv).
    pub h: [S; 3],
}

impl<S: Scalar> Jet2<S> {
    /// A constant.
    pub fn constant(c: S) -> Self {
        let z = S::cst(0.0);
        Self {
            v: c,
            d: [z.clone(), z.clone()],
            h: [z.clone(), z.clone(), z],
        }
    }

    /// The variable number `k` (0 = u, 1 = v) at value `x`.
    pub fn variable(x: S, k: usize) -> Self {
        let (z, o) = (S::cst(0.0), S::cst(1.0));
        let d = if k == 0 {
            [o, z.clone()]
        } else {
            [z.clone(), o]
        };
        Self {
            v: x,
            d,
            h: [z.clone(), z.clone(), z],
        }
    }

    /// Apply a unary function given f(a), f'(a), f''(a).
    fn chain(&self, f: S, f1: S, f2: S) -> Self {
        let [a0, a1] = self.d.clone();
        let [h0, h1, h2] = self.h.clone();
        Self {
            v: f,
            d: [f1.clone() * a0.clone(), f1.clone() * a1.clone()],
            h: [
                f1.clone() * h0 + f2.clone() * a0.clone() * a0.clone(),
                f1.clone() * h1 + f2.clone() * a0.clone() * a1.clone(),
                f1 * h2 + f2 * a1.clone() * a1,
            ],
        }
    }

    fn recip(self) -> Self {
        let inv = S::cst(1.0) / self.v.clone();
        let inv2 = inv.clone() * inv.clone();
        self.chain(inv.clone(), -inv2.clone(), S::cst(2.0) * inv2 * inv)
    }
}

impl<S: Scalar> Add for Jet2<S> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        let [a0, a1] = self.d;
        let [b0, b1] = o.d;
        let [h0, h1, h2] = self.h;
        let [k0, k1, k2] = o.h;
        Self {
            v: self.v + o.v,
            d: [a0 + b0, a1 + b1],
            h: [h0 + k0, h1 + k1, h2 + k2],
        }
    }
}

impl<S: Scalar> Sub for Jet2<S> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        self + (-o)
    }
}

impl<S: Scalar> Neg for Jet2<S> {
    type Output = Self;
    fn neg(self) -> Self {
        let [a0, a1] = self.d;
        let [h0, h1, h2] = self.h;
        Self {
            v: -self.v,
            d: [-a0, -a1],
            h: [-h0, -h1, -h2],
        }
    }
}

impl<S: Scalar> Mul for Jet2<S> {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        let (a, b) = (self.v.clone(), o.v.clone());
        let [a0, a1] = self.d.clone();
        let [b0, b1] = o.d.clone();
        let [h0, h1, h2] = self.h;
        let [k0, k1, k2] = o.h;
        Self {
            v: a.clone() * b.clone(),
            d: [
                a.clone() * b0.clone() + b.clone() * a0.clone(),
                a.clone() * b1.clone() + b.clone() * a1.clone(),
            ],
            h: [
                a.clone() * k0 + b.clone() * h0 + S::cst(2.0) * a0.clone() * b0.clone(),
                a.clone() * k1 + b.clone() * h1 + a0.clone() * b1.clone() + a1.clone() * b0.clone(),
                a * k2 + b * h2 + S::cst(2.0) * a1 * b1,
            ],
        }
    }
}

impl<S: Scalar> Div for Jet2<S> {
    type Output = Self;
    #[allow(clippy::suspicious_arithmetic_impl)]
    fn div(self, o: Self) -> Self {
        self * o.recip()
    }
}

impl<S: Scalar> Scalar for Jet2<S> {
    fn cst(c: f64) -> Self {
        Self::constant(S::cst(c))
    }
    fn sin(self) -> Self {
        let (s, c) = (self.v.clone().sin(), self.v.clone().cos());
        self.chain(s.clone(), c, -s)
    }
    fn cos(self) -> Self {
        let (s, c) = (self.v.clone().sin(), self.v.clone().cos());
        self.chain(c.clone(), -s, -c)
    }
    fn tan(self) -> Self {
        let t = self.v.clone().tan();
        let sec2 = S::cst(1.0) + t.clone() * t.clone();
        self.chain(t.clone(), sec2.clone(), S::cst(2.0) * t * sec2)
    }
    fn exp(self) -> Self {
        let e = self.v.clone().exp();
        self.chain(e.clone(), e.clone(), e)
    }
    fn ln(self) -> Self {
        let inv = S::cst(1.0) / self.v.clone();
        let l = self.v.clone().ln();
        self.chain(l, inv.clone(), -(inv.clone() * inv))
    }
    fn sqrt(self) -> Self {
        let r = self.v.clone().sqrt();
        let f1 = S::cst(0.5) / r.clone();
        let f2 = -(S::cst(0.25) / (r.clone() * self.v.clone()));
        self.chain(r, f1, f2)
    }
    fn powi(self, n: i32) -> Self {
        match n {
            0 => Self::cst(1.0),
            1 => self,
            _ => {
                let a = self.v.clone();
                let f = a.clone().powi(n);
                let f1 = S::cst(n as f64) * a.clone().powi(n - 1);
                let f2 = S::cst((n * (n - 1)) as f64) * a.powi(n - 2);
                self.chain(f, f1, f2)
            }
        }
    }
}
