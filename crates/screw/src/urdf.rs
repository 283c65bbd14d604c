//! Serial arms from URDF files as POE chains, and a numerical IK for them (damped least
//! squares that respects joint limits, with a report and a stop reason), so users can put
//! their own arms at the stations. URDF lengths are metres (DESIGN.md).
//!
//! A URDF becomes a chain when its links form a single path from the root to one tip: at the
//! zero configuration joint i's frame is g_{0i}(0) = ∏ origin_k; its twist is
//! (−ω × q, ω) with ω = R_{0i}·axis and q = p_{0i} (revolute, continuous) or (R_{0i}·axis, 0)
//! (prismatic) (Eq 3.13); fixed joints fold into the next origin; the tip link's frame is
//! g_st(0) ([MLS94] §3.2 "from link frames to twists").

use crate::error::{Result, ScrewError};
use crate::poe::{Chain, ChainData, Joint, Rigid};
use crate::se3::log_se3_parts;
use nalgebra::{DVector, Matrix6, Rotation3, Vector3, Vector6};
use std::collections::HashMap;
use std::path::Path;

/// A URDF robot file read into a POE chain (with its joint limits).
pub fn chain_from_urdf_file(path: impl AsRef<Path>) -> Result<Chain> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path)
        .map_err(|e| ScrewError::Urdf(format!("cannot read {}: {e}", path.display())))?;
    chain_from_urdf_str(&text)
}

fn pose_of(o: &urdf_rs::Pose) -> Result<Rigid> {
    let (x, r) = (o.xyz.0, o.rpy.0);
    if x.iter().chain(r.iter()).any(|v| !v.is_finite()) {
        return Err(ScrewError::Urdf("an origin has a non-finite number".into()));
    }
    // URDF rpy: fixed-axis roll (x), pitch (y), yaw (z): R = Rz(y) Ry(p) Rx(r)
    let rot = Rotation3::from_euler_angles(r[0], r[1], r[2]).into_inner();
    Ok(Rigid {
        r: rot,
        p: Vector3::new(x[0], x[1], x[2]),
    })
}

