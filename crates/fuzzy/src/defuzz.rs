//! Defuzzifiers. The integral ones (centroid, bisector, maxima) work on the aggregated output
//! set *exactly*: the set is cut at every kink (term vertices, clip levels, crossings of two
//! activated sets, the sum reaching 1) and integrated piece by piece in closed form, instead of
//! sampling it as fuzzylite and scikit-fuzzy do. [`Defuzzifier::ClippedAreaCentroid`] is the
//! dissertation's per-rule method (Eq 3.30 as appendix C.11 computes it).

use crate::norm::{SNorm, TNorm};
use crate::term::Term;

/// How an output's fuzzy set becomes a crisp value.
#[derive(Debug, Clone, PartialEq)]
pub enum Defuzzifier {
    /// Centroid of the aggregated set, computed exactly. `resolution` is fuzzylite's sampling
    /// count, kept only so a `.fll` file round-trips.
    Centroid {
        /// fuzzylite's resolution (unused here).
        resolution: u32,
    },
    /// The abscissa splitting the aggregated set's area in half, exactly.
    Bisector {
        /// fuzzylite's resolution (unused here).
        resolution: u32,
    },
    /// Mean of the abscissae where the aggregated set is maximal (plateaus weighted by length).
    MeanOfMaximum {
        /// fuzzylite's resolution (unused here).
        resolution: u32,
    },
    /// Smallest abscissa where the aggregated set is maximal.
    SmallestOfMaximum {
        /// fuzzylite's resolution (unused here).
        resolution: u32,
    },
    /// Largest abscissa where the aggregated set is maximal.
    LargestOfMaximum {
        /// fuzzylite's resolution (unused here).
        resolution: u32,
    },
    /// Eq 3.30 as appendix C.11 (`fuzzy_ctlr.c`) computes it: every fired rule contributes the
    /// area of its clipped output set, ½h(s + s(1 − h)), placed at the *unclipped* set's
    /// centroid (the peak of an interior triangle, p ± s/3 of an exterior ramp); a rule whose
    /// strength equals the membership of `weight_input` is multiplied by `weight`;
    /// output = Σ w·area·c / Σ w·area. Output terms must be Triangles or Ramps.
    ClippedAreaCentroid {
        /// Index of the input whose strength is weighted (appendix C.11: the force).
        weight_input: Option<usize>,
        /// The weight w (appendix C.11: 1.0; §6.4.2 tried 1.5).
        weight: f64,
    },
}

impl Defuzzifier {
    /// The exact centroid with fuzzylite's default resolution recorded.
    pub fn centroid() -> Self {
        Defuzzifier::Centroid { resolution: 100 }
    }

    /// FLL class name (ours for the extension).
    pub fn fll_name(&self) -> &'static str {
        match self {
            Defuzzifier::Centroid { .. } => "Centroid",
            Defuzzifier::Bisector { .. } => "Bisector",
            Defuzzifier::MeanOfMaximum { .. } => "MeanOfMaximum",
            Defuzzifier::SmallestOfMaximum { .. } => "SmallestOfMaximum",
            Defuzzifier::LargestOfMaximum { .. } => "LargestOfMaximum",
            Defuzzifier::ClippedAreaCentroid { .. } => "ClippedAreaCentroid",
        }
    }

    /// Parse a short or FLL name (`centroid`, `bisector`, `mom`, `som`, `lom`,
    /// `clipped-area-centroid`, or the FLL class names).
    pub fn from_name(s: &str) -> Option<Self> {
        let r = 100;
        Some(match s {
            "centroid" | "Centroid" => Defuzzifier::Centroid { resolution: r },
            "bisector" | "Bisector" => Defuzzifier::Bisector { resolution: r },
            "mom" | "MeanOfMaximum" => Defuzzifier::MeanOfMaximum { resolution: r },
            "som" | "SmallestOfMaximum" => Defuzzifier::SmallestOfMaximum { resolution: r },
            "lom" | "LargestOfMaximum" => Defuzzifier::LargestOfMaximum { resolution: r },
            "clipped-area-centroid" | "ClippedAreaCentroid" => Defuzzifier::ClippedAreaCentroid {
                weight_input: None,
                weight: 1.0,
            },
            _ => return None,
        })
    }
}

