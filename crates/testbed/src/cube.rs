//! Manipulating the cube (§5.9, §6.1.2, §6.3, §6.4.4): contact frames on its faces, finger
//! reconfiguration by Lie-bracket rolling on a face (the sphere-on-plane fields, Eq 5.2, on the
//! unfolded cube of [`contact::cube`]), face switching across an edge (the contact normal turned
//! about the edge, §5.9, §6.3.2) with IK solutions pruned so the wrist does not flip (§6.4.4),
//! and reconfigurable rotation of the cube (Fig 5.29 on the cube, which the dissertation did not
//! reach, §6.3).
//!
//! Reconfiguration goals ([`CubeGoal`]): `Recentre` slides the contact back to the grasp's
//! point on its face (torque-free contacts); `Home` is the finger's grasp orientation in the palm, its fingertip
//! centre on the line through its grasp centre along the station's x-axis, at the grasp's
//! squeeze from the face that line meets. While the cube turns by less than 45° about z that
//! face is the one the finger is on (the contact on the fingertip moves off its tip by the
//! turn); past 45° it is the next face, and the finger switches faces across the vertical edge.

use contact::cube::CubeNet;
use contact::rolling::ContactPair;
use contact::surface::Surface;
use contact::ContactModel;
use nalgebra::{Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3};

use crate::arms::Arm;
use crate::bench::{Bench, ObjectKind};
use crate::edge::{clipped_sensor_forces, EdgeCall, EdgeRule};
use crate::error::{Result, TestbedError};
use crate::log::ProcedureRecord;
use crate::procedures::{fit_psi, flow_states, thinned_poses, Loop, Paths, Sim};

fn perr(procedure: &str, e: impl std::fmt::Display) -> TestbedError {
    TestbedError::Procedure {
        procedure: procedure.into(),
        message: e.to_string(),
    }
}

/// The contact frame on the cube (object frame) for a fingertip centre at `centre_o`: the face
/// frame [e_u, e_v, −n] of the nearest face, at the nearest point (z into the cube, as the
/// ball's Gauss frame). None for a ball bench or a centre inside the cube.
pub fn face_contact_frame(bench: &Bench, centre_o: &Vector3<f64>) -> Option<Isometry3<f64>> {
    if bench.object.kind != ObjectKind::Cube {
        return None;
    }
    let net = CubeNet::new(bench.object.size).ok()?;
    let fp = net.nearest(centre_o)?;
    let g = net.face_frame(fp.face).ok()?;
    Some(g * Isometry3::translation(fp.u, fp.v, 0.0))
}

/// IK branch pruning for face switching (§6.4.4): a solution is refused when a wrist joint
/// (4, 5, 6) would move more than `max_wrist_step` or any other joint more than `max_step`
/// from the previous point, or when θ5 changes sign away from the wrist singularity (the
/// "flip" (θ4 + π, −θ5, θ6 + π) that reaches the same pose).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkPruning {
    /// Largest wrist joint change between path points, rad.
    pub max_wrist_step: f64,
    /// Largest change of joints 1–3 between path points, rad.
    pub max_step: f64,
    /// |θ5| below which a sign change is not a flip (near the singularity), rad.
    pub singular_band: f64,
}

impl Default for IkPruning {
    fn default() -> Self {
        Self {
            max_wrist_step: 25f64.to_radians(),
            max_step: 10f64.to_radians(),
            singular_band: 3f64.to_radians(),
        }
    }
}