/// A URDF document (XML text) into a POE chain. Errors name the problem: not XML/URDF, no
/// single root, a link with more than one child joint (a tree, not a chain), a loop, a joint
/// type that is not revolute/continuous/prismatic/fixed, a zero axis, a mimic joint.
pub fn chain_from_urdf_str(text: &str) -> Result<Chain> {
    let robot = urdf_rs::read_from_string(text)
        .map_err(|e| ScrewError::Urdf(format!("not a valid URDF: {e}")))?;
    if robot.joints.is_empty() {
        return Err(ScrewError::Urdf(format!(
            "robot '{}' has no joints",
            robot.name
        )));
    }
    let mut children: HashMap<&str, Vec<usize>> = HashMap::new();
    let mut has_parent: HashMap<&str, usize> = HashMap::new();
    for (i, j) in robot.joints.iter().enumerate() {
        children.entry(j.parent.link.as_str()).or_default().push(i);
        if let Some(prev) = has_parent.insert(j.child.link.as_str(), i) {
            return Err(ScrewError::Urdf(format!(
                "link '{}' is the child of two joints ('{}' and '{}')",
                j.child.link, robot.joints[prev].name, j.name
            )));
        }
    }
    let roots: Vec<&str> = robot
        .joints
        .iter()
        .map(|j| j.parent.link.as_str())
        .filter(|l| !has_parent.contains_key(l))
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect();
    if roots.len() != 1 {
        return Err(ScrewError::Urdf(format!(
            "not a chain: expected one root link, found {} ({})",
            roots.len(),
            roots.join(", ")
        )));
    }
    let mut link = roots[0];
    let mut g = Rigid::identity();
    let mut joints = Vec::new();
    let mut visited = 0usize;
    loop {
        let next = children.get(link).map(|v| v.as_slice()).unwrap_or(&[]);
        match next.len() {
            0 => break,
            1 => {}
            n => {
                let names: Vec<&str> = next
                    .iter()
                    .map(|&i| robot.joints[i].name.as_str())
                    .collect();
                return Err(ScrewError::Urdf(format!(
                    "not a chain: link '{link}' has {n} child joints ({}); a serial arm has one",
                    names.join(", ")
                )));
            }
        }
        visited += 1;
        if visited > robot.joints.len() {
            return Err(ScrewError::Urdf(
                "not a chain: the joints form a loop".into(),
            ));
        }
        let j = &robot.joints[next[0]];
        if j.mimic.is_some() {
            return Err(ScrewError::Urdf(format!(
                "joint '{}' is a mimic joint (not supported)",
                j.name
            )));
        }
        g = g.mul(&pose_of(&j.origin)?);
        let axis = Vector3::new(j.axis.xyz.0[0], j.axis.xyz.0[1], j.axis.xyz.0[2]);
        let axis_unit = || -> Result<Vector3<f64>> {
            let n = axis.norm();
            if n.is_nan() || n <= 1e-12 || !n.is_finite() {
                return Err(ScrewError::Urdf(format!(
                    "joint '{}' has a zero or non-finite axis",
                    j.name
                )));
            }
            Ok(g.r * (axis / n))
        };
        use urdf_rs::JointType as T;
        let joint = match j.joint_type {
            T::Fixed => None,
            T::Revolute => Some(Joint::revolute(axis_unit()?, g.p)?.with_limits(j.limit.lower, j.limit.upper)),
            T::Continuous => Some(Joint::revolute(axis_unit()?, g.p)?),
            T::Prismatic => Some(Joint::prismatic(axis_unit()?)?.with_limits(j.limit.lower, j.limit.upper)),
            ref other => {
                return Err(ScrewError::Urdf(format!(
                    "joint '{}' is {other:?}; only revolute, continuous, prismatic and fixed joints make a serial arm",
                    j.name
                )))
            }
        };
        if let Some(mut jt) = joint {
            if jt.limits.0 > jt.limits.1 || (jt.limits.0 == 0.0 && jt.limits.1 == 0.0) {
                // URDF's default limit is 0..0: treat as no limit rather than a locked joint
                jt.limits = (f64::NEG_INFINITY, f64::INFINITY);
            }
            joints.push(jt.with_name(j.name.clone()));
        }
        link = j.child.link.as_str();
    }
    if visited != robot.joints.len() {
        return Err(ScrewError::Urdf(format!(
            "not a chain: {} of {} joints are off the path from the root to the tip",
            robot.joints.len() - visited,
            robot.joints.len()
        )));
    }
    if joints.is_empty() {
        return Err(ScrewError::Urdf("the chain has no moving joints".into()));
    }
    Ok(Chain::new(joints, g).with_name(robot.name.clone()))
}

/// Why the numerical IK stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum StopReason {
    /// Position and orientation errors below the tolerances.
    Converged,
    /// `max_iter` iterations without converging.
    IterationLimit,
    /// The step became negligible without converging (a joint limit or a singularity holds
    /// the arm; the pose may be out of reach).
    Stalled,
}

/// Options of [`ik_dls`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DlsOptions {
    /// Maximum iterations (200).
    pub max_iter: usize,
    /// Position tolerance in the chain's length unit (1e-10).
    pub tol_pos: f64,
    /// Orientation tolerance in radians (1e-10).
    pub tol_rot: f64,
    /// Damping λ of (J Jᵀ + λ² I) (1e-3); raised automatically when a step does not help.
    pub damping: f64,
    /// Largest joint step per iteration (0.5 rad or length unit).
    pub max_step: f64,
}

impl Default for DlsOptions {
    fn default() -> Self {
        DlsOptions {
            max_iter: 200,
            tol_pos: 1e-10,
            tol_rot: 1e-10,
            damping: 1e-3,
            max_step: 0.5,
        }
    }
}

/// The result of [`ik_dls`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct IkReport {
    /// The joints reached (inside the limits).
    pub q: Vec<f64>,
    /// Iterations used.
    pub iterations: usize,
    /// Final position error.
    pub pos_error: f64,
    /// Final orientation error (radians).
    pub rot_error: f64,
    /// Why it stopped.
    pub stop: StopReason,
}

