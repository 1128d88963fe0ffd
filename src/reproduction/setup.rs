//! [`Setup`]: one reproduction of a prior in a scene by any body, set up once (events
//! built and checked, the graph assembled, an arm's initial guess computed) and solved
//! as often as wanted into a [`Reproduction`]: the trajectory in the body's state space,
//! the end-effector path of an arm, the solve report, the refinement, the certificate
//! and verdict, the cost, and the certified clearance to every obstacle.

use std::sync::Arc;

use crate::api::nalgebra::Vector3;
use crate::api::{
    Body, Error, FactorGraph, GaussMarkovPrior, InputKind, Likelihood, Location, MapSolver,
    PointBody, Result, Scene, Trajectory,
};
use crate::arm::{ArmProblem, ArmSetup, InitialGuess};
use crate::body::{ReproductionBody, RobotBody};
use crate::jaco2::home_configuration;
use crate::solvers::events::{GoalEvent, StartEvent, Target};
use crate::solvers::problem::assemble;
use crate::solvers::problem::coarse::{Coarsening, StagedReport};
use crate::solvers::problem::ArmParams;
use crate::solvers::refine::RefineReport;

use super::end::{End, EndValue};
use super::{obstacle_clearances, solve_task_in, Checks, ObstacleClearance};

/// The whole-arm settings of a reproduction (a body in task space ignores them).
#[derive(Debug, Clone)]
pub struct ArmOptions {
    /// The joint-space problem's settings ([`ArmParams`]; its defaults).
    pub params: ArmParams,
    /// The initial guess (default: the straight joint line).
    pub initial: InitialGuess,
    /// Solve an invalid solution again from the other guess, then between other start
    /// and goal configurations ([`ArmProblem::retry`]; default `true`).
    pub retry: bool,
    /// The IK seed; default the robot's home configuration.
    pub ik_seed: Option<Vec<f64>>,
}

impl Default for ArmOptions {
    fn default() -> Self {
        ArmOptions {
            params: ArmParams::default(),
            initial: InitialGuess::default(),
            retry: true,
            ik_seed: None,
        }
    }
}

/// What a reproduction must do besides following the prior.
pub struct Request {
    /// Where it starts (an arm needs one).
    pub start: Option<End>,
    /// Where it ends (an arm needs one).
    pub goal: Option<End>,
    /// Every other event (via-points, the collision hinge, ...).
    pub events: Vec<Box<dyn Likelihood>>,
    /// A coarser grid first, in task space (an arm is solved directly).
    pub coarse: Coarsening,
    /// The whole-arm settings.
    pub arm: ArmOptions,
}

impl Request {
    /// From `start` to `goal` with no other event and every setting at its default.
    pub fn new(start: Option<End>, goal: Option<End>) -> Request {
        Request {
            start,
            goal,
            events: Vec::new(),
            coarse: Coarsening::default(),
            arm: ArmOptions::default(),
        }
    }
}

/// A solved, refined and assessed reproduction, the same for every body.
#[derive(Debug, Clone)]
pub struct Reproduction {
    /// The trajectory in the body's state space (joint space for an arm).
    pub trajectory: Trajectory,
    /// An arm's end-effector path `x, y, z, dx, dy, dz`; `None` in task space.
    pub end_effector: Option<Trajectory>,
    /// The solve report, with the coarse stage that started it.
    pub report: StagedReport,
    /// What the no-tunnelling refinement added.
    pub refine: RefineReport,
    /// Certificate and verdict.
    pub assessment: crate::api::certificate::Assessment,
    /// The cost of the solution by factor kind.
    pub cost_by_kind: Vec<(String, f64)>,
    /// The certified clearance to each obstacle, in scene order.
    pub clearances: Vec<ObstacleClearance>,
    /// An arm's initial guess this solution was solved from (`None` in task space).
    pub initial: Option<InitialGuess>,
    /// How many solves it took (an arm retries an invalid solution from its other
    /// initial guess, then between other start and goal configurations; else 1).
    pub attempts: usize,
    /// An arm's start and goal configurations: 0 the quickest pair, `k` the `k`-th
    /// alternative (`None` in task space; [`crate::arm::ArmReproduction::endpoints`]).
    pub endpoints: Option<usize>,
}

