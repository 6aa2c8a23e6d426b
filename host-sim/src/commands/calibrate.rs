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

/// The calibration with a progress bar on stderr (settings searched and
/// event runs; hidden when stderr is not a terminal, as `batch`'s).
fn calibrate_with_bar(
    events: &[crate::scorecard::Event],
    algorithm: &Algorithm,
    options: &ScoreOptions,
) -> crate::scorecard::calibrate::Calibration {
    use crate::scorecard::calibrate;
    use indicatif::{ProgressBar, ProgressStyle};
    use std::sync::atomic::{AtomicUsize, Ordering};
    let bar = ProgressBar::new(calibrate::settings(algorithm) as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "{bar:40} {pos}/{len} settings, {msg} event runs, {elapsed} ({eta} left)",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let runs = AtomicUsize::new(0);
    let c = calibrate::calibrate_reporting(events, algorithm, options, &|n| {
        let total = runs.fetch_add(n, Ordering::Relaxed) + n;
        bar.set_message(total.to_string());
        bar.inc(1);
    });
    bar.finish_and_clear();
    c
}

/// Runs `calibrate`: prints the parameters, then their scorecard (exit 1
/// when even the best setting fails an event).
pub fn run(args: &CalibrateArgs) -> anyhow::Result<ExitCode> {
    let matrix = crate::scorecard::read_matrix(&args.matrix)?;
    let events = crate::scorecard::run::load_events(&matrix, &args.options)?;
    let c = calibrate_with_bar(&events, &args.algorithm, &args.options);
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
