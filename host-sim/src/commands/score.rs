//! `rttf-sim score`: a matrix judged (the logic is in
//! [`crate::scorecard`]).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use crate::args::{ScorecardArgs, parse_algorithm_arg};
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

/// `rttf-sim score`: fire times judged over a vehicle's test matrix.
#[derive(Debug, clap::Args)]
pub struct ScoreCli {
    /// The matrix and scoring options.
    #[command(flatten)]
    pub card: ScorecardArgs,
    /// Fire times from a built-in algorithm: `NAME[:k=v,...]` (dv-gate,
    /// window, predicted, immunity, vt-boundary, combined), values with
    /// units (`window=10ms`);
    /// with `--qemu`, the algorithm the device runs.
    #[arg(long, value_name = "NAME[:k=v,...]", value_parser = parse_algorithm_arg,
          conflicts_with = "algorithm_lib")]
    pub algorithm: Option<rttf_core::sensing::Algorithm>,
    /// Fire times from a C plug-in algorithm: a shared library of the
    /// ABI in `ffi/include/rttf_algorithm.h`, `PATH.so[:v1,v2,...]`
    /// with its parameters (SI, the plug-in's order).
    #[arg(long, value_name = "LIB[:v,...]", conflicts_with = "qemu")]
    pub algorithm_lib: Option<String>,
    /// Fire times from the firmware in QEMU (the `replay` binary),
    /// every event replayed; the device runs `--algorithm`.
    #[arg(long, value_name = "ELF", requires = "algorithm")]
    pub qemu: Option<PathBuf>,
}

impl ScoreCli {
    /// Runs the command.
    pub fn run(self) -> anyhow::Result<ExitCode> {
        let source = match (self.algorithm, self.algorithm_lib, self.qemu) {
            (Some(a), _, Some(elf)) => Some(FireSource::Qemu {
                elf,
                algorithm: Box::new(a),
            }),
            (Some(a), _, None) => Some(FireSource::Builtin(Box::new(a))),
            (None, Some(spec), _) => {
                let (path, params) =
                    crate::plugin::parse_lib_spec(&spec).map_err(|e| anyhow::anyhow!(e))?;
                Some(FireSource::Plugin { path, params })
            }
            _ => None,
        };
        run(&ScoreArgs {
            options: self.card.options()?,
            matrix: self.card.matrix,
            source,
            format: self.card.format.into(),
            plot: self.card.plot,
            html: self.card.html,
        })
    }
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
