//! One module per subcommand; each exposes `Args` (clap) and `run(&Args)`.

pub mod experiment;
pub mod fk;
pub mod fuzzy;
pub mod grasp;
pub mod ik;
pub mod lie;
pub mod run;
pub mod steer;

use crate::error::CliError;

/// Print one JSON document on stdout (the `--json` contract).
pub fn print_json(value: &serde_json::Value) -> Result<(), CliError> {
    let s = serde_json::to_string_pretty(value).map_err(CliError::internal)?;
    println!("{s}");
    Ok(())
}

/// Parse a comma-separated list of numbers, naming the argument in the error.
pub fn parse_list(name: &str, s: &str) -> Result<Vec<f64>, CliError> {
    s.split(',')
        .map(|t| {
            let t = t.trim();
            match t.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(CliError::input(format!(
                    "{name}: '{t}' is not a finite number (expected a comma-separated list)"
                ))),
            }
        })
        .collect()
}
