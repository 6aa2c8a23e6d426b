//! `rttf-sim calibrate`: a built-in algorithm's thresholds chosen over a
//! matrix (the logic is in [`crate::scorecard::calibrate`]).

use std::path::PathBuf;
use std::process::ExitCode;

use rttf_core::sensing::Algorithm;

use crate::args::{ScorecardArgs, parse_algorithm_arg};
use crate::report::OutputFormat;
use crate::scorecard::ScoreOptions;
use crate::scorecard::report::Summary;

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
    /// The HTML review report to write.
    pub html: Option<PathBuf>,
}

/// `rttf-sim calibrate`: a built-in algorithm's thresholds chosen over a
/// matrix.
#[derive(Debug, clap::Args)]
pub struct CalibrateCli {
    /// The matrix and scoring options.
    #[command(flatten)]
    pub card: ScorecardArgs,
    /// The algorithm: `NAME[:k=v,...]`; given parameters that are not
    /// calibrated keep their values.
    #[arg(long, value_name = "NAME[:k=v,...]", value_parser = parse_algorithm_arg)]
    pub algorithm: Algorithm,
}

impl CalibrateCli {
    /// Runs the command.
    pub fn run(self) -> anyhow::Result<ExitCode> {
        run(&CalibrateArgs {
            options: self.card.options()?,
            matrix: self.card.matrix,
            algorithm: self.algorithm,
            format: self.card.format.into(),
            plot: self.card.plot,
            html: self.card.html,
        })
    }
}

/// Runs `calibrate`: prints the parameters, then their scorecard (exit 1
/// when even the best setting fails an event).
pub fn run(args: &CalibrateArgs) -> anyhow::Result<ExitCode> {
    let matrix = crate::scorecard::read_matrix(&args.matrix)?;
    let events = crate::scorecard::run::load_events(&matrix, &args.options)?;
    let c = crate::scorecard::calibrate::calibrate(&events, &args.algorithm, &args.options);
    let spec = crate::scorecard::spec_text(&c.algorithm);
    let summary = Summary::of(&c.scores, &format!("{spec} (calibrated)"));
    match args.format {
        OutputFormat::Text => println!(
            "calibrated: --algorithm {spec}\n({} settings searched, {} event runs{})\n",
            c.settings,
            c.runs,
            if args.options.perturbations.len() > 1 {
                format!(
                    ", {} perturbations per event",
                    args.options.perturbations.len()
                )
            } else {
                String::new()
            }
        ),
        OutputFormat::Json => println!(
            "{}",
            serde_json::json!({"calibration": {"algorithm": spec, "settings": c.settings, "runs": c.runs}})
        ),
        OutputFormat::Csv => eprintln!("rttf-sim: calibrated --algorithm {spec}"),
    }
    super::score::print(
        &args.matrix,
        &c.scores,
        &summary,
        args.format,
        &crate::commands::score::Extras {
            plot: args.plot.as_deref(),
            html: args.html.as_deref(),
            options: Some(&args.options),
            calibration: Some(&c),
        },
    )
}
