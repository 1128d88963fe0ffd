//! Parameters shared by the learners: structure, the variance floor and the weak-weight
//! fallback.

use clamp_api::registry::{ParamDefault, ParamSpec, ParamType, Params};
use clamp_api::Result;

use crate::conjugate::DynamicsPrior;
use crate::floor::Floor;
use crate::structure::Structure;

/// Default relative variance floor (times each coordinate's data variance).
pub const DEFAULT_VARIANCE_FLOOR: f64 = 1e-8;

/// Default `min_weight`: steps whose weights sum to less are learned with uniform weights.
pub const DEFAULT_MIN_WEIGHT: f64 = 1e-6;

/// The `structure` parameter.
pub const STRUCTURE_PARAM: ParamSpec = ParamSpec::new(
    "structure",
    ParamType::Choice(Structure::NAMES),
    ParamDefault::Str("per-axis"),
    "full: the paper's D×(D+1) model per step; per-axis: one 2×3 [p; v] system per axis (default: far fewer unknowns, well posed with few demos)",
);

/// The `variance_floor` parameter.
pub const VARIANCE_FLOOR_PARAM: ParamSpec = ParamSpec::new(
    "variance_floor",
    ParamType::Float,
    ParamDefault::Float(DEFAULT_VARIANCE_FLOOR),
    "relative floor of Σ0 and every Q: f_j = variance_floor · (data variance of coordinate j) + variance_floor_abs",
);

/// The `variance_floor_abs` parameter.
pub const VARIANCE_FLOOR_ABS_PARAM: ParamSpec = ParamSpec::new(
    "variance_floor_abs",
    ParamType::Float,
    ParamDefault::Float(0.0),
    "absolute floor added to the relative one (units²)",
);

/// The `min_weight` parameter.
pub const MIN_WEIGHT_PARAM: ParamSpec = ParamSpec::new(
    "min_weight",
    ParamType::Float,
    ParamDefault::Float(DEFAULT_MIN_WEIGHT),
    "a step whose weights sum (over the demos so far) to less than this is learned with uniform weights, as if all were 0 (reported); keeps the ridge from dominating near obstacles, where hinge weights are ~e^-200; 0: only all-zero steps",
);

/// The `prior` parameter.
pub const PRIOR_PARAM: ParamSpec = ParamSpec::new(
    "prior",
    ParamType::Choice(DynamicsPrior::NAMES),
    ParamDefault::Str("constant-velocity"),
    "what the dynamics shrink toward: constant-velocity (Φ toward [[I, Δt I], [0, I]], Q toward the constant-velocity noise of the demos' accelerations, κ pseudo-demos) or paper (toward 0 with the ridge)",
);

/// Default `κ` of the constant-velocity prior: the weakest of 0.1, 0.3, 0.5 and 1 that
/// keeps the built-in experiment's weighted reproductions from behind the boxes within
/// twice the unweighted jerk, and still beats both baselines of `clamp heldout`.
pub const DEFAULT_KAPPA: f64 = 0.5;

/// The `kappa` parameter.
pub const KAPPA_PARAM: ParamSpec = ParamSpec::new(
    "kappa",
    ParamType::Float,
    ParamDefault::Float(DEFAULT_KAPPA),
    "strength κ > 0 of the constant-velocity prior, in pseudo-demonstrations (unused by the paper prior)",
);

/// Read and check the `prior` and `kappa` parameters (`κ` finite, > 0).
pub fn prior_from(params: &Params) -> Result<DynamicsPrior> {
    let kappa = params.positive("kappa")?;
    if !kappa.is_finite() || kappa > 1e12 {
        return Err(params.invalid("kappa", "expected a finite number in (0, 1e12]"));
    }
    let name = params.str("prior")?;
    DynamicsPrior::from_name(name, kappa).ok_or_else(|| {
        params.invalid(
            "prior",
            format!(
                "found `{name}`, expected one of {}",
                DynamicsPrior::NAMES.join(", ")
            ),
        )
    })
}

/// Whether a step (or the first state) whose weights sum to `sum_w` is learned with
/// uniform weights: every weight is zero, or their sum is below `min_weight`.
pub fn weak_weights(sum_w: f64, min_weight: f64) -> bool {
    sum_w <= 0.0 || sum_w < min_weight
}

/// What is wrong with `value` as the strength `α` or `β` of the incremental learner's
/// prior (`R⁰ = I/α`, `V⁰ = I/β`, `ν⁰ = 1/β`), or `None`: a finite number > 0 whose
/// inverse is finite and not below the smallest normal number.
pub fn strength_problem(value: f64) -> Option<String> {
    let inverse = 1.0 / value;
    if value.is_finite() && value > 0.0 && inverse.is_finite() && inverse >= f64::MIN_POSITIVE {
        None
    } else {
        Some(format!(
            "found {value:e}, expected a finite number > 0 whose inverse is finite and normal"
        ))
    }
}

/// Read and check the `min_weight` parameter (finite, ≥ 0).
pub fn min_weight_from(params: &Params) -> Result<f64> {
    let v = params.non_negative("min_weight")?;
    if !v.is_finite() {
        return Err(params.invalid("min_weight", "expected a finite number ≥ 0"));
    }
    Ok(v)
}

/// Read and check the floor parameters.
pub fn floor_from(params: &Params) -> Result<Floor> {
    let relative = params.non_negative("variance_floor")?;
    let absolute = params.non_negative("variance_floor_abs")?;
    if relative == 0.0 && absolute == 0.0 {
        return Err(params.invalid(
            "variance_floor",
            "variance_floor and variance_floor_abs are both 0; one must be > 0 so every covariance stays positive definite",
        ));
    }
    Ok(Floor { relative, absolute })
}

/// Read the structure parameter.
pub fn structure_from(params: &Params) -> Result<Structure> {
    let name = params.str("structure")?;
    Structure::from_name(name).ok_or_else(|| {
        params.invalid(
            "structure",
            format!("found `{name}`, expected full or per-axis"),
        )
    })
}
