//! The two baselines a learned prior must beat on held-out demonstrations: the straight
//! line from start to goal, and the mean demonstration with its start and end offsets
//! blended linearly along it. Both are on the grid of the training trajectories, with
//! velocities from the same formula (central differences of the positions).

use crate::api::nalgebra::DMatrix;
use crate::api::Trajectory;

/// `2d × N` states of positions `p` (`d × N`) on `times`, velocities by differences.
fn with_velocities(p: &DMatrix<f64>, times: &[f64]) -> DMatrix<f64> {
    let (d, n) = (p.nrows(), p.ncols());
    DMatrix::from_fn(2 * d, n, |r, i| {
        if r < d {
            return p[(r, i)];
        }
        let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
        (p[(r - d, b)] - p[(r - d, a)]) / (times[b] - times[a])
    })
}

/// Progress `τ_i ∈ [0, 1]` of each grid time.
fn progress(times: &[f64]) -> impl Iterator<Item = f64> + '_ {
    let (t0, span) = (times[0], times[times.len() - 1] - times[0]);
    times.iter().map(move |t| (t - t0) / span)
}

/// The straight line from `start` to `goal`, at constant speed over `times`.
pub fn straight_line(start: &[f64], goal: &[f64], times: &[f64]) -> DMatrix<f64> {
    let d = start.len();
    let tau: Vec<f64> = progress(times).collect();
    let p = DMatrix::from_fn(d, times.len(), |r, i| {
        start[r] + (goal[r] - start[r]) * tau[i]
    });
    with_velocities(&p, times)
}

/// The mean of `training` (on one grid) moved to `start` and `goal`: at progress `τ`,
/// `m(τ) + (start − m(0))(1 − τ) + (goal − m(1)) τ`.
pub fn blended_mean(training: &[Trajectory], start: &[f64], goal: &[f64]) -> DMatrix<f64> {
    let first = &training[0];
    let (d, n, times) = (first.position_dim(), first.len(), first.times());
    let k = training.len() as f64;
    let mean = DMatrix::from_fn(d, n, |r, i| {
        training.iter().map(|t| t.position(i)[r]).sum::<f64>() / k
    });
    let tau: Vec<f64> = progress(times).collect();
    let p = DMatrix::from_fn(d, n, |r, i| {
        let (s0, s1) = (start[r] - mean[(r, 0)], goal[r] - mean[(r, n - 1)]);
        mean[(r, i)] + s0 * (1.0 - tau[i]) + s1 * tau[i]
    });
    with_velocities(&p, times)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_baselines_start_and_end_where_asked() {
        let times: Vec<f64> = (0..11).map(|i| i as f64 * 0.2).collect();
        let line = straight_line(&[0.0, 1.0], &[2.0, 1.0], &times);
        assert_eq!(line[(0, 5)], 1.0);
        assert!((line[(2, 5)] - 1.0).abs() < 1e-12, "speed 2 m / 2 s");
        let demo = |shift: f64| {
            let s = DMatrix::from_fn(4, 11, |r, i| match r {
                0 => i as f64 * 0.1 + shift,
                1 => (i as f64 * 0.3).sin(),
                _ => 0.0,
            });
            Trajectory::new(vec!["x".into(), "y".into()], times.clone(), s).unwrap()
        };
        let training = [demo(0.0), demo(0.2)];
        let b = blended_mean(&training, &[5.0, 0.0], &[7.0, 1.0]);
        assert!((b[(0, 0)] - 5.0).abs() < 1e-12 && (b[(1, 0)] - 0.0).abs() < 1e-12);
        assert!((b[(0, 10)] - 7.0).abs() < 1e-12 && (b[(1, 10)] - 1.0).abs() < 1e-12);
        // In between, the mean's shape: y follows sin, offset by a linear blend.
        let off = 1.0 - 3.0f64.sin();
        assert!((b[(1, 5)] - (1.5f64.sin() + 0.5 * off)).abs() < 1e-12);
    }
}
