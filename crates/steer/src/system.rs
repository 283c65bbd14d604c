//! What the planner needs from a driftless system ẋ = Σ g_i(x) u_i (Eq 3.4): its input fields
//! and the values of Lie brackets of them, plus its chart. [`SteerSystem`] is the interface;
//! the built-in models here carry exact brackets (analytic for the car, the chained form and
//! Brockett's integrator; generated symbolically for the rolling spheres).
//!
//! These models are steer's own while `lie::system` is being written; any `lie` system can
//! be adapted by implementing [`SteerSystem`] for it.

use crate::error::SteerError;
use crate::free::Bracket;
use crate::models_gen;

/// A driftless control system with exact Lie brackets.
pub trait SteerSystem {
    /// Name (for messages and reports).
    fn name(&self) -> &str;
    /// State dimension n.
    fn dim(&self) -> usize;
    /// Number of inputs m.
    fn inputs(&self) -> usize;
    /// State names (x1, x2, … unless the model says otherwise).
    fn state_names(&self) -> Vec<String> {
        (1..=self.dim()).map(|i| format!("x{i}")).collect()
    }
    /// g_{i+1}(x) into `out` (length n). `i < inputs()`; `x` inside the chart.
    fn generator(&self, i: usize, x: &[f64], out: &mut [f64]);
    /// The value at `x` of the bracket field `b` (convention Eq 3.3). Errors if the model
    /// cannot evaluate it.
    fn bracket(&self, b: &Bracket, x: &[f64], out: &mut [f64]) -> Result<(), SteerError>;
    /// Whether `x` lies in the chart; `Err(reason)` otherwise.
    fn chart(&self, x: &[f64]) -> Result<(), String> {
        let _ = x;
        Ok(())
    }
    /// The longest bracket length the model can evaluate.
    fn max_bracket_len(&self) -> usize {
        usize::MAX
    }
}

/// Check a state's length, finiteness and chart membership.
pub fn check_state<S: SteerSystem + ?Sized>(sys: &S, x: &[f64]) -> Result<(), SteerError> {
    if x.len() != sys.dim() {
        return Err(crate::error::invalid(
            format!("state of length {} for '{}'", x.len(), sys.name()),
            format!("{} values ({})", sys.dim(), sys.state_names().join(", ")),
        ));
    }
    if x.iter().any(|v| !v.is_finite()) {
        return Err(crate::error::invalid(
            format!("state {x:?} with a non-finite value"),
            "finite numbers",
        ));
    }
    sys.chart(x).map_err(|reason| SteerError::OutsideChart {
        system: sys.name().to_string(),
        state: x.to_vec(),
        reason,
    })
}

/// A system whose fields are affine, g_i(x) = a_i + A_i x. Brackets stay affine:
/// [a + Ax, b + Bx] = (Ba − Ab) + (BA − AB)x (Eq 3.3), so every bracket is exact.
/// Brockett's integrator and the chained forms are of this kind.
#[derive(Debug, Clone)]
pub struct AffineSystem {
    name: String,
    n: usize,
    /// (a_i, A_i row-major)
    fields: Vec<(Vec<f64>, Vec<f64>)>,
}

impl AffineSystem {
    /// From the constant parts (length n) and the matrices (row-major n × n). Errors on
    /// wrong sizes, non-finite entries or no fields.
    pub fn new(
        name: &str,
        n: usize,
        fields: Vec<(Vec<f64>, Vec<f64>)>,
    ) -> Result<Self, SteerError> {
        let bad = fields.iter().position(|(a, am)| {
            a.len() != n || am.len() != n * n || a.iter().chain(am.iter()).any(|v| !v.is_finite())
        });
        if n == 0 || fields.is_empty() || bad.is_some() {
            return Err(crate::error::invalid(
                format!(
                    "affine system '{name}' with n = {n}, {} fields (field {:?} malformed)",
                    fields.len(),
                    bad.map(|i| i + 1)
                ),
                "n ≥ 1, at least one field, each a (length n, n × n) pair of finite numbers",
            ));
        }
        Ok(AffineSystem {
            name: name.to_string(),
            n,
            fields,
        })
    }

    /// Brockett's nonholonomic integrator ẋ1 = u1, ẋ2 = u2, ẋ3 = x1 u2 − x2 u1 (nilpotent,
    /// step 2).
    pub fn brockett() -> Self {
        let n = 3;
        let mut a1 = vec![0.0; 9];
        a1[2 * 3 + 1] = -1.0;
        let mut a2 = vec![0.0; 9];
        a2[2 * 3] = 1.0;
        AffineSystem {
            name: "brockett".into(),
            n,
            fields: vec![(vec![1.0, 0.0, 0.0], a1), (vec![0.0, 1.0, 0.0], a2)],
        }
    }

