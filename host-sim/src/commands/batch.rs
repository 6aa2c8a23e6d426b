//! `rttf-sim batch`: every pulse file under the paths, in parallel.
//!
//! Files named on the command line are always read. Folders are searched
//! recursively for pulse files by extension: `.csv`, `.tsv`, `.mme` (an
//! ISO-MME test; its `Channel/` files are read through it), `.ev5` (an
//! NHTSA test; its curve files, and per-curve TSV files beside it, are read
//! through it) and `.zip`, and by name NHTSA's per-curve TSV files
//! (`vNNNNNtsv.CCC`); other files there are counted and named on standard
//! error, never dropped without a word. With `--vehicle all` each vehicle
//! of a test is its own row. A file that fails is listed with its error in the
//! summary, and the exit status is 1.

use std::fmt::Write as _;
use std::fs;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context as _;
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde::Serialize;

use crate::evaluate::EvalPlan;
use crate::evaluate::{EvalOptions, Evaluation, evaluate_with_traces};
use crate::input::ReadOptions;
use crate::plot;
use crate::report;

const PULSE_EXTENSIONS: [&str; 5] = ["csv", "tsv", "mme", "ev5", "zip"];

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

/// Finds the pulse files under `paths`; returns them sorted, and the files
/// passed over (not pulse files by extension).
pub fn collect(paths: &[PathBuf]) -> anyhow::Result<(Vec<PathBuf>, Vec<PathBuf>)> {
    let (mut files, mut skipped) = (Vec::new(), Vec::new());
    for p in paths {
        let meta = fs::metadata(p).with_context(|| format!("{}: cannot read", p.display()))?;
        if meta.is_dir() {
            walk(p, &mut files, &mut skipped)?;
        } else {
            files.push(p.clone());
        }
    }
    files.sort();
    files.dedup();
    Ok((files, skipped))
}

fn walk(dir: &Path, files: &mut Vec<PathBuf>, skipped: &mut Vec<PathBuf>) -> anyhow::Result<()> {
    let mut entries: Vec<PathBuf> = fs::read_dir(dir)
        .with_context(|| format!("{}: cannot list the folder", dir.display()))?
        .map(|e| e.map(|e| e.path()))
        .collect::<Result<_, _>>()
        .with_context(|| format!("{}: cannot list the folder", dir.display()))?;
    entries.sort();
    // An ISO-MME test folder is read through its .mme file; an EV5 test
    // through its .ev5 header: their channel and curve files are not pulses.
    let is_test_folder = entries.iter().any(|p| has_ext(p, &["mme", "ev5"]));
    for p in entries {
        if p.is_dir() {
            if is_test_folder
                && p.file_name()
                    .is_some_and(|n| n.eq_ignore_ascii_case("channel"))
            {
                continue;
            }
            walk(&p, files, skipped)?;
        } else if has_ext(&p, &PULSE_EXTENSIONS)
            || (!is_test_folder && crate::input::nhtsa_tsv::name_pattern(&p).is_some())
        {
            files.push(p);
        } else if !is_test_folder {
            skipped.push(p);
        }
    }
    Ok(())
}

fn has_ext(p: &Path, exts: &[&str]) -> bool {
    p.to_str()
        .is_some_and(|name| exts.iter().any(|x| crate::input::has_ext(name, x)))
}

