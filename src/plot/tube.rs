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

    /// The projected mean path and the ±1σ band around it as one closed polygon (the
    /// upper side forward, the lower side back).
    pub fn tube(&self, view: &View) -> (Vec<P2>, Vec<P2>) {
        let mean: Vec<P2> = self.mean.iter().map(|p| view.project(p)).collect();
        let normals = normals(&mean);
        let mut upper = Vec::with_capacity(mean.len());
        let mut lower = Vec::with_capacity(mean.len());
        for ((m, n), c) in mean.iter().zip(&normals).zip(&self.cov) {
            let [sxx, sxy, syy] = view.project_cov(c);
            let var = n.0 * n.0 * sxx + 2.0 * n.0 * n.1 * sxy + n.1 * n.1 * syy;
            let s = if var.is_finite() {
                var.max(0.0).sqrt()
            } else {
                0.0
            };
            upper.push((m.0 + s * n.0, m.1 + s * n.1));
            lower.push((m.0 - s * n.0, m.1 - s * n.1));
        }
        lower.reverse();
        upper.extend(lower);
        (mean, upper)
    }
}

/// Unit normals of a polyline from central differences; where the path does not move,
/// the nearest defined normal, and `(0, 1)` for a path that never moves.
fn normals(points: &[P2]) -> Vec<P2> {
    let n = points.len();
    let mut out: Vec<Option<P2>> = (0..n)
        .map(|i| {
            let (a, b) = (points[i.saturating_sub(1)], points[(i + 1).min(n - 1)]);
            let (dx, dy) = (b.0 - a.0, b.1 - a.1);
            let len = dx.hypot(dy);
            (len > 1e-12 && len.is_finite()).then(|| (-dy / len, dx / len))
        })
        .collect();
    for i in 1..n {
        if out[i].is_none() {
            out[i] = out[i - 1];
        }
    }
    for i in (0..n.saturating_sub(1)).rev() {
        if out[i].is_none() {
            out[i] = out[i + 1];
        }
    }
    out.into_iter().map(|o| o.unwrap_or((0.0, 1.0))).collect()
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
    fn tube_of_a_straight_path_is_sigma_wide_across_it() {
        let mut c = DMatrix::zeros(6, 6);
        c[(0, 0)] = 9.0; // along the path: does not widen the band
        c[(1, 1)] = 0.04; // σ_y = 0.2
        c[(2, 2)] = 0.25; // σ_z = 0.5
        let s = Spread::from_rollout(&straight(c), 3);
        let (mean, band) = s.tube(&View::top());
        assert_eq!(mean.len(), 5);
        assert_eq!(band.len(), 10);
        for (i, p) in band.iter().take(5).enumerate() {
            assert!((p.0 - i as f64).abs() < 1e-12 && (p.1 - 0.2).abs() < 1e-12);
        }
        assert!((band[5].1 + 0.2).abs() < 1e-12 && (band[5].0 - 4.0).abs() < 1e-12);
        let (_, band) = s.tube(&View::side(false));
        assert!((band[0].1 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_path_that_never_moves_still_gets_a_band() {
        let r = Rollout {
            means: vec![DVector::from_vec(vec![1.0, 2.0, 0.0, 0.0]); 3],
            covs: vec![DMatrix::identity(4, 4) * 0.01; 3],
        };
        let (_, band) = Spread::from_rollout(&r, 2).tube(&View::top());
        assert!(band.iter().all(|p| (p.0 - 1.0).abs() < 1e-12));
        assert!((band[0].1 - 2.1).abs() < 1e-12);
        assert!(normals(&[]).is_empty());
    }
}
