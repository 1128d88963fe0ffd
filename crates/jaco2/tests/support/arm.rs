//! The whole-arm sweep scenario shared by the reproduction tests and the bench: the
//! JACO2 moves from its home pose to a configuration 1.2 rad round joint 1, and on the
//! straight joint-space path between them the elbow sweeps through a box. The prior's
//! mean end-effector path is the forward kinematics of that straight path, so only the
//! arm's redundancy (the elbow) can avoid the box.
#![allow(dead_code)]

use std::sync::Arc;

use clamp_api::{
    Body, FactorGraph, GaussMarkovPrior, Likelihood, Obstacle, Scene, Shape, SignedDistance,
    TaskMap, Transition,
};
use clamp_jaco2::{jaco2, straight_joint_path, ArmBody, Pose, Robot, JACO2_HOME};
use clamp_solvers::factors::{hermite_position, hermite_weights};
use clamp_solvers::problem::{assemble_arm, ArmParams, Joints};
use nalgebra::{DMatrix, DVector, Vector3};

/// Goal configuration of the sweep.
pub const GOAL_Q: [f64; 7] = [6.3, 2.9, 0.0, 1.2, 4.6, 4.5, 4.9];

/// Duration of the motion (s).
pub const DURATION: f64 = 3.0;

/// The joint table of a robot for [`assemble_arm`].
pub fn joints(robot: &Robot) -> Joints {
    Joints {
        names: (1..=robot.dof()).map(|k| format!("q{k}")).collect(),
        lower: robot.joints().iter().map(|j| j.lower).collect(),
        upper: robot.joints().iter().map(|j| j.upper).collect(),
        velocity: robot.joints().iter().map(|j| j.velocity).collect(),
    }
}

fn cube(centre: Vector3<f64>, size: [f64; 3]) -> Obstacle {
    Obstacle::new(None, Shape::Box { size }, centre, Vector3::zeros()).unwrap()
}

/// The scenario: times, the straight joint path, the prior along its end-effector path,
/// and the scene (the sweep box, plus two boxes off the path when `three_boxes`).
pub struct Sweep {
    pub robot: Robot,
    pub body: Arc<ArmBody>,
    pub times: Vec<f64>,
    pub straight: DMatrix<f64>,
    pub prior: GaussMarkovPrior,
    pub scene: Arc<Scene>,
    pub goal_tip: Vector3<f64>,
}

impl Sweep {
    /// `states` grid states over [`DURATION`].
    pub fn new(states: usize, three_boxes: bool) -> Self {
        let robot = jaco2();
        let n = states - 1;
        let times: Vec<f64> = (0..=n).map(|i| DURATION * i as f64 / n as f64).collect();
        let straight = straight_joint_path(&robot, &JACO2_HOME, &GOAL_Q, &times).unwrap();
        // The elbow (origin of link 4) halfway, pushed 3 cm outward from the base axis:
        // the box's near face passes through the elbow's centre.
        let mut frames = vec![Pose::identity(); robot.frame_count()];
        let mid: Vec<f64> = (0..7).map(|k| 0.5 * (JACO2_HOME[k] + GOAL_Q[k])).collect();
        robot.fk(&mid, &mut frames);
        let elbow = frames[4].translation.vector;
        let out = Vector3::new(elbow.x, elbow.y, 0.0).normalize();
        let mut obstacles = vec![cube(elbow + out * 0.03, [0.06, 0.06, 0.06])];
        if three_boxes {
            // A table under the arm's reach and a pillar behind the base.
            obstacles.push(cube(Vector3::new(0.3, -0.3, -0.05), [0.4, 0.4, 0.1]));
            obstacles.push(cube(Vector3::new(-0.45, 0.3, 0.4), [0.1, 0.1, 0.8]));
        }
        let goal_tip = robot.tip_pose(&GOAL_Q, &mut frames).translation.vector;
        let prior = tip_prior(
            &robot,
            &straight,
            &times,
            std::env::var("QT").map_or(0.05, |v| v.parse().unwrap()),
        );
        Sweep {
            body: Arc::new(ArmBody::jaco2()),
            robot,
            times,
            straight,
            prior,
            scene: Arc::new(Scene::new(obstacles)),
            goal_tip,
        }
    }

    /// The whole-arm graph under `events`.
    pub fn graph(&self, events: &[Box<dyn Likelihood>]) -> FactorGraph {
        assemble_arm(
            &self.prior,
            self.scene.clone(),
            self.body.clone(),
            &joints(&self.robot),
            events,
            &ArmParams {
                qc: 0.1,
                ..ArmParams::default()
            },
        )
        .unwrap()
    }
}

/// A task-space Gauss-Markov prior whose mean is the tip path of the joint path `x`
/// (`[fk(q); J q̇]`), with constant-velocity transitions of power spectral density `qc`.
pub fn tip_prior(robot: &Robot, x: &DMatrix<f64>, times: &[f64], qc: f64) -> GaussMarkovPrior {
    let n = times.len() - 1;
    let mut mean = DMatrix::zeros(6, n + 1);
    let mut y = [0.0; 6];
    for i in 0..=n {
        robot.map(x.column(i).as_slice(), &mut y, None);
        mean.column_mut(i).copy_from_slice(&y);
    }
    let transitions = (0..n)
        .map(|i| {
            let dt = times[i + 1] - times[i];
            let mut phi = DMatrix::identity(6, 6);
            let mut q = DMatrix::zeros(6, 6);
            for k in 0..3 {
                phi[(k, 3 + k)] = dt;
                q[(k, k)] = qc * dt.powi(3) / 3.0;
                q[(k, 3 + k)] = qc * dt.powi(2) / 2.0;
                q[(3 + k, k)] = qc * dt.powi(2) / 2.0;
                q[(3 + k, 3 + k)] = qc * dt;
            }
            let u: DVector<f64> = mean.column(i + 1) - &phi * mean.column(i);
            Transition { phi, u, q }
        })
        .collect();
    GaussMarkovPrior::new(
        "sweep",
        ["x", "y", "z"].map(String::from).to_vec(),
        times.to_vec(),
        mean.column(0).into_owned(),
        DMatrix::identity(6, 6) * 1e-4,
        transitions,
    )
    .unwrap()
}

/// The smallest clearance (exact scene distance minus radius) of any body sphere at every
/// state and at `checks` points of the joint-space Hermite curve between consecutive
/// states, with the state (or interval) where it occurs.
pub fn min_sphere_clearance(
    body: &dyn Body,
    sdf: &dyn SignedDistance,
    x: &DMatrix<f64>,
    times: &[f64],
    checks: usize,
) -> (f64, usize) {
    let n = body.position_dim();
    let mut centres = vec![Vector3::zeros(); body.sphere_count()];
    let mut worst = (f64::INFINITY, 0);
    let mut visit = |q: &[f64], at: usize| {
        body.centres(q, &mut centres, None);
        for (k, c) in centres.iter().enumerate() {
            let g = sdf.distance(c) - body.radius(k);
            if g < worst.0 {
                worst = (g, at);
            }
        }
    };
    let mut q = vec![0.0; n];
    for i in 0..x.ncols() {
        visit(&x.column(i).as_slice()[..n], i);
        if i + 1 < x.ncols() {
            for j in 1..=checks {
                let w = hermite_weights(j as f64 / (checks + 1) as f64, times[i + 1] - times[i]);
                hermite_position(
                    x.column(i).as_slice(),
                    x.column(i + 1).as_slice(),
                    &w,
                    &mut q,
                );
                visit(&q, i);
            }
        }
    }
    worst
}