fn errors(target: &Rigid, g: &Rigid) -> (Vector6<f64>, f64, f64) {
    // spatial error twist: e^{ξ̂} g = g_d
    let d = target.mul(&g.inverse());
    let xi = log_se3_parts(&d.r, &d.p);
    let rot = Vector3::new(xi[3], xi[4], xi[5]).norm();
    (xi, (target.p - g.p).norm(), rot)
}

/// Damped-least-squares IK ([LP17] §6.2; Wampler's DLS): Δq = Jᵀ(J Jᵀ + λ²I)⁻¹ ξ with J the
/// spatial Jacobian and ξ = log(g_d g(q)⁻¹)∨, each iterate clamped into the joint limits; λ is
/// raised when a step increases the error and lowered when it helps. Returns a report with a
/// stop reason (not an error) when it does not converge; errors only on bad input.
pub fn ik_dls(
    chain: &Chain,
    data: &mut ChainData,
    target: &Rigid,
    q0: &[f64],
    opts: &DlsOptions,
) -> Result<IkReport> {
    if q0.len() != chain.dof() {
        return Err(ScrewError::WrongLength {
            what: "initial joints".into(),
            expected: chain.dof(),
            got: q0.len(),
        });
    }
    if target
        .r
        .iter()
        .chain(target.p.iter())
        .any(|x| !x.is_finite())
    {
        return Err(ScrewError::NotFinite {
            what: "target pose".into(),
        });
    }
    let limits = chain.limits();
    let clamp = |q: &mut DVector<f64>| {
        for (i, (lo, hi)) in limits.iter().enumerate() {
            q[i] = q[i].clamp(*lo, *hi);
        }
    };
    let mut q = DVector::from_column_slice(q0);
    clamp(&mut q);
    let mut lambda = opts.damping;
    let g = chain.fk(q.as_slice(), data)?;
    let (mut xi, mut ep, mut er) = errors(target, &g);
    let mut cost = xi.norm_squared();
    let mut it = 0;
    let mut stalled = 0;
    while it < opts.max_iter {
        if ep <= opts.tol_pos && er <= opts.tol_rot {
            return Ok(IkReport {
                q: q.as_slice().to_vec(),
                iterations: it,
                pos_error: ep,
                rot_error: er,
                stop: StopReason::Converged,
            });
        }
        it += 1;
        let j = chain.jacobian_spatial(q.as_slice(), data)?.clone();
        let a: Matrix6<f64> = &j * j.transpose() + Matrix6::identity() * (lambda * lambda);
        let y = match a.cholesky() {
            Some(c) => c.solve(&xi),
            None => {
                lambda *= 10.0;
                continue;
            }
        };
        let mut dq = j.transpose() * y;
        let n = dq.amax();
        if n > opts.max_step {
            dq *= opts.max_step / n;
        }
        let mut qn = &q + &dq;
        clamp(&mut qn);
        let moved = (&qn - &q).amax();
        let gn = chain.fk(qn.as_slice(), data)?;
        let (xin, epn, ern) = errors(target, &gn);
        let cn = xin.norm_squared();
        if cn < cost {
            q = qn;
            xi = xin;
            ep = epn;
            er = ern;
            cost = cn;
            lambda = (lambda * 0.5).max(1e-9);
            stalled = if moved < 1e-14 { stalled + 1 } else { 0 };
        } else {
            lambda = (lambda * 4.0).min(1e6);
            stalled += 1;
        }
        if stalled >= 30 {
            return Ok(IkReport {
                q: q.as_slice().to_vec(),
                iterations: it,
                pos_error: ep,
                rot_error: er,
                stop: StopReason::Stalled,
            });
        }
    }
    let stop = if ep <= opts.tol_pos && er <= opts.tol_rot {
        StopReason::Converged
    } else {
        StopReason::IterationLimit
    };
    Ok(IkReport {
        q: q.as_slice().to_vec(),
        iterations: it,
        pos_error: ep,
        rot_error: er,
        stop,
    })
}
