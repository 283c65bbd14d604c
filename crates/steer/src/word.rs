//! Plans as words of constant-input flows (§3.3, §5.5): each flow holds one input g_i at ±1
//! for a duration; words in time order (first flow first, unlike the dissertation's
//! right-to-left compositions). Bracket motions (Eq 3.9 and its recursion), inverses (a
//! negative coordinate: reversed order, §3.3), and the two simplifications of §5.5.

use crate::free::Bracket;
use serde::Serialize;

/// One flow: input `field` (0-based generator index) held at sign(time) for |time|.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Flow {
    /// Generator index (0 = g1).
    pub field: usize,
    /// Signed time: the input is +1 for `time` > 0, −1 for `time` < 0, during |time|.
    pub time: f64,
}

impl Flow {
    /// A flow of g_{field+1} for signed time `time`.
    pub fn new(field: usize, time: f64) -> Self {
        Flow { field, time }
    }

    /// The input's sign, +1 or −1.
    pub fn sign(&self) -> f64 {
        if self.time < 0.0 {
            -1.0
        } else {
            1.0
        }
    }

    /// How long the input is held.
    pub fn duration(&self) -> f64 {
        self.time.abs()
    }
}

/// A word of flows in time order.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct FlowWord {
    /// The flows, first to last.
    pub flows: Vec<Flow>,
}

impl FlowWord {
    /// The empty word.
    pub fn new() -> Self {
        FlowWord { flows: Vec::new() }
    }

    /// A single flow.
    pub fn flow(field: usize, time: f64) -> Self {
        FlowWord {
            flows: vec![Flow::new(field, time)],
        }
    }

    /// From (field, signed time) pairs.
    pub fn from_pairs(p: &[(usize, f64)]) -> Self {
        FlowWord {
            flows: p.iter().map(|&(f, t)| Flow::new(f, t)).collect(),
        }
    }

    /// (field, signed time) pairs.
    pub fn pairs(&self) -> Vec<(usize, f64)> {
        self.flows.iter().map(|f| (f.field, f.time)).collect()
    }

    /// Number of flows.
    pub fn len(&self) -> usize {
        self.flows.len()
    }

    /// True when there are no flows.
    pub fn is_empty(&self) -> bool {
        self.flows.is_empty()
    }

    /// Total time Σ|t|.
    pub fn total_time(&self) -> f64 {
        self.flows.iter().map(|f| f.duration()).sum()
    }

    /// Append another word.
    pub fn extend(&mut self, other: &FlowWord) {
        self.flows.extend_from_slice(&other.flows);
    }

    /// Concatenation self · other.
    pub fn then(&self, other: &FlowWord) -> FlowWord {
        let mut w = self.clone();
        w.extend(other);
        w
    }

    /// The inverse motion: flows reversed in order and negated. For a commutator word
    /// a b a⁻¹ b⁻¹ this is b a b⁻¹ a⁻¹, the bracket taken in reversed order (§3.3).
    pub fn inverse(&self) -> FlowWord {
        FlowWord {
            flows: self
                .flows
                .iter()
                .rev()
                .map(|f| Flow::new(f.field, -f.time))
                .collect(),
        }
    }

    /// The commutator motion of two words, a, b, a⁻¹, b⁻¹ in time order (Eq 3.9): for words
    /// moving ε^p A and ε^q B it moves ε^{p+q} [A, B] + higher order (§5.5).
    pub fn commutator(a: &FlowWord, b: &FlowWord) -> FlowWord {
        let mut w = a.clone();
        w.extend(b);
        w.extend(&a.inverse());
        w.extend(&b.inverse());
        w
    }

    /// The two reductions of §5.5, applied until none applies: back-to-back flows of the same
    /// field merge into one of the summed signed time (same direction: twice the time;
    /// opposite: they cancel, wholly or in part); flows of |t| ≤ `tol` are dropped.
    pub fn simplified(&self, tol: f64) -> FlowWord {
        let mut out: Vec<Flow> = Vec::with_capacity(self.flows.len());
        for f in &self.flows {
            if f.time.abs() <= tol {
                continue;
            }
            match out.last_mut() {
                Some(last) if last.field == f.field => {
                    last.time += f.time;
                    if last.time.abs() <= tol {
                        out.pop();
                    }
                }
                _ => out.push(*f),
            }
        }
        FlowWord { flows: out }
    }
}

/// The bracket motion for `b` with every generator flow lasting `eps` (Eq 3.9 and its
/// recursion): a generator g_i is the flow (i, eps); [A, B] is the commutator of the motions
/// of A and B. It moves ε^{len b} b + higher-order brackets. Not simplified.
pub fn bracket_motion(b: &Bracket, eps: f64) -> FlowWord {
    match b {
        Bracket::Gen(i) => FlowWord::flow(*i, eps),
        Bracket::Br(l, r) => FlowWord::commutator(&bracket_motion(l, eps), &bracket_motion(r, eps)),
    }
}

/// The motion realising `coef · b` to leading order: each generator flow lasts
/// ε = |coef|^{1/len b}; a negative coefficient takes the inverse word (a generator: the input
/// at −1; a bracket: the reversed order, §3.3). Simplified by §5.5's reductions.
pub fn coordinate_motion(b: &Bracket, coef: f64) -> FlowWord {
    let len = b.len();
    if coef == 0.0 {
        return FlowWord::new();
    }
    if len == 1 {
        if let Bracket::Gen(i) = b {
            return FlowWord::flow(*i, coef);
        }
    }
    let eps = coef.abs().powf(1.0 / len as f64);
    let w = bracket_motion(b, eps);
    let w = if coef < 0.0 { w.inverse() } else { w };
    w.simplified(0.0)
}
