//! The variance floor that keeps every covariance symmetric positive definite.
//!
//! The floor of coordinate `j` is `f_j = relative · s_j² + absolute`, where `s_j²` is the
//! coordinate's data scale ([`crate::CoordinateScale`]). A covariance `C` is floored in the
//! whitened frame `F^{-1/2} C F^{-1/2}` (`F = diag(f)`): its eigenvalues are raised to at
//! least 1 (and to at least `1e-10` times the largest, a conditioning guard), so that
//! afterwards `C ⪰ F`; should rounding still defeat a Cholesky factorisation, the diagonal
//! is raised by `1e-12·C_jj`, then ten times more, until it factors. Directions the data determine well are left alone; a `C` that is
//! already `⪰ F` is not touched at all.

use clamp_api::nalgebra::DMatrix;

/// Smallest eigenvalue, relative to the largest, that the floor lets through.
pub const CONDITION_GUARD: f64 = 1e-10;

/// Floor parameters (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Floor {
    /// Relative floor, times each coordinate's data variance.
    pub relative: f64,
    /// Absolute floor added to the relative one (units²).
    pub absolute: f64,
}

impl Floor {
    /// The floor of every coordinate, given the data scales².
    pub fn values(&self, scales: &[f64]) -> Vec<f64> {
        scales
            .iter()
            .map(|s| self.relative * s + self.absolute)
            .collect()
    }
}

/// Symmetrise `c` and raise it to at least `diag(f)` (module docs). Returns the largest
/// increase of a diagonal entry when anything was changed, `None` when `c ⪰ diag(f)`
/// already held. Non-finite entries are replaced by the floor.
pub fn apply_floor(c: &mut DMatrix<f64>, f: &[f64]) -> Option<f64> {
    let n = c.nrows();
    if c.iter().any(|v| !v.is_finite()) {
        c.fill(0.0);
        for j in 0..n {
            c[(j, j)] = f[j];
        }
        return Some(f.iter().copied().fold(0.0, f64::max));
    }
    let inv: Vec<f64> = f.iter().map(|v| 1.0 / v.sqrt()).collect();
    let mut w = DMatrix::zeros(n, n);
    for j in 0..n {
        for i in 0..n {
            w[(i, j)] = 0.5 * (c[(i, j)] + c[(j, i)]) * inv[i] * inv[j];
        }
    }
    // Fast path: W − I positive definite ⇒ C ≻ F.
    let mut shifted = w.clone();
    for j in 0..n {
        shifted[(j, j)] -= 1.0;
    }
    if crate::dense::cholesky_in_place(&mut shifted) {
        for j in 0..n {
            for i in 0..j {
                let v = 0.5 * (c[(i, j)] + c[(j, i)]);
                c[(i, j)] = v;
                c[(j, i)] = v;
            }
        }
        return None;
    }
    let eig = w.symmetric_eigen();
    let top = eig.eigenvalues.max();
    let low = 1.0_f64.max(top * CONDITION_GUARD);
    let vals = eig.eigenvalues.map(|v| v.max(low));
    let v = &eig.eigenvectors;
    let mut amount: f64 = 0.0;
    for j in 0..n {
        for i in 0..=j {
            let mut s = 0.0;
            for k in 0..n {
                s += v[(i, k)] * vals[k] * v[(j, k)];
            }
            let s = s / (inv[i] * inv[j]);
            if i == j {
                amount = amount.max(s - c[(j, j)]);
            }
            c[(i, j)] = s;
            c[(j, i)] = s;
        }
    }
    let mut bump = 1e-12;
    while c.clone().cholesky().is_none() && bump < 1.0 {
        for j in 0..n {
            let add = bump * c[(j, j)].max(f[j]);
            c[(j, j)] += add;
            amount = amount.max(add);
        }
        bump *= 10.0;
    }
    Some(amount.max(0.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_becomes_the_floor_and_large_is_untouched() {
        let mut c = DMatrix::zeros(2, 2);
        let a = apply_floor(&mut c, &[1e-6, 4e6]).unwrap();
        assert!((c[(0, 0)] - 1e-6).abs() < 1e-18 && (c[(1, 1)] - 4e6).abs() < 1e-6);
        assert!((a - 4e6).abs() < 1e-6);
        let mut big = DMatrix::from_row_slice(2, 2, &[2.0, 0.5, 0.5, 1.0]);
        let before = big.clone();
        assert_eq!(apply_floor(&mut big, &[0.1, 0.1]), None);
        assert_eq!(big, before);
    }

    #[test]
    fn huge_nearly_singular_covariances_end_up_factorable() {
        // A Q seen in practice: entries up to 5e9 of rank ~1 over a 1e-10 floor.
        let q = [
            1037488707.5325181,
            575963899.4353067,
            2305530461.183434,
            -10912377.566035762,
            575963899.4353067,
            319747493.1973062,
            1279919776.5229375,
            -6058027.898917949,
            2305530461.183434,
            1279919776.5229375,
            5123401024.852211,
            -24249727.924524553,
            -10912377.566035762,
            -6058027.898917949,
            -24249727.924524553,
            114777.13760078516,
        ];
        let mut c = DMatrix::from_column_slice(4, 4, &q);
        apply_floor(&mut c, &[1e-10, 1e-10, 1e-9, 1e-9]);
        assert!(c.clone().cholesky().is_some());
    }

    #[test]
    fn rank_one_gets_raised_only_across() {
        // C = v vᵀ with v = (1, 1): the (1,1) direction keeps its variance 2.
        let mut c = DMatrix::from_element(2, 2, 1.0);
        apply_floor(&mut c, &[0.01, 0.01]).unwrap();
        assert!(c.clone().cholesky().is_some());
        let e = c.symmetric_eigen().eigenvalues;
        let (lo, hi) = (e.min(), e.max());
        assert!((lo - 0.01).abs() < 1e-12 && (hi - 2.0).abs() < 1e-12);
    }
}
