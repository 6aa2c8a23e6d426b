//! `rttf.identify_occupant`: a test's dummy identified as the core's
//! restrained occupant by `rttf_sim::occupant::identify`, the function
//! `rttf-sim occupant` calls; its dictionary is the JSON line `rttf-sim
//! occupant FILE --format json` prints (the same report, serialized by the
//! same serde derive). Also the names of the belted occupant's keys of an
//! evaluation, which are absent from the JSON when unbelted.

use std::path::PathBuf;

use pyo3::prelude::*;

use rttf_sim::evaluate::BeltedClearance;
use rttf_sim::input::dummy_rule::{Seat, Segment};
use rttf_sim::occupant::{IdentifyError, IdentifyOptions, identify};

use crate::errors::{Failure, config_error};
use crate::evaluation::{check_criterion, check_v0};

/// Identifies the restraint of the dummy in `path` (see
/// `rttf.identify_occupant`); returns the report's JSON line.
#[pyfunction]
#[pyo3(signature = (path, seat, segment, until, fit_damping, clearances, inflation, v0))]
pub fn identify_occupant(
    py: Python<'_>,
    path: PathBuf,
    seat: &str,
    segment: &str,
    until: Option<f64>,
    fit_damping: bool,
    clearances: Vec<f64>,
    inflation: f64,
    v0: Option<f64>,
) -> PyResult<String> {
    let seat = seat
        .parse::<Seat>()
        .map_err(|e| config_error(format!("seat: {e}")))?;
    let segment = segment
        .parse::<Segment>()
        .map_err(|e| config_error(format!("segment: {e}")))?;
    check_criterion(&clearances, inflation)?;
    check_v0(v0)?;
    let options = IdentifyOptions {
        seat,
        segment,
        until_s: until,
        fit_damping,
        clearances_m: clearances,
        inflation_s: inflation,
        v0_mps: v0,
    };
    let report = py
        .detach(|| identify(&path, &options).map(|id| id.report))
        .map_err(|e| failure(&path, e).to_err(py))?;
    serde_json::to_string(&report)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))
}

/// An identification that failed, as an `InputError` with the CLI's
/// message (a reader's error keeps its line).
fn failure(path: &std::path::Path, e: IdentifyError) -> Failure {
    match e {
        IdentifyError::Input(e) => Failure::from(e),
        other => Failure {
            message: other.to_string(),
            path: path.display().to_string(),
            line: None,
            config: false,
        },
    }
}

/// The keys of an evaluation's clearance that only a belted occupant has
/// (`rttf_belted_s`, ...): those `BeltedClearance` serializes, read from
/// its serialization so that they are never listed twice.
pub fn belted_clearance_keys() -> Vec<String> {
    let none = BeltedClearance {
        t_belted_s: None,
        rttf_belted_s: None,
        rttf_belted_known_step: None,
        margin_belted_s: None,
        contact_velocity_mps: None,
    };
    match serde_json::to_value(none) {
        Ok(serde_json::Value::Object(m)) => m.keys().cloned().collect(),
        _ => Vec::new(),
    }
}