    /// The chained form of n states, ẋ1 = u1, ẋ2 = u2, ẋ_i = x_{i−1} u1 (i ≥ 3) ([MS93]);
    /// nilpotent of step n − 1. Errors for n < 3.
    pub fn chained(n: usize) -> Result<Self, SteerError> {
        if !(3..=12).contains(&n) {
            return Err(crate::error::invalid(
                format!("chained form with {n} states"),
                "3 ≤ n ≤ 12",
            ));
        }
        let mut a1 = vec![0.0; n * n];
        for i in 2..n {
            a1[i * n + (i - 1)] = 1.0;
        }
        let mut c1 = vec![0.0; n];
        c1[0] = 1.0;
        let mut c2 = vec![0.0; n];
        c2[1] = 1.0;
        AffineSystem::new(
            &format!("chained{n}"),
            n,
            vec![(c1, a1), (c2, vec![0.0; n * n])],
        )
    }

    fn affine_bracket(&self, b: &Bracket) -> Result<(Vec<f64>, Vec<f64>), SteerError> {
        let n = self.n;
        match b {
            Bracket::Gen(i) => self.fields.get(*i).cloned().ok_or_else(|| {
                SteerError::Field(format!(
                    "'{}' has {} inputs, bracket names g{}",
                    self.name,
                    self.fields.len(),
                    i + 1
                ))
            }),
            Bracket::Br(l, r) => {
                let (a, am) = self.affine_bracket(l)?;
                let (bb, bm) = self.affine_bracket(r)?;
                let mut c = vec![0.0; n];
                let mut cm = vec![0.0; n * n];
                for i in 0..n {
                    for k in 0..n {
                        c[i] += bm[i * n + k] * a[k] - am[i * n + k] * bb[k];
                    }
                    for j in 0..n {
                        let mut s = 0.0;
                        for k in 0..n {
                            s += bm[i * n + k] * am[k * n + j] - am[i * n + k] * bm[k * n + j];
                        }
                        cm[i * n + j] = s;
                    }
                }
                Ok((c, cm))
            }
        }
    }
}

impl SteerSystem for AffineSystem {
    fn name(&self) -> &str {
        &self.name
    }
    fn dim(&self) -> usize {
        self.n
    }
    fn inputs(&self) -> usize {
        self.fields.len()
    }
    fn generator(&self, i: usize, x: &[f64], out: &mut [f64]) {
        let n = self.n;
        let (a, am) = &self.fields[i];
        for r in 0..n {
            let mut s = a[r];
            for c in 0..n {
                s += am[r * n + c] * x[c];
            }
            out[r] = s;
        }
    }
    fn bracket(&self, b: &Bracket, x: &[f64], out: &mut [f64]) -> Result<(), SteerError> {
        let n = self.n;
        let (a, am) = self.affine_bracket(b)?;
        for r in 0..n {
            let mut s = a[r];
            for c in 0..n {
                s += am[r * n + c] * x[c];
            }
            out[r] = s;
        }
        Ok(())
    }
}

/// Which analytic model a [`Model`] is.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    /// The kinematic car with wheelbase l (§4.1).
    Car { l: f64 },
    /// A sphere of radius r_f rolling on a plane (Eq 5.2; Eq 4.4 is r_f = 1).
    SpherePlane { r_f: f64 },
    /// A sphere r_f rolling on a sphere r_o (Eq 5.3, g1 and g2; brackets derived).
    SphereSphere { r_f: f64, r_o: f64 },
}

/// A built-in nonlinear model with exact brackets up to a fixed length.
#[derive(Debug, Clone)]
pub struct Model {
    name: String,
    kind: Kind,
}

impl Model {
    /// The kinematic car (x, y, θ, φ), wheelbase `l` (§4.1, Eq 4.2): g1 = (cos θ, sin θ,
    /// tan φ / l, 0), g2 = (0, 0, 0, 1). Brackets up to length 4.
    pub fn car(l: f64) -> Result<Self, SteerError> {
        if !l.is_finite() || l <= 0.0 {
            return Err(crate::error::invalid(
                format!("car wheelbase l = {l}"),
                "l > 0",
            ));
        }
        Ok(Model {
            name: "car".into(),
            kind: Kind::Car { l },
        })
    }

