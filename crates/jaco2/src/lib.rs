//! # clamp-jaco2
//!
//! The Kinova JACO2 arm (7 DOF, spherical wrist, model `j2s7s300`) for clamp: its URDF
//! (embedded, [`JACO2_URDF`]), a serial-chain [`Robot`] built from any URDF with
//! urdf-rs, pure forward kinematics ([`Robot::fk`] into a caller's frame buffer),
//! geometric Jacobians of any point on a link ([`Robot::point_jacobian`]) and the
//! derivative of a point's velocity ([`Robot::point_velocity_jacobian`]), collision
//! spheres ([`JACO2_SPHERES`]) as a [`clamp_api::Body`] ([`ArmBody`], plugin `jaco2`),
//! inverse kinematics ([`Ik`]), and the `body-hinge` weight ([`BodyHinge`]).
//!
//! ```
//! use clamp_jaco2::{jaco2, Ik, IkOptions, IkTarget, Pose};
//! use std::f64::consts::PI;
//!
//! let arm = jaco2();
//! let mut frames = vec![Pose::identity(); arm.frame_count()];
//! // Every joint at π: the arm stands straight up.
//! arm.fk(&[PI; 7], &mut frames);
//! let tip = frames[arm.tip_frame()].translation.vector;
//! assert!((tip.z - 1.2603).abs() < 1e-4);
//!
//! // Back from a position to joint angles.
//! let target = IkTarget::Position(nalgebra::Vector3::new(0.3, 0.2, 0.5));
//! let seed = [4.7, 2.6, 0.0, 0.8, 4.6, 4.5, 4.9];
//! let sol = Ik::new(&arm, IkOptions::default())?.solve(&target, &seed)?;
//! arm.fk(&sol.q, &mut frames);
//! assert!((frames[arm.tip_frame()].translation.vector - nalgebra::Vector3::new(0.3, 0.2, 0.5)).norm() < 1e-6);
//! # Ok::<(), clamp_api::Error>(())
//! ```
//!
//! ## For whole-arm reproduction (state `[q; q̇]`)
//!
//! Every piece is allocation-free given buffers set up once: [`Robot::fk`] into a
//! `Vec<Pose>` of [`Robot::frame_count`] frames; the tip position is
//! `frames[tip_frame()]`, its velocity `J(q) q̇` with [`Robot::tip_jacobian`] (a 3 × 7 or
//! 6 × 7 matrix of any storage), and `∂(J(q) q̇)/∂q` with
//! [`Robot::point_velocity_jacobian`]. Collision spheres: [`ArmBody`] implements
//! [`clamp_api::Body`] (centres and `3 × 7` Jacobians w.r.t. `q`, frames on the stack),
//! or, sharing one FK with the factors above, [`ArmBody::centres_from_frames`] and
//! [`ArmBody::centre_jacobian`]. Joint limits: [`Joint::lower`], [`Joint::upper`]
//! (±∞ for continuous joints) and [`Joint::velocity`].
#![warn(missing_docs)]

mod body;
pub mod collision;
mod convert;
mod fk;
mod ik;
mod initial;
mod jacobian;
mod plugins;
mod robot;
mod spheres;
mod task_map;
mod urdf;
mod weight;

use std::sync::OnceLock;

pub use body::{ArmBody, Jaco2Body};
pub use convert::{check_columns, joint_names, to_joint_space, to_task_space, FrameSet};
pub use ik::{Ik, IkOptions, IkSolution, IkTarget};
pub use initial::{mean_path_ik, straight_joint_path, Endpoint};
pub use robot::{ChainLink, Joint, JointKind, Pose, Robot, MAX_DOF};
pub use spheres::{Sphere, JACO2_SPHERES};
pub use weight::BodyHinge;

/// The JACO2 (j2s7s300) URDF, kinematics only, embedded in the crate.
pub const JACO2_URDF: &str = include_str!("../urdf/j2s7s300.urdf");

/// Base link of the JACO2 chain.
pub const JACO2_BASE: &str = "root";

/// Tip link of the JACO2 chain (between the fingers, 0.16 m below joint 7).
pub const JACO2_TIP: &str = "j2s7s300_end_effector";

/// A joint configuration of the JACO2 within its limits, bent like Kinova's home pose
/// (the hand about 0.3 m in front of the base and 0.57 m above it): a seed for IK.
pub const JACO2_HOME: [f64; 7] = [4.7, 2.6, 0.0, 0.8, 4.6, 4.5, 4.9];