/// One activated consequent: a term of an output shaped by a rule's degree.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Activated {
    /// Output variable index.
    pub output: usize,
    /// Term index within the output.
    pub term: usize,
    /// Activation degree (rule weight and consequent hedges applied).
    pub degree: f64,
    /// Implication operator of the rule's block.
    pub implication: TNorm,
    /// Flat rule index (over all blocks).
    pub rule: usize,
    /// True when the rule's strength came from the weighted input (ClippedAreaCentroid).
    pub weighted: bool,
}

/// One piece of the aggregated set on which it is smooth (linear when `linear`).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Piece {
    x0: f64,
    x1: f64,
    f0: f64,
    f1: f64,
    area: f64,
    moment: f64,
    linear: bool,
}

/// Reusable buffers of the exact integrator.
#[derive(Debug, Clone, Default)]
pub(crate) struct DefuzzBuf {
    pub(crate) acts: Vec<Activated>,
    pub(crate) bp: Vec<f64>,
    pub(crate) sub: Vec<f64>,
    pub(crate) ga: Vec<f64>,
    pub(crate) gb: Vec<f64>,
    pub(crate) pieces: Vec<Piece>,
}

impl DefuzzBuf {
    /// Buffers for at most `activated` activations of which at most `merged` remain after
    /// merging per term, terms with at most `kinks` kinks, and `smooth` when some output needs
    /// the Gauss–Legendre path (16 sub-pieces per interval).
    pub(crate) fn with_capacity(
        activated: usize,
        merged: usize,
        kinks: usize,
        smooth: bool,
    ) -> Self {
        let m = merged.max(1);
        let bp = 4 + m * (kinks + 2);
        let per_interval = 1 + m * (m - 1) / 2;
        let pieces = bp * per_interval + if smooth { bp * 32 } else { 0 };
        DefuzzBuf {
            acts: Vec::with_capacity(activated + 1),
            bp: Vec::with_capacity(bp),
            sub: Vec::with_capacity(per_interval + 2),
            ga: Vec::with_capacity(bp * m),
            gb: Vec::with_capacity(2 * m + 2),
            pieces: Vec::with_capacity(pieces),
        }
    }

    pub(crate) fn footprint(&self) -> usize {
        self.acts.capacity()
            + self.bp.capacity()
            + self.sub.capacity()
            + self.ga.capacity()
            + self.gb.capacity()
            + self.pieces.capacity()
    }
}

/// 8-point Gauss–Legendre nodes and weights on [-1, 1].
const GL_X: [f64; 8] = [
    -0.960_289_856_497_536_3,
    -0.796_666_477_413_626_7,
    -0.525_532_409_916_329,
    -0.183_434_642_495_649_8,
    0.183_434_642_495_649_8,
    0.525_532_409_916_329,
    0.796_666_477_413_626_7,
    0.960_289_856_497_536_3,
];
const GL_W: [f64; 8] = [
    0.101_228_536_290_376_26,
    0.222_381_034_453_374_47,
    0.313_706_645_877_887_3,
    0.362_683_783_378_362,
    0.362_683_783_378_362,
    0.313_706_645_877_887_3,
    0.222_381_034_453_374_47,
    0.101_228_536_290_376_26,
];

/// The aggregated set of one output: its activated terms (already filtered to the output).
struct Set<'a> {
    terms: &'a [Term],
    acts: &'a [Activated],
    agg: SNorm,
}

