//! `rttf.evaluate` and `rttf.batch`: a pulse, or every file under some
//! paths, through `rttf_sim::evaluate::evaluate` (the function `rttf-sim
//! evaluate` and `batch` call). The result's dictionary is the JSON line
//! `rttf-sim evaluate --format json` prints, made by the same
//! `rttf_sim::report::json_line`: a field the library adds appears in both.

use std::path::PathBuf;
use std::sync::Arc;

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

use rttf_sim::evaluate::{EvalOptions, EvalPlan, MAX_CLEARANCES, evaluate, evaluate_with_traces};
use rttf_sim::input::ReadOptions;
use rttf_sim::occupant_spec::OccupantSpec;
use rttf_sim::{RecordedPulse, parse_cfc};

use crate::errors::{Failure, config_error};
use crate::pulse::{Pulse, read_options};

/// The occupant of an `occupant=` argument, parsed by the CLI's own
/// `--occupant` parser (`OccupantSpec`'s `FromStr`); a bad one is a
/// `ConfigError` with the CLI's message.
pub(crate) fn occupant_spec(spec: &str) -> PyResult<OccupantSpec> {
    spec.parse::<OccupantSpec>().map_err(config_error)
}

/// Checks clearances (m, 1 to `MAX_CLEARANCES`) and the inflation time (s)
/// by the core's own configuration rules.
pub(crate) fn check_criterion(clearances: &[f64], inflation: f64) -> PyResult<()> {
    if clearances.is_empty() || clearances.len() > MAX_CLEARANCES {
        return Err(config_error(format!(
            "clearances: 1 to {MAX_CLEARANCES}, not {}",
            clearances.len()
        )));
    }
    let core: Vec<f32> = clearances.iter().map(|&c| c as f32).collect();
    let probe = rttf_core::Config::<MAX_CLEARANCES>::new(1.0e-4)
        .with_clearances(&core)
        .with_inflation(inflation as f32);
    if let Err(e) = probe.validate() {
        return Err(config_error(format!(
            "clearances {clearances:?} m, inflation {inflation} s: {e}"
        )));
    }
    Ok(())
}

/// Checks an impact speed given (m/s): finite and positive.
pub(crate) fn check_v0(v0: Option<f64>) -> PyResult<()> {
    match v0 {
        Some(v) if !(v.is_finite() && v > 0.0) => Err(config_error(format!(
            "v0 {v}: a finite, positive speed, m/s"
        ))),
        _ => Ok(()),
    }
}

/// The plan of a file command from Python's arguments: the evaluation
/// options, and the reader options of `rttf.read` (`channel`, `vehicle`, a
/// number from 1 or `"all"` for each vehicle of a test as its own result,
/// as `--vehicle all`; `keep_padding`).
fn plan(
    options: EvalOptions,
    channel: Option<String>,
    vehicle: &Bound<'_, PyAny>,
    keep_padding: bool,
) -> PyResult<EvalPlan> {
    let every_vehicle = vehicle
        .extract::<String>()
        .is_ok_and(|v| v.eq_ignore_ascii_case("all"));
    let number = if every_vehicle {
        1
    } else {
        vehicle.extract::<u32>().map_err(|_| {
            config_error(format!(
                "vehicle {}: a number from 1, or \"all\"",
                vehicle
                    .repr()
                    .map_or_else(|_| "?".into(), |r| r.to_string())
            ))
        })?
    };
    Ok(EvalPlan {
        options,
        read: read_options(channel, number, keep_padding)?,
        every_vehicle,
    })
}

/// The options of `rttf.evaluate`, `batch` and `report`, checked once:
/// the plan of a file command (`EvalPlan`, what the CLI builds from its
/// flags). For a pulse in memory the reader options are not used.
#[pyclass(frozen, module = "rttf._rttf")]
pub struct NativePlan {
    pub(crate) plan: EvalPlan,
}

