//! Smoothed velocities of noisy, unevenly sampled positions (`velocity = "smooth"`): at
//! every sample `t_i`, the slope of the straight line fitted by weighted least squares to
//! the samples within `window / 2` of it, with tricube weights `(1 − |u|³)³`, `u = (t_j −
//! t_i) / (window / 2)`: a local-linear (LOESS) derivative; on a symmetric window it is
//! Savitzky-Golay's quadratic slope. Where the window holds fewer than 5 samples it is
//! widened to the 5 nearest.
//!
//! Where a demo is at rest, the fit sees positions that do not move beyond their noise,
//! so the slope is the noise averaged over the window (about `σ / window`), where the
//! interpolating spline's slopes follow every sample's noise (about `σ / Δt`). The ends use
//! the one-sided window they have; a line rather than a quadratic there, because a
//! one-sided quadratic's slope amplifies the noise several times, and a demo that starts
//! or ends at rest has little curvature there. Straight lines are fitted exactly; curved
//! motion loses about `window²/10` times its third derivative of its velocity.

/// Fewest samples a local fit uses.
const MIN_SAMPLES: usize = 5;

/// The slope of the straight line fitted by weighted least squares to `(times[lo..hi],
/// y[lo..hi])`, with tricube weights over half-width `h` around `t`.
fn local_slope(times: &[f64], y: &[f64], lo: usize, hi: usize, t: f64, h: f64) -> f64 {
    let (mut sw, mut ss, mut sss, mut sy, mut ssy) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for j in lo..hi {
        let s = (times[j] - t) / h;
        let u = s.abs().min(1.0);
        let w = (1.0 - u * u * u).powi(3).max(1e-12);
        sw += w;
        ss += w * s;
        sss += w * s * s;
        sy += w * y[j];
        ssy += w * s * y[j];
    }
    let den = sw * sss - ss * ss;
    if den > 1e-14 * sw * sw {
        (sw * ssy - ss * sy) / den / h
    } else {
        0.0
    }
}

/// The smoothed slopes of `y` at `times` (strictly increasing, at least 2) into `out`.
pub fn smooth_slopes(times: &[f64], y: &[f64], window: f64, out: &mut [f64]) {
    let n = times.len();
    let half = 0.5 * window;
    let (mut lo, mut hi) = (0usize, 0usize);
    for i in 0..n {
        let t = times[i];
        while times[lo] < t - half {
            lo += 1;
        }
        while hi < n && times[hi] <= t + half {
            hi += 1;
        }
        // Widen to the MIN_SAMPLES nearest samples where the window holds fewer.
        let (mut a, mut b) = (lo, hi);
        while b - a < MIN_SAMPLES.min(n) {
            let left = a.checked_sub(1).map(|j| t - times[j]);
            let right = (b < n).then(|| times[b] - t);
            match (left, right) {
                (Some(l), Some(r)) if l <= r => a -= 1,
                (Some(_), None) => a -= 1,
                _ => b += 1,
            }
        }
        let reach = (t - times[a]).max(times[b - 1] - t);
        let h = half.max(reach * (1.0 + 1e-9));
        out[i] = local_slope(times, y, a, b, t, h);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_keep_their_slope_and_curves_nearly_on_uneven_samples() {
        let times: Vec<f64> = (0..40)
            .map(|i| 0.05 * i as f64 + 0.01 * (i % 3) as f64)
            .collect();
        let mut s = vec![0.0; 40];
        let line: Vec<f64> = times.iter().map(|t| 0.3 - 1.2 * t).collect();
        smooth_slopes(&times, &line, 0.3, &mut s);
        assert!(s.iter().all(|v| (v + 1.2).abs() < 1e-12), "{s:?}");
        let curve: Vec<f64> = times.iter().map(|t| (2.0 * t).sin()).collect();
        smooth_slopes(&times, &curve, 0.3, &mut s);
        for (t, v) in times.iter().zip(&s).skip(4).take(30) {
            assert!((v - 2.0 * (2.0 * t).cos()).abs() < 0.05, "at {t}: {v}");
        }
    }

    #[test]
    fn tiny_demos_and_windows_fall_back_to_the_nearest_samples() {
        let mut s = vec![0.0; 2];
        smooth_slopes(&[0.0, 0.5], &[1.0, 2.0], 0.01, &mut s);
        assert!(
            (s[0] - 2.0).abs() < 1e-12 && (s[1] - 2.0).abs() < 1e-12,
            "{s:?}"
        );
        let mut s = vec![0.0; 6];
        let times = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5];
        let y = [0.0, 0.1, 0.4, 0.9, 1.6, 2.5]; // 10 t²: the 5 nearest, widened
        smooth_slopes(&times, &y, 1e-6, &mut s);
        assert!(s.windows(2).all(|w| w[1] > w[0]), "{s:?}");
        assert!(
            (s[2] - 4.0).abs() < 0.6 && (s[3] - 6.0).abs() < 0.6,
            "{s:?}"
        );
    }
}
