//! `rttf.report` and `Scorecard.to_html`: the HTML review report, written
//! by the library functions `rttf-sim report` and `score`/`calibrate
//! --html` call (`rttf_sim::review::test::{Outcome, page}`,
//! `rttf_sim::review::scorecard::page`). Only the page's "Command:" line
//! differs: it names the Python call.

use std::path::PathBuf;
use std::sync::Arc;

use pyo3::prelude::*;

use rttf_sim::RecordedPulse;
use rttf_sim::input::ReadOptions;
use rttf_sim::review::test::{Outcome, page};

use crate::evaluation::NativePlan;
use crate::pulse::Pulse;

/// One item of a report: a file (each of its vehicles with
/// `vehicle="all"`), or a pulse already read or built.
enum Item {
    File(PathBuf),
    Pulse(Arc<RecordedPulse>, Option<Arc<(PathBuf, ReadOptions)>>),
}

/// The test report over `items` (paths and `Pulse`s, in order): its HTML
/// and, per item that could not be evaluated, its file and error (each is
/// also a section of the page, as in `rttf-sim report`). See `rttf.report`.
#[pyfunction]
#[pyo3(signature = (items, command, plan))]
pub fn report_page(
    py: Python<'_>,
    items: Vec<Bound<'_, PyAny>>,
    command: &str,
    plan: &NativePlan,
) -> PyResult<(String, Vec<(String, String)>)> {
    let plan = &plan.plan;
    let mut list = Vec::with_capacity(items.len());
    for item in &items {
        if let Ok(p) = item.cast::<Pulse>() {
            let p = p.get();
            list.push(Item::Pulse(Arc::clone(&p.inner), p.origin.clone()));
        } else {
            list.push(Item::File(item.extract::<PathBuf>().map_err(|_| {
                pyo3::exceptions::PyTypeError::new_err(format!(
                    "report: a path or an rttf.Pulse, not {}",
                    item.get_type()
                        .name()
                        .map_or_else(|_| "?".into(), |n| n.to_string())
                ))
            })?));
        }
    }
    Ok(py.detach(|| {
        let mut outcomes = Vec::new();
        for item in list {
            match item {
                Item::File(file) => match plan.read_options_for(&file) {
                    Ok(reads) => outcomes.extend(
                        reads
                            .into_iter()
                            .map(|read| Outcome::of_file(&file, Ok(read), &plan.options)),
                    ),
                    Err(e) => outcomes.push(Outcome::of_file(&file, Err(e), &plan.options)),
                },
                Item::Pulse(pulse, origin) => outcomes.push(Outcome::of_pulse(
                    RecordedPulse::clone(&pulse),
                    origin.as_deref().map(|(path, read)| (path.as_path(), read)),
                    &plan.options,
                )),
            }
        }
        let failed = outcomes
            .iter()
            .filter_map(|o| match o {
                Outcome::Failed { file, error } => Some((file.clone(), error.clone())),
                Outcome::Evaluated { .. } => None,
            })
            .collect();
        (page(&outcomes, &plan.options, command), failed)
    }))
}
