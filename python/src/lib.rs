//! `rttf._rttf`: the extension module of the `rttf` Python package.
//!
//! A thin, typed binding over the library functions the `rttf-sim` CLI
//! calls: the readers, `evaluate`, the JSON report, the streaming core, the
//! models and the scorecard. The Python package `rttf/` re-exports it and
//! adds the pure-Python views (`Evaluation`, `Scorecard.to_pandas`).
//!
//! Panics: PyO3 turns a Rust panic into `pyo3_runtime.PanicException`, and
//! the crate's profiles unwind (see Cargo.toml), so a panic never aborts
//! the interpreter.

mod errors;
mod evaluation;
mod models;
mod occupant;
mod pulse;
mod review;
mod score;
mod stream;

use pyo3::prelude::*;

/// Panics: the package's test that a Rust panic reaches Python as
/// `pyo3_runtime.PanicException` and never aborts the interpreter (the
/// profiles unwind). Not part of the API.
#[pyfunction]
fn _panic_for_test() {
    panic!("a Rust panic, raised on purpose by the package's tests");
}

/// The extension module.
#[pymodule]
fn _rttf(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("InputError", py.get_type::<errors::InputError>())?;
    m.add("ConfigError", py.get_type::<errors::ConfigError>())?;
    m.add_class::<pulse::Pulse>()?;
    m.add_class::<evaluation::NativeEvaluation>()?;
    m.add_class::<evaluation::NativePlan>()?;
    m.add_class::<stream::Evaluator>()?;
    m.add_class::<score::PySensingInput>()?;
    m.add_class::<score::NativeScorecard>()?;
    m.add_function(wrap_pyfunction!(pulse::read, m)?)?;
    m.add_function(wrap_pyfunction!(evaluation::eval_plan, m)?)?;
    m.add_function(wrap_pyfunction!(evaluation::evaluate_pulse, m)?)?;
    m.add_function(wrap_pyfunction!(evaluation::batch, m)?)?;
    m.add_function(wrap_pyfunction!(score::score_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(score::calibrate_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(review::report_page, m)?)?;
    m.add_function(wrap_pyfunction!(occupant::identify_occupant, m)?)?;
    m.add_function(wrap_pyfunction!(models::synth, m)?)?;
    m.add_function(wrap_pyfunction!(models::v2v, m)?)?;
    m.add_function(wrap_pyfunction!(_panic_for_test, m)?)?;
    // The keys an evaluation has only with a belted occupant: absent from
    // its JSON when unbelted, read as None by the Python views.
    m.add("_BELTED_CLEARANCE_KEYS", occupant::belted_clearance_keys())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
