//! [`ArmBody`]: the collision spheres of an arm placed by forward kinematics, as a
//! [`Body`] over the joint positions (registered as the `jaco2` and `urdf` body plugins in
//! `plugins.rs`).

use clamp_api::{Body, Error, InputKind, Location, Result};
use nalgebra::{DMatrix, Dim, Matrix, Point3, StorageMut, Vector3};

use crate::robot::{Pose, Robot, MAX_DOF};
use crate::spheres::{Sphere, JACO2_SPHERES};

/// An arm's collision spheres: each fixed on a link frame, moved by forward kinematics.
/// Positions are the joint angles (`position_dim() == dof`); centres and their
/// `3 × dof` Jacobians are computed without allocating (frames live on the stack).
#[derive(Debug, Clone, PartialEq)]
pub struct ArmBody {
    robot: Robot,
    spheres: Vec<Sphere>,
}

/// The JACO2 body: [`ArmBody::jaco2`].
pub type Jaco2Body = ArmBody;

impl ArmBody {
    /// A body of `spheres` on the frames of `robot`; every sphere must name a frame of
    /// the chain and have a finite, non-negative radius.
    pub fn new(robot: Robot, spheres: Vec<Sphere>) -> Result<Self> {
        for (k, s) in spheres.iter().enumerate() {
            let finite = s.centre.iter().all(|c| c.is_finite());
            let radius_ok = s.radius.is_finite() && s.radius >= 0.0;
            if s.frame >= robot.frame_count() || !finite || !radius_ok {
                return Err(Error::input(
                    "body",
                    Location::Field(format!("sphere[{k}]")),
                    InputKind::InvalidValue,
                    format!(
                        "frame {} (expected < {}), centre {:?}, radius {}: expected a frame of the chain, a finite centre and a radius ≥ 0",
                        s.frame,
                        robot.frame_count(),
                        s.centre,
                        s.radius
                    ),
                ));
            }
        }
        Ok(ArmBody { robot, spheres })
    }

    /// The JACO2 arm ([`crate::jaco2`]) with its 35 spheres ([`JACO2_SPHERES`]).
    pub fn jaco2() -> Self {
        ArmBody {
            robot: crate::jaco2(),
            spheres: JACO2_SPHERES.to_vec(),
        }
    }

    /// The kinematic chain.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The spheres, in link frames.
    pub fn spheres(&self) -> &[Sphere] {
        &self.spheres
    }

    /// Sphere centres (world) for frames already computed by [`Robot::fk`].
    pub fn centres_from_frames(&self, frames: &[Pose], centres: &mut [Vector3<f64>]) {
        for (c, s) in centres.iter_mut().zip(&self.spheres) {
            *c = (frames[s.frame] * Point3::from(s.local_centre())).coords;
        }
    }

    /// The `3 × dof` Jacobian of the centre of sphere `k`, given the frames and that
    /// centre in world coordinates.
    pub fn centre_jacobian<R: Dim, C: Dim, S: StorageMut<f64, R, C>>(
        &self,
        frames: &[Pose],
        k: usize,
        centre: &Vector3<f64>,
        out: &mut Matrix<f64, R, C, S>,
    ) {
        self.robot
            .point_jacobian(frames, self.spheres[k].frame, centre, out);
    }
}

impl Body for ArmBody {
    fn position_dim(&self) -> usize {
        self.robot.dof()
    }

    fn sphere_count(&self) -> usize {
        self.spheres.len()
    }

    fn radius(&self, k: usize) -> f64 {
        self.spheres[k].radius
    }

    /// `Σ_j L_kj rates[j]`: a revolute joint `j` moves the centre at `|ω × (c − o_j)|
    /// ≤ |c − o_j| q̇_j`, and `|c − o_j|` is at most the sum of the link offsets from
    /// joint `j` to the sphere's frame plus the sphere's offset in it (prismatic joints
    /// between add their largest extension); a prismatic joint `j` moves it at `q̇_j`.
    fn centre_speed_bound(&self, k: usize, rates: &[f64]) -> f64 {
        let sphere = &self.spheres[k];
        let joints = self.robot.joints();
        let dof = joints.len();
        // Joints 0..moved move the sphere's frame (frame f is moved by joint f − 1).
        let moved = sphere.frame.min(dof);
        let mut lever = sphere.local_centre().norm();
        if sphere.frame > dof {
            lever += self.robot.tip_offset().translation.vector.norm();
        }
        let mut bound = 0.0;
        for j in (0..moved).rev() {
            let joint = &joints[j];
            bound += rates[j] * if joint.kind.rotates() { lever } else { 1.0 };
            // The offset of joint j from the previous frame, and how far it slides.
            lever += joint.origin.translation.vector.norm();
            if !joint.kind.rotates() {
                lever += joint.lower.abs().max(joint.upper.abs());
            }
        }
        bound
    }

    fn centres(
        &self,
        p: &[f64],
        centres: &mut [Vector3<f64>],
        jacobians: Option<&mut [DMatrix<f64>]>,
    ) {
        let mut buf = [Pose::identity(); MAX_DOF + 2];
        let frames = &mut buf[..self.robot.frame_count()];
        self.robot.fk(&p[..self.robot.dof()], frames);
        self.centres_from_frames(frames, centres);
        if let Some(jacs) = jacobians {
            for (k, (j, c)) in jacs.iter_mut().zip(centres.iter()).enumerate() {
                self.centre_jacobian(frames, k, c, j);
            }
        }
    }

    /// Forward kinematics once, every centre, then only the wanted Jacobians.
    fn centres_with_jacobians_of(
        &self,
        p: &[f64],
        centres: &mut [Vector3<f64>],
        jacobians: &mut [DMatrix<f64>],
        wanted: &mut dyn FnMut(usize, &Vector3<f64>) -> bool,
    ) {
        let mut buf = [Pose::identity(); MAX_DOF + 2];
        let frames = &mut buf[..self.robot.frame_count()];
        self.robot.fk(&p[..self.robot.dof()], frames);
        self.centres_from_frames(frames, centres);
        for (k, (j, c)) in jacobians.iter_mut().zip(centres.iter()).enumerate() {
            if wanted(k, c) {
                self.centre_jacobian(frames, k, c, j);
            }
        }
    }

    /// The arm's tip as a [`TaskMap`](clamp_api::TaskMap) (end-effector position and
    /// velocity).
    fn task_map(&self) -> Option<std::sync::Arc<dyn clamp_api::TaskMap>> {
        Some(std::sync::Arc::new(self.robot.clone()))
    }
}
