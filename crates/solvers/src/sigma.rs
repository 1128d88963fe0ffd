//! The range of a standard deviation σ that the factors can whiten with: every whitened
//! residual is `h / σ` and its cost `½ (h/σ)²`, so `σ²` must be a normal, finite number.
//! `σ = 1e-300` used to pass as "> 0", square to 0 and leave the solver a matrix that
//! does not factor ("does the graph hold the prior's factors?"). Every noise-taking
//! event (`start`, `goal`, `via-point`, `collision-hinge`) and the arm's joint-limit
//! hinge check their σ here, naming the parameter.

/// Smallest σ whose square is a normal number: `√f64::MIN_POSITIVE ≈ 1.49e-154`.
pub const MIN_SIGMA: f64 = clamp_api::linalg::MIN_SQUARABLE;

/// Largest σ (or length) whose square is finite: `√f64::MAX ≈ 1.34e154`.
pub const MAX_SIGMA: f64 = clamp_api::linalg::MAX_SQUARABLE;

/// What is wrong with `sigma` as a standard deviation, or `None` when it is a finite
/// number in [`MIN_SIGMA`] ..= [`MAX_SIGMA`].
pub fn sigma_problem(sigma: f64) -> Option<String> {
    if (MIN_SIGMA..=MAX_SIGMA).contains(&sigma) {
        return None;
    }
    let why = if sigma.is_nan() || sigma <= 0.0 {
        "expected a standard deviation > 0".to_string()
    } else if sigma < MIN_SIGMA {
        format!(
            "its square underflows to 0; expected a standard deviation of at least {MIN_SIGMA:.3e}"
        )
    } else {
        format!("its square overflows; expected a standard deviation of at most {MAX_SIGMA:.3e}")
    };
    Some(format!("found {sigma:e}: {why}"))
}

/// What is wrong with the `values` of an event (positions, a margin) measured with
/// standard deviation `sigma`, or `None`: every `(v/σ)²` must be finite, or the cost of
/// the event overflows before the solver starts.
pub fn scaled_problem(values: &[f64], sigma: f64) -> Option<String> {
    let (k, v) = values
        .iter()
        .enumerate()
        .find(|(_, v)| !(0.0..=MAX_SIGMA).contains(&(*v / sigma).abs()))?;
    Some(format!(
        "value {k} is {v:e}, which squares to an infinite cost with sigma = {sigma:e}; \
         expected |value / sigma| ≤ {MAX_SIGMA:.3e}"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn squares_must_be_normal_and_finite() {
        for ok in [MIN_SIGMA, 1e-3, 1.0, MAX_SIGMA] {
            assert_eq!(sigma_problem(ok), None, "{ok}");
        }
        for (bad, word) in [
            (1e-300, "underflows"),
            (1e-160, "underflows"),
            (1e200, "overflows"),
            (0.0, "> 0"),
            (-1.0, "> 0"),
            (f64::NAN, "> 0"),
            (f64::INFINITY, "overflows"),
        ] {
            let m = sigma_problem(bad).unwrap();
            assert!(m.contains(word), "{bad}: {m}");
        }
        assert_eq!(scaled_problem(&[1.0, -2.0], 1e-3), None);
        assert!(scaled_problem(&[1.0, 1e200], 1e-3)
            .unwrap()
            .contains("value 1"));
    }
}
