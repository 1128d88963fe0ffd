//! A prior JSON (`clamp learn`, `clamp update`, `clamp run`): its coordinates, grid, and
//! the mean and spread of its first and last states.

use clamp::api::io;
use clamp::api::{GaussMarkovPrior, Result};
use clamp::prior::rollout::{check_rollout, rollout, Rollout};

use super::numbers::{count, num, sampling, span, vector};

/// The mean of the `d` positions of state `i` of a rollout and their largest standard
/// deviation.
fn positions(r: &Rollout, i: usize, d: usize) -> (Vec<f64>, f64) {
    let mean = r.means[i].as_slice()[..d].to_vec();
    let sd = r.std_dev(i).as_slice()[..d]
        .iter()
        .copied()
        .fold(0.0, f64::max);
    (mean, sd)
}

/// Two lines: the prior's mean start and mean end positions with their spread.
pub(super) fn mean_ends(prior: &GaussMarkovPrior) -> [String; 2] {
    let d = prior.position_dim();
    if let Err(e) = check_rollout(prior) {
        let start = &prior.initial_mean().as_slice()[..d];
        return [format!("mean start {}", vector(start)), format!("{e}")];
    }
    let r = rollout(prior);
    let (start, start_sd) = positions(&r, 0, d);
    let (end, end_sd) = positions(&r, prior.steps(), d);
    [
        format!(
            "mean start {} (σ ≤ {} per coordinate)",
            vector(&start),
            num(start_sd)
        ),
        format!("mean end   {} (σ ≤ {})", vector(&end), num(end_sd)),
    ]
}

/// The first line of a prior's summary: coordinates, steps, states and times.
pub(super) fn headline(prior: &GaussMarkovPrior) -> String {
    let t = prior.times();
    format!(
        "{} [{}] (state dimension {}), {}, {} states, {}",
        count(prior.position_dim(), "position coordinate"),
        prior.names().join(", "),
        prior.state_dim(),
        count(prior.steps(), "step"),
        t.len(),
        span(t)
    )
}

/// The summary of a prior file's JSON `value`.
pub(super) fn describe(value: serde_json::Value, origin: &str) -> Result<String> {
    let prior = io::prior_from_json(value, origin)?;
    let [start, end] = mean_ends(&prior);
    Ok(format!(
        "prior: {}\n  {}\n  {start}\n  {end}",
        headline(&prior),
        sampling(prior.times())
    ))
}
