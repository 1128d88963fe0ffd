//! Validation of a resumed learner state ([`crate::state`]): a state file is input like
//! any other, and a tampered one (`ν = −3`, `V = −I`, negative weight sums, a count that
//! disagrees with the sums) must be refused on load, naming the state file and the
//! state's own field path (`posterior.steps[3].blocks[0].nu`), not accepted and later
//! turned into a prior that "assimilated 1 demo".
//!
//! What the incremental learner guarantees of its own states, and what is checked:
//!
//! - `count` demos assimilated: no posterior when 0, one otherwise; the first-state
//!   moments hold `count` vectors and the data scale `count` states per grid time;
//! - names as every table writes them, times finite and strictly increasing, with time
//!   steps the learners can square ([`crate::magnitude`]);
//! - weights in `[0, 1]`: every step's `Σw` and the first state's in `0 ..= count`,
//!   `Σw² ≤ Σw`, the first state's `Σw` the same as step 0's; a step without a
//!   uniform-weight posterior has seen only weights 1 (`Σw = count`);
//! - every posterior block (`crate::mniw`): finite; `ν = 1/β + count`; `L` a Cholesky
//!   factor with `L₀₀² = 1/α + Σw` (the bias entry of `R`; `1/α + count` for the
//!   uniform posterior); `V` symmetric positive definite (to rounding relative to its
//!   largest entry) with `V_jj ≥ 1/β`; `P` no larger than the sums of squares of the
//!   states seen allow (Cauchy–Schwarz);
//! - running sums finite and non-negative where they are sums of squares, within the
//!   range the learners can sum ([`crate::magnitude::MAX_SUM_OF_SQUARES`]).
//!
//! The incremental learner checks each state it would reach the same way before taking a
//! demo ([`check_assimilated`]), so every state it writes reads back.

use clamp_api::linalg::{asymmetry, check_times};
use clamp_api::nalgebra::DMatrix;
use clamp_api::trajectory::check_names;
use clamp_api::{Error, InputKind, Location, Result};

use crate::dense::cholesky_in_place;
use crate::incremental::{Incremental, Posterior};
use crate::magnitude::{check_time_steps, MAX_SUM_OF_SQUARES};
use crate::mniw::Mniw;

/// Relative tolerance of the consistency checks (rounding of running sums).
const TOLERANCE: f64 = 1e-6;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= TOLERANCE * a.abs().max(b.abs()).max(1.0)
}

fn bad(origin: &str, field: impl Into<String>, kind: InputKind, msg: String) -> Error {
    Error::input(origin, Location::Field(field.into()), kind, msg)
}

/// An error of a check that names fields of its own (`names[1]`) moved under `prefix`
/// (`posterior.names[1]`) and onto `origin`; with `whole`, named `prefix` itself.
fn under(e: Error, origin: &str, prefix: &str, whole: bool) -> Error {
    match e {
        Error::Input(mut i) => {
            i.origin = origin.to_string();
            i.location = match &i.location {
                Location::Field(f) if !whole => Location::Field(format!("{prefix}.{f}")),
                _ => Location::Field(prefix.to_string()),
            };
            Error::Input(i)
        }
        other => other,
    }
}

/// Check a learner resumed from `origin` (module docs); `Ok` when it is one the
/// incremental learner could have written.
pub(crate) fn check_state(l: &Incremental, origin: &str) -> Result<()> {
    match &l.posterior {
        None if l.count == 0 => Ok(()),
        None => Err(bad(
            origin,
            "count",
            InputKind::InvalidValue,
            format!(
                "found {} demos assimilated but no posterior, expected 0 (or a posterior)",
                l.count
            ),
        )),
        Some(_) if l.count == 0 => Err(bad(
            origin,
            "count",
            InputKind::InvalidValue,
            "found 0 demos assimilated but a posterior, expected at least 1 (or no posterior)"
                .into(),
        )),
        Some(post) => check_posterior(l, post, origin),
    }
}

/// Check the learner that assimilating one more demonstration would leave: the same
/// checks as a state file gets on reading ([`check_state`]), so that every state the
/// learner holds, and writes, reads back. A refusal is the demo's (origin
/// `demonstration`; the command names the file).
pub(crate) fn check_assimilated(candidate: &Incremental) -> Result<()> {
    check_state(candidate, "state").map_err(|e| {
        Error::input(
            "demonstration",
            Location::Whole,
            InputKind::InvalidValue,
            format!(
                "assimilating it would leave the incremental learner's state unusable \
                 ({e}); its coordinates span more orders of magnitude than the \
                 running sums keep to rounding: rescale them, or learn with `batch`"
            ),
        )
    })
}

