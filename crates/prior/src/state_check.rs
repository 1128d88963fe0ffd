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
//! The incremental learner checks, after each demo, the numbers that its computation can
//! break ([`computed_problem`]: overflow, V's definiteness) and restores the state when
//! they are broken, so every state it writes reads back.

use clamp_api::linalg::{asymmetry, check_times};
use clamp_api::nalgebra::DMatrix;
use clamp_api::trajectory::check_names;
use clamp_api::{Error, InputKind, Location, Result};

use crate::dense::{cholesky_in_place, solve_in_place};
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

/// The error of a demonstration whose assimilation would leave a block's numbers that
/// a state file may not hold ([`numbers_problem`]): named `demonstration` (the command
/// names the file), the block by its state field.
pub(crate) fn unassimilable(step: usize, part: &str, block: usize, p: Problem) -> Error {
    unassimilable_at(
        &format!("posterior.steps[{step}].{part}[{block}].{}", p.field),
        &format!("{}: {}", p.kind, p.message),
    )
}

/// The error of a demo whose assimilation would leave the state field `field`
/// unusable (`what`: how).
pub(crate) fn unassimilable_at(field: &str, what: &str) -> Error {
    Error::input(
        "demonstration",
        Location::Whole,
        InputKind::InvalidValue,
        format!(
            "assimilating it would leave the incremental learner's state unusable \
             ({field}: {what}); its coordinates span more orders of magnitude than the \
             running sums keep to rounding: rescale them, or learn with `batch`"
        ),
    )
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
    let mut scratch = Scratch::default();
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
        let uniform = step.uniform.iter().flatten().enumerate();
        let all = step
            .blocks
            .iter()
            .enumerate()
            .map(|(b, m)| ("blocks", b, m, step.sum_w));
        for (part, b, m, sum_w) in all.chain(uniform.map(|(b, m)| ("uniform", b, m, count))) {
            let f = || format!("{field}.{part}[{b}]");
            let Some(idx) = blocks.get(b) else {
                return Err(bad(
                    origin,
                    f(),
                    InputKind::WrongShape,
                    format!("found a block beyond the structure's {}", blocks.len()),
                ));
            };
            let sums = (idx.as_slice(), post.scale.sq.as_slice());
            check_block(
                m,
                (alpha, beta),
                (sum_w, count),
                sums,
                &mut scratch,
                origin,
                &f,
            )?;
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

/// One posterior block that has seen `count` demos whose weights sum to `sum_w`; its
/// coordinates are `idx` of the scale's sums of squares `sq`. `field` names it (built
/// only for an error); `scratch` is for V's Cholesky factor and the mean.
#[allow(clippy::too_many_arguments)]
fn check_block(
    m: &Mniw,
    params: (f64, f64),
    (sum_w, count): (f64, f64),
    (idx, sq): (&[usize], &[f64]),
    scratch: &mut Scratch,
    origin: &str,
    field: &dyn Fn() -> String,
) -> Result<()> {
    let (alpha, beta) = params;
    let nu = 1.0 / beta + count;
    if !close(m.nu, nu) {
        return Err(bad(
            origin,
            format!("{}.nu", field()),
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
            format!("{}.l", field()),
            InputKind::InvalidValue,
            format!(
                "found R₀₀ = L₀₀² = {r00}, expected 1/α + Σw = {} (α = {alpha:e}, Σw = {sum_w})",
                1.0 / alpha + sum_w
            ),
        ));
    }
    match numbers_problem(m, beta, idx, sq, count, scratch) {
        None => Ok(()),
        Some(p) => Err(bad(
            origin,
            format!("{}.{}", field(), p.field),
            p.kind,
            p.message,
        )),
    }
}

/// What is wrong with the numbers of a posterior block: `field` below the block (`v`,
/// `l[3]`), the kind and the message.
pub(crate) struct Problem {
    /// The matrix (and entry) below the block.
    pub field: String,
    /// The kind of bad input.
    pub kind: InputKind,
    /// "found …, expected …".
    pub message: String,
}

/// The numbers of one posterior block, as a state file may hold them, or what is wrong
/// with them: those of [`computed_problem`], `P` within what the states seen can sum to
/// ([`p_problem`]) and `V` symmetric. Allocates only for a problem (and `scratch`, resized
/// when needed).
pub(crate) fn numbers_problem(
    m: &Mniw,
    beta: f64,
    idx: &[usize],
    sq: &[f64],
    count: f64,
    scratch: &mut Scratch,
) -> Option<Problem> {
    p_problem(m, idx, sq, count)
        .or_else(|| asymmetric_v(&m.v))
        .or_else(|| computed_problem(m, beta, scratch))
}

/// `V` not square, or not symmetric to rounding ([`asymmetry`]).
pub(crate) fn asymmetric_v(v: &DMatrix<f64>) -> Option<Problem> {
    (!v.is_square() || asymmetry(v).is_some()).then(|| Problem {
        field: "v".into(),
        kind: InputKind::NotPositiveDefinite,
        message: "found a matrix that is not symmetric, expected the inverse-Wishart scale V"
            .into(),
    })
}

/// What can go wrong with the numbers of a block the learner computed itself: `L`, `P`
/// and `V` finite (sums can overflow) and `V` positive definite to rounding
/// ([`v_problem`]). `P`'s bound and `V`'s symmetry hold by construction there: `P` sums
/// the products the scale's sums of squares bound, and `V` grows by `g e eᵀ`, the same
/// product on both sides of its diagonal.
pub(crate) fn computed_problem(m: &Mniw, beta: f64, scratch: &mut Scratch) -> Option<Problem> {
    let mut largest = [0.0f64; 3];
    for ((name, mat), amax) in [("l", &m.l), ("p", &m.p), ("v", &m.v)]
        .into_iter()
        .zip(&mut largest)
    {
        for (k, &v) in mat.iter().enumerate() {
            if !v.is_finite() {
                return Some(Problem {
                    field: format!("{name}[{k}]"),
                    kind: InputKind::InvalidValue,
                    message: format!("found {v}, expected a finite number"),
                });
            }
            *amax = amax.max(v.abs());
        }
    }
    v_problem(&m.v, beta, &mut scratch.chol).or_else(|| {
        let [l_max, p_max, _] = largest;
        (!mean_in_range(&m.l, l_max, p_max))
            .then(|| mean_problem(m, &mut scratch.mt))
            .flatten()
    })
}

/// Whether solving `M = P R⁻¹` through `L` (`q × q`, lower triangular with a positive
/// diagonal, entries at most `l_max`; `P`'s at most `p_max`) cannot leave the range of
/// doubles, rounding included: with `c = max(1, 1 / min L_ii)` each substitution step
/// multiplies the bound on what it computes by at most `G = 1 + c · l_max · q`, so
/// `c² · p_max · G^{2q} · (1 + l_max)` below 1e300 bounds every intermediate of both
/// triangular solves. A sufficient test in O(q); [`mean_problem`] solves where it fails.
fn mean_in_range(l: &DMatrix<f64>, l_max: f64, p_max: f64) -> bool {
    let q = l.nrows();
    let min_diag = (0..q).map(|i| l[(i, i)]).fold(f64::INFINITY, f64::min);
    let c = (1.0 / min_diag).max(1.0);
    let g = 1.0 + c * l_max * q as f64;
    let log_bound =
        2.0 * c.ln() + p_max.max(1.0).ln() + 2.0 * q as f64 * g.ln() + (1.0 + l_max).ln();
    log_bound < 300.0 * std::f64::consts::LN_10
}

/// Scratch of the checks: V's Cholesky factor and the mean's transpose (resized when a
/// block needs other shapes).
#[derive(Default)]
pub(crate) struct Scratch {
    chol: DMatrix<f64>,
    mt: DMatrix<f64>,
}

/// The mean `M = P R⁻¹` (what the state file writes as `m`, and the prior's dynamics)
/// finite: finite `P` and `L` with a small diagonal next to large entries can still
/// overflow it (the fuzzer's `learn_reproduce` input of 2026-12-17 wrote `null`).
fn mean_problem(m: &Mniw, mt: &mut DMatrix<f64>) -> Option<Problem> {
    let (p, q) = (m.p.nrows(), m.p.ncols());
    if mt.shape() != (q, p) {
        *mt = DMatrix::zeros(q, p);
    }
    mt.tr_copy_from(&m.p);
    solve_in_place(&m.l, mt);
    let k = mt.iter().position(|v| !v.is_finite())?;
    Some(Problem {
        field: format!("m[{}][{}]", k / q, k % q),
        kind: InputKind::InvalidValue,
        message: format!(
            "found {} in M = P R⁻¹, expected finite dynamics (P and L are finite, but R is \
             too ill-conditioned for them)",
            mt.as_slice()[k]
        ),
    })
}

/// `√1e-300`: what the square root of a sum of squares may miss through squares that
/// underflow (see [`p_problem`]).
const TINY_ROOT: f64 = 1e-150;

/// `P = Σ w x⁺ x̃ᵀ` within what the data can make of it (Cauchy–Schwarz, `w ≤ 1`):
/// `|P_rj| ≤ √(Σ x_r² · Σ x_j²)` with the sums of squares of every state (`sq`, of the
/// block's coordinates `idx`), and `√(Σ x_r² · count)` in the bias column (`x̃₀ = 1`).
fn p_problem(m: &Mniw, idx: &[usize], sq: &[f64], count: f64) -> Option<Problem> {
    let (p, q) = (m.p.nrows(), m.p.ncols());
    if p != idx.len() || q != p + 1 || idx.iter().any(|&g| g >= sq.len()) {
        return Some(Problem {
            field: "p".into(),
            kind: InputKind::WrongShape,
            message: format!(
                "found {p} × {q}, expected {} × {} (the block's coordinates and a bias)",
                idx.len(),
                idx.len() + 1
            ),
        });
    }
    for j in 0..q {
        let other = if j == 0 { count } else { sq[idx[j - 1]] };
        for r in 0..p {
            // √a·√b rather than √(ab), which underflows for sums of squares near 1e-301
            // (and overflows near 1e155). A square below 5e-324 sums as 0, so each sum
            // may miss up to 1e-300 (fewer than 1e23 states): √(a + 1e-300) ≤ √a + 1e-150.
            let bound =
                (sq[idx[r]].sqrt() + TINY_ROOT) * (other.sqrt() + TINY_ROOT) * (1.0 + TOLERANCE)
                    + 4.0 * f64::MIN_POSITIVE;
            let found = m.p[(r, j)];
            if found.abs() > bound {
                return Some(Problem {
                    field: "p".into(),
                    kind: InputKind::InvalidValue,
                    message: format!(
                        "found {found:e} at [{r}][{j}], expected a weighted sum of products of \
                         the states the state has seen: at most {bound:e} in magnitude (from \
                         posterior.scale.sq)"
                    ),
                });
            }
        }
    }
    None
}

/// `V` (square, symmetric) positive definite with every diagonal entry ≥ `1/β` (it
/// starts at `I/β` and only grows by positive semi-definite terms).
fn v_problem(v: &DMatrix<f64>, beta: f64, chol: &mut DMatrix<f64>) -> Option<Problem> {
    let floor = (1.0 / beta) * (1.0 - TOLERANCE);
    let n = v.nrows();
    if let Some(j) = (0..n).find(|&j| v[(j, j)].is_nan() || v[(j, j)] < floor) {
        return Some(Problem {
            field: "v".into(),
            kind: InputKind::NotPositiveDefinite,
            message: format!(
                "found {} at [{j}][{j}], expected at least 1/β = {:e} (V starts at I/β and only grows)",
                v[(j, j)],
                1.0 / beta
            ),
        });
    }
    // V is known to rounding relative to its largest entry: `V⁰ = I/β` next to the sums
    // of `e eᵀ` of coordinates near 1e9 is below it, and such a V is positive definite
    // only in exact arithmetic. A tampered V (−I, off-diagonals beyond the diagonal)
    // fails by far more.
    let spd = {
        let largest = (0..n).map(|j| v[(j, j)]).fold(0.0, f64::max);
        if chol.shape() != v.shape() {
            *chol = DMatrix::zeros(n, n);
        }
        chol.copy_from(v);
        for j in 0..n {
            chol[(j, j)] += 4.0 * n as f64 * f64::EPSILON * largest;
        }
        cholesky_in_place(chol)
    };
    (!spd).then(|| Problem {
        field: "v".into(),
        kind: InputKind::NotPositiveDefinite,
        message: "found a matrix that is not positive definite, expected the \
                  inverse-Wishart scale V"
            .into(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// Where `mean_in_range` says so, the solve stays finite, over random factors whose
    /// entries and diagonals span 1e-150 … 1e150 (where many solves overflow); and it does
    /// not say so everywhere the solve happens to stay finite.
    #[test]
    fn the_mean_bound_is_sufficient() {
        let mut rng = rand::rngs::StdRng::seed_from_u64(7);
        let (mut said, mut finite_anyway, mut overflowed) = (0, 0, 0);
        for _ in 0..20_000 {
            let q = rng.random_range(1..6);
            let p = rng.random_range(1..5);
            let mag = |rng: &mut rand::rngs::StdRng| 10f64.powf(rng.random_range(-150.0..150.0));
            let (scale_l, scale_p) = (mag(&mut rng), mag(&mut rng));
            let mut l = DMatrix::zeros(q, q);
            for j in 0..q {
                for i in j..q {
                    l[(i, j)] = if i == j {
                        mag(&mut rng).min(scale_l)
                    } else {
                        scale_l * rng.random_range(-1.0..1.0)
                    };
                }
            }
            let pm = DMatrix::from_fn(p, q, |_, _| scale_p * rng.random_range(-1.0..1.0));
            let l_max = l.amax();
            let p_max = pm.amax();
            let mut mt = pm.transpose();
            solve_in_place(&l, &mut mt);
            let finite = mt.iter().all(|v| v.is_finite());
            overflowed += usize::from(!finite);
            if mean_in_range(&l, l_max, p_max) {
                said += 1;
                assert!(finite, "{l} {pm}");
            } else if finite {
                finite_anyway += 1;
            }
        }
        assert!(
            said > 1000 && finite_anyway > 0 && overflowed > 100,
            "{said} {finite_anyway} {overflowed}"
        );
    }
}
