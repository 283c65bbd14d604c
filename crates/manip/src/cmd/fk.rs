//! `manip fk`: forward kinematics of a robot (DESIGN.md contract):
//! `manip fk --robot puma560 [--tool finger] --joints q1,..,q6 [--json]` → `{"pose": [[4 rows of 4]]}`.

use crate::cmd::{parse_list, print_json};
use crate::error::CliError;
use screw::robot::Robot;

/// Arguments of `manip fk`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// `puma560` or a path to a URDF file.
    #[arg(long)]
    pub robot: String,
    /// Tool frame of the PUMA: `wrist` (default) or `finger`.
    #[arg(long)]
    pub tool: Option<String>,
    /// Joint values, comma-separated (radians; metres for prismatic joints).
    #[arg(long, allow_hyphen_values = true)]
    pub joints: String,
    /// Print one JSON document on stdout.
    #[arg(long)]
    pub json: bool,
}

/// The rows of a 4×4 pose.
pub fn pose_rows(m: &nalgebra::Matrix4<f64>) -> Vec<Vec<f64>> {
    (0..4)
        .map(|i| (0..4).map(|j| m[(i, j)]).collect())
        .collect()
}

/// Run `manip fk`.
pub fn run(args: &Args) -> Result<(), CliError> {
    let robot = Robot::load(&args.robot, args.tool.as_deref()).map_err(CliError::input)?;
    let q = parse_list("--joints", &args.joints)?;
    let g = robot.fk(&q).map_err(CliError::input)?.to_matrix4();
    if args.json {
        print_json(&serde_json::json!({ "pose": pose_rows(&g) }))
    } else {
        println!(
            "g_st({}) of {} (lengths in {}):",
            args.joints,
            robot.chain().name,
            robot.length_unit()
        );
        for i in 0..4 {
            println!(
                "  [{:>12.6} {:>12.6} {:>12.6} {:>12.6}]",
                g[(i, 0)],
                g[(i, 1)],
                g[(i, 2)],
                g[(i, 3)]
            );
        }
        Ok(())
    }
}
