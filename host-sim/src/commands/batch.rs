//! `rttf-sim batch`: every pulse file under the paths, in parallel.
//!
//! The files are found by [`crate::input::walk`]: files named on the
//! command line are always read, folders are searched recursively for
//! pulse files; other files there are counted and named on standard
//! error, never dropped without a word. With `--vehicle all` each vehicle
//! of a test is its own row. A file that fails is listed with its error in the
//! summary, and the exit status is 1.
//!
//! Nothing found stops the batch: a path that does not exist, a folder that
//! cannot be listed, a folder reached a second time (a symlink loop), a
//! file that cannot be read (no permission, a dangling link, a FIFO, gone
//! since the folder was listed, past the [input limits](crate::input)) is
//! each a failed row, and every other file is still evaluated. Results are
//! written chunk by chunk as they are made, so memory stays flat however
//! many files there are.

use std::fmt::Write as _;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context as _;
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde::Serialize;

use crate::args::EvalArgs;
use crate::evaluate::EvalPlan;
use crate::evaluate::{EvalOptions, Evaluation};
use crate::input::walk::{Collected, collect};
use crate::input::{InputError, ReadOptions};
use crate::plot;
use crate::report;

/// The outcome for one file.
#[derive(Debug, Serialize)]
#[serde(untagged)]
pub enum BatchItem {
    /// Evaluated.
    Ok(Box<Evaluation>),
    /// Read only (`--parse-only`).
    Parsed {
        /// The file.
        file: String,
        /// Its sample count.
        samples: usize,
    },
    /// Failed, with the error.
    Failed {
        /// The file.
        file: String,
        /// What went wrong (names the file, and the line where there is one).
        error: String,
    },
}

fn one(
    file: &Path,
    read: &ReadOptions,
    options: &EvalOptions,
    plot_dir: Option<&Path>,
) -> BatchItem {
    let result = crate::evaluate::evaluate_file(file, read, options, plot_dir.is_some()).and_then(
        |(e, tr)| {
            if let Some(dir) = plot_dir {
                plot::write_svg(dir, &e, &tr)?;
            }
            Ok(e)
        },
    );
    match result {
        Ok(e) => BatchItem::Ok(Box::new(e)),
        Err(err) => BatchItem::Failed {
            file: file.display().to_string(),
            error: format!("{err:#}"),
        },
    }
}

/// `rttf-sim batch`: every pulse file under the paths, in parallel.
#[derive(Debug, clap::Args)]
pub struct BatchCli {
    /// Files or folders (searched recursively).
    #[arg(required = true)]
    pub paths: Vec<PathBuf>,
    /// Evaluation options.
    #[command(flatten)]
    pub eval: EvalArgs,
    /// Worker threads (default: all cores).
    #[arg(long, short = 'j')]
    pub jobs: Option<usize>,
    /// Summary file: `.csv` or `.json` (default: CSV on standard output).
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Write one SVG plot per file into this folder.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    /// Only read and validate the files (no filter, no evaluation): the
    /// baseline the benchmark compares evaluation against.
    #[arg(long, conflicts_with = "plot")]
    pub parse_only: bool,
}

impl BatchCli {
    /// Runs the command.
    pub fn run(self) -> anyhow::Result<ExitCode> {
        run(
            &self.paths,
            &self.eval.plan(),
            &BatchOutput {
                jobs: self.jobs,
                out: self.out.as_deref(),
                plot: self.plot.as_deref(),
                parse_only: self.parse_only,
            },
        )
    }
}

/// How a batch runs and where it writes.
#[derive(Debug, Clone, Copy)]
pub struct BatchOutput<'a> {
    /// Worker threads (`None`: all cores).
    pub jobs: Option<usize>,
    /// Summary file (`None`: CSV on standard output).
    pub out: Option<&'a Path>,
    /// Plot folder.
    pub plot: Option<&'a Path>,
    /// Only read the files.
    pub parse_only: bool,
}

/// Files evaluated together before their rows are written: results are
/// written (in file order) and dropped chunk by chunk, so a batch's memory
/// does not grow with its number of files.
const CHUNK: usize = 256;

/// One row's source: a file to read, or a path that could not be walked.
enum Job {
    File(PathBuf),
    Failed(InputError),
}

impl Job {
    fn path(&self) -> &Path {
        match self {
            Job::File(p) => p,
            Job::Failed(e) => &e.path,
        }
    }
}

