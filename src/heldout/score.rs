//! How far a reproduction is from the held-out demonstration, both on the prior's grid:
//! the RMSE of the positions, index by index, and the mean distance along the dynamic
//! time warping path (the shape, whatever the timing).

use crate::api::nalgebra::DMatrix;
use crate::prior::dtw;

/// The distances of one reproduction (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Score {
    /// `sqrt(mean_i ‖p_i − d_i‖²)`.
    pub rmse: f64,
    /// DTW cost over the number of matched pairs.
    pub dtw: f64,
}

/// Positions (the first `d` rows of `states`, `2d × N`) as one column-major slice.
fn positions(states: &DMatrix<f64>) -> Vec<f64> {
    let d = states.nrows() / 2;
    let mut out = Vec::with_capacity(d * states.ncols());
    for c in states.column_iter() {
        out.extend(c.iter().take(d));
    }
    out
}

/// Score `states` against `reference` (both `2d × N` states on the same grid).
pub fn score(states: &DMatrix<f64>, reference: &DMatrix<f64>) -> Score {
    let d = states.nrows() / 2;
    let (a, b) = (positions(states), positions(reference));
    let n = states.ncols();
    let sq: f64 = a.iter().zip(&b).map(|(x, y)| (x - y) * (x - y)).sum();
    let warp = dtw(&a, &b, d, None);
    Score {
        rmse: (sq / n as f64).sqrt(),
        dtw: warp.cost / warp.path.len() as f64,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_shifted_copy_scores_its_shift_and_a_delayed_one_only_in_rmse() {
        let n = 50;
        let curve = |i: usize| (i as f64 / 7.0).sin();
        let a = DMatrix::from_fn(2, n, |r, i| if r == 0 { curve(i) } else { 0.0 });
        let b = a.map(|v| v + 0.01);
        let s = score(&b, &a);
        assert!((s.rmse - 0.01).abs() < 1e-12);
        // The velocity row is shifted too, but only positions count.
        assert!((s.dtw - 0.01).abs() < 1e-3);
        let delayed = DMatrix::from_fn(2, n, |r, i| {
            if r == 0 {
                curve(i.saturating_sub(2))
            } else {
                0.0
            }
        });
        let s = score(&delayed, &a);
        assert!(s.rmse > 0.1);
        assert!(s.dtw < 0.3 * s.rmse, "{s:?}");
    }
}
