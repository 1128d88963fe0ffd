//! The cubic Hermite curve between two consecutive states through their positions and
//! velocities, the continuous path clamp plans and certifies:
//! `p(s) = h00 p_i + h10 Δt v_i + h01 p_{i+1} + h11 Δt v_{i+1}`, `s ∈ [0, 1]`.
//! It is linear in the two states, so its Jacobians are the four weights of
//! [`hermite_weights`]. Per coordinate it is the cubic [`HermiteCubic`], whose range and
//! derivatives over an interval are exact.

/// The weights of the cubic Hermite curve at fraction `s` of an interval of length `dt`:
/// `[w_p0, w_v0, w_p1, w_v1]` with `p(s) = w_p0 p_i + w_v0 v_i + w_p1 p_{i+1} + w_v1 v_{i+1}`.
pub fn hermite_weights(s: f64, dt: f64) -> [f64; 4] {
    let s2 = s * s;
    let s3 = s2 * s;
    [
        2.0 * s3 - 3.0 * s2 + 1.0,
        (s3 - 2.0 * s2 + s) * dt,
        -2.0 * s3 + 3.0 * s2,
        (s3 - s2) * dt,
    ]
}

/// Position on the Hermite curve between states `a` and `b` (each `[p; v]`, `2d` long) at
/// the weights `w` of a fraction ([`hermite_weights`]), written to `out` (`d` long).
pub fn hermite_position(a: &[f64], b: &[f64], w: &[f64; 4], out: &mut [f64]) {
    let d = out.len();
    for k in 0..d {
        out[k] = w[0] * a[k] + w[1] * a[d + k] + w[2] * b[k] + w[3] * b[d + k];
    }
}

/// One coordinate of the Hermite curve as a polynomial in the fraction `s ∈ [0, 1]`:
/// `p(s) = c[0] + c[1] s + c[2] s² + c[3] s³`, over an interval of length `dt` (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HermiteCubic {
    /// Coefficients of `1, s, s², s³`.
    pub c: [f64; 4],
    /// Length of the interval (s).
    pub dt: f64,
}

impl HermiteCubic {
    /// Coordinate `k` of the curve between states `a` and `b` (`[p; v]`, `2d` long).
    pub fn new(a: &[f64], b: &[f64], k: usize, dt: f64) -> Self {
        let d = a.len() / 2;
        let (p0, v0, p1, v1) = (a[k], dt * a[d + k], b[k], dt * b[d + k]);
        HermiteCubic {
            c: [
                p0,
                v0,
                -3.0 * p0 - 2.0 * v0 + 3.0 * p1 - v1,
                2.0 * p0 + v0 - 2.0 * p1 + v1,
            ],
            dt,
        }
    }

    /// `p(s)`.
    pub fn at(&self, s: f64) -> f64 {
        let c = &self.c;
        c[0] + s * (c[1] + s * (c[2] + s * c[3]))
    }

    /// `dp/ds`.
    pub fn ds(&self, s: f64) -> f64 {
        let c = &self.c;
        c[1] + s * (2.0 * c[2] + 3.0 * s * c[3])
    }

    /// `d²p/ds²`.
    pub fn ds2(&self, s: f64) -> f64 {
        2.0 * self.c[2] + 6.0 * s * self.c[3]
    }

