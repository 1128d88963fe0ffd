//! [`BlockTridiagonal`]: the Cholesky factorisation `A = L Lᵀ` of a symmetric
//! block-tridiagonal matrix with `d × d` blocks — the normal equations of a graph whose
//! factors touch at most two consecutive states. `L` is block lower-bidiagonal, with
//! lower-triangular diagonal blocks `L_b` and sub-diagonal blocks `U_bᵀ`,
//! `U_b = L_{b−1}⁻¹ A_{b−1,b}`, so that `L_b L_bᵀ = A_bb − U_bᵀ U_b`. No fill, no symbolic
//! analysis, about `2 d³` flops per block; all buffers are allocated once.

/// Block-tridiagonal Cholesky factor, read from the upper-triangular CSC values of the
/// state-block pattern of [`NormalEquations`](crate::linear::NormalEquations).
pub(crate) struct BlockTridiagonal {
    d: usize,
    /// Whether block `b` couples to block `b − 1` (its CSC columns start with `d` rows
    /// of `A_{b−1,b}`).
    coupled: Vec<bool>,
    /// `L_b`, column-major `d × d` (lower triangle used), one per block.
    diag: Vec<f64>,
    /// `U_b`, row-major `d × d`, one per block (zero for block 0 and uncoupled ones).
    upper: Vec<f64>,
    /// `1 / (L_b)_ii`, so the substitutions multiply (a division is ~10× slower).
    inverse_pivots: Vec<f64>,
}

impl BlockTridiagonal {
    /// Buffers for `blocks` diagonal blocks of size `d`; `coupled[b]` says whether
    /// `A_{b−1,b}` is in the pattern.
    pub(crate) fn new(d: usize, coupled: Vec<bool>) -> Self {
        let blocks = coupled.len();
        BlockTridiagonal {
            d,
            coupled,
            diag: vec![0.0; blocks * d * d],
            upper: vec![0.0; blocks * d * d],
            inverse_pivots: vec![0.0; blocks * d],
        }
    }

    /// Factor `A + λ · diag(max(A_ii, floor))` from the upper-triangular CSC `values`
    /// with column pointers `col_ptr` (the layout of the state-block pattern). Returns
    /// `false` when a pivot is not positive (not numerically positive definite).
    pub(crate) fn factor(
        &mut self,
        col_ptr: &[usize],
        values: &[f64],
        lambda: f64,
        floor: f64,
    ) -> bool {
        match self.d {
            3 => self.factor_sized::<3>(col_ptr, values, lambda, floor),
            6 => self.factor_sized::<6>(col_ptr, values, lambda, floor),
            14 => self.factor_sized::<14>(col_ptr, values, lambda, floor),
            _ => self.factor_sized::<0>(col_ptr, values, lambda, floor),
        }
    }

    /// [`Self::factor`] with the block size known at compile time (`D > 0`: the
    /// common state sizes, so the block loops unroll) or read at run time (`D = 0`).
    #[inline(always)]
    fn factor_sized<const D: usize>(
        &mut self,
        col_ptr: &[usize],
        values: &[f64],
        lambda: f64,
        floor: f64,
    ) -> bool {
        let d = if D == 0 { self.d } else { D };
        let dd = d * d;
        for b in 0..self.coupled.len() {
            let (prev, rest) = self.diag.split_at_mut(b * dd);
            let l = &mut rest[..dd];
            let (inv_prev, inv_rest) = self.inverse_pivots.split_at_mut(b * d);
            let u = &mut self.upper[b * dd..(b + 1) * dd];
            let above = if self.coupled[b] { d } else { 0 };
            // S = A_bb (lower triangle from the stored upper one), damped.
            for c in 0..d {
                let col = &values[col_ptr[b * d + c] + above..col_ptr[b * d + c + 1]];
                for (r, &v) in col.iter().enumerate() {
                    l[c + r * d] = v;
                }
                let s = &mut l[c + c * d];
                *s += lambda * s.max(floor);
            }
            if above > 0 {
                // U_b = L_{b−1}⁻¹ A_{b−1,b} (row-major: forward substitution one row of
                // U at a time, over all its columns), then S −= U_bᵀ U_b (one rank-one
                // update per row of U).
                let lp = &prev[(b - 1) * dd..b * dd];
                for c in 0..d {
                    let start = col_ptr[b * d + c];
                    for (r, &v) in values[start..start + d].iter().enumerate() {
                        u[r * d + c] = v;
                    }
                }
                for i in 0..d {
                    let (done, rest) = u.split_at_mut(i * d);
                    let ui = &mut rest[..d];
                    for k in 0..i {
                        let lik = lp[i + k * d];
                        for (a, &b) in ui.iter_mut().zip(&done[k * d..(k + 1) * d]) {
                            *a -= lik * b;
                        }
                    }
                    let inv = inv_prev[(b - 1) * d + i];
                    ui.iter_mut().for_each(|a| *a *= inv);
                }
                for k in 0..d {
                    let uk = &u[k * d..(k + 1) * d];
                    for j in 0..d {
                        let ukj = uk[j];
                        for (s, &a) in l[j * d + j..(j + 1) * d].iter_mut().zip(&uk[j..]) {
                            *s -= a * ukj;
                        }
                    }
                }
            } else {
                u.fill(0.0);
            }
            if !cholesky_in_place::<D>(l, &mut inv_rest[..d], d) {
                return false;
            }
        }
        true
    }