/// IK of arm `i` at `g_pf` (palm) near `near`, with the pruning: the admitted solution closest
/// to `near` among those kept, and 1 if the plain closest-solution rule (§5.11) would have
/// chosen a pruned one (a flip or a jump), else 0.
pub fn ik_pruned(
    arm: &Arm,
    i: usize,
    g_pf: &Isometry3<f64>,
    near: &[f64; 6],
    prune: &IkPruning,
) -> Result<([f64; 6], usize)> {
    let local = arm.station().inverse() * g_pf;
    let sols = arm
        .puma()
        .ik(&screw::Rigid::from_isometry(&local))
        .map_err(|e| TestbedError::Kinematics {
            arm: i,
            message: e.to_string(),
        })?;
    let admitted = arm.puma().limits.filter(&sols);
    let plain = screw::puma::choose_closest(&admitted, near);
    let kept: Vec<[f64; 6]> = admitted
        .iter()
        .map(|q| screw::puma::unwrap_near(q, near))
        .filter(|q| {
            let wrist_ok = (3..6).all(|j| (q[j] - near[j]).abs() <= prune.max_wrist_step);
            let arm_ok = (0..3).all(|j| (q[j] - near[j]).abs() <= prune.max_step);
            let flip = q[4].signum() != near[4].signum()
                && near[4].abs() > prune.singular_band
                && q[4].abs() > prune.singular_band;
            wrist_ok && arm_ok && !flip
        })
        .collect();
    let chosen = screw::puma::choose_closest(&kept, near);
    // Pruned: the plain rule (closest admitted solution, §5.11) would have taken a refused one.
    let pruned = match (plain, chosen) {
        (Some(p), Some(c)) => usize::from(p.iter().zip(&c).any(|(x, y)| (x - y).abs() > 1e-9)),
        (Some(_), None) => 1,
        _ => 0,
    };
    chosen
        .map(|q| (q, pruned))
        .ok_or_else(|| TestbedError::Kinematics {
            arm: i,
            message: format!(
                "no IK solution without a wrist flip or a jump ({} admitted, all pruned)",
                admitted.len()
            ),
        })
}

/// One finger on the cube: the sphere-on-plane model of its contact (§5.8: a sphere fingertip on
/// a face is Eq 5.2's system) and the grasp it returns to.
#[derive(Debug, Clone, PartialEq)]
pub struct CubeFinger {
    /// The finger's rolling model: a sphere of the rolling radius on a plane (Eq 5.2).
    pub pair: ContactPair,
    /// Rolling radius r_f − δ/2: the distance from the fingertip centre to the world's contact
    /// point (the middle of the overlap), the radius the fingertip really rolls on when it is
    /// squeezed by δ into the face.
    pub r_roll: f64,
    /// Rotation from the contact model's finger frame to ours (fixed at the grasp).
    pub r_c: UnitQuaternion<f64>,
    /// Squeeze: fingertip radius minus the centre's distance from the face at the grasp, in.
    pub depth: f64,
    /// Believed fingertip pose (palm) at the grasp.
    pub grasp: Isometry3<f64>,
    /// The grasp's contact point on its face (face-local u, v).
    pub grasp_point: [f64; 2],
}

/// Where a reconfiguration takes a finger.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CubeGoal {
    /// Slide the contact back to the grasp's point on the face it is on (the face centre line:
    /// the normal force passes through the cube's centre, so the four contacts stay torque-free
    /// about z), the finger's orientation relative to the face kept — the bracket motions that
    /// "slide the finger along the object" (§6.4.3). The default.
    Recentre,
    /// The home of the module doc (grasp orientation in the palm, centre on the station line),
    /// switching faces across an edge when the station line meets another face.
    Home,
}

/// The hand on the cube: the unfolded cube, the contact pair and the four fingers' models.
#[derive(Debug, Clone)]
pub struct CubeHand {
    /// The unfolded cube (§5.9, Fig 5.14).
    pub net: CubeNet,
    /// Fingertip radius, in.
    pub r_f: f64,
    /// The fingers.
    pub fingers: Vec<CubeFinger>,
    /// IK pruning.
    pub prune: IkPruning,
    /// Edge rule (closed loop).
    pub rule: EdgeRule,
    /// Recentre goal: fingers 1, 2 (one opposing pair) go this much above their grasp point on
    /// the face, fingers 3, 4 (the other pair) this much below, in. Opposing contacts stay at one
    /// height, so their normal forces stay collinear; the neighbouring arms get apart.
    pub stagger: f64,
}

/// Where a finger touches the cube and in which state (face-local sphere-on-plane coordinates
/// α = (u_f, v_f, u, v, ψ), u, v on the face).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CubeContact {
    /// Face number (contact::cube numbering).
    pub face: usize,
    /// State on that face.
    pub state: [f64; 5],
}

