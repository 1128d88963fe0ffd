//! Evaluating a trajectory between its samples: the cubic Hermite curve through the
//! positions and velocities of neighbouring states (for spline velocities this is the
//! spline itself). Velocities are the curve's derivative.

use clamp_api::Trajectory;

/// Write the state of `traj` at time `t` to `out` (`D` long), positions from the cubic
/// Hermite interpolant and velocities from its derivative. Times outside the trajectory
/// are clamped to its ends; a time equal to a sample time returns that sample exactly.
pub fn state_at(traj: &Trajectory, t: f64, out: &mut [f64]) {
    let times = traj.times();
    let n = times.len();
    let d = traj.position_dim();
    if n == 1 || t <= times[0] {
        out.copy_from_slice(traj.state(0));
        return;
    }
    if t >= times[n - 1] {
        out.copy_from_slice(traj.state(n - 1));
        return;
    }
    // Interval k with times[k] <= t < times[k+1].
    let k = times.partition_point(|&s| s <= t) - 1;
    if times[k] == t {
        out.copy_from_slice(traj.state(k));
        return;
    }
    let (t0, t1) = (times[k], times[k + 1]);
    let h = t1 - t0;
    let s = (t - t0) / h;
    let (s2, s3) = (s * s, s * s * s);
    // Hermite basis and derivatives (w.r.t. s).
    let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
    let h10 = s3 - 2.0 * s2 + s;
    let h01 = -2.0 * s3 + 3.0 * s2;
    let h11 = s3 - s2;
    let d00 = 6.0 * s2 - 6.0 * s;
    let d10 = 3.0 * s2 - 4.0 * s + 1.0;
    let d01 = -6.0 * s2 + 6.0 * s;
    let d11 = 3.0 * s2 - 2.0 * s;
    let (a, b) = (traj.state(k), traj.state(k + 1));
    for j in 0..d {
        let (p0, p1, v0, v1) = (a[j], b[j], a[d + j], b[d + j]);
        out[j] = h00 * p0 + h10 * h * v0 + h01 * p1 + h11 * h * v1;
        out[d + j] = (d00 * p0 + d01 * p1) / h + d10 * v0 + d11 * v1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    #[test]
    fn reproduces_a_cubic_and_its_derivative() {
        let f = |t: f64| 1.0 + t - 2.0 * t * t + 0.5 * t * t * t;
        let df = |t: f64| 1.0 - 4.0 * t + 1.5 * t * t;
        let times = vec![0.0, 0.3, 1.0, 1.2];
        let states = DMatrix::from_fn(2, 4, |r, c| if r == 0 { f(times[c]) } else { df(times[c]) });
        let tr = Trajectory::new(vec!["x".into()], times, states).unwrap();
        let mut out = [0.0; 2];
        for &t in &[0.1, 0.5, 0.99, 1.1] {
            state_at(&tr, t, &mut out);
            assert!((out[0] - f(t)).abs() < 1e-12);
            assert!((out[1] - df(t)).abs() < 1e-12);
        }
        state_at(&tr, 0.3, &mut out);
        assert_eq!(out, [tr.state(1)[0], tr.state(1)[1]]);
        state_at(&tr, 5.0, &mut out);
        assert_eq!(out, [tr.state(3)[0], tr.state(3)[1]]);
    }
}
