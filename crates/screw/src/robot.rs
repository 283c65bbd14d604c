//! Robots by name or file, as the CLI and the test bed ask for them: the built-in `puma560`
//! (with `tool` = `wrist` (default) or `finger`) or a URDF file path.

use crate::error::{Result, ScrewError};
use crate::poe::{Chain, Rigid};
use crate::puma::{Puma560, PumaTool};

/// A robot the program can run FK and IK on.
#[derive(Debug, Clone)]
pub enum Robot {
    /// The dissertation's PUMA 560 (inches) with its analytic IK.
    Puma(Box<Puma560>),
    /// A serial arm from a URDF file (metres), with numerical IK.
    Urdf(Chain),
}

impl Robot {
    /// `name` is `puma560` or a path to a URDF file; `tool` is `wrist`/`finger` (PUMA only).
    pub fn load(name: &str, tool: Option<&str>) -> Result<Robot> {
        if name == "puma560" {
            let t = match tool {
                None | Some("wrist") => PumaTool::Wrist,
                Some("finger") => PumaTool::Finger,
                Some(other) => {
                    return Err(ScrewError::Unknown {
                        kind: "tool",
                        name: other.into(),
                        expected: "wrist, finger".into(),
                    })
                }
            };
            return Ok(Robot::Puma(Box::new(Puma560::new(t))));
        }
        let looks_like_file =
            name.ends_with(".urdf") || name.contains('/') || std::path::Path::new(name).exists();
        if !looks_like_file {
            return Err(ScrewError::Unknown {
                kind: "robot",
                name: name.into(),
                expected: "puma560, or a path to a .urdf file".into(),
            });
        }
        if let Some(t) = tool {
            if t != "wrist" {
                return Err(ScrewError::Urdf(format!(
                    "--tool {t} is defined for puma560 only; a URDF's tool is its tip link"
                )));
            }
        }
        Ok(Robot::Urdf(crate::urdf::chain_from_urdf_file(name)?))
    }

    /// The POE chain.
    pub fn chain(&self) -> &Chain {
        match self {
            Robot::Puma(p) => p.chain(),
            Robot::Urdf(c) => c,
        }
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.chain().dof()
    }

    /// Forward kinematics (checks the joint vector).
    pub fn fk(&self, q: &[f64]) -> Result<Rigid> {
        self.chain().fk_pose(q)
    }

    /// The unit of lengths.
    pub fn length_unit(&self) -> &'static str {
        match self {
            Robot::Puma(_) => "in",
            Robot::Urdf(_) => "m",
        }
    }
}
