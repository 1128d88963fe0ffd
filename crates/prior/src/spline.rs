//! Cubic spline slopes with not-a-knot ends: velocities of sampled positions.
//!
//! The slopes `s_i = y'(t_i)` of the interpolating C² cubic spline solve the tridiagonal
//! system `h_i s_{i−1} + 2(h_{i−1}+h_i) s_i + h_{i−1} s_{i+1} = 3(h_i δ_{i−1} + h_{i−1} δ_i)`
//! (`h_i = t_{i+1} − t_i`, `δ_i = (y_{i+1} − y_i)/h_i`), closed by the not-a-knot
//! conditions (third derivative continuous at `t_1` and `t_{n−2}`), as in de Boor and
//! SciPy's `CubicSpline`. The two end rows are not diagonally dominant; subtracting each
//! from its neighbour gives a dominant system in `s_1..s_{n−2}` that plain elimination
//! solves stably, and the end slopes follow from the end rows. The spline is exact on
//! cubic polynomials.

/// The factorised spline system of one time grid, reusable for many coordinates.
#[derive(Debug, Clone)]
pub struct SplineSlopes {
    h: Vec<f64>,
    /// Sub-, main and super-diagonal of the reduced system, after forward elimination.
    sub: Vec<f64>,
    diag: Vec<f64>,
    sup: Vec<f64>,
}

impl SplineSlopes {
    /// Factorise for strictly increasing `times` (at least 4 of them: callers check).
    ///
    /// # Panics
    /// If fewer than 4 times are given (a programming error: demonstrations have ≥ 4).
    pub fn new(times: &[f64]) -> Self {
        let n = times.len();
        assert!(n >= 4, "a not-a-knot spline needs at least 4 samples");
        let h: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
        // Reduced unknowns s_1..s_{n-2}: m = n-2 of them.
        let m = n - 2;
        let mut sub = vec![0.0; m];
        let mut diag = vec![0.0; m];
        let mut sup = vec![0.0; m];
        for r in 0..m {
            let i = r + 1;
            sub[r] = h[i];
            diag[r] = 2.0 * (h[i - 1] + h[i]);
            sup[r] = h[i - 1];
        }
        // Row 1 minus row 0: (h0+h1) s1 + h0 s2.
        diag[0] = h[0] + h[1];
        sup[0] = h[0];
        sub[0] = 0.0;
        // Row n-2 minus row n-1: h_{n-2} s_{n-3} + (h_{n-3}+h_{n-2}) s_{n-2}.
        diag[m - 1] = h[n - 3] + h[n - 2];
        sub[m - 1] = h[n - 2];
        sup[m - 1] = 0.0;
        // Forward elimination (Thomas); store multipliers in `sub`.
        for r in 1..m {
            let f = sub[r] / diag[r - 1];
            sub[r] = f;
            diag[r] -= f * sup[r - 1];
        }
        SplineSlopes { h, sub, diag, sup }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.h.len() + 1
    }

    /// Always false (at least 4 samples).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Slopes of the spline through `y` (one value per time) written to `slopes` (same
    /// length); allocates nothing.
    pub fn slopes(&self, y: &[f64], slopes: &mut [f64]) {
        let n = self.len();
        let h = &self.h;
        let m = n - 2;
        let delta = |i: usize| (y[i + 1] - y[i]) / h[i];
        // Full right-hand sides of the end rows.
        let d0 = h[0] + h[1];
        let b0 = ((h[0] + 2.0 * d0) * h[1] * delta(0) + h[0] * h[0] * delta(1)) / d0;
        let dl = h[n - 3] + h[n - 2];
        let bl = (h[n - 2] * h[n - 2] * delta(n - 3)
            + (2.0 * dl + h[n - 2]) * h[n - 3] * delta(n - 2))
            / dl;
        let interior = |i: usize| 3.0 * (h[i] * delta(i - 1) + h[i - 1] * delta(i));
        // Reduced right-hand side in slopes[1..=m].
        let s = &mut slopes[..n];
        for r in 0..m {
            s[r + 1] = interior(r + 1);
        }
        s[1] -= b0;
        s[m] -= bl;
        for r in 1..m {
            s[r + 1] -= self.sub[r] * s[r];
        }
        s[m] /= self.diag[m - 1];
        for r in (0..m - 1).rev() {
            s[r + 1] = (s[r + 1] - self.sup[r] * s[r + 2]) / self.diag[r];
        }
        s[0] = (b0 - d0 * s[1]) / h[1];
        s[n - 1] = (bl - dl * s[n - 2]) / h[n - 3];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_on_cubics_with_uneven_spacing() {
        let times = [0.0, 0.1, 0.35, 0.4, 0.8, 1.0, 1.7];
        let f = |t: f64| 2.0 - 3.0 * t + 0.5 * t * t - 1.25 * t * t * t;
        let df = |t: f64| -3.0 + t - 3.75 * t * t;
        let y: Vec<f64> = times.iter().map(|&t| f(t)).collect();
        let mut s = vec![0.0; times.len()];
        SplineSlopes::new(&times).slopes(&y, &mut s);
        for (t, s) in times.iter().zip(&s) {
            assert!((s - df(*t)).abs() < 1e-12, "{s} vs {}", df(*t));
        }
    }

    #[test]
    fn exact_on_a_cubic_through_four_points() {
        let times = [1.0, 2.0, 4.0, 4.5];
        let f = |t: f64| t * t * t - t;
        let y: Vec<f64> = times.iter().map(|&t| f(t)).collect();
        let mut s = vec![0.0; 4];
        SplineSlopes::new(&times).slopes(&y, &mut s);
        for (t, s) in times.iter().zip(&s) {
            assert!((s - (3.0 * t * t - 1.0)).abs() < 1e-10, "{s}");
        }
    }

    #[test]
    fn close_to_sine_derivative_on_a_fine_grid() {
        let times: Vec<f64> = (0..101).map(|i| i as f64 * 0.01).collect();
        let y: Vec<f64> = times.iter().map(|t| t.sin()).collect();
        let mut s = vec![0.0; times.len()];
        SplineSlopes::new(&times).slopes(&y, &mut s);
        for (t, s) in times.iter().zip(&s) {
            assert!((s - t.cos()).abs() < 1e-6);
        }
    }
}
