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

use std::f64::consts::PI;
use std::sync::Arc;

use nalgebra::{DMatrix, Vector3};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use serde::{Deserialize, Serialize};

use crate::api::certificate::{Assessment, Limits};
use crate::api::{
    Error, EventContext, FactorGraph, GaussMarkovPrior, InputKind, Likelihood, Location, MapSolver,
    Result, Scene, SolveReport, TaskMap, Trajectory, WeightContext,
};
use crate::jaco2::{
    mean_path_ik, straight_joint_path, ArmBody, Endpoint, Ik, IkOptions, IkTarget, JACO2_HOME,
};
use crate::reproduction::{finish, Checks};
use crate::solvers::events::{GoalEvent, StartEvent, Target};
use crate::solvers::problem::{assemble_arm, ArmParams, Joints};

/// The initial guess of a whole-arm solve. Both run between the same start and goal
/// configurations: an end-effector endpoint's is chosen among IK solutions as the one
/// clear of the scene that is quickest to reach at the joints' velocity limits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum InitialGuess {
    /// Inverse kinematics of the prior's mean end-effector path, bent through the start
    /// and goal ([`mean_path_ik`]).
    Ik,
    /// The straight line in joint space from the start to the goal configuration
    /// ([`straight_joint_path`]). The default.
    #[default]
    Straight,
}

impl InitialGuess {
    /// The other guess (the one a failed solve retries from).
    pub fn other(self) -> Self {
        match self {
            InitialGuess::Ik => InitialGuess::Straight,
            InitialGuess::Straight => InitialGuess::Ik,
        }
    }

    /// The guess's name, as [`InitialGuess::parse`] reads it.
    pub fn name(self) -> &'static str {
        match self {
            InitialGuess::Ik => "ik",
            InitialGuess::Straight => "straight",
        }
    }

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
    /// The initial guess. Default [`InitialGuess::Straight`].
    pub initial: InitialGuess,
    /// When the solution from `initial` is not valid (its verdict), solve again from the
    /// other guess ([`InitialGuess::other`]), then from straight lines between the
    /// alternative start and goal configurations ([`ALTERNATIVE_ENDPOINTS`]), until one
    /// is valid; keep the valid one, or of invalid ones the cheapest. Default `true`.
    pub retry: bool,
    /// Seed of the inverse kinematics when the start is an end-effector position.
    /// Default [`JACO2_HOME`].
    pub ik_seed: Vec<f64>,
    /// Factor on the URDF's velocity limits (finite, > 0), for the solve's velocity
    /// hinge and the verdict alike: `0.5` asks for half the rated speeds. Default `1`.
    pub velocity_scale: f64,
    /// Standard deviation of the start and goal events (m for an end-effector position,
    /// rad for a configuration; finite, > 0). Default [`ENDPOINT_SIGMA`].
    pub endpoint_sigma: f64,
}

/// The default standard deviation of a whole-arm reproduction's start and goal events.
pub const ENDPOINT_SIGMA: f64 = 1e-4;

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
            retry: true,
            ik_seed: JACO2_HOME.to_vec(),
            velocity_scale: 1.0,
            endpoint_sigma: ENDPOINT_SIGMA,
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
    /// The initial guess this solution was solved from.
    pub initial: InitialGuess,
    /// How many solves it took: 1, or more when the first was invalid and retried
    /// ([`ArmProblem::retry`]); the report's `seconds` are those of all of them.
    pub attempts: usize,
    /// Which start and goal configurations it was solved between: 0 the quickest pair,
    /// `k` the `k`-th alternative ([`ALTERNATIVE_ENDPOINTS`]).
    pub endpoints: usize,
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
    guess: InitialGuess,
    /// The other guess's inputs, when a failed solve retries.
    retry: Option<GuessInputs>,
    body: Arc<ArmBody>,
    scene: Arc<Scene>,
    events: Vec<Box<dyn Likelihood>>,
    joints: Joints,
    times: Vec<f64>,
}

/// What an initial guess is computed from.
struct GuessInputs {
    prior: GaussMarkovPrior,
    start: Vec<f64>,
    goal: Vec<f64>,
    ik_seed: Vec<f64>,
    /// The other start and goal configuration pairs, quickest first (straight guesses
    /// between them are solved from when both guesses of the first pair fail).
    alternatives: Vec<(Vec<f64>, Vec<f64>)>,
}

