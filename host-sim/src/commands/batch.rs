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
//!
//! Nothing found stops the batch: a path that does not exist, a folder that
//! cannot be listed, a folder reached a second time (a symlink loop), a
//! file that cannot be read (no permission, a dangling link, a FIFO, gone
//! since the folder was listed, past the [input limits](crate::input)) is
//! each a failed row, and every other file is still evaluated. Results are
//! written chunk by chunk as they are made, so memory stays flat however
//! many files there are.

use std::collections::HashMap;
use std::fmt::Write as _;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context as _;
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde::Serialize;

use crate::evaluate::EvalPlan;
use crate::evaluate::{EvalOptions, Evaluation};
use crate::input::{InputError, InputErrorKind, ReadOptions};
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

/// What [`collect`] found under the paths.
#[derive(Debug, Default)]
pub struct Collected {
    /// The pulse files, sorted.
    pub files: Vec<PathBuf>,
    /// The files passed over (not pulse files by extension).
    pub skipped: Vec<PathBuf>,
    /// Paths that could not be walked, each with its error: a path given
    /// that does not exist, a folder that cannot be listed, a folder
    /// reached a second time (a symlink loop). Each is a failed row of the
    /// batch; the walk goes on past it.
    pub failed: Vec<InputError>,
}

/// Finds the pulse files under `paths`. Nothing stops the walk: a path
/// that cannot be read or walked is recorded in [`Collected::failed`] and
/// the rest is walked. Folders are entered once each, by their canonical
/// path, so a symlink loop ends (and is reported) at its first turn.
pub fn collect(paths: &[PathBuf]) -> Collected {
    let mut found = Collected::default();
    let mut walked = HashMap::new();
    for p in paths {
        match fs::metadata(p) {
            Ok(meta) if meta.is_dir() => walk(p, &mut walked, &mut found),
            Ok(_) => found.files.push(p.clone()),
            Err(e) => found.failed.push(InputError::file(p, e.into())),
        }
    }
    found.files.sort();
    found.files.dedup();
    found
}

fn walk(dir: &Path, walked: &mut HashMap<PathBuf, PathBuf>, found: &mut Collected) {
    match fs::canonicalize(dir) {
        Ok(real) => {
            if let Some(first) = walked.get(&real) {
                let kind = InputErrorKind::FolderLoop(first.clone());
                found.failed.push(InputError::file(dir, kind));
                return;
            }
            walked.insert(real, dir.to_path_buf());
        }
        Err(e) => {
            found.failed.push(InputError::file(dir, e.into()));
            return;
        }
    }
    let listed: std::io::Result<Vec<PathBuf>> =
        fs::read_dir(dir).and_then(|entries| entries.map(|e| e.map(|e| e.path())).collect());
    let mut entries = match listed {
        Ok(entries) => entries,
        Err(e) => {
            found.failed.push(InputError::file(dir, e.into()));
            return;
        }
    };
    entries.sort();
    // An ISO-MME test folder is read through its .mme file; an EV5 test
    // through its .ev5 header: their channel and curve files are not pulses.
    let is_test_folder = entries.iter().any(|p| has_ext(p, &["mme", "ev5"]));
    for p in entries {
        // Follows symlinks; a dangling link or one that loops on itself is
        // not a folder, and is read (and its error reported) if its name is
        // a pulse file's.
        if fs::metadata(&p).is_ok_and(|m| m.is_dir()) {
            if is_test_folder
                && p.file_name()
                    .is_some_and(|n| n.eq_ignore_ascii_case("channel"))
            {
                continue;
            }
            walk(&p, walked, found);
        } else if has_ext(&p, &PULSE_EXTENSIONS)
            || (!is_test_folder && crate::input::nhtsa_tsv::name_pattern(&p).is_some())
        {
            found.files.push(p);
        } else if !is_test_folder {
            found.skipped.push(p);
        }
    }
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
        failed: unwalked,
    } = found;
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
        writeln!(w, "{},error", report::CSV_HEADER)?;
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
