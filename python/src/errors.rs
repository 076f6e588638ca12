//! The boundary: work run with the GIL released and panics caught, and every failure
//! turned into a Python exception (the classes live in `ferrolink/_errors.py`, so that
//! they carry their fields as plain attributes).

use std::panic::{catch_unwind, AssertUnwindSafe};

use ferrolink_tools::api::Error;
use pyo3::call::PyCallArgs;
use pyo3::exceptions::{PyFileNotFoundError, PyValueError};
use pyo3::prelude::*;

/// Runs `work` without the GIL; its error, or a panic, as a Python exception.
pub fn guarded<T, F>(py: Python<'_>, work: F) -> PyResult<T>
where
    T: Send,
    F: FnOnce() -> Result<T, Error> + Send,
{
    match py.detach(|| catch_unwind(AssertUnwindSafe(work))) {
        Ok(Ok(v)) => Ok(v),
        Ok(Err(e)) => Err(to_python(py, e)),
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            Err(raise(
                py,
                "InternalError",
                (format!(
                    "internal error (a bug in ferrolink, please report it): {what}"
                ),),
            ))
        }
    }
}

/// An instance of `ferrolink._errors.NAME(*args)`, as the error to raise.
fn raise<'py, A>(py: Python<'py>, name: &str, args: A) -> PyErr
where
    A: PyCallArgs<'py>,
{
    let made = py
        .import("ferrolink._errors")
        .and_then(|m| m.getattr(name))
        .and_then(|cls| cls.call1(args));
    match made {
        Ok(exc) => PyErr::from_value(exc),
        Err(e) => e,
    }
}

fn to_python(py: Python<'_>, e: Error) -> PyErr {
    match e {
        Error::Diagram(d) => {
            let first = &d.errors[0];
            let all: Vec<(String, usize, usize, String)> = d
                .errors
                .iter()
                .map(|l| (l.file.clone(), l.line, l.column, l.message.clone()))
                .collect();
            raise(
                py,
                "DiagramError",
                (
                    d.rendered.clone(),
                    first.file.clone(),
                    first.line,
                    first.column,
                    all,
                ),
            )
        }
        Error::NotFound(m) => PyFileNotFoundError::new_err(m),
        Error::Log(m) => raise(py, "LogError", (m,)),
        Error::Usage(m) => PyValueError::new_err(m),
    }
}
