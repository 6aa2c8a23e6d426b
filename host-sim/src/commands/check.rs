//! `rttf-sim check`: the streamed result against the closed form.
//!
//! For a file written by `synth`, the model is rebuilt from the parameters
//! recorded in it and each clearance's streamed time is held to the
//! tolerance the core guarantees: 0.01 ms at 10 kHz for a continuous pulse
//! (scaled with the square of the period at other rates, never below
//! 0.01 ms nor above half a period), half a period for a pulse that starts
//! with a step or ends with one off the sample grid (plus, after such an end
//! step, the drift it causes), and five periods for a pulse written with
//! noise. Any file
//! is also compared with the sine and ESW models fitted to its `v0` and
//! `c`, which is reported, not judged: a real pulse is neither.
//!
//! With `--closed-form` every file is judged: a `synth` file against its
//! model as above, any other (a recorded test) against the closed-form
//! double integral of its own samples. The core's rule (first-order hold,
//! docs/method.md section 3) makes the sampled record piecewise linear, so its
//! travel is an exact cubic in each interval: the core's `f64`
//! [`time_to_travel`](rttf_core::summary::time_to_travel) solves it, and
//! the `f32` stream must agree within [`RECORD_TOLERANCE_S`].

use std::path::PathBuf;
use std::process::ExitCode;

use rttf_core::models::{Model, PulseModel, streaming_tolerance_s};
use serde::Serialize;

use crate::args::{EvalArgs, TextOrJson};
use crate::evaluate::EvalPlan;
use crate::evaluate::evaluate;
use crate::output::ModelSpec;
use crate::pulse::RecordedPulse;
use crate::report::{self, OutputFormat};

/// One clearance's comparison.
#[derive(Debug, Serialize)]
pub struct ClearanceCheck {
    /// Clearance, m.
    pub clearance_m: f64,
    /// Streamed time to clearance, s.
    pub streamed_s: Option<f64>,
    /// The file's own model, s.
    pub model_s: Option<f64>,
    /// Streamed minus model, s.
    pub error_s: Option<f64>,
    /// The tolerance, s.
    pub tolerance_s: f64,
    /// Within tolerance (or both never reached).
    pub pass: bool,
}

/// The check of one file.
#[derive(Debug, Serialize)]
pub struct FileCheck {
    /// The file.
    pub file: String,
    /// The model recorded in the file, if `synth` wrote it.
    pub model: Option<String>,
    /// What the file was judged against: `model` (the `synth` model),
    /// `record` (the closed form of its own samples), or `null` (not
    /// judged).
    pub reference: Option<&'static str>,
    /// Per clearance (empty without a model).
    pub clearances: Vec<ClearanceCheck>,
    /// Whether every clearance passed (true without a model).
    pub pass: bool,
}

/// The model a `synth` file records, if any, rebuilt from the parameters
/// recorded in it ([`ModelSpec::from_meta`], [`ModelSpec::build`]).
pub fn recorded_model(pulse: &RecordedPulse) -> anyhow::Result<Option<Model>> {
    let spec = ModelSpec::from_meta(|k| pulse.meta(k))
        .map_err(|e| anyhow::anyhow!("{}: {e}", pulse.source.display()))?;
    spec.map(|s| {
        s.build()
            .map_err(|e| anyhow::anyhow!("{}: {e}", pulse.source.display()))
    })
    .transpose()
}

/// Tolerance of the `f32` stream against the `f64` closed form of a
/// recorded pulse's own samples, s (`check --closed-form`). Measured on the
/// real tests in docs/verification.md's table (CFC none, 60 and 180; 50 to 200 mm):
/// at most 0.13 us.
pub const RECORD_TOLERANCE_S: f64 = 1.0e-6;

/// Tolerance on the streamed time `t` (s) to a clearance for a sampled
/// model (module docs): the core's own bound
/// ([`rttf_core::models::streaming_tolerance_s`]), or five periods for a
/// pulse written with noise.
pub fn tolerance_s(model: &Model, period: f64, noisy: bool, t: f64) -> f64 {
    if noisy {
        5.0 * period
    } else {
        streaming_tolerance_s(model, period, t)
    }
}

/// What a file is checked against.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Reference {
    /// The model recorded by `synth`.
    Model,
    /// The closed form of the record's own samples (`--closed-form`).
    Record,
}

/// `rttf-sim check`: the streamed result against the closed form.
#[derive(Debug, clap::Args)]
pub struct CheckCli {
    /// Pulse files.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Evaluation options.
    #[command(flatten)]
    pub eval: EvalArgs,
    /// Output format (text or json).
    #[arg(long, value_enum, default_value_t = TextOrJson::Text)]
    pub format: TextOrJson,
    /// Judge every file: one without a synth model against the closed
    /// form of its own samples (the exact double integral of the
    /// first-order hold, in f64).
    #[arg(long)]
    pub closed_form: bool,
}

impl CheckCli {
    /// Runs the command.
    pub fn run(self) -> anyhow::Result<ExitCode> {
        run(
            &self.files,
            &self.eval.plan(),
            self.format.into(),
            self.closed_form,
        )
    }
}

