//! `rttf-sim evaluate`.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use crate::evaluate::EvalPlan;
use crate::evaluate::evaluate_file;
use crate::plot;
use crate::report::{self, OutputFormat};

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
