//! The sections of the default suite run by `manip run`, one module per part of the
//! dissertation. Each function returns a report [`Section`](crate::report::Section) with its
//! figures and machine-readable results.

pub mod cube;
pub mod fuzzy;
pub mod kinematics;
pub mod steering;
pub mod stratified;
pub mod testbed;
pub mod verification;

/// Format a number for tables: 4 significant digits, scientific when small.
pub fn fmt_num(x: f64) -> String {
    if x == 0.0 {
        "0".to_string()
    } else if x.abs() < 1e-3 || x.abs() >= 1e5 {
        format!("{x:.3e}")
    } else {
        format!("{x:.4}")
    }
}
