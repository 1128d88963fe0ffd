//! Inverse kinematics: damped least squares (Levenberg–Marquardt) to a tip position or
//! pose, within the joint limits, from a seed and then from seeded random restarts.

use std::f64::consts::{PI, TAU};

use clamp_api::{Error, InputKind, Location, Result};
use nalgebra::{DMatrix, Matrix3, Matrix6, Rotation3, Vector3, Vector6};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

use crate::robot::{Pose, Robot};

/// Settings of [`Ik`]; the defaults are in the field docs.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct IkOptions {
    /// Tip position tolerance (m). Default `1e-9`.
    pub tolerance: f64,
    /// Tip orientation tolerance (rad), for pose targets. Default `1e-9`.
    pub orientation_tolerance: f64,
    /// Iterations per attempt. Default `100`.
    pub max_iterations: usize,
    /// Initial damping λ (m); adapted per iteration within `[1e-9, 1e3]`. Default `1e-2`.
    pub damping: f64,
    /// Random restarts after the attempt from the seed fails. Default `30`.
    pub restarts: usize,
    /// Seed of the random restart configurations. Default `0`.
    pub seed: u64,
    /// Length (m per rad) that weighs orientation against position errors in pose
    /// targets. Default `0.2`.
    pub orientation_weight: f64,
}

impl Default for IkOptions {
    fn default() -> Self {
        IkOptions {
            tolerance: 1e-9,
            orientation_tolerance: 1e-9,
            max_iterations: 100,
            damping: 1e-2,
            restarts: 30,
            seed: 0,
            orientation_weight: 0.2,
        }
    }
}

/// What the tip should reach.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IkTarget {
    /// A world position of the tip (m).
    Position(Vector3<f64>),
    /// A world pose of the tip.
    Pose(Pose),
}

impl IkTarget {
    fn position(&self) -> Vector3<f64> {
        match self {
            IkTarget::Position(p) => *p,
            IkTarget::Pose(t) => t.translation.vector,
        }
    }
}

/// A solved configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct IkSolution {
    /// Joint positions, within the limits; unlimited rotating joints are taken within π of
    /// the seed.
    pub q: Vec<f64>,
    /// Remaining tip position error (m).
    pub position_error: f64,
    /// Remaining tip orientation error (rad; 0 for position targets).
    pub orientation_error: f64,
    /// Iterations of the successful attempt.
    pub iterations: usize,
    /// Attempts made (1: the seed sufficed).
    pub attempts: usize,
}

/// An inverse kinematics solver for one robot, with its buffers set up once.
#[derive(Debug, Clone)]
pub struct Ik<'r> {
    robot: &'r Robot,
    options: IkOptions,
    frames: Vec<Pose>,
    jac: DMatrix<f64>,
    q: Vec<f64>,
    trial: Vec<f64>,
    dq: Vec<f64>,
}

/// The error vector (position rows, then weighted orientation rows) and its squared norm.
#[derive(Debug, Clone, Copy)]
struct Residual {
    e: Vector6<f64>,
    position: f64,
    orientation: f64,
    cost: f64,
}

impl<'r> Ik<'r> {
    /// A solver for `robot`; the options must be positive (restarts and seed any).
    pub fn new(robot: &'r Robot, options: IkOptions) -> Result<Self> {
        let checks = [
            ("tolerance", options.tolerance),
            ("orientation_tolerance", options.orientation_tolerance),
            ("damping", options.damping),
            ("orientation_weight", options.orientation_weight),
            ("max_iterations", options.max_iterations as f64),
        ];
        for (name, v) in checks {
            if !(v > 0.0 && v.is_finite()) {
                return Err(Error::input(
                    "IK options",
                    Location::Field(name.into()),
                    InputKind::InvalidValue,
                    format!("found {v}, expected a positive number"),
                ));
            }
        }
        let n = robot.dof();
        Ok(Ik {
            robot,
            options,
            frames: vec![Pose::identity(); robot.frame_count()],
            jac: DMatrix::zeros(6, n),
            q: vec![0.0; n],
            trial: vec![0.0; n],
            dq: vec![0.0; n],
        })
    }

