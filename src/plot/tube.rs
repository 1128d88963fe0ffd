//! A prior's mean path and its ±1σ tube in a view: the band of half-width σ across the
//! projected mean, σ from the projected position covariance of each state.

use crate::api::nalgebra::{Matrix3, Vector3};
use crate::api::{GaussMarkovPrior, PointBody};
use crate::prior::{rollout, Rollout};

use super::view::{View, P2};

/// A prior's rollout, reduced to what the plots need.
pub(crate) struct Spread {
    /// Mean position of every state (2-D data in `z = 0`).
    pub mean: Vec<Vector3<f64>>,
    /// Covariance of the (up to three) position coordinates of every state.
    pub cov: Vec<Matrix3<f64>>,
}

impl Spread {
    /// Roll out `prior` (mean and covariance of every state).
    pub fn of(prior: &GaussMarkovPrior) -> Spread {
        Spread::from_rollout(&rollout(prior), prior.position_dim())
    }

    /// The positions of a rollout over `d` position coordinates.
    pub fn from_rollout(r: &Rollout, d: usize) -> Spread {
        let k = d.min(3);
        Spread {
            mean: r
                .means
                .iter()
                .map(|m| PointBody::point(&m.as_slice()[..d.min(m.len())]))
                .collect(),
            cov: r
                .covs
                .iter()
                .map(|c| {
                    Matrix3::from_fn(|a, b| {
                        if a < k && b < k && a < c.nrows() && b < c.ncols() {
                            c[(a, b)]
                        } else {
                            0.0
                        }
                    })
                })
                .collect(),
        }
    }

    /// The projected mean path, and the 1σ ellipse of the projected position
    /// covariance of every state (their union is the ±1σ tube), each sampled at
    /// `ELLIPSE` points.
    pub fn tube(&self, view: &View) -> (Vec<P2>, Vec<Vec<P2>>) {
        let mean: Vec<P2> = self.mean.iter().map(|p| view.project(p)).collect();
        let ellipses = mean
            .iter()
            .zip(&self.cov)
            .map(|(m, c)| ellipse(*m, view.project_cov(c)))
            .collect();
        (mean, ellipses)
    }
}

/// Points on an ellipse.
const ELLIPSE: usize = 32;

/// The 1σ ellipse about `m` of the 2×2 covariance `[sxx, sxy, syy]`: `m + L·(cos t,
/// sin t)` with `L Lᵀ` the covariance (Cholesky; a non-positive or non-finite variance
/// counts as 0).
fn ellipse(m: P2, [sxx, sxy, syy]: [f64; 3]) -> Vec<P2> {
    let ok = |v: f64| if v.is_finite() { v.max(0.0) } else { 0.0 };
    let a = ok(sxx).sqrt();
    let b = if a > 1e-300 && sxy.is_finite() {
        sxy / a
    } else {
        0.0
    };
    let c = ok(ok(syy) - b * b).sqrt();
    (0..ELLIPSE)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / ELLIPSE as f64;
            (m.0 + a * t.cos(), m.1 + b * t.cos() + c * t.sin())
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::api::nalgebra::{DMatrix, DVector};

    fn straight(cov: DMatrix<f64>) -> Rollout {
        Rollout {
            means: (0..5)
                .map(|i| DVector::from_vec(vec![i as f64, 0.0, 0.5, 1.0, 0.0, 0.0]))
                .collect(),
            covs: vec![cov; 5],
        }
    }

    #[test]
    fn ellipses_have_the_projected_sigmas() {
        let mut c = DMatrix::zeros(6, 6);
        c[(0, 0)] = 9.0; // σ_x = 3
        c[(1, 1)] = 0.04; // σ_y = 0.2
        c[(2, 2)] = 0.25; // σ_z = 0.5
        let s = Spread::from_rollout(&straight(c), 3);
        let (mean, ellipses) = s.tube(&View::top());
        assert_eq!((mean.len(), ellipses.len()), (5, 5));
        let e = &ellipses[2];
        let (xs, ys): (Vec<f64>, Vec<f64>) = e.iter().copied().unzip();
        let max = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        assert!((max(&xs) - (2.0 + 3.0)).abs() < 1e-12);
        assert!((max(&ys) - 0.2).abs() < 0.2 * (1.0 - (std::f64::consts::PI / 16.0).cos()) + 1e-12);
        let (_, side) = s.tube(&View::side(false));
        assert!(
            (side[0]
                .iter()
                .map(|p| p.1)
                .fold(f64::NEG_INFINITY, f64::max)
                - 1.0)
                .abs()
                < 0.02
        );
    }

    #[test]
    fn correlated_ellipse_matches_its_covariance() {
        // Sample covariance of the ellipse points (uniform in t) is half the covariance.
        let cov = [0.5, 0.3, 0.4];
        let e = ellipse((1.0, -1.0), cov);
        let n = e.len() as f64;
        let sxx: f64 = e.iter().map(|p| (p.0 - 1.0).powi(2)).sum::<f64>() / n;
        let sxy: f64 = e.iter().map(|p| (p.0 - 1.0) * (p.1 + 1.0)).sum::<f64>() / n;
        let syy: f64 = e.iter().map(|p| (p.1 + 1.0).powi(2)).sum::<f64>() / n;
        for (got, want) in [(sxx, cov[0]), (sxy, cov[1]), (syy, cov[2])] {
            assert!((2.0 * got - want).abs() < 1e-12, "{got} vs {want}");
        }
        // Degenerate covariances give a point or a segment, never NaN.
        for cov in [
            [0.0; 3],
            [-1.0, 0.0, 0.0],
            [f64::NAN, 1.0, 1.0],
            [0.0, 0.0, 1.0],
        ] {
            assert!(ellipse((0.0, 0.0), cov)
                .iter()
                .all(|p| p.0.is_finite() && p.1.is_finite()));
        }
    }
}
