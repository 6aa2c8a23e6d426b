//! `rttf.Pulse` and `rttf.read`: one acceleration channel of a crash test,
//! read by the library's readers (`rttf_sim::evaluate::load`, the function
//! `rttf-sim evaluate` reads with) or built from arrays with the readers'
//! rules for a time axis (`RecordedPulse::from_time_series`).

use std::path::PathBuf;
use std::sync::Arc;

use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use rttf_sim::input::ReadOptions;
use rttf_sim::{RecordedPulse, RecordedUnit};

use crate::errors::{Failure, config_error};

/// One acceleration channel of a crash test, in SI units and SAE J211-1 signs
/// (vehicle x forward: a frontal deceleration is negative).
///
/// Made by `rttf.read(path)` or `rttf.Pulse.from_arrays(t, accel)`; read-only.
/// `t` (s from the test's time zero, pre-trigger samples negative) and
/// `accel_mps2` (m/s^2) are float64 numpy arrays, a new copy on each access.
#[pyclass(frozen, module = "rttf")]
pub struct Pulse {
    pub(crate) inner: Arc<RecordedPulse>,
    /// Where `rttf.read` read it (the path and the reader options), so that
    /// an evaluation can compare the test's redundant channel as the CLI
    /// does; None for a pulse made from arrays or a model.
    pub(crate) origin: Option<Arc<(PathBuf, ReadOptions)>>,
}

/// Reader options as the CLI takes them: vehicle 1 is the default vehicle.
pub(crate) fn read_options(
    channel: Option<String>,
    vehicle: u32,
    keep_padding: bool,
) -> PyResult<ReadOptions> {
    if vehicle == 0 {
        return Err(config_error("vehicle: numbered from 1, not 0"));
    }
    Ok(ReadOptions {
        channel,
        vehicle: (vehicle != 1).then_some(vehicle),
        keep_padding,
    })
}

/// A 1-D float64 array of `obj` (any real numeric array or sequence), or a
/// `ValueError` naming the argument, its shape or its dtype.
pub(crate) fn float_array(
    py: Python<'_>,
    name: &str,
    obj: &Bound<'_, PyAny>,
) -> PyResult<Vec<f64>> {
    if let Ok(a) = obj.extract::<PyReadonlyArray1<'_, f64>>() {
        if let Ok(s) = a.as_slice() {
            return Ok(s.to_vec());
        }
        return Ok(a.as_array().to_vec());
    }
    let np = py.import("numpy")?;
    let arr = np.call_method1("asarray", (obj,))?;
    let ndim: usize = arr.getattr("ndim")?.extract()?;
    if ndim != 1 {
        let shape = arr.getattr("shape")?.str()?.to_string();
        return Err(PyValueError::new_err(format!(
            "{name}: a 1-D array is needed, not one of shape {shape}"
        )));
    }
    let dtype = arr.getattr("dtype")?;
    let kind: String = dtype.getattr("kind")?.extract()?;
    if !matches!(kind.as_str(), "f" | "i" | "u") {
        return Err(PyValueError::new_err(format!(
            "{name}: dtype {} is not a real number type (float or integer)",
            dtype.str()?
        )));
    }
    let arr = arr.call_method1("astype", ("float64",))?;
    let a: PyReadonlyArray1<'_, f64> = arr.extract()?;
    Ok(a.as_array().to_vec())
}

/// `f` of the values of `obj` as `float_array` reads them: a contiguous
/// float64 array is read where it lies (no copy), anything else converted.
pub(crate) fn with_float_slice<R>(
    py: Python<'_>,
    name: &str,
    obj: &Bound<'_, PyAny>,
    f: impl FnOnce(&[f64]) -> R,
) -> PyResult<R> {
    if let Ok(a) = obj.extract::<PyReadonlyArray1<'_, f64>>()
        && let Ok(s) = a.as_slice()
    {
        return Ok(f(s));
    }
    Ok(f(&float_array(py, name, obj)?))
}

#[pymethods]
impl Pulse {
    /// A pulse from a time axis and its accelerations.
    ///
    /// t: times, s (finite, strictly increasing, each step within 1 % of the
    ///    median step, as the file readers require).
    /// accel: accelerations in `unit` ("g" or "m/s^2"), with `sign` "j211"
    ///    (SAE J211: a frontal deceleration is negative) or "decel_positive"
    ///    (negated to SAE J211).
    /// v0: impact speed, m/s, if known.
    /// channel, file: names the reports use.
    ///
    /// Raises ValueError naming the index of the first bad sample (NaN time,
    /// time not increasing, non-uniform step, non-finite acceleration), or
    /// the argument of the wrong dtype, shape or length; ConfigError for an
    /// unknown unit or sign.
    #[staticmethod]
    #[pyo3(signature = (t, accel, *, unit = "g", sign = "j211", v0 = None, channel = None, file = "<arrays>"))]
    fn from_arrays(
        py: Python<'_>,
        t: &Bound<'_, PyAny>,
        accel: &Bound<'_, PyAny>,
        unit: &str,
        sign: &str,
        v0: Option<f64>,
        channel: Option<String>,
        file: &str,
    ) -> PyResult<Self> {
        let recorded_unit = match unit {
            "g" => RecordedUnit::G,
            "m/s^2" | "m/s2" | "mps2" => RecordedUnit::MetrePerSecondSquared,
            other => {
                return Err(config_error(format!(
                    "unit {other:?}: one of \"g\", \"m/s^2\""
                )));
            }
        };
        let sign_factor = match sign {
            "j211" => 1.0,
            "decel_positive" => -1.0,
            other => {
                return Err(config_error(format!(
                    "sign {other:?}: one of \"j211\", \"decel_positive\""
                )));
            }
        };
        if let Some(v) = v0
            && !(v.is_finite() && v > 0.0)
        {
            return Err(config_error(format!(
                "v0 {v}: a finite, positive speed, m/s"
            )));
        }
        // The CSV reader's scaling: one factor, sign times unit.
        let scale = sign_factor * recorded_unit.to_si();
        let channel = channel.unwrap_or_else(|| format!("accel_{}", recorded_unit.name()));
        let mut pulse = with_float_slice(py, "t", t, |times| {
            let samples: Vec<f64> = with_float_slice(py, "accel", accel, |a| {
                a.iter().map(|a| a * scale).collect()
            })?;
            RecordedPulse::from_time_series(file, channel, times, samples, recorded_unit)
                .map_err(|e| PyValueError::new_err(e.to_string()))
        })??;
        pulse.v0_mps = v0;
        Ok(Self {
            inner: Arc::new(pulse),
            origin: None,
        })
    }

