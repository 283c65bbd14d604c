//! Edge detection on the cube from the six fingertip sensors (§6.3.2, Fig 6.18: near an edge
//! the top sensors 1, 2 and 6 are not in contact), with the rule's false-positive and
//! false-negative rates over simulated noisy approaches.
//!
//! Sensing near an edge: the world's contact is a patch disc on the fingertip
//! ([`crate::world::FingerContact`]); on a cube the part of that disc lying beyond the face's
//! edge touches nothing, so here the patch is clipped to the face it presses on and the normal
//! force is spread (Hertzian, as in [`crate::sensors`]) over what is left. The electronics are
//! the bench's ([`SensorModel::volts`]: gain, noise, saturation, 16-bit ADC, clip at 0).
//!
//! Rule (stated): with T = V₁ + V₂ + V₆ (the top sensors, u = +s) and S = ΣVᵢ, the contact is
//! at an edge when S ≥ `min_total` and T / S < `top_fraction` on `persist` consecutive readings.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use serde::{Deserialize, Serialize};

use crate::bench::Bench;
use crate::error::{Result, TestbedError};
use crate::sensors::{SensorModel, SENSORS_PER_FINGER};
use crate::world::{FingerContact, World};

/// The top sensors (0-based 0, 1, 5 = sensors 1, 2, 6; all at u = +s, §6.3.2).
pub const TOP_SENSORS: [usize; 3] = [0, 1, 5];

/// The edge rule.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EdgeRule {
    /// Edge when the top sensors carry less than this fraction of the total.
    pub top_fraction: f64,
    /// No call below this total reading (V): too little contact to tell.
    pub min_total: f64,
    /// Consecutive readings the condition must hold.
    pub persist: usize,
}

impl Default for EdgeRule {
    fn default() -> Self {
        Self {
            top_fraction: 0.2,
            min_total: 0.5,
            persist: 2,
        }
    }
}

/// What one reading says.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum EdgeCall {
    /// Too little force to tell.
    NoContact,
    /// On a face.
    Face,
    /// At an edge (top sensors unloaded).
    Edge,
}

impl EdgeRule {
    /// Classify one reading (V) of the six sensors (one reading; `persist` applies in
    /// [`EdgeDetector`]).
    pub fn classify(&self, r: &[f64; SENSORS_PER_FINGER]) -> EdgeCall {
        let total: f64 = r.iter().sum();
        if total.is_nan() || total < self.min_total {
            return EdgeCall::NoContact;
        }
        let top: f64 = TOP_SENSORS.iter().map(|&k| r[k]).sum();
        if top / total < self.top_fraction {
            EdgeCall::Edge
        } else {
            EdgeCall::Face
        }
    }
}

/// The rule with its persistence counter (state).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EdgeDetector {
    /// The rule.
    pub rule: EdgeRule,
    run: usize,
}

impl EdgeDetector {
    /// A detector for `rule`.
    pub fn new(rule: EdgeRule) -> Self {
        Self { rule, run: 0 }
    }

    /// Feed one reading; true once the edge condition has held `persist` times in a row.
    pub fn update(&mut self, r: &[f64; SENSORS_PER_FINGER]) -> bool {
        if self.rule.classify(r) == EdgeCall::Edge {
            self.run += 1;
        } else {
            self.run = 0;
        }
        self.run >= self.rule.persist.max(1)
    }
}