fn one(
    file: &Path,
    read: &ReadOptions,
    options: &EvalOptions,
    plot_dir: Option<&Path>,
) -> BatchItem {
    let result = crate::evaluate::load(file, read)
        .map_err(anyhow::Error::from)
        .and_then(|p| Ok(evaluate_with_traces(p, options, plot_dir.is_some())?))
        .and_then(|(e, tr)| {
            if let Some(dir) = plot_dir {
                plot::write_svg(dir, &e, &tr)?;
            }
            Ok(e)
        });
    match result {
        Ok(e) => BatchItem::Ok(Box::new(e)),
        Err(err) => BatchItem::Failed {
            file: file.display().to_string(),
            error: format!("{err:#}"),
        },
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

/// Runs the batch.
pub fn run(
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
    let (files, skipped) = collect(paths)?;
    if !skipped.is_empty() {
        let names: Vec<String> = skipped
            .iter()
            .take(5)
            .map(|p| p.display().to_string())
            .collect();
        eprintln!(
            "rttf-sim: passed over {} files that are not pulse files by extension ({}{})",
            skipped.len(),
            names.join(", "),
            if skipped.len() > 5 { ", ..." } else { "" }
        );
    }
    if files.is_empty() {
        anyhow::bail!(
            "no pulse files under {}",
            paths
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.unwrap_or(0))
        .build()
        .context("cannot start the worker threads")?;
    let bar = ProgressBar::new(files.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} files, {elapsed} ({eta} left)")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let json = out
        .and_then(|p| p.extension())
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("json"));
    // Each worker also writes its file's CSV rows: formatting is a share of
    // the work, and would otherwise run on one thread after the rest.
    let done: Vec<(BatchItem, String)> = pool.install(|| {
        files
            .par_iter()
            .flat_map_iter(|f| {
                // One result per vehicle with `--vehicle all`.
                let reads = plan.read_options_for(f).map_err(|e| BatchItem::Failed {
                    file: f.display().to_string(),
                    error: e.to_string(),
                });
                let items: Vec<BatchItem> = match reads {
                    Ok(reads) => reads
                        .iter()
                        .map(|read| {
                            if parse_only {
                                parse(f, read)
                            } else {
                                one(f, read, &options, plot_dir)
                            }
                        })
                        .collect(),
                    Err(failed) => vec![failed],
                };
                bar.inc(1);
                items.into_iter().map(|item| {
                    let rows = if json {
                        String::new()
                    } else {
                        summary_rows(&item)
                    };
                    (item, rows)
                })
            })
            .collect()
    });
    bar.finish_and_clear();
    let (items, rows): (Vec<BatchItem>, Vec<String>) = done.into_iter().unzip();
    let failed = items
        .iter()
        .filter(|i| matches!(i, BatchItem::Failed { .. }))
        .count();
    let text = if json {
        serde_json::to_string_pretty(&items)? + "\n"
    } else {
        format!("{},error\n", report::CSV_HEADER) + &rows.concat()
    };
    match out {
        Some(p) => {
            fs::write(p, text).with_context(|| format!("cannot write {}", p.display()))?;
            eprintln!("rttf-sim: wrote {}", p.display());
        }
        None => {
            std::io::stdout().write_all(text.as_bytes())?;
        }
    }
    for i in &items {
        if let BatchItem::Failed { error, .. } = i {
            eprintln!("rttf-sim: {error}");
        }
    }
    eprintln!(
        "rttf-sim: {} files, {} results: {} evaluated, {failed} failed",
        files.len(),
        items.len(),
        items.len() - failed
    );
    Ok(if failed > 0 {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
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

/// One file's rows of the CSV summary (under `CSV_HEADER,error`): the
/// `evaluate --format csv` rows, or a row with its error in the `error`
/// column.
fn summary_rows(item: &BatchItem) -> String {
    let columns = report::CSV_HEADER.split(',').count();
    let mut s = String::new();
    match item {
        BatchItem::Ok(e) => {
            for row in report::csv_rows(e).lines() {
                s.push_str(row);
                s.push_str(",\n");
            }
        }
        BatchItem::Parsed { file, samples } => {
            let _ = writeln!(
                s,
                "{},,{samples}{},",
                report::quote(file),
                ",".repeat(columns - 3)
            );
        }
        BatchItem::Failed { file, error } => {
            s.push_str(&report::quote(file));
            s.push_str(&",".repeat(columns));
            s.push_str(&report::quote(error));
            s.push('\n');
        }
    }
    s
}
