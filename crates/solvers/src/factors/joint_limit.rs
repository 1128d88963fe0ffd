//! [`JointLimitFactor`]: a hinge that keeps joint positions (and optionally velocities)
//! inside their limits, as GPMP2's joint-limit factors: per joint `k`,
//! `h = max(0, lo_k + ε − q_k) + max(0, q_k − hi_k + ε)`, and with velocity limits
//! `h = max(0, |q̇_k| − v_k + ε_v)`.

use clamp_api::{Factor, FactorStructure, HingeRows, NoiseModel};
use nalgebra::DMatrix;

/// Kind name of the joint-limit factors.
pub const JOINT_LIMIT_KIND: &str = "joint-limit";

/// The joint-limit hinge at one state: `n` position rows, then `n` velocity rows when
/// velocity limits are given. Infinite limits give rows that are always zero.
pub struct JointLimitFactor {
    keys: [usize; 1],
    lower: Vec<f64>,
    upper: Vec<f64>,
    velocity: Option<Vec<f64>>,
    epsilon: f64,
    velocity_epsilon: f64,
    noise: NoiseModel,
}

impl JointLimitFactor {
    /// The hinge at state `i` on positions within `lower + ε ..= upper − ε` (one entry
    /// per joint, `±∞` for none), with standard deviation `sigma`.
    pub fn new(i: usize, lower: Vec<f64>, upper: Vec<f64>, epsilon: f64, sigma: f64) -> Self {
        assert_eq!(
            lower.len(),
            upper.len(),
            "one lower and one upper limit per joint"
        );
        JointLimitFactor {
            keys: [i],
            lower,
            upper,
            velocity: None,
            epsilon,
            velocity_epsilon: 0.0,
            noise: NoiseModel::isotropic(sigma),
        }
    }

    /// The same hinge, also on velocities: `|q̇_k| ≤ limit_k − ε_v`.
    pub fn with_velocity(mut self, limits: Vec<f64>, epsilon: f64) -> Self {
        assert_eq!(
            limits.len(),
            self.lower.len(),
            "one velocity limit per joint"
        );
        self.velocity = Some(limits);
        self.velocity_epsilon = epsilon;
        self
    }
}

/// `(h, ∂h/∂v)` of the two-sided hinge of `v` in `lo + ε ..= hi − ε`.
fn hinge(v: f64, lo: f64, hi: f64, eps: f64) -> (f64, f64) {
    if v < lo + eps {
        (lo + eps - v, -1.0)
    } else if v > hi - eps {
        (v - hi + eps, 1.0)
    } else {
        (0.0, 0.0)
    }
}

/// The argument `a` of the two-sided hinge of `v` in `lo + ε ..= hi − ε` (`max(0, a)`
/// is [`hinge`]'s value) and `∂a/∂v`: the larger of `lo + ε − v` and `v − hi + ε`.
/// A row without limits (both infinite) is never on: `(−1, 0)`.
fn argument(v: f64, lo: f64, hi: f64, eps: f64) -> (f64, f64) {
    let (below, above) = (lo + eps - v, v - hi + eps);
    if !below.is_finite() && !above.is_finite() {
        (-1.0, 0.0)
    } else if below >= above {
        (below, -1.0)
    } else {
        (above, 1.0)
    }
}

impl HingeRows for JointLimitFactor {
    fn arguments(&self, states: &DMatrix<f64>, values: &mut [f64], jacobians: &mut [DMatrix<f64>]) {
        let n = self.lower.len();
        let x = states.column(self.keys[0]);
        jacobians[0].as_mut_slice().fill(0.0);
        for k in 0..n {
            let (a, d) = argument(x[k], self.lower[k], self.upper[k], self.epsilon);
            values[k] = a;
            jacobians[0][(k, k)] = d;
        }
        if let Some(v) = &self.velocity {
            for k in 0..n {
                let (a, d) = argument(x[n + k], -v[k], v[k], self.velocity_epsilon);
                values[n + k] = a;
                jacobians[0][(n + k, n + k)] = d;
            }
        }
    }
}

impl Factor for JointLimitFactor {
    fn kind(&self) -> &str {
        JOINT_LIMIT_KIND
    }

    fn keys(&self) -> &[usize] {
        &self.keys
    }

    fn dim(&self) -> usize {
        self.lower.len() * if self.velocity.is_some() { 2 } else { 1 }
    }

    fn noise(&self) -> &NoiseModel {
        &self.noise
    }

    fn structure(&self) -> FactorStructure<'_> {
        FactorStructure::Hinge(self)
    }

    fn evaluate(
        &self,
        states: &DMatrix<f64>,
        residual: &mut [f64],
        jacobians: Option<&mut [DMatrix<f64>]>,
    ) {
        let n = self.lower.len();
        let x = states.column(self.keys[0]);
        let mut jac = jacobians.map(|j| {
            j[0].as_mut_slice().fill(0.0);
            &mut j[0]
        });
        for k in 0..n {
            let (h, d) = hinge(x[k], self.lower[k], self.upper[k], self.epsilon);
            residual[k] = h;
            if let Some(j) = jac.as_deref_mut() {
                j[(k, k)] = d;
            }
        }
        if let Some(v) = &self.velocity {
            for k in 0..n {
                let (h, d) = hinge(x[n + k], -v[k], v[k], self.velocity_epsilon);
                residual[n + k] = h;
                if let Some(j) = jac.as_deref_mut() {
                    j[(n + k, n + k)] = d;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_are_zero_inside_and_grow_outside() {
        let f = JointLimitFactor::new(
            0,
            vec![0.0, f64::NEG_INFINITY],
            vec![1.0, f64::INFINITY],
            0.1,
            0.01,
        )
        .with_velocity(vec![0.5, 0.5], 0.0);
        assert_eq!(f.dim(), 4);
        let mut r = [9.0; 4];
        f.evaluate(
            &DMatrix::from_column_slice(4, 1, &[0.5, 100.0, 0.2, -0.3]),
            &mut r,
            None,
        );
        assert_eq!(r, [0.0; 4]);
        f.evaluate(
            &DMatrix::from_column_slice(4, 1, &[1.5, -100.0, 0.7, -0.9]),
            &mut r,
            None,
        );
        let want = [0.6, 0.0, 0.2, 0.4];
        assert!(
            r.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-12),
            "{r:?}"
        );
    }
}