impl Reproduction {
    /// The total cost.
    pub fn total_cost(&self) -> f64 {
        self.cost_by_kind.iter().map(|(_, c)| c).sum()
    }

    /// The task-space path: an arm's end-effector path, else the trajectory.
    pub fn path(&self) -> &Trajectory {
        self.end_effector.as_ref().unwrap_or(&self.trajectory)
    }
}

/// A body's problem in task space: its graph on the prior, its events, the coarsening.
struct TaskProblem {
    graph: FactorGraph,
    prior: GaussMarkovPrior,
    events: Vec<Box<dyn Likelihood>>,
    coarse: Coarsening,
}

enum Problem {
    Task(Box<TaskProblem>),
    Arm(Box<ArmSetup>),
}

/// A reproduction set up for one body: solve it with [`Setup::solve`].
pub struct Setup {
    problem: Problem,
    scene: Arc<Scene>,
    body: Arc<dyn Body>,
    start: Option<End>,
    goal: Option<End>,
}

impl Setup {
    /// Check `request` against `body`, build its events and assemble the problem of
    /// `prior` in `scene`: every check of the events against the prior, the scene and
    /// the body happens here, and an arm's initial guess is computed. Bad input (an end
    /// of the wrong dimension or inside an obstacle, a configuration outside the limits,
    /// a goal out of reach) is an `Err` naming where the end was given.
    pub fn new(
        prior: &GaussMarkovPrior,
        scene: Arc<Scene>,
        body: &ReproductionBody,
        request: Request,
    ) -> Result<Setup> {
        let (start, goal) = (request.start.clone(), request.goal.clone());
        let (problem, body) = match body {
            ReproductionBody::Task(b) => (task(prior, &scene, b.clone(), request)?, b.clone()),
            ReproductionBody::Robot(r) => {
                let setup = arm(prior, &scene, r, request)?;
                let body: Arc<dyn Body> = Arc::new(setup.body().clone());
                (Problem::Arm(Box::new(setup)), body)
            }
        };
        Ok(Setup {
            problem,
            scene,
            body,
            start,
            goal,
        })
    }

    /// The body as the solvers see it.
    pub fn body(&self) -> &dyn Body {
        self.body.as_ref()
    }

    /// Solve with `solver`, refine where the continuous path tunnels between checks, and
    /// assess the result with `checks` (the refinement's checks are taken out of the
    /// problem again, so it can be solved again, e.g. to time it).
    pub fn solve(&mut self, solver: &dyn MapSolver, checks: &Checks) -> Result<Reproduction> {
        let scene = self.scene.clone();
        let mut arm_initial = None;
        let mut attempts = 1;
        let mut endpoints = None;
        let (trajectory, end_effector, report, refine, assessment, cost_by_kind) =
            match &mut self.problem {
                Problem::Task(task) => {
                    let TaskProblem {
                        graph,
                        prior,
                        events,
                        coarse,
                    } = task.as_mut();
                    let done = solve_task_in(
                        graph,
                        prior,
                        scene.clone(),
                        self.body.clone(),
                        events,
                        solver,
                        *coarse,
                        checks,
                    )?;
                    let report = done.report();
                    let t = Trajectory::new(
                        prior.names().to_vec(),
                        prior.times().to_vec(),
                        done.solution.states,
                    )
                    .map_err(|e| {
                        Error::Numerical(format!("the solution is not a valid trajectory: {e}"))
                    })?;
                    (
                        t,
                        None,
                        report,
                        done.refine,
                        done.assessment,
                        done.cost_by_kind,
                    )
                }
                Problem::Arm(setup) => {
                    let r = setup.solve_checked(solver, checks)?;
                    arm_initial = Some(r.initial);
                    attempts = r.attempts;
                    endpoints = Some(r.endpoints);
                    let report = StagedReport {
                        solve: r.report,
                        coarse: None,
                    };
                    let ee = Some(r.end_effector);
                    (r.joints, ee, report, r.refine, r.assessment, r.cost_by_kind)
                }
            };
        let clearances = obstacle_clearances(
            &scene,
            self.body.as_ref(),
            trajectory.states(),
            trajectory.times(),
        )?;
        Ok(Reproduction {
            trajectory,
            end_effector,
            report,
            refine,
            assessment,
            cost_by_kind,
            clearances,
            initial: arm_initial,
            attempts,
            endpoints,
        })
    }