    /// The diagonal of `A⁻¹` for the last factored `A = L Lᵀ` into `out` (one entry per
    /// unknown): the inverse's diagonal blocks by the backward recursion
    /// `Σ_b = L_b⁻ᵀ L_b⁻¹ + M_b Σ_{b+1} M_bᵀ`, `M_b = L_b⁻ᵀ U_{b+1}` (Takahashi's, for a
    /// block-bidiagonal factor), `O(d³)` per block.
    pub(crate) fn inverse_diagonal(&self, out: &mut [f64]) {
        match self.d {
            3 => self.inverse_diagonal_sized::<3>(out),
            6 => self.inverse_diagonal_sized::<6>(out),
            14 => self.inverse_diagonal_sized::<14>(out),
            _ => self.inverse_diagonal_sized::<0>(out),
        }
    }

    /// [`Self::inverse_diagonal`] with the block size known at compile time (`D > 0`)
    /// or read at run time (`D = 0`).
    fn inverse_diagonal_sized<const D: usize>(&self, out: &mut [f64]) {
        let d = if D == 0 { self.d } else { D };
        let dd = d * d;
        // Column-major d × d work blocks: L_b⁻¹, M_b, M_b Σ_{b+1}, Σ_b and Σ_{b+1}.
        let mut inv_l = vec![0.0; dd];
        let mut m = vec![0.0; dd];
        let mut ms = vec![0.0; dd];
        let mut sigma = vec![0.0; dd];
        let mut next = vec![0.0; dd];
        for b in (0..self.coupled.len()).rev() {
            let l = &self.diag[b * dd..(b + 1) * dd];
            let piv = &self.inverse_pivots[b * d..(b + 1) * d];
            // L⁻¹ by forward substitution of the unit vectors (lower triangular).
            inv_l.fill(0.0);
            for j in 0..d {
                let col = &mut inv_l[j * d..(j + 1) * d];
                col[j] = piv[j];
                for i in j + 1..d {
                    let v: f64 = (j..i).map(|k| l[i + k * d] * col[k]).sum();
                    col[i] = -v * piv[i];
                }
            }
            // Σ_b = L⁻ᵀ L⁻¹: entry (i, j) is column i of L⁻¹ dotted with column j (the
            // upper triangle, i ≤ j; columns start at their diagonal).
            for j in 0..d {
                let cj = &inv_l[j * d..(j + 1) * d];
                for i in 0..=j {
                    let ci = &inv_l[i * d..(i + 1) * d];
                    sigma[i + j * d] = ci[j..].iter().zip(&cj[j..]).map(|(a, c)| a * c).sum();
                }
            }
            if b + 1 < self.coupled.len() && self.coupled[b + 1] {
                // M = L⁻ᵀ U_{b+1} (U row-major): (i, j) = Σ_k L⁻¹(k, i) U(k, j).
                let u = &self.upper[(b + 1) * dd..(b + 2) * dd];
                for j in 0..d {
                    for i in 0..d {
                        m[i + j * d] = (i..d).map(|k| inv_l[k + i * d] * u[k * d + j]).sum();
                    }
                }
                // MS = M Σ_{b+1} (Σ_{b+1} holds its upper triangle), then the upper
                // triangle of Σ_b += MS Mᵀ.
                let sym = |r: usize, c: usize| {
                    if r <= c {
                        next[r + c * d]
                    } else {
                        next[c + r * d]
                    }
                };
                for j in 0..d {
                    for i in 0..d {
                        ms[i + j * d] = (0..d).map(|k| m[i + k * d] * sym(k, j)).sum();
                    }
                }
                for j in 0..d {
                    for i in 0..=j {
                        sigma[i + j * d] +=
                            (0..d).map(|k| ms[i + k * d] * m[j + k * d]).sum::<f64>();
                    }
                }
            }
            for i in 0..d {
                out[b * d + i] = sigma[i + i * d];
            }
            std::mem::swap(&mut sigma, &mut next);
        }
    }