impl CubeHand {
    /// The hand of `sim` as it holds the cube now (after `acquire`): each finger's model frame
    /// fixed so that its state is (0, 0, u, v, 0) (Table 6.3's form on the face it touches).
    pub fn from_grasp(sim: &Sim) -> Result<Self> {
        if sim.bench.object.kind != ObjectKind::Cube {
            return Err(perr("cube hand", "the bench's object is not the cube"));
        }
        let net = CubeNet::new(sim.bench.object.size).map_err(|e| perr("cube hand", e))?;
        let r_f = sim.bench.fingers.first().map(|f| f.radius).unwrap_or(1.375);
        let mut fingers = Vec::new();
        for i in 0..sim.arms.len() {
            let g = sim.arms.arm(i)?.believed_fingertip();
            let g_of = sim.object_believed.inverse() * g * Isometry3::translation(-r_f, 0.0, 0.0);
            let c = g_of.translation.vector;
            let fp = net
                .nearest(&c)
                .ok_or_else(|| perr("cube hand", format!("finger {} inside the cube", i + 1)))?;
            let frame = net.face_frame(fp.face).map_err(|e| perr("cube hand", e))?;
            let local = frame.inverse() * g_of;
            let depth = r_f + local.translation.vector.z;
            let r_roll = r_f - 0.5 * depth.clamp(0.0, r_f);
            let pair = ContactPair::sphere_plane(r_roll).map_err(|e| perr("cube hand", e))?;
            let a0 = [0.0, 0.0, fp.u, fp.v, 0.0];
            let model = pair.relative_pose(&a0).map_err(|e| perr("cube hand", e))?;
            fingers.push(CubeFinger {
                pair,
                r_roll,
                r_c: model.rotation.inverse() * local.rotation,
                depth,
                grasp: g,
                grasp_point: [fp.u, fp.v],
            });
        }
        Ok(Self {
            net,
            r_f,
            fingers,
            prune: IkPruning::default(),
            rule: EdgeRule::default(),
            stagger: 0.0,
        })
    }

    /// Fingertip pose (palm) of finger `i` in state `s` on face `face` of the believed cube:
    /// the plane pair's relative pose on that face (Eq 3.28 with V = 0 integrated), moved into
    /// the face by the grasp's squeeze.
    pub fn pose(&self, sim: &Sim, i: usize, face: usize, s: &[f64; 5]) -> Result<Isometry3<f64>> {
        let f = self.finger(i)?;
        let frame = self
            .net
            .face_frame(face)
            .map_err(|e| perr("cube pose", e))?;
        let g = f.pair.relative_pose(s).map_err(|e| perr("cube pose", e))?;
        // The model puts the centre r_roll from the face; the grasp's is r_f − δ.
        let g = Isometry3::translation(0.0, 0.0, f.r_roll - (self.r_f - f.depth)) * g;
        let g = Isometry3::from_parts(g.translation, g.rotation * f.r_c);
        Ok(sim.object_believed * frame * g * Isometry3::translation(self.r_f, 0.0, 0.0))
    }

    fn finger(&self, i: usize) -> Result<&CubeFinger> {
        self.fingers.get(i).ok_or(TestbedError::Index {
            what: "finger",
            index: i,
            len: self.fingers.len(),
        })
    }

    /// The state on face `face` of a fingertip pose `g_pf` (palm) near `guess`: the centre's
    /// projection on the face, the fingertip point facing the face, ψ fitted.
    pub fn state_on(
        &self,
        sim: &Sim,
        i: usize,
        face: usize,
        g_pf: &Isometry3<f64>,
        guess: &[f64; 5],
    ) -> Result<[f64; 5]> {
        let f = self.finger(i)?;
        let frame = self
            .net
            .face_frame(face)
            .map_err(|e| perr("cube state", e))?;
        let g_of =
            sim.object_believed.inverse() * g_pf * Isometry3::translation(-self.r_f, 0.0, 0.0);
        let local = frame.inverse() * g_of;
        let (u, v) = (local.translation.vector.x, local.translation.vector.y);
        let r_model = local.rotation * f.r_c.inverse();
        let towards = r_model.inverse() * Vector3::z();
        let (u_f, v_f) = Surface::Sphere { r: self.r_f }
            .inverse(&(towards * self.r_f), (guess[0], guess[1]))
            .map_err(|e| perr("cube state", e))?;
        let psi = fit_psi(&f.pair, &[u_f, v_f, u, v, guess[4]], &r_model, guess[4]);
        Ok([u_f, v_f, u, v, psi])
    }
}

