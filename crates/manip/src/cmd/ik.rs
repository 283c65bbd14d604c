//! `manip ik`: inverse kinematics (DESIGN.md contract):
//! `manip ik --robot puma560 [--tool finger] --pose m00,m01,..,m33 [--near q1,..,q6] [--json]`
//! → `{"solutions": [[q1..q6], ...], "chosen": [q1..q6]}`; unreachable → exit 2.
//!
//! The PUMA uses the analytic IK (all solutions, §5.11); `chosen` is the one closest to
//! `--near`, or without it the dissertation's rule from rest (smaller θ₃, then closest to zero).
//! Extra fields: `within_limits` (per solution, the published PUMA limits), `wrist_singular`.
//! A URDF robot uses damped least squares from `--near` (or zero): one solution, and a report.

use crate::cmd::{parse_list, print_json};
use crate::error::CliError;
use screw::puma::{choose_closest, choose_dissertation, IkOptions};
use screw::robot::Robot;
use screw::urdf::{ik_dls, DlsOptions, StopReason};
use screw::{Rigid, RIGID_TOL};

/// Arguments of `manip ik`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// `puma560` or a path to a URDF file.
    #[arg(long)]
    pub robot: String,
    /// Tool frame of the PUMA: `wrist` (default) or `finger`.
    #[arg(long)]
    pub tool: Option<String>,
    /// The desired pose: 16 numbers, the 4×4 matrix row by row.
    #[arg(long, allow_hyphen_values = true)]
    pub pose: String,
    /// Choose the solution closest to these joints (and start the numerical IK there).
    #[arg(long, allow_hyphen_values = true)]
    pub near: Option<String>,
    /// Print one JSON document on stdout.
    #[arg(long)]
    pub json: bool,
}

fn fmt_q(q: &[f64]) -> String {
    q.iter()
        .map(|x| format!("{x:.6}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Run `manip ik`.
pub fn run(args: &Args) -> Result<(), CliError> {
    let robot = Robot::load(&args.robot, args.tool.as_deref()).map_err(CliError::input)?;
    let m = parse_list("--pose", &args.pose)?;
    if m.len() != 16 {
        return Err(CliError::input(format!(
            "--pose: expected 16 numbers (a 4x4 matrix row by row), got {}",
            m.len()
        )));
    }
    let mat = nalgebra::Matrix4::from_row_slice(&m);
    let g = Rigid::from_matrix4(&mat, RIGID_TOL)
        .map_err(|e| CliError::input(format!("--pose: {e}")))?;
    let near = match &args.near {
        Some(s) => {
            let v = parse_list("--near", s)?;
            if v.len() != robot.dof() {
                return Err(CliError::input(format!(
                    "--near: expected {} joint values, got {}",
                    robot.dof(),
                    v.len()
                )));
            }
            Some(v)
        }
        None => None,
    };
    match &robot {
        Robot::Puma(p) => {
            let mut opts = IkOptions::default();
            if let Some(n) = &near {
                opts.reference.copy_from_slice(n);
            }
            let sols = p.ik_with(&g, &opts).map_err(CliError::input)?;
            let list = sols.as_slice();
            let chosen = match &near {
                Some(n) => {
                    let a: [f64; 6] = std::array::from_fn(|i| n[i]);
                    choose_closest(list, &a)
                }
                None => choose_dissertation(list, None),
            }
            .ok_or_else(|| CliError::internal("no solution to choose from"))?;
            let within: Vec<bool> = list.iter().map(|q| p.limits.admit(q).is_some()).collect();
            if args.json {
                print_json(&serde_json::json!({
                    "solutions": list.iter().map(|q| q.to_vec()).collect::<Vec<_>>(),
                    "chosen": chosen.to_vec(),
                    "within_limits": within,
                    "wrist_singular": sols.wrist_singular,
                }))
            } else {
                println!(
                    "{} IK solutions of {} (radians; max FK error {:.1e} in):",
                    list.len(),
                    p.chain().name,
                    sols.max_error
                );
                for (k, q) in list.iter().enumerate() {
                    let lim = if within[k] {
                        ""
                    } else {
                        "  (outside joint limits)"
                    };
                    println!("  {}: [{}]{lim}", k + 1, fmt_q(q));
                }
                println!("chosen: [{}]", fmt_q(&chosen));
                if sols.wrist_singular {
                    println!("note: wrist singularity (axes 4 and 6 in line); theta4 taken from --near or 0");
                }
                Ok(())
            }
        }
        Robot::Urdf(chain) => {
            let q0 = near.clone().unwrap_or_else(|| vec![0.0; chain.dof()]);
            let mut data = chain.data();
            let rep = ik_dls(chain, &mut data, &g, &q0, &DlsOptions::default())
                .map_err(CliError::input)?;
            if rep.stop != StopReason::Converged {
                return Err(CliError::input(format!(
                    "pose unreachable for {} from the start joints: numerical IK stopped ({:?}) after {} iterations with position error {:.3e} m and orientation error {:.3e} rad",
                    chain.name, rep.stop, rep.iterations, rep.pos_error, rep.rot_error
                )));
            }
            if args.json {
                print_json(&serde_json::json!({
                    "solutions": [rep.q.clone()],
                    "chosen": rep.q.clone(),
                    "report": rep,
                }))
            } else {
                println!(
                    "numerical IK of {} converged in {} iterations:",
                    chain.name, rep.iterations
                );
                println!("chosen: [{}]", fmt_q(&rep.q));
                Ok(())
            }
        }
    }
}
