//! Eigen-decomposition of a small symmetric matrix without allocation: Householder
//! reduction to tridiagonal form and the implicit QL algorithm (EISPACK `tred2`/`tql2`,
//! as in JAMA), on column-major buffers that are set up once and reused. The floor
//! ([`crate::floor`]) needs one per rank-deficient covariance, i.e. at every step of the
//! full structure when `K ≤ 2D + 1`, where a general-purpose routine's allocations cost
//! more than the arithmetic.

/// Buffers of [`SymmetricEigen::compute`] for `n × n` matrices.
#[derive(Debug, Clone)]
pub struct SymmetricEigen {
    n: usize,
    /// Eigenvectors, column-major `n × n` (column `k` belongs to `values[k]`).
    pub vectors: Vec<f64>,
    /// Eigenvalues, in no particular order.
    pub values: Vec<f64>,
    e: Vec<f64>,
}

/// `√(a² + b²)`, without `hypot`'s cost unless the squares could overflow or underflow.
fn pythag(a: f64, b: f64) -> f64 {
    let (a, b) = (a.abs(), b.abs());
    let (big, small) = if a > b { (a, b) } else { (b, a) };
    if big < 1e150 && (small > 1e-150 || small == 0.0) {
        (a * a + b * b).sqrt()
    } else {
        a.hypot(b)
    }
}

impl SymmetricEigen {
    /// Buffers for `n × n` matrices.
    pub fn new(n: usize) -> Self {
        SymmetricEigen {
            n,
            vectors: vec![0.0; n * n],
            values: vec![0.0; n],
            e: vec![0.0; n],
        }
    }

    /// Decompose the symmetric `a` (column-major `n × n`; the lower triangle is read) into
    /// `vectors · diag(values) · vectorsᵀ`. Returns `false` when the QL iteration does not
    /// converge (only possible with non-finite input); the buffers are then meaningless.
    pub fn compute(&mut self, a: &[f64]) -> bool {
        let n = self.n;
        if n == 0 {
            return true;
        }
        self.vectors.copy_from_slice(a);
        self.tred2();
        self.tql2()
    }

    /// Householder tridiagonalisation; `V[k][j]` of JAMA is `v[j·n + k]`.
    fn tred2(&mut self) {
        let n = self.n;
        let (v, d, e) = (&mut self.vectors, &mut self.values, &mut self.e);
        let at = |r: usize, c: usize| c * n + r;
        for j in 0..n {
            d[j] = v[at(n - 1, j)];
        }
        for i in (1..n).rev() {
            let mut scale = 0.0;
            let mut h = 0.0;
            for &dk in &d[..i] {
                scale += dk.abs();
            }
            if scale == 0.0 {
                e[i] = d[i - 1];
                for j in 0..i {
                    d[j] = v[at(i - 1, j)];
                    v[at(i, j)] = 0.0;
                    v[at(j, i)] = 0.0;
                }
            } else {
                for dk in &mut d[..i] {
                    *dk /= scale;
                    h += *dk * *dk;
                }
                let mut f = d[i - 1];
                let mut g = h.sqrt();
                if f > 0.0 {
                    g = -g;
                }
                e[i] = scale * g;
                h -= f * g;
                d[i - 1] = f - g;
                e[..i].fill(0.0);
                for j in 0..i {
                    f = d[j];
                    v[at(j, i)] = f;
                    g = e[j] + v[at(j, j)] * f;
                    for k in j + 1..i {
                        g += v[at(k, j)] * d[k];
                        e[k] += v[at(k, j)] * f;
                    }
                    e[j] = g;
                }
                f = 0.0;
                for j in 0..i {
                    e[j] /= h;
                    f += e[j] * d[j];
                }
                let hh = f / (h + h);
                for j in 0..i {
                    e[j] -= hh * d[j];
                }
                for j in 0..i {
                    f = d[j];
                    g = e[j];
                    for k in j..i {
                        v[at(k, j)] -= f * e[k] + g * d[k];
                    }
                    d[j] = v[at(i - 1, j)];
                    v[at(i, j)] = 0.0;
                }
            }
            d[i] = h;
        }
        // Accumulate the transformations.
        for i in 0..n - 1 {
            v[at(n - 1, i)] = v[at(i, i)];
            v[at(i, i)] = 1.0;
            let h = d[i + 1];
            if h != 0.0 {
                for k in 0..=i {
                    d[k] = v[at(k, i + 1)] / h;
                }
                for j in 0..=i {
                    let mut g = 0.0;
                    for k in 0..=i {
                        g += v[at(k, i + 1)] * v[at(k, j)];
                    }
                    for k in 0..=i {
                        v[at(k, j)] -= g * d[k];
                    }
                }
            }
            for k in 0..=i {
                v[at(k, i + 1)] = 0.0;
            }
        }
        for j in 0..n {
            d[j] = v[at(n - 1, j)];
            v[at(n - 1, j)] = 0.0;
        }
        v[at(n - 1, n - 1)] = 1.0;
        e[0] = 0.0;
    }

