//! From joint angles to what the PUMA's motion boards were sent (§5.1.1, §6.4.3, appendix C.5
//! `inverse_kinematics.c`): the mechanical coupling of the wrist, the joint-angle ↔
//! encoder-count mapping, and the command reduction that merges consecutive steps.

use crate::error::{Result, ScrewError};
use std::f64::consts::PI;

/// The wrist coupling (§5.1.1): motor 4 turns joints 5 and 6, motor 5 turns joint 6.
/// With joint angles θ and motor angles m (m₁..m₄ = θ₁..θ₄), as in inverse_kinematics.c:
/// m₅ = θ₅ − c₄₅θ₄, m₆ = θ₆ − c₄₆θ₄ − c₅₆θ₅; so with motor 6 still, turning joint 5 by 100°
/// turns joint 6 by c₅₆·100° = −18.1°.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WristCoupling {
    /// c45 = −0.014.
    pub c45: f64,
    /// c46 = −0.013.
    pub c46: f64,
    /// c56 = −0.181.
    pub c56: f64,
}

impl Default for WristCoupling {
    fn default() -> Self {
        WristCoupling {
            c45: -0.014,
            c46: -0.013,
            c56: -0.181,
        }
    }
}

impl WristCoupling {
    /// Motor angles from joint angles (§5.1.1).
    pub fn joint_to_motor(&self, q: &[f64; 6]) -> [f64; 6] {
        let mut m = *q;
        m[4] = q[4] - self.c45 * q[3];
        m[5] = q[5] - self.c46 * q[3] - self.c56 * q[4];
        m
    }

    /// Joint angles from motor angles (the inverse of [`WristCoupling::joint_to_motor`]).
    pub fn motor_to_joint(&self, m: &[f64; 6]) -> [f64; 6] {
        let mut q = *m;
        q[4] = m[4] + self.c45 * m[3];
        q[5] = m[5] + self.c46 * m[3] + self.c56 * q[4];
        q
    }
}

/// Joint angles ↔ encoder counts: counts = round(m · counts_per_rad) per motor, after the wrist
/// coupling.
///
/// The dissertation's RAD2COUNT constants (puma.h) are not printed. [`EncoderMap::puma560`]
/// uses counts per radian = (encoder counts per motor revolution) × (gear ratio) / 2π with
/// 1000 counts per motor revolution (250-line encoders, ×4 quadrature — an assumption) and the
/// gear ratios of Armstrong, Khatib & Burdick (1986), as in Corke's toolbox:
/// 62.6111, 107.815, 53.7063, 76.0364, 71.923, 76.686. These are data: replace them to match a
/// real arm.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EncoderMap {
    /// Counts per radian of each motor.
    pub counts_per_rad: [f64; 6],
    /// The wrist coupling.
    pub coupling: WristCoupling,
}

impl EncoderMap {
    /// The assumed PUMA 560 map (see the type's doc).
    pub fn puma560() -> Self {
        let gear = [62.6111, 107.815, 53.7063, 76.0364, 71.923, 76.686];
        EncoderMap {
            counts_per_rad: std::array::from_fn(|i| 1000.0 * gear[i] / (2.0 * PI)),
            coupling: WristCoupling::default(),
        }
    }

    /// Encoder counts of a joint vector. Errors on non-finite joints or counts beyond i64.
    pub fn to_counts(&self, q: &[f64; 6]) -> Result<[i64; 6]> {
        let m = self.coupling.joint_to_motor(q);
        let mut c = [0i64; 6];
        for i in 0..6 {
            let x = (m[i] * self.counts_per_rad[i]).round();
            if !x.is_finite() || x.abs() > 9.0e15 {
                return Err(ScrewError::NotFinite {
                    what: format!("encoder count of joint {} ({x})", i + 1),
                });
            }
            c[i] = x as i64;
        }
        Ok(c)
    }

    /// Joint angles of encoder counts.
    pub fn to_joints(&self, c: &[i64; 6]) -> [f64; 6] {
        let m: [f64; 6] = std::array::from_fn(|i| c[i] as f64 / self.counts_per_rad[i]);
        self.coupling.motor_to_joint(&m)
    }
}

/// The command reduction of §6.4.3: walk the computed steps (absolute counts) and keep a step
/// only when going one step further would move some joint more than `max_counts` from the last
/// kept step; the first and the last steps are always kept. A single step that alone exceeds
/// `max_counts` is kept as it is (it cannot be split here). Returns the indices kept.
/// (The dissertation: 500 counts cut ~19,000 commands to ~4,000.)
pub fn reduce_commands(path: &[[i64; 6]], max_counts: i64) -> Vec<usize> {
    let mut kept = Vec::new();
    if path.is_empty() {
        return kept;
    }
    kept.push(0);
    let mut anchor = 0usize;
    let exceeds = |a: &[i64; 6], b: &[i64; 6]| (0..6).any(|i| (a[i] - b[i]).abs() > max_counts);
    for i in 1..path.len() {
        if exceeds(&path[i], &path[anchor]) {
            if i - 1 != anchor {
                kept.push(i - 1);
                anchor = i - 1;
            }
            if exceeds(&path[i], &path[anchor]) {
                kept.push(i);
                anchor = i;
            }
        }
    }
    if anchor != path.len() - 1 {
        kept.push(path.len() - 1);
    }
    kept
}

/// The relative position commands (count differences, the boards' `PR` commands) between the
/// kept steps.
pub fn relative_commands(path: &[[i64; 6]], kept: &[usize]) -> Vec<[i64; 6]> {
    kept.windows(2)
        .map(|w| std::array::from_fn(|i| path[w[1]][i] - path[w[0]][i]))
        .collect()
}