/// Checks and builds the options (see `rttf.evaluate` and `rttf.batch`):
/// clearances m and inflation s by the core's own configuration rules, the
/// CFC class by the CLI's parser, v0 m/s, the fire time s, the
/// `--occupant` specification by the CLI's parser, and the reader options.
#[pyfunction]
#[pyo3(signature = (clearances, inflation, cfc, v0, remove_bias, fire_at, occupant, channel, vehicle, keep_padding))]
pub fn eval_plan(
    clearances: Vec<f64>,
    inflation: f64,
    cfc: Option<&Bound<'_, PyAny>>,
    v0: Option<f64>,
    remove_bias: bool,
    fire_at: Option<f64>,
    occupant: &str,
    channel: Option<String>,
    vehicle: &Bound<'_, PyAny>,
    keep_padding: bool,
) -> PyResult<NativePlan> {
    check_criterion(&clearances, inflation)?;
    let occupant = occupant_spec(occupant)?;
    let cfc = match cfc {
        None => None,
        Some(obj) => {
            let text = obj.str()?.to_string();
            parse_cfc(&text).map_err(config_error)?
        }
    };
    check_v0(v0)?;
    if let Some(t) = fire_at
        && !t.is_finite()
    {
        return Err(config_error(format!("fire_at {t}: a finite time, s")));
    }
    let options = EvalOptions {
        clearances_m: clearances,
        inflation_s: inflation,
        cfc,
        v0_mps: v0,
        remove_bias,
        fire_at_s: fire_at,
        occupant,
        ..EvalOptions::default()
    };
    Ok(NativePlan {
        plan: plan(options, channel, vehicle, keep_padding)?,
    })
}

/// Where an evaluation's samples came from, to integrate them again for
/// `trace()`.
enum Source {
    /// A pulse held in memory.
    Pulse(Arc<RecordedPulse>),
    /// A file of a batch, read again.
    File(PathBuf, ReadOptions),
}

/// One evaluation: its JSON line and what `trace()` needs. The Python class
/// `rttf.Evaluation` wraps it.
#[pyclass(frozen, module = "rttf._rttf")]
pub struct NativeEvaluation {
    json: String,
    source: Source,
    options: EvalOptions,
}

#[pymethods]
impl NativeEvaluation {
    /// The line `rttf-sim evaluate --format json` prints.
    #[getter]
    fn json(&self) -> &str {
        &self.json
    }

    /// The kinematic traces from time zero, as the core integrated them
    /// (sample by sample): a dict of float64 arrays `t` (s), `decel`
    /// (m/s^2, positive slowing, as the core conditioned it), `dv` (m/s),
    /// `travel` (m, the unbelted occupant's travel relative to the vehicle)
    /// and `crush` (m, vehicle displacement `v0 t - s`; NaN without `v0`).
    fn trace<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let result = py.detach(|| {
            let pulse = match &self.source {
                Source::Pulse(p) => RecordedPulse::clone(p),
                Source::File(path, read) => rttf_sim::evaluate::load(path, read)?,
            };
            Ok::<_, Failure>(evaluate_with_traces(pulse, &self.options, true)?.1)
        });
        let tr = result.map_err(|e| e.to_err(py))?;
        let d = PyDict::new(py);
        d.set_item("t", PyArray1::from_vec(py, tr.t_s))?;
        d.set_item("decel", PyArray1::from_vec(py, tr.decel_mps2))?;
        d.set_item("dv", PyArray1::from_vec(py, tr.delta_v_mps))?;
        d.set_item("travel", PyArray1::from_vec(py, tr.travel_m))?;
        d.set_item("crush", PyArray1::from_vec(py, tr.crush_m))?;
        Ok(d)
    }
}