/// The JACO2 arm from [`JACO2_URDF`], `root` to `j2s7s300_end_effector` (parsed once).
pub fn jaco2() -> Robot {
    static ROBOT: OnceLock<Robot> = OnceLock::new();
    ROBOT
        .get_or_init(|| {
            Robot::from_urdf(JACO2_URDF, JACO2_BASE, JACO2_TIP)
                .expect("the embedded JACO2 URDF is valid")
        })
        .clone()
}

/// The kinematic chain `robot` names: `jaco2` (its URDF, embedded), or the path of a
/// URDF file; from link `base` (default: the JACO2's `root`, a file's root link) to link
/// `tip` (default: the JACO2's end effector, a file's only leaf link). Errors name
/// `origin` (the flag or field) for a name that is neither.
pub fn load_robot(
    robot: &str,
    base: Option<&str>,
    tip: Option<&str>,
    origin: &str,
) -> clamp_api::Result<Robot> {
    if robot == "jaco2" {
        return match (base, tip) {
            (None, None) => Ok(jaco2()),
            _ => Robot::load_urdf(
                JACO2_URDF,
                Some(base.unwrap_or(JACO2_BASE)),
                Some(tip.unwrap_or(JACO2_TIP)),
            ),
        };
    }
    let path = std::path::Path::new(robot);
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("urdf"))
        || path.is_file()
    {
        return Robot::load_urdf(robot, base, tip);
    }
    Err(clamp_api::Error::input(
        origin,
        clamp_api::Location::Whole,
        clamp_api::InputKind::InvalidValue,
        format!("unknown robot `{robot}`; expected `jaco2` or the path of a URDF file"),
    ))
}

/// Where a whole arm comes from: the robot (`jaco2` or a URDF path) with its chain's
/// ends, and its collision spheres (a spheres file, else the JACO2's hand-made set for
/// the whole JACO2, else fitted to the URDF's collision geometry).
#[derive(Debug, Clone, Default)]
pub struct ArmSpec {
    /// `jaco2`, or the path of a URDF file.
    pub robot: String,
    /// The chain's base link (default: the root).
    pub base: Option<String>,
    /// The chain's tip link (default: the only leaf; the JACO2's end effector).
    pub tip: Option<String>,
    /// A spheres file ([`collision::read_spheres`]) to use instead.
    pub spheres: Option<std::path::PathBuf>,
    /// How spheres are fitted when they are.
    pub fit: collision::FitOptions,
}

/// The arm `spec` describes. Errors name `origin` for an unknown robot; a chain without
/// collision geometry and no spheres file is bad input saying how to give them.
pub fn load_arm(spec: &ArmSpec, origin: &str) -> clamp_api::Result<ArmBody> {
    let (base, tip) = (spec.base.as_deref(), spec.tip.as_deref());
    if spec.robot == "jaco2" && base.is_none() && tip.is_none() && spec.spheres.is_none() {
        return Ok(ArmBody::jaco2());
    }
    let robot = load_robot(&spec.robot, base, tip, origin)?;
    let (placed, from) = if let Some(file) = &spec.spheres {
        let spheres = collision::read_spheres(file)?;
        let from = file.display().to_string();
        (collision::on_frames(&robot, &spheres, &from)?, from)
    } else if spec.robot == "jaco2" {
        return Err(clamp_api::Error::input(
            origin,
            clamp_api::Location::Whole,
            clamp_api::InputKind::MissingField,
            "the JACO2's hand-made spheres are for its whole chain; for another chain give \
             a spheres file (--spheres)",
        ));
    } else {
        let fitted = collision::fit_spheres(&spec.robot, &robot, &spec.fit)?;
        let placed = collision::on_frames(&robot, &fitted.spheres, &spec.robot)?;
        (placed, spec.robot.clone())
    };
    if placed.is_empty() {
        return Err(clamp_api::Error::input(
            &from,
            clamp_api::Location::Whole,
            clamp_api::InputKind::MissingField,
            format!(
                "no collision spheres on the chain `{}` → `{}`: the URDF has no <collision> \
                 there; give a spheres file (--spheres; `clamp spheres` writes one)",
                robot.base(),
                robot.tip()
            ),
        ));
    }
    ArmBody::new(robot, placed)
}

/// The configuration IK starts from when the user gives none: the JACO2's home pose
/// ([`JACO2_HOME`]) for the whole JACO2 chain, the middle of the joint ranges
/// ([`Robot::mid_configuration`]) for any other.
pub fn home_configuration(robot: &Robot) -> Vec<f64> {
    if *robot == jaco2() {
        JACO2_HOME.to_vec()
    } else {
        robot.mid_configuration()
    }
}