/// Checks each file; exit 1 when a check fails, 2 when a file cannot be
/// read. With `closed_form`, a file without a recorded model is judged
/// against the closed form of its own samples.
pub fn run(
    files: &[PathBuf],
    plan: &EvalPlan,
    format: OutputFormat,
    closed_form: bool,
) -> anyhow::Result<ExitCode> {
    let options = plan.options.clone();
    let (mut failed, mut errors) = (0usize, 0usize);
    let jobs = plan.jobs(files);
    for (file, read) in jobs {
        let result = (|| -> anyhow::Result<(FileCheck, crate::evaluate::Evaluation)> {
            let pulse = crate::evaluate::load(file, &read?)?;
            let model = recorded_model(&pulse)?;
            let noisy = pulse
                .meta("noise_g")
                .and_then(|v| v.trim().parse::<f64>().ok())
                .is_some_and(|n| n > 0.0);
            let period = pulse.sample_period_s;
            // The record as the core is fed it, for the closed form of its
            // own samples (prepared once more only when it is judged so).
            let record = if closed_form && model.is_none() {
                let prepared = crate::evaluate::prepare(pulse.clone(), &options)?;
                prepared.pulse.samples_mps2[prepared.zero..].to_vec()
            } else {
                Vec::new()
            };
            let e = evaluate(pulse, &options)?;
            let clearances: Vec<ClearanceCheck> = match &model {
                None if closed_form => e
                    .clearances
                    .iter()
                    .map(|c| {
                        let model_s = rttf_core::summary::time_to_travel(
                            &record,
                            rttf_core::SignConvention::SaeJ211,
                            period,
                            c.clearance_m,
                        );
                        let error_s = c.t_clearance_s.zip(model_s).map(|(a, b)| a - b);
                        ClearanceCheck {
                            clearance_m: c.clearance_m,
                            streamed_s: c.t_clearance_s,
                            model_s,
                            error_s,
                            tolerance_s: RECORD_TOLERANCE_S,
                            pass: match error_s {
                                Some(err) => err.abs() <= RECORD_TOLERANCE_S,
                                None => c.t_clearance_s.is_none() && model_s.is_none(),
                            },
                        }
                    })
                    .collect(),
                None => Vec::new(),
                Some(m) => e
                    .clearances
                    .iter()
                    .map(|c| {
                        let model_s = m.time_to_travel(c.clearance_m);
                        let tol = tolerance_s(m, period, noisy, model_s.unwrap_or(0.0));
                        let error_s = c.t_clearance_s.zip(model_s).map(|(a, b)| a - b);
                        let pass = match error_s {
                            Some(err) => err.abs() <= tol,
                            None => c.t_clearance_s.is_none() && model_s.is_none(),
                        };
                        ClearanceCheck {
                            clearance_m: c.clearance_m,
                            streamed_s: c.t_clearance_s,
                            model_s,
                            error_s,
                            tolerance_s: tol,
                            pass,
                        }
                    })
                    .collect(),
            };
            let pass = clearances.iter().all(|c| c.pass);
            Ok((
                FileCheck {
                    file: e.file.clone(),
                    reference: match (&model, closed_form) {
                        (Some(_), _) => Some(Reference::Model.name()),
                        (None, true) => Some(Reference::Record.name()),
                        (None, false) => None,
                    },
                    model: model.map(|m| m.kind().name().to_string()),
                    clearances,
                    pass,
                },
                e,
            ))
        })();
        match result {
            Ok((check, e)) => {
                if !check.pass {
                    failed += 1;
                }
                print_check(&check, &e, format);
            }
            Err(err) => {
                eprintln!("rttf-sim: {err}");
                errors += 1;
            }
        }
    }
    if errors > 0 {
        Ok(ExitCode::from(2))
    } else if failed > 0 {
        eprintln!(
            "rttf-sim: {failed} of {} files failed the check",
            files.len()
        );
        Ok(ExitCode::from(1))
    } else {
        Ok(ExitCode::SUCCESS)
    }
}

fn print_check(check: &FileCheck, e: &crate::evaluate::Evaluation, format: OutputFormat) {
    match format {
        OutputFormat::Json => {
            let value = serde_json::json!({ "check": check, "evaluation": e });
            println!("{value}");
        }
        OutputFormat::Csv | OutputFormat::Text => {
            print!("{}", report::text(e));
            match (check.model.as_deref(), check.reference) {
                (None, None) => println!(
                    "  check: no model recorded in the file; compared with the fitted sine and ESW models above \
                     (--closed-form judges it against the closed form of its own samples)"
                ),
                (m, _) => {
                    let m = m.unwrap_or("record");
                    for c in &check.clearances {
                        println!(
                            "  check {m} {:.1} mm: streamed {}, closed form {}, error {}, tolerance {:.4} ms: {}",
                            c.clearance_m * 1e3,
                            c.streamed_s
                                .map_or("-".into(), |t| format!("{:.4} ms", t * 1e3)),
                            c.model_s
                                .map_or("-".into(), |t| format!("{:.4} ms", t * 1e3)),
                            c.error_s
                                .map_or("-".into(), |t| format!("{:+.4} ms", t * 1e3)),
                            c.tolerance_s * 1e3,
                            if c.pass { "PASS" } else { "FAIL" }
                        );
                    }
                }
            }
        }
    }
}

impl Reference {
    const fn name(self) -> &'static str {
        match self {
            Reference::Model => "model",
            Reference::Record => "record",
        }
    }
}