    /// Solve `L Lᵀ x = rhs` in place.
    pub(crate) fn solve_in_place(&self, x: &mut [f64]) {
        match self.d {
            3 => self.solve_sized::<3>(x),
            6 => self.solve_sized::<6>(x),
            14 => self.solve_sized::<14>(x),
            _ => self.solve_sized::<0>(x),
        }
    }

    /// [`Self::solve_in_place`] with the block size known at compile time (`D > 0`) or
    /// read at run time (`D = 0`).
    #[inline(always)]
    fn solve_sized<const D: usize>(&self, x: &mut [f64]) {
        let d = if D == 0 { self.d } else { D };
        let dd = d * d;
        let blocks = self.coupled.len();
        // Forward: y_b = L_b⁻¹ (r_b − U_bᵀ y_{b−1}).
        for b in 0..blocks {
            let (done, rest) = x.split_at_mut(b * d);
            let xb = &mut rest[..d];
            if self.coupled[b] {
                let yp = &done[(b - 1) * d..];
                let u = &self.upper[b * dd..(b + 1) * dd];
                // x_b −= U_bᵀ y_{b−1}, U row-major: one axpy per row.
                for (k, &y) in yp[..d].iter().enumerate() {
                    for (v, a) in xb.iter_mut().zip(&u[k * d..(k + 1) * d]) {
                        *v -= a * y;
                    }
                }
            }
            let l = &self.diag[b * dd..(b + 1) * dd];
            let inv = &self.inverse_pivots[b * d..(b + 1) * d];
            // Column by column: the updates of the rows below are independent.
            for k in 0..d {
                let xk = xb[k] * inv[k];
                xb[k] = xk;
                for (v, &a) in xb[k + 1..].iter_mut().zip(&l[k * d + k + 1..(k + 1) * d]) {
                    *v -= a * xk;
                }
            }
        }
        // Backward: x_b = L_b⁻ᵀ (y_b − U_{b+1} x_{b+1}).
        for b in (0..blocks).rev() {
            let (head, tail) = x.split_at_mut((b + 1) * d);
            let xb = &mut head[b * d..];
            if b + 1 < blocks && self.coupled[b + 1] {
                let xn = &tail[..d];
                let u = &self.upper[(b + 1) * dd..(b + 2) * dd];
                // x_b −= U_{b+1} x_{b+1}: a dot product per row.
                for (k, v) in xb.iter_mut().enumerate() {
                    *v -= u[k * d..(k + 1) * d]
                        .iter()
                        .zip(xn)
                        .map(|(a, x)| a * x)
                        .sum::<f64>();
                }
            }
            let l = &self.diag[b * dd..(b + 1) * dd];
            let inv = &self.inverse_pivots[b * d..(b + 1) * d];
            for i in (0..d).rev() {
                let mut v = xb[i];
                for k in i + 1..d {
                    v -= l[k + i * d] * xb[k];
                }
                xb[i] = v * inv[i];
            }
        }
    }
}

