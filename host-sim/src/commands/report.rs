//! `rttf-sim report`: the HTML review report of one or more tests
//! ([`crate::review::test`]).

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context as _;
use clap::Args;

use crate::args::EvalArgs;
use crate::review::test::{Outcome, page};

/// `rttf-sim report` options.
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// Pulse files (as for `evaluate`).
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// The page to write (`.html`).
    #[arg(short, long, value_name = "OUT.html")]
    pub output: PathBuf,
    /// Evaluation options (as for `evaluate`).
    #[command(flatten)]
    pub eval: EvalArgs,
}

/// Evaluates each file and writes the page; a file that cannot be read or
/// evaluated is a section naming its error (and on standard error), and the
/// exit status is 2, as for `evaluate`.
pub fn run(args: &ReportArgs) -> anyhow::Result<ExitCode> {
    let plan = args.eval.plan();
    let outcomes: Vec<Outcome> = plan
        .jobs(&args.files)
        .into_iter()
        .map(|(file, read)| Outcome::of_file(file, read, &plan.options))
        .collect();
    for o in &outcomes {
        if let Outcome::Failed { error, .. } = o {
            eprintln!("rttf-sim: {error}");
        }
    }
    let html = page(&outcomes, &plan.options, &crate::review::command_line());
    std::fs::write(&args.output, html)
        .with_context(|| format!("cannot write {}", args.output.display()))?;
    let failed = outcomes.iter().filter(|o| o.is_failed()).count();
    eprintln!(
        "rttf-sim: wrote {} ({}, {failed} failed)",
        args.output.display(),
        crate::review::format::count(outcomes.len(), "test", "tests")
    );
    Ok(if failed > 0 {
        ExitCode::from(2)
    } else {
        ExitCode::SUCCESS
    })
}
