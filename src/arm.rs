//! Whole-arm reproduction: a task-space prior (over the end effector's `x, y, z`)
//! reproduced with every joint of a robot arm (the JACO2 by default) in a scene, by MAP
//! inference over joint states `[q; q̇]`. [`ArmProblem`] says where the arm starts and
//! ends and what else holds; [`ArmSetup`] assembles the factor graph and the initial guess
//! once; [`ArmSetup::solve`] runs a solver and returns the joint-space trajectory, the
//! end-effector path, the solve report and the cost by factor kind ([`ArmReproduction`]).
//! [`reproduce_arm`] does both in one call.
//!
//! ```no_run
//! use std::sync::Arc;
//! use clamp::arm::{reproduce_arm, ArmProblem};
//! use clamp::api::registry::PluginSpec;
//! use clamp::jaco2::{Endpoint, JACO2_HOME};
//!
//! let prior = clamp::api::io::read_prior("prior.json".as_ref())?;
//! let scene = Arc::new(clamp::api::io::read_scene("room.toml".as_ref())?);
//! let goal = Endpoint::Position(clamp::api::nalgebra::Vector3::new(0.3, 0.3, 0.4));
//! let problem = ArmProblem::new(Endpoint::Configuration(JACO2_HOME.to_vec()), goal);
//! let solver = clamp::registry()?.solver(&PluginSpec::named("gauss-newton", "solver"))?;
//! let out = reproduce_arm(&prior, scene, problem, solver.as_ref())?;
//! println!("{} states, converged: {}", out.joints.len(), out.report.converged);
//! # Ok::<(), clamp::api::Error>(())
//! ```

use std::sync::Arc;

use nalgebra::{DMatrix, Vector3};
use serde::{Deserialize, Serialize};

use crate::api::certificate::{Assessment, Limits};
use crate::api::{
    Error, EventContext, FactorGraph, GaussMarkovPrior, InputKind, Likelihood, Location, MapSolver,
    Result, Scene, SolveReport, TaskMap, Trajectory,
};
use crate::jaco2::{
    mean_path_ik, straight_joint_path, ArmBody, Endpoint, Ik, IkOptions, IkTarget, JACO2_HOME,
};
use crate::reproduction::{finish, Checks};
use crate::solvers::events::{GoalEvent, StartEvent, Target};
use crate::solvers::problem::{assemble_arm, ArmParams, Joints};

/// The initial guess of a whole-arm solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum InitialGuess {
    /// Inverse kinematics of the prior's mean end-effector path, bent through the start
    /// and goal ([`mean_path_ik`]). The default.
    #[default]
    Ik,
    /// The straight line in joint space from the start to the goal configuration
    /// ([`straight_joint_path`]); an end-effector endpoint is first solved by IK.
    Straight,
}

impl InitialGuess {
    /// Parse `ik` or `straight`; `origin` names the flag or field in the error.
    pub fn parse(text: &str, origin: &str) -> Result<Self> {
        match text {
            "ik" => Ok(InitialGuess::Ik),
            "straight" => Ok(InitialGuess::Straight),
            other => Err(Error::input(
                origin,
                Location::Whole,
                InputKind::InvalidValue,
                format!("found `{other}`, expected `ik` or `straight`"),
            )),
        }
    }
}