    /// Solve for `target` starting from `seed` (dof joint positions); when the seeded
    /// attempt fails, retry from random configurations within the limits. A target
    /// beyond the arm's reach, or one no attempt reaches, is an [`Error::Input`] naming the
    /// target.
    pub fn solve(&mut self, target: &IkTarget, seed: &[f64]) -> Result<IkSolution> {
        let p = target.position();
        let bad = |kind, msg: String| Error::input("IK target", Location::Whole, kind, msg);
        self.robot.check_joints(seed, "IK seed")?;
        if p.iter().any(|v| !v.is_finite()) {
            return Err(bad(
                InputKind::NonFinite,
                format!("position {p:?} is not finite"),
            ));
        }
        if let Some(reach) = self.robot.reach() {
            let shoulder = self.robot.joints()[0].origin.translation.vector;
            let d = (p - shoulder).norm();
            if d > reach {
                return Err(bad(
                    InputKind::InvalidValue,
                    format!(
                        "position [{}, {}, {}] is out of reach: {d:.4} m from the first joint, the arm reaches at most {reach:.4} m",
                        p.x, p.y, p.z
                    ),
                ));
            }
        }
        let mut rng = StdRng::seed_from_u64(self.options.seed);
        let mut best = f64::INFINITY;
        let mut start = seed.to_vec();
        for attempt in 0..=self.options.restarts {
            if attempt > 0 {
                for (j, (s, joint)) in start.iter_mut().zip(self.robot.joints()).enumerate() {
                    *s = if joint.is_limited() {
                        rng.random_range(joint.lower..=joint.upper)
                    } else if joint.kind.rotates() {
                        seed[j] + rng.random_range(-PI..PI)
                    } else {
                        seed[j] + rng.random_range(-1.0..1.0)
                    };
                }
            }
            let (res, iterations) = self.attempt(target, &start);
            best = best.min(res.position);
            if self.converged(&res) {
                let mut q = self.q.clone();
                for ((x, s), joint) in q.iter_mut().zip(seed).zip(self.robot.joints()) {
                    if joint.kind.rotates() && !joint.is_limited() {
                        *x += TAU * ((s - *x) / TAU).round();
                    }
                }
                return Ok(IkSolution {
                    q,
                    position_error: res.position,
                    orientation_error: res.orientation,
                    iterations,
                    attempts: attempt + 1,
                });
            }
        }
        Err(bad(
            InputKind::InvalidValue,
            format!(
                "position [{}, {}, {}] is not reachable within the joint limits: the closest of {} attempts ends {best:.3e} m away",
                p.x,
                p.y,
                p.z,
                self.options.restarts + 1
            ),
        ))
    }

    fn converged(&self, r: &Residual) -> bool {
        r.position <= self.options.tolerance && r.orientation <= self.options.orientation_tolerance
    }

    /// Residual of `q` (written to `self.frames`).
    fn residual(&mut self, target: &IkTarget, which_trial: bool) -> Residual {
        let q = if which_trial { &self.trial } else { &self.q };
        let tip = self.robot.tip_pose(q, &mut self.frames);
        let ep = target.position() - tip.translation.vector;
        let eo = match target {
            IkTarget::Position(_) => Vector3::zeros(),
            IkTarget::Pose(t) => rotation_log(&(t.rotation * tip.rotation.inverse())),
        };
        let w = self.options.orientation_weight;
        let e = Vector6::new(ep.x, ep.y, ep.z, w * eo.x, w * eo.y, w * eo.z);
        Residual {
            e,
            position: ep.norm(),
            orientation: eo.norm(),
            cost: e.norm_squared(),
        }
    }

