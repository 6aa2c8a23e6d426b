//! `rttf-sim score`: a matrix judged (the logic is in
//! [`crate::scorecard`]).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use crate::report::OutputFormat;
use crate::scorecard::report::{self, Summary};
use crate::scorecard::run::{FireSource, ScoreOptions, score_matrix};

/// What `score` is asked.
#[derive(Clone, Debug)]
pub struct ScoreArgs {
    /// The matrix file.
    pub matrix: PathBuf,
    /// Where fire times come from; `None`: the matrix's column.
    pub source: Option<FireSource>,
    /// Scoring options.
    pub options: ScoreOptions,
    /// Output format.
    pub format: OutputFormat,
    /// Folder for the SVG scatter.
    pub plot: Option<PathBuf>,
    /// The HTML review report to write.
    pub html: Option<PathBuf>,
}

/// Where a scorecard goes besides standard output.
#[derive(Clone, Copy, Debug, Default)]
pub struct Extras<'a> {
    /// Folder for the SVG scatter.
    pub plot: Option<&'a Path>,
    /// The HTML review report.
    pub html: Option<&'a Path>,
    /// The options it was scored with (for the HTML report).
    pub options: Option<&'a ScoreOptions>,
    /// The calibration that chose the algorithm.
    pub calibration: Option<&'a crate::scorecard::calibrate::Calibration>,
}

/// Prints a scorecard in `format` (and writes the plot and the HTML
/// report); exit 1 when any event failed.
pub fn print(
    matrix: &Path,
    scores: &[crate::scorecard::EventScore],
    summary: &Summary,
    format: OutputFormat,
    extras: &Extras<'_>,
) -> anyhow::Result<ExitCode> {
    let plot = extras.plot;
    let title = format!("scorecard of {}", matrix.display());
    match format {
        OutputFormat::Text => print!("{}", report::text(scores, summary, &title)),
        OutputFormat::Json => print!("{}", report::json(scores, summary)),
        OutputFormat::Csv => print!("{}", report::csv(scores)),
    }
    if let Some(dir) = plot {
        let path = crate::scorecard::plot::write_scatter(dir, scores, &title)?;
        eprintln!("rttf-sim: wrote {}", path.display());
    }
    if let (Some(path), Some(options)) = (extras.html, extras.options) {
        let command = crate::review::command_line();
        let html = crate::review::scorecard::page(&crate::review::scorecard::Scorecard {
            matrix,
            scores,
            summary,
            options,
            calibration: extras.calibration,
            command: &command,
        });
        std::fs::write(path, html)
            .map_err(|e| anyhow::anyhow!("cannot write {}: {e}", path.display()))?;
        eprintln!("rttf-sim: wrote {}", path.display());
    }
    Ok(if summary.failed {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

/// Runs `score`.
pub fn run(args: &ScoreArgs) -> anyhow::Result<ExitCode> {
    let (scores, source) = score_matrix(&args.matrix, args.source.clone(), &args.options)?;
    let summary = Summary::of(&scores, &source.describe());
    print(
        &args.matrix,
        &scores,
        &summary,
        args.format,
        &Extras {
            plot: args.plot.as_deref(),
            html: args.html.as_deref(),
            options: Some(&args.options),
            calibration: None,
        },
    )
}
