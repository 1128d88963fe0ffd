//! The `obstacle-hinge` weight (paper §V, eq. 9): `c = max(0, ε − d)`,
//! `w = exp(−c² / (2σ²))`.

use clamp_api::registry::{Builder, ParamDefault, ParamSpec, ParamType, Params, Plugin};
use clamp_api::{Error, InputKind, Location, Result, Weight, WeightContext, WeightFunction};

use crate::clearance::clearance;

/// Default danger radius `ε` (m), the paper's value for reaching.
pub const DEFAULT_EPSILON: f64 = 0.3;
/// Default width `σ` (m), the paper's `σ_obs` for reaching.
pub const DEFAULT_SIGMA: f64 = 0.01;

/// Importance weight from the clearance `d` of a state (paper eq. 9): states farther than
/// `ε` from every obstacle weigh 1; closer ones weigh `exp(−c²/(2σ²))` with the hinge
/// `c = max(0, ε − d)`, so that a state `σ` inside the danger radius weighs
/// `e^{−1/2} ≈ 0.61` and one `3σ` inside about `0.011`. A state inside an obstacle
/// (`d < 0`) gets a weight in `[0, 1]` like any other, smaller the deeper it is.
///
/// The paper gives `ε = 0.3 m` and `σ = 0.01 m`. The authors' own code divides `c²/2` by
/// `0.001` directly, i.e. it uses `σ = sqrt(0.001) ≈ 0.0316 m`; pass
/// `sigma = 0.0316227766` to reproduce it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObstacleHinge {
    epsilon: f64,
    sigma: f64,
    /// `1 / (2σ²)`.
    scale: f64,
}

fn bad(field: &str, message: String) -> Error {
    Error::input(
        "obstacle-hinge",
        Location::Field(field.into()),
        InputKind::InvalidValue,
        message,
    )
}

/// Smallest width σ (m) whose square is a normal number: `√f64::MIN_POSITIVE`.
pub const MIN_SIGMA: f64 = clamp_api::linalg::MIN_SQUARABLE;

/// Largest danger radius or width (m) whose square is finite: `√f64::MAX`.
pub const MAX_LENGTH: f64 = clamp_api::linalg::MAX_SQUARABLE;

impl ObstacleHinge {
    /// The hinge with danger radius `epsilon ≥ 0` and width `sigma > 0` (both m, finite,
    /// with squares that neither overflow nor, for `sigma`, underflow: `σ²` divides, and
    /// `σ = 1e-200` would make every weight NaN).
    pub fn new(epsilon: f64, sigma: f64) -> Result<Self> {
        if !(epsilon.is_finite() && epsilon >= 0.0) {
            return Err(bad(
                "epsilon",
                format!("found {epsilon}, expected a finite danger radius ≥ 0 m"),
            ));
        }
        if epsilon > MAX_LENGTH {
            return Err(bad(
                "epsilon",
                format!(
                    "found {epsilon:e}, whose square overflows; expected a danger radius of \
                     at most {MAX_LENGTH:.3e} m"
                ),
            ));
        }
        if !(sigma.is_finite() && sigma > 0.0) {
            return Err(bad(
                "sigma",
                format!("found {sigma}, expected a finite width > 0 m"),
            ));
        }
        if !(MIN_SIGMA..=MAX_LENGTH).contains(&sigma) {
            let what = if sigma < MIN_SIGMA {
                "underflows to 0"
            } else {
                "overflows"
            };
            return Err(bad(
                "sigma",
                format!(
                    "found {sigma:e}, whose square {what}; expected a width between \
                     {MIN_SIGMA:.3e} and {MAX_LENGTH:.3e} m"
                ),
            ));
        }
        Ok(ObstacleHinge {
            epsilon,
            sigma,
            scale: 0.5 / (sigma * sigma),
        })
    }

    /// The danger radius `ε` (m).
    pub fn epsilon(&self) -> f64 {
        self.epsilon
    }

    /// The width `σ` (m).
    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    /// The weight of a state with clearance `d` (m), in `[0, 1]` and non-increasing as
    /// `d` decreases. A NaN clearance (only a NaN state gives one) weighs 0.
    #[inline]
    pub fn weight_of_clearance(&self, d: f64) -> f64 {
        if d.is_nan() {
            return 0.0;
        }
        let c = (self.epsilon - d).max(0.0);
        (-c * c * self.scale).exp()
    }
}

