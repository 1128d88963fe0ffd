//! How a path moves: its largest speed and acceleration along the cubic Hermite curve,
//! and per position coordinate its range, largest velocity and acceleration against
//! optional limits (a robot's joint limits), all exact per coordinate for the cubic.

use nalgebra::DMatrix;
use serde::Serialize;

use crate::hermite::HermiteCubic;

/// Position and velocity limits per position coordinate (`±∞`: none).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Limits {
    /// Lower position limits.
    pub lower: Vec<f64>,
    /// Upper position limits.
    pub upper: Vec<f64>,
    /// Velocity limits (of `|dp/dt|`).
    pub velocity: Vec<f64>,
}

/// One position coordinate's motion along the path.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CoordinateMotion {
    /// The coordinate's name.
    pub name: String,
    /// Its smallest and largest value along the curve.
    pub min: f64,
    /// See `min`.
    pub max: f64,
    /// Its largest `|dp/dt|` along the curve.
    pub max_velocity: f64,
    /// Its largest `|d²p/dt²|` along the curve.
    pub max_acceleration: f64,
    /// How far it leaves its position limits (0 within them; absent without limits).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub position_excess: Option<f64>,
    /// How far its velocity exceeds the (scaled) velocity limit (0 within it; absent
    /// without a limit).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub velocity_excess: Option<f64>,
    /// The (scaled) velocity limit it was checked against, if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub velocity_limit: Option<f64>,
}

/// The motion of a path.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MotionCheck {
    /// The largest speed `‖dp/dt‖` over the position coordinates (sampled at 16 points
    /// of each interval besides the states).
    pub max_speed: f64,
    /// The largest acceleration `‖d²p/dt²‖` (exact: linear in each interval, so largest
    /// at an end).
    pub max_acceleration: f64,
    /// Per position coordinate.
    pub coordinates: Vec<CoordinateMotion>,
}

/// Points per interval at which the speed norm is sampled.
const SPEED_SAMPLES: usize = 16;

/// The motion of `states` (`2d × (N+1)`, positions then velocities, at `times`) with
/// coordinate `names`, against `limits` whose velocity limits are scaled by
/// `velocity_scale`.
pub fn check_motion(
    names: &[String],
    states: &DMatrix<f64>,
    times: &[f64],
    limits: Option<&Limits>,
    velocity_scale: f64,
) -> MotionCheck {
    let d = names.len();
    let n = states.ncols();
    let mut coords: Vec<CoordinateMotion> = (0..d)
        .map(|k| CoordinateMotion {
            name: names[k].clone(),
            min: states[(k, 0)],
            max: states[(k, 0)],
            max_velocity: states[(d + k, 0)].abs(),
            max_acceleration: 0.0,
            position_excess: None,
            velocity_excess: None,
            velocity_limit: None,
        })
        .collect();
    let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let mut max_speed = norm(&(0..d).map(|k| states[(d + k, 0)]).collect::<Vec<_>>());
    let mut max_acceleration: f64 = 0.0;
    let (mut v, mut a0, mut a1) = (vec![0.0; d], vec![0.0; d], vec![0.0; d]);
    for i in 0..n.saturating_sub(1) {
        let dt = times[i + 1] - times[i];
        let (sa, sb) = (states.column(i), states.column(i + 1));
        let cubics: Vec<HermiteCubic> = (0..d)
            .map(|k| HermiteCubic::new(sa.as_slice(), sb.as_slice(), k, dt))
            .collect();
        for (k, c) in cubics.iter().enumerate() {
            let (lo, hi) = c.range();
            let m = &mut coords[k];
            m.min = m.min.min(lo);
            m.max = m.max.max(hi);
            m.max_velocity = m.max_velocity.max(c.max_abs_velocity());
            m.max_acceleration = m.max_acceleration.max(c.max_abs_acceleration());
            a0[k] = c.ds2(0.0) / (dt * dt);
            a1[k] = c.ds2(1.0) / (dt * dt);
        }
        max_acceleration = max_acceleration.max(norm(&a0)).max(norm(&a1));
        for j in 1..=SPEED_SAMPLES {
            let s = j as f64 / SPEED_SAMPLES as f64;
            for (k, c) in cubics.iter().enumerate() {
                v[k] = c.ds(s) / dt;
            }
            max_speed = max_speed.max(norm(&v));
        }
    }
    if let Some(l) = limits {
        for (k, m) in coords.iter_mut().enumerate() {
            let (lo, hi) = (l.lower[k], l.upper[k]);
            if lo.is_finite() || hi.is_finite() {
                m.position_excess = Some((lo - m.min).max(m.max - hi).max(0.0));
            }
            let vmax = l.velocity[k] * velocity_scale;
            if vmax.is_finite() {
                m.velocity_excess = Some((m.max_velocity - vmax).max(0.0));
                m.velocity_limit = Some(vmax);
            }
        }
    }
    MotionCheck {
        max_speed,
        max_acceleration,
        coordinates: coords,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_constant_velocity_line_has_its_speed_and_no_acceleration() {
        let names = vec!["x".to_string(), "y".to_string()];
        let times = [0.0, 0.5, 1.0];
        let mut s = DMatrix::zeros(4, 3);
        for i in 0..3 {
            s[(0, i)] = 0.3 * times[i];
            s[(1, i)] = -0.4 * times[i];
            s[(2, i)] = 0.3;
            s[(3, i)] = -0.4;
        }
        let m = check_motion(&names, &s, &times, None, 1.0);
        assert!((m.max_speed - 0.5).abs() < 1e-12);
        assert!(m.max_acceleration < 1e-12);
        assert!((m.coordinates[1].min + 0.4).abs() < 1e-12);
        assert_eq!(m.coordinates[0].position_excess, None);
        let limits = Limits {
            lower: vec![f64::NEG_INFINITY, -0.1],
            upper: vec![0.2, f64::INFINITY],
            velocity: vec![0.2, f64::INFINITY],
        };
        let m = check_motion(&names, &s, &times, Some(&limits), 1.0);
        assert!((m.coordinates[0].position_excess.unwrap() - 0.1).abs() < 1e-12);
        assert!((m.coordinates[1].position_excess.unwrap() - 0.3).abs() < 1e-12);
        assert!((m.coordinates[0].velocity_excess.unwrap() - 0.1).abs() < 1e-12);
        assert_eq!(m.coordinates[1].velocity_excess, None);
        // Scaled limits: half the velocity limit.
        let m = check_motion(&names, &s, &times, Some(&limits), 0.5);
        assert!((m.coordinates[0].velocity_excess.unwrap() - 0.2).abs() < 1e-12);
    }

    #[test]
    fn an_overshoot_between_states_is_seen() {
        // At rest at 0 and at 0 but leaving with speed 1 and arriving with speed 1: the
        // curve goes above 0 in between (s(1 − s)² − s²(1 − s) ≥ …).
        let names = vec!["q".to_string()];
        let times = [0.0, 1.0];
        let s = DMatrix::from_column_slice(2, 2, &[0.0, 1.0, 0.0, 1.0]);
        let m = check_motion(&names, &s, &times, None, 1.0);
        assert!(m.coordinates[0].max > 0.09 && m.coordinates[0].min < -0.09);
        assert!(m.max_acceleration > 0.0);
    }
}
