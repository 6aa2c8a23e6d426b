//! `rttf-sim sensitivity` (chapter 4.3.4): the partial derivatives of the
//! RTTF with respect to a model's parameters (`v0`, `C`, `tm`, or `z`,
//! `f`), the clearance and the inflation time, by central differences on
//! the closed forms, as a table; beside them the analytic derivatives where
//! they exist:
//!
//! * spring-mass, `t = tc p`, `p - sin p = delta/C`, `tc = C/v0`:
//!   `dt/dv0 = -t/v0`, `dt/dC = (p - (delta/C)/(1 - cos p)) / v0`,
//!   `dt/ddelta = 1 / (v0 (1 - cos p))` (the occupant's relative speed at
//!   contact is `v0 (1 - cos p)`);
//! * ESW, `t = tm sqrt(delta/C)` with `tm = 2C/v0`: `dt/dv0 = -t/v0`,
//!   `dt/dC = t/(2C)`, `dt/ddelta = t/(2 delta)` (for `delta <= C`);
//! * every model: `dRTTF/dT_f = -1`, and `dt/ddelta = 1/dv(t)` (the travel
//!   rate is the velocity change).
//!
//! The model is given by its parameters, or fitted to a recorded pulse
//! (`v0`, `C`, `tm` of its summary: Kelvin when it identifies, else TESW).

use std::path::PathBuf;
use std::process::ExitCode;

use rttf_core::models::{Kelvin, Maxwell, Model, ModelError, ModelKind, PulseModel};
use serde::Serialize;

use crate::args::{CriterionArgs, RecordArgs, TextOrJson, parse_model};
use crate::evaluate::EvalPlan;
use crate::quantity::{Duration, Frequency, Length, Speed, readable};
use crate::report::OutputFormat;

/// How the model's parameters are given.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Params {
    /// `v0`, `C` (m/s, m): the two-value models.
    SpeedCrush(f64, f64),
    /// `v0`, `C`, `tm` (m/s, m, s): `tesw`, `kelvin`.
    SpeedCrushTm(f64, f64, f64),
    /// `v0`, `z`, `f` (m/s, 1, Hz): `kelvin`, `maxwell`.
    SpeedDampingFrequency(f64, f64, f64),
}

/// The `sensitivity` inputs.
#[derive(Clone, Debug)]
pub struct SensitivityArgs {
    /// A recorded pulse to fit the model to (instead of `params`).
    pub file: Option<PathBuf>,
    /// The model (default: `sine` for `v0, C`, `kelvin` otherwise; for a
    /// file, `kelvin` where it identifies, else `tesw`).
    pub model: Option<ModelKind>,
    /// The parameters (without a file).
    pub params: Option<Params>,
    /// Output format.
    pub format: OutputFormat,
}

/// One row of the table (SI: s per SI unit of the parameter).
#[derive(Clone, Debug, Serialize)]
pub struct Row {
    /// The parameter: `v0_mps`, `crush_m`, `tm_s`, `damping_ratio`,
    /// `frequency_hz`, `clearance_m`, `inflation_s`.
    pub parameter: &'static str,
    /// Its value, SI.
    pub value: f64,
    /// `dRTTF / dparameter`, s per SI unit (central difference).
    pub derivative: Option<f64>,
    /// The analytic derivative, where the module docs give one.
    pub analytic: Option<f64>,
}

/// One clearance's table.
#[derive(Clone, Debug, Serialize)]
pub struct Table {
    /// Clearance, m.
    pub clearance_m: f64,
    /// Inflation time, s.
    pub inflation_s: f64,
    /// The RTTF, s.
    pub rttf_s: Option<f64>,
    /// The rows.
    pub rows: Vec<Row>,
}

/// The report.
#[derive(Clone, Debug, Serialize)]
pub struct SensitivityReport {
    /// The file, if fitted to one.
    pub file: Option<String>,
    /// The model.
    pub model: &'static str,
    /// Where the file's `v0` came from (`option`, `file`, `file_guess`,
    /// `max_delta_v`); `option` without a file.
    pub v0_source: crate::evaluate::V0Source,
    /// Whether `v0` is a guess (then `warnings` says so).
    pub v0_guessed: bool,
    /// What the user should know (a guessed `v0`).
    pub warnings: Vec<String>,
    /// Per clearance.
    pub tables: Vec<Table>,
}

fn try_build(kind: ModelKind, p: Params) -> Result<Model, ModelError> {
    match p {
        Params::SpeedCrush(v, c) => Model::from_delta_v_crush(kind, v, c),
        Params::SpeedCrushTm(v, c, tm) => Model::from_delta_v_crush_duration(kind, v, c, tm),
        Params::SpeedDampingFrequency(v, z, f) => match kind {
            ModelKind::Kelvin => Kelvin::new(v, z, f).map(Model::from),
            ModelKind::Maxwell => Maxwell::new(v, z, f).map(Model::from),
            _ => Err(ModelError::Overdetermined),
        },
    }
}

