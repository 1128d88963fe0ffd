//! [`Robot`]: a serial chain of moving joints between a base link and a tip link, and
//! its [`Joint`]s.

use clamp_api::{Error, InputKind, Location, Result};
use nalgebra::{IsometryMatrix3, Unit, Vector3};

/// A pose (rotation matrix and translation): the frame type of the kinematics.
pub type Pose = IsometryMatrix3<f64>;

/// The most moving joints a [`Robot`] may have, so that bodies can keep their frames on
/// the stack.
pub const MAX_DOF: usize = 30;

/// How a joint moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis, within position limits.
    Revolute,
    /// Rotation about the axis without position limits.
    Continuous,
    /// Translation along the axis, within position limits.
    Prismatic,
}

impl JointKind {
    /// Whether the joint rotates (revolute or continuous).
    pub fn rotates(&self) -> bool {
        !matches!(self, JointKind::Prismatic)
    }
}

/// One moving joint of a chain.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// The joint's name in the URDF.
    pub name: String,
    /// The link the joint moves (its child).
    pub link: String,
    /// How it moves.
    pub kind: JointKind,
    /// The joint frame in its parent link frame at zero position, with every fixed joint
    /// between the previous moving joint and this one folded in.
    pub origin: Pose,
    /// The unit axis in the joint frame.
    pub axis: Unit<Vector3<f64>>,
    /// Lower position limit (rad or m); `-∞` when the joint has none.
    pub lower: f64,
    /// Upper position limit (rad or m); `+∞` when the joint has none.
    pub upper: f64,
    /// Velocity limit (rad/s or m/s); `+∞` when the URDF gives none.
    pub velocity: f64,
}

impl Joint {
    /// Whether both position limits are finite.
    pub fn is_limited(&self) -> bool {
        self.lower.is_finite() && self.upper.is_finite()
    }

    /// The position clamped to the limits.
    pub fn clamp(&self, q: f64) -> f64 {
        q.clamp(self.lower, self.upper)
    }

    /// Whether `q` lies within the limits (inclusive).
    pub fn within(&self, q: f64) -> bool {
        q >= self.lower && q <= self.upper
    }
}

/// A serial kinematic chain: the moving joints from a base link to a tip link.
///
/// Frames are numbered as [`Robot::fk`] writes them: `0` is the base link (the world),
/// `i + 1` the link moved by joint `i`, and [`Robot::tip_frame`] the tip link.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    pub(crate) name: String,
    pub(crate) base: String,
    pub(crate) tip: String,
    pub(crate) joints: Vec<Joint>,
    pub(crate) tip_offset: Pose,
    pub(crate) links: Vec<ChainLink>,
}

/// A link of the chain and where it rides: the frame of [`Robot::fk`] that carries it
/// (`0` the base, `k` the link moved by joint `k`, 1-based) and its fixed pose in that
/// frame (the fixed joints between them folded in).
#[derive(Debug, Clone, PartialEq)]
pub struct ChainLink {
    /// The link's name in the URDF.
    pub name: String,
    /// The frame that carries it.
    pub frame: usize,
    /// Its pose in that frame.
    pub pose: Pose,
}

impl Robot {
    /// Check that `q` is a configuration of this robot: one finite value per joint.
    /// Errors name `origin`; a wrong count is a dimension mismatch, a NaN or infinite
    /// value is named as not finite with its joint (`q3`).
    pub fn check_joints(&self, q: &[f64], origin: &str) -> Result<()> {
        let n = self.dof();
        if q.len() != n {
            return Err(Error::input(
                origin,
                Location::Whole,
                InputKind::DimensionMismatch,
                format!("found {} values, expected {n} joint positions", q.len()),
            ));
        }
        if let Some((j, v)) = q.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(Error::input(
                origin,
                Location::Field(format!("q{}", j + 1)),
                InputKind::NonFinite,
                format!("found {v}, expected a finite joint position"),
            ));
        }
        Ok(())
    }

    /// The robot's name in the URDF.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Number of moving joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The moving joints, base to tip.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// The tip link in the frame of the link moved by the last joint (fixed joints
    /// folded in).
    pub fn tip_offset(&self) -> &Pose {
        &self.tip_offset
    }

    /// Number of frames [`Robot::fk`] writes: base, one per joint, tip.
    pub fn frame_count(&self) -> usize {
        self.joints.len() + 2
    }

    /// Index of the tip frame.
    pub fn tip_frame(&self) -> usize {
        self.joints.len() + 1
    }

    /// Link names of the frames, in frame order (base, moved links, tip).
    pub fn frame_names(&self) -> Vec<&str> {
        let mut names = Vec::with_capacity(self.frame_count());
        names.push(self.base.as_str());
        names.extend(self.joints.iter().map(|j| j.link.as_str()));
        names.push(self.tip.as_str());
        names
    }

    /// Index of the frame of a link by name, if the chain has it.
    pub fn frame_index(&self, link: &str) -> Option<usize> {
        self.frame_names().iter().position(|n| *n == link)
    }

    /// Whether every joint position lies within its limits.
    pub fn within_limits(&self, q: &[f64]) -> bool {
        q.len() == self.dof() && self.joints.iter().zip(q).all(|(j, &x)| j.within(x))
    }

    /// The chain's base link.
    pub fn base(&self) -> &str {
        &self.base
    }

    /// The chain's tip link.
    pub fn tip(&self) -> &str {
        &self.tip
    }

    /// Every link from the base to the tip, base first, with the frame that carries it.
    pub fn links(&self) -> &[ChainLink] {
        &self.links
    }

    /// The middle of every joint's range (0 for a side without a limit): a configuration
    /// within the limits, the IK seed of a robot without a home pose of its own.
    pub fn mid_configuration(&self) -> Vec<f64> {
        self.joints
            .iter()
            .map(|j| match (j.lower.is_finite(), j.upper.is_finite()) {
                (true, true) => 0.5 * (j.lower + j.upper),
                _ => j.clamp(0.0),
            })
            .collect()
    }

    /// An upper bound of the distance from the first joint's origin to the tip, when
    /// no joint is prismatic: the sum of the link lengths after the first joint.
    pub fn reach(&self) -> Option<f64> {
        if self.joints.iter().any(|j| !j.kind.rotates()) {
            return None;
        }
        let links: f64 = self
            .joints
            .iter()
            .skip(1)
            .map(|j| j.origin.translation.vector.norm())
            .sum();
        Some(links + self.tip_offset.translation.vector.norm())
    }
}