fn check_posterior(l: &Incremental, post: &Posterior, origin: &str) -> Result<()> {
    check_names(&post.names, origin).map_err(|e| under(e, origin, "posterior", false))?;
    check_times(&post.times, origin).map_err(|e| under(e, origin, "posterior", false))?;
    check_time_steps(origin, &post.times).map_err(|e| under(e, origin, "posterior.times", true))?;
    let count = l.count as f64;
    let states = count * post.times.len() as f64;
    for (field, found, expected) in [
        ("posterior.initial.count", post.initial.count, count),
        ("posterior.scale.count", post.scale.count, states),
    ] {
        if found != expected {
            return Err(bad(
                origin,
                "count",
                InputKind::InvalidValue,
                format!(
                    "found {} demos assimilated, but `{field}` is {found}, expected {expected} \
                     (a state must be saved whole as the learner wrote it)",
                    l.count
                ),
            ));
        }
    }
    check_scale(post, origin)?;
    check_initial(post, count, origin)?;
    let (alpha, beta) = (l.params.alpha, l.params.beta);
    let blocks = l.params.structure.blocks(post.names.len());
    for (i, step) in post.steps.iter().enumerate() {
        let field = format!("posterior.steps[{i}]");
        check_weight_sum(step.sum_w, count, origin, &format!("{field}.sum_w"))?;
        if step.uniform.is_none() && !close(step.sum_w, count) {
            return Err(bad(
                origin,
                format!("{field}.uniform"),
                InputKind::MissingField,
                format!(
                    "found no uniform-weight posterior though the weights sum to {} over {} \
                     demos (a weight other than 1 was seen), expected one",
                    step.sum_w, l.count
                ),
            ));
        }
        for (b, m) in step.blocks.iter().enumerate() {
            let f = format!("{field}.blocks[{b}]");
            check_block(m, alpha, beta, step.sum_w, count, origin, &f)?;
            check_sums(m, &blocks[b], &post.scale.sq, count, origin, &f)?;
        }
        for (b, m) in step.uniform.iter().flatten().enumerate() {
            let f = format!("{field}.uniform[{b}]");
            check_block(m, alpha, beta, count, count, origin, &f)?;
            check_sums(m, &blocks[b], &post.scale.sq, count, origin, &f)?;
        }
    }
    Ok(())
}

/// A sum of weights in `[0, 1]` over `count` demos.
fn check_weight_sum(sum_w: f64, count: f64, origin: &str, field: &str) -> Result<()> {
    if sum_w.is_finite() && sum_w >= 0.0 && sum_w <= count * (1.0 + TOLERANCE) {
        return Ok(());
    }
    Err(bad(
        origin,
        field,
        InputKind::InvalidValue,
        format!("found {sum_w}, expected a sum of {count} weights in [0, 1] (0 ..= {count})"),
    ))
}

/// Every entry of `values` finite, and with `non_negative` also ≥ 0 and within the sums
/// of squares the learners can hold.
fn check_entries(values: &[f64], non_negative: bool, origin: &str, field: &str) -> Result<()> {
    let ok = |v: f64| v.is_finite() && (!non_negative || (0.0..=MAX_SUM_OF_SQUARES).contains(&v));
    match values.iter().position(|&v| !ok(v)) {
        None => Ok(()),
        Some(k) => Err(bad(
            origin,
            format!("{field}[{k}]"),
            InputKind::InvalidValue,
            if non_negative {
                format!(
                    "found {}, expected a sum of squares: finite, ≥ 0 and at most {MAX_SUM_OF_SQUARES:.3e}",
                    values[k]
                )
            } else {
                format!("found {}, expected a finite number", values[k])
            },
        )),
    }
}

fn check_scale(post: &Posterior, origin: &str) -> Result<()> {
    let sc = &post.scale;
    check_entries(&sc.mean, false, origin, "posterior.scale.mean")?;
    check_entries(&sc.m2, true, origin, "posterior.scale.m2")?;
    check_entries(&sc.sq, true, origin, "posterior.scale.sq")
}

fn check_initial(post: &Posterior, count: f64, origin: &str) -> Result<()> {
    let im = &post.initial;
    let field = "posterior.initial";
    check_weight_sum(im.sum_w, count, origin, &format!("{field}.sum_w"))?;
    if !(im.sum_w2.is_finite() && im.sum_w2 >= 0.0 && im.sum_w2 <= im.sum_w * (1.0 + TOLERANCE)) {
        return Err(bad(
            origin,
            format!("{field}.sum_w2"),
            InputKind::InvalidValue,
            format!(
                "found {}, expected a sum of squared weights in [0, 1]: 0 ..= sum_w = {}",
                im.sum_w2, im.sum_w
            ),
        ));
    }
    if let Some(step0) = post.steps.first() {
        if !close(im.sum_w, step0.sum_w) {
            return Err(bad(
                origin,
                format!("{field}.sum_w"),
                InputKind::InvalidValue,
                format!(
                    "found {}, but the first states' weights sum to {} at posterior.steps[0]; \
                     expected the same",
                    im.sum_w, step0.sum_w
                ),
            ));
        }
    }
    check_entries(&im.mean, false, origin, &format!("{field}.mean"))?;
    check_entries(
        &im.plain_mean,
        false,
        origin,
        &format!("{field}.plain_mean"),
    )?;
    let n = im.mean.len();
    for (name, scatter) in [
        ("scatter", &im.scatter),
        ("plain_scatter", &im.plain_scatter),
    ] {
        let f = format!("{field}.{name}");
        check_entries(scatter, false, origin, &f)?;
        if let Some(j) = (0..n).find(|&j| scatter[j * n + j] < 0.0) {
            return Err(bad(
                origin,
                f,
                InputKind::NotPositiveDefinite,
                format!(
                    "found {} on the diagonal at [{j}][{j}], expected a scatter (≥ 0 there)",
                    scatter[j * n + j]
                ),
            ));
        }
    }
    Ok(())
}