/// Lower Cholesky factor of the symmetric `d × d` column-major `a` (lower triangle read),
/// in place, with the reciprocals of its pivots in `inv`; `false` when a pivot is not
/// positive. `D > 0` fixes `d` at compile time.
#[inline(always)]
fn cholesky_in_place<const D: usize>(a: &mut [f64], inv: &mut [f64], d: usize) -> bool {
    let d = if D == 0 { d } else { D };
    for j in 0..d {
        let mut s = a[j + j * d];
        for k in 0..j {
            s -= a[j + k * d] * a[j + k * d];
        }
        if !(s > 0.0 && s.is_finite()) {
            return false;
        }
        let ljj = s.sqrt();
        a[j + j * d] = ljj;
        let r = 1.0 / ljj;
        inv[j] = r;
        for i in j + 1..d {
            let mut v = a[i + j * d];
            for k in 0..j {
                v -= a[i + k * d] * a[j + k * d];
            }
            a[i + j * d] = v * r;
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    /// A random SPD block-tridiagonal matrix (block 2 not coupled to block 1) in the CSC
    /// layout of the state-block pattern.
    fn example(d: usize, coupled: &[bool]) -> (DMatrix<f64>, Vec<usize>, Vec<f64>) {
        let n = d * coupled.len();
        let mut seed = 7u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut j = DMatrix::zeros(3 * n, n);
        for b in 0..coupled.len() {
            for r in 0..2 * d {
                for c in 0..d {
                    j[(3 * b * d + r, b * d + c)] = rnd();
                    if coupled[b] {
                        j[(3 * b * d + r, (b - 1) * d + c)] = rnd();
                    }
                }
            }
        }
        let a = j.transpose() * &j;
        let mut col_ptr = vec![0];
        let mut values = Vec::new();
        for (b, &cb) in coupled.iter().enumerate() {
            for c in 0..d {
                let col = b * d + c;
                let first = if cb { (b - 1) * d } else { b * d };
                values.extend((first..=col).map(|r| a[(r, col)]));
                col_ptr.push(values.len());
            }
        }
        (a, col_ptr, values)
    }

    #[test]
    fn matches_a_dense_cholesky_solve() {
        // The compile-time block sizes (3, 6, 14) and run-time ones (2, 5).
        for d in [2, 3, 5, 6, 14] {
            let coupled = [false, true, false, true, true];
            let (a, col_ptr, values) = example(d, &coupled);
            let mut bt = BlockTridiagonal::new(d, coupled.to_vec());
            let lambda = 0.1;
            assert!(bt.factor(&col_ptr, &values, lambda, 1e-12));
            let n = a.nrows();
            let rhs = DVector::from_fn(n, |i, _| (i as f64 * 0.7).sin());
            let mut x = rhs.as_slice().to_vec();
            bt.solve_in_place(&mut x);
            let mut damped = a.clone();
            for i in 0..n {
                damped[(i, i)] += lambda * a[(i, i)];
            }
            let dense = damped.cholesky().unwrap().solve(&rhs);
            let err = (DVector::from_vec(x) - &dense).amax();
            assert!(err < 1e-10 * dense.amax(), "d = {d}: differs by {err:e}");
        }
    }

    #[test]
    fn an_indefinite_matrix_is_refused() {
        let d = 2;
        let coupled = [false, true];
        let (_, col_ptr, mut values) = example(d, &coupled);
        // Flip the sign of the last diagonal entry.
        let last = values.len() - 1;
        values[last] = -values[last];
        let mut bt = BlockTridiagonal::new(d, coupled.to_vec());
        assert!(!bt.factor(&col_ptr, &values, 0.0, 0.0));
    }

    #[test]
    fn inverse_diagonal_matches_a_dense_inverse() {
        for d in [2usize, 3, 6] {
            let coupled = [false, true, false, true, true];
            let (a, col_ptr, values) = example(d, &coupled);
            let mut bt = BlockTridiagonal::new(d, coupled.to_vec());
            assert!(bt.factor(&col_ptr, &values, 0.0, 0.0));
            let mut out = vec![0.0; a.nrows()];
            bt.inverse_diagonal(&mut out);
            let inv = a.clone().try_inverse().unwrap();
            for (i, v) in out.iter().enumerate() {
                let want = inv[(i, i)];
                assert!(
                    (v - want).abs() <= 1e-12 * want.abs().max(1.0),
                    "d {d}, {i}: {v} vs {want}"
                );
            }
        }
    }
}
