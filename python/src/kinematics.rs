//! `fk` and `ik`: the conversions of `clamp fk` and `clamp ik` between joint space and
//! the end effector's task space, for the JACO2 or any URDF chain, on arrays.

use clamp::api::nalgebra::DMatrix;
use clamp::api::{Demonstration, InputKind};
use clamp::jaco2::{
    home_configuration, joint_names, load_robot, to_joint_space, to_task_space, FrameSet,
    IkOptions, Pose, Robot,
};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::arrays::{columns, finite, rows_of, to_numpy, vector};
use crate::demos::default_names;
use crate::errors::{input, IntoPy};

fn robot_of(robot: &str, base: Option<&str>, tip: Option<&str>) -> PyResult<Robot> {
    load_robot(robot, base, tip, "robot").py()
}

/// A recording of `rows` (`(T, n)`) with `times` (default `0, 1, 2, ...` s) and optional
/// velocities, its coordinates named `names`.
fn recording(
    rows: &Bound<'_, PyAny>,
    arg: &str,
    names: Vec<String>,
    times: Option<&Bound<'_, PyAny>>,
    velocities: Option<&Bound<'_, PyAny>>,
) -> PyResult<Demonstration> {
    let m: DMatrix<f64> = columns(rows, arg)?;
    let times = match times.filter(|t| !t.is_none()) {
        Some(t) => vector(t, "times")?,
        None => (0..m.ncols()).map(|i| i as f64).collect(),
    };
    let v = velocities
        .filter(|v| !v.is_none())
        .map(|v| columns(v, "velocities"))
        .transpose()?;
    let names = if names.len() == m.nrows() {
        names
    } else {
        default_names(m.nrows())
    };
    Demonstration::new(arg, names, times, m, v).py()
}

/// The positions (and velocities, when the input had them) of a recording, as arrays.
fn result<'py>(py: Python<'py>, d: &Demonstration) -> PyResult<Bound<'py, PyAny>> {
    let p = rows_of(py, d.positions())?;
    match d.velocities() {
        None => Ok(p),
        Some(v) => Ok(PyTuple::new(py, [p, rows_of(py, v)?])?.into_any()),
    }
}

/// Forward kinematics (`clamp fk`): joint angles `(T, n)` (or one configuration `(n,)`)
/// to end-effector positions `(T, 3)` (`(3,)`); `frames="all"` adds every moving link's
/// origin. With `velocities` (`(T, n)`), returns `(positions, velocities)`.
#[pyfunction]
#[pyo3(signature = (joints, robot="jaco2", base=None, tip=None, times=None, velocities=None, frames="tip"))]
#[allow(clippy::too_many_arguments)]
pub fn fk<'py>(
    py: Python<'py>,
    joints: &Bound<'py, PyAny>,
    robot: &str,
    base: Option<&str>,
    tip: Option<&str>,
    times: Option<&Bound<'py, PyAny>>,
    velocities: Option<&Bound<'py, PyAny>>,
    frames: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let robot = robot_of(robot, base, tip)?;
    let frames = match frames {
        "tip" => FrameSet::Tip,
        "all" => FrameSet::All,
        other => {
            return Err(input(
                "frames",
                InputKind::InvalidValue,
                format!("found `{other}`, expected tip or all"),
            ))
        }
    };
    if crate::arrays::ndim(joints) == 1 {
        let q = vector(joints, "joints")?;
        finite(&q, "joints")?;
        robot.check_joints(&q, "joints").py()?;
        let mut buffer = vec![Pose::identity(); robot.frame_count()];
        let t = robot.tip_pose(&q, &mut buffer).translation.vector;
        return to_numpy(py, &[3], t.as_slice());
    }
    let demo = recording(
        joints,
        "joints",
        joint_names(robot.dof()),
        times,
        velocities,
    )?;
    let out = py.detach(|| to_task_space(&robot, &demo, frames)).py()?;
    result(py, &out)
}

/// Inverse kinematics (`clamp ik`): end-effector positions `(T, 3)` to joint angles
/// `(T, n)`, each row seeded with the previous row's solution (the first with `initial`,
/// default the JACO2's home pose or the middle of the joint ranges). With `velocities`,
/// returns `(joints, joint velocities)`.
#[pyfunction]
#[pyo3(signature = (positions, robot="jaco2", base=None, tip=None, times=None, velocities=None, initial=None))]
#[allow(clippy::too_many_arguments)]
pub fn ik<'py>(
    py: Python<'py>,
    positions: &Bound<'py, PyAny>,
    robot: &str,
    base: Option<&str>,
    tip: Option<&str>,
    times: Option<&Bound<'py, PyAny>>,
    velocities: Option<&Bound<'py, PyAny>>,
    initial: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let robot = robot_of(robot, base, tip)?;
    let initial = match initial.filter(|i| !i.is_none()) {
        Some(i) => vector(i, "initial")?,
        None => home_configuration(&robot),
    };
    if initial.len() != robot.dof() {
        return Err(input(
            "initial",
            InputKind::DimensionMismatch,
            format!(
                "found {} values, expected {} joint angles",
                initial.len(),
                robot.dof()
            ),
        ));
    }
    finite(&initial, "initial")?;
    let names = ["x", "y", "z"].map(String::from).to_vec();
    let demo = recording(positions, "positions", names, times, velocities)?;
    let out = py
        .detach(|| to_joint_space(&robot, &demo, &initial, IkOptions::default()))
        .py()?;
    result(py, &out)
}