impl CubeHand {
    /// Where finger `i` touches the believed cube now (nearest face to its centre).
    pub fn contact(&self, sim: &Sim, i: usize, guess: &[f64; 5]) -> Result<CubeContact> {
        let g = sim.arms.arm(i)?.believed_fingertip();
        let c = (sim.object_believed.inverse() * g * Point3::new(-self.r_f, 0.0, 0.0)).coords;
        let fp = self
            .net
            .nearest(&c)
            .ok_or_else(|| perr("cube contact", format!("finger {} inside the cube", i + 1)))?;
        Ok(CubeContact {
            face: fp.face,
            state: self.state_on(sim, i, fp.face, &g, guess)?,
        })
    }

    /// Finger `i`'s home on the believed cube (module doc): the face the station line meets and
    /// the goal state there (clamped to the face, 0.05 in inside its edges).
    pub fn home(&self, sim: &Sim, i: usize, prefer: usize) -> Result<CubeContact> {
        let f = self.finger(i)?;
        let a = self.net.half();
        let arm = sim.arms.arm(i)?;
        let d_o = sim.object_believed.rotation.inverse() * (arm.station().rotation * Vector3::x());
        let c0 =
            (sim.object_believed.inverse() * f.grasp * Point3::new(-self.r_f, 0.0, 0.0)).coords;
        let offset = a + self.r_f - f.depth;
        let mut best: Option<(f64, usize, Vector3<f64>)> = None;
        for (face, n) in contact::cube::FACE_NORMALS {
            let n = Vector3::from(n);
            let nd = n.dot(&d_o);
            if nd > -0.2 {
                continue;
            }
            let s = (offset - n.dot(&c0)) / nd;
            let p = c0 + d_o * s;
            let frame = self
                .net
                .face_frame(face)
                .map_err(|e| perr("cube home", e))?;
            let l = frame.inverse() * Point3::from(p);
            let over = (l.x.abs() - a).max(l.y.abs() - a).max(0.0);
            let score = over + if face == prefer { 0.0 } else { 1e-9 };
            if best.as_ref().map_or(true, |b| score < b.0) {
                best = Some((score, face, p));
            }
        }
        let (_, face, p) =
            best.ok_or_else(|| perr("cube home", "no face meets the station line"))?;
        let frame = self
            .net
            .face_frame(face)
            .map_err(|e| perr("cube home", e))?;
        let l = frame.inverse() * Point3::from(p);
        let m = a - 0.05;
        let centre = frame * Point3::new(l.x.clamp(-m, m), l.y.clamp(-m, m), -(self.r_f - f.depth));
        let rot = sim.object_believed.rotation.inverse() * f.grasp.rotation;
        let g_of = Isometry3::from_parts(Translation3::from(centre.coords), rot);
        let g_pf = sim.object_believed * g_of * Isometry3::translation(self.r_f, 0.0, 0.0);
        let state = self.state_on(sim, i, face, &g_pf, &[0.0; 5])?;
        Ok(CubeContact { face, state })
    }
}

/// What one finger's cube reconfiguration did.
#[derive(Debug, Clone, PartialEq)]
pub struct CubeReconfig {
    /// Commands before and after the reduction.
    pub commands: (usize, usize),
    /// Steering error of the rolling plan.
    pub error: f64,
    /// Faces (from, to) when the finger switched faces.
    pub switched: Option<(usize, usize)>,
    /// IK solutions pruned (§6.4.4).
    pub pruned: usize,
    /// Farthest the plan's contact went beyond the face's edges, in (0: stayed on the face).
    pub overshoot: f64,
    /// Closed loop: the edge rule's call before a switch.
    pub edge_call: Option<EdgeCall>,
}

/// Joint path of arm `i` through fingertip poses, by pruned IK from its current joints.
fn path_through(
    sim: &Sim,
    hand: &CubeHand,
    i: usize,
    poses: &[Isometry3<f64>],
    pruned: &mut usize,
) -> Result<Vec<[f64; 6]>> {
    let arm = sim.arms.arm(i)?;
    let mut q = arm.joints();
    let mut out = vec![q];
    for (k, g) in poses.iter().enumerate() {
        let (qn, p) = ik_pruned(arm, i, g, &q, &hand.prune).map_err(|e| {
            let local = arm.station().inverse() * g;
            perr(
                "cube path",
                format!(
                    "robot {} at point {k} of {} (fingertip at {:.2?} in the station frame, turned {:.0}°): {e}",
                    i + 1,
                    poses.len(),
                    local.translation.vector.as_slice(),
                    local.rotation.angle().to_degrees()
                ),
            )
        })?;
        *pruned += p;
        out.push(qn);
        q = qn;
    }
    Ok(out)
}

