//! `rttf-sim calibrate`: a built-in algorithm's thresholds chosen over a
//! matrix (the logic is in [`crate::scorecard::calibrate`]).

use std::path::PathBuf;
use std::process::ExitCode;

use rttf_core::sensing::Algorithm;

use crate::args::{ScorecardArgs, parse_algorithm_arg};
use crate::quantity::Duration;
use crate::report::OutputFormat;
use crate::scorecard::calibrate::Demands;
use crate::scorecard::misuse::MAX_FACTOR;
use crate::scorecard::report::Summary;
use crate::scorecard::run::FireSource;
use crate::scorecard::{Perturbation, ScoreOptions};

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
    /// What the calibration demands besides the verdicts.
    pub demands: Demands,
    /// Matrices the chosen parameters are also scored on (`--validate`).
    pub validate: Vec<PathBuf>,
    /// Perturbation seeds held out of the search and scored after it.
    pub holdout_seeds: usize,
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
    /// Demand this must-fire margin: an event fired with less to spare
    /// than DUR before its RTTF counts late (in the search and the
    /// scorecards; not with --tolerance).
    #[arg(long, value_name = "DUR")]
    pub margin: Option<Duration>,
    /// Demand this misuse margin: no no-fire event may fire with its
    /// amplitude times FACTOR (>= 1).
    #[arg(long, value_name = "FACTOR")]
    pub misuse_margin: Option<f64>,
    /// Score the chosen parameters on these matrices too, beside the
    /// training one (exit 3 when one fails and the training one passes).
    #[arg(long, value_name = "MATRIX", num_args = 1..)]
    pub validate: Vec<PathBuf>,
    /// Hold the last N noise/drop seeds of --perturb out of the search, and
    /// score the chosen parameters on them after it.
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub holdout_seeds: usize,
}

impl CalibrateCli {
    /// Runs the command.
    pub fn run(self) -> anyhow::Result<ExitCode> {
        let mut options = self.card.options()?;
        if let Some(m) = self.margin {
            let m = m.si();
            if !(m.is_finite() && m >= 0.0) {
                anyhow::bail!("--margin {m} s: a duration >= 0");
            }
            if options.tolerance_s != 0.0 {
                anyhow::bail!(
                    "--margin and --tolerance: give one (a margin is a negative tolerance)"
                );
            }
            options.tolerance_s = -m;
        }
        let misuse_factor = self.misuse_margin.unwrap_or(1.0);
        if !(misuse_factor.is_finite() && (1.0..=MAX_FACTOR).contains(&misuse_factor)) {
            anyhow::bail!("--misuse-margin {misuse_factor}: a factor from 1 to {MAX_FACTOR}");
        }
        run(&CalibrateArgs {
            options,
            matrix: self.card.matrix,
            algorithm: self.algorithm,
            format: self.card.format.into(),
            plot: self.card.plot,
            html: self.card.html,
            demands: Demands { misuse_factor },
            validate: self.validate,
            holdout_seeds: self.holdout_seeds,
        })
    }
}

/// The perturbations split for `--holdout-seeds n`: the search's (every
/// perturbation but those of the last `n` seeds) and the held-out ones
/// (the nominal case, then those of the last `n` seeds).
pub fn split_seeds(
    perturbations: &[Perturbation],
    n: usize,
) -> anyhow::Result<(Vec<Perturbation>, Vec<Perturbation>)> {
    let seeded = |p: &Perturbation| p.noise_mps2 != 0.0 || p.drop != 0.0;
    let mut seeds: Vec<u64> = perturbations
        .iter()
        .filter(|p| seeded(p))
        .map(|p| p.seed)
        .collect();
    seeds.sort_unstable();
    seeds.dedup();
    if seeds.len() <= n {
        anyhow::bail!(
            "--holdout-seeds {n}: the perturbations have {} noise/drop seed(s); give --perturb \
             with noise or drop and seeds= more than {n}",
            seeds.len()
        );
    }
    let held = &seeds[seeds.len() - n..];
    let out = |p: &Perturbation| seeded(p) && held.contains(&p.seed);
    let train = perturbations.iter().filter(|p| !out(p)).cloned().collect();
    let test = std::iter::once(Perturbation::NOMINAL)
        .chain(perturbations.iter().filter(|p| out(p)).cloned())
        .collect();
    Ok((train, test))
}

/// One scorecard of the chosen parameters beside the training one.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Validation {
    /// What was scored: a matrix, or the held-out seeds.
    pub name: String,
    /// Its totals.
    pub summary: Summary,
}

/// Why the best setting fails, in numbers: each must-fire event's `dv` at
/// its RTTF against the largest no-fire `dv` at the same time.
fn separation_text(events: &[crate::scorecard::Event]) -> String {
    use std::fmt::Write as _;
    let rows = crate::scorecard::misuse::separations(events);
    let mut out = String::from(
        "\nwhy, in numbers: each must-fire event's dv at its RTTF against the largest no-fire dv at that time\n",
    );
    let mut inseparable = 0;
    for r in &rows {
        let below = r.delta_v_mps <= r.no_fire_delta_v_mps;
        inseparable += usize::from(below);
        let _ = writeln!(
            out,
            "  {:<28} RTTF {:>7.2} ms: dv {:>5.2} m/s; {:<28} {:>5.2} m/s{}",
            r.event,
            r.rttf_s * 1e3,
            r.delta_v_mps,
            r.no_fire_event,
            r.no_fire_delta_v_mps,
            if below {
                "  <= no-fire: no dv threshold separates them"
            } else {
                ""
            }
        );
    }
    let _ = writeln!(
        out,
        "  {inseparable} of {} must-fire events have no more dv at their RTTF than a no-fire event has then",
        rows.len()
    );
    out
}

