//! Initial guesses of a whole-arm reproduction (joint states `[q; q̇]`, `2n × (N+1)`):
//! [`mean_path_ik`], inverse kinematics of the prior's mean end-effector path bent
//! through the start and goal, and [`straight_joint_path`], the straight line in joint
//! space between two configurations.

use clamp_api::{Error, GaussMarkovPrior, InputKind, Location, Result};
use nalgebra::{DMatrix, DVector, Vector3};

use crate::ik::{Ik, IkOptions, IkTarget};
use crate::robot::{Pose, Robot};

/// Where a reproduction starts or ends.
#[derive(Debug, Clone, PartialEq)]
pub enum Endpoint {
    /// A joint configuration (`dof` values).
    Configuration(Vec<f64>),
    /// An end-effector position (m).
    Position(Vector3<f64>),
}

impl Endpoint {
    /// The end-effector position of this endpoint.
    fn tip(&self, robot: &Robot, frames: &mut [Pose]) -> Vector3<f64> {
        match self {
            Endpoint::Configuration(q) => robot.tip_pose(q, frames).translation.vector,
            Endpoint::Position(p) => *p,
        }
    }
}

/// The prior's mean rollout `μ_{i+1} = Φ μ_i + u` (`D × (N+1)`).
fn mean_rollout(prior: &GaussMarkovPrior) -> DMatrix<f64> {
    let mut x = DMatrix::zeros(prior.state_dim(), prior.steps() + 1);
    x.set_column(0, prior.initial_mean());
    for (i, tr) in prior.transitions().iter().enumerate() {
        let next: DVector<f64> = &tr.phi * x.column(i) + &tr.u;
        x.set_column(i + 1, &next);
    }
    x
}

/// Joint velocities by finite differences of the positions (central inside, one-sided at
/// the ends), written below the positions of `x` (`2n × (N+1)`).
fn difference_velocities(x: &mut DMatrix<f64>, times: &[f64]) {
    let n = x.nrows() / 2;
    let last = times.len() - 1;
    for i in 0..=last {
        let (a, b) = (i.saturating_sub(1), (i + 1).min(last));
        let dt = times[b] - times[a];
        for k in 0..n {
            x[(n + k, i)] = if dt > 0.0 {
                (x[(k, b)] - x[(k, a)]) / dt
            } else {
                0.0
            };
        }
    }
}

