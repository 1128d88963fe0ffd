//! What a MAP problem and its solvers allocate, estimated from the sizes before anything
//! is allocated and checked against the process-wide memory budget
//! ([`clamp_api::budget`]): a prior of a million steps or a collision hinge with a
//! million checks between states is refused as bad input naming what was asked for,
//! instead of taking the machine's memory.
//!
//! Per state of dimension `D`, [`PER_STATE_SQUARES`] `D × D` blocks (the prior's factor,
//! its Jacobians, the block-tridiagonal normal equations with their pattern, the
//! factorisation, the SQP's quadratic programs) and [`PER_STATE_VECTORS`] vectors of
//! `D`; per residual row of the events, its residual and a Jacobian row per key, held
//! [`PER_ROW_COPIES`] times (the factor, the linearisation), or [`QP_ROW_COPIES`] times
//! for a row the SQP holds as a constraint (Clarabel's KKT system). Measured (peak RSS,
//! 3 iterations, `D = 6` and `D = 20`): per state `gauss-newton` about `12 D² + 44 D`
//! and `clarabel-sqp` `13 D² + 160 D` values; per collision check between states (one
//! sphere, two keys, `D = 6`) 31 and 287 values.

use clamp_api::budget::{f64s, require};
use clamp_api::{FactorGraph, Location, Result};

/// `D × D` blocks per state.
pub const PER_STATE_SQUARES: u128 = 16;

/// `D`-vectors per state.
pub const PER_STATE_VECTORS: u128 = 200;

/// Copies of every residual row and its Jacobian rows.
pub const PER_ROW_COPIES: u128 = 3;

/// Copies of a row the SQP holds as a constraint.
pub const QP_ROW_COPIES: u128 = 25;

/// Bytes of a problem of `states` states of dimension `dim` whose factors (besides the
/// prior's) have `rows` residual rows in all, each reading `keys` states.
pub fn problem_bytes(states: usize, dim: usize, rows: u128, keys: usize) -> u128 {
    let (n, d) = (states as u128, dim as u128);
    let per_state = PER_STATE_SQUARES
        .saturating_mul(d * d)
        .saturating_add(PER_STATE_VECTORS * d);
    let per_row = PER_ROW_COPIES.saturating_mul(1 + keys as u128 * d);
    f64s(
        n.saturating_mul(per_state)
            .saturating_add(rows.saturating_mul(per_row)),
    )
}

/// Refuse a problem of `states` states of dimension `dim` with `rows` event rows reading
/// `keys` states each, above the budget: bad input of `origin` at `location`, saying
/// `what` was asked for.
pub fn require_problem(
    states: usize,
    dim: usize,
    rows: u128,
    keys: usize,
    origin: &str,
    location: Location,
    what: &str,
) -> Result<()> {
    require(
        problem_bytes(states, dim, rows, keys),
        origin,
        location,
        what,
    )
}

/// Refuse a factor graph above the budget (every factor counted with its own rows and
/// keys; factor `k` as QP constraints when `constraint(k)`), before a solver allocates
/// for it.
pub fn require_graph(graph: &FactorGraph, constraint: &dyn Fn(usize) -> bool) -> Result<()> {
    let d = graph.state_dim as u128;
    let rows: u128 = graph
        .factors
        .iter()
        .enumerate()
        .map(|(k, f)| {
            let copies = if constraint(k) {
                QP_ROW_COPIES
            } else {
                PER_ROW_COPIES
            };
            let per_row = copies.saturating_mul(1 + f.keys().len() as u128 * d);
            (f.dim() as u128).saturating_mul(per_row)
        })
        .fold(0, u128::saturating_add);
    let bytes = problem_bytes(graph.num_states, graph.state_dim, 0, 0).saturating_add(f64s(rows));
    let constraint_rows: usize = (0..graph.factors.len())
        .filter(|&k| constraint(k))
        .map(|k| graph.factors[k].dim())
        .sum();
    let held = if constraint_rows > 0 {
        format!(", {constraint_rows} rows of them held as QP constraints")
    } else {
        String::new()
    };
    require(
        bytes,
        "MAP problem",
        Location::Whole,
        &format!(
            "a MAP problem of {} states of dimension {} with {} factors{held}",
            graph.num_states,
            graph.state_dim,
            graph.factors.len()
        ),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn estimates_grow_and_saturate() {
        assert_eq!(problem_bytes(1, 1, 0, 0), 8 * 216);
        assert_eq!(problem_bytes(0, 2, 10, 2), 8 * 10 * 3 * 5);
        assert_eq!(
            problem_bytes(usize::MAX, usize::MAX, u128::MAX, 2),
            u128::MAX
        );
        // A 3-D prior of a million steps: several GiB.
        assert!(problem_bytes(1_000_001, 6, 0, 0) > 4 << 30);
    }
}
