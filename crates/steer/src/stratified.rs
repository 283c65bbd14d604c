//! Stratified motion planning (Goodwine; §2.2.3, §3.4, §3.8.3, Eq 3.10–3.11, [GB02]): systems
//! with intermittent contact as data, the strata-decoupling test, planning on the lowest stratum
//! with fields borrowed from the higher ones (SUPCI, [`crate::supci`]), and the expansion of a
//! plan into a gait of stratum visits that is executed on the full state.
//!
//! A stratified system lives on a state space M ⊂ Rⁿ. Each *contact* k has a gap function
//! φ_k(x) (holding when φ_k = 0). A *stratum* S is the set where a given set of contacts holds
//! (§3.8.3: a submanifold, of dimension n − rank ∂φ/∂x); on it the system has its own fields
//! g_{S,j}. The *lowest* stratum holds the most contacts (S_12 of Fig 3.2). A higher stratum is
//! entered from the lowest one by its *transition* fields (one per released contact: lift that
//! finger) and left by their reverses (put it down): the flows of Eq 3.10
//! φ^{−τ} ∘ φ^{g_{S,j}} ∘ φ^{τ}.
//!
//! Strata decoupling (Eq 3.10 → 3.11): if every transition τ of S commutes with every field of
//! S, [τ, g_{S,j}] = 0, then φ^{−τ}_t ∘ φ^{g}_s ∘ φ^{τ}_t = φ^{g}_s (the flows interchange, the
//! lift and the put-down cancel), so g_{S,j} acts on the lowest stratum as if it were one of its
//! own fields; for the result to stay on the lowest stratum g_{S,j} must also be tangent to it
//! (L_g φ_k = 0 for the lowest stratum's contacts). [`StratifiedSystem::decoupling`] checks
//! both, exactly (symbolic brackets, `lie::field::Field::bracket`) where the expressions
//! simplify to zero and numerically at probe points of the lowest stratum otherwise, and checks
//! that each transition really breaks its contact and keeps the others. When the test passes,
//! [`StratifiedSystem::plan`] builds the lowest stratum's extended system (its own fields and
//! the borrowed ones, in reduced coordinates), steers on it with SUPCI, and expands the plan's
//! flows into stratum visits ([`Gait`]); executing the gait on the full state reproduces the
//! lowest-stratum plan's end state (Eq 3.11).
//!
//! File format (TOML; `crates/steer/systems/gripper.toml`, `two-robot.toml`):
//! ```toml
//! name = "gripper"
//! state = ["x", "y", "theta", "s1", "s2", "h1", "h2"]
//! bottom = "S12"                  # optional: default the stratum with the most contacts
//! probes = [[0, 0, 0, 1, 2, 0, 0]] # optional points of the lowest stratum for numeric checks
//! [params]
//! R = 1.0
//! [gait]
//! lift_time = 0.25                # how long each transition flows
//! [[contact]]
//! name = "finger 1"
//! gap = "h1"                      # holds where the gap is 0
//! [[stratum]]
//! name = "S1"
//! contacts = ["finger 1"]
//! transitions = [{ name = "lift finger 2", components = ["0", "0", "0", "0", "0", "0", "1"] }]
//! [[stratum.field]]
//! name = "pivot about finger 1"
//! components = ["R*sin(theta + s1)", "-R*cos(theta + s1)", "1", "0", "0", "0", "0"]
//! ```
//! Planning needs the lowest stratum's contacts to be coordinate contacts (the gap is one state
//! variable), so that the lowest stratum has the chart "the other variables".

use std::collections::BTreeMap;
use std::sync::Arc;

use lie::expr::{parse, Expr};
use lie::field::Field;
use lie::system::System;
use serde::{Deserialize, Serialize};

use crate::error::{invalid, SteerError};
use crate::exec::{execute, ExecOptions, Execution};
use crate::lie_system::LieSystem;
use crate::supci::{steer, SteerOptions, SteerReport};
use crate::word::{Flow, FlowWord};

/// The built-in stratified systems (the same files users can copy).
const BUILTIN: &[(&str, &str)] = &[
    ("gripper", include_str!("../systems/gripper.toml")),
    ("two-robot", include_str!("../systems/two-robot.toml")),
];

