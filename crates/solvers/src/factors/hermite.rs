//! The cubic Hermite curve between two consecutive states through their positions and
//! velocities: `p(s) = h00 p_i + h10 Δt v_i + h01 p_{i+1} + h11 Δt v_{i+1}`, `s ∈ [0, 1]`.
//! It is linear in the two states, so its Jacobians are these four weights.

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
/// fraction `s`, written to `out` (`d` long).
pub fn hermite_position(a: &[f64], b: &[f64], w: &[f64; 4], out: &mut [f64]) {
    let d = out.len();
    for k in 0..d {
        out[k] = w[0] * a[k] + w[1] * a[d + k] + w[2] * b[k] + w[3] * b[d + k];
    }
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
}
