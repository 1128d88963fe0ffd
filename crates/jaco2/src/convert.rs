//! Demonstrations between joint space and task space: forward kinematics of a
//! `t,q1..qn[,dq1..dqn]` recording to `t,x,y,z[,dx,dy,dz]` (optionally every link origin
//! too), and inverse kinematics of a task-space path back, continuous along the path.

use clamp_api::{Demonstration, Error, InputKind, Location, Result};
use nalgebra::{DMatrix, Matrix3, Vector3};

use crate::ik::{Ik, IkOptions, IkTarget};
use crate::robot::{Pose, Robot};

/// Which frames [`to_task_space`] writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrameSet {
    /// The tip only: columns `x, y, z`.
    Tip,
    /// The tip, then the origin of every link a joint moves: `<link>_x, <link>_y,
    /// <link>_z`, link names without the robot's name prefix (`link_4_x` for
    /// `j2s7s300_link_4`).
    All,
}

/// The joint column names `q1..qn`.
pub fn joint_names(dof: usize) -> Vec<String> {
    (1..=dof).map(|k| format!("q{k}")).collect()
}

/// Check that a demonstration's coordinates are exactly `names`, naming the file and its
/// header line otherwise.
pub fn check_columns(demo: &Demonstration, names: &[String], what: &str) -> Result<()> {
    if demo.names() == names {
        return Ok(());
    }
    let found = demo.names();
    let first_wrong = found.iter().zip(names).find(|(f, n)| f != n);
    let location = match first_wrong {
        Some((f, _)) => Location::Cell {
            line: 1,
            column: f.clone(),
        },
        None => Location::Line(1),
    };
    Err(Error::input(
        demo.source(),
        location,
        InputKind::DimensionMismatch,
        format!(
            "found {} position columns [{}], expected {} columns [{}] ({what})",
            found.len(),
            found.join(", "),
            names.len(),
            names.join(", ")
        ),
    ))
}

/// A link name without the robot's name as prefix: `j2s7s300_link_4` → `link_4`.
fn short_name<'a>(robot: &Robot, link: &'a str) -> &'a str {
    link.strip_prefix(robot.name())
        .and_then(|s| s.strip_prefix('_'))
        .filter(|s| !s.is_empty())
        .unwrap_or(link)
}

/// Forward kinematics of a joint-space demonstration (`q1..qn`, optional `dq1..dqn`):
/// tip positions `x, y, z` (and velocities `J q̇` when the joint velocities are given),
/// plus every link origin for [`FrameSet::All`].
pub fn to_task_space(
    robot: &Robot,
    demo: &Demonstration,
    frames: FrameSet,
) -> Result<Demonstration> {
    let n = robot.dof();
    check_columns(
        demo,
        &joint_names(n),
        &format!("the {n} joints of {}", robot.name()),
    )?;
    let mut points: Vec<(usize, String)> = vec![(robot.tip_frame(), String::new())];
    if frames == FrameSet::All {
        for (k, j) in robot.joints().iter().enumerate() {
            points.push((k + 1, format!("{}_", short_name(robot, &j.link))));
        }
    }
    let names: Vec<String> = points
        .iter()
        .flat_map(|(_, p)| ["x", "y", "z"].map(|a| format!("{p}{a}")))
        .collect();
    let samples = demo.len();
    let mut pos = DMatrix::zeros(names.len(), samples);
    let mut vel = demo
        .velocities()
        .map(|_| DMatrix::zeros(names.len(), samples));
    let mut buf = vec![Pose::identity(); robot.frame_count()];
    let mut jac = DMatrix::zeros(3, n);
    for i in 0..samples {
        let q: Vec<f64> = demo.positions().column(i).iter().copied().collect();
        robot.fk(&q, &mut buf);
        for (m, (frame, _)) in points.iter().enumerate() {
            let p = buf[*frame].translation.vector;
            pos.fixed_view_mut::<3, 1>(3 * m, i).copy_from(&p);
            if let (Some(v), Some(qd)) = (vel.as_mut(), demo.velocities()) {
                robot.point_jacobian(&buf, *frame, &p, &mut jac);
                let pv = &jac * qd.column(i);
                v.fixed_view_mut::<3, 1>(3 * m, i).copy_from(&pv);
            }
        }
    }
    Demonstration::new(demo.source(), names, demo.times().to_vec(), pos, vel)
}

/// Inverse kinematics of a task-space demonstration (`x, y, z`, optional `dx, dy, dz`)
/// to joint positions `q1..qn` (and velocities by damped least squares when the task
/// velocities are given). Row `i` is solved from row `i − 1`'s solution (the first from
/// `initial`), so the joints move continuously: a continuous joint never jumps by 2π
/// between rows. An unreachable row is an error naming the file, its line and time.
pub fn to_joint_space(
    robot: &Robot,
    demo: &Demonstration,
    initial: &[f64],
    options: IkOptions,
) -> Result<Demonstration> {
    let n = robot.dof();
    let xyz: Vec<String> = ["x", "y", "z"].map(String::from).to_vec();
    check_columns(demo, &xyz, "a task-space position x, y, z")?;
    let mut ik = Ik::new(robot, options)?;
    let samples = demo.len();
    let mut pos = DMatrix::zeros(n, samples);
    let mut vel = demo.velocities().map(|_| DMatrix::zeros(n, samples));
    let mut seed = initial.to_vec();
    let mut buf = vec![Pose::identity(); robot.frame_count()];
    let mut jac = DMatrix::zeros(3, n);
    for i in 0..samples {
        let target = Vector3::from_iterator(demo.positions().column(i).iter().copied());
        let t = demo.times()[i];
        let sol = ik
            .solve(&IkTarget::Position(target), &seed)
            .map_err(|e| match e.as_input() {
                Some(inner) if inner.origin == "IK target" => Error::input(
                    demo.source(),
                    Location::Line(i + 2),
                    inner.kind,
                    format!("row at t = {t}: {}", inner.message),
                ),
                _ => e,
            })?;
        pos.column_mut(i).copy_from_slice(&sol.q);
        if let (Some(v), Some(xd)) = (vel.as_mut(), demo.velocities()) {
            robot.fk(&sol.q, &mut buf);
            robot.tip_jacobian(&buf, &mut jac);
            // q̇ = Jᵀ (J Jᵀ + λ² I)⁻¹ ẋ with a tiny λ: the least-norm joint velocity.
            let jjt: Matrix3<f64> =
                Matrix3::from_fn(|r, c| jac.row(r).dot(&jac.row(c))) + Matrix3::identity() * 1e-12;
            let xdot = Vector3::from_iterator(xd.column(i).iter().copied());
            let y = jjt
                .cholesky()
                .map_or(Vector3::zeros(), |ch| ch.solve(&xdot));
            v.column_mut(i).copy_from(&(jac.transpose() * y));
        }
        seed = sol.q;
    }
    Demonstration::new(
        demo.source(),
        joint_names(n),
        demo.times().to_vec(),
        pos,
        vel,
    )
}
