//! Geometric Jacobians of points fixed on links (linear and angular velocity, world
//! aligned), and the derivative of a point's velocity `J(q) q̇` with respect to `q`,
//! from the frames of [`Robot::fk`]. Allocation-free: the caller owns the matrices.

use nalgebra::{Dim, Matrix, StorageMut, Vector3};

use crate::robot::{Pose, Robot};

impl Robot {
    /// World axis and origin of joint `j` (its motion axis through the moved link's
    /// origin) from the frames of [`Robot::fk`].
    fn joint_axis(&self, frames: &[Pose], j: usize) -> (Vector3<f64>, Vector3<f64>) {
        let f = &frames[j + 1];
        (
            f.rotation * self.joints[j].axis.into_inner(),
            f.translation.vector,
        )
    }

    /// The velocity Jacobian column of joint `j` for a world point `p`: linear part
    /// `z × (p − o)` (rotating) or `z` (prismatic), angular part `z` or `0`.
    fn column(&self, frames: &[Pose], j: usize, p: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        let (z, o) = self.joint_axis(frames, j);
        if self.joints[j].kind.rotates() {
            (z.cross(&(p - o)), z)
        } else {
            (z, Vector3::zeros())
        }
    }

    /// Geometric Jacobian of the world point `point` fixed on frame `frame` (an index of
    /// [`Robot::fk`]'s frames), given those frames: rows 0–2 the linear velocity and,
    /// when `out` has 6 rows, rows 3–5 the angular velocity, both in world axes; one
    /// column per joint (joints that do not move the frame give zero columns).
    ///
    /// # Panics
    /// If `out` is not 3 × dof or 6 × dof, or `frame` is out of range.
    pub fn point_jacobian<R: Dim, C: Dim, S: StorageMut<f64, R, C>>(
        &self,
        frames: &[Pose],
        frame: usize,
        point: &Vector3<f64>,
        out: &mut Matrix<f64, R, C, S>,
    ) {
        let n = self.dof();
        assert!(frame < self.frame_count(), "frame index");
        assert!(
            out.ncols() == n && (out.nrows() == 3 || out.nrows() == 6),
            "Jacobian shape"
        );
        let angular = out.nrows() == 6;
        out.fill(0.0);
        for j in 0..frame.min(n) {
            let (lin, ang) = self.column(frames, j, point);
            for r in 0..3 {
                out[(r, j)] = lin[r];
                if angular {
                    out[(r + 3, j)] = ang[r];
                }
            }
        }
    }

    /// Geometric Jacobian of the tip (see [`Robot::point_jacobian`]).
    pub fn tip_jacobian<R: Dim, C: Dim, S: StorageMut<f64, R, C>>(
        &self,
        frames: &[Pose],
        out: &mut Matrix<f64, R, C, S>,
    ) {
        let tip = self.tip_frame();
        let p = frames[tip].translation.vector;
        self.point_jacobian(frames, tip, &p, out);
    }

    /// `∂(J(q) q̇)/∂q` (3 × dof) for the world point `point` fixed on frame `frame`: the
    /// derivative of the point's linear velocity with respect to the joint positions at
    /// fixed joint velocities `qdot`. For rotating joints `j, i` with world axes `z` and
    /// origins `o`, `∂(z_j × (p − o_j))/∂q_i` is `z_i × (z_j × (p − o_j))` when `i ≤ j`
    /// and `z_j × (z_i × (p − o_i))` when `i > j`.
    ///
    /// # Panics
    /// If `out` is not 3 × dof, `qdot` not dof long, or `frame` out of range.
    pub fn point_velocity_jacobian<R: Dim, C: Dim, S: StorageMut<f64, R, C>>(
        &self,
        frames: &[Pose],
        frame: usize,
        point: &Vector3<f64>,
        qdot: &[f64],
        out: &mut Matrix<f64, R, C, S>,
    ) {
        let n = self.dof();
        assert!(frame < self.frame_count(), "frame index");
        assert!(out.ncols() == n && out.nrows() == 3, "Jacobian shape");
        assert_eq!(qdot.len(), n, "joint velocities");
        out.fill(0.0);
        let m = frame.min(n);
        for i in 0..m {
            let (zi, oi) = self.joint_axis(frames, i);
            let mut col = Vector3::zeros();
            for (j, &qd) in qdot.iter().enumerate().take(m) {
                let (zj, oj) = self.joint_axis(frames, j);
                let (ri, rj) = (self.joints[i].kind.rotates(), self.joints[j].kind.rotates());
                let d = match (i <= j, ri, rj) {
                    // Joint i moves z_j, o_j and p rigidly.
                    (true, true, true) => zi.cross(&zj.cross(&(point - oj))),
                    (true, true, false) => zi.cross(&zj),
                    // Joint i only moves p (by z_i × (p − o_i), or z_i if prismatic).
                    (false, true, true) => zj.cross(&zi.cross(&(point - oi))),
                    (false, false, true) => zj.cross(&zi),
                    _ => Vector3::zeros(),
                };
                col += d * qd;
            }
            for r in 0..3 {
                out[(r, i)] = col[r];
            }
        }
    }
}