    /// One damped least-squares attempt from `start`; leaves the result in `self.q`.
    fn attempt(&mut self, target: &IkTarget, start: &[f64]) -> (Residual, usize) {
        for ((q, s), j) in self.q.iter_mut().zip(start).zip(self.robot.joints()) {
            *q = j.clamp(*s);
        }
        let rows = if matches!(target, IkTarget::Pose(_)) {
            6
        } else {
            3
        };
        let w = self.options.orientation_weight;
        let mut res = self.residual(target, false);
        let mut lambda = self.options.damping;
        for it in 0..self.options.max_iterations {
            if self.converged(&res) {
                return (res, it);
            }
            // Jacobian at q (self.frames holds q's frames here).
            self.robot.tip_jacobian(&self.frames, &mut self.jac);
            for c in 0..self.jac.ncols() {
                for r in 3..6 {
                    self.jac[(r, c)] *= w;
                }
            }
            let mut jjt = Matrix6::<f64>::zeros();
            for r in 0..rows {
                for c in 0..rows {
                    jjt[(r, c)] = self.jac.row(r).dot(&self.jac.row(c));
                }
            }
            loop {
                if !self.step(&jjt, &res.e, rows, lambda) {
                    return (res, it);
                }
                for (((t, q), d), j) in self
                    .trial
                    .iter_mut()
                    .zip(&self.q)
                    .zip(&self.dq)
                    .zip(self.robot.joints())
                {
                    *t = j.clamp(q + d);
                }
                let r = self.residual(target, true);
                if r.cost < res.cost {
                    std::mem::swap(&mut self.q, &mut self.trial);
                    res = r;
                    lambda = (lambda / 3.0).max(1e-9);
                    break;
                }
                lambda *= 4.0;
                if lambda > 1e3 {
                    // Stuck (a limit or a local minimum): restore q's frames and give up.
                    let _ = self.residual(target, false);
                    return (res, it);
                }
            }
        }
        (res, self.options.max_iterations)
    }

    /// `dq = Jᵀ (J Jᵀ + λ² I)⁻¹ e` into `self.dq`; false when the system is singular.
    fn step(&mut self, jjt: &Matrix6<f64>, e: &Vector6<f64>, rows: usize, lambda: f64) -> bool {
        let l2 = lambda * lambda;
        let y: Vector6<f64> = if rows == 3 {
            let a = Matrix3::from_fn(|r, c| jjt[(r, c)] + if r == c { l2 } else { 0.0 });
            match a.cholesky() {
                Some(ch) => {
                    let y3 = ch.solve(&Vector3::new(e[0], e[1], e[2]));
                    Vector6::new(y3.x, y3.y, y3.z, 0.0, 0.0, 0.0)
                }
                None => return false,
            }
        } else {
            let a = jjt + Matrix6::identity() * l2;
            match a.cholesky() {
                Some(ch) => ch.solve(e),
                None => return false,
            }
        };
        for (c, d) in self.dq.iter_mut().enumerate() {
            *d = (0..rows).map(|r| self.jac[(r, c)] * y[r]).sum();
        }
        true
    }
}

/// The rotation vector `θ a` of `r` (its logarithm), accurate for small angles, where
/// `Rotation3::scaled_axis` loses the angle to `acos`.
pub(crate) fn rotation_log(r: &Rotation3<f64>) -> Vector3<f64> {
    let m = r.matrix();
    let v = Vector3::new(
        m[(2, 1)] - m[(1, 2)],
        m[(0, 2)] - m[(2, 0)],
        m[(1, 0)] - m[(0, 1)],
    ) / 2.0;
    let s = v.norm();
    let c = (m.trace() - 1.0) / 2.0;
    if s > 1e-6 || c > 0.0 {
        let theta = s.atan2(c);
        if s > 0.0 {
            v * (theta / s)
        } else {
            v
        }
    } else {
        // Near π the skew part vanishes: the axis from the symmetric part, a aᵀ ≈ (R + I)/2,
        // its sign from the skew part.
        let b = (m + Matrix3::identity()) / 2.0;
        let k = (0..3)
            .max_by(|&i, &j| b[(i, i)].total_cmp(&b[(j, j)]))
            .unwrap_or(0);
        let mut a = b.column(k) / b[(k, k)].max(1e-300).sqrt();
        if a.dot(&v) < 0.0 {
            a = -a;
        }
        a.normalize() * s.atan2(c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_log_is_accurate_for_small_and_large_angles() {
        let axis = nalgebra::Unit::new_normalize(Vector3::new(0.3, -1.0, 0.5));
        for theta in [1e-12, 1e-8, 1e-3, 1.0, 3.0, std::f64::consts::PI - 1e-9] {
            let r = Rotation3::from_axis_angle(&axis, theta);
            let v = rotation_log(&r);
            assert!(
                (v - axis.into_inner() * theta).norm() < 1e-9 * theta.max(1e-3),
                "{theta}: {v:?}"
            );
        }
    }
}