    /// The start and goal of `r` as task-space points, for path metrics: the positions
    /// given, else (a configuration, or none given) the ends of its path.
    pub fn task_ends(&self, r: &Reproduction) -> (Vector3<f64>, Vector3<f64>) {
        let path = r.path();
        let at = |i: usize| PointBody::point(path.position(i));
        let a = self
            .start
            .as_ref()
            .and_then(End::point)
            .unwrap_or_else(|| at(0));
        let b = self
            .goal
            .as_ref()
            .and_then(End::point)
            .unwrap_or_else(|| at(path.len() - 1));
        (a, b)
    }
}

/// The `start` and `goal` events of a body in task space at `start` and `goal` (each
/// when given; positions only), their errors naming where each was given.
pub fn end_events(start: Option<&End>, goal: Option<&End>) -> Result<Vec<Box<dyn Likelihood>>> {
    let mut events: Vec<Box<dyn Likelihood>> = Vec::new();
    for (end, is_start) in [(start, true), (goal, false)] {
        let Some(end) = end else { continue };
        let EndValue::Position(p) = &end.value else {
            return Err(end.error(
                InputKind::InvalidValue,
                "a joint configuration needs a robot body (`--robot`, `body = \"jaco2\"` or \
                 `{ name = \"urdf\", path = ... }`)"
                    .into(),
            ));
        };
        let target = Target::State(p.clone());
        events.push(if is_start {
            Box::new(StartEvent::at(&target, &end.origin, &end.field)?)
        } else {
            Box::new(GoalEvent::at(&target, &end.origin, &end.field)?)
        });
    }
    Ok(events)
}

/// The task-space problem: start and goal events (positions only), the others, the graph.
fn task(
    prior: &GaussMarkovPrior,
    scene: &Arc<Scene>,
    body: Arc<dyn Body>,
    request: Request,
) -> Result<Problem> {
    let mut events = end_events(request.start.as_ref(), request.goal.as_ref())?;
    events.extend(request.events);
    let graph = assemble(prior, scene.clone(), body, &events)?;
    Ok(Problem::Task(Box::new(TaskProblem {
        graph,
        prior: prior.clone(),
        events,
        coarse: request.coarse,
    })))
}

/// The whole-arm problem of `robot`: both ends needed.
fn arm(
    prior: &GaussMarkovPrior,
    scene: &Arc<Scene>,
    robot: &RobotBody,
    request: Request,
) -> Result<ArmSetup> {
    let (Some(start), Some(goal)) = (&request.start, &request.goal) else {
        return Err(Error::input(
            "reproduction",
            Location::Whole,
            InputKind::MissingField,
            "whole-arm reproduction needs a start and a goal",
        ));
    };
    let mut problem = ArmProblem::new(start.endpoint()?, goal.endpoint()?);
    problem.start_origin = start.label();
    problem.goal_origin = goal.label();
    problem.ik_seed = request
        .arm
        .ik_seed
        .unwrap_or_else(|| home_configuration(robot.arm.robot()));
    problem.velocity_scale = robot.velocity_scale;
    problem.body = robot.arm.clone();
    problem.events = request.events;
    problem.params = request.arm.params;
    problem.initial = request.arm.initial;
    problem.retry = request.arm.retry;
    ArmSetup::new(prior, scene.clone(), problem)
}