/// Evaluates `pulse` (see `rttf.evaluate`).
#[pyfunction]
#[pyo3(signature = (pulse, plan))]
pub fn evaluate_pulse(
    py: Python<'_>,
    pulse: &Pulse,
    plan: &NativePlan,
) -> PyResult<NativeEvaluation> {
    let options = plan.plan.options.clone();
    let inner = Arc::clone(&pulse.inner);
    let origin = pulse.origin.clone();
    let json = py
        .detach(|| {
            evaluate(RecordedPulse::clone(&inner), &options).map(|mut e| {
                // A pulse read from a file is compared with the test's
                // redundant channel, as `rttf-sim evaluate` compares it.
                if let Some(origin) = &origin {
                    rttf_sim::evaluate::compare_redundant(&mut e, &origin.0, &origin.1, &options);
                }
                rttf_sim::report::json_line(&e)
            })
        })
        .map_err(|e| Failure::from(e).to_err(py))?;
    Ok(NativeEvaluation {
        json,
        source: Source::Pulse(inner),
        options,
    })
}

/// One result of a batch: its file, the reader options it was read with,
/// and its JSON line or its failure.
type BatchRow = (PathBuf, ReadOptions, Result<String, Failure>);

/// Every pulse file under `paths`, walked as `rttf-sim batch` walks them,
/// evaluated in parallel without the GIL: a list, in path order, of
/// `NativeEvaluation` or `InputError` (one per result that failed, and one
/// per path that could not be walked). With `vehicle="all"` each vehicle of
/// a test is its own result, as `rttf-sim batch --vehicle all`.
#[pyfunction]
#[pyo3(signature = (paths, jobs, plan))]
pub fn batch(
    py: Python<'_>,
    paths: Vec<PathBuf>,
    jobs: Option<usize>,
    plan: &NativePlan,
) -> PyResult<Vec<Py<PyAny>>> {
    let plan = &plan.plan;
    if jobs == Some(0) {
        return Err(config_error("jobs: at least 1 (None for every core)"));
    }
    let done: Result<Vec<BatchRow>, String> = py.detach(|| {
        // The walk of `rttf-sim batch`, the same function.
        let found = rttf_sim::input::walk::collect(&paths);
        let mut work: Vec<(PathBuf, Result<(), Failure>)> =
            found.files.into_iter().map(|f| (f, Ok(()))).collect();
        work.extend(
            found
                .failed
                .into_iter()
                .map(|e| (e.path.clone(), Err(Failure::from(e)))),
        );
        work.sort_by(|a, b| a.0.cmp(&b.0));
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(jobs.unwrap_or(0))
            .build()
            .map_err(|e| format!("cannot start the worker threads: {e}"))?;
        Ok(pool.install(|| {
            work.into_par_iter()
                .flat_map_iter(|(file, walked)| results_of(file, walked, plan))
                .collect()
        }))
    });
    let done = done.map_err(pyo3::exceptions::PyRuntimeError::new_err)?;
    let options = &plan.options;
    done.into_iter()
        .map(|(file, read, result)| match result {
            Ok(json) => Ok(Py::new(
                py,
                NativeEvaluation {
                    json,
                    source: Source::File(file, read),
                    options: options.clone(),
                },
            )?
            .into_any()),
            Err(f) => f.to_value(py),
        })
        .collect()
}

/// The results of one file of a batch: one, or one per vehicle; a file the
/// walk could not reach, or whose vehicles cannot be listed, is one failure.
fn results_of(file: PathBuf, walked: Result<(), Failure>, plan: &EvalPlan) -> Vec<BatchRow> {
    let reads = walked.and_then(|()| Ok(plan.read_options_for(&file)?));
    match reads {
        Err(f) => vec![(file, plan.read.clone(), Err(f))],
        Ok(reads) => reads
            .into_iter()
            .map(|read| {
                let result = rttf_sim::evaluate::load(&file, &read)
                    .map_err(Failure::from)
                    .and_then(|pulse| Ok(evaluate(pulse, &plan.options)?))
                    .map(|mut e| {
                        rttf_sim::evaluate::compare_redundant(&mut e, &file, &read, &plan.options);
                        rttf_sim::report::json_line(&e)
                    });
                (file.clone(), read, result)
            })
            .collect(),
    }
}