/// The parameters `sensitivity` takes for a model, as flags.
pub fn forms(kind: ModelKind) -> &'static str {
    match kind {
        ModelKind::Tesw => "--v0 --crush, or --v0 --crush --tm",
        ModelKind::Kelvin => "--v0 --crush --tm, or --v0 --damping --frequency",
        ModelKind::Maxwell => "--v0 --damping --frequency",
        ModelKind::StandardSolid => {
            "nothing: its sensitivities are not tabled (use kelvin or maxwell)"
        }
        _ => "--v0 --crush",
    }
}

/// Why the model could not be built from `p`, with what it takes instead
/// (and, for a barrier test no Kelvin model has, the model that has one).
fn build_error(kind: ModelKind, p: Params, e: ModelError) -> anyhow::Error {
    let given = values(p)
        .iter()
        .map(|&(k, v)| match k {
            "v0_mps" => format!("--v0 {} m/s", readable(v)),
            "crush_m" => format!("--crush {} mm", readable(v * 1e3)),
            "tm_s" => format!("--tm {} ms", readable(v * 1e3)),
            "damping_ratio" => format!("--damping {}", readable(v)),
            "frequency_hz" => format!("--frequency {} Hz", readable(v)),
            _ => format!("{k} {}", readable(v)),
        })
        .collect::<Vec<_>>()
        .join(", ");
    if e == ModelError::Overdetermined {
        return anyhow::anyhow!("{kind} is not defined by {given}: it takes {}", forms(kind));
    }
    let mut text = format!(
        "{kind} from {given} ({}): {e}",
        crate::output::flag_of(kind, e)
    );
    if kind == ModelKind::Kelvin
        && let Params::SpeedCrushTm(..) = p
        && try_build(ModelKind::Tesw, p).is_ok()
    {
        text.push_str("; the TESW model has this barrier test: try --model tesw");
    }
    anyhow::anyhow!(text)
}

fn build(kind: ModelKind, p: Params) -> Option<Model> {
    try_build(kind, p).ok()
}

fn values(p: Params) -> Vec<(&'static str, f64)> {
    match p {
        Params::SpeedCrush(v, c) => vec![("v0_mps", v), ("crush_m", c)],
        Params::SpeedCrushTm(v, c, tm) => vec![("v0_mps", v), ("crush_m", c), ("tm_s", tm)],
        Params::SpeedDampingFrequency(v, z, f) => {
            vec![("v0_mps", v), ("damping_ratio", z), ("frequency_hz", f)]
        }
    }
}

fn with(p: Params, i: usize, x: f64) -> Params {
    match (p, i) {
        (Params::SpeedCrush(_, c), 0) => Params::SpeedCrush(x, c),
        (Params::SpeedCrush(v, _), _) => Params::SpeedCrush(v, x),
        (Params::SpeedCrushTm(_, c, t), 0) => Params::SpeedCrushTm(x, c, t),
        (Params::SpeedCrushTm(v, _, t), 1) => Params::SpeedCrushTm(v, x, t),
        (Params::SpeedCrushTm(v, c, _), _) => Params::SpeedCrushTm(v, c, x),
        (Params::SpeedDampingFrequency(_, z, f), 0) => Params::SpeedDampingFrequency(x, z, f),
        (Params::SpeedDampingFrequency(v, _, f), 1) => Params::SpeedDampingFrequency(v, x, f),
        (Params::SpeedDampingFrequency(v, z, _), _) => Params::SpeedDampingFrequency(v, z, x),
    }
}

/// `df/dx` at `x` by a central difference of step `h` (one-sided where
/// one side is undefined).
fn derivative(f: &dyn Fn(f64) -> Option<f64>, x: f64, h: f64) -> Option<f64> {
    match (f(x + h), f(x - h), f(x)) {
        (Some(a), Some(b), _) => Some((a - b) / (2.0 * h)),
        (Some(a), None, Some(c)) => Some((a - c) / h),
        (None, Some(b), Some(c)) => Some((c - b) / h),
        _ => None,
    }
}