    /// Implicit QL on the tridiagonal `(d, e)`, accumulating into `v`.
    fn tql2(&mut self) -> bool {
        let n = self.n;
        let (v, d, e) = (&mut self.vectors, &mut self.values, &mut self.e);
        for i in 1..n {
            e[i - 1] = e[i];
        }
        e[n - 1] = 0.0;
        let mut f = 0.0;
        let mut tst1: f64 = 0.0;
        let eps = f64::EPSILON;
        for l in 0..n {
            tst1 = tst1.max(d[l].abs() + e[l].abs());
            let mut m = l;
            while m < n - 1 && e[m].abs() > eps * tst1 {
                m += 1;
            }
            if m > l {
                let mut iter = 0;
                loop {
                    iter += 1;
                    if iter > 64 {
                        return false;
                    }
                    let mut g = d[l];
                    let mut p = (d[l + 1] - g) / (2.0 * e[l]);
                    let mut r = pythag(p, 1.0);
                    if p < 0.0 {
                        r = -r;
                    }
                    d[l] = e[l] / (p + r);
                    d[l + 1] = e[l] * (p + r);
                    let dl1 = d[l + 1];
                    let mut h = g - d[l];
                    for di in &mut d[l + 2..n] {
                        *di -= h;
                    }
                    f += h;
                    p = d[m];
                    let (mut c, mut c2, mut c3) = (1.0, 1.0, 1.0);
                    let el1 = e[l + 1];
                    let (mut s, mut s2) = (0.0, 0.0);
                    for i in (l..m).rev() {
                        c3 = c2;
                        c2 = c;
                        s2 = s;
                        g = c * e[i];
                        h = c * p;
                        r = pythag(p, e[i]);
                        e[i + 1] = s * r;
                        s = e[i] / r;
                        c = p / r;
                        p = c * d[i] - s * g;
                        d[i + 1] = h + s * (c * g + s * d[i]);
                        let (left, right) = v.split_at_mut((i + 1) * n);
                        let (vi, vi1) = (&mut left[i * n..], &mut right[..n]);
                        for (a, b) in vi.iter_mut().zip(vi1.iter_mut()) {
                            let hb = *b;
                            *b = s * *a + c * hb;
                            *a = c * *a - s * hb;
                        }
                    }
                    p = -s * s2 * c3 * el1 * e[l] / dl1;
                    e[l] = s * p;
                    d[l] = c * p;
                    // NaN ends the iteration too (and fails the final check).
                    if e[l].abs() <= eps * tst1 || e[l].is_nan() {
                        break;
                    }
                }
            }
            d[l] += f;
            e[l] = 0.0;
        }
        d.iter().all(|x| x.is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clamp_api::nalgebra::DMatrix;
    use rand::{Rng, SeedableRng};

    fn check(a: &DMatrix<f64>) {
        let n = a.nrows();
        let mut eig = SymmetricEigen::new(n);
        assert!(eig.compute(a.as_slice()));
        let v = DMatrix::from_column_slice(n, n, &eig.vectors);
        let l = DMatrix::from_diagonal(&clamp_api::nalgebra::DVector::from_column_slice(
            &eig.values,
        ));
        let scale = a.amax().max(1e-300);
        assert!((&v * &l * v.transpose() - a).amax() < 1e-13 * scale.max(1.0));
        assert!((v.transpose() * &v - DMatrix::identity(n, n)).amax() < 1e-13);
        let mut mine = eig.values.clone();
        mine.sort_by(f64::total_cmp);
        let mut want: Vec<f64> = a
            .clone()
            .symmetric_eigen()
            .eigenvalues
            .iter()
            .copied()
            .collect();
        want.sort_by(f64::total_cmp);
        for (x, y) in mine.iter().zip(&want) {
            assert!((x - y).abs() < 1e-12 * scale.max(1.0), "{x} vs {y}");
        }
    }

    #[test]
    fn matches_nalgebra_on_random_and_degenerate_matrices() {
        let mut rng = rand::rngs::StdRng::seed_from_u64(5);
        for n in 1..9 {
            for _ in 0..10 {
                let b = DMatrix::from_fn(n, n, |_, _| rng.random_range(-1.0..1.0));
                check(&(&b + b.transpose()));
                // Rank one and rank deficient.
                let r = DMatrix::from_fn(n, 1 + n / 3, |_, _| rng.random_range(-1.0..1.0));
                check(&(&r * r.transpose()));
            }
            check(&DMatrix::zeros(n, n));
            check(&DMatrix::identity(n, n));
        }
        // Widely spread scales.
        let d = DMatrix::from_diagonal(&clamp_api::nalgebra::DVector::from_vec(vec![
            1e-8, 1.0, 1e8, 3.0,
        ]));
        check(&d);
    }
}
