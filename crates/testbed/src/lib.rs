//! The `testbed` crate: the simulated four-finger bench of the dissertation (§5.1–5.3, §6.1,
//! appendices C.8–C.9) — the bench as data, a world that moves the object by mechanics
//! (compliant contacts with Coulomb and torsional friction, quasi-static equilibrium, dynamic
//! drops), the fingertip sensors, and the run log. See docs/architecture/testbed.md.

pub mod arms;
pub mod bench;
pub mod compliance;
pub mod cube;
pub mod edge;
pub mod error;
pub mod experiment;
pub mod face_switch;
pub mod gaiting;
pub mod log;
pub mod metrics;
pub mod procedures;
pub mod safety;
pub mod sensors;
pub mod verification;
pub mod world;

pub use arms::{Arm, Arms};
pub use bench::{Bench, FingerSpec, ObjectKind, ObjectSpec, SensorSpec, StandSpec, WorldSpec};
pub use error::{Result, TestbedError};
pub use experiment::{run_experiment, Experiment, Outcome, ProcedureSpec};
pub use log::{ContactRecord, ProcedureRecord, RunLog, StepRecord};
pub use metrics::{metrics, Metrics};
pub use procedures::{Loop, Motion, ProcedureOptions, Sim};
pub use sensors::{SensorModel, Sensors};
pub use world::{FingerContact, Shape, Status, StepReport, World};
