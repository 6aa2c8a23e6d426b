//! `rttf.score` and `rttf.calibrate`: a matrix judged by the scorecard of
//! `rttf-sim score` (`rttf_sim::scorecard`), its fire times from a built-in
//! algorithm or from any Python object with `reset()` and `decide(inp)`,
//! latched per event by the core's `Sensor` exactly as the built-ins are.
//! The events and summary are the JSON lines of `rttf-sim score --format
//! json`, made by the same `scorecard::report::json`.

use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::PyTuple;

use rttf_core::sensing::{FireAlgorithm, SensingInput as CoreInput, Sensor};
use rttf_sim::scorecard::calibrate::Calibration;
use rttf_sim::scorecard::misuse::margins_sequential;
use rttf_sim::scorecard::report::{self, Summary};
use rttf_sim::scorecard::run::{Event, fire_times_sequential, load_events, score, score_events};
use rttf_sim::scorecard::{
    ClassRules, EventScore, FireSource, ScoreOptions, parse_algorithm, perturb, read_matrix,
};

use crate::errors::{config_error, input_error_value};

/// What a fire algorithm sees at one step of an event (SI, deceleration
/// positive slowing), the fields of the core's `SensingInput`.
#[pyclass(frozen, module = "rttf", name = "SensingInput")]
pub struct PySensingInput {
    /// Sample index from time zero.
    #[pyo3(get)]
    step: u32,
    /// Time from time zero, s.
    #[pyo3(get)]
    t: f32,
    /// Sample period, s.
    #[pyo3(get)]
    period: f32,
    /// Conditioned deceleration, m/s^2, positive slowing.
    #[pyo3(get)]
    decel: f32,
    /// Velocity change since time zero, m/s.
    #[pyo3(get)]
    dv: f32,
    /// Unbelted occupant travel relative to the vehicle, m.
    #[pyo3(get)]
    travel: f32,
    /// Events since the evaluator was built (a new value: a new event).
    #[pyo3(get)]
    event: u32,
    /// A fault touched this event.
    #[pyo3(get)]
    degraded: bool,
}

#[pymethods]
impl PySensingInput {
    fn __repr__(&self) -> String {
        format!(
            "SensingInput(step={}, t={}, decel={}, dv={}, travel={}, event={}, degraded={})",
            self.step, self.t, self.decel, self.dv, self.travel, self.event, self.degraded
        )
    }
}

/// A Python object as a core fire algorithm. `FireAlgorithm` cannot fail,
/// so the first exception the object raises is kept (and every later call
/// answers "no fire") and raised once the scorecard has run.
struct PyAlgorithm<'py> {
    obj: Bound<'py, PyAny>,
    error: Option<PyErr>,
}

impl FireAlgorithm for PyAlgorithm<'_> {
    fn reset(&mut self) {
        if self.error.is_none()
            && let Err(e) = self.obj.call_method0("reset")
        {
            self.error = Some(e);
        }
    }

    fn decide(&mut self, i: &CoreInput) -> bool {
        if self.error.is_some() {
            return false;
        }
        let inp = PySensingInput {
            step: i.step,
            t: i.t_s,
            period: i.period_s,
            decel: i.decel_mps2,
            dv: i.delta_v_mps,
            travel: i.travel_m,
            event: i.event,
            degraded: i.degraded,
        };
        match self
            .obj
            .call_method1("decide", (inp,))
            .and_then(|r| r.is_truthy())
        {
            Ok(fire) => fire,
            Err(e) => {
                self.error = Some(e);
                false
            }
        }
    }
}

/// Scoring options from Python's arguments (the CLI's defaults).
fn score_options(
    perturb: Vec<String>,
    no_fire_below: Option<f64>,
    must_fire_above: Option<f64>,
    clearance: f64,
    inflation: f64,
    cfc: Option<&Bound<'_, PyAny>>,
    tolerance: f64,
    occupant: &str,
) -> PyResult<ScoreOptions> {
    let occupant = crate::evaluation::occupant_spec(occupant)?;
    let perturbations = perturb::expand(&perturb).map_err(config_error)?;
    if tolerance.is_nan() || tolerance < 0.0 {
        return Err(config_error("tolerance must not be negative"));
    }
    let cfc = match cfc {
        None => None,
        Some(o) => rttf_sim::parse_cfc(&o.str()?.to_string()).map_err(config_error)?,
    };
    let rules = ClassRules {
        no_fire_below_mps: no_fire_below,
        must_fire_above_mps: must_fire_above,
    };
    rules.validate().map_err(config_error)?;
    Ok(ScoreOptions {
        clearance_m: clearance,
        inflation_s: inflation,
        cfc,
        tolerance_s: tolerance,
        rules,
        perturbations,
        occupant,
    })
}

