//! `manip run`: the main job. Runs the default suite on built-in defaults and writes the report
//! (`results.json`, one SVG per figure, `index.html`) to `--out` (issue 8).

use crate::error::CliError;
use crate::report::{Report, Section};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;

/// Arguments of `manip run`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Directory the report is written to (replaced only once the new report is complete).
    #[arg(long, default_value = "report")]
    pub out: PathBuf,
    /// Run a reduced suite (under a minute).
    #[arg(long)]
    pub quick: bool,
    /// Print results.json on stdout as well.
    #[arg(long)]
    pub json: bool,
}

/// Options every suite step sees.
#[derive(Debug, Clone, Copy)]
pub struct SuiteOptions {
    /// Reduced sizes (`--quick`).
    pub quick: bool,
}

/// One step of the suite: a name for the progress bar and the function that makes its section.
type Step = (&'static str, fn(&SuiteOptions) -> Result<Section, CliError>);

/// The default suite, in report order.
fn suite() -> Vec<Step> {
    use crate::suite::{cube, fuzzy, kinematics, steering, stratified, testbed, verification};
    vec![
        ("car paths (Figs 4.4-4.6)", steering::car_paths),
        ("sphere on a plane (Figs 4.8-4.10)", steering::sphere_plane),
        ("fuzzy controller (Fig 5.8)", fuzzy::slip_controllers),
        ("PUMA circle (Fig 5.23)", kinematics::puma_circle),
        (
            "verification (Table 5.1, §5.12)",
            verification::verification,
        ),
        (
            "bench manipulation (Tables 6.1, 6.4)",
            testbed::manipulation,
        ),
        ("closed-loop manipulation (Table 6.5)", testbed::closed_loop),
        ("the cube (Table 6.2, Fig 6.18)", cube::cube),
        ("stratified gripper (Fig 3.2)", stratified::gripper),
    ]
}

/// Run the default suite.
pub fn run(args: &Args) -> Result<(), CliError> {
    let opts = SuiteOptions { quick: args.quick };
    let steps = suite();
    // indicatif draws only when stderr is a terminal.
    let bar = ProgressBar::new(steps.len() as u64);
    if let Ok(style) = ProgressStyle::with_template("{bar:30} {pos}/{len} {msg}") {
        bar.set_style(style);
    }
    let mut report = Report::default();
    for (name, step) in steps {
        bar.set_message(name);
        report.sections.push(step(&opts)?);
        bar.inc(1);
    }
    bar.set_message("replay of one run");
    report.replay = Some(crate::suite::testbed::replay(&opts)?);
    bar.finish_and_clear();
    report.write(&args.out)?;
    if args.json {
        crate::cmd::print_json(&report.results_json())?;
    } else {
        let figures: usize = report.sections.iter().map(|s| s.figures.len()).sum();
        println!(
            "wrote {} ({} sections, {} figures); open {}",
            args.out.display(),
            report.sections.len(),
            figures,
            args.out.join("index.html").display()
        );
    }
    Ok(())
}