/// The whole-arm initial guess from the prior (over `x, y, z`): its mean end-effector
/// path `μ_i`, shifted linearly in time so that it begins at the start's and ends at the
/// goal's end-effector position (`p_i = μ_i + (1 − s_i)(p_start − μ_0) + s_i (p_goal −
/// μ_N)`, `s_i` the fraction of the duration; an absent endpoint leaves its end of the
/// mean in place), solved by IK state by state, each from the previous solution (the
/// first from the start configuration, or `seed`) moved on by the step of the straight
/// joint line to the goal configuration (or to the IK of the goal position), so the
/// joints move continuously and the redundancy follows that line. A
/// goal configuration is then blended in linearly in time (`q_i += s_i (q_goal − q_N)`)
/// and the velocities are finite differences of the positions. An unreachable path
/// point is an error naming its state.
pub fn mean_path_ik(
    robot: &Robot,
    prior: &GaussMarkovPrior,
    start: Option<&Endpoint>,
    goal: Option<&Endpoint>,
    seed: &[f64],
    options: IkOptions,
) -> Result<DMatrix<f64>> {
    let n = robot.dof();
    if prior.position_dim() != 3 {
        return Err(Error::input(
            "prior",
            Location::Whole,
            InputKind::DimensionMismatch,
            format!(
                "{} position coordinates, expected an end-effector prior over x, y, z",
                prior.position_dim()
            ),
        ));
    }
    for e in [start, goal].into_iter().flatten() {
        if let Endpoint::Configuration(q) = e {
            check_configuration(robot, q)?;
        }
    }
    let mut frames = vec![Pose::identity(); robot.frame_count()];
    let mean = mean_rollout(prior);
    let last = prior.steps();
    let times = prior.times();
    let duration = times[last] - times[0];
    let mu0 = Vector3::new(mean[(0, 0)], mean[(1, 0)], mean[(2, 0)]);
    let mun = Vector3::new(mean[(0, last)], mean[(1, last)], mean[(2, last)]);
    let ds = start.map_or(Vector3::zeros(), |e| e.tip(robot, &mut frames) - mu0);
    let dg = goal.map_or(Vector3::zeros(), |e| e.tip(robot, &mut frames) - mun);
    let mut seed = match start {
        Some(Endpoint::Configuration(q)) => q.clone(),
        _ => seed.to_vec(),
    };
    let mut ik = Ik::new(robot, options)?;
    let fraction = |i: usize| {
        if duration > 0.0 {
            (times[i] - times[0]) / duration
        } else {
            0.0
        }
    };
    let solve = |ik: &mut Ik<'_>, i: usize, seed: &[f64]| {
        let s = fraction(i);
        let mu = Vector3::new(mean[(0, i)], mean[(1, i)], mean[(2, i)]);
        let target = mu + ds * (1.0 - s) + dg * s;
        ik.solve(&IkTarget::Position(target), seed)
            .map_err(|e| match e.as_input() {
                Some(inner) => Error::input(
                    "initial guess",
                    Location::Field(format!("state {i}")),
                    inner.kind,
                    format!(
                        "IK of the prior's mean end-effector path at t = {}: {}",
                        times[i], inner.message
                    ),
                ),
                None => e,
            })
    };
    // Seeds step along the straight joint line from the start to the goal configuration
    // (the goal's IK when it is a position), so the arm's redundancy moves as on that
    // line: the joint-space GP prior's favourite.
    let first = seed.clone();
    let line_end = match goal {
        Some(Endpoint::Configuration(q)) => Some(q.clone()),
        Some(Endpoint::Position(_)) => Some(solve(&mut ik, last, &first)?.q),
        None => None,
    };
    let mut x = DMatrix::zeros(2 * n, last + 1);
    for i in 0..=last {
        if let (Some(end), true) = (&line_end, i > 0) {
            let ds = fraction(i) - fraction(i - 1);
            for k in 0..n {
                seed[k] += ds * (end[k] - first[k]);
            }
        }
        let sol = solve(&mut ik, i, &seed)?;
        x.view_mut((0, i), (n, 1)).copy_from_slice(&sol.q);
        seed = sol.q;
    }
    if let Some(Endpoint::Configuration(qg)) = goal {
        let end: Vec<f64> = (0..n).map(|k| qg[k] - x[(k, last)]).collect();
        for i in 0..=last {
            let s = if duration > 0.0 {
                (times[i] - times[0]) / duration
            } else {
                1.0
            };
            for k in 0..n {
                x[(k, i)] += s * end[k];
            }
        }
    }
    difference_velocities(&mut x, times);
    Ok(x)
}

/// The straight line in joint space from configuration `start` to `goal` at constant
/// velocity over `times` (`2n × (N+1)`).
pub fn straight_joint_path(
    robot: &Robot,
    start: &[f64],
    goal: &[f64],
    times: &[f64],
) -> Result<DMatrix<f64>> {
    check_configuration(robot, start)?;
    check_configuration(robot, goal)?;
    let n = robot.dof();
    let last = times.len() - 1;
    let duration = times[last] - times[0];
    let mut x = DMatrix::zeros(2 * n, times.len());
    for (i, t) in times.iter().enumerate() {
        let s = if duration > 0.0 {
            (t - times[0]) / duration
        } else {
            0.0
        };
        for k in 0..n {
            x[(k, i)] = start[k] + s * (goal[k] - start[k]);
            if duration > 0.0 {
                x[(n + k, i)] = (goal[k] - start[k]) / duration;
            }
        }
    }
    Ok(x)
}