impl Set<'_> {
    #[inline]
    fn each(&self) -> std::slice::Iter<'_, Activated> {
        self.acts.iter()
    }

    #[inline]
    fn implied(&self, a: &Activated, x: f64) -> f64 {
        let mu = self.terms.get(a.term).map_or(0.0, |t| t.membership(x));
        a.implication.apply(mu, a.degree)
    }

    /// The aggregated membership at `x` (fuzzylite's fold from 0).
    #[inline]
    fn value(&self, x: f64) -> f64 {
        self.each()
            .fold(0.0, |acc, a| self.agg.apply(acc, self.implied(a, x)))
    }

    fn gl(&self, a: f64, b: f64) -> (f64, f64) {
        let (c, h) = (0.5 * (a + b), 0.5 * (b - a));
        let (mut ar, mut mo) = (0.0, 0.0);
        for k in 0..8 {
            let x = c + h * GL_X[k];
            let f = self.value(x);
            ar += GL_W[k] * f;
            mo += GL_W[k] * f * x;
        }
        (ar * h, mo * h)
    }
}

fn linear_piece(x0: f64, x1: f64, f0: f64, f1: f64) -> Piece {
    let l = x1 - x0;
    Piece {
        x0,
        x1,
        f0,
        f1,
        area: 0.5 * l * (f0 + f1),
        moment: l * (f0 * (2.0 * x0 + x1) + f1 * (x0 + 2.0 * x1)) / 6.0,
        linear: true,
    }
}

/// Cut the aggregated set into smooth pieces over `[lo, hi]`.
fn build_pieces(
    set: &Set<'_>,
    lo: f64,
    hi: f64,
    bp: &mut Vec<f64>,
    sub: &mut Vec<f64>,
    ga: &mut Vec<f64>,
    gb: &mut Vec<f64>,
    pieces: &mut Vec<Piece>,
) {
    let (terms, agg) = (set.terms, set.agg);
    bp.clear();
    pieces.clear();
    let mut linear = agg.preserves_linearity();
    let mut smooth_terms = true;
    // the set is 0 outside the union of the activated terms' supports
    let (mut slo, mut shi) = (f64::INFINITY, f64::NEG_INFINITY);
    gb.clear(); // supports, [u0, v0, u1, v1, ...], for the continuous path below
    for a in set.each() {
        let (u, v) = terms.get(a.term).map_or((0.0, 0.0), |t| t.shape.support());
        slo = slo.min(u);
        shi = shi.max(v);
        gb.push(u);
        gb.push(v);
    }
    let (lo, hi) = (lo.max(slo), hi.min(shi));
    if lo >= hi || lo.is_nan() || hi.is_nan() {
        return;
    }
    bp.push(lo);
    bp.push(hi);
    for a in set.each() {
        let Some(t) = terms.get(a.term) else { continue };
        smooth_terms &= t.shape.is_piecewise_linear();
        linear &= matches!(a.implication, TNorm::Minimum | TNorm::AlgebraicProduct);
        if a.implication == TNorm::Minimum && t.height > 0.0 {
            t.shape.kinks_clipped(a.degree / t.height, bp);
            t.shape.level_crossings(a.degree / t.height, bp);
        } else {
            t.shape.kinks(bp);
        }
    }
    linear &= smooth_terms;
    bp.retain(|&x| x >= lo && x <= hi);
    sort_small(bp);
    let eps = 1e-12 * (hi - lo);
    bp.dedup_by(|b, a| (*b - *a).abs() <= eps);

    let n_act = set.acts.len();
    // continuous sets: evaluate every activated set once at every breakpoint
    let continuous = linear
        && set
            .each()
            .all(|a| terms.get(a.term).is_some_and(|t| t.shape.is_continuous()));
    if continuous {
        ga.clear();
        for &x in bp.iter() {
            for (i, act) in set.each().enumerate() {
                // a continuous set is 0 at and outside its support's ends
                let (u, v) = (gb[2 * i], gb[2 * i + 1]);
                ga.push(if x <= u || x >= v {
                    0.0
                } else {
                    set.implied(act, x)
                });
            }
        }
    }
    for w in 0..bp.len().saturating_sub(1) {
        let (a, b) = (bp[w], bp[w + 1]);
        if b <= a {
            continue;
        }
        if continuous {
            let (va, vb) = ga.split_at(n_act * (w + 1));
            let va = &va[n_act * w..];
            let vb = &vb[..n_act];
            linear_interval(a, b, va, vb, agg, sub, pieces);
        } else if linear {
            // every activated set is linear on [a, b]: get its end values from two interior
            // points (robust to jumps at the ends), then cut where the fold has kinks.
            let l = b - a;
            ga.clear();
            gb.clear();
            for act in set.each() {
                let v1 = set.implied(act, a + 0.25 * l);
                let v3 = set.implied(act, a + 0.75 * l);
                ga.push(1.5 * v1 - 0.5 * v3);
                gb.push(1.5 * v3 - 0.5 * v1);
            }
            linear_interval(a, b, ga, gb, agg, sub, pieces);
        } else {
            let n = if smooth_terms { 4 } else { 16 };
            let step = (b - a) / n as f64;
            for k in 0..n {
                let x0 = a + step * k as f64;
                let x1 = if k + 1 == n { b } else { x0 + step };
                let mut cuts = [x0, x1, x1];
                let mut m = 2;
                if agg == SNorm::Maximum {
                    if let Some(xc) = crossing(set, x0, x1) {
                        cuts = [x0, xc, x1];
                        m = 3;
                    }
                }
                for c in 0..m - 1 {
                    let (u, v) = (cuts[c], cuts[c + 1]);
                    if v <= u {
                        continue;
                    }
                    let (area, moment) = set.gl(u, v);
                    pieces.push(Piece {
                        x0: u,
                        x1: v,
                        f0: set.value(u),
                        f1: set.value(v),
                        area,
                        moment,
                        linear: false,
                    });
                }
            }
        }
    }
}

