//! Errors across the FFI: every failure of the library becomes an
//! `aag.AagError` (a failure of the program) or an `aag.AagValueError`
//! (bad input: a `ValueError` too), with the field or file it names.
//! The exception classes are defined in Python (`aag/errors.py`) so that
//! `AagValueError` can subclass both `AagError` and `ValueError`.

use pyo3::prelude::*;

/// A failure, before it is turned into a Python exception (which needs the
/// interpreter; work done without the GIL returns these).
#[derive(Debug)]
pub struct Failure {
    /// True for bad input (→ `AagValueError`), false for a program failure
    /// (→ `AagError`).
    pub bad_input: bool,
    /// The field, parameter or file the message names, when there is one.
    pub field: Option<String>,
    /// The whole message.
    pub message: String,
}

impl Failure {
    /// Bad input at `field`.
    pub fn bad(field: impl Into<String>, reason: impl std::fmt::Display) -> Self {
        let field = field.into();
        Failure {
            bad_input: true,
            message: format!("{field}: {reason}"),
            field: Some(field),
        }
    }

    /// Turns the failure into the Python exception.
    pub fn into_pyerr(self, py: Python<'_>) -> PyErr {
        let name = if self.bad_input {
            "AagValueError"
        } else {
            "AagError"
        };
        let made = py
            .import("aag.errors")
            .and_then(|m| m.getattr(name))
            .and_then(|cls| cls.call1((self.message.clone(), self.field.clone())));
        match made {
            Ok(exc) => PyErr::from_value(exc),
            Err(e) => e,
        }
    }
}

impl From<aag::Error> for Failure {
    fn from(e: aag::Error) -> Self {
        let field = match &e {
            aag::Error::Labels { path, source } => {
                Some(format!("{}: {}", path.display(), source.field))
            }
            aag::Error::InvalidData(l) => Some(l.field.clone()),
            aag::Error::BadFile { path, .. } | aag::Error::Io { path, .. } => {
                Some(path.display().to_string())
            }
            aag::Error::Config { name, .. } => Some((*name).to_string()),
            aag::Error::Render { what, .. } => Some(what.clone()),
        };
        Failure {
            bad_input: e.is_bad_input(),
            field,
            message: e.to_string(),
        }
    }
}

impl From<aag::LabelsError> for Failure {
    fn from(e: aag::LabelsError) -> Self {
        Failure::bad(e.field, e.reason)
    }
}

/// Lifts a result of work into a Python result.
pub fn lift<T>(py: Python<'_>, r: Result<T, Failure>) -> PyResult<T> {
    r.map_err(|f| f.into_pyerr(py))
}

/// The result type of the binding's own checks.
pub type Checked<T> = Result<T, Failure>;
