//! Membership functions (linguistic terms).
//!
//! Shapes follow fuzzylite's definitions (names and parameter order as in FLL) so that a `.fll`
//! file means the same here and there; the dissertation's peak/span sets (Eq 3.31) are
//! constructors onto them: an interior set is an isosceles [`Shape::Triangle`], an exterior
//! shoulder is a [`Shape::Ramp`].

/// The shape of a membership function. Parameters are in FLL order.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// 0 outside `[a, c]`, 1 at `b`, linear in between (`a = -inf` or `c = inf` make a shoulder).
    Triangle {
        /// Left foot.
        a: f64,
        /// Peak.
        b: f64,
        /// Right foot.
        c: f64,
    },
    /// 0 outside `[a, d]`, 1 on `[b, c]`, linear in between (infinite vertices make shoulders).
    Trapezoid {
        /// Left foot.
        a: f64,
        /// Left shoulder.
        b: f64,
        /// Right shoulder.
        c: f64,
        /// Right foot.
        d: f64,
    },
    /// 0 at and beyond `start`, 1 at and beyond `end`, linear in between (either direction).
    Ramp {
        /// Where the membership is 0.
        start: f64,
        /// Where the membership is 1.
        end: f64,
    },
    /// 1 on `[start, end]`, 0 elsewhere.
    Rectangle {
        /// Left edge.
        start: f64,
        /// Right edge.
        end: f64,
    },
    /// `exp(-(x - mean)^2 / (2 sd^2))`.
    Gaussian {
        /// Centre.
        mean: f64,
        /// Standard deviation (> 0).
        sd: f64,
    },
    /// Piecewise-linear through the points (x ascending), constant beyond the first and last
    /// (fuzzylite's `Discrete`).
    Discrete(Vec<(f64, f64)>),
}

/// A named membership function with a height (FLL's optional last parameter, default 1).
#[derive(Debug, Clone, PartialEq)]
pub struct Term {
    /// Linguistic label, e.g. `LN`.
    pub name: String,
    /// The membership function.
    pub shape: Shape,
    /// Scale of the membership (fuzzylite's `height`), in (0, 1] normally.
    pub height: f64,
}

impl Term {
    /// A term of height 1.
    pub fn new(name: impl Into<String>, shape: Shape) -> Self {
        Term {
            name: name.into(),
            shape,
            height: 1.0,
        }
    }

    /// Interior set of peak `p` and span `s` (Eq 3.31 with a = 2): `1 - 2|x - p|/s` on
    /// `[p - s/2, p + s/2]`, 0 outside.
    pub fn interior(name: impl Into<String>, p: f64, s: f64) -> Self {
        Term::new(
            name,
            Shape::Triangle {
                a: p - s / 2.0,
                b: p,
                c: p + s / 2.0,
            },
        )
    }

    /// Left exterior set (Eq 3.31 with a = 1, as appendix C.11 codes it): 1 for `x <= p`,
    /// falling linearly to 0 at `p + s`.
    pub fn exterior_left(name: impl Into<String>, p: f64, s: f64) -> Self {
        Term::new(
            name,
            Shape::Ramp {
                start: p + s,
                end: p,
            },
        )
    }

    /// Right exterior set (Eq 3.31 with a = 1, appendix C.11): 0 for `x <= p - s`, rising to 1
    /// at `p` and 1 beyond.
    pub fn exterior_right(name: impl Into<String>, p: f64, s: f64) -> Self {
        Term::new(
            name,
            Shape::Ramp {
                start: p - s,
                end: p,
            },
        )
    }

    /// Membership of `x` (times the height).
    #[inline]
    pub fn membership(&self, x: f64) -> f64 {
        self.height * self.shape.membership(x)
    }
}

#[inline]
fn lerp01(x: f64, from: f64, to: f64) -> f64 {
    (x - from) / (to - from)
}