/// A field is zero at a probe when every component is below this (relative to the scale of the
/// fields involved, at least 1).
const NUMERIC_ZERO: f64 = 1e-9;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileField {
    name: Option<String>,
    components: Vec<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileContact {
    name: String,
    gap: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileStratum {
    name: String,
    #[serde(default)]
    contacts: Vec<String>,
    #[serde(default)]
    transitions: Vec<FileField>,
    #[serde(default)]
    field: Vec<FileField>,
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct FileGait {
    lift_time: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileSystem {
    name: Option<String>,
    description: Option<String>,
    state: Vec<String>,
    bottom: Option<String>,
    probes: Option<Vec<Vec<f64>>>,
    #[serde(default)]
    params: BTreeMap<String, f64>,
    #[serde(default)]
    gait: FileGait,
    #[serde(default)]
    contact: Vec<FileContact>,
    #[serde(default)]
    stratum: Vec<FileStratum>,
}

/// A named vector field on the full state (symbolic, exact brackets).
#[derive(Debug, Clone)]
pub struct NamedField {
    /// Its name ("pivot about finger 1").
    pub name: String,
    /// The field.
    pub field: Arc<Field>,
}

/// A contact: holds where its gap φ(x) is zero (§3.8.3).
#[derive(Debug, Clone)]
pub struct Contact {
    /// Its name.
    pub name: String,
    /// The gap function φ.
    pub gap: Expr,
    /// The gap as written.
    pub gap_text: String,
    /// The state variable the gap is, if it is one (a coordinate contact).
    pub coordinate: Option<usize>,
}

/// A stratum: which contacts hold, its fields, and how it is entered from the lowest stratum.
#[derive(Debug, Clone)]
pub struct Stratum {
    /// Its name ("S12").
    pub name: String,
    /// Indices of the contacts that hold on it.
    pub contacts: Vec<usize>,
    /// Its vector fields g_{S,j} (Eq 3.10).
    pub fields: Vec<NamedField>,
    /// Transition fields from the lowest stratum (one per released contact), in lift order.
    pub transitions: Vec<NamedField>,
}

/// A stratified system (§3.4, §3.8.3, [GB02]).
#[derive(Debug, Clone)]
pub struct StratifiedSystem {
    name: String,
    description: String,
    state: Vec<String>,
    param_names: Vec<String>,
    param_values: Vec<f64>,
    contacts: Vec<Contact>,
    strata: Vec<Stratum>,
    bottom: usize,
    lift_time: f64,
    probes: Vec<Vec<f64>>,
}

/// What a decoupling check is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CheckKind {
    /// [τ, g] = 0 for a transition τ and a field g of the same stratum (Eq 3.10 → 3.11).
    Commutes,
    /// L_g φ_k = 0: the stratum's field g keeps contact k of the lowest stratum.
    Tangent,
    /// L_τ φ_k ≠ 0: the transition τ breaks the contact k it releases.
    Breaks,
    /// L_τ φ_k = 0: the transition τ keeps a contact k that the stratum holds.
    Keeps,
}

/// One check of the decoupling test.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Check {
    /// The stratum.
    pub stratum: String,
    /// What is checked.
    pub kind: CheckKind,
    /// The label: `[lift finger 2, pivot about finger 1]`, `L(slide finger 1) gap(finger 1)`.
    pub label: String,
    /// Whether the condition holds.
    pub holds: bool,
    /// Whether it was decided symbolically (the expression simplified to zero, or a nonzero
    /// constant) rather than at the probe points.
    pub exact: bool,
    /// The bracket or derivative as expressions (state and parameter names).
    pub expression: Vec<String>,
    /// Largest absolute value over the probe points.
    pub max_abs: f64,
}

/// The decoupling test's result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Decoupling {
    /// The system.
    pub system: String,
    /// The lowest stratum.
    pub bottom: String,
    /// Whether every check holds: planning on the lowest stratum with borrowed fields is valid.
    pub decoupled: bool,
    /// Every check.
    pub checks: Vec<Check>,
    /// The labels of the failing checks (stratum: label).
    pub failures: Vec<String>,
    /// Strata whose fields are borrowed (those with transitions), in order.
    pub borrowed_from: Vec<String>,
    /// Dimension of every stratum at the first probe point (n − rank of its gaps' gradients).
    pub dimensions: Vec<(String, usize)>,
}

/// Where a field of the lowest stratum's extended system comes from.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Origin {
    /// Stratum index.
    pub stratum: usize,
    /// Field index within the stratum.
    pub field: usize,
}

/// The lowest stratum's extended system: its own fields and the borrowed ones, in the reduced
/// coordinates (the state without the lowest stratum's gap variables), as a steerable system.
#[derive(Debug)]
pub struct Reduced {
    /// The steerable system (exact brackets).
    pub system: LieSystem,
    /// Indices (in the full state) of the reduced state's variables.
    pub keep: Vec<usize>,
    /// Where each generator g1.. comes from.
    pub origins: Vec<Origin>,
    /// Generator names ("turn with both fingers (S12)").
    pub names: Vec<String>,
}

/// One flow of a gait on the full state.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GaitFlow {
    /// What flows ("lift finger 2", "pivot about finger 1", "−lift finger 2").
    pub label: String,
    /// Signed time (negative: the field reversed).
    pub time: f64,
    /// Index into the full system's field list ([`StratifiedSystem::full_system`]).
    pub field: usize,
    /// Whether it is a transition (lift or put down) rather than a motion on a stratum.
    pub transition: bool,
}

/// One stratum visit: lifts, motions on the stratum, put-downs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Visit {
    /// The stratum visited.
    pub stratum: String,
    /// Its flows in time order.
    pub flows: Vec<GaitFlow>,
}

/// A plan expanded into stratum visits (Eq 3.10 read from right to left).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Gait {
    /// The visits in order.
    pub visits: Vec<Visit>,
}