/// Noise-free sensor forces (lbf) for a contact on the cube with the patch clipped to the face
/// it presses on. `tip` is the fingertip pose (palm), `object` the cube's pose, `a` its face
/// distance, `r_f` the fingertip radius. The force is spread over the part of the patch that
/// lies over the face (the rest touches nothing) with the Hertzian profile of [`crate::sensors`].
pub fn clipped_sensor_forces(
    model: &SensorModel,
    c: &FingerContact,
    tip: &Isometry3<f64>,
    object: &Isometry3<f64>,
    a: f64,
    r_f: f64,
) -> [f64; SENSORS_PER_FINGER] {
    let mut out = [0.0; SENSORS_PER_FINGER];
    if !(c.active && c.normal_force > 0.0 && c.patch_radius.is_finite()) {
        return out;
    }
    // The face pressed on: outward normal most opposed to the contact normal (object frame).
    let n_o = object.rotation.inverse() * c.normal;
    let mut axis = 0;
    for k in 1..3 {
        if n_o[k].abs() > n_o[axis].abs() {
            axis = k;
        }
    }
    let centre = tip * Point3::new(-r_f, 0.0, 0.0);
    let rings = 12;
    let sectors = 24;
    let cum = |rho: f64| 1.0 - (1.0 - rho * rho).max(0.0).powf(1.5);
    let offsets = model.offsets();
    let rs = model.spec().sensor_radius;
    let mut kept = 0.0;
    let mut acc = [0.0; SENSORS_PER_FINGER];
    for i in 0..rings {
        let r0 = i as f64 / rings as f64;
        let r1 = (i + 1) as f64 / rings as f64;
        let w = (cum(r1) - cum(r0)) / sectors as f64;
        let rm = 0.5 * (r0 + r1) * c.patch_radius;
        for j in 0..sectors {
            let th = std::f64::consts::TAU * (j as f64 + 0.5) / sectors as f64;
            let (u, v) = (c.chart[0] + rm * th.cos(), c.chart[1] + rm * th.sin());
            // Chart (arc lengths along the fingertip's z and y) → point on the fingertip.
            let (uu, vv) = (u / r_f, v / r_f);
            let e_f = Vector3::new(uu.cos() * vv.cos(), uu.cos() * vv.sin(), uu.sin());
            let p = centre + tip.rotation * (e_f * r_f);
            let q = object.inverse() * p;
            let over = (0..3).all(|k| k == axis || q[k].abs() <= a);
            if !over {
                continue;
            }
            kept += w;
            if let Some(s) = offsets
                .iter()
                .position(|o| (u - o[0]).powi(2) + (v - o[1]).powi(2) <= rs * rs)
            {
                acc[s] += w;
            }
        }
    }
    if kept > 1e-12 {
        for k in 0..SENSORS_PER_FINGER {
            out[k] = c.normal_force * acc[k] / kept;
        }
    }
    out
}

/// Settings of the noisy-approach experiment.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ApproachConfig {
    /// Number of approaches.
    pub approaches: usize,
    /// Sensor noise σ (V).
    pub noise: f64,
    /// Seed of the randomised starts and the noise.
    pub seed: u64,
    /// The contact counts as "near the edge" within this distance of it, in (truth for FP).
    pub near: f64,
    /// Step of the fingertip along the face, in.
    pub step: f64,
}

impl Default for ApproachConfig {
    fn default() -> Self {
        Self {
            approaches: 100,
            noise: 0.05,
            seed: 618,
            near: 0.25,
            step: 0.02,
        }
    }
}

/// What the approaches gave.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EdgeRates {
    /// The rule.
    pub rule: EdgeRule,
    /// The settings.
    pub config: ApproachConfig,
    /// Approaches whose first edge call came while the contact was farther than `near` from
    /// the edge.
    pub false_positives: usize,
    /// Approaches that reached the edge and lost the contact with no edge call.
    pub false_negatives: usize,
    /// Approaches detected correctly.
    pub detected: usize,
    /// FP and FN rates (of all approaches).
    pub fp_rate: f64,
    /// FN rate.
    pub fn_rate: f64,
    /// Distance of the true contact from the edge at each correct call, in (negative: past the
    /// face, on the edge).
    pub detect_distance: Vec<f64>,
    /// Per-reading confusion: readings on the face (farther than `near`) called Edge, and all
    /// such readings.
    pub sample_fp: (usize, usize),
    /// Readings within `near` of the edge (or on it) not called Edge, and all such readings.
    pub sample_fn: (usize, usize),
}

