//! `rttf-sim calibrate`: a built-in algorithm's thresholds chosen over a
//! matrix (the logic is in [`crate::scorecard::calibrate`]).

use std::path::PathBuf;
use std::process::ExitCode;

use rttf_core::sensing::Algorithm;

use crate::report::OutputFormat;
use crate::scorecard::ScoreOptions;

/// What `calibrate` is asked.
#[derive(Clone, Debug)]
pub struct CalibrateArgs {
    /// The matrix file.
    pub matrix: PathBuf,
    /// The algorithm (its kind, and the values of what is not calibrated).
    pub algorithm: Algorithm,
    /// Scoring options.
    pub options: ScoreOptions,
    /// Output format.
    pub format: OutputFormat,
    /// Folder for the SVG scatter.
    pub plot: Option<PathBuf>,
}

/// Runs `calibrate`.
pub fn run(args: &CalibrateArgs) -> anyhow::Result<ExitCode> {
    let _ = args;
    anyhow::bail!("calibrate: not written yet")
}