    /// The smallest and largest `p(s)` over `s ∈ [0, 1]` (exact: the ends and the roots
    /// of `dp/ds` inside).
    pub fn range(&self) -> (f64, f64) {
        let mut lo = self.at(0.0).min(self.at(1.0));
        let mut hi = self.at(0.0).max(self.at(1.0));
        let (a, b, c) = (3.0 * self.c[3], 2.0 * self.c[2], self.c[1]);
        for s in quadratic_roots(a, b, c) {
            if s > 0.0 && s < 1.0 {
                let v = self.at(s);
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
        (lo, hi)
    }

    /// The largest `|dp/ds|` over `s ∈ [0, 1]` (exact: the ends and the vertex of the
    /// quadratic inside).
    pub fn max_abs_ds(&self) -> f64 {
        let mut m = self.ds(0.0).abs().max(self.ds(1.0).abs());
        if self.c[3] != 0.0 {
            let s = -self.c[2] / (3.0 * self.c[3]);
            if s > 0.0 && s < 1.0 {
                m = m.max(self.ds(s).abs());
            }
        }
        m
    }

    /// The largest `|dp/dt|` over the interval (units per second).
    pub fn max_abs_velocity(&self) -> f64 {
        self.max_abs_ds() / self.dt
    }

    /// The largest `|d²p/dt²|` over the interval (units per second²): the second
    /// derivative is linear in `s`, so its extremes are at the ends.
    pub fn max_abs_acceleration(&self) -> f64 {
        self.ds2(0.0).abs().max(self.ds2(1.0).abs()) / (self.dt * self.dt)
    }
}

/// The real roots of `a s² + b s + c` (none, one or two; a linear equation when `a = 0`).
fn quadratic_roots(a: f64, b: f64, c: f64) -> Vec<f64> {
    if a == 0.0 {
        return if b != 0.0 { vec![-c / b] } else { Vec::new() };
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return Vec::new();
    }
    // The numerically stable pair: q = −(b + sign(b)√disc)/2, roots q/a and c/q.
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    let mut r = vec![q / a];
    if q != 0.0 {
        r.push(c / q);
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ends_and_tangents_match_the_states() {
        let dt = 0.5;
        let a = [1.0, 2.0];
        let b = [3.0, -1.0];
        let mut p = [0.0];
        hermite_position(&a, &b, &hermite_weights(0.0, dt), &mut p);
        assert!((p[0] - 1.0).abs() < 1e-15);
        hermite_position(&a, &b, &hermite_weights(1.0, dt), &mut p);
        assert!((p[0] - 3.0).abs() < 1e-15);
        // dp/dt at s = 0 equals v_i: central difference in time.
        let h = 1e-6;
        let mut p1 = [0.0];
        let mut p0 = [0.0];
        hermite_position(&a, &b, &hermite_weights(h / dt, dt), &mut p1);
        hermite_position(&a, &b, &hermite_weights(-h / dt, dt), &mut p0);
        assert!(((p1[0] - p0[0]) / (2.0 * h) - 2.0).abs() < 1e-6);
    }

    #[test]
    fn a_constant_velocity_line_is_reproduced() {
        // p(t) = 1 + 2t, from t = 0 to t = 0.5.
        let a = [1.0, 2.0];
        let b = [2.0, 2.0];
        let mut p = [0.0];
        hermite_position(&a, &b, &hermite_weights(0.3, 0.5), &mut p);
        assert!((p[0] - (1.0 + 2.0 * 0.15)).abs() < 1e-14);
    }

    /// A deterministic pseudo-random number in [-1, 1].
    fn r(k: usize) -> f64 {
        ((k as f64 + 0.5) * 12.9898).sin()
    }

    #[test]
    fn the_cubic_is_the_weighted_curve_and_its_extremes_bound_a_dense_sweep() {
        for case in 0..200 {
            let a = [r(4 * case), 3.0 * r(4 * case + 1)];
            let b = [r(4 * case + 2), 3.0 * r(4 * case + 3)];
            let dt = 0.05 + 0.5 * r(case + 1000).abs();
            let cubic = HermiteCubic::new(&a, &b, 0, dt);
            let (lo, hi) = cubic.range();
            let (mut dlo, mut dhi, mut vmax, mut amax) = (f64::MAX, f64::MIN, 0.0f64, 0.0f64);
            for j in 0..=2000 {
                let s = j as f64 / 2000.0;
                let mut p = [0.0];
                hermite_position(&a, &b, &hermite_weights(s, dt), &mut p);
                assert!((cubic.at(s) - p[0]).abs() < 1e-12);
                dlo = dlo.min(p[0]);
                dhi = dhi.max(p[0]);
                vmax = vmax.max(cubic.ds(s).abs() / dt);
                amax = amax.max(cubic.ds2(s).abs() / (dt * dt));
                // dp/ds against a central difference.
                let h = 1e-6;
                let fd = (cubic.at(s + h) - cubic.at(s - h)) / (2.0 * h);
                assert!((fd - cubic.ds(s)).abs() < 1e-6 * (1.0 + fd.abs()));
            }
            assert!(lo <= dlo + 1e-12 && lo >= dlo - 1e-6, "{lo} {dlo}");
            assert!(hi >= dhi - 1e-12 && hi <= dhi + 1e-6, "{hi} {dhi}");
            let v = cubic.max_abs_velocity();
            assert!(v >= vmax - 1e-9 && v <= vmax * (1.0 + 1e-5) + 1e-9);
            assert!((cubic.max_abs_acceleration() - amax).abs() <= 1e-9 * (1.0 + amax));
        }
    }
}