/// The table for one clearance `delta` and inflation `tf`.
pub fn table(kind: ModelKind, p: Params, delta: f64, tf: f64) -> anyhow::Result<Table> {
    let model = try_build(kind, p).map_err(|e| build_error(kind, p, e))?;
    let rttf = |m: &Model, d: f64, i: f64| m.required_time_to_fire(d, i);
    let t0 = rttf(&model, delta, tf);
    let mut rows = Vec::new();
    let analytic = analytic(kind, p, delta);
    for (i, (name, x)) in values(p).into_iter().enumerate() {
        let h = if x == 0.0 { 1e-6 } else { 1e-5 * x.abs() };
        let d = derivative(
            &|y| build(kind, with(p, i, y)).and_then(|m| rttf(&m, delta, tf)),
            x,
            h,
        );
        rows.push(Row {
            parameter: name,
            value: x,
            derivative: d,
            analytic: analytic.and_then(|a| a.get(i).copied()),
        });
    }
    rows.push(Row {
        parameter: "clearance_m",
        value: delta,
        derivative: derivative(&|d| rttf(&model, d, tf), delta, 1e-5 * delta),
        analytic: model
            .time_to_travel(delta)
            .map(|t| 1.0 / model.delta_v(t))
            .filter(|x| x.is_finite()),
    });
    rows.push(Row {
        parameter: "inflation_s",
        value: tf,
        derivative: derivative(&|i| rttf(&model, delta, i), tf, 1e-5),
        analytic: Some(-1.0),
    });
    Ok(Table {
        clearance_m: delta,
        inflation_s: tf,
        rttf_s: t0,
        rows,
    })
}

/// The analytic `dt/dv0`, `dt/dC` of the spring-mass and ESW models (module
/// docs).
fn analytic(kind: ModelKind, p: Params, delta: f64) -> Option<[f64; 2]> {
    let Params::SpeedCrush(v0, c) = p else {
        return None;
    };
    let m = build(kind, p)?;
    let t = m.time_to_travel(delta)?;
    match kind {
        ModelKind::Sine => {
            let pp = t * v0 / c;
            Some([-t / v0, (pp - (delta / c) / (1.0 - pp.cos())) / v0])
        }
        ModelKind::Esw if delta <= c => Some([-t / v0, t / (2.0 * c)]),
        _ => None,
    }
}

/// `rttf-sim sensitivity` options.
#[derive(Debug, clap::Args)]
pub struct SensitivityCli {
    /// A recorded pulse: the model fitted to its v0, C, tm.
    pub file: Option<PathBuf>,
    /// Model (default: sine for --v0 --crush, kelvin for the others; for a
    /// file, kelvin where it identifies, else tesw).
    #[arg(long, value_name = "MODEL", value_parser = parse_model)]
    pub model: Option<ModelKind>,
    /// Dynamic crush C (with --v0).
    #[arg(long, value_name = "LEN", conflicts_with_all = ["file", "damping"])]
    pub crush: Option<Length>,
    /// Time of dynamic crush tm (with --v0 --crush: tesw, kelvin).
    #[arg(long, value_name = "DUR", requires = "crush")]
    pub tm: Option<Duration>,
    /// Damping ratio z (kelvin, maxwell; with --v0 --frequency).
    #[arg(
        long,
        value_name = "Z",
        requires = "frequency",
        conflicts_with = "file"
    )]
    pub damping: Option<f64>,
    /// Natural frequency (with --damping).
    #[arg(long, value_name = "FREQ", requires = "damping")]
    pub frequency: Option<Frequency>,
    /// Clearances and inflation time.
    #[command(flatten)]
    pub criterion: CriterionArgs,
    /// `--v0`, and for a file how to read it.
    #[command(flatten)]
    pub record: RecordArgs,
    /// Output format (text or json).
    #[arg(long, value_enum, default_value_t = TextOrJson::Text)]
    pub format: TextOrJson,
}

impl SensitivityCli {
    /// Runs the command.
    pub fn run(self) -> anyhow::Result<ExitCode> {
        let reading = self.record.reading_flags();
        if self.file.is_none() && !reading.is_empty() {
            anyhow::bail!(
                "sensitivity: {} {} how to read a FILE, and none is given",
                reading.join(", "),
                if reading.len() == 1 { "says" } else { "say" }
            );
        }
        self.record.one_vehicle("sensitivity")?;
        let plan = self.record.plan(Some(&self.criterion), None);
        let v0 = self.record.v0.map(Speed::si);
        let params = match (self.crush, self.tm, self.damping, self.frequency) {
            (None, None, None, None) => None,
            (c, tm, z, f) => {
                let v0 = v0.ok_or_else(|| {
                    anyhow::anyhow!("sensitivity: give --v0 with the model's parameters")
                })?;
                Some(match (c, tm, z, f) {
                    (Some(c), None, _, _) => Params::SpeedCrush(v0, c.si()),
                    (Some(c), Some(tm), _, _) => Params::SpeedCrushTm(v0, c.si(), tm.si()),
                    (None, _, Some(z), Some(f)) => Params::SpeedDampingFrequency(v0, z, f.si()),
                    _ => {
                        anyhow::bail!("sensitivity: give --crush [--tm], or --damping --frequency")
                    }
                })
            }
        };
        run(
            &SensitivityArgs {
                file: self.file,
                model: self.model,
                params,
                format: self.format.into(),
            },
            &plan,
        )
    }
}

