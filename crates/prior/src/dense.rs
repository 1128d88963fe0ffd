//! Small dense kernels on column-major matrices that allocate nothing: in-place
//! Cholesky, solves with the factor, and the rank-one update of a factor.

use clamp_api::nalgebra::DMatrix;

/// Overwrite the lower triangle of the symmetric `a` with its Cholesky factor `L`
/// (`a = L Lᵀ`); the strict upper triangle is zeroed. Returns `false` (and leaves `a`
/// partly overwritten) when a pivot is not positive and finite.
pub fn cholesky_in_place(a: &mut DMatrix<f64>) -> bool {
    let n = a.nrows();
    cholesky_slice(a.as_mut_slice(), n)
}

/// [`cholesky_in_place`] on a column-major `n × n` slice. Left-looking by columns, so
/// every inner loop runs down a contiguous column.
pub fn cholesky_slice(a: &mut [f64], n: usize) -> bool {
    debug_assert_eq!(a.len(), n * n);
    for j in 0..n {
        let (done, rest) = a.split_at_mut(j * n);
        let col = &mut rest[..n];
        for k in 0..j {
            let ck = &done[k * n..(k + 1) * n];
            let f = ck[j];
            for (ci, &lk) in col[j..].iter_mut().zip(&ck[j..]) {
                *ci -= f * lk;
            }
        }
        let d = col[j];
        if !(d > 0.0 && d.is_finite()) {
            return false;
        }
        let d = d.sqrt();
        col[j] = d;
        for ci in &mut col[j + 1..] {
            *ci /= d;
        }
        for ci in &mut col[..j] {
            *ci = 0.0;
        }
    }
    true
}

/// Solve `L z = b` in place (`b` of length `n`), `L` lower triangular, column-major.
pub fn forward_in_place(l: &[f64], n: usize, b: &mut [f64]) {
    for k in 0..n {
        let col = &l[k * n..(k + 1) * n];
        let bk = b[k] / col[k];
        b[k] = bk;
        for (bi, &lik) in b[k + 1..n].iter_mut().zip(&col[k + 1..]) {
            *bi -= lik * bk;
        }
    }
}

/// Solve `Lᵀ x = z` in place (`z` of length `n`), `L` lower triangular, column-major.
pub fn backward_in_place(l: &[f64], n: usize, z: &mut [f64]) {
    for i in (0..n).rev() {
        let col = &l[i * n..(i + 1) * n];
        let mut s = z[i];
        for (&lki, &xk) in col[i + 1..].iter().zip(&z[i + 1..n]) {
            s -= lki * xk;
        }
        z[i] = s / col[i];
    }
}

/// Solve `L Lᵀ X = B` in place (`B` is `n × r`), `L` lower triangular. The right-hand
/// sides advance together, one reciprocal of each pivot serving all of them, so that their
/// independent chains overlap.
pub fn solve_in_place(l: &DMatrix<f64>, b: &mut DMatrix<f64>) {
    let n = l.nrows();
    let ls = l.as_slice();
    let bs = b.as_mut_slice();
    for k in 0..n {
        let col = &ls[k * n..(k + 1) * n];
        let inv = 1.0 / col[k];
        for bc in bs.chunks_exact_mut(n) {
            let bk = bc[k] * inv;
            bc[k] = bk;
            for (bi, &lik) in bc[k + 1..].iter_mut().zip(&col[k + 1..]) {
                *bi -= lik * bk;
            }
        }
    }
    for i in (0..n).rev() {
        let col = &ls[i * n..(i + 1) * n];
        let inv = 1.0 / col[i];
        for bc in bs.chunks_exact_mut(n) {
            let mut s = bc[i];
            for (&lki, &xk) in col[i + 1..].iter().zip(&bc[i + 1..]) {
                s -= lki * xk;
            }
            bc[i] = s * inv;
        }
    }
}

/// Replace the factor `L` of `R = L Lᵀ` by the factor of `R + x xᵀ` (stable rotations);
/// `x` is used as scratch. The rotation radius is `√(L_kk² + x_k²)` (not `hypot`: entries
/// beyond `1e150` would overflow, far outside any data this learns from).
pub fn rank_one_update(l: &mut DMatrix<f64>, x: &mut [f64]) {
    let n = l.nrows();
    let ls = l.as_mut_slice();
    for k in 0..n {
        let col = &mut ls[k * n..(k + 1) * n];
        let lkk = col[k];
        let xk = x[k];
        let r = (lkk * lkk + xk * xk).sqrt();
        let c = r / lkk;
        let s = xk / lkk;
        let inv_c = 1.0 / c;
        col[k] = r;
        for (lik, xi) in col[k + 1..].iter_mut().zip(&mut x[k + 1..n]) {
            let v = (*lik + s * *xi) * inv_c;
            *lik = v;
            *xi = c * *xi - s * v;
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