impl Shape {
    /// The FLL class name of this shape.
    pub fn fll_name(&self) -> &'static str {
        match self {
            Shape::Triangle { .. } => "Triangle",
            Shape::Trapezoid { .. } => "Trapezoid",
            Shape::Ramp { .. } => "Ramp",
            Shape::Rectangle { .. } => "Rectangle",
            Shape::Gaussian { .. } => "Gaussian",
            Shape::Discrete(_) => "Discrete",
        }
    }

    /// Membership of `x` with height 1 (fuzzylite's formulas, without its 1e-6 tolerance).
    #[inline]
    pub fn membership(&self, x: f64) -> f64 {
        match *self {
            Shape::Triangle { a, b, c } => {
                if x < a || x > c {
                    0.0
                } else if x == b {
                    1.0
                } else if x < b {
                    if a == f64::NEG_INFINITY {
                        1.0
                    } else {
                        lerp01(x, a, b)
                    }
                } else if c == f64::INFINITY {
                    1.0
                } else {
                    lerp01(x, c, b)
                }
            }
            Shape::Trapezoid { a, b, c, d } => {
                if x < a || x > d {
                    0.0
                } else if x < b {
                    if a == f64::NEG_INFINITY {
                        1.0
                    } else {
                        lerp01(x, a, b).min(1.0)
                    }
                } else if x <= c {
                    1.0
                } else if x < d {
                    if d == f64::INFINITY {
                        1.0
                    } else {
                        lerp01(x, d, c)
                    }
                } else if d == f64::INFINITY {
                    1.0
                } else {
                    0.0
                }
            }
            Shape::Ramp { start, end } => {
                if start == end {
                    0.0
                } else if start < end {
                    if x <= start {
                        0.0
                    } else if x >= end {
                        1.0
                    } else {
                        lerp01(x, start, end)
                    }
                } else if x >= start {
                    0.0
                } else if x <= end {
                    1.0
                } else {
                    lerp01(x, start, end)
                }
            }
            Shape::Rectangle { start, end } => {
                if x >= start && x <= end {
                    1.0
                } else {
                    0.0
                }
            }
            Shape::Gaussian { mean, sd } => {
                let z = (x - mean) / sd;
                (-0.5 * z * z).exp()
            }
            Shape::Discrete(ref xy) => discrete(xy, x),
        }
    }

    /// True when the membership is piecewise linear (so clipped and aggregated sets can be
    /// integrated exactly from their breakpoints).
    pub fn is_piecewise_linear(&self) -> bool {
        !matches!(self, Shape::Gaussian { .. })
    }

    /// True when the membership has no jumps.
    pub fn is_continuous(&self) -> bool {
        const INF: f64 = f64::INFINITY;
        match *self {
            Shape::Triangle { a, b, c } => (a < b || a == -INF) && (b < c || c == INF),
            Shape::Trapezoid { a, b, c, d } => (a < b || a == -INF) && (c < d || d == INF),
            Shape::Ramp { .. } | Shape::Gaussian { .. } => true,
            Shape::Rectangle { start, end } => start == -INF && end == INF,
            Shape::Discrete(ref xy) => xy.windows(2).all(|w| w[0].0 < w[1].0),
        }
    }

    /// An interval outside which the membership is 0 (possibly infinite).
    pub fn support(&self) -> (f64, f64) {
        const INF: f64 = f64::INFINITY;
        match *self {
            Shape::Triangle { a, c, .. } => (a, c),
            Shape::Trapezoid { a, d, .. } => (a, d),
            Shape::Ramp { start, end } => {
                if start < end {
                    (start, INF)
                } else if start > end {
                    (-INF, start)
                } else {
                    (start, start)
                }
            }
            Shape::Rectangle { start, end } => (start, end),
            Shape::Gaussian { .. } => (-INF, INF),
            Shape::Discrete(ref xy) => match (xy.first(), xy.last()) {
                (Some(f), Some(l)) => (
                    if f.1 == 0.0 { f.0 } else { -INF },
                    if l.1 == 0.0 { l.0 } else { INF },
                ),
                _ => (0.0, 0.0),
            },
        }
    }

    /// Push the abscissae where the membership has a kink or jump (finite ones only).
    pub fn kinks(&self, out: &mut Vec<f64>) {
        let mut push = |v: f64| {
            if v.is_finite() {
                out.push(v)
            }
        };
        match *self {
            Shape::Triangle { a, b, c } => {
                push(a);
                push(b);
                push(c)
            }
            Shape::Trapezoid { a, b, c, d } => {
                push(a);
                push(b);
                push(c);
                push(d)
            }
            Shape::Ramp { start, end } | Shape::Rectangle { start, end } => {
                push(start);
                push(end)
            }
            Shape::Gaussian { mean, .. } => push(mean),
            Shape::Discrete(ref xy) => xy.iter().for_each(|p| push(p.0)),
        }
    }

    /// Kinks of the set clipped at `level` (height 1): those of [`Shape::kinks`] that are not
    /// inside the flat top the clip makes (the clip corners come from
    /// [`Shape::level_crossings`]).
    pub fn kinks_clipped(&self, level: f64, out: &mut Vec<f64>) {
        if level >= 1.0 {
            return self.kinks(out);
        }
        let mut push = |v: f64| {
            if v.is_finite() {
                out.push(v)
            }
        };
        match *self {
            Shape::Triangle { a, c, .. } => {
                push(a);
                push(c)
            }
            Shape::Trapezoid { a, d, .. } => {
                push(a);
                push(d)
            }
            Shape::Ramp { start, .. } => push(start),
            _ => self.kinks(out),
        }
    }

    /// Push the abscissae where the membership (height 1) crosses `level` in (0, 1): the corners
    /// of a set clipped at that level (min implication).
    pub fn level_crossings(&self, level: f64, out: &mut Vec<f64>) {
        if !(level > 0.0 && level < 1.0) {
            return;
        }
        let mut push = |v: f64| {
            if v.is_finite() {
                out.push(v)
            }
        };
        match *self {
            Shape::Triangle { a, b, c } => {
                push(a + (b - a) * level);
                push(c - (c - b) * level)
            }
            Shape::Trapezoid { a, b, c, d } => {
                push(a + (b - a) * level);
                push(d - (d - c) * level)
            }
            Shape::Ramp { start, end } => push(start + (end - start) * level),
            Shape::Rectangle { .. } => {}
            Shape::Gaussian { mean, sd } => {
                let w = sd * (-2.0 * level.ln()).sqrt();
                push(mean - w);
                push(mean + w)
            }
            Shape::Discrete(ref xy) => {
                for w in xy.windows(2) {
                    let ((x0, y0), (x1, y1)) = (w[0], w[1]);
                    if (y0 - level) * (y1 - level) < 0.0 {
                        push(x0 + (x1 - x0) * (level - y0) / (y1 - y0));
                    }
                }
            }
        }
    }

    /// The parameters in FLL order (Discrete: x0 y0 x1 y1 ...).
    pub fn params(&self) -> Vec<f64> {
        match *self {
            Shape::Triangle { a, b, c } => vec![a, b, c],
            Shape::Trapezoid { a, b, c, d } => vec![a, b, c, d],
            Shape::Ramp { start, end } => vec![start, end],
            Shape::Rectangle { start, end } => vec![start, end],
            Shape::Gaussian { mean, sd } => vec![mean, sd],
            Shape::Discrete(ref xy) => xy.iter().flat_map(|&(x, y)| [x, y]).collect(),
        }
    }

    /// Build a shape from its FLL name and parameters; the second value is the height when
    /// one extra parameter was given. Errors name what was expected.
    pub fn from_fll(name: &str, p: &[f64]) -> Result<(Shape, f64), String> {
        let fixed = |n: usize| -> Result<f64, String> {
            match p.len() {
                l if l == n => Ok(1.0),
                l if l == n + 1 => Ok(p[n]),
                l => Err(format!(
                    "{name} takes {n} parameters (and an optional height), got {l}"
                )),
            }
        };
        let shape_h = match name {
            "Triangle" => {
                let h = fixed(3)?;
                if !(p[0] <= p[1] && p[1] <= p[2]) {
                    return Err(format!(
                        "Triangle needs a <= b <= c, got {} {} {}",
                        p[0], p[1], p[2]
                    ));
                }
                (
                    Shape::Triangle {
                        a: p[0],
                        b: p[1],
                        c: p[2],
                    },
                    h,
                )
            }
            "Trapezoid" => {
                let h = fixed(4)?;
                if !(p[0] <= p[1] && p[1] <= p[2] && p[2] <= p[3]) {
                    return Err(format!(
                        "Trapezoid needs a <= b <= c <= d, got {} {} {} {}",
                        p[0], p[1], p[2], p[3]
                    ));
                }
                (
                    Shape::Trapezoid {
                        a: p[0],
                        b: p[1],
                        c: p[2],
                        d: p[3],
                    },
                    h,
                )
            }
            "Ramp" => {
                let h = fixed(2)?;
                (
                    Shape::Ramp {
                        start: p[0],
                        end: p[1],
                    },
                    h,
                )
            }
            "Rectangle" => {
                let h = fixed(2)?;
                (
                    Shape::Rectangle {
                        start: p[0],
                        end: p[1],
                    },
                    h,
                )
            }
            "Gaussian" => {
                let h = fixed(2)?;
                if !(p[1] > 0.0 && p[1].is_finite()) {
                    return Err(format!(
                        "Gaussian needs a positive standard deviation, got {}",
                        p[1]
                    ));
                }
                (
                    Shape::Gaussian {
                        mean: p[0],
                        sd: p[1],
                    },
                    h,
                )
            }
            "Discrete" => {
                let (pts, h) = if p.len() % 2 == 1 {
                    (&p[..p.len() - 1], p[p.len() - 1])
                } else {
                    (p, 1.0)
                };
                if pts.len() < 2 {
                    return Err("Discrete needs at least one (x, y) pair".into());
                }
                let xy: Vec<(f64, f64)> = pts.chunks(2).map(|c| (c[0], c[1])).collect();
                if xy.windows(2).any(|w| w[1].0 < w[0].0) {
                    return Err("Discrete needs ascending x values".into());
                }
                if xy.iter().any(|&(x, y)| !x.is_finite() || !y.is_finite()) {
                    return Err("Discrete needs finite points".into());
                }
                (Shape::Discrete(xy), h)
            }
            other => {
                return Err(format!(
                    "term type '{other}' is not supported (supported: Triangle, Trapezoid, Ramp, \
                 Rectangle, Gaussian, Discrete)"
                ))
            }
        };
        if shape_h.0.params().iter().any(|v| v.is_nan()) || !shape_h.1.is_finite() {
            return Err(format!("{name}: parameters must not be nan"));
        }
        Ok(shape_h)
    }
}

fn discrete(xy: &[(f64, f64)], x: f64) -> f64 {
    let (Some(first), Some(last)) = (xy.first(), xy.last()) else {
        return 0.0;
    };
    if x <= first.0 {
        return first.1;
    }
    if x >= last.0 {
        return last.1;
    }
    // first index with xy[i].0 > x (exists, since x < last.0)
    let i = xy.partition_point(|p| p.0 <= x);
    let (x0, y0) = xy[i - 1];
    let (x1, y1) = xy[i];
    if x1 == x0 {
        y1
    } else {
        y0 + (y1 - y0) * (x - x0) / (x1 - x0)
    }
}
