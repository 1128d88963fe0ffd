//! `reproduce`: the MAP reproduction of `clamp reproduce` — a prior in a scene, from a
//! start to a goal with other events, by a chosen solver, for the point, any body plugin
//! or a whole robot arm — through the same [`Setup`], into a [`PyReproduction`]: the
//! trajectory as arrays, the verdict and the report as dicts (the report's shape is that
//! of `clamp reproduce --report`, with `outputs` null: nothing is written).

use std::path::{Path, PathBuf};

use clamp::api::registry::{PluginKind, PluginSpec};
use clamp::api::{Error, InputKind, Location, Trajectory};
use clamp::arm::{check_velocity_scale, InitialGuess};
use clamp::body::{is_robot, ReproductionBody};
use clamp::reproduction::{
    parse_thresholds, report_value, thresholds_from_table, ArmOptions, Checks, End, ReportInfo,
    Reproduction, Request, Setup,
};
use clamp::solvers::problem::coarse::Coarsening;
use clamp::solvers::problem::ArmParams;
use clamp::solvers::refine::RefineParams;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

use crate::arrays::{finite, rows_of, to_numpy, vector};
use crate::errors::{to_py, IntoPy};
use crate::prior::prior_arg;
use crate::scene::scene_arg;
use crate::spec::{spec, toml_value};

/// A solved, certified and judged reproduction.
#[pyclass(name = "Reproduction", module = "clamp", frozen)]
pub struct PyReproduction {
    reproduction: Reproduction,
    report: serde_json::Value,
}

fn split<'py>(py: Python<'py>, t: &Trajectory, velocities: bool) -> PyResult<Bound<'py, PyAny>> {
    let d = t.position_dim();
    let rows = t
        .states()
        .rows(if velocities { d } else { 0 }, d)
        .into_owned();
    rows_of(py, &rows)
}

#[pymethods]
impl PyReproduction {
    /// The `N + 1` times (s).
    #[getter]
    fn times<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let t = &self.reproduction.trajectory;
        to_numpy(py, &[t.len()], t.times())
    }
    /// The coordinates' names (an arm's joints `q1..qn`).
    #[getter]
    fn names(&self) -> Vec<String> {
        self.reproduction.trajectory.names().to_vec()
    }
    /// Every state `[positions, velocities]`, `(N + 1, D)` (joint space for an arm).
    #[getter]
    fn states<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        rows_of(py, self.reproduction.trajectory.states())
    }
    /// The positions, `(N + 1, d)` (an arm's joint angles).
    #[getter]
    fn positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        split(py, &self.reproduction.trajectory, false)
    }
    /// The velocities, `(N + 1, d)`.
    #[getter]
    fn velocities<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        split(py, &self.reproduction.trajectory, true)
    }
    /// An arm's end-effector states `[x, y, z, dx, dy, dz]`, `(N + 1, 6)`; `None` in task space.
    #[getter]
    fn end_effector<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.reproduction
            .end_effector
            .as_ref()
            .map(|e| rows_of(py, e.states()))
            .transpose()
    }
    /// Whether the verdict is valid.
    #[getter]
    fn valid(&self) -> bool {
        self.reproduction.assessment.verdict.valid
    }
    /// Whether the solver converged.
    #[getter]
    fn converged(&self) -> bool {
        self.reproduction.report.solve.converged
    }
    /// The verdict: `{"valid": bool, "reasons": [...]}`.
    #[getter]
    fn verdict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::json::of(py, &self.reproduction.assessment.verdict)
    }
    /// The certificate: the certified clearance of the continuous path (`None` without
    /// obstacles).
    #[getter]
    fn certificate<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::json::of(py, &self.reproduction.assessment.clearance)
    }
    /// The whole report, as `clamp reproduce --report` writes it (`outputs` null).
    #[getter]
    fn report<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::json::to_py(py, &self.report)
    }
    /// The total cost of the solution.
    #[getter]
    fn cost(&self) -> f64 {
        self.reproduction.total_cost()
    }
    /// The trajectory as the CSV text `clamp reproduce -o` writes.
    fn to_csv(&self) -> String {
        clamp::api::io::format_trajectory(&self.reproduction.trajectory)
    }
    /// Write the trajectory CSV (whole or not at all).
    fn save(&self, path: PathBuf) -> PyResult<()> {
        clamp::api::io::check_readable(&self.reproduction.trajectory).py()?;
        clamp::api::io::write_trajectory(&path, &self.reproduction.trajectory).py()
    }
    fn __repr__(&self) -> String {
        format!(
            "<Reproduction: {} states, {}>",
            self.reproduction.trajectory.len(),
            self.reproduction.assessment.verdict.summary()
        )
    }
}