impl GuessInputs {
    /// The `guess` of `robot` between the start and goal configurations.
    fn guess(&self, robot: &crate::jaco2::Robot, guess: InitialGuess) -> Result<DMatrix<f64>> {
        match guess {
            InitialGuess::Ik => mean_path_ik(
                robot,
                &self.prior,
                Some(&Endpoint::Configuration(self.start.clone())),
                Some(&Endpoint::Configuration(self.goal.clone())),
                &self.ik_seed,
                IkOptions::default(),
            ),
            InitialGuess::Straight => {
                straight_joint_path(robot, &self.start, &self.goal, self.prior.times())
            }
        }
    }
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

/// How many random seeds [`endpoint_configurations`] tries for each end, beside the
/// given seed.
const ENDPOINT_SEEDS: usize = 16;

/// Whether every sphere of `body` at `q` clears `scene` and every joint keeps `margin`
/// from its limits.
fn is_clear(body: &ArmBody, scene: &Scene, joints: &Joints, q: &[f64], margin: f64) -> bool {
    let within = q
        .iter()
        .enumerate()
        .all(|(k, &v)| v >= joints.lower[k] + margin && v <= joints.upper[k] - margin);
    if !within {
        return false;
    }
    crate::weights::clearance(q, &WeightContext { sdf: scene, body }) > 0.0
}

/// The least time (s) joints at their velocity limits take from `a` to `b`.
fn travel_time(a: &[f64], b: &[f64], joints: &Joints) -> f64 {
    a.iter()
        .zip(b)
        .zip(&joints.velocity)
        .map(|((x, y), v)| (y - x).abs() / v)
        .fold(0.0, f64::max)
}

/// `q` with every unlimited rotating joint moved by whole turns to lie within half a
/// turn of `near` (the same pose, the shorter way round).
fn unwrap_towards(q: &mut [f64], near: &[f64], body: &ArmBody) {
    for (k, joint) in body.robot().joints().iter().enumerate() {
        if !joint.is_limited() && joint.kind.rotates() {
            let tau = 2.0 * PI;
            q[k] -= ((q[k] - near[k]) / tau).round() * tau;
        }
    }
}

/// IK solutions of `end` from `seed` and from [`ENDPOINT_SEEDS`] random configurations
/// within the limits (a fixed random seed: the choice is reproducible); a configuration
/// endpoint is its only candidate. The first is the solution from `seed` (an error when
/// that one fails).
fn candidates(
    ik: &mut Ik<'_>,
    joints: &Joints,
    end: &Endpoint,
    seed: &[f64],
    origin: &str,
) -> Result<Vec<Vec<f64>>> {
    let first = configuration(ik, end, seed, origin)?;
    if matches!(end, Endpoint::Configuration(_)) {
        return Ok(vec![first]);
    }
    let mut rng = StdRng::seed_from_u64(0);
    let mut out = vec![first];
    for _ in 0..ENDPOINT_SEEDS {
        let random: Vec<f64> = (0..seed.len())
            .map(|k| {
                let (lo, hi) = (joints.lower[k], joints.upper[k]);
                if lo.is_finite() && hi.is_finite() {
                    rng.random_range(lo..=hi)
                } else {
                    seed[k] + rng.random_range(-PI..PI)
                }
            })
            .collect();
        if let Ok(q) = configuration(ik, end, &random, origin) {
            out.push(q);
        }
    }
    Ok(out)
}

/// How many start and goal configuration pairs besides the quickest a whole-arm
/// reproduction keeps to solve from when the quickest one's solutions are invalid.
pub const ALTERNATIVE_ENDPOINTS: usize = 2;

/// The start and goal configurations of a whole-arm reproduction: each endpoint's IK
/// candidates ([`candidates`]), the pairs whose arm clears `scene` at both ends (within
/// the limits less `margin`), quickest first at the joints' velocity limits
/// ([`travel_time`], unlimited joints the shorter way round), distinct, at most
/// `1 + ALTERNATIVE_ENDPOINTS`; with no clear pair, the solutions from the seeds
/// (`ik_seed` for the start, the start for the goal).
#[allow(clippy::too_many_arguments)]
fn endpoint_configurations(
    ik: &mut Ik<'_>,
    body: &ArmBody,
    scene: &Scene,
    joints: &Joints,
    margin: f64,
    (start, start_origin): (&Endpoint, &str),
    (goal, goal_origin): (&Endpoint, &str),
    ik_seed: &[f64],
) -> Result<Vec<(Vec<f64>, Vec<f64>)>> {
    let starts = candidates(ik, joints, start, ik_seed, start_origin)?;
    let mut goals = candidates(ik, joints, goal, &starts[0], goal_origin)?;
    let fallback = (starts[0].clone(), goals[0].clone());
    let starts: Vec<Vec<f64>> = starts
        .into_iter()
        .filter(|q| is_clear(body, scene, joints, q, margin))
        .collect();
    goals.retain(|q| is_clear(body, scene, joints, q, margin));
    let mut pairs: Vec<(f64, Vec<f64>, Vec<f64>)> = Vec::new();
    for a in &starts {
        for g in &goals {
            let mut b = g.clone();
            unwrap_towards(&mut b, a, body);
            pairs.push((travel_time(a, &b, joints), a.clone(), b));
        }
    }
    pairs.sort_by(|x, y| x.0.total_cmp(&y.0));
    let same = |x: &[f64], y: &[f64]| x.iter().zip(y).all(|(u, v)| (u - v).abs() <= 1e-6);
    let mut kept: Vec<(Vec<f64>, Vec<f64>)> = Vec::new();
    for (_, a, b) in pairs {
        if kept.len() > ALTERNATIVE_ENDPOINTS {
            break;
        }
        if !kept.iter().any(|(x, y)| same(x, &a) && same(y, &b)) {
            kept.push((a, b));
        }
    }
    if kept.is_empty() {
        kept.push(fallback);
    }
    Ok(kept)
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
            retry,
            ik_seed,
            velocity_scale,
            endpoint_sigma,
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
            Box::new(StartEvent::new(
                &target(&start),
                None,
                endpoint_sigma,
                &start_origin,
                "",
            )?),
            Box::new(GoalEvent::new(
                &target(&goal),
                false,
                endpoint_sigma,
                &goal_origin,
                "",
            )?),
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
        let mut ik = Ik::new(robot, IkOptions::default())?;
        let mut pairs = endpoint_configurations(
            &mut ik,
            &body,
            &scene,
            &joints,
            params.limit_epsilon,
            (&start, &start_origin),
            (&goal, &goal_origin),
            &ik_seed,
        )?
        .into_iter();
        let (q0, qn) = pairs.next().expect("at least one pair");
        let inputs = GuessInputs {
            prior: prior.clone(),
            start: q0,
            goal: qn,
            ik_seed,
            alternatives: pairs.collect(),
        };
        let first = inputs.guess(robot, initial)?;
        Ok(ArmSetup {
            graph,
            initial: first,
            guess: initial,
            retry: retry.then_some(inputs),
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
        let initial = self.initial.clone();
        let first = self.solve_from(solver, checks, &initial, self.guess)?;
        if first.assessment.verdict.valid {
            return Ok(first);
        }
        // Taken out while the retries borrow it, and put back for the next solve.
        let Some(inputs) = self.retry.take() else {
            return Ok(first);
        };
        let retried = self.retried(solver, checks, &inputs, first);
        self.retry = Some(inputs);
        retried
    }

    /// After the invalid `first`: the other guess between the same configurations, then
    /// straight lines between the alternative ones, until one is valid; the valid
    /// solution, or of invalid ones the cheapest, with the seconds and attempts of all.
    fn retried(
        &mut self,
        solver: &dyn MapSolver,
        checks: &Checks,
        inputs: &GuessInputs,
        first: ArmReproduction,
    ) -> Result<ArmReproduction> {
        let body = self.body.clone();
        let other = self.guess.other();
        let tries = std::iter::once((other, 0, None)).chain(
            inputs
                .alternatives
                .iter()
                .enumerate()
                .map(|(k, pair)| (InitialGuess::Straight, k + 1, Some(pair))),
        );
        let mut kept = first;
        let (mut seconds, mut attempts) = (kept.report.seconds, 1);
        for (guess, endpoints, pair) in tries {
            if kept.assessment.verdict.valid {
                break;
            }
            let x = match pair {
                None => inputs.guess(body.robot(), guess)?,
                Some((a, b)) => straight_joint_path(body.robot(), a, b, inputs.prior.times())?,
            };
            let mut next = self.solve_from(solver, checks, &x, guess)?;
            next.endpoints = endpoints;
            seconds += next.report.seconds;
            attempts += 1;
            if next.assessment.verdict.valid || next.total_cost() < kept.total_cost() {
                kept = next;
            }
        }
        kept.report.seconds = seconds;
        kept.attempts = attempts;
        Ok(kept)
    }

    /// One solve from `initial` (the `guess`), refined and assessed.
    fn solve_from(
        &mut self,
        solver: &dyn MapSolver,
        checks: &Checks,
        initial: &DMatrix<f64>,
        guess: InitialGuess,
    ) -> Result<ArmReproduction> {
        let solution = solver.solve(&self.graph, initial)?;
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
            initial: guess,
            attempts: 1,
            endpoints: 0,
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

#[cfg(test)]
mod tests {
    use super::*;

    fn joints(velocity: Vec<f64>) -> Joints {
        let n = velocity.len();
        Joints {
            names: (1..=n).map(|k| format!("q{k}")).collect(),
            lower: vec![f64::NEG_INFINITY; n],
            upper: vec![f64::INFINITY; n],
            velocity,
        }
    }

    #[test]
    fn travel_time_is_the_slowest_joints() {
        let j = joints(vec![1.0, 0.5, f64::INFINITY]);
        let t = travel_time(&[0.0, 0.0, 0.0], &[0.4, -0.3, 9.0], &j);
        assert!((t - 0.6).abs() < 1e-15);
    }

    #[test]
    fn continuous_joints_unwrap_the_shorter_way_and_limited_ones_stay() {
        // The JACO2: joints 1, 3, 5, 7 continuous, 2, 4, 6 limited.
        let body = ArmBody::jaco2();
        let near = JACO2_HOME.to_vec();
        let mut q = near.clone();
        q[0] += 2.0 * PI + 0.1;
        q[2] -= 4.0 * PI + 0.2;
        q[1] += 0.3;
        unwrap_towards(&mut q, &near, &body);
        assert!((q[0] - near[0] - 0.1).abs() < 1e-12);
        assert!((q[2] - near[2] + 0.2).abs() < 1e-12);
        assert!((q[1] - near[1] - 0.3).abs() < 1e-15);
    }
}