    /// A sphere of radius `r_f` rolling on a plane, state (u_f, v_f, u_o, v_o, ψ), inputs
    /// ω_x, ω_y (Eq 5.2; Eq 4.4 with r_f = 1). Brackets up to length 3.
    pub fn sphere_plane(r_f: f64) -> Result<Self, SteerError> {
        if !r_f.is_finite() || r_f <= 0.0 {
            return Err(crate::error::invalid(
                format!("sphere radius r_f = {r_f}"),
                "r_f > 0",
            ));
        }
        Ok(Model {
            name: "sphere-plane".into(),
            kind: Kind::SpherePlane { r_f },
        })
    }

    /// A sphere `r_f` rolling on a sphere `r_o` (Eq 5.3's g1, g2; brackets derived, not
    /// copied: SPEC notes the print's [g1,g2] and v3 rows do not follow). Up to length 3.
    pub fn sphere_sphere(r_f: f64, r_o: f64) -> Result<Self, SteerError> {
        if !r_f.is_finite() || r_f <= 0.0 || !r_o.is_finite() || r_o <= 0.0 {
            return Err(crate::error::invalid(
                format!("sphere radii r_f = {r_f}, r_o = {r_o}"),
                "both > 0",
            ));
        }
        Ok(Model {
            name: "sphere-sphere".into(),
            kind: Kind::SphereSphere { r_f, r_o },
        })
    }

    /// Index of a bracket in the fixed m = 2 Hall order g1, g2, [g1,g2], [g1,[g1,g2]],
    /// [g2,[g1,g2]], [g1,[g1,[g1,g2]]], [g2,[g1,[g1,g2]]], [g2,[g2,[g1,g2]]], with its sign
    /// (antisymmetry: [b, a] = −[a, b]).
    fn known(b: &Bracket) -> Option<(usize, f64)> {
        let g = Bracket::Gen;
        let g12 = Bracket::br(g(0), g(1));
        let g112 = Bracket::br(g(0), g12.clone());
        let g212 = Bracket::br(g(1), g12.clone());
        let table = [
            g(0),
            g(1),
            g12.clone(),
            g112.clone(),
            g212.clone(),
            Bracket::br(g(0), g112.clone()),
            Bracket::br(g(1), g112),
            Bracket::br(g(1), g212),
        ];
        if let Some(i) = table.iter().position(|t| t == b) {
            return Some((i, 1.0));
        }
        if let Bracket::Br(l, r) = b {
            let swapped = Bracket::Br(r.clone(), l.clone());
            if let Some(i) = table.iter().position(|t| *t == swapped) {
                return Some((i, -1.0));
            }
            if l == r {
                return Some((usize::MAX, 0.0));
            }
        }
        None
    }

    fn eval_index(&self, which: usize, x: &[f64], out: &mut [f64]) {
        match self.kind {
            Kind::Car { l } => car_field(l, which, x, out),
            Kind::SpherePlane { r_f } => models_gen::sphere_plane(which, x, &[r_f], out),
            Kind::SphereSphere { r_f, r_o } => {
                models_gen::sphere_sphere(which, x, &[r_f, r_o], out)
            }
        }
    }
}

/// The car's fields and brackets (§4.1.4, derived with Eq 3.3; g5 carries the 1/l that the
/// dissertation's print drops): g3 = (0,0,−1/(l c²),0), g4 = (−sin θ, cos θ,0,0)/(l c²),
/// g5 = (0,0,−2 tan φ/(l c²),0), [g1,g4] = −(cos θ, sin θ,0,0) tan φ/(l² c²),
/// [g2,g4] = 2 (−sin θ, cos θ,0,0) tan φ/(l c²), [g2,g5] = −2 (1 + 2 sin²φ)/(l c⁴), c = cos φ.
fn car_field(l: f64, which: usize, x: &[f64], out: &mut [f64]) {
    let (th, ph) = (x[2], x[3]);
    let (s, c) = th.sin_cos();
    let cp = ph.cos();
    let tp = ph.tan();
    let c2 = cp * cp;
    out.iter_mut().for_each(|o| *o = 0.0);
    match which {
        0 => {
            out[0] = c;
            out[1] = s;
            out[2] = tp / l;
        }
        1 => out[3] = 1.0,
        2 => out[2] = -1.0 / (l * c2),
        3 => {
            out[0] = -s / (l * c2);
            out[1] = c / (l * c2);
        }
        4 => out[2] = -2.0 * tp / (l * c2),
        5 => {
            out[0] = -c * tp / (l * l * c2);
            out[1] = -s * tp / (l * l * c2);
        }
        6 => {
            out[0] = -2.0 * s * tp / (l * c2);
            out[1] = 2.0 * c * tp / (l * c2);
        }
        7 => {
            let sp = ph.sin();
            out[2] = -2.0 * (1.0 + 2.0 * sp * sp) / (l * c2 * c2);
        }
        _ => {}
    }
}

