//! Backtracking along a rejected step before damping more: the step usually points the
//! right way but runs into an obstacle the model did not see (its hinge rows were
//! inactive), and raising `λ` costs a factorisation and shrinks the step by far more
//! than needed, then takes many iterations to shrink back.

use super::state::{Accepted, Solve};

/// Shortest and longest backtrack along a rejected step, as a fraction of it.
const MIN_BACKTRACK: f64 = 0.1;
const MAX_BACKTRACK: f64 = 0.5;
/// Sufficient decrease (Armijo) of a backtracked step, as a fraction of its slope.
const ARMIJO: f64 = 1e-4;
/// Factor on `λ` after a backtracked step (the full step was too long: damp a little
/// more, far less than after a rejection). Measured on the whole-arm bench: 1 → 51
/// iterations, 2 → 39, 4 → 67.
const BACKTRACK_DAMPING: f64 = 2.0;

impl Solve<'_> {
    /// Try the rejected step (whose end cost `trial_cost`) shorter: at the minimum of the
    /// parabola through `f(0)`, `gᵀΔ` and `f(Δ)`, clamped to `[0.1, 0.5]` of it, accepted
    /// on sufficient decrease, with `λ` doubled. `None`: not lower enough.
    pub(super) fn backtrack(&mut self, trial_cost: f64, small: bool) -> Option<Accepted> {
        let slope = self.slope();
        // ΔᵀJᵀJΔ of the assembled model.
        let quad = self.ne.quadratic_form(&self.step, 0.0, 0.0);
        let curv = trial_cost - self.cost - slope;
        let alpha = if trial_cost.is_finite() && curv > 0.0 {
            (-slope / (2.0 * curv)).clamp(MIN_BACKTRACK, MAX_BACKTRACK)
        } else {
            MIN_BACKTRACK
        };
        for ((t, xi), s) in self.ext.iter_mut().zip(self.x.iter()).zip(&self.step) {
            *t = xi + alpha * s;
        }
        let le = self.lin_ext.get_or_insert_with(|| self.lin.clone());
        let c = le.evaluate(self.graph, &self.ext, None, true);
        if !(c.is_finite() && c <= self.cost + ARMIJO * alpha * slope) {
            return None;
        }
        // The model's decrease along αΔ.
        let predicted = -alpha * slope - 0.5 * alpha * alpha * quad;
        std::mem::swap(&mut self.trial, &mut self.ext);
        std::mem::swap(&mut self.lin_trial, le);
        self.damping.lambda *= BACKTRACK_DAMPING;
        Some(Accepted {
            cost: c,
            predicted,
            rho: (self.cost - c) / predicted,
            backtracked: true,
            small,
        })
    }
}