/// The comparison table: one line per scorecard, training first.
fn validation_table(rows: &[(&str, &Summary)]) -> String {
    use std::fmt::Write as _;
    let wide = rows.iter().map(|r| r.0.len()).max().unwrap_or(8).max(8);
    let mut out = format!(
        "{:<wide$}  {:>9}  {:>4}  {:>6}  {:>11}  {:>12}  {:>13}  result\n",
        "scorecard", "on time", "late", "missed", "false fires", "worst margin", "misuse margin"
    );
    for (name, s) in rows {
        let _ = writeln!(
            out,
            "{:<wide$}  {:>9}  {:>4}  {:>6}  {:>11}  {:>12}  {:>13}  {}",
            name,
            format!("{}/{}", s.on_time, s.must_fire),
            s.late,
            s.missed,
            format!("{}/{}", s.false_fire, s.no_fire),
            s.worst_margin_s
                .must
                .map_or("-".into(), |m| format!("{:.2} ms", m * 1e3)),
            s.misuse_margin.map_or("-".into(), |m| format!("x{m:.2}")),
            if s.failed { "FAILED" } else { "passed" }
        );
    }
    out
}

/// The calibration with a progress bar on stderr (settings searched and
/// event runs; hidden when stderr is not a terminal, as `batch`'s).
fn calibrate_with_bar(
    events: &[crate::scorecard::Event],
    algorithm: &Algorithm,
    options: &ScoreOptions,
    demands: Demands,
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
    let c = calibrate::calibrate_reporting(events, algorithm, options, demands, &|n| {
        let total = runs.fetch_add(n, Ordering::Relaxed) + n;
        bar.set_message(total.to_string());
        bar.inc(1);
    });
    bar.finish_and_clear();
    c
}

/// Runs `calibrate`: prints the parameters, then their scorecard, then the
/// validation table when there is one. Exit 1 when even the best setting
/// fails an event of the training matrix; 3 when it passes but a
/// validation matrix or the held-out seeds fail.
pub fn run(args: &CalibrateArgs) -> anyhow::Result<ExitCode> {
    let matrix = crate::scorecard::read_matrix(&args.matrix)?;
    let (search, held) = if args.holdout_seeds > 0 {
        let (a, b) = split_seeds(&args.options.perturbations, args.holdout_seeds)?;
        (a, Some(b))
    } else {
        (args.options.perturbations.clone(), None)
    };
    let search_options = ScoreOptions {
        perturbations: search,
        ..args.options.clone()
    };
    // Every matrix read before the search, so that a bad one fails fast.
    let validation_matrices = args
        .validate
        .iter()
        .map(|p| crate::scorecard::read_matrix(p))
        .collect::<Result<Vec<_>, _>>()?;
    let events = crate::scorecard::run::load_events(&matrix, &search_options)?;
    let c = calibrate_with_bar(&events, &args.algorithm, &search_options, args.demands);
    let source = FireSource::Builtin(Box::new(c.algorithm.clone()));
    let mut validations = Vec::new();
    if let Some(held) = held {
        let options = ScoreOptions {
            perturbations: held,
            ..args.options.clone()
        };
        let events = crate::scorecard::run::load_events(&matrix, &options)?;
        let scores = crate::scorecard::run::score(&events, &source, &options)?;
        validations.push(Validation {
            name: format!("held-out seeds ({})", args.holdout_seeds),
            summary: Summary::of(&scores, &source.describe()),
        });
    }
    for (m, path) in validation_matrices.iter().zip(&args.validate) {
        let events = crate::scorecard::run::load_events(m, &args.options)?;
        let scores = crate::scorecard::run::score(&events, &source, &args.options)?;
        validations.push(Validation {
            name: path.display().to_string(),
            summary: Summary::of(&scores, &source.describe()),
        });
    }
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
    let code = super::score::print(
        &args.matrix,
        &c.scores,
        &summary,
        args.format,
        &crate::commands::score::Extras {
            plot: args.plot.as_deref(),
            html: args.html.as_deref(),
            options: Some(&search_options),
            calibration: Some(&c),
        },
    )?;
    if summary.failed && args.format == OutputFormat::Text {
        print!("{}", separation_text(&events));
    }
    if validations.is_empty() {
        return Ok(code);
    }
    let failed = validations.iter().any(|v| v.summary.failed);
    match args.format {
        OutputFormat::Text => {
            let training = format!("{} (training)", args.matrix.display());
            let mut rows = vec![(training.as_str(), &summary)];
            rows.extend(validations.iter().map(|v| (v.name.as_str(), &v.summary)));
            println!(
                "\nthe chosen parameters beside the training scorecard:\n{}",
                validation_table(&rows)
            );
            println!(
                "{}",
                if failed {
                    "VALIDATION FAILED: the chosen parameters fail a scorecard they were not calibrated on"
                } else {
                    "validation passed"
                }
            );
        }
        OutputFormat::Json => println!(
            "{}",
            serde_json::json!({ "validation": validations, "validation_failed": failed })
        ),
        OutputFormat::Csv => {
            for v in &validations {
                eprintln!(
                    "rttf-sim: validation {}: {}",
                    v.name,
                    if v.summary.failed { "FAILED" } else { "passed" }
                );
            }
        }
    }
    Ok(if summary.failed {
        code
    } else if failed {
        ExitCode::from(3)
    } else {
        ExitCode::SUCCESS
    })
}