/// The matrix read and its events loaded (in parallel, without the GIL);
/// a matrix or event file that cannot be read is an `InputError`.
fn events_of(
    py: Python<'_>,
    matrix: &std::path::Path,
    options: &ScoreOptions,
) -> PyResult<(Vec<Event>, bool)> {
    let loaded = py.detach(|| {
        let m = read_matrix(matrix).map_err(|e| (e.to_string(), Some(e.line)))?;
        let has_fire = m.has_fire_column;
        let events = load_events(&m, options).map_err(|e| {
            let line = e
                .downcast_ref::<rttf_sim::scorecard::MatrixError>()
                .map(|m| m.line);
            (format!("{e:#}"), line)
        })?;
        Ok::<_, (String, Option<u64>)>((events, has_fire))
    });
    loaded.map_err(|(message, line)| {
        match input_error_value(py, &message, &matrix.display().to_string(), line) {
            Ok(v) => PyErr::from_value(v.into_bound(py)),
            Err(e) => e,
        }
    })
}

/// A judged matrix: what `rttf-sim score` prints (`json`, the lines of
/// `--format json`) and what its `--html` page shows (`html`), made by the
/// same library functions. The Python class `rttf.Scorecard` wraps it.
#[pyclass(frozen, module = "rttf._rttf")]
pub struct NativeScorecard {
    matrix: PathBuf,
    scores: Vec<EventScore>,
    summary: Summary,
    options: ScoreOptions,
    calibration: Option<Calibration>,
    json: String,
}

impl NativeScorecard {
    fn new(
        matrix: PathBuf,
        scores: Vec<EventScore>,
        summary: Summary,
        options: ScoreOptions,
        calibration: Option<Calibration>,
    ) -> Self {
        let json = report::json(&scores, &summary);
        Self {
            matrix,
            scores,
            summary,
            options,
            calibration,
            json,
        }
    }
}

#[pymethods]
impl NativeScorecard {
    /// The lines `rttf-sim score --format json` prints.
    #[getter]
    fn json(&self) -> &str {
        &self.json
    }

    /// The scorecard's page, as `rttf-sim score --html` (or `calibrate
    /// --html`, with the search) writes it; `command` is the line its head
    /// names. The event panels read each event's file again.
    fn html(&self, py: Python<'_>, command: &str) -> String {
        py.detach(|| {
            rttf_sim::review::scorecard::page(&rttf_sim::review::scorecard::Scorecard {
                matrix: &self.matrix,
                scores: &self.scores,
                summary: &self.summary,
                options: &self.options,
                calibration: self.calibration.as_ref(),
                command,
            })
        })
    }
}

