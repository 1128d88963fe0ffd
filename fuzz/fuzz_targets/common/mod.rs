//! Helpers shared by the fuzz targets (each target includes this file as a module).
#![allow(dead_code)]

use clamp_api::nalgebra::{DMatrix, DVector};
use clamp_api::GaussMarkovPrior;

/// The fuzz input as text, when it is UTF-8 (the readers take `&str`).
pub fn text(data: &[u8]) -> Option<&str> {
    std::str::from_utf8(data).ok()
}

/// Panic when any entry is NaN or infinite.
pub fn finite(what: &str, values: impl IntoIterator<Item = f64>) {
    for (k, v) in values.into_iter().enumerate() {
        assert!(v.is_finite(), "{what}[{k}] = {v} is not finite");
    }
}

/// Panic when any entry of a matrix is not finite.
pub fn finite_matrix(what: &str, m: &DMatrix<f64>) {
    finite(what, m.iter().copied());
}

/// Panic when any entry of a vector is not finite.
pub fn finite_vector(what: &str, v: &DVector<f64>) {
    finite(what, v.iter().copied());
}

/// Panic when any number of a prior is not finite.
pub fn finite_prior(prior: &GaussMarkovPrior) {
    finite("times", prior.times().iter().copied());
    finite_vector("initial mean", prior.initial_mean());
    finite_matrix("initial cov", prior.initial_cov());
    for (i, t) in prior.transitions().iter().enumerate() {
        finite_matrix(&format!("transitions[{i}].phi"), &t.phi);
        finite_vector(&format!("transitions[{i}].u"), &t.u);
        finite_matrix(&format!("transitions[{i}].q"), &t.q);
    }
}

/// Panic when a JSON value holds a number that is not finite (serde_json keeps only
/// finite numbers, so this checks the value came from finite data: no `null` where a
/// NaN was serialised is checked by the callers).
pub fn finite_json(v: &serde_json::Value, at: &str) {
    match v {
        serde_json::Value::Number(n) => {
            if let Some(f) = n.as_f64() {
                assert!(f.is_finite(), "{at} = {f}");
            }
        }
        serde_json::Value::Array(a) => {
            for (k, x) in a.iter().enumerate() {
                finite_json(x, &format!("{at}[{k}]"));
            }
        }
        serde_json::Value::Object(o) => {
            for (k, x) in o {
                finite_json(x, &format!("{at}.{k}"));
            }
        }
        _ => {}
    }
}