/// Reconfigure finger `i` to its home on the cube (module doc), the cube held still by the
/// others (Eq 3.28 with V = 0): if the home is on another face, first roll to the shared edge
/// on the current face, turn the contact normal about the edge onto the new face (face
/// switching, §5.9, §6.3.2) and go on there; each leg is a SUPCI plan on the sphere-on-plane
/// fields (Eq 5.2) re-integrated with RK4, followed by pruned IK (§6.4.4). Closed loop: the
/// start state's fingertip point comes from the sensors' force centroid (§5.4), and a face switch
/// asks the edge rule (§6.3.2) first — it proceeds either way; the call is reported.
pub fn reconfigure_cube_finger(
    sim: &mut Sim,
    hand: &CubeHand,
    i: usize,
    goal: CubeGoal,
    lp: Loop,
) -> Result<CubeReconfig> {
    // The state comes from the kinematics on the believed cube, in both loops. The closed loop
    // used to take (u_f, v_f) from the force centroid: that contradicts the finger's pose, the
    // plan's first point jumps and the cube slips back (33° of 45° commanded, then no IK at
    // point 0); and after a 15° step the contact sits ≈0.4 in along v from the fingertip's
    // middle, past the sensor grid (±2s = 0.375 in), where the centroid only reads the grid's
    // edge (decision 0771).
    let cur = hand.contact(sim, i, &[0.0; 5])?;
    let home = match goal {
        CubeGoal::Home => hand.home(sim, i, cur.face)?,
        CubeGoal::Recentre => {
            let p = hand.finger(i)?.grasp_point;
            let up = if i < 2 { hand.stagger } else { -hand.stagger };
            let m = hand.net.half() - 0.5;
            CubeContact {
                face: cur.face,
                state: [
                    cur.state[0],
                    cur.state[1],
                    (p[0] + up).clamp(-m, m),
                    p[1],
                    cur.state[4],
                ],
            }
        }
    };
    reconfigure_to(sim, hand, i, cur, home, lp)
}