fn check_configuration(robot: &Robot, q: &[f64]) -> Result<()> {
    robot.check_joints(q, "configuration")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::JACO2_HOME;
    use clamp_api::Transition;

    /// A constant-velocity prior along a line from `p0` with velocity `v`, 1 s.
    fn line_prior(p0: [f64; 3], v: [f64; 3], n: usize) -> GaussMarkovPrior {
        let dt = 1.0 / n as f64;
        let mut phi = DMatrix::identity(6, 6);
        for k in 0..3 {
            phi[(k, 3 + k)] = dt;
        }
        let tr = Transition {
            phi,
            u: DVector::zeros(6),
            q: DMatrix::identity(6, 6) * 1e-4,
        };
        let mean = DVector::from_iterator(6, p0.into_iter().chain(v));
        GaussMarkovPrior::new(
            "line",
            ["x", "y", "z"].map(String::from).to_vec(),
            (0..=n).map(|i| i as f64 * dt).collect(),
            mean,
            DMatrix::identity(6, 6) * 1e-4,
            vec![tr; n],
        )
        .unwrap()
    }

    #[test]
    fn the_ik_path_follows_the_bent_mean_and_meets_the_endpoints() {
        let arm = crate::jaco2();
        let mut frames = vec![Pose::identity(); arm.frame_count()];
        let p_home = arm.tip_pose(&JACO2_HOME, &mut frames).translation.vector;
        let prior = line_prior([0.2, -0.3, 0.4], [0.0, 0.3, 0.0], 10);
        let goal = Vector3::new(0.25, 0.1, 0.45);
        let start = Endpoint::Configuration(JACO2_HOME.to_vec());
        let x = mean_path_ik(
            &arm,
            &prior,
            Some(&start),
            Some(&Endpoint::Position(goal)),
            &JACO2_HOME,
            IkOptions::default(),
        )
        .unwrap();
        assert_eq!(x.shape(), (14, 11));
        for k in 0..7 {
            assert!((x[(k, 0)] - JACO2_HOME[k]).abs() < 1e-6);
        }
        let q_end: Vec<f64> = x.column(10).iter().take(7).copied().collect();
        let tip_end = arm.tip_pose(&q_end, &mut frames).translation.vector;
        assert!((tip_end - goal).norm() < 1e-6);
        // Midway: the mean point shifted by half of each end's offset.
        let q5: Vec<f64> = x.column(5).iter().take(7).copied().collect();
        let tip5 = arm.tip_pose(&q5, &mut frames).translation.vector;
        let mu5 = Vector3::new(0.2, -0.15, 0.4);
        let mu0 = Vector3::new(0.2, -0.3, 0.4);
        let mun = Vector3::new(0.2, 0.0, 0.4);
        let want = mu5 + (p_home - mu0) * 0.5 + (goal - mun) * 0.5;
        assert!((tip5 - want).norm() < 1e-6);
        // Continuity: no joint jumps by more than a fraction of a radian per step.
        for i in 0..10 {
            for k in 0..7 {
                assert!(
                    (x[(k, i + 1)] - x[(k, i)]).abs() < 0.5,
                    "state {i}, joint {k}"
                );
            }
        }
    }

    #[test]
    fn straight_path_and_bad_configurations() {
        let arm = crate::jaco2();
        let times = [0.0, 0.5, 1.0];
        let goal = [4.0, 3.0, 0.5, 1.0, 4.0, 4.0, 4.0];
        let x = straight_joint_path(&arm, &JACO2_HOME, &goal, &times).unwrap();
        for k in 0..7 {
            assert!((x[(k, 1)] - 0.5 * (JACO2_HOME[k] + goal[k])).abs() < 1e-15);
            assert!((x[(7 + k, 2)] - (goal[k] - JACO2_HOME[k])).abs() < 1e-15);
        }
        assert!(straight_joint_path(&arm, &[0.0; 6], &goal, &times).is_err());
        let prior = line_prior([0.2, -0.3, 0.4], [0.0, 0.3, 0.0], 4);
        let far = Endpoint::Position(Vector3::new(5.0, 0.0, 0.0));
        let e = mean_path_ik(
            &arm,
            &prior,
            None,
            Some(&far),
            &JACO2_HOME,
            IkOptions::default(),
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("state 4") && e.to_string().contains("out of reach"),
            "{e}"
        );
    }
}
