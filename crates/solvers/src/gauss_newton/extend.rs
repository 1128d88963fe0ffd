//! Extension of an accepted step whose gain ratio `ρ` exceeds 1.5: the true cost is
//! flatter than the model along `Δ` (the hinges' curvature, which Gauss-Newton leaves
//! out), so the minimum of the parabola through `f(0)`, `gᵀΔ` and `f(Δ)` may lie
//! further on.

use super::state::Solve;

/// Gain ratio above which an accepted step is extended along its direction.
const EXTRAPOLATE: f64 = 1.5;
/// Longest extension of a step, as a multiple of it.
const MAX_EXTRAPOLATION: f64 = 8.0;

impl Solve<'_> {
    /// The cost of the point to accept after a lower trial (cost `trial_cost`, gain
    /// ratio `rho`): the trial's, or the extension's when that is lower (then it is
    /// the trial point).
    pub(super) fn extend(&mut self, trial_cost: f64, rho: f64) -> f64 {
        if rho <= EXTRAPOLATE {
            return trial_cost;
        }
        let slope = self.slope();
        let curv = trial_cost - self.cost - slope;
        if curv <= 0.0 {
            return trial_cost;
        }
        let alpha = (-slope / (2.0 * curv)).min(MAX_EXTRAPOLATION);
        if alpha <= 1.0 {
            return trial_cost;
        }
        for ((t, xi), s) in self.ext.iter_mut().zip(self.x.iter()).zip(&self.step) {
            *t = xi + alpha * s;
        }
        let le = self.lin_ext.get_or_insert_with(|| self.lin.clone());
        let c = le.evaluate(self.graph, &self.ext, None, true);
        if c < trial_cost {
            std::mem::swap(&mut self.trial, &mut self.ext);
            std::mem::swap(&mut self.lin_trial, le);
            return c;
        }
        trial_cost
    }
}