/// One interval on which every activated set is linear, with end values `ga`, `gb`: cut it
/// where the aggregation has kinks (two sets cross under max, the sum reaches 1 under the
/// bounded sum) and integrate each linear part exactly.
fn linear_interval(
    a: f64,
    b: f64,
    ga: &[f64],
    gb: &[f64],
    agg: SNorm,
    sub: &mut Vec<f64>,
    pieces: &mut Vec<Piece>,
) {
    if ga.iter().chain(gb).all(|&v| v <= 0.0) {
        return; // nothing here
    }
    let l = b - a;
    sub.clear();
    sub.push(0.0);
    sub.push(1.0);
    match agg {
        SNorm::Maximum => {
            for i in 0..ga.len() {
                for j in i + 1..ga.len() {
                    let (da, db) = (ga[i] - ga[j], gb[i] - gb[j]);
                    if da * db < 0.0 {
                        sub.push(da / (da - db));
                    }
                }
            }
        }
        SNorm::BoundedSum => {
            let (sa, sb) = (ga.iter().sum::<f64>() - 1.0, gb.iter().sum::<f64>() - 1.0);
            if sa * sb < 0.0 {
                sub.push(sa / (sa - sb));
            }
        }
        _ => {}
    }
    sort_small(sub);
    let fold = |t: f64| {
        let it = ga.iter().zip(gb.iter()).map(|(&u, &v)| u + (v - u) * t);
        match agg {
            SNorm::Maximum => it.fold(0.0, f64::max),
            SNorm::UnboundedSum => it.sum(),
            _ => it.fold(0.0, |acc, g| agg.apply(acc, g)),
        }
    };
    if sub.len() == 2 {
        // no kink inside: one linear piece
        pieces.push(linear_piece(a, b, fold(0.0).max(0.0), fold(1.0).max(0.0)));
        return;
    }
    for k in 0..sub.len() - 1 {
        let (t0, t1) = (sub[k], sub[k + 1]);
        if t1 <= t0 {
            continue;
        }
        let (x0, x1) = (a + l * t0, a + l * t1);
        let (f0, f1) = (fold(t0).max(0.0), fold(t1).max(0.0));
        pieces.push(linear_piece(x0, x1, f0, f1));
    }
}