fn gauss(rng: &mut StdRng) -> f64 {
    let u1: f64 = rng.gen::<f64>().max(1e-300);
    let u2: f64 = rng.gen::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// Run `config.approaches` noisy approaches of fingertip 3 (station 3 faces the cube's +x face,
/// face 2 of [`contact::cube`]) up its face towards the top edge, at a random depth (0.03–0.08
/// in), lateral offset (±1 in), start (0.6–1.5 in below the edge) and roll about the finger's
/// axis (±5°), the cube resting (held) on its table; read the clipped sensors with noise σ at
/// every step and apply the rule. An approach ends when the contact is lost past the edge.
pub fn edge_rates(bench: &Bench, rule: EdgeRule, config: ApproachConfig) -> Result<EdgeRates> {
    if bench.fingers.len() < 3 {
        return Err(TestbedError::FingerCount {
            expected: 3,
            got: bench.fingers.len(),
        });
    }
    if !(config.step > 0.0 && config.step.is_finite() && config.noise >= 0.0) {
        return Err(TestbedError::Procedure {
            procedure: "edge rates".into(),
            message: format!(
                "step {} must be positive and noise {} non-negative",
                config.step, config.noise
            ),
        });
    }
    let mut b = bench.clone();
    b.object.mass = 50.0; // held on its table (Table 5.1's "cube held fixed")
    let model = SensorModel::new(&b.sensors)?;
    let a = b.object.size;
    let f = 2;
    let r_f = b.fingers[f].radius;
    let station = b.fingers[f].station_pose();
    let face_x = 33.0 - a; // station frame
    let top = b.object.position[2] + a;
    let rest: Vec<Isometry3<f64>> = b
        .fingers
        .iter()
        .map(|s| s.station_pose() * s.tip_pose())
        .collect();
    let mut rng = StdRng::seed_from_u64(config.seed);
    let mut out = EdgeRates {
        rule,
        config,
        false_positives: 0,
        false_negatives: 0,
        detected: 0,
        fp_rate: 0.0,
        fn_rate: 0.0,
        detect_distance: Vec::new(),
        sample_fp: (0, 0),
        sample_fn: (0, 0),
    };
    for _ in 0..config.approaches {
        let depth = rng.gen_range(0.03..0.08);
        let y = rng.gen_range(-1.0..1.0);
        let below = rng.gen_range(0.6..1.5);
        let roll = rng.gen_range(-5.0f64..5.0).to_radians();
        let mut world = World::new(&b)?;
        let mut det = EdgeDetector::new(rule);
        let mut call: Option<f64> = None;
        let mut touched = false;
        let mut z = top - below;
        loop {
            let tip_s = Isometry3::from_parts(
                Translation3::new(face_x + depth, y, z),
                UnitQuaternion::from_euler_angles(roll, 0.0, 0.0),
            );
            let mut tips = rest.clone();
            tips[f] = station * tip_s;
            world.step(&tips, 0.05)?;
            let c = world.contacts()[f];
            if !c.active {
                if touched || z > top + r_f {
                    break;
                }
                z += config.step;
                continue;
            }
            touched = true;
            let forces = clipped_sensor_forces(&model, &c, &tips[f], &world.object_pose(), a, r_f);
            let mut r = [0.0; SENSORS_PER_FINGER];
            for k in 0..SENSORS_PER_FINGER {
                r[k] = model.volts(forces[k], gauss(&mut rng) * config.noise);
            }
            let dist = world.object_pose().translation.vector.z + a - c.point.z;
            let is_edge = rule.classify(&r) == EdgeCall::Edge;
            if dist >= config.near {
                out.sample_fp.1 += 1;
                out.sample_fp.0 += is_edge as usize;
            } else {
                out.sample_fn.1 += 1;
                out.sample_fn.0 += (!is_edge) as usize;
            }
            if det.update(&r) && call.is_none() {
                call = Some(dist);
            }
            z += config.step;
        }
        match call {
            Some(d) if d >= config.near => out.false_positives += 1,
            Some(d) => {
                out.detected += 1;
                out.detect_distance.push(d);
            }
            None => out.false_negatives += 1,
        }
    }
    let n = config.approaches.max(1) as f64;
    out.fp_rate = out.false_positives as f64 / n;
    out.fn_rate = out.false_negatives as f64 / n;
    Ok(out)
}
