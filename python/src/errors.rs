//! clamp's errors as Python exceptions: bad input is [`InputError`] (a `ValueError`),
//! a numerical failure [`NumericalError`] (a `RuntimeError`), a file that could not be
//! written an `OSError`; the message is the one the command line prints after
//! `clamp: error: `.

use clamp::api::{Error, InputKind, Location};
use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    clamp,
    InputError,
    PyValueError,
    "Bad input (a file, an array, a plugin word): the message names where and what was \
     expected, as the command line's."
);
pyo3::create_exception!(
    clamp,
    NumericalError,
    PyRuntimeError,
    "A numerical failure that is not the input's fault (a factorisation that failed, ...)."
);

/// The Python exception of a clamp error.
pub fn to_py(e: Error) -> PyErr {
    let message = e.to_string();
    match e {
        Error::Input(_) => InputError::new_err(message),
        Error::Numerical(_) => NumericalError::new_err(message),
        Error::Io { .. } => PyOSError::new_err(message),
        _ => PyRuntimeError::new_err(message),
    }
}

/// `Result` of clamp into `PyResult`.
pub trait IntoPy<T> {
    /// The value, or the Python exception of the error.
    fn py(self) -> PyResult<T>;
}

impl<T> IntoPy<T> for clamp::api::Result<T> {
    fn py(self) -> PyResult<T> {
        self.map_err(to_py)
    }
}

/// A bad-input exception of the argument `arg` (the origin), of `kind`.
pub fn input(arg: &str, kind: InputKind, message: impl Into<String>) -> PyErr {
    to_py(Error::input(arg, Location::Whole, kind, message))
}
