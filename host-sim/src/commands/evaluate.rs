//! `rttf-sim evaluate`.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use crate::args::{EvalArgs, FormatArg};
use crate::evaluate::EvalPlan;
use crate::evaluate::evaluate_file;
use crate::plot;
use crate::report::{self, OutputFormat};

/// `rttf-sim evaluate`: pulse files, their RTTF per clearance, pulse
/// summary and closed-form estimates.
#[derive(Debug, clap::Args)]
pub struct EvaluateCli {
    /// Pulse files: CSV, ISO-MME test folders or .mme files (or .zip),
    /// NHTSA EV5 headers.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Evaluation options.
    #[command(flatten)]
    pub eval: EvalArgs,
    /// Output format.
    #[arg(long, value_enum, default_value_t = FormatArg::Text)]
    pub format: FormatArg,
    /// Write one SVG plot per file into this folder.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
}

impl EvaluateCli {
    /// Runs the command.
    pub fn run(self) -> anyhow::Result<ExitCode> {
        run(
            &self.files,
            &self.eval.plan(),
            self.format.into(),
            self.plot.as_deref(),
        )
    }
}

/// Evaluates each file and prints its report; a file that cannot be read
/// or evaluated is reported on standard error and the exit status is 2.
pub fn run(
    files: &[PathBuf],
    plan: &EvalPlan,
    format: OutputFormat,
    plot_dir: Option<&Path>,
) -> anyhow::Result<ExitCode> {
    let options = plan.options.clone();
    let mut failed = 0usize;
    if format == OutputFormat::Csv {
        println!("{}", report::CSV_HEADER);
    }
    let jobs = plan.jobs(files);
    for (n, (file, read)) in jobs.into_iter().enumerate() {
        let result = read
            .map_err(anyhow::Error::from)
            .and_then(|read| evaluate_file(file, &read, &options, plot_dir.is_some()));
        match result {
            Ok((e, traces)) => {
                match format {
                    OutputFormat::Text => {
                        if n > 0 {
                            println!();
                        }
                        print!("{}", report::text(&e));
                    }
                    OutputFormat::Json => println!("{}", report::json_line(&e)),
                    OutputFormat::Csv => print!("{}", report::csv_rows(&e)),
                }
                if let Some(dir) = plot_dir {
                    let path = plot::write_svg(dir, &e, &traces)?;
                    eprintln!("rttf-sim: wrote {}", path.display());
                }
            }
            Err(err) => {
                eprintln!("rttf-sim: {err}");
                failed += 1;
            }
        }
    }
    if failed > 0 {
        eprintln!("rttf-sim: {failed} of {} files failed", files.len());
        Ok(ExitCode::from(2))
    } else {
        Ok(ExitCode::SUCCESS)
    }
}