/// What a whole-arm reproduction should do, besides following the prior.
pub struct ArmProblem {
    /// The arm (chain and collision spheres). Default: the JACO2 ([`ArmBody::jaco2`]).
    pub body: ArmBody,
    /// Where the motion starts: a configuration (held by the `start` event) or an
    /// end-effector position.
    pub start: Endpoint,
    /// Where it ends: an end-effector position or a configuration (the `goal` event).
    pub goal: Endpoint,
    /// Names the start in errors (a flag such as `--start-q`, or a field). Default
    /// `start`.
    pub start_origin: String,
    /// Names the goal in errors. Default `goal`.
    pub goal_origin: String,
    /// Other events, e.g. `collision-hinge` (which then covers every body sphere).
    pub events: Vec<Box<dyn Likelihood>>,
    /// Settings of the joint-space problem ([`ArmParams`]; its defaults).
    pub params: ArmParams,
    /// The initial guess. Default [`InitialGuess::Ik`].
    pub initial: InitialGuess,
    /// Seed of the inverse kinematics when the start is an end-effector position.
    /// Default [`JACO2_HOME`].
    pub ik_seed: Vec<f64>,
    /// Factor on the URDF's velocity limits (finite, > 0), for the solve's velocity
    /// hinge and the verdict alike: `0.5` asks for half the rated speeds. Default `1`.
    pub velocity_scale: f64,
}

impl ArmProblem {
    /// A JACO2 problem from `start` to `goal` with every other setting at its default.
    pub fn new(start: Endpoint, goal: Endpoint) -> Self {
        ArmProblem {
            body: ArmBody::jaco2(),
            start,
            goal,
            start_origin: "start".into(),
            goal_origin: "goal".into(),
            events: Vec::new(),
            params: ArmParams::default(),
            initial: InitialGuess::default(),
            ik_seed: JACO2_HOME.to_vec(),
            velocity_scale: 1.0,
        }
    }
}

/// A solved whole-arm reproduction.
#[derive(Debug, Clone)]
pub struct ArmReproduction {
    /// The joint-space trajectory: positions `q1..qn`, velocities `dq1..dqn`.
    pub joints: Trajectory,
    /// The end-effector path through the task map: `x, y, z` and `dx, dy, dz`.
    pub end_effector: Trajectory,
    /// How the solve went.
    pub report: SolveReport,
    /// The cost `½ Σ ‖W h(x)‖²` of the solution by factor kind, in graph order.
    pub cost_by_kind: Vec<(String, f64)>,
    /// The checks the no-tunnelling refinement added.
    pub refine: crate::solvers::refine::RefineReport,
    /// Certificate and verdict: every sphere's certified clearance, the joints against
    /// their limits, the events' residuals.
    pub assessment: Assessment,
}

impl ArmReproduction {
    /// The total cost of the solution.
    pub fn total_cost(&self) -> f64 {
        self.cost_by_kind.iter().map(|(_, c)| c).sum()
    }
}

/// A whole-arm problem assembled once: graph, initial guess, body and scene. Solve it as
/// often as wanted (e.g. to time solvers).
pub struct ArmSetup {
    graph: FactorGraph,
    initial: DMatrix<f64>,
    body: Arc<ArmBody>,
    scene: Arc<Scene>,
    events: Vec<Box<dyn Likelihood>>,
    joints: Joints,
    times: Vec<f64>,
}

/// Refuse a velocity-limit factor that is not finite and > 0; errors name `origin`.
pub fn check_velocity_scale(scale: f64, origin: &str) -> Result<()> {
    if scale.is_finite() && scale > 0.0 {
        Ok(())
    } else {
        Err(Error::input(
            origin,
            Location::Whole,
            InputKind::InvalidValue,
            format!("found {scale}, expected a finite factor > 0"),
        ))
    }
}

/// The joint table of `body`'s chain: names `q1..qn`, limits from the URDF.
pub fn joints_of(body: &ArmBody) -> Joints {
    let joints = body.robot().joints();
    Joints {
        names: (1..=joints.len()).map(|k| format!("q{k}")).collect(),
        lower: joints.iter().map(|j| j.lower).collect(),
        upper: joints.iter().map(|j| j.upper).collect(),
        velocity: joints.iter().map(|j| j.velocity).collect(),
    }
}