impl Gait {
    /// The sequence of strata the system is on: the lowest stratum between visits, e.g.
    /// `S12, S1, S12, S2, S12`.
    pub fn strata_sequence(&self, bottom: &str) -> Vec<String> {
        let mut seq = vec![bottom.to_string()];
        for v in &self.visits {
            if seq.last().map(String::as_str) != Some(v.stratum.as_str()) {
                seq.push(v.stratum.clone());
            }
            if v.stratum != bottom {
                seq.push(bottom.to_string());
            }
        }
        seq
    }

    /// All flows in order, as a word over the full system's fields.
    pub fn word(&self) -> FlowWord {
        let mut w = FlowWord::new();
        for v in &self.visits {
            for f in &v.flows {
                w.flows.push(Flow::new(f.field, f.time));
            }
        }
        w
    }

    /// Number of visits of strata other than `bottom` (lift/put-down pairs per contact).
    pub fn higher_visits(&self, bottom: &str) -> usize {
        self.visits.iter().filter(|v| v.stratum != bottom).count()
    }
}

/// A stratified plan: the test, the lowest-stratum SUPCI report, its gait, the gait executed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StratifiedPlan {
    /// The decoupling test.
    pub decoupling: Decoupling,
    /// Generator names of the lowest stratum's extended system (g1, g2, … in order).
    pub generators: Vec<String>,
    /// SUPCI on the lowest stratum (reduced coordinates).
    pub report: SteerReport,
    /// The plan as stratum visits.
    pub gait: Gait,
    /// The stratum sequence.
    pub strata: Vec<String>,
    /// The gait executed on the full state.
    pub execution: Execution,
    /// The full state at the end of the gait.
    pub final_state: Vec<f64>,
    /// Distance between the gait's end (reduced coordinates) and the lowest-stratum plan's end.
    pub gait_mismatch: f64,
    /// Largest |gap| of the lowest stratum's contacts at the end of the gait (0: back in
    /// contact).
    pub final_gap: f64,
    /// Smallest |gap| of a released contact while its finger was lifted (after the lift and
    /// before the put-down).
    pub min_clearance: Option<f64>,
    /// Distance from the gait's end to the goal (reduced coordinates).
    pub error: f64,
}

fn sys_err(origin: &str, msg: impl Into<String>) -> SteerError {
    SteerError::Stratified(format!("{origin}: {}", msg.into()))
}

/// An error if `name` is among `seen` (a `what` declared twice).
fn unique<'a>(
    origin: &str,
    what: &str,
    name: &str,
    mut seen: impl Iterator<Item = &'a String>,
) -> Result<(), SteerError> {
    if seen.any(|n| n == name) {
        return Err(sys_err(
            origin,
            format!("{what} '{name}' is declared twice"),
        ));
    }
    Ok(())
}

/// Variables substituted (`Some(e)`) or renumbered (`Var(j) → Var(map[j])`).
fn substitute(e: &Expr, with: &dyn Fn(usize) -> Expr) -> Expr {
    match e {
        Expr::Var(i) => with(*i),
        Expr::Num(_) | Expr::Par(_) => e.clone(),
        Expr::Add(ts) => Expr::sum(ts.iter().map(|t| substitute(t, with)).collect()),
        Expr::Mul(fs) => Expr::product(fs.iter().map(|f| substitute(f, with)).collect()),
        Expr::Pow(b, n) => substitute(b, with).powi(*n),
        Expr::Fun(f, a) => Expr::func(*f, substitute(a, with)),
    }
}

/// L_g φ = Σ_j ∂φ/∂x_j g_j.
fn lie_derivative(phi: &Expr, g: &Field) -> Expr {
    let terms = g
        .components()
        .iter()
        .enumerate()
        .filter(|(j, c)| !c.is_zero() && phi.depends_on(*j))
        .map(|(j, c)| phi.diff(j) * c.clone())
        .collect();
    Expr::sum(terms)
}