impl SteerSystem for Model {
    fn name(&self) -> &str {
        &self.name
    }
    fn dim(&self) -> usize {
        match self.kind {
            Kind::Car { .. } => 4,
            _ => 5,
        }
    }
    fn inputs(&self) -> usize {
        2
    }
    fn state_names(&self) -> Vec<String> {
        let v: &[&str] = match self.kind {
            Kind::Car { .. } => &["x", "y", "theta", "phi"],
            _ => &["u_f", "v_f", "u_o", "v_o", "psi"],
        };
        v.iter().map(|s| s.to_string()).collect()
    }
    fn generator(&self, i: usize, x: &[f64], out: &mut [f64]) {
        self.eval_index(i.min(1), x, out);
    }
    fn bracket(&self, b: &Bracket, x: &[f64], out: &mut [f64]) -> Result<(), SteerError> {
        let (idx, sign) = Model::known(b).ok_or_else(|| {
            SteerError::Field(format!(
                "'{}' has brackets up to length {}; {} is not among them",
                self.name,
                self.max_bracket_len(),
                b
            ))
        })?;
        if sign == 0.0 {
            out.iter_mut().for_each(|o| *o = 0.0);
            return Ok(());
        }
        if idx >= 5 && !matches!(self.kind, Kind::Car { .. }) {
            return Err(SteerError::Field(format!(
                "'{}' has brackets up to length 3; {} is not among them",
                self.name, b
            )));
        }
        self.eval_index(idx, x, out);
        if sign < 0.0 {
            out.iter_mut().for_each(|o| *o = -*o);
        }
        if out.iter().any(|v| !v.is_finite()) {
            return Err(SteerError::Field(format!(
                "{} of '{}' is not finite at {x:?}",
                b, self.name
            )));
        }
        Ok(())
    }
    fn chart(&self, x: &[f64]) -> Result<(), String> {
        let half = std::f64::consts::FRAC_PI_2;
        match self.kind {
            Kind::Car { .. } => {
                if x[3].abs() >= half - 1e-6 {
                    return Err(format!(
                        "steering angle phi = {} must satisfy |phi| < pi/2 (tan phi)",
                        x[3]
                    ));
                }
            }
            Kind::SpherePlane { .. } => {
                if x[0].abs() >= half - 1e-6 {
                    return Err(format!(
                        "u_f = {} must satisfy |u_f| < pi/2 (the sphere chart omits the poles, §4.2)",
                        x[0]
                    ));
                }
            }
            Kind::SphereSphere { .. } => {
                if x[0].abs() >= half - 1e-6 || x[2].abs() >= half - 1e-6 {
                    return Err(format!(
                        "u_f = {}, u_o = {} must satisfy |u| < pi/2 (sphere charts omit the poles)",
                        x[0], x[2]
                    ));
                }
            }
        }
        Ok(())
    }
    fn max_bracket_len(&self) -> usize {
        match self.kind {
            Kind::Car { .. } => 4,
            _ => 3,
        }
    }
}

/// A built-in system by name: `car` (l = 0.6, the wheelbase that reproduces Figs 4.4–4.6), `sphere-plane` (r_f = 1, Eq 4.4),
/// `sphere-sphere` (r_f = 1.375, r_o = 4.25: the 2.75" fingertip on the ball), `brockett`,
/// `chainedN` (N states).
pub fn builtin(name: &str) -> Result<Box<dyn SteerSystem + Send + Sync>, SteerError> {
    match name {
        "car" => Ok(Box::new(Model::car(0.6)?)),
        "sphere-plane" => Ok(Box::new(Model::sphere_plane(1.0)?)),
        "sphere-sphere" => Ok(Box::new(Model::sphere_sphere(1.375, 4.25)?)),
        "brockett" => Ok(Box::new(AffineSystem::brockett())),
        _ => {
            if let Some(rest) = name.strip_prefix("chained") {
                if let Ok(n) = rest.parse::<usize>() {
                    return Ok(Box::new(AffineSystem::chained(n)?));
                }
            }
            Err(crate::error::invalid(
                format!("system '{name}'"),
                "car, sphere-plane, sphere-sphere, brockett or chainedN (N = 3..12)",
            ))
        }
    }
}
