//! What the preprocessing and the learners allocate, estimated from the sizes before
//! anything is allocated and checked against the process-wide memory budget
//! ([`clamp_api::budget`]): a grid of a million steps, a demo with 300 columns (a state
//! dimension of 600, so `600 × 600` blocks per step) or a DTW of two long demos is
//! refused as bad input naming the flag or the file, instead of taking the machine's
//! memory.
//!
//! The estimates count `f64`s: a prior holds `Φ`, `Q` (`D × D`) and `u` per step; an
//! incremental posterior `L` (`q × q`), `P` (`p × q`) and `V` (`p × p`) per block and
//! step, twice where a uniform-weight posterior is kept; DTW one byte per visited cell.

use clamp_api::budget::f64s;

/// What one number of a prior costs from learning to its file: the matrix entry (8
/// bytes), its JSON value and its pretty-printed text while the file is formatted, and
/// the per-row vectors of both (measured: a 300-column demo's prior peaked at 7.7×, a
/// million steps of a 3-D prior at 12× the bare matrices).
const PRIOR_NUMBER_BYTES: u128 = 96;

/// Bytes a prior of `steps` transitions of state dimension `dim` needs while it is
/// learned and written ([`PRIOR_NUMBER_BYTES`] per number).
pub fn prior_bytes(steps: usize, dim: usize) -> u128 {
    let (steps, dim) = (steps as u128, dim as u128);
    let per_step = dim
        .saturating_mul(dim)
        .saturating_mul(2)
        .saturating_add(dim + 1);
    steps
        .saturating_add(1)
        .saturating_mul(per_step)
        .saturating_add(dim * dim)
        .saturating_mul(PRIOR_NUMBER_BYTES)
}

/// Bytes of `count` trajectories of `states` states of dimension `dim`.
pub fn trajectories_bytes(count: usize, states: usize, dim: usize) -> u128 {
    f64s(
        (count as u128)
            .saturating_mul(states as u128)
            .saturating_mul(dim as u128 + 1),
    )
}

/// Bytes of an incremental posterior over `steps` steps with blocks of the given output
/// sizes `p`, counting a uniform-weight copy of every block, at [`PRIOR_NUMBER_BYTES`]
/// per number: the posterior is written as the learner state (`--state`, `clamp update`)
/// as a prior is.
pub fn posterior_bytes(steps: usize, blocks: &[usize]) -> u128 {
    let per_step: u128 = blocks
        .iter()
        .map(|&p| {
            let (p, q) = (p as u128, p as u128 + 1);
            2 * (q * q + p * q + p * p)
        })
        .sum();
    (steps as u128)
        .saturating_mul(per_step)
        .saturating_mul(PRIOR_NUMBER_BYTES)
}

/// Bytes of the DTW of `n` reference samples against `m` demo samples with band radius
/// `band` (one direction byte per visited cell, two rows of costs).
pub fn dtw_bytes(n: usize, m: usize, band: Option<usize>) -> u128 {
    let width = match band {
        Some(r) => (2 * r as u128 + 1).min(m as u128),
        None => m as u128,
    };
    (n as u128)
        .saturating_mul(width)
        .saturating_add(f64s(2 * m as u128))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn estimates_grow_with_the_sizes_and_saturate() {
        assert_eq!(prior_bytes(1, 2), 96 * (2 * (2 * 4 + 3) + 4));
        assert!(prior_bytes(1_000_000, 6) > 600_000_000);
        assert!(prior_bytes(325, 600) > 1 << 30);
        assert_eq!(prior_bytes(usize::MAX, usize::MAX), u128::MAX);
        assert_eq!(posterior_bytes(1, &[2]), 96 * 2 * (9 + 6 + 4));
        assert_eq!(dtw_bytes(10, 20, Some(2)), 50 + 8 * 40);
        assert_eq!(dtw_bytes(10, 20, None), 200 + 8 * 40);
        assert_eq!(trajectories_bytes(2, 3, 4), 8 * 2 * 3 * 5);
    }
}
