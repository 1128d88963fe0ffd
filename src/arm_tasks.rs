//! Whole-arm reproductions on random reachable tasks: the reaching skill's prior (learned
//! from the built-in scenario's demos, weighted, on an `N`-step grid) reproduced by an arm
//! from a random start to a random goal of its end effector among the reaching room's
//! three boxes. A task is drawn from configurations within the joint limits whose every
//! sphere clears the boxes by 2 cm and whose tip lies in the room's region; a reproduction
//! is *valid* when it converged, its verdict is valid (certified collision-free, within
//! the limits) and its end effector starts and ends within 1 mm of the task's points.
//! The benchmark (`cargo bench --bench arm_tasks`) runs 100 tasks per arm; a test runs 10.

use std::sync::Arc;
use std::time::Instant;

use nalgebra::Vector3;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

use crate::api::registry::{PluginSpec, Registry};
use crate::api::{GaussMarkovPrior, Result, Scene, WeightContext};
use crate::arm::{ArmProblem, ArmSetup};
use crate::experiment::weigh_in_rooms;
use crate::jaco2::{home_configuration, ArmBody, Endpoint, Pose};
use crate::prior::{preprocess, Preprocessing};
use crate::scenario::reaching;

/// The region of the reaching room the tasks' points are drawn from (m): `[lo, hi]`.
pub const REGION: ([f64; 3], [f64; 3]) = ([-0.45, -0.75, 0.02], [0.55, -0.1, 0.35]);

/// How far every sphere of a task's configurations clears the boxes (m).
pub const TASK_CLEARANCE: f64 = 0.02;

/// The reaching skill's prior on `steps` steps, and the room its demos were recorded in.
pub fn reaching_prior(steps: usize) -> Result<(GaussMarkovPrior, Arc<Scene>)> {
    let scenario = reaching(8, 1)?;
    let options = Preprocessing {
        steps: Some(steps),
        ..Preprocessing::default()
    };
    let trajectories = preprocess(&scenario.demos, &options)?;
    let registry = Registry::global()?;
    let weight = registry.weight(&PluginSpec::named("obstacle-hinge", "tasks"))?;
    let weights = weigh_in_rooms(weight.as_ref(), &trajectories, &scenario.demos)?;
    let learner = registry.learner(&PluginSpec::named("batch", "tasks"))?;
    let prior = learner.learn(&trajectories, &weights)?.prior;
    let room = scenario
        .scenes
        .iter()
        .find(|(n, _)| n == "room")
        .expect("the room")
        .1
        .clone();
    Ok((prior, room))
}

/// The tip position of configuration `q`, when every sphere clears `scene` by
/// [`TASK_CLEARANCE`] and the tip lies in [`REGION`].
fn task_point(body: &ArmBody, scene: &Scene, q: &[f64]) -> Option<Vector3<f64>> {
    let clear = crate::weights::clearance(q, &WeightContext { sdf: scene, body }) > TASK_CLEARANCE;
    let robot = body.robot();
    let mut frames = vec![Pose::identity(); robot.frame_count()];
    let tip = robot.tip_pose(q, &mut frames).translation.vector;
    let (lo, hi) = REGION;
    let inside = (0..3).all(|i| tip[i] >= lo[i] && tip[i] <= hi[i]);
    (clear && inside).then_some(tip)
}

/// `count` tasks `(start, goal)` for `body` in `scene`, drawn with `seed`: tip points of
/// random configurations within the limits (unlimited joints within ±π), at least 0.2 m
/// apart.
pub fn random_tasks(
    body: &ArmBody,
    scene: &Scene,
    count: usize,
    seed: u64,
) -> Vec<[Vector3<f64>; 2]> {
    let mut rng = StdRng::seed_from_u64(seed);
    let joints = body.robot().joints();
    let draw = |rng: &mut StdRng| loop {
        let q: Vec<f64> = joints
            .iter()
            .map(|j| {
                let (lo, hi) = if j.is_limited() {
                    (j.lower, j.upper)
                } else {
                    (-std::f64::consts::PI, std::f64::consts::PI)
                };
                rng.random_range(lo..=hi)
            })
            .collect();
        if let Some(p) = task_point(body, scene, &q) {
            return p;
        }
    };
    let mut tasks = Vec::with_capacity(count);
    while tasks.len() < count {
        let (a, b) = (draw(&mut rng), draw(&mut rng));
        if (a - b).norm() >= 0.2 {
            tasks.push([a, b]);
        }
    }
    tasks
}

