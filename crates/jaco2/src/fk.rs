//! Forward kinematics: [`Robot::fk`] writes every frame of the chain for a joint
//! configuration, allocation-free.

use nalgebra::{Rotation3, Translation3, Vector3};

use crate::robot::{JointKind, Pose, Robot};

/// `pose` followed by a rotation by `q` about its own z axis (the axis of most URDF and DH
/// joints), without forming the rotation: its x and y columns turn, z and the origin stay.
fn turned_about_z(mut pose: Pose, q: f64) -> Pose {
    let (s, c) = q.sin_cos();
    let m = pose.rotation.matrix_mut_unchecked();
    for r in 0..3 {
        let (x, y) = (m[(r, 0)], m[(r, 1)]);
        m[(r, 0)] = c * x + s * y;
        m[(r, 1)] = c * y - s * x;
    }
    pose
}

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
            let j = &self.joints[i];
            let at_joint = frames[i] * j.origin;
            frames[i + 1] = if j.kind != JointKind::Prismatic && j.axis.into_inner() == Vector3::z()
            {
                turned_about_z(at_joint, qi)
            } else {
                at_joint * self.joint_motion(i, qi)
            };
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

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion};
    use rand::rngs::StdRng;
    use rand::{Rng, SeedableRng};

    #[test]
    fn a_turn_about_z_is_the_composed_rotation() {
        let mut rng = StdRng::seed_from_u64(3);
        for _ in 0..100 {
            let r = UnitQuaternion::from_euler_angles(
                rng.random_range(-3.0..3.0),
                rng.random_range(-1.5..1.5),
                rng.random_range(-3.0..3.0),
            );
            let t = Translation3::new(rng.random(), rng.random(), rng.random());
            let pose = Pose::from_parts(t, r.to_rotation_matrix());
            let q = rng.random_range(-7.0..7.0);
            let composed = pose * Rotation3::from_axis_angle(&Vector3::z_axis(), q);
            let turned = turned_about_z(pose, q);
            let gap = (turned.to_homogeneous() - composed.to_homogeneous()).amax();
            assert!(gap < 1e-15, "{gap}");
        }
    }
}