/// Roll finger `i` from its contact `cur` to `home` (any face adjacent to `cur.face` or the same
/// face): on another face, roll to the shared edge, turn the contact normal about the edge onto
/// the new face (§5.9, §6.3.2) and roll on there; pruned IK throughout (§6.4.4).
pub fn reconfigure_to(
    sim: &mut Sim,
    hand: &CubeHand,
    i: usize,
    cur: CubeContact,
    home: CubeContact,
    lp: Loop,
) -> Result<CubeReconfig> {
    let mut out = CubeReconfig {
        commands: (0, 0),
        error: 0.0,
        switched: None,
        pruned: 0,
        overshoot: 0.0,
        edge_call: None,
    };
    let mut state = cur.state;
    let mut face = cur.face;
    if home.face != cur.face {
        // Leg 1: roll to the shared edge on the current face (the home clamped to this face).
        let (_, axis, _) =
            CubeNet::fold(cur.face, home.face).map_err(|e| perr("face switch", e))?;
        let edge_goal = {
            let a = hand.net.half();
            let n_to = CubeNet::normal(home.face).map_err(|e| perr("face switch", e))?;
            let (e_u, e_v) =
                CubeNet::rolling_directions(cur.face).map_err(|e| perr("face switch", e))?;
            let (du, dv) = (n_to.dot(&e_u), n_to.dot(&e_v));
            let m = a - 0.02;
            let mut g = state;
            if du.abs() > 0.5 {
                g[2] = du.signum() * m;
            }
            if dv.abs() > 0.5 {
                g[3] = dv.signum() * m;
            }
            // Keep the orientation the home asks for (on the current face) where the current
            // face's chart has it; else (e.g. a finger that will point down onto the top face)
            // keep the current orientation and only roll to the edge (§6.3.2).
            let h = hand
                .pose(sim, i, home.face, &home.state)
                .and_then(|g_home| hand.state_on(sim, i, cur.face, &g_home, &state))
                .unwrap_or(state);
            [h[0], h[1], g[2], g[3], h[4]]
        };
        let (c, e, o) = roll(sim, hand, i, face, &state, &edge_goal, &mut out.pruned)?;
        out.commands.0 += c.0;
        out.commands.1 += c.1;
        out.error = out.error.max(e);
        out.overshoot = out.overshoot.max(o);
        if sim.world.dropped() {
            return Ok(out);
        }
        if lp == Loop::Closed {
            let cnt = sim.world.contacts()[i];
            let tip = sim.arms.arm(i)?.fingertip();
            let model = sim.sensors.model().clone();
            let forces = clipped_sensor_forces(
                &model,
                &cnt,
                &tip,
                &sim.world.object_pose(),
                hand.net.half(),
                hand.r_f,
            );
            let r: [f64; 6] = std::array::from_fn(|k| model.volts(forces[k], 0.0));
            out.edge_call = Some(edge_call_any_side(&hand.rule, &r));
        }
        // Leg 2: turn about the edge (the contact normal rotated onto the new face).
        let g = sim.arms.arm(i)?.believed_fingertip();
        let g_of = sim.object_believed.inverse() * g * Isometry3::translation(-hand.r_f, 0.0, 0.0);
        let c = g_of.translation.vector;
        let a = hand.net.half();
        let n_from = CubeNet::normal(cur.face).map_err(|e| perr("face switch", e))?;
        let n_to = CubeNet::normal(home.face).map_err(|e| perr("face switch", e))?;
        let e = n_from * a + n_to * a + axis * axis.dot(&c);
        let w = (c - e).normalize();
        let turn_axis = w.cross(&n_to);
        let beta = w.angle(&n_to);
        let mut poses = Vec::new();
        if let Some(ax) = Unit::try_new(turn_axis, 1e-9) {
            let m = ((beta / 2f64.to_radians()).ceil() as usize).max(1);
            for k in 1..=m {
                let r = UnitQuaternion::from_axis_angle(&ax, beta * k as f64 / m as f64);
                let about = Isometry3::from_parts(Translation3::from(e - r * e), r);
                poses.push(
                    sim.object_believed * about * g_of * Isometry3::translation(hand.r_f, 0.0, 0.0),
                );
            }
        }
        let path = path_through(sim, hand, i, &poses, &mut out.pruned)?;
        let mut paths: Paths = vec![None; sim.arms.len()];
        paths[i] = Some(path);
        let (b, af) = sim.execute(&format!("face switch finger {}", i + 1), &paths)?;
        out.commands.0 += b;
        out.commands.1 += af;
        out.switched = Some((cur.face, home.face));
        face = home.face;
        let g = sim.arms.arm(i)?.believed_fingertip();
        state = hand.state_on(sim, i, face, &g, &state)?;
        if sim.world.dropped() {
            return Ok(out);
        }
    }
    let (c, e, o) = roll(sim, hand, i, face, &state, &home.state, &mut out.pruned)?;
    out.commands.0 += c.0;
    out.commands.1 += c.1;
    out.error = out.error.max(e);
    out.overshoot = out.overshoot.max(o);
    Ok(out)
}

/// The edge rule on any side of the sensor grid: the stated rule (top sensors 1, 2, 6) and the
/// same rule for the bottom (3, 4, 5) and the two side columns (2, 3) and (5, 6), whose nominal
/// share is 1/3 instead of 1/2 (a vertical edge unloads a side column).
pub fn edge_call_any_side(rule: &EdgeRule, r: &[f64; 6]) -> EdgeCall {
    let total: f64 = r.iter().sum();
    if total.is_nan() || total < rule.min_total {
        return EdgeCall::NoContact;
    }
    let sides: [(&[usize], f64); 4] = [
        (&[0, 1, 5], 1.0),
        (&[2, 3, 4], 1.0),
        (&[1, 2], 2.0 / 3.0),
        (&[4, 5], 2.0 / 3.0),
    ];
    for (set, scale) in sides {
        let s: f64 = set.iter().map(|&k| r[k]).sum();
        if s / total < rule.top_fraction * scale {
            return EdgeCall::Edge;
        }
    }
    EdgeCall::Face
}