/// Refuse a configuration of the wrong length, not finite, or outside the joint limits.
fn check_configuration(q: &[f64], joints: &Joints, origin: &str) -> Result<()> {
    let n = joints.names.len();
    if q.len() != n {
        return Err(Error::input(
            origin,
            Location::Whole,
            InputKind::DimensionMismatch,
            format!("{} values, expected {n} joint positions (rad)", q.len()),
        ));
    }
    for (k, &v) in q.iter().enumerate() {
        let (lo, hi) = (joints.lower[k], joints.upper[k]);
        if !v.is_finite() || v < lo || v > hi {
            return Err(Error::input(
                origin,
                Location::Field(joints.names[k].clone()),
                InputKind::InvalidValue,
                format!("found {v}, expected a finite angle within {lo} ..= {hi} rad"),
            ));
        }
    }
    Ok(())
}

fn check_position(p: &Vector3<f64>, origin: &str) -> Result<()> {
    if let Some(k) = p.iter().position(|v| !v.is_finite()) {
        return Err(Error::input(
            origin,
            Location::Field(format!("[{k}]")),
            InputKind::NonFinite,
            format!("found {}, expected a finite position (m)", p[k]),
        ));
    }
    Ok(())
}

/// The typed target of `end`: a configuration is in the state's coordinates, an
/// end-effector position in task space.
fn target(end: &Endpoint) -> Target {
    match end {
        Endpoint::Configuration(q) => Target::State(q.clone()),
        Endpoint::Position(p) => Target::Task(p.iter().copied().collect()),
    }
}

/// The configuration of `end`: itself, or the IK of its position from `seed`.
fn configuration(ik: &mut Ik<'_>, end: &Endpoint, seed: &[f64], origin: &str) -> Result<Vec<f64>> {
    match end {
        Endpoint::Configuration(q) => Ok(q.clone()),
        Endpoint::Position(p) => ik
            .solve(&IkTarget::Position(*p), seed)
            .map(|s| s.q)
            .map_err(|e| e.with_origin(origin)),
    }
}

impl ArmSetup {
    /// Check `problem`, build its events, assemble the whole-arm graph of `prior` in
    /// `scene` and compute the initial guess. Bad input (a configuration outside the
    /// limits or in collision, an end-effector position inside an obstacle or out of
    /// reach, a prior not over `x, y, z`) is an `Err` naming the origin.
    pub fn new(prior: &GaussMarkovPrior, scene: Arc<Scene>, problem: ArmProblem) -> Result<Self> {
        let ArmProblem {
            body,
            start,
            goal,
            start_origin,
            goal_origin,
            events: extra,
            params,
            initial,
            ik_seed,
            velocity_scale,
        } = problem;
        check_velocity_scale(velocity_scale, "velocity_scale")?;
        let mut joints = joints_of(&body);
        joints
            .velocity
            .iter_mut()
            .for_each(|v| *v *= velocity_scale);
        for (end, origin) in [(&start, &start_origin), (&goal, &goal_origin)] {
            match end {
                Endpoint::Configuration(q) => check_configuration(q, &joints, origin)?,
                Endpoint::Position(p) => check_position(p, origin)?,
            }
        }
        check_configuration(&ik_seed, &joints, "ik_seed")?;
        let mut events: Vec<Box<dyn Likelihood>> = vec![
            Box::new(StartEvent::at(&target(&start), &start_origin, "")?),
            Box::new(GoalEvent::at(&target(&goal), &goal_origin, "")?),
        ];
        events.extend(extra);
        let body = Arc::new(body);
        let graph = assemble_arm(
            prior,
            scene.clone(),
            body.clone(),
            &joints,
            &events,
            &params,
        )?;
        let robot = body.robot();
        let initial = match initial {
            InitialGuess::Ik => mean_path_ik(
                robot,
                prior,
                Some(&start),
                Some(&goal),
                &ik_seed,
                IkOptions::default(),
            )?,
            InitialGuess::Straight => {
                let mut ik = Ik::new(robot, IkOptions::default())?;
                let q0 = configuration(&mut ik, &start, &ik_seed, &start_origin)?;
                let qn = configuration(&mut ik, &goal, &q0, &goal_origin)?;
                straight_joint_path(robot, &q0, &qn, prior.times())?
            }
        };
        Ok(ArmSetup {
            graph,
            initial,
            body,
            scene,
            events,
            joints,
            times: prior.times().to_vec(),
        })
    }