/// Where the dominant activated set changes on (x0, x1), by bisection (non-linear sets only).
fn crossing(set: &Set<'_>, x0: f64, x1: f64) -> Option<f64> {
    let argmax = |x: f64| {
        let mut best = (usize::MAX, f64::NEG_INFINITY);
        for (i, a) in set.each().enumerate() {
            let v = set.implied(a, x);
            if v > best.1 {
                best = (i, v);
            }
        }
        best.0
    };
    let (ia, ib) = (argmax(x0), argmax(x1));
    if ia == ib {
        return None;
    }
    let (mut l, mut r) = (x0, x1);
    for _ in 0..60 {
        let m = 0.5 * (l + r);
        if argmax(m) == ia {
            l = m;
        } else {
            r = m;
        }
    }
    Some(0.5 * (l + r))
}

/// Defuzzify the activated sets of `output`. `None` means nothing to defuzzify (no rule fired or
/// the set has no area / no positive maximum), for the caller's no-fire policy.
pub(crate) fn defuzzify(
    def: &Defuzzifier,
    terms: &[Term],
    acts: &[Activated],
    output: usize,
    agg: SNorm,
    range: (f64, f64),
    buf: &mut DefuzzBuf,
) -> Option<f64> {
    if !acts.iter().any(|a| a.output == output && a.degree > 0.0) {
        return None;
    }
    if let Defuzzifier::ClippedAreaCentroid { weight, .. } = *def {
        return clipped_area_centroid(terms, acts, output, weight);
    }
    let (lo, hi) = range;
    let DefuzzBuf {
        acts: mine,
        bp,
        sub,
        ga,
        gb,
        pieces,
    } = buf;
    // this output's activations; under max aggregation one per (term, implication) suffices:
    // max_r I(h_r, mu) = I(max_r h_r, mu) for min and product implication
    mine.clear();
    let merge = agg == SNorm::Maximum;
    for a in acts.iter().filter(|a| a.output == output && a.degree > 0.0) {
        let same = if merge && matches!(a.implication, TNorm::Minimum | TNorm::AlgebraicProduct) {
            mine.iter_mut()
                .find(|m| m.term == a.term && m.implication == a.implication)
        } else {
            None
        };
        match same {
            Some(m) => m.degree = m.degree.max(a.degree),
            None => mine.push(*a),
        }
    }
    let set = Set {
        terms,
        acts: mine,
        agg,
    };
    build_pieces(&set, lo, hi, bp, sub, ga, gb, pieces);
    let pieces = &*pieces;
    let (area, moment) = pieces
        .iter()
        .fold((0.0, 0.0), |(a, m), p| (a + p.area, m + p.moment));
    match *def {
        Defuzzifier::Centroid { .. } => (area > 0.0).then(|| (moment / area).clamp(lo, hi)),
        Defuzzifier::Bisector { .. } => {
            if area <= 0.0 {
                return None;
            }
            bisector(pieces, &set, 0.5 * area)
        }
        Defuzzifier::MeanOfMaximum { .. }
        | Defuzzifier::SmallestOfMaximum { .. }
        | Defuzzifier::LargestOfMaximum { .. } => maxima(def, pieces),
        Defuzzifier::ClippedAreaCentroid { .. } => None,
    }
}

/// Insertion sort: the breakpoint lists are short (tens), where this beats the general sort.
fn sort_small(v: &mut [f64]) {
    for i in 1..v.len() {
        let x = v[i];
        let mut j = i;
        while j > 0 && v[j - 1] > x {
            v[j] = v[j - 1];
            j -= 1;
        }
        v[j] = x;
    }
}

