//! The incremental learner's state as JSON:
//!
//! ```json
//! {"format": "clamp-learner-state", "version": 1, "learner": "incremental",
//!  "params": {"alpha": 1e10, "beta": 1e10, "structure": "per-axis",
//!             "variance_floor": 1e-8, "variance_floor_abs": 0.0, "min_weight": 1e-6},
//!  "count": 3,
//!  "posterior": {"names": [...], "times": [...], "scale": {...}, "initial": {...},
//!                "steps": [{"sum_w": 3.0, "blocks": [{"l", "p", "m", "v", "nu"}, ...],
//!                           "uniform": null}, ...]},
//!  "pipeline": {...}}
//! ```
//!
//! `params.min_weight` was added within version 1: a state written before it has none, and
//! reads with the default `1e-6` (such a state already holds the uniform posteriors the
//! fallback needs, so it resumes; its priors may then fall back at steps whose weights are
//! tiny but not all zero, where the learner that wrote it did not).
//!
//! `params.prior` and `params.kappa` were added within version 1 too: a state without
//! them reads as the paper's prior it was written with. The prior only enters when the
//! prior is built, so the posterior a state holds is the same for either.
//!
//! Every field is validated on reading (`state_check.rs` lists what): a state the
//! learner could not have written is refused naming the file and the field.
//!
//! Matrices are row-major nested arrays; `l` is the Cholesky factor of `R`; `m` is the
//! mean `M = P R⁻¹`, written for readers and only shape-checked on reading (the learner
//! solves it from `p` and `l`). Numbers are
//! written in shortest round-trip form, so a resumed learner continues exactly where the
//! saved one stopped. `pipeline` is opaque to the learner: the command line keeps its
//! preprocessing, weight and reference demo there.

use crate::conjugate::DynamicsPrior;
use clamp_api::io::{check_format, from_value, matrix, rows};
use clamp_api::linalg::symmetrise;
use clamp_api::nalgebra::DMatrix;
use clamp_api::{Error, InputKind, Location, Result};
use serde::{Deserialize, Serialize};

use crate::floor::Floor;
use crate::incremental::{Incremental, IncrementalParams, Posterior, StepPosterior};
use crate::mniw::Mniw;
use crate::moments::Moments;
use crate::options::strength_problem;
use crate::scale::CoordinateScale;
use crate::state_check::{asymmetric_v, check_state};
use crate::structure::Structure;

/// The `format` of learner state files.
pub const STATE_FORMAT: &str = "clamp-learner-state";
/// The `version` this clamp writes and reads.
pub const STATE_VERSION: u64 = 1;

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ParamsFile {
    alpha: f64,
    beta: f64,
    structure: Structure,
    variance_floor: f64,
    variance_floor_abs: f64,
    #[serde(default = "default_min_weight")]
    min_weight: f64,
    #[serde(default = "default_prior")]
    prior: String,
    #[serde(default = "default_kappa")]
    kappa: f64,
}

fn default_prior() -> String {
    "paper".into()
}

fn default_kappa() -> f64 {
    crate::options::DEFAULT_KAPPA
}