    /// The assembled factor graph.
    pub fn graph(&self) -> &FactorGraph {
        &self.graph
    }

    /// The initial guess (`2n × (N+1)`).
    pub fn initial(&self) -> &DMatrix<f64> {
        &self.initial
    }

    /// The arm.
    pub fn body(&self) -> &ArmBody {
        &self.body
    }

    /// The scene.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The initial guess as a joint-space trajectory.
    pub fn initial_trajectory(&self) -> Result<Trajectory> {
        self.trajectory(self.initial.clone())
    }

    fn trajectory(&self, states: DMatrix<f64>) -> Result<Trajectory> {
        Trajectory::new(self.joints.names.clone(), self.times.clone(), states)
            .map_err(|e| Error::Numerical(format!("the solution is not a valid trajectory: {e}")))
    }

    /// The joints' position and velocity limits, as the verdict checks them.
    pub fn limits(&self) -> Limits {
        Limits {
            lower: self.joints.lower.clone(),
            upper: self.joints.upper.clone(),
            velocity: self.joints.velocity.clone(),
        }
    }

    /// Solve with `solver` from the initial guess, refine and assess with the default
    /// [`Checks`].
    pub fn solve(&mut self, solver: &dyn MapSolver) -> Result<ArmReproduction> {
        self.solve_checked(solver, &Checks::default())
    }

    /// Solve with `solver` from the initial guess, add checks where a sphere tunnels
    /// between the checked points and solve again, and assess the result: every sphere
    /// certified along the joint-space curve, the joints against their limits.
    /// The checks it adds are taken out of the graph again afterwards.
    pub fn solve_checked(
        &mut self,
        solver: &dyn MapSolver,
        checks: &Checks,
    ) -> Result<ArmReproduction> {
        let solution = solver.solve(&self.graph, &self.initial)?;
        let ctx = EventContext {
            times: &self.times,
            names: &self.joints.names,
            state_dim: 2 * self.joints.names.len(),
            sdf: self.scene.clone(),
            body: self.body.clone(),
        };
        let limits = self.limits();
        let done = finish(
            &mut self.graph,
            solution,
            solver,
            &self.scene,
            &ctx,
            &self.events,
            Some(&limits),
            checks,
        )?;
        let cost = done.cost_by_kind;
        let end_effector =
            end_effector_path(self.body.robot(), &done.solution.states, &self.times)?;
        Ok(ArmReproduction {
            joints: self.trajectory(done.solution.states)?,
            end_effector,
            report: done.solution.report,
            cost_by_kind: cost,
            refine: done.refine,
            assessment: done.assessment,
        })
    }
}

/// Reproduce `prior` with the arm of `problem` in `scene` by `solver`: [`ArmSetup::new`]
/// then [`ArmSetup::solve`].
pub fn reproduce_arm(
    prior: &GaussMarkovPrior,
    scene: Arc<Scene>,
    problem: ArmProblem,
    solver: &dyn MapSolver,
) -> Result<ArmReproduction> {
    ArmSetup::new(prior, scene, problem)?.solve(solver)
}

/// The task-space path `[m(x_i)]` of joint states `x` (`2n × (N+1)`) through `map`.
pub fn end_effector_path(map: &dyn TaskMap, x: &DMatrix<f64>, times: &[f64]) -> Result<Trajectory> {
    let m = map.task_position_dim();
    let mut y = DMatrix::zeros(2 * m, x.ncols());
    for i in 0..x.ncols() {
        map.map(x.column(i).as_slice(), y.column_mut(i).as_mut_slice(), None);
    }
    Trajectory::new(map.task_names(), times.to_vec(), y)
        .map_err(|e| Error::Numerical(format!("the end-effector path is not finite: {e}")))
}
