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
use clamp_api::{Error, InputKind, Location, Result};

use crate::eigen::SymmetricEigen;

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
    ///
    /// A floor that is not a finite number (`variance_floor` times a data variance near
    /// the largest the learners accept) is bad input naming `variance_floor`.
    pub fn values(&self, scales: &[f64]) -> Result<Vec<f64>> {
        let values: Vec<f64> = scales
            .iter()
            .map(|s| self.relative * s + self.absolute)
            .collect();
        match values.iter().position(|v| !v.is_finite()) {
            None => Ok(values),
            Some(j) => Err(Error::input(
                "learner",
                Location::Field("variance_floor".into()),
                InputKind::InvalidValue,
                format!(
                    "variance_floor {:e} × the data variance {:e} of state coordinate {j} \
                     (+ variance_floor_abs {:e}) overflows; expected a smaller floor",
                    self.relative, scales[j], self.absolute
                ),
            )),
        }
    }
}

/// Buffers of [`apply_floor_with`] for `n × n` covariances, set up once per learning run.
#[derive(Debug, Clone)]
pub struct FloorScratch {
    inv: Vec<f64>,
    w: DMatrix<f64>,
    shifted: Vec<f64>,
    eig: SymmetricEigen,
}

impl FloorScratch {
    /// Buffers for `n × n` covariances.
    pub fn new(n: usize) -> Self {
        FloorScratch {
            inv: vec![0.0; n],
            w: DMatrix::zeros(n, n),
            shifted: vec![0.0; n * n],
            eig: SymmetricEigen::new(n),
        }
    }
}

/// Symmetrise `c` and raise it to at least `diag(f)` (module docs). Returns the largest
/// increase of a diagonal entry when anything was changed, `None` when `c ⪰ diag(f)`
/// already held. Non-finite entries are replaced by the floor. Afterwards `c` always
/// passes [`crate::dense::cholesky_slice`] (the same arithmetic as nalgebra's Cholesky, so
/// it passes `GaussMarkovPrior`'s SPD check too).
pub fn apply_floor(c: &mut DMatrix<f64>, f: &[f64]) -> Option<f64> {
    apply_floor_with(c, f, &mut FloorScratch::new(c.nrows()))
}

/// [`apply_floor`] with preallocated buffers: allocation-free (the eigen-decomposition,
/// needed when `c ⪰ diag(f)` fails the Cholesky test, is [`SymmetricEigen`]'s).
pub fn apply_floor_with(c: &mut DMatrix<f64>, f: &[f64], s: &mut FloorScratch) -> Option<f64> {
    let n = c.nrows();
    if c.iter().any(|v| !v.is_finite()) {
        c.fill(0.0);
        for j in 0..n {
            c[(j, j)] = f[j];
        }
        return Some(f.iter().copied().fold(0.0, f64::max));
    }
    // Symmetrise.
    for j in 0..n {
        for i in 0..j {
            let v = 0.5 * (c[(i, j)] + c[(j, i)]);
            c[(i, j)] = v;
            c[(j, i)] = v;
        }
    }
    for (iv, fv) in s.inv.iter_mut().zip(f) {
        *iv = 1.0 / fv.sqrt();
    }
    let inv = &s.inv;
    {
        let (cs, ws) = (c.as_slice(), s.w.as_mut_slice());
        for j in 0..n {
            for i in 0..n {
                ws[j * n + i] = cs[j * n + i] * inv[i] * inv[j];
            }
        }
    }
    // Fast path: W − I positive definite ⇒ C ≻ F; C itself must factor too (it does
    // whenever W − I does, barring rounding, and then nothing is changed).
    s.shifted.copy_from_slice(s.w.as_slice());
    for j in 0..n {
        s.shifted[j * n + j] -= 1.0;
    }
    if crate::dense::cholesky_slice(&mut s.shifted, n) && factors(c, &mut s.shifted) {
        return None;
    }
    if !s.eig.compute(s.w.as_slice()) {
        let eig = s.w.clone().symmetric_eigen();
        s.eig.values.copy_from_slice(eig.eigenvalues.as_slice());
        s.eig.vectors.copy_from_slice(eig.eigenvectors.as_slice());
    }
    let top = s
        .eig
        .values
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    let low = 1.0_f64.max(top * CONDITION_GUARD);
    for v in &mut s.eig.values {
        *v = v.max(low);
    }
    let (v, vals) = (&s.eig.vectors, &s.eig.values);
    let mut amount: f64 = 0.0;
    for j in 0..n {
        for i in 0..=j {
            let mut sum = 0.0;
            for k in 0..n {
                sum += v[k * n + i] * vals[k] * v[k * n + j];
            }
            let sum = sum / (inv[i] * inv[j]);
            if i == j {
                amount = amount.max(sum - c[(j, j)]);
            }
            c[(i, j)] = sum;
            c[(j, i)] = sum;
        }
    }
    let mut bump = 1e-12;
    while !factors(c, &mut s.shifted) && bump < 1.0 {
        for j in 0..n {
            let add = bump * c[(j, j)].max(f[j]);
            c[(j, j)] += add;
            amount = amount.max(add);
        }
        bump *= 10.0;
    }
    if !factors(c, &mut s.shifted) {
        // Unreachable in practice; a positive diagonal always factors.
        for j in 0..n {
            let d = c[(j, j)].max(f[j]);
            c.column_mut(j).fill(0.0);
            c[(j, j)] = d;
            amount = amount.max(d);
        }
    }
    Some(amount.max(0.0))
}

/// Whether `c` has a Cholesky factor (computed in `buf`).
fn factors(c: &DMatrix<f64>, buf: &mut [f64]) -> bool {
    buf.copy_from_slice(c.as_slice());
    crate::dense::cholesky_slice(buf, c.nrows())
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