/// One rolling leg on `face` from `from` to `to`: SUPCI plan, RK4 samples, pruned IK, execute.
/// Returns (commands, steering error, overshoot beyond the face's edges).
fn roll(
    sim: &mut Sim,
    hand: &CubeHand,
    i: usize,
    face: usize,
    from: &[f64; 5],
    to: &[f64; 5],
    pruned: &mut usize,
) -> Result<((usize, usize), f64, f64)> {
    let finger = hand.finger(i)?;
    let sys =
        contact::rolling::sphere_plane_system(finger.r_roll).map_err(|e| perr("cube roll", e))?;
    let sys = steer::lie_system::LieSystem::new(sys).map_err(|e| perr("cube roll", e))?;
    let opts = steer::SteerOptions {
        tol: sim.options.steer_tol,
        max_iter: sim.options.steer_passes,
        max_len: 3,
        critical_distance: sim.options.steer_critical_distance,
        ..steer::SteerOptions::default()
    };
    let report = steer::steer(&sys, from, to, &opts).map_err(|e| perr("cube roll", e))?;
    sim.log.events.push(format!(
        "cube: roll finger {} on face {face}: from {from:.4?} to {to:.4?}: {:?}, error {:.2e}",
        i + 1,
        report.stop,
        report.error
    ));
    let states = flow_states(&finger.pair, from, &report, sim.options.flow_step)
        .map_err(|e| perr("cube roll", e))?;
    let half = hand.net.half();
    let overshoot = states
        .iter()
        .map(|s| (s[2].abs() - half).max(s[3].abs() - half).max(0.0))
        .fold(0.0, f64::max);
    let poses: Vec<Isometry3<f64>> = thinned_poses(&states, sim.options.path_step, |s| {
        hand.pose(sim, i, face, s)
    })?
    .into_iter()
    .map(|(_, g)| g)
    .collect();
    let path = path_through(sim, hand, i, &poses, pruned)?;
    let mut paths: Paths = vec![None; sim.arms.len()];
    paths[i] = Some(path);
    let c = sim.execute(&format!("cube reconfigure finger {}", i + 1), &paths)?;
    Ok((c, report.error, overshoot))
}

/// Reconfigurable rotation of the cube (Fig 5.29 on the cube): repeat {fixed-point rotation by
/// `step` (PCwF, Eq 3.20), reconfigure each finger to its home ([`reconfigure_cube_finger`]),
/// (closed loop) the fuzzy slip check} until `target`, a short rotation, a failed
/// reconfiguration or a drop.
pub fn reconfigurable_cube(
    sim: &mut Sim,
    axis: &Vector3<f64>,
    target: f64,
    step: f64,
    goal: CubeGoal,
    stagger: f64,
    lp: Loop,
) -> Result<ProcedureRecord> {
    let name = match lp {
        Loop::Open => "reconfigurable cube (open loop)",
        Loop::Closed => "reconfigurable cube (closed loop)",
    };
    let mut hand = CubeHand::from_grasp(sim)?;
    hand.stagger = if stagger.is_finite() { stagger } else { 0.0 };
    let mut rec = ProcedureRecord::new(name);
    rec.notes
        .push(format!("goal: {goal:?}, stagger {stagger} in"));
    let closed = lp == Loop::Closed;
    sim.rotate_in_steps(rec, axis, (target, step), ContactModel::Pcwf, closed, |sim, rec, done| {
        for i in 0..sim.arms.len() {
            match reconfigure_cube_finger(sim, &hand, i, goal, lp) {
                Ok(c) => {
                    rec.commands_before += c.commands.0;
                    rec.commands_after += c.commands.1;
                    let (_, _, yaw) = sim.world.object_pose().rotation.euler_angles();
                    let n_i = sim.world.contacts()[i].normal_force;
                    rec.notes.push(format!(
                        "{:.1}°: finger {} (cube turned {:.1}°, N = {n_i:.2} lbf) error {:.2e}{}, {} IK solutions pruned, overshoot {:.3} in{}",
                        done.to_degrees(),
                        i + 1,
                        yaw.to_degrees(),
                        c.error,
                        c.switched
                            .map(|(a, b)| format!(", switched face {a} → {b}"))
                            .unwrap_or_default(),
                        c.pruned,
                        c.overshoot,
                        c.edge_call
                            .map(|e| format!(", edge rule: {e:?}"))
                            .unwrap_or_default()
                    ));
                }
                Err(e) => {
                    return Ok(Some(format!(
                        "reconfiguration of finger {} failed at {:.1}°: {e}",
                        i + 1,
                        done.to_degrees()
                    )));
                }
            }
            if sim.world.dropped() {
                return Ok(Some(format!(
                    "dropped during reconfiguration after {:.1}°",
                    done.to_degrees()
                )));
            }
        }
        Ok(None)
    })
}
