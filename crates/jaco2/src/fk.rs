//! Forward kinematics: [`Robot::fk`] writes every frame of the chain for a joint
//! configuration, allocation-free.

use nalgebra::{Rotation3, Translation3};

use crate::robot::{JointKind, Pose, Robot};

impl Robot {
    /// The motion of joint `i` at position `q`: a rotation about, or a translation along,
    /// its axis.
    fn joint_motion(&self, i: usize, q: f64) -> Pose {
        let j = &self.joints[i];
        match j.kind {
            JointKind::Prismatic => Pose::from_parts(
                Translation3::from(j.axis.into_inner() * q),
                Rotation3::identity(),
            ),
            _ => Pose::from_parts(
                Translation3::identity(),
                Rotation3::from_axis_angle(&j.axis, q),
            ),
        }
    }

    /// Forward kinematics: the world pose of every frame for joint positions `q`
    /// (`q.len() == dof()`), written to `frames` (`frames.len() == frame_count()`):
    /// `frames[0]` the base (identity), `frames[i + 1]` the link moved by joint `i`,
    /// `frames[tip_frame()]` the tip.
    ///
    /// # Panics
    /// If `q` or `frames` has the wrong length.
    pub fn fk(&self, q: &[f64], frames: &mut [Pose]) {
        assert_eq!(q.len(), self.dof(), "joint positions");
        assert_eq!(frames.len(), self.frame_count(), "frame buffer");
        frames[0] = Pose::identity();
        for (i, &qi) in q.iter().enumerate() {
            frames[i + 1] = frames[i] * self.joints[i].origin * self.joint_motion(i, qi);
        }
        let n = self.dof();
        frames[n + 1] = frames[n] * self.tip_offset;
    }

    /// The world pose of the tip for joint positions `q`, using `frames` as scratch
    /// (see [`Robot::fk`]).
    pub fn tip_pose(&self, q: &[f64], frames: &mut [Pose]) -> Pose {
        self.fk(q, frames);
        frames[self.tip_frame()]
    }
}