/// How one task went.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskOutcome {
    /// Whether it is valid (see the module docs).
    pub valid: bool,
    /// Why not, when it is not.
    pub why: Option<String>,
    /// Set-up and solve time (s).
    pub seconds: f64,
    /// Solver iterations.
    pub iterations: usize,
    /// Solves it took (more than 1 when retried: [`crate::arm::ArmProblem::retry`]).
    pub attempts: usize,
    /// The start and goal configurations solved between (0: the quickest pair;
    /// [`crate::arm::ArmReproduction::endpoints`]).
    pub endpoints: usize,
}

/// Reproduce `prior` with `body` on `task` in `scene` (the default `gauss-newton`, the
/// default collision hinge).
pub fn run_task(
    body: &ArmBody,
    prior: &GaussMarkovPrior,
    scene: &Arc<Scene>,
    task: &[Vector3<f64>; 2],
) -> Result<TaskOutcome> {
    let registry = Registry::global()?;
    let solver = registry.solver(&PluginSpec::named("gauss-newton", "tasks"))?;
    let hinge = registry.likelihood(&PluginSpec::named("collision-hinge", "tasks"))?;
    let started = Instant::now();
    let mut problem = ArmProblem::new(Endpoint::Position(task[0]), Endpoint::Position(task[1]));
    problem.ik_seed = home_configuration(body.robot());
    problem.body = body.clone();
    problem.events = vec![hinge];
    let outcome =
        ArmSetup::new(prior, scene.clone(), problem).and_then(|mut s| s.solve(solver.as_ref()));
    let seconds = started.elapsed().as_secs_f64();
    let r = match outcome {
        Ok(r) => r,
        Err(e) => {
            return Ok(TaskOutcome {
                valid: false,
                why: Some(format!("error: {e}")),
                seconds,
                iterations: 0,
                attempts: 0,
                endpoints: 0,
            })
        }
    };
    let ee = &r.end_effector;
    let at = |i: usize| Vector3::new(ee.position(i)[0], ee.position(i)[1], ee.position(i)[2]);
    let miss = (at(0) - task[0])
        .norm()
        .max((at(ee.len() - 1) - task[1]).norm());
    let why = if !r.report.converged {
        Some(format!("not converged: {:?}", r.report.termination))
    } else if !r.assessment.verdict.valid {
        Some(format!("invalid: {}", r.assessment.verdict.why.join("; ")))
    } else if miss > 1e-3 {
        Some(format!("start or goal missed by {miss:.2e} m"))
    } else {
        None
    };
    Ok(TaskOutcome {
        valid: why.is_none(),
        why,
        seconds,
        iterations: r.report.iterations,
        attempts: r.attempts,
        endpoints: r.endpoints,
    })
}

/// The valid fraction and the median and 90th-percentile times (s) of `outcomes`.
pub fn summary(outcomes: &[TaskOutcome]) -> (f64, f64, f64) {
    let valid = outcomes.iter().filter(|o| o.valid).count() as f64 / outcomes.len().max(1) as f64;
    let mut t: Vec<f64> = outcomes.iter().map(|o| o.seconds).collect();
    t.sort_by(f64::total_cmp);
    let at = |q: f64| {
        t.get(((q * t.len() as f64).ceil() as usize).saturating_sub(1))
            .copied()
            .unwrap_or(f64::NAN)
    };
    (valid, at(0.5), at(0.9))
}