/// Scores a matrix (see `rttf.score`).
#[pyfunction]
#[pyo3(signature = (matrix, algorithm, perturb, no_fire_below, must_fire_above, clearance, inflation, cfc, tolerance, occupant))]
pub fn score_matrix(
    py: Python<'_>,
    matrix: PathBuf,
    algorithm: Option<&Bound<'_, PyAny>>,
    perturb: Vec<String>,
    no_fire_below: Option<f64>,
    must_fire_above: Option<f64>,
    clearance: f64,
    inflation: f64,
    cfc: Option<&Bound<'_, PyAny>>,
    tolerance: f64,
    occupant: &str,
) -> PyResult<NativeScorecard> {
    let options = score_options(
        perturb,
        no_fire_below,
        must_fire_above,
        clearance,
        inflation,
        cfc,
        tolerance,
        occupant,
    )?;
    // A string is a built-in's specification; any other object a Python
    // algorithm; None the matrix's fire_s column.
    let builtin = match algorithm {
        Some(a) if a.is_instance_of::<pyo3::types::PyString>() => {
            let spec: String = a.extract()?;
            Some(
                parse_algorithm(&spec)
                    .map_err(|e| config_error(format!("algorithm {spec:?}: {e}")))?,
            )
        }
        _ => None,
    };
    if let Some(a) = algorithm
        && builtin.is_none()
        && !(a.hasattr("reset")? && a.hasattr("decide")?)
    {
        return Err(config_error(
            "algorithm: a built-in's specification (\"window:window=10ms,threshold=1.2m/s\"), \
             or an object with reset() and decide(inp)",
        ));
    }
    let (events, has_fire) = events_of(py, &matrix, &options)?;
    let (scores, source) = match (builtin, algorithm) {
        (Some(a), _) => {
            let source = FireSource::Builtin(Box::new(a));
            let scores = py
                .detach(|| score(&events, &source, &options))
                .map_err(|e| config_error(format!("{e:#}")))?;
            (scores, source.describe())
        }
        (None, Some(obj)) => {
            let refs: Vec<&Event> = events.iter().collect();
            let mut sensor = Sensor::new(PyAlgorithm {
                obj: obj.clone(),
                error: None,
            });
            // The misuse margins as `score` finds them for a plug-in run
            // on one thread (the same function).
            let margins = margins_sequential(&refs, &mut sensor, &options.perturbations);
            let fires = fire_times_sequential(&refs, &mut sensor, &options.perturbations);
            if let Some(e) = sensor.into_inner().error {
                return Err(e);
            }
            let mut scores =
                score_events(&refs, &fires, &options.perturbations, options.tolerance_s);
            for (s, m) in scores.iter_mut().zip(margins) {
                s.misuse_margin = m;
            }
            let name = obj.get_type().qualname()?.to_string();
            (scores, format!("Python algorithm {name}"))
        }
        (None, None) => {
            if !has_fire {
                return Err(config_error(format!(
                    "{}: no fire times: the matrix has no fire_s column, and no algorithm was given",
                    matrix.display()
                )));
            }
            let scores = score(&events, &FireSource::Column, &options)
                .map_err(|e| config_error(format!("{e:#}")))?;
            (scores, FireSource::Column.describe())
        }
    };
    let summary = Summary::of(&scores, &source);
    Ok(NativeScorecard::new(matrix, scores, summary, options, None))
}

/// Calibrates a built-in's thresholds over a matrix; returns the chosen
/// specification, its kind's name, its parameters, the settings searched,
/// the runs and its scorecard (whose page shows the search). See
/// `rttf.calibrate`.
#[pyfunction]
#[pyo3(signature = (matrix, algorithm, perturb, no_fire_below, must_fire_above, clearance, inflation, cfc, tolerance, occupant))]
pub fn calibrate_matrix<'py>(
    py: Python<'py>,
    matrix: PathBuf,
    algorithm: &str,
    perturb: Vec<String>,
    no_fire_below: Option<f64>,
    must_fire_above: Option<f64>,
    clearance: f64,
    inflation: f64,
    cfc: Option<&Bound<'_, PyAny>>,
    tolerance: f64,
    occupant: &str,
) -> PyResult<Bound<'py, PyTuple>> {
    let options = score_options(
        perturb,
        no_fire_below,
        must_fire_above,
        clearance,
        inflation,
        cfc,
        tolerance,
        occupant,
    )?;
    let base = parse_algorithm(algorithm)
        .map_err(|e| config_error(format!("algorithm {algorithm:?}: {e}")))?;
    let (events, _) = events_of(py, &matrix, &options)?;
    let c = py.detach(|| rttf_sim::scorecard::calibrate::calibrate(&events, &base, &options));
    let spec = rttf_sim::scorecard::spec_text(&c.algorithm);
    let summary = Summary::of(&c.scores, &format!("{spec} (calibrated)"));
    let params: Vec<(&str, f32)> = c
        .algorithm
        .kind()
        .params()
        .iter()
        .map(|p| (p.name, c.algorithm.get(p.name).unwrap_or(p.default)))
        .collect();
    let (settings, runs, name) = (c.settings, c.runs, c.algorithm.kind().name());
    let card = NativeScorecard::new(matrix, c.scores.clone(), summary, options, Some(c));
    PyTuple::new(
        py,
        [
            spec.into_pyobject(py)?.into_any(),
            name.into_pyobject(py)?.into_any(),
            params.into_pyobject(py)?.into_any(),
            settings.into_pyobject(py)?.into_any(),
            runs.into_pyobject(py)?.into_any(),
            Py::new(py, card)?.into_bound(py).into_any(),
        ],
    )
}