/// The body: `robot` (`"jaco2"` or a URDF path, with its chain ends), else `body` (a
/// body plugin word or dict), else the point of `radius`.
fn body_spec(
    robot: Option<&str>,
    body: Option<&Bound<'_, PyAny>>,
    radius: f64,
    base: Option<&str>,
    tip: Option<&str>,
    velocity_scale: f64,
) -> PyResult<PluginSpec> {
    let Some(robot) = robot else {
        if let Some(b) = body.filter(|b| !b.is_none()) {
            return spec(b, "body");
        }
        if radius < 0.0 || clamp::api::linalg::out_of_range(radius).is_some() {
            return Err(to_py(Error::input(
                "radius",
                Location::Whole,
                InputKind::InvalidValue,
                format!(
                    "found {radius:e}, expected a finite radius ≥ 0 (m) of at most {:e}",
                    clamp::api::linalg::MAX_MAGNITUDE
                ),
            )));
        }
        let mut spec = PluginSpec::named("point", "radius");
        spec.textual = false;
        spec.table
            .insert("radius".into(), toml::Value::Float(radius));
        return Ok(spec);
    };
    check_velocity_scale(velocity_scale, "velocity_scale").py()?;
    let urdf = robot != "jaco2";
    let mut spec = PluginSpec::named(if urdf { "urdf" } else { "jaco2" }, "robot");
    spec.textual = false;
    if urdf {
        spec.table
            .insert("path".into(), toml::Value::String(robot.into()));
    }
    for (k, v) in [("base", base), ("tip", tip)] {
        if let Some(v) = v {
            spec.table.insert(k.into(), toml::Value::String(v.into()));
        }
    }
    spec.table
        .insert("velocity_scale".into(), toml::Value::Float(velocity_scale));
    Ok(spec)
}

/// A start or goal: positions (`arg`) or an arm's joints (`arg_q`), checked finite.
fn end(
    position: Option<&Bound<'_, PyAny>>,
    joints: Option<&Bound<'_, PyAny>>,
    arg: &str,
) -> PyResult<Option<End>> {
    let arg_q = format!("{arg}_q");
    match (
        position.filter(|p| !p.is_none()),
        joints.filter(|q| !q.is_none()),
    ) {
        (Some(_), Some(_)) => Err(to_py(Error::input(
            arg,
            Location::Whole,
            InputKind::InvalidValue,
            format!("give `{arg}` (a position) or `{arg_q}` (joint angles), not both"),
        ))),
        (Some(p), None) => {
            let v = vector(p, arg)?;
            finite(&v, arg)?;
            Ok(Some(End::position(v, arg, "")))
        }
        (None, Some(q)) => {
            let v = vector(q, &arg_q)?;
            finite(&v, &arg_q)?;
            Ok(Some(End::configuration(v, &arg_q, "")))
        }
        (None, None) => Ok(None),
    }
}

/// The verdict's thresholds: a word `key=value,...` or a dict.
fn thresholds(verdict: Option<&Bound<'_, PyAny>>) -> PyResult<clamp::api::certificate::Thresholds> {
    let Some(v) = verdict.filter(|v| !v.is_none()) else {
        return Ok(Default::default());
    };
    if let Ok(word) = v.cast::<PyString>() {
        return parse_thresholds(&word.extract::<String>()?, "verdict").py();
    }
    match toml_value(v, "verdict")? {
        toml::Value::Table(t) => thresholds_from_table(&t, "verdict", "verdict").py(),
        _ => Err(crate::errors::input(
            "verdict",
            InputKind::WrongType,
            "expected a word key=value,... or a dict",
        )),
    }
}

/// The whole-arm settings.
fn arm_options(
    qc: Option<f64>,
    velocity_limits: bool,
    initial: Option<&str>,
) -> PyResult<ArmOptions> {
    let params = ArmParams {
        qc: qc.unwrap_or(ArmParams::default().qc),
        velocity_limits,
        ..ArmParams::default()
    };
    params.validate().map_err(|e| e.with_origin("qc")).py()?;
    let initial = initial
        .map_or(Ok(InitialGuess::default()), |w| {
            InitialGuess::parse(w, "initial")
        })
        .py()?;
    Ok(ArmOptions {
        params,
        initial,
        retry: true,
        ik_seed: None,
    })
}