    /// Sample times, s from the test's time zero (float64 array): the
    /// uniform axis `t0 + i T` the evaluation integrates on (for a pulse
    /// from arrays, `t0` is the first time given and `T` the mean step).
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let p = &self.inner;
        let t: Vec<f64> = (0..p.len()).map(|i| p.time_of(i)).collect();
        PyArray1::from_vec(py, t)
    }

    /// Accelerations, m/s^2, SAE J211 sign (float64 array).
    #[getter]
    fn accel_mps2<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.samples_mps2)
    }

    /// Impact speed from the file, m/s; None when unknown.
    #[getter]
    fn v0_mps(&self) -> Option<f64> {
        self.inner.v0_mps
    }

    /// Sample rate, Hz.
    #[getter]
    fn sample_rate_hz(&self) -> f64 {
        self.inner.sample_rate_hz()
    }

    /// Sample period, s.
    #[getter]
    fn sample_period_s(&self) -> f64 {
        self.inner.sample_period_s
    }

    /// Channel name or code (CSV column, ISO-MME channel code, EV5 curve).
    #[getter]
    fn channel(&self) -> &str {
        &self.inner.channel
    }

    /// What the file says the channel is; None where it says nothing more.
    #[getter]
    fn channel_description(&self) -> Option<&str> {
        Some(self.inner.channel_description.as_str()).filter(|d| !d.is_empty())
    }

    /// Where the vehicle-pulse rule found the channel (`vehicle-cg`,
    /// `rear-seat-crossmember`, `occupant-compartment`); None when it was
    /// asked for or is the file's only acceleration.
    #[getter]
    fn channel_place(&self) -> Option<String> {
        // As the evaluation's JSON names it.
        let place = serde_json::to_value(self.inner.channel_place?).ok()?;
        place.as_str().map(str::to_string)
    }

    /// The vehicle the channel is on, where the file says.
    #[getter]
    fn vehicle(&self) -> Option<u32> {
        self.inner.vehicle
    }

    /// The file, as given.
    #[getter]
    fn file(&self) -> String {
        self.inner.source.display().to_string()
    }

    /// Static (residual) crush, m, where the file states it.
    #[getter]
    fn static_crush_m(&self) -> Option<f64> {
        self.inner.static_crush_m
    }

    /// The unit of the samples in the file ("g" or "m/s^2").
    #[getter]
    fn recorded_unit(&self) -> &'static str {
        self.inner.recorded_unit.name()
    }

    /// What the reader assumed or changed that a user should know.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.inner.warnings.clone()
    }

    /// The file's metadata, key to value, in file order (the first of a
    /// repeated key).
    #[getter]
    fn meta<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in &self.inner.metadata {
            if !d.contains(k)? {
                d.set_item(k, v)?;
            }
        }
        Ok(d)
    }

    fn __len__(&self) -> usize {
        self.inner.len()
    }

    fn __repr__(&self) -> String {
        let p = &self.inner;
        format!(
            "Pulse(file={:?}, channel={:?}, samples={}, sample_rate_hz={}, t0={} s, v0_mps={:?})",
            p.source.display().to_string(),
            p.channel,
            p.len(),
            p.sample_rate_hz(),
            p.t0_s,
            p.v0_mps
        )
    }
}

/// Reads one acceleration channel of a crash test.
///
/// path: a CSV file, an ISO-MME test (its folder, `.mme` file or `.zip`), an
///     NHTSA EV5 test (its `.EV5` header, folder or `.zip`), or an NHTSA
///     per-curve TSV file (`vNNNNNtsv.CCC`): every format `rttf-sim` reads.
/// channel: which channel (CSV column, ISO-MME code pattern with `?`/`*`,
///     EV5 curve number or words); None for the vehicle pulse by the rule.
/// vehicle: which vehicle of a test with several (from 1).
/// keep_padding: keep NHTSA's trailing zero padding instead of cutting it.
///
/// Returns a Pulse (m/s^2, SAE J211). Raises InputError (with `.path`,
/// `.line`) with the message `rttf-sim` prints.
#[pyfunction]
#[pyo3(signature = (path, *, channel = None, vehicle = 1, keep_padding = false))]
pub fn read(
    py: Python<'_>,
    path: PathBuf,
    channel: Option<String>,
    vehicle: u32,
    keep_padding: bool,
) -> PyResult<Pulse> {
    let options = read_options(channel, vehicle, keep_padding)?;
    let pulse = py
        .detach(|| rttf_sim::evaluate::load(&path, &options))
        .map_err(|e| Failure::from(e).to_err(py))?;
    Ok(Pulse {
        inner: Arc::new(pulse),
        origin: Some(Arc::new((path, options))),
    })
}
