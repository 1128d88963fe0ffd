//! The tip of a [`Robot`] as a [`TaskMap`]: joint state `[q; q̇]` to end-effector state
//! `[p; ṗ] = [fk(q); J(q) q̇]`, with the full Jacobian `[[J, 0], [∂(J q̇)/∂q, J]]`.

use clamp_api::TaskMap;
use nalgebra::DMatrix;

use crate::robot::{Pose, Robot, MAX_DOF};

impl TaskMap for Robot {
    fn joint_position_dim(&self) -> usize {
        self.dof()
    }

    fn task_position_dim(&self) -> usize {
        3
    }

    fn task_names(&self) -> Vec<String> {
        ["x", "y", "z"].map(String::from).to_vec()
    }

    /// Tip position and linear velocity. Allocation-free: frames live on the stack and
    /// the Jacobian blocks are written straight into `jacobian` (`6 × 2 dof`).
    fn map(
        &self,
        joint_state: &[f64],
        task_state: &mut [f64],
        jacobian: Option<&mut DMatrix<f64>>,
    ) {
        let n = self.dof();
        let (q, qdot) = joint_state[..2 * n].split_at(n);
        let mut buf = [Pose::identity(); MAX_DOF + 2];
        let frames = &mut buf[..self.frame_count()];
        self.fk(q, frames);
        let tip = self.tip_frame();
        let p = frames[tip].translation.vector;
        let mut j = nalgebra::SMatrix::<f64, 3, MAX_DOF>::zeros();
        let mut jv = j.columns_mut(0, n);
        self.point_jacobian(frames, tip, &p, &mut jv);
        let v = jv.rows(0, 3) * nalgebra::DVectorView::from_slice(qdot, n);
        task_state[..3].copy_from_slice(p.as_slice());
        task_state[3..6].copy_from_slice(v.as_slice());
        if let Some(out) = jacobian {
            assert!(
                out.nrows() == 6 && out.ncols() == 2 * n,
                "TaskMap Jacobian shape"
            );
            out.fill(0.0);
            out.view_mut((0, 0), (3, n)).copy_from(&jv);
            out.view_mut((3, n), (3, n)).copy_from(&jv);
            let mut dv = out.view_mut((3, 0), (3, n));
            self.point_velocity_jacobian(frames, tip, &p, qdot, &mut dv);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::rngs::StdRng;
    use rand::{Rng, SeedableRng};

    #[test]
    fn map_jacobian_matches_central_differences() {
        let arm = crate::jaco2();
        let mut rng = StdRng::seed_from_u64(11);
        let h = 1e-6;
        for _ in 0..5 {
            let x: Vec<f64> = (0..14)
                .map(|k| {
                    if k < 7 {
                        rng.random_range(0.5..5.5)
                    } else {
                        rng.random_range(-1.0..1.0)
                    }
                })
                .collect();
            let mut y = [0.0; 6];
            let mut jac = DMatrix::zeros(6, 14);
            arm.map(&x, &mut y, Some(&mut jac));
            for c in 0..14 {
                let (mut a, mut b) = (x.clone(), x.clone());
                a[c] += h;
                b[c] -= h;
                let (mut ya, mut yb) = ([0.0; 6], [0.0; 6]);
                arm.map(&a, &mut ya, None);
                arm.map(&b, &mut yb, None);
                for r in 0..6 {
                    let fd = (ya[r] - yb[r]) / (2.0 * h);
                    assert!(
                        (fd - jac[(r, c)]).abs() < 1e-7,
                        "({r}, {c}): {fd} vs {}",
                        jac[(r, c)]
                    );
                }
            }
        }
    }

    #[test]
    fn map_is_fk_and_jacobian_times_velocity() {
        let arm = crate::jaco2();
        let q = crate::JACO2_HOME;
        let qd = [0.1, -0.2, 0.3, 0.0, 0.5, -0.1, 0.2];
        let mut x = q.to_vec();
        x.extend_from_slice(&qd);
        let mut y = [0.0; 6];
        arm.map(&x, &mut y, None);
        let mut frames = vec![Pose::identity(); arm.frame_count()];
        arm.fk(&q, &mut frames);
        let mut j = DMatrix::zeros(3, 7);
        arm.tip_jacobian(&frames, &mut j);
        let v = &j * nalgebra::DVector::from_row_slice(&qd);
        let p = frames[arm.tip_frame()].translation.vector;
        for k in 0..3 {
            assert!((y[k] - p[k]).abs() < 1e-15 && (y[3 + k] - v[k]).abs() < 1e-15);
        }
    }
}