/// The events: each a word or a dict; and the collision hinge by default where the
/// scene has obstacles and no event keeps the body clear (`collision=False` leaves it out).
fn events(
    list: Option<&Bound<'_, PyAny>>,
    scene: &clamp::api::Scene,
    collision: bool,
) -> PyResult<Vec<Box<dyn clamp::api::Likelihood>>> {
    let registry = clamp::registry().py()?;
    let mut out = Vec::new();
    if let Some(list) = list.filter(|l| !l.is_none()) {
        if list.cast::<PyString>().is_ok() || list.cast::<PyDict>().is_ok() {
            out.push(registry.likelihood(&spec(list, "event")?).py()?);
        } else {
            for e in list.try_iter()? {
                let s = spec(&e?, "event")?;
                registry.check(PluginKind::Likelihood, &s).py()?;
                out.push(registry.likelihood(&s).py()?);
            }
        }
    }
    let clear = out.iter().any(|e| e.clearance_checks().is_some());
    if collision && !scene.is_empty() && !clear {
        out.push(
            registry
                .likelihood(&PluginSpec::named("collision-hinge", "event"))
                .py()?,
        );
    }
    Ok(out)
}

/// Reproduce a skill (`clamp reproduce`).
#[pyfunction]
#[pyo3(signature = (prior, scene=None, start=None, goal=None, events=None, solver=None,
    robot=None, body=None, radius=0.0, start_q=None, goal_q=None, base=None, tip=None, qc=None,
    initial=None, velocity_limits=true, velocity_scale=1.0, collision=true, verdict=None,
    refine_passes=3, coarse="auto"))]
#[allow(clippy::too_many_arguments)]
pub fn reproduce(
    py: Python<'_>,
    prior: &Bound<'_, PyAny>,
    scene: Option<&Bound<'_, PyAny>>,
    start: Option<&Bound<'_, PyAny>>,
    goal: Option<&Bound<'_, PyAny>>,
    events: Option<&Bound<'_, PyAny>>,
    solver: Option<&Bound<'_, PyAny>>,
    robot: Option<&str>,
    body: Option<&Bound<'_, PyAny>>,
    radius: f64,
    start_q: Option<&Bound<'_, PyAny>>,
    goal_q: Option<&Bound<'_, PyAny>>,
    base: Option<&str>,
    tip: Option<&str>,
    qc: Option<f64>,
    initial: Option<&str>,
    velocity_limits: bool,
    velocity_scale: f64,
    collision: bool,
    verdict: Option<&Bound<'_, PyAny>>,
    refine_passes: usize,
    coarse: &str,
) -> PyResult<PyReproduction> {
    let coarse = Coarsening::parse(coarse, "coarse", Location::Whole).py()?;
    let spec_ = body_spec(robot, body, radius, base, tip, velocity_scale)?;
    let arm = is_robot(&spec_.name);
    let registry = clamp::registry().py()?;
    let prior = prior_arg(prior)?;
    clamp::prior::check_rollout(&prior)
        .map_err(|e| e.with_origin("prior"))
        .py()?;
    let (start, goal) = (end(start, start_q, "start")?, end(goal, goal_q, "goal")?);
    let options = arm_options(qc, velocity_limits, initial)?;
    let qc_used = options.params.qc;
    let scene = scene_arg(scene)?;
    let event_list = self::events(events, &scene, collision)?;
    let solver_spec = crate::spec::spec_or(solver, "solver", "gauss-newton")?;
    registry.check(PluginKind::Solver, &solver_spec).py()?;
    let solver = registry.solver(&solver_spec).py()?;
    let checks = Checks {
        refine: RefineParams {
            passes: refine_passes,
            ..Default::default()
        },
        thresholds: thresholds(verdict)?,
        ..Checks::default()
    };
    let body = ReproductionBody::resolve(&spec_, prior.position_dim(), registry).py()?;
    let request = Request {
        start,
        goal,
        events: event_list,
        coarse,
        arm: options,
    };
    let (done, report) = py
        .detach(|| -> clamp::api::Result<_> {
            let mut setup = Setup::new(&prior, scene, &body, request)?;
            let done = setup.solve(solver.as_ref(), &checks)?;
            let info = ReportInfo {
                body: &body,
                qc: arm.then_some(qc_used),
                trajectory: Path::new(""),
                end_effector: None,
                seconds: vec![done.report.solve.seconds],
            };
            let mut report = report_value(&done, &info);
            report["outputs"] = serde_json::Value::Null;
            Ok((done, report))
        })
        .py()?;
    Ok(PyReproduction {
        reproduction: done,
        report,
    })
}
