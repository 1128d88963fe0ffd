//! [`TaskMap`]: the map from a robot's joint state `[q; q̇]` to a task state `[x; ẋ]`
//! (forward kinematics of the end effector and its velocity), through which a prior
//! learned in task space acts on a joint-space trajectory.

use nalgebra::DMatrix;

/// A differentiable map from joint states `[q; q̇]` (`2 n` long, `n =
/// joint_position_dim()`) to task states `[x; ẋ]` (`2 m` long, `m =
/// task_position_dim()`): `x = f(q)`, `ẋ = J(q) q̇` with `J = ∂f/∂q`.
///
/// Its Jacobian is `[[J, 0], [∂(J q̇)/∂q, J]]` (`2m × 2n`); the lower-left block is the
/// derivative of the task velocity with respect to the joint positions, which solvers
/// need for exact Gauss-Newton steps.
pub trait TaskMap: Send + Sync {
    /// Number of joint positions `n` (the joint state has `2 n` entries).
    fn joint_position_dim(&self) -> usize;

    /// Number of task positions `m` (the task state has `2 m` entries).
    fn task_position_dim(&self) -> usize;

    /// Names of the task position coordinates (`x, y, z` for an end-effector position).
    fn task_names(&self) -> Vec<String> {
        (1..=self.task_position_dim())
            .map(|k| format!("x{k}"))
            .collect()
    }

    /// Map `joint_state` (`2 n` long) to `task_state` (`2 m` long). When `jacobian` is
    /// given (`2m × 2n`), it receives `∂task_state/∂joint_state`.
    fn map(&self, joint_state: &[f64], task_state: &mut [f64], jacobian: Option<&mut DMatrix<f64>>);
}