fn bisector(pieces: &[Piece], set: &Set<'_>, half: f64) -> Option<f64> {
    let mut acc = 0.0;
    for p in pieces {
        if acc + p.area >= half && p.area > 0.0 {
            let target = half - acc;
            if p.linear {
                // ∫_{x0}^{x0+u} (f0 + s t) dt = f0 u + s u²/2 = target, stable root.
                let s = (p.f1 - p.f0) / (p.x1 - p.x0);
                let disc = (p.f0 * p.f0 + 2.0 * s * target).max(0.0);
                let den = p.f0 + disc.sqrt();
                let u = if den > 0.0 { 2.0 * target / den } else { 0.0 };
                return Some((p.x0 + u).clamp(p.x0, p.x1));
            }
            let (mut l, mut r) = (p.x0, p.x1);
            for _ in 0..60 {
                let m = 0.5 * (l + r);
                if set.gl(p.x0, m).0 < target {
                    l = m;
                } else {
                    r = m;
                }
            }
            return Some(0.5 * (l + r));
        }
        acc += p.area;
    }
    pieces.last().map(|p| p.x1)
}

fn maxima(def: &Defuzzifier, pieces: &[Piece]) -> Option<f64> {
    let ymax = pieces.iter().fold(0.0f64, |m, p| m.max(p.f0).max(p.f1));
    if ymax <= 0.0 {
        return None;
    }
    let tol = 1e-12 * ymax.max(1.0);
    let at_max = |y: f64| y >= ymax - tol;
    let (mut smallest, mut largest) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut plat_len, mut plat_mom) = (0.0, 0.0);
    let (mut pts_sum, mut pts_n, mut last_pt) = (0.0, 0usize, f64::NAN);
    for p in pieces {
        for (x, y) in [(p.x0, p.f0), (p.x1, p.f1)] {
            if at_max(y) {
                smallest = smallest.min(x);
                largest = largest.max(x);
                if x != last_pt {
                    pts_sum += x;
                    pts_n += 1;
                    last_pt = x;
                }
            }
        }
        if at_max(p.f0) && at_max(p.f1) {
            let l = p.x1 - p.x0;
            plat_len += l;
            plat_mom += l * 0.5 * (p.x0 + p.x1);
        }
    }
    match def {
        Defuzzifier::SmallestOfMaximum { .. } => Some(smallest),
        Defuzzifier::LargestOfMaximum { .. } => Some(largest),
        _ if plat_len > 0.0 => Some(plat_mom / plat_len),
        _ if pts_n > 0 => Some(pts_sum / pts_n as f64),
        _ => None,
    }
}

/// Eq 3.30 / appendix C.11: Σ w·A_j·c_j / Σ w·A_j with A_j = ½h(s + s(1 − h)).
fn clipped_area_centroid(
    terms: &[Term],
    acts: &[Activated],
    output: usize,
    weight: f64,
) -> Option<f64> {
    let (mut num, mut den) = (0.0, 0.0);
    for a in acts.iter().filter(|a| a.output == output) {
        let h = a.degree.clamp(0.0, 1.0);
        if h == 0.0 {
            continue;
        }
        let Some((s, c)) = terms.get(a.term).and_then(|t| span_centroid(&t.shape)) else {
            continue;
        };
        // §3.10: the clipped set is a trapezoid of base s, top s(1 − h), height h.
        let area = 0.5 * h * (s + s * (1.0 - h));
        let w = if a.weighted { weight } else { 1.0 };
        num += w * area * c;
        den += w * area;
    }
    (den > 0.0).then(|| num / den)
}

/// Span and unclipped centroid of a dissertation-style set (§3.10): the peak of an interior
/// triangle ((a + b + c)/3, which is the peak when isosceles), p ± s/3 of an exterior ramp.
pub(crate) fn span_centroid(shape: &crate::term::Shape) -> Option<(f64, f64)> {
    use crate::term::Shape;
    match *shape {
        Shape::Triangle { a, b, c } if a.is_finite() && c.is_finite() => {
            Some((c - a, (a + b + c) / 3.0))
        }
        Shape::Ramp { start, end } if start != end => {
            Some(((end - start).abs(), end + (start - end) / 3.0))
        }
        _ => None,
    }
}
