//! The package's exceptions, and how the library's errors become them.
//!
//! * `rttf.InputError` (an `Exception`): a file that cannot be read or
//!   evaluated. Its message is the CLI's (`file:line: what`), with `.path`
//!   and `.line` (`None` where it does not apply).
//! * `rttf.ConfigError` (a `ValueError`): an option out of range or not
//!   understood.

use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;

use rttf_sim::InputError as ReaderError;
use rttf_sim::evaluate::EvalError;

create_exception!(
    rttf,
    InputError,
    PyException,
    "A file that cannot be read or evaluated.\n\nThe message is the one `rttf-sim` prints \
     (`file:line: what was wrong`); `.path` is the file (str) and `.line` the 1-based line \
     (None where it does not apply)."
);
create_exception!(
    rttf,
    ConfigError,
    PyValueError,
    "An option out of range or not understood (a clearance, the inflation time, a CFC class, \
     an algorithm specification, ...)."
);

/// An `InputError` instance with its message, path and line.
pub fn input_error_value(
    py: Python<'_>,
    message: &str,
    path: &str,
    line: Option<u64>,
) -> PyResult<Py<PyAny>> {
    let value = InputError::new_err(message.to_string()).into_value(py);
    let bound = value.bind(py);
    bound.setattr("path", path)?;
    bound.setattr("line", line)?;
    Ok(value.into_any())
}

/// A failed read or evaluation, as plain data that can cross threads and
/// become an `InputError` (or a `ConfigError`) once the GIL is held again.
#[derive(Debug, Clone)]
pub struct Failure {
    /// The message, as the CLI prints it.
    pub message: String,
    /// The file.
    pub path: String,
    /// The line, where there is one.
    pub line: Option<u64>,
    /// Bad options rather than a bad file.
    pub config: bool,
}

impl Failure {
    /// The exception instance.
    pub fn to_value(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        if self.config {
            Ok(ConfigError::new_err(self.message.clone())
                .into_value(py)
                .into_any())
        } else {
            input_error_value(py, &self.message, &self.path, self.line)
        }
    }

    /// The exception, to raise.
    pub fn to_err(&self, py: Python<'_>) -> PyErr {
        match self.to_value(py) {
            Ok(v) => PyErr::from_value(v.into_bound(py)),
            Err(e) => e,
        }
    }
}

impl From<ReaderError> for Failure {
    fn from(e: ReaderError) -> Self {
        Self {
            message: e.to_string(),
            path: e.path.display().to_string(),
            line: e.line,
            config: false,
        }
    }
}

impl From<EvalError> for Failure {
    fn from(e: EvalError) -> Self {
        let message = e.to_string();
        match e {
            // The options cannot configure the core for this record (its
            // sample rate, for one): the file's error, like a bad file.
            EvalError::Config { file, .. } | EvalError::NoTimeZero { file, .. } => Self {
                message,
                path: file,
                line: None,
                config: false,
            },
        }
    }
}

/// A `ConfigError` with `message`.
pub fn config_error(message: impl Into<String>) -> PyErr {
    ConfigError::new_err(message.into())
}