impl StratifiedSystem {
    /// The names of the built-in stratified systems.
    pub fn builtin_names() -> Vec<&'static str> {
        BUILTIN.iter().map(|(n, _)| *n).collect()
    }

    /// The TOML text of a built-in.
    pub fn builtin_toml(name: &str) -> Option<&'static str> {
        BUILTIN.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
    }

    /// A built-in by name (`gripper`, `two-robot`).
    pub fn builtin(name: &str) -> Result<Self, SteerError> {
        let text = Self::builtin_toml(name).ok_or_else(|| {
            invalid(
                format!("stratified system '{name}'"),
                format!(
                    "a built-in ({}) or a TOML file",
                    Self::builtin_names().join(", ")
                ),
            )
        })?;
        Self::from_toml_str(text, name)
    }

    /// A built-in name or a path to a TOML file.
    pub fn load(name_or_path: &str) -> Result<Self, SteerError> {
        if Self::builtin_toml(name_or_path).is_some() {
            return Self::builtin(name_or_path);
        }
        let text = std::fs::read_to_string(name_or_path).map_err(|e| {
            invalid(
                format!("cannot read '{name_or_path}': {e}"),
                format!(
                    "a built-in ({}) or a readable TOML file",
                    Self::builtin_names().join(", ")
                ),
            )
        })?;
        Self::from_toml_str(&text, name_or_path)
    }

    /// Parse the file format (module docs); `origin` names the text in messages.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Self, SteerError> {
        let f: FileSystem = toml::from_str(text).map_err(|e| sys_err(origin, e.to_string()))?;
        let n = f.state.len();
        if n == 0 {
            return Err(sys_err(
                origin,
                "the state list is empty (expected variable names)",
            ));
        }
        let param_names: Vec<String> = f.params.keys().cloned().collect();
        let param_values: Vec<f64> = f.params.values().copied().collect();
        if param_values.iter().any(|v| !v.is_finite()) {
            return Err(sys_err(origin, "a parameter is not finite"));
        }
        let parse_expr = |s: &str, what: &str| -> Result<Expr, SteerError> {
            parse(s, &f.state, &param_names)
                .map_err(|e| sys_err(origin, format!("{what} '{s}': {e}")))
        };
        let parse_field = |ff: &FileField, what: &str| -> Result<NamedField, SteerError> {
            let name = ff.name.clone().unwrap_or_else(|| what.to_string());
            if ff.components.len() != n {
                return Err(sys_err(
                    origin,
                    format!(
                        "field '{name}' has {} components, expected {n} ({})",
                        ff.components.len(),
                        f.state.join(", ")
                    ),
                ));
            }
            let comps = ff
                .components
                .iter()
                .map(|c| parse_expr(c, &format!("field '{name}'")))
                .collect::<Result<Vec<_>, _>>()?;
            Ok(NamedField {
                name,
                field: Arc::new(Field::new(comps, param_values.clone())),
            })
        };
        let mut contacts = Vec::with_capacity(f.contact.len());
        for c in &f.contact {
            let gap = parse_expr(&c.gap, &format!("gap of contact '{}'", c.name))?;
            let coordinate = match gap {
                Expr::Var(i) => Some(i),
                _ => None,
            };
            unique(
                origin,
                "contact",
                &c.name,
                contacts.iter().map(|k: &Contact| &k.name),
            )?;
            contacts.push(Contact {
                name: c.name.clone(),
                gap,
                gap_text: c.gap.clone(),
                coordinate,
            });
        }
        if f.stratum.is_empty() {
            return Err(sys_err(
                origin,
                "no [[stratum]] given (expected at least the lowest one)",
            ));
        }
        let mut strata = Vec::with_capacity(f.stratum.len());
        for s in &f.stratum {
            let mut cs = Vec::new();
            for c in &s.contacts {
                let k = contacts.iter().position(|k| &k.name == c).ok_or_else(|| {
                    sys_err(
                        origin,
                        format!(
                            "stratum '{}' names contact '{c}'; declared contacts: {}",
                            s.name,
                            contacts
                                .iter()
                                .map(|k| k.name.as_str())
                                .collect::<Vec<_>>()
                                .join(", ")
                        ),
                    )
                })?;
                cs.push(k);
            }
            cs.sort_unstable();
            cs.dedup();
            let fields = s
                .field
                .iter()
                .enumerate()
                .map(|(j, ff)| parse_field(ff, &format!("{} field {}", s.name, j + 1)))
                .collect::<Result<Vec<_>, _>>()?;
            let transitions = s
                .transitions
                .iter()
                .enumerate()
                .map(|(j, ff)| parse_field(ff, &format!("{} transition {}", s.name, j + 1)))
                .collect::<Result<Vec<_>, _>>()?;
            unique(
                origin,
                "stratum",
                &s.name,
                strata.iter().map(|t: &Stratum| &t.name),
            )?;
            strata.push(Stratum {
                name: s.name.clone(),
                contacts: cs,
                fields,
                transitions,
            });
        }
        let bottom = match &f.bottom {
            Some(b) => strata.iter().position(|s| &s.name == b).ok_or_else(|| {
                sys_err(origin, format!("bottom = '{b}' is not a declared stratum"))
            })?,
            None => strata
                .iter()
                .enumerate()
                .max_by_key(|(i, s)| (s.contacts.len(), usize::MAX - i))
                .map(|(i, _)| i)
                .unwrap_or(0),
        };
        for s in &strata {
            if s.contacts
                .iter()
                .any(|k| !strata[bottom].contacts.contains(k))
            {
                return Err(sys_err(
                    origin,
                    format!(
                        "stratum '{}' holds a contact the lowest stratum '{}' does not",
                        s.name, strata[bottom].name
                    ),
                ));
            }
        }
        if strata[bottom].fields.is_empty() && strata.iter().all(|s| s.transitions.is_empty()) {
            return Err(sys_err(
                origin,
                "no fields on the lowest stratum and nothing to borrow",
            ));
        }
        let lift_time = f.gait.lift_time.unwrap_or(0.1);
        if !(lift_time.is_finite() && lift_time > 0.0) {
            return Err(sys_err(
                origin,
                format!("lift_time {lift_time}: expected a positive time"),
            ));
        }
        let mut sys = StratifiedSystem {
            name: f.name.unwrap_or_else(|| origin.to_string()),
            description: f.description.unwrap_or_default(),
            state: f.state.clone(),
            param_names,
            param_values,
            contacts,
            strata,
            bottom,
            lift_time,
            probes: Vec::new(),
        };
        sys.probes = match f.probes {
            Some(p) => {
                for x in &p {
                    if x.len() != n || x.iter().any(|v| !v.is_finite()) {
                        return Err(sys_err(
                            origin,
                            format!("probe {x:?}: expected {n} finite numbers"),
                        ));
                    }
                    let g = sys.bottom_gap(x);
                    if g > 1e-9 {
                        return Err(sys_err(
                            origin,
                            format!("probe {x:?} is off the lowest stratum (largest |gap| {g:e})"),
                        ));
                    }
                }
                p
            }
            None => sys.default_probes().ok_or_else(|| {
                sys_err(
                    origin,
                    "the lowest stratum has a contact whose gap is not a state variable: give \
                     `probes`, points of the lowest stratum",
                )
            })?,
        };
        if sys.probes.is_empty() {
            return Err(sys_err(
                origin,
                "probes is empty (expected points of the lowest stratum)",
            ));
        }
        Ok(sys)
    }

    /// Deterministic points in [−1, 1]ⁿ with the lowest stratum's gap coordinates at 0.
    fn default_probes(&self) -> Option<Vec<Vec<f64>>> {
        let n = self.state.len();
        let gaps: Vec<usize> = self.strata[self.bottom]
            .contacts
            .iter()
            .map(|&k| self.contacts[k].coordinate)
            .collect::<Option<_>>()?;
        let mut seed: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        Some(
            (0..5)
                .map(|_| {
                    (0..n)
                        .map(|i| if gaps.contains(&i) { 0.0 } else { next() })
                        .collect()
                })
                .collect(),
        )
    }

    /// Largest |φ_k(x)| over the lowest stratum's contacts.
    pub fn bottom_gap(&self, x: &[f64]) -> f64 {
        self.strata[self.bottom]
            .contacts
            .iter()
            .map(|&k| self.contacts[k].gap.eval(x, &self.param_values).abs())
            .fold(0.0, f64::max)
    }

    /// (name, value) of every parameter.
    fn params(&self) -> Vec<(String, f64)> {
        self.param_names
            .iter()
            .cloned()
            .zip(self.param_values.iter().copied())
            .collect()
    }

    /// Name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Description.
    pub fn description(&self) -> &str {
        &self.description
    }
    /// State names.
    pub fn state(&self) -> &[String] {
        &self.state
    }
    /// The contacts.
    pub fn contacts(&self) -> &[Contact] {
        &self.contacts
    }
    /// The strata.
    pub fn strata(&self) -> &[Stratum] {
        &self.strata
    }
    /// The lowest stratum.
    pub fn bottom(&self) -> &Stratum {
        &self.strata[self.bottom]
    }
    /// How long each transition flows in a gait.
    pub fn lift_time(&self) -> f64 {
        self.lift_time
    }
    /// The probe points of the lowest stratum.
    pub fn probes(&self) -> &[Vec<f64>] {
        &self.probes
    }

    fn show(&self, e: &Expr) -> String {
        e.display(&self.state, &self.param_names).to_string()
    }

    /// Largest |e| over the probes, and whether `e` is symbolically a constant.
    fn probe_max(&self, exprs: &[Expr]) -> f64 {
        self.probes
            .iter()
            .flat_map(|x| {
                exprs
                    .iter()
                    .map(move |e| e.eval(x, &self.param_values).abs())
            })
            .fold(
                0.0,
                |a: f64, v| if v.is_nan() { f64::INFINITY } else { a.max(v) },
            )
    }

    fn scale(&self, fields: &[&Field]) -> f64 {
        let comps: Vec<Expr> = fields
            .iter()
            .flat_map(|f| f.components().to_vec())
            .collect();
        self.probe_max(&comps).max(1.0)
    }

    /// The strata-decoupling test (module docs; Eq 3.10–3.11, [GB02]).
    pub fn decoupling(&self) -> Result<Decoupling, SteerError> {
        let bottom = &self.strata[self.bottom];
        let mut checks = Vec::new();
        let mut borrowed_from = Vec::new();
        for (si, s) in self.strata.iter().enumerate() {
            if si == self.bottom || s.transitions.is_empty() {
                continue;
            }
            borrowed_from.push(s.name.clone());
            // Eq 3.10 → 3.11: transitions commute with the stratum's fields.
            for t in &s.transitions {
                for g in &s.fields {
                    let b = t.field.bracket(&g.field)?;
                    let exact_zero = b.is_zero();
                    let max_abs = if exact_zero {
                        0.0
                    } else {
                        self.probe_max(b.components())
                    };
                    let tol = NUMERIC_ZERO * self.scale(&[&t.field, &g.field]);
                    checks.push(Check {
                        stratum: s.name.clone(),
                        kind: CheckKind::Commutes,
                        label: format!("[{}, {}]", t.name, g.name),
                        holds: exact_zero || max_abs <= tol,
                        exact: exact_zero || b.components().iter().all(|c| c.as_num().is_some()),
                        expression: b.components().iter().map(|c| self.show(c)).collect(),
                        max_abs,
                    });
                }
            }
            // Borrowed fields stay on the lowest stratum.
            for g in &s.fields {
                for &k in &bottom.contacts {
                    checks.push(
                        self.derivative_check(&s.name, CheckKind::Tangent, g, k, |zero| zero),
                    );
                }
            }
            // Transitions: the released contacts are broken (one transition each, in order),
            // the held ones kept.
            let released: Vec<usize> = bottom
                .contacts
                .iter()
                .copied()
                .filter(|k| !s.contacts.contains(k))
                .collect();
            if released.len() != s.transitions.len() {
                return Err(sys_err(
                    &self.name,
                    format!(
                        "stratum '{}' releases {} contact(s) ({}) but declares {} transition(s); \
                         expected one per released contact",
                        s.name,
                        released.len(),
                        released
                            .iter()
                            .map(|&k| self.contacts[k].name.as_str())
                            .collect::<Vec<_>>()
                            .join(", "),
                        s.transitions.len()
                    ),
                ));
            }
            for (t, &k) in s.transitions.iter().zip(&released) {
                checks.push(self.breaks_check(&s.name, t, k));
                for &h in &s.contacts {
                    checks.push(self.derivative_check(&s.name, CheckKind::Keeps, t, h, |z| z));
                }
            }
        }
        let failures = checks
            .iter()
            .filter(|c| !c.holds)
            .map(|c| format!("{}: {}", c.stratum, c.label))
            .collect::<Vec<_>>();
        let dimensions = self
            .strata
            .iter()
            .map(|s| (s.name.clone(), self.dimension(s)))
            .collect();
        Ok(Decoupling {
            system: self.name.clone(),
            bottom: bottom.name.clone(),
            decoupled: failures.is_empty() && !borrowed_from.is_empty(),
            checks,
            failures,
            borrowed_from,
            dimensions,
        })
    }

    /// L_g φ_k = 0 (`Tangent`, `Keeps`) as a check; `holds(zero)` maps "is zero" to the verdict.
    fn derivative_check(
        &self,
        stratum: &str,
        kind: CheckKind,
        g: &NamedField,
        k: usize,
        holds: impl Fn(bool) -> bool,
    ) -> Check {
        let c = &self.contacts[k];
        let d = lie_derivative(&c.gap, &g.field);
        let exact_zero = d.is_zero();
        let max_abs = if exact_zero {
            0.0
        } else {
            self.probe_max(std::slice::from_ref(&d))
        };
        let tol = NUMERIC_ZERO * self.scale(&[&g.field]);
        Check {
            stratum: stratum.to_string(),
            kind,
            label: format!("L({}) gap({})", g.name, c.name),
            holds: holds(exact_zero || max_abs <= tol),
            exact: exact_zero || d.as_num().is_some(),
            expression: vec![self.show(&d)],
            max_abs,
        }
    }

    /// L_τ φ_k ≠ 0 at every probe: the transition opens the contact.
    fn breaks_check(&self, stratum: &str, t: &NamedField, k: usize) -> Check {
        let c = &self.contacts[k];
        let d = lie_derivative(&c.gap, &t.field);
        let min_abs = self
            .probes
            .iter()
            .map(|x| d.eval(x, &self.param_values).abs())
            .fold(
                f64::INFINITY,
                |a, v| if v.is_nan() { 0.0 } else { a.min(v) },
            );
        Check {
            stratum: stratum.to_string(),
            kind: CheckKind::Breaks,
            label: format!("L({}) gap({}) ≠ 0", t.name, c.name),
            holds: min_abs > NUMERIC_ZERO,
            exact: d.as_num().is_some(),
            expression: vec![self.show(&d)],
            max_abs: min_abs,
        }
    }

    /// n − rank of the gradients of the stratum's gaps at the first probe (§3.8.3).
    fn dimension(&self, s: &Stratum) -> usize {
        let n = self.state.len();
        let Some(x) = self.probes.first() else {
            return n;
        };
        let rows: Vec<f64> = s
            .contacts
            .iter()
            .flat_map(|&k| {
                let g = &self.contacts[k].gap;
                (0..n).map(move |j| g.diff(j).eval(x, &self.param_values))
            })
            .collect();
        if rows.is_empty() {
            return n;
        }
        let m = nalgebra::DMatrix::from_row_slice(s.contacts.len(), n, &rows);
        n - m.rank(1e-9)
    }

    /// The full system: every field of every stratum and every transition, in the order the
    /// gait's `field` indices refer to (lowest stratum's fields, then per borrowed stratum its
    /// fields and its transitions).
    pub fn full_system(&self) -> Result<(LieSystem, Vec<String>), SteerError> {
        let mut fields = Vec::new();
        let mut names = Vec::new();
        for (_, _, nf, label) in self.full_fields() {
            fields.push(nf.field.components().to_vec());
            names.push(label);
        }
        let params = self.params();
        let sys = System::from_fields(
            &format!("{} (full)", self.name),
            &self.state,
            &params,
            fields,
        )?;
        Ok((LieSystem::new(sys)?, names))
    }

    /// (stratum, index, field, label) of the full system's fields, `index` = usize::MAX − j for
    /// transition j.
    fn full_fields(&self) -> Vec<(usize, usize, &NamedField, String)> {
        let mut out = Vec::new();
        for (j, f) in self.strata[self.bottom].fields.iter().enumerate() {
            out.push((self.bottom, j, f, f.name.clone()));
        }
        for (si, s) in self.strata.iter().enumerate() {
            if si == self.bottom || s.transitions.is_empty() {
                continue;
            }
            for (j, f) in s.fields.iter().enumerate() {
                out.push((si, j, f, format!("{} ({})", f.name, s.name)));
            }
            for (j, t) in s.transitions.iter().enumerate() {
                out.push((si, usize::MAX - j, t, format!("{} ({})", t.name, s.name)));
            }
        }
        out
    }

    fn full_index(&self, stratum: usize, index: usize) -> Option<usize> {
        self.full_fields()
            .iter()
            .position(|(s, j, _, _)| *s == stratum && *j == index)
    }

    /// The lowest stratum's extended system in reduced coordinates (its fields and the borrowed
    /// ones, duplicates dropped). Needs coordinate contacts on the lowest stratum.
    pub fn reduced(&self) -> Result<Reduced, SteerError> {
        let n = self.state.len();
        let bottom = &self.strata[self.bottom];
        let mut gap_vars = Vec::new();
        for &k in &bottom.contacts {
            let c = &self.contacts[k];
            let v = c.coordinate.ok_or_else(|| {
                sys_err(
                    &self.name,
                    format!(
                        "contact '{}' has gap '{}', not a state variable: the lowest stratum has \
                         no coordinate chart to plan in (expected gap = one state variable)",
                        c.name, c.gap_text
                    ),
                )
            })?;
            gap_vars.push(v);
        }
        let keep: Vec<usize> = (0..n).filter(|i| !gap_vars.contains(i)).collect();
        let mut index = vec![usize::MAX; n];
        for (r, &i) in keep.iter().enumerate() {
            index[i] = r;
        }
        let reduce = |e: &Expr| -> Expr {
            substitute(e, &|i| {
                if gap_vars.contains(&i) {
                    Expr::zero()
                } else {
                    Expr::var(index[i])
                }
            })
        };
        let mut comps: Vec<Vec<Expr>> = Vec::new();
        let mut origins = Vec::new();
        let mut names = Vec::new();
        let mut add = |si: usize, j: usize, f: &NamedField, s: &Stratum| {
            let c: Vec<Expr> = keep
                .iter()
                .map(|&i| reduce(&f.field.components()[i]))
                .collect();
            if c.iter().all(Expr::is_zero) || comps.contains(&c) {
                return;
            }
            comps.push(c);
            origins.push(Origin {
                stratum: si,
                field: j,
            });
            names.push(format!("{} ({})", f.name, s.name));
        };
        for (j, f) in bottom.fields.iter().enumerate() {
            add(self.bottom, j, f, bottom);
        }
        for (si, s) in self.strata.iter().enumerate() {
            if si == self.bottom || s.transitions.is_empty() {
                continue;
            }
            for (j, f) in s.fields.iter().enumerate() {
                add(si, j, f, s);
            }
        }
        let state: Vec<String> = keep.iter().map(|&i| self.state[i].clone()).collect();
        let params = self.params();
        let sys = System::from_fields(
            &format!("{} on {}", self.name, bottom.name),
            &state,
            &params,
            comps,
        )?;
        Ok(Reduced {
            system: LieSystem::new(sys)?,
            keep,
            origins,
            names,
        })
    }

    /// Expand a lowest-stratum word (over [`Reduced`]'s generators) into stratum visits
    /// (Eq 3.10): a borrowed field's flow becomes lift (transitions for `lift_time`), the flow
    /// on its stratum, put down (the transitions reversed, in reverse order); consecutive flows
    /// on the same stratum share one visit.
    pub fn expand(&self, reduced: &Reduced, word: &FlowWord) -> Result<Gait, SteerError> {
        let mut visits: Vec<Visit> = Vec::new();
        let mut open: Option<usize> = None; // stratum currently lifted into
        let close = |visits: &mut Vec<Visit>, s: usize| -> Result<(), SteerError> {
            let st = &self.strata[s];
            let v = visits
                .last_mut()
                .ok_or_else(|| sys_err(&self.name, "internal: closing a visit never opened"))?;
            for j in (0..st.transitions.len()).rev() {
                v.flows.push(GaitFlow {
                    label: format!("put down: −{}", st.transitions[j].name),
                    time: -self.lift_time,
                    field: self.full_index(s, usize::MAX - j).unwrap_or(usize::MAX),
                    transition: true,
                });
            }
            Ok(())
        };
        for fl in &word.flows {
            let o = reduced.origins.get(fl.field).ok_or_else(|| {
                invalid(
                    format!("flow of g{}", fl.field + 1),
                    format!("a generator g1..g{}", reduced.origins.len()),
                )
            })?;
            let s = o.stratum;
            let st = &self.strata[s];
            let motion = GaitFlow {
                label: format!(
                    "{}{}",
                    if fl.time < 0.0 { "−" } else { "" },
                    st.fields[o.field].name
                ),
                time: fl.time,
                field: self.full_index(s, o.field).unwrap_or(usize::MAX),
                transition: false,
            };
            if s == self.bottom {
                if let Some(p) = open.take() {
                    close(&mut visits, p)?;
                }
                match visits.last_mut() {
                    Some(v) if v.stratum == st.name => v.flows.push(motion),
                    _ => visits.push(Visit {
                        stratum: st.name.clone(),
                        flows: vec![motion],
                    }),
                }
                continue;
            }
            if open == Some(s) {
                if let Some(v) = visits.last_mut() {
                    v.flows.push(motion);
                }
                continue;
            }
            if let Some(p) = open.take() {
                close(&mut visits, p)?;
            }
            let mut flows = Vec::new();
            for (j, t) in st.transitions.iter().enumerate() {
                flows.push(GaitFlow {
                    label: format!("lift: {}", t.name),
                    time: self.lift_time,
                    field: self.full_index(s, usize::MAX - j).unwrap_or(usize::MAX),
                    transition: true,
                });
            }
            open = Some(s);
            flows.push(motion);
            visits.push(Visit {
                stratum: st.name.clone(),
                flows,
            });
        }
        if let Some(p) = open.take() {
            close(&mut visits, p)?;
        }
        if visits
            .iter()
            .flat_map(|v| &v.flows)
            .any(|f| f.field == usize::MAX)
        {
            return Err(sys_err(&self.name, "internal: a gait flow has no field"));
        }
        Ok(Gait { visits })
    }

    /// Plan from `from` to `to` (full states on the lowest stratum): the decoupling test (an
    /// error naming the failing checks if it fails), SUPCI on the lowest stratum's extended
    /// system, the gait, and the gait executed on the full state.
    pub fn plan(
        &self,
        from: &[f64],
        to: &[f64],
        opts: &SteerOptions,
    ) -> Result<StratifiedPlan, SteerError> {
        let n = self.state.len();
        for (what, x) in [("start", from), ("goal", to)] {
            if x.len() != n || x.iter().any(|v| !v.is_finite()) {
                return Err(invalid(
                    format!("{what} {x:?}"),
                    format!("{n} finite numbers ({})", self.state.join(", ")),
                ));
            }
            let g = self.bottom_gap(x);
            if g > 1e-9 {
                return Err(invalid(
                    format!(
                        "{what} {x:?} off the lowest stratum {} (largest |gap| {g:e})",
                        self.bottom().name
                    ),
                    "a state where every contact of the lowest stratum holds (gap 0)",
                ));
            }
        }
        let decoupling = self.decoupling()?;
        if !decoupling.decoupled {
            return Err(SteerError::NotDecoupled {
                system: self.name.clone(),
                failures: decoupling.failures.clone(),
            });
        }
        let reduced = self.reduced()?;
        let pick = |x: &[f64]| -> Vec<f64> { reduced.keep.iter().map(|&i| x[i]).collect() };
        let (rf, rt) = (pick(from), pick(to));
        let report = steer(&reduced.system, &rf, &rt, opts)?;
        let gait = self.expand(&reduced, &report.inputs())?;
        let (full, _) = self.full_system()?;
        let execution = execute(&full, &gait.word(), from, &opts.exec)?;
        let final_state = execution.final_state.clone();
        let end = pick(&final_state);
        let dist = |a: &[f64], b: &[f64]| -> f64 {
            a.iter()
                .zip(b)
                .map(|(x, y)| (x - y) * (x - y))
                .sum::<f64>()
                .sqrt()
        };
        let gait_mismatch = dist(&end, &report.final_state);
        let error = dist(&end, &rt);
        let final_gap = self.bottom_gap(&final_state);
        let min_clearance = self.clearance(&gait, &execution);
        let strata = gait.strata_sequence(&self.bottom().name);
        Ok(StratifiedPlan {
            decoupling,
            generators: reduced.names.clone(),
            report,
            gait,
            strata,
            execution,
            final_state,
            gait_mismatch,
            final_gap,
            min_clearance,
            error,
        })
    }

    /// Smallest |gap| of a released contact over the samples of each visit's motions.
    fn clearance(&self, gait: &Gait, ex: &Execution) -> Option<f64> {
        let mut flow_stratum = Vec::new();
        for v in &gait.visits {
            for f in &v.flows {
                flow_stratum.push((v.stratum.clone(), f.transition));
            }
        }
        let bottom = &self.strata[self.bottom];
        let mut best: Option<f64> = None;
        for smp in &ex.samples {
            let Some((name, transition)) = flow_stratum.get(smp.flow) else {
                continue;
            };
            if *transition || *name == bottom.name || smp.t == 0.0 {
                continue;
            }
            let Some(s) = self.strata.iter().find(|s| &s.name == name) else {
                continue;
            };
            for &k in bottom.contacts.iter().filter(|k| !s.contacts.contains(k)) {
                let g = self.contacts[k].gap.eval(&smp.x, &self.param_values).abs();
                best = Some(best.map_or(g, |b: f64| b.min(g)));
            }
        }
        best
    }
}

/// Default SUPCI settings for a stratified plan: brackets up to length 2 (Eq 3.10's visits
/// realise brackets of borrowed fields as alternating visits).
pub fn default_options() -> SteerOptions {
    SteerOptions {
        max_len: 2,
        exec: ExecOptions {
            keep_samples: true,
            ..ExecOptions::default()
        },
        ..SteerOptions::default()
    }
}