/// Runs the batch.
pub fn run(
    paths: &[PathBuf],
    plan: &EvalPlan,
    output: &BatchOutput<'_>,
) -> anyhow::Result<ExitCode> {
    run_collected(collect(paths), paths, plan, output)
}

/// Runs the batch on what [`collect`] found under `paths` (a file that
/// has gone since, or cannot be read, is a failed row like any other).
pub fn run_collected(
    found: Collected,
    paths: &[PathBuf],
    plan: &EvalPlan,
    output: &BatchOutput<'_>,
) -> anyhow::Result<ExitCode> {
    let BatchOutput {
        jobs,
        out,
        plot: plot_dir,
        parse_only,
    } = *output;
    let options = plan.options.clone();
    let Collected {
        files,
        skipped,
        metadata,
        repeated,
        failed: unwalked,
    } = found;
    if !repeated.is_empty() {
        eprintln!(
            "rttf-sim: {} given more than once, taken once: {}",
            repeated.len(),
            shown(&repeated)
        );
    }
    if !metadata.is_empty() {
        eprintln!(
            "rttf-sim: passed over {} NHTSA metadata archives (vNNNNNjson.zip: the test's description, no pulse): {}",
            metadata.len(),
            shown(&metadata)
        );
    }
    if !skipped.is_empty() {
        eprintln!(
            "rttf-sim: passed over {} files that are not pulse files by extension ({})",
            skipped.len(),
            shown(&skipped)
        );
    }
    if files.is_empty() && unwalked.is_empty() {
        anyhow::bail!(
            "no pulse files under {}",
            paths
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    let n_files = files.len();
    let mut work: Vec<Job> = files.into_iter().map(Job::File).collect();
    work.extend(unwalked.into_iter().map(Job::Failed));
    work.sort_by(|a, b| a.path().cmp(b.path()));

    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.unwrap_or(0))
        .build()
        .context("cannot start the worker threads")?;
    let bar = ProgressBar::new(work.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} files, {elapsed} ({eta} left)")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let json = out
        .and_then(|p| p.extension())
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("json"));
    // The summary is written as it is made (the file is created first: an
    // unwritable `--out` fails before any work).
    let writer: Box<dyn Write> = match out {
        Some(p) => Box::new(std::io::BufWriter::new(
            fs::File::create(p).with_context(|| format!("cannot write {}", p.display()))?,
        )),
        None => Box::new(std::io::BufWriter::new(std::io::stdout().lock())),
    };
    let context = Context {
        plan,
        options: &options,
        plot_dir,
        parse_only,
        json,
    };
    let mut w = writer;
    let tally = if json {
        let mut serializer = serde_json::Serializer::pretty(&mut w);
        let mut seq = serde::Serializer::serialize_seq(&mut serializer, None)?;
        let done = evaluate_all(&work, &pool, &bar, &context, &mut |item, _| {
            Ok(serde::ser::SerializeSeq::serialize_element(&mut seq, item)?)
        })?;
        serde::ser::SerializeSeq::end(seq)?;
        w.write_all(b"\n")?;
        done
    } else {
        writeln!(w, "{},error,warnings", report::CSV_HEADER)?;
        evaluate_all(&work, &pool, &bar, &context, &mut |_, rows| {
            Ok(w.write_all(rows.as_bytes())?)
        })?
    };
    w.flush()?;
    bar.finish_and_clear();
    if let Some(p) = out {
        eprintln!("rttf-sim: wrote {}", p.display());
    }
    let Tally {
        results, errors, ..
    } = &tally;
    let results = *results;
    for e in errors {
        eprintln!("rttf-sim: {e}");
    }
    let failed = errors.len();
    eprintln!(
        "rttf-sim: {n_files} files, {results} results: {} evaluated, {failed} failed; {} data-quality flags on {} results (CSV column quality_flags, JSON quality)",
        results - failed,
        tally.flags,
        tally.flagged_results
    );
    Ok(if failed > 0 {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

/// The first five paths, and `...` after them.
fn shown(paths: &[PathBuf]) -> String {
    let names: Vec<String> = paths
        .iter()
        .take(5)
        .map(|p| p.display().to_string())
        .collect();
    format!(
        "{}{}",
        names.join(", "),
        if paths.len() > 5 { ", ..." } else { "" }
    )
}

/// What every file of a batch is read and evaluated with.
struct Context<'a> {
    plan: &'a EvalPlan,
    options: &'a EvalOptions,
    plot_dir: Option<&'a Path>,
    parse_only: bool,
    json: bool,
}

/// Evaluates `work` chunk by chunk in parallel and hands each result and
/// its CSV rows to `emit`, in order; returns the number of results, the
/// errors of those that failed and the data-quality flags counted.
fn evaluate_all(
    work: &[Job],
    pool: &rayon::ThreadPool,
    bar: &ProgressBar,
    cx: &Context<'_>,
    emit: &mut dyn FnMut(&BatchItem, &str) -> anyhow::Result<()>,
) -> anyhow::Result<Tally> {
    let (mut results, mut errors) = (0usize, Vec::new());
    let mut flagged = (0usize, 0usize);
    for chunk in work.chunks(CHUNK) {
        // Each worker also writes its file's CSV rows: formatting is a share
        // of the work, and would otherwise run on one thread after the rest.
        let done: Vec<(BatchItem, String)> = pool.install(|| {
            chunk
                .par_iter()
                .flat_map_iter(|job| {
                    let items = match job {
                        Job::File(f) => {
                            items_of(f, cx.plan, cx.options, cx.plot_dir, cx.parse_only)
                        }
                        Job::Failed(e) => vec![BatchItem::Failed {
                            file: e.path.display().to_string(),
                            error: e.to_string(),
                        }],
                    };
                    bar.inc(1);
                    items.into_iter().map(|item| {
                        let rows = if cx.json {
                            String::new()
                        } else {
                            summary_rows(&item)
                        };
                        (item, rows)
                    })
                })
                .collect()
        });
        for (item, rows) in done {
            results += 1;
            if let BatchItem::Failed { error, .. } = &item {
                errors.push(error.clone());
            }
            if let BatchItem::Ok(e) = &item {
                flagged.0 += usize::from(!e.quality.is_empty());
                flagged.1 += e.quality.len();
            }
            emit(&item, &rows)?;
        }
    }
    Ok(Tally {
        results,
        errors,
        flagged_results: flagged.0,
        flags: flagged.1,
    })
}

/// What [`evaluate_all`] counted.
struct Tally {
    results: usize,
    errors: Vec<String>,
    /// Results with at least one data-quality flag.
    flagged_results: usize,
    /// Data-quality flags over all results.
    flags: usize,
}

/// The results of one file: one, or with `--vehicle all` one per vehicle.
fn items_of(
    f: &Path,
    plan: &EvalPlan,
    options: &EvalOptions,
    plot_dir: Option<&Path>,
    parse_only: bool,
) -> Vec<BatchItem> {
    match plan.read_options_for(f) {
        Ok(reads) => reads
            .iter()
            .map(|read| {
                if parse_only {
                    parse(f, read)
                } else {
                    one(f, read, options, plot_dir)
                }
            })
            .collect(),
        Err(e) => vec![BatchItem::Failed {
            file: f.display().to_string(),
            error: e.to_string(),
        }],
    }
}

/// Reads a file only (`--parse-only`); the summary lists its sample count.
fn parse(file: &Path, read: &ReadOptions) -> BatchItem {
    match crate::evaluate::load(file, read) {
        Ok(p) => BatchItem::Parsed {
            file: file.display().to_string(),
            samples: p.len(),
        },
        Err(err) => BatchItem::Failed {
            file: file.display().to_string(),
            error: err.to_string(),
        },
    }
}

/// One file's rows of the CSV summary (under `CSV_HEADER,error,warnings`):
/// the `evaluate --format csv` rows with the file's warnings (joined by
/// `; `) in the `warnings` column, or a row with its error in the `error`
/// column.
fn summary_rows(item: &BatchItem) -> String {
    let columns = report::CSV_HEADER.split(',').count();
    let mut s = String::new();
    match item {
        BatchItem::Ok(e) => {
            let warnings = report::quote(&e.warnings.join("; "));
            for row in report::csv_rows(e).lines() {
                let _ = writeln!(s, "{row},,{warnings}");
            }
        }
        BatchItem::Parsed { file, samples } => {
            let _ = writeln!(
                s,
                "{},,{samples}{},,",
                report::quote(file),
                ",".repeat(columns - 3)
            );
        }
        BatchItem::Failed { file, error } => {
            s.push_str(&report::quote(file));
            s.push_str(&",".repeat(columns));
            s.push_str(&report::quote(error));
            s.push_str(",\n");
        }
    }
    s
}
