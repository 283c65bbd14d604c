//! `manip run`: the main job. It grows with the crates (issue 8 makes it the full report).

use crate::error::CliError;
use std::path::PathBuf;

/// Arguments of `manip run`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Directory the report is written to.
    #[arg(long, default_value = "report")]
    pub out: PathBuf,
    /// Run a reduced suite.
    #[arg(long)]
    pub quick: bool,
    /// Print the results as one JSON document on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Run the default suite.
pub fn run(args: &Args) -> Result<(), CliError> {
    let _ = args;
    Err(CliError::internal("the default suite is not built yet"))
}
