//! Errors as Python exceptions: every failure of the libraries becomes a `bekker.InputError`
//! or a `bekker.FileError`, with the message the `bdtm` command prints for it.
//!
//! The exception classes are written in Python (`python/bekker/_errors.py`), where they have
//! their docstrings and their `field` attribute; this module raises them by name. The
//! package imports `bekker._errors` before this module, so the lookup finds it loaded.

use pyo3::prelude::*;

/// Why a call failed, before it is raised (the work runs without the GIL, so the exception
/// is made afterwards).
#[derive(Debug, Clone, PartialEq)]
pub enum Failure {
    /// Bad input: raised as `bekker.InputError(message, field)`.
    Input {
        /// What is wrong, as `bdtm` says it (after its `bdtm: error: FILE: `).
        message: String,
        /// The field or option it is about (`vehicle[0].width`, `samples`).
        field: String,
    },
    /// A file that cannot be read: raised as `bekker.FileError(message)`.
    File(String),
}

impl Failure {
    /// Bad input about `field`.
    pub fn input(message: impl Into<String>, field: impl Into<String>) -> Failure {
        Failure::Input {
            message: message.into(),
            field: field.into(),
        }
    }

    /// The Python exception of this failure.
    pub fn into_py_err(self, py: Python<'_>) -> PyErr {
        let errors = match py.import("bekker._errors") {
            Ok(module) => module,
            // Where the package's classes cannot be had (the module imported on its own),
            // the error that says so is raised instead: never a panic.
            Err(error) => return error,
        };
        let raised = match self {
            Failure::Input { message, field } => errors
                .getattr("InputError")
                .and_then(|class| class.call1((message, field))),
            Failure::File(message) => errors
                .getattr("FileError")
                .and_then(|class| class.call1((message,))),
        };
        match raised {
            Ok(exception) => PyErr::from_value(exception),
            Err(error) => error,
        }
    }
}

/// A result whose failure is raised as the package's exception.
pub type Result<T> = std::result::Result<T, Failure>;

/// Raises `result`'s failure, if any, in Python.
pub fn raise<T>(py: Python<'_>, result: Result<T>) -> PyResult<T> {
    result.map_err(|failure| failure.into_py_err(py))
}

/// `value` as the pretty-printed JSON `bdtm … --format json` prints (with its final line
/// break): the command's own serializer, so that Python's `json.loads` of it is the
/// command's output number for number.
pub fn json_text(value: &impl serde::Serialize) -> Result<String> {
    let mut text = serde_json::to_string_pretty(value)
        .map_err(|e| Failure::input(format!("cannot write JSON: {e}"), "(output)"))?;
    text.push('\n');
    Ok(text)
}