/// Runs `sensitivity`.
pub fn run(args: &SensitivityArgs, plan: &EvalPlan) -> anyhow::Result<ExitCode> {
    let options = plan.options.clone();
    let mut v0_source = crate::evaluate::V0Source::Option;
    let mut warnings = Vec::new();
    let (kind, params, file) = match (&args.file, args.params) {
        (Some(file), None) => {
            let (r, _) = crate::fit::read_record(file, &plan.read, &options)?;
            v0_source = r.v0_source;
            if let Some(w) = crate::fit::v0_warning(file, &r) {
                eprintln!("rttf-sim: warning: {w}");
                warnings.push(w);
            }
            let p = Params::SpeedCrushTm(r.v0, r.crush, r.tm);
            let kind = args.model.unwrap_or_else(|| {
                if Kelvin::from_barrier_test(r.v0, r.crush, r.tm).is_ok() {
                    ModelKind::Kelvin
                } else {
                    ModelKind::Tesw
                }
            });
            let p = match kind {
                ModelKind::Tesw | ModelKind::Kelvin => p,
                _ => Params::SpeedCrush(r.v0, r.crush),
            };
            (kind, p, Some(file.display().to_string()))
        }
        (None, Some(p)) => {
            let kind = args.model.unwrap_or(match p {
                Params::SpeedCrush(..) => ModelKind::Sine,
                _ => ModelKind::Kelvin,
            });
            (kind, p, None)
        }
        _ => anyhow::bail!(
            "give a FILE, or the model's parameters: --v0 with --crush [--tm], or --v0 --damping --frequency"
        ),
    };
    let tables = options
        .clearances_m
        .iter()
        .map(|&d| table(kind, params, d, options.inflation_s))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let report = SensitivityReport {
        file,
        model: kind.name(),
        v0_source,
        v0_guessed: v0_source.is_guess(),
        warnings,
        tables,
    };
    match args.format {
        OutputFormat::Json => println!("{}", serde_json::to_string(&report)?),
        OutputFormat::Text | OutputFormat::Csv => print_text(&report),
    }
    Ok(ExitCode::SUCCESS)
}

/// The unit a parameter's derivative is printed per, and SI per that unit.
fn unit(parameter: &str) -> (&'static str, &'static str, f64) {
    match parameter {
        "v0_mps" => ("v0", "ms per m/s", 1.0),
        "crush_m" => ("C", "ms per mm", 1e-3),
        "tm_s" => ("tm", "ms per ms", 1e-3),
        "damping_ratio" => ("z", "ms per 0.01", 0.01),
        "frequency_hz" => ("f", "ms per Hz", 1.0),
        "clearance_m" => ("clearance", "ms per mm", 1e-3),
        "inflation_s" => ("inflation", "ms per ms", 1e-3),
        _ => ("?", "", 1.0),
    }
}

fn value_text(parameter: &str, v: f64) -> String {
    match parameter {
        "v0_mps" => format!("{v:.3} m/s"),
        "crush_m" | "clearance_m" => format!("{:.1} mm", v * 1e3),
        "tm_s" | "inflation_s" => format!("{:.2} ms", v * 1e3),
        "damping_ratio" => format!("{v:.4}"),
        "frequency_hz" => format!("{v:.3} Hz"),
        _ => readable(v),
    }
}

fn print_text(r: &SensitivityReport) {
    for t in &r.tables {
        println!(
            "{}{} model, clearance {:.1} mm, inflation {:.1} ms: RTTF {}",
            r.file
                .as_deref()
                .map_or(String::new(), |f| format!("{f}: ")),
            r.model,
            t.clearance_m * 1e3,
            t.inflation_s * 1e3,
            t.rttf_s
                .map_or("-".into(), |x| format!("{:.2} ms", x * 1e3))
        );
        println!(
            "  {:<10} {:>12} {:>12} {:>12}  unit",
            "parameter", "value", "dRTTF", "analytic"
        );
        for row in &t.rows {
            let (name, per, si) = unit(row.parameter);
            let d = |x: Option<f64>| x.map_or("-".into(), |x| format!("{:+.4}", x * 1e3 * si));
            println!(
                "  {:<10} {:>12} {:>12} {:>12}  {per}",
                name,
                value_text(row.parameter, row.value),
                d(row.derivative),
                d(row.analytic)
            );
        }
    }
}
