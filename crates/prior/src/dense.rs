//! Small dense kernels on column-major matrices that allocate nothing: in-place
//! Cholesky, solves with the factor, and the rank-one update of a factor.

use clamp_api::nalgebra::DMatrix;

/// Overwrite the lower triangle of the symmetric `a` with its Cholesky factor `L`
/// (`a = L Lᵀ`); the strict upper triangle is zeroed. Returns `false` (and leaves `a`
/// partly overwritten) when a pivot is not positive and finite.
pub fn cholesky_in_place(a: &mut DMatrix<f64>) -> bool {
    let n = a.nrows();
    for j in 0..n {
        let mut d = a[(j, j)];
        for k in 0..j {
            d -= a[(j, k)] * a[(j, k)];
        }
        if !(d > 0.0 && d.is_finite()) {
            return false;
        }
        let d = d.sqrt();
        a[(j, j)] = d;
        for i in j + 1..n {
            let mut s = a[(i, j)];
            for k in 0..j {
                s -= a[(i, k)] * a[(j, k)];
            }
            a[(i, j)] = s / d;
        }
        for i in 0..j {
            a[(i, j)] = 0.0;
        }
    }
    true
}

/// Solve `L Lᵀ X = B` in place (`B` is `n × r`), `L` lower triangular.
pub fn solve_in_place(l: &DMatrix<f64>, b: &mut DMatrix<f64>) {
    let n = l.nrows();
    for c in 0..b.ncols() {
        for i in 0..n {
            let mut s = b[(i, c)];
            for k in 0..i {
                s -= l[(i, k)] * b[(k, c)];
            }
            b[(i, c)] = s / l[(i, i)];
        }
        for i in (0..n).rev() {
            let mut s = b[(i, c)];
            for k in i + 1..n {
                s -= l[(k, i)] * b[(k, c)];
            }
            b[(i, c)] = s / l[(i, i)];
        }
    }
}

/// Replace the factor `L` of `R = L Lᵀ` by the factor of `R + x xᵀ` (stable rotations);
/// `x` is used as scratch.
pub fn rank_one_update(l: &mut DMatrix<f64>, x: &mut [f64]) {
    let n = l.nrows();
    for k in 0..n {
        let lkk = l[(k, k)];
        let r = lkk.hypot(x[k]);
        let c = r / lkk;
        let s = x[k] / lkk;
        l[(k, k)] = r;
        for i in k + 1..n {
            let lik = (l[(i, k)] + s * x[i]) / c;
            l[(i, k)] = lik;
            x[i] = c * x[i] - s * lik;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spd() -> DMatrix<f64> {
        let a = DMatrix::from_fn(4, 4, |i, j| ((i * 7 + j * 3) % 5) as f64 - 1.5);
        &a * a.transpose() + DMatrix::identity(4, 4)
    }

    #[test]
    fn factor_solve_and_update_agree_with_nalgebra() {
        let r = spd();
        let mut l = r.clone();
        assert!(cholesky_in_place(&mut l));
        assert!((&l * l.transpose() - &r).amax() < 1e-12);
        let b = DMatrix::from_fn(4, 2, |i, j| (i + 2 * j) as f64);
        let mut x = b.clone();
        solve_in_place(&l, &mut x);
        assert!((&r * &x - &b).amax() < 1e-10);
        let v = [0.5, -1.0, 2.0, 0.25];
        let mut w = v;
        rank_one_update(&mut l, &mut w);
        let vv = DMatrix::from_column_slice(4, 1, &v);
        let want = &r + &vv * vv.transpose();
        assert!((&l * l.transpose() - want).amax() < 1e-12);
        let mut bad = -DMatrix::identity(2, 2);
        assert!(!cholesky_in_place(&mut bad));
    }
}