impl Default for ObstacleHinge {
    fn default() -> Self {
        ObstacleHinge::new(DEFAULT_EPSILON, DEFAULT_SIGMA).expect("valid defaults")
    }
}

impl WeightFunction for ObstacleHinge {
    fn weight(&self, state: &[f64], ctx: &WeightContext<'_>) -> Weight {
        let d = clearance(state, ctx);
        Weight {
            clearance: d,
            weight: self.weight_of_clearance(d),
        }
    }
}

fn build(params: &Params) -> Result<Box<dyn WeightFunction>> {
    let epsilon = params.non_negative("epsilon")?;
    let sigma = params.positive("sigma")?;
    // Name the parameter where it was given (`--weight`, an experiment's field).
    let hinge = ObstacleHinge::new(epsilon, sigma).map_err(|e| match e.as_input() {
        Some(i) => match &i.location {
            Location::Field(name) => params.invalid(name, i.message.clone()),
            _ => e,
        },
        None => e,
    })?;
    Ok(Box::new(hinge))
}

inventory::submit! {
    Plugin::new(
        "obstacle-hinge",
        "w = exp(-c²/(2σ²)), c = max(0, ε - d): states near obstacles weigh little (paper §V)",
        &[
            ParamSpec::new(
                "epsilon",
                ParamType::Float,
                ParamDefault::Float(DEFAULT_EPSILON),
                "danger radius ε (m, ≥ 0): states with clearance ≥ ε weigh 1",
            ),
            ParamSpec::new(
                "sigma",
                ParamType::Float,
                ParamDefault::Float(DEFAULT_SIGMA),
                "width σ (m, > 0) of the fall-off inside ε; paper 0.01, the authors' code \
                 sqrt(0.001) ≈ 0.0316",
            ),
        ],
        Builder::Weight(build),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_form_values() {
        let h = ObstacleHinge::new(0.3, 0.01).unwrap();
        assert_eq!(h.weight_of_clearance(0.3), 1.0);
        assert_eq!(h.weight_of_clearance(5.0), 1.0);
        assert!((h.weight_of_clearance(0.29) - (-0.5f64).exp()).abs() < 1e-12);
        assert!((h.weight_of_clearance(0.27) - (-4.5f64).exp()).abs() < 1e-12);
        assert!(h.weight_of_clearance(-0.1) < 1e-300);
        assert_eq!(h.weight_of_clearance(f64::NAN), 0.0);
    }

    #[test]
    fn bad_parameters_are_named() {
        let e = ObstacleHinge::new(0.3, 0.0).unwrap_err();
        assert_eq!(e.input_kind(), Some(InputKind::InvalidValue));
        assert!(e.to_string().contains("sigma"), "{e}");
        let e = ObstacleHinge::new(-0.1, 0.01).unwrap_err();
        assert!(e.to_string().contains("epsilon"), "{e}");
        assert!(ObstacleHinge::new(0.0, 0.01).is_ok());
        assert!(ObstacleHinge::new(f64::NAN, 0.01).is_err());
    }

    /// `σ = 1e-200` made σ² underflow and every weight outside the danger zone NaN.
    #[test]
    fn widths_whose_squares_under_or_overflow_are_refused() {
        for sigma in [1e-200, 1e-160, 1e200] {
            let e = ObstacleHinge::new(0.3, sigma).unwrap_err();
            assert_eq!(e.input_kind(), Some(InputKind::InvalidValue));
            let s = e.to_string();
            assert!(s.contains("sigma") && s.contains("square"), "{s}");
        }
        let e = ObstacleHinge::new(1e200, 0.01).unwrap_err();
        assert!(e.to_string().contains("epsilon"), "{e}");
        let h = ObstacleHinge::new(0.3, MIN_SIGMA).unwrap();
        for d in [
            -1e300,
            -1.0,
            0.0,
            0.3,
            1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ] {
            let w = h.weight_of_clearance(d);
            assert!((0.0..=1.0).contains(&w), "{d}: {w}");
        }
    }
}