/// One posterior block that has seen `count` demos whose weights sum to `sum_w`.
fn check_block(
    m: &Mniw,
    alpha: f64,
    beta: f64,
    sum_w: f64,
    count: f64,
    origin: &str,
    field: &str,
) -> Result<()> {
    for (name, mat) in [("l", &m.l), ("p", &m.p), ("v", &m.v)] {
        check_entries(mat.as_slice(), false, origin, &format!("{field}.{name}"))?;
    }
    let nu = 1.0 / beta + count;
    if !close(m.nu, nu) {
        return Err(bad(
            origin,
            format!("{field}.nu"),
            InputKind::InvalidValue,
            format!(
                "found {}, expected ν = 1/β + count = {nu} (β = {beta:e}, {count} demos)",
                m.nu
            ),
        ));
    }
    let r00 = m.l[(0, 0)] * m.l[(0, 0)];
    if !close(r00, 1.0 / alpha + sum_w) {
        return Err(bad(
            origin,
            format!("{field}.l"),
            InputKind::InvalidValue,
            format!(
                "found R₀₀ = L₀₀² = {r00}, expected 1/α + Σw = {} (α = {alpha:e}, Σw = {sum_w})",
                1.0 / alpha + sum_w
            ),
        ));
    }
    check_scale_matrix(&m.v, beta, origin, &format!("{field}.v"))
}

/// `P = Σ w x⁺ x̃ᵀ` within what the data can make of it (Cauchy–Schwarz, `w ≤ 1`):
/// `|P_rj| ≤ √(Σ x_r² · Σ x_j²)` with the sums of squares of every state (`sq`, of the
/// block's coordinates `idx`), and `√(Σ x_r² · count)` in the bias column (`x̃₀ = 1`).
fn check_sums(
    m: &Mniw,
    idx: &[usize],
    sq: &[f64],
    count: f64,
    origin: &str,
    field: &str,
) -> Result<()> {
    let (p, q) = (m.p.nrows(), m.p.ncols());
    if p != idx.len() || q != p + 1 || idx.iter().any(|&g| g >= sq.len()) {
        return Err(bad(
            origin,
            format!("{field}.p"),
            InputKind::WrongShape,
            format!(
                "found {p} × {q}, expected {} × {} (the block's coordinates and a bias)",
                idx.len(),
                idx.len() + 1
            ),
        ));
    }
    for j in 0..q {
        for r in 0..p {
            let other = if j == 0 { count } else { sq[idx[j - 1]] };
            let bound = (sq[idx[r]] * other).sqrt() * (1.0 + TOLERANCE);
            let found = m.p[(r, j)];
            if found.abs() > bound {
                return Err(bad(
                    origin,
                    format!("{field}.p"),
                    InputKind::InvalidValue,
                    format!(
                        "found {found:e} at [{r}][{j}], expected a weighted sum of products of \
                         the states the state has seen: at most {bound:e} in magnitude (from \
                         posterior.scale.sq)"
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// `V` symmetric positive definite with every diagonal entry ≥ `1/β` (it starts at
/// `I/β` and only grows by positive semi-definite terms).
fn check_scale_matrix(v: &DMatrix<f64>, beta: f64, origin: &str, field: &str) -> Result<()> {
    let floor = (1.0 / beta) * (1.0 - TOLERANCE);
    // V is known to rounding relative to its largest entry: `V⁰ = I/β` next to the sums
    // of `e eᵀ` of coordinates near 1e9 is below it, and such a V is positive definite
    // only in exact arithmetic. A tampered V (−I, off-diagonals beyond the diagonal)
    // fails by far more.
    let spd = asymmetry(v).is_none() && {
        let n = v.nrows();
        let largest = (0..n).map(|j| v[(j, j)]).fold(0.0, f64::max);
        let mut l = v + DMatrix::identity(n, n) * (4.0 * n as f64 * f64::EPSILON * largest);
        cholesky_in_place(&mut l)
    };
    if let Some(j) = (0..v.nrows()).find(|&j| v[(j, j)].is_nan() || v[(j, j)] < floor) {
        return Err(bad(
            origin,
            field,
            InputKind::NotPositiveDefinite,
            format!(
                "found {} at [{j}][{j}], expected at least 1/β = {:e} (V starts at I/β and only grows)",
                v[(j, j)],
                1.0 / beta
            ),
        ));
    }
    if !spd {
        return Err(bad(
            origin,
            field,
            InputKind::NotPositiveDefinite,
            "found a matrix that is not symmetric positive definite, expected the \
             inverse-Wishart scale V"
                .into(),
        ));
    }
    Ok(())
}