fn default_min_weight() -> f64 {
    crate::options::DEFAULT_MIN_WEIGHT
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct MniwFile {
    l: Vec<Vec<f64>>,
    p: Vec<Vec<f64>>,
    m: Vec<Vec<f64>>,
    v: Vec<Vec<f64>>,
    nu: f64,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct StepFile {
    sum_w: f64,
    blocks: Vec<MniwFile>,
    uniform: Option<Vec<MniwFile>>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct PosteriorFile {
    names: Vec<String>,
    times: Vec<f64>,
    scale: CoordinateScale,
    initial: Moments,
    steps: Vec<StepFile>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct StateFile {
    format: String,
    version: u64,
    learner: String,
    params: ParamsFile,
    count: usize,
    posterior: Option<PosteriorFile>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pipeline: Option<serde_json::Value>,
}

fn mniw_file(m: &Mniw) -> MniwFile {
    MniwFile {
        l: rows(&m.l),
        p: rows(&m.p),
        m: rows(&m.mean()),
        v: rows(&m.v),
        nu: m.nu,
    }
}

/// The learner's state as JSON.
pub fn to_json(l: &Incremental) -> serde_json::Value {
    let p = &l.params;
    let file = StateFile {
        format: STATE_FORMAT.into(),
        version: STATE_VERSION,
        learner: "incremental".into(),
        params: ParamsFile {
            alpha: p.alpha,
            beta: p.beta,
            structure: p.structure,
            variance_floor: p.floor.relative,
            variance_floor_abs: p.floor.absolute,
            min_weight: p.min_weight,
            prior: p.prior.name().into(),
            kappa: match p.prior {
                DynamicsPrior::Paper => crate::options::DEFAULT_KAPPA,
                DynamicsPrior::ConstantVelocity { kappa } => kappa,
            },
        },
        count: l.count,
        posterior: l.posterior.as_ref().map(|post| PosteriorFile {
            names: post.names.clone(),
            times: post.times.clone(),
            scale: post.scale.clone(),
            initial: post.initial.clone(),
            steps: post
                .steps
                .iter()
                .map(|s| StepFile {
                    sum_w: s.sum_w,
                    blocks: s.blocks.iter().map(mniw_file).collect(),
                    uniform: s
                        .uniform
                        .as_ref()
                        .map(|u| u.iter().map(mniw_file).collect()),
                })
                .collect(),
        }),
        pipeline: None,
    };
    serde_json::to_value(file).expect("a learner state of finite numbers serialises")
}

fn invalid(origin: &str, field: String, kind: InputKind, msg: impl Into<String>) -> Error {
    Error::input(origin, Location::Field(field), kind, msg)
}

fn sized(m: &[Vec<f64>], r: usize, c: usize, origin: &str, field: &str) -> Result<DMatrix<f64>> {
    let out = matrix(m, origin, field)?;
    if out.nrows() != r || (r > 0 && out.ncols() != c) {
        return Err(invalid(
            origin,
            field.into(),
            InputKind::WrongShape,
            format!("expected {r}×{c}, found {}×{}", out.nrows(), out.ncols()),
        ));
    }
    Ok(out)
}

fn mniw_from(f: &MniwFile, p: usize, origin: &str, field: &str) -> Result<Mniw> {
    let q = p + 1;
    let l = sized(&f.l, q, q, origin, &format!("{field}.l"))?;
    if (0..q).any(|i| l[(i, i)] <= 0.0) || (0..q).any(|j| (0..j).any(|i| l[(i, j)] != 0.0)) {
        return Err(invalid(
            origin,
            format!("{field}.l"),
            InputKind::NotPositiveDefinite,
            "expected a lower-triangular Cholesky factor with a positive diagonal",
        ));
    }
    // `m` is written for readers; the learner solves it from `p` and `l` (checked only).
    sized(&f.m, p, q, origin, &format!("{field}.m"))?;
    // `V` symmetric to rounding is made exactly so before the rest is checked, so that
    // its definiteness is checked on the matrix the learner uses, and an update (which
    // keeps it exactly symmetric) cannot carry an asymmetry at the tolerance's edge over
    // it: a state that reads, updates and then does not read back.
    let mut v = sized(&f.v, p, p, origin, &format!("{field}.v"))?;
    if let Some(problem) = asymmetric_v(&v) {
        return Err(invalid(
            origin,
            format!("{field}.{}", problem.field),
            problem.kind,
            problem.message,
        ));
    }
    symmetrise(v.as_mut_slice(), p);
    Ok(Mniw {
        l,
        p: sized(&f.p, p, q, origin, &format!("{field}.p"))?,
        v,
        nu: f.nu,
    })
}

fn blocks_from(
    fs: &[MniwFile],
    structure: Structure,
    d: usize,
    origin: &str,
    field: &str,
) -> Result<Vec<Mniw>> {
    let blocks = structure.blocks(d);
    if fs.len() != blocks.len() {
        return Err(invalid(
            origin,
            field.into(),
            InputKind::WrongShape,
            format!(
                "{} blocks, the {} structure has {}",
                fs.len(),
                structure.name(),
                blocks.len()
            ),
        ));
    }
    fs.iter()
        .zip(&blocks)
        .enumerate()
        .map(|(b, (f, idx))| mniw_from(f, idx.len(), origin, &format!("{field}[{b}]")))
        .collect()
}

/// Resume a learner from its JSON state; errors name `origin` and the field.
pub fn from_json(value: &serde_json::Value, origin: &str) -> Result<Incremental> {
    check_format(value, origin, STATE_FORMAT, &[STATE_VERSION])?;
    let file: StateFile = from_value(value.clone(), origin)?;
    if file.learner != "incremental" {
        return Err(invalid(
            origin,
            "learner".into(),
            InputKind::InvalidValue,
            format!("found \"{}\", expected \"incremental\"", file.learner),
        ));
    }
    let pf = &file.params;
    for (name, value) in [("alpha", pf.alpha), ("beta", pf.beta)] {
        if let Some(msg) = strength_problem(value) {
            return Err(invalid(
                origin,
                format!("params.{name}"),
                InputKind::InvalidValue,
                msg,
            ));
        }
    }
    let floor_ok = |v: f64| v.is_finite() && v >= 0.0;
    if !(floor_ok(pf.variance_floor) && floor_ok(pf.variance_floor_abs))
        || pf.variance_floor + pf.variance_floor_abs <= 0.0
    {
        return Err(invalid(
            origin,
            "params.variance_floor".into(),
            InputKind::InvalidValue,
            format!(
                "found {} and {}, expected finite variance floors ≥ 0, not both 0",
                pf.variance_floor, pf.variance_floor_abs
            ),
        ));
    }
    if !(pf.min_weight >= 0.0 && pf.min_weight.is_finite()) {
        return Err(invalid(
            origin,
            "params.min_weight".into(),
            InputKind::InvalidValue,
            format!("found {}, expected a finite number ≥ 0", pf.min_weight),
        ));
    }
    if !DynamicsPrior::NAMES.contains(&pf.prior.as_str()) {
        return Err(invalid(
            origin,
            "params.prior".into(),
            InputKind::InvalidValue,
            format!(
                "found {:?}, expected one of {}",
                pf.prior,
                DynamicsPrior::NAMES.join(", ")
            ),
        ));
    }
    if !(pf.kappa > 0.0 && pf.kappa <= 1e12) {
        return Err(invalid(
            origin,
            "params.kappa".into(),
            InputKind::InvalidValue,
            format!("found {}, expected a finite number in (0, 1e12]", pf.kappa),
        ));
    }
    let params = IncrementalParams {
        prior: DynamicsPrior::from_name(&pf.prior, pf.kappa).ok_or_else(|| {
            invalid(
                origin,
                "params.prior".into(),
                InputKind::InvalidValue,
                format!(
                    "found `{}`, expected one of {}",
                    pf.prior,
                    DynamicsPrior::NAMES.join(", ")
                ),
            )
        })?,
        alpha: pf.alpha,
        beta: pf.beta,
        structure: pf.structure,
        floor: Floor {
            relative: pf.variance_floor,
            absolute: pf.variance_floor_abs,
        },
        min_weight: pf.min_weight,
    };
    let posterior = match file.posterior {
        None => None,
        Some(post) => {
            let d = post.names.len();
            let dim = 2 * d;
            if d == 0 || post.times.len() != post.steps.len() + 1 || post.times.len() < 2 {
                return Err(invalid(
                    origin,
                    "posterior".into(),
                    InputKind::WrongShape,
                    format!(
                        "{} names, {} times and {} steps; expected ≥ 1 name and one time more than steps",
                        d,
                        post.times.len(),
                        post.steps.len()
                    ),
                ));
            }
            let sc = &post.scale;
            let im = &post.initial;
            if sc.mean.len() != dim
                || sc.m2.len() != dim
                || sc.sq.len() != dim
                || im.mean.len() != dim
                || im.plain_mean.len() != dim
                || im.scatter.len() != dim * dim
                || im.plain_scatter.len() != dim * dim
            {
                return Err(invalid(
                    origin,
                    "posterior.scale".into(),
                    InputKind::WrongShape,
                    format!("scale and initial moments must have dimension {dim}"),
                ));
            }
            let steps = post
                .steps
                .iter()
                .enumerate()
                .map(|(i, s)| {
                    let field = format!("posterior.steps[{i}]");
                    Ok(StepPosterior {
                        sum_w: s.sum_w,
                        blocks: blocks_from(
                            &s.blocks,
                            params.structure,
                            d,
                            origin,
                            &format!("{field}.blocks"),
                        )?,
                        uniform: match &s.uniform {
                            None => None,
                            Some(u) => Some(blocks_from(
                                u,
                                params.structure,
                                d,
                                origin,
                                &format!("{field}.uniform"),
                            )?),
                        },
                    })
                })
                .collect::<Result<Vec<_>>>()?;
            Some(Posterior {
                names: post.names,
                times: post.times,
                scale: post.scale,
                initial: post.initial,
                steps,
            })
        }
    };
    let learner = Incremental::new(params, file.count, posterior);
    check_state(&learner, origin)?;
    Ok(learner)
}
