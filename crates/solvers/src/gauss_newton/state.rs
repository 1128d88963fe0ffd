//! [`Solve`]: the state of one `gauss-newton` solve and its iteration, in the shape of
//! GTSAM's `LevenbergMarquardtOptimizer`: [`Solve::iterate`] linearises at the iterate
//! and tries dampings ([`Solve::try_damping`]) until a point is accepted
//! ([`Solve::accept`]) or the solve stops. The damping `λ` and its updates live in one
//! [`Nielsen`].

use clamp_api::{FactorGraph, Result, Termination};
use nalgebra::DMatrix;

use super::acceleration::GeodesicAcceleration;
use super::one_sided::OneSidedStep;
use super::{has_curved_factors, Damping, GaussNewtonParams};
use crate::damping::{Nielsen, DIAGONAL_FLOOR};
use crate::linear::NormalEquations;
use crate::linearize::Linearization;

/// Gain ratio from which a step's model counts as good.
const GOOD_MODEL: f64 = 0.75;
/// Share of a good step's model decrease taken by the damping above which the damping,
/// not the model, holds the solve back ([`Solve::damping_share`]).
const DAMPING_LIMITED: f64 = 0.1;
/// Extra shrink of `λ` after such a step, beyond Nielsen's factor: on fine grids the
/// Marquardt metric grows like `N³` and `λ/3` per step leaves the smooth deformations
/// damped for several iterations (the anchor problem at N = 800: the gap halved per
/// step at `ρ ≈ 1`, the damping's share growing from 0.1 to 0.55).
const DAMPING_LIMITED_SHRINK: f64 = 0.1;

/// A point accepted by a trial: its cost, the model's decrease for the step taken, the
/// gain ratio, whether the step was backtracked, and whether it was below the step
/// tolerance.
pub(super) struct Accepted {
    pub(super) cost: f64,
    pub(super) predicted: f64,
    pub(super) rho: f64,
    pub(super) backtracked: bool,
    pub(super) small: bool,
}

/// What one trial at the current damping found.
enum Trial {
    /// A new iterate.
    Accepted(Accepted),
    /// Solve again at the same damping (the one-sided model has grown).
    Retry,
    /// No lower point along the step; `small`: the step was below the tolerance.
    Rejected { small: bool },
}

/// One solve: the problem, the iterate and its linearisation, the trial points and the
/// damping.
pub(super) struct Solve<'a> {
    pub(super) graph: &'a FactorGraph,
    pub(super) params: &'a GaussNewtonParams,
    pub(super) ne: NormalEquations,
    /// The linearisation at the iterate and at the trial point: a trial is evaluated
    /// with its Jacobians, so an accepted one needs no second evaluation.
    pub(super) lin: Linearization,
    pub(super) lin_trial: Linearization,
    /// The extension's and backtrack's, made when first needed.
    pub(super) lin_ext: Option<Linearization>,
    pub(super) accel: Option<GeodesicAcceleration>,
    pub(super) one_sided: Option<OneSidedStep>,
    /// Whether the system holds the assembly at the iterate already.
    assembled: bool,
    /// Whether the factorisation and `step` still hold the last Gauss-Newton step.
    pub(super) reuse_step: bool,
    pub(super) x: DMatrix<f64>,
    pub(super) trial: DMatrix<f64>,
    pub(super) ext: DMatrix<f64>,
    pub(super) step: Vec<f64>,
    pub(super) cost: f64,
    costs: Vec<f64>,
    pub(super) damping: Nielsen,
    /// Whether a damping-limited good step shrinks `λ` further ([`DAMPING_LIMITED`]):
    /// on graphs of affine and hinge factors only. Curved residuals (forward kinematics)
    /// keep Nielsen's factor: there the model's range is what a small `λ` overshoots
    /// (measured: the whole arm's warm start for `clarabel-sqp` ended where the SQP crept).
    shrink_when_limited: bool,
    pub(super) iterations: usize,
}

/// Factor the assembled system at the damping of `damping`, raising it until the
/// factorisation succeeds.
pub(super) fn factor_damped(
    ne: &mut NormalEquations,
    damping: &mut Nielsen,
) -> std::result::Result<(), Termination> {
    while !ne.factor(damping.lambda, DIAGONAL_FLOOR) {
        if !damping.rejected() {
            return Err(Termination::NumericalFailure(
                "the normal equations are not positive definite".into(),
            ));
        }
    }
    Ok(())
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

impl<'a> Solve<'a> {
    /// Set up the solve of `graph` from `initial` (checked by the caller).
    pub(super) fn new(
        graph: &'a FactorGraph,
        params: &'a GaussNewtonParams,
        initial: &DMatrix<f64>,
    ) -> Result<Self> {
        let mask = vec![true; graph.factors.len()];
        let ne = NormalEquations::new(graph, mask)?;
        let mut lin = Linearization::new(graph);
        let cost = lin.evaluate(graph, initial, None, true);
        // Copies hold the affine factors' constant Jacobians already.
        let lin_trial = lin.clone();
        let mut solve = Solve {
            graph,
            params,
            accel: params
                .acceleration
                .applies_to(graph)
                .then(|| GeodesicAcceleration::new(graph)),
            one_sided: params
                .hinge_retry
                .then(|| OneSidedStep::new(graph, ne.size())),
            step: vec![0.0; ne.size()],
            ne,
            lin,
            lin_trial,
            lin_ext: None,
            assembled: false,
            reuse_step: false,
            x: initial.clone(),
            trial: initial.clone(),
            ext: initial.clone(),
            cost,
            costs: vec![cost],
            damping: Nielsen::new(params.initial_damping, params.damping_factor),
            shrink_when_limited: !has_curved_factors(graph),
            iterations: 0,
        };
        if params.damping == Damping::Variance {
            solve.set_variance_metric();
        }
        Ok(solve)
    }

    /// Damp with the marginal variances of the unknowns under the affine factors
    /// ([`Damping::Variance`]): one assembly makes the affine factors' blocks, whose
    /// factorisation gives them.
    fn set_variance_metric(&mut self) {
        self.ne.assemble(self.graph, &self.lin);
        let k = self.graph.num_states as f64;
        let metric = self
            .ne
            .affine_variances()
            .map(|v| v.iter().map(|s| 1.0 / (k * s)).collect());
        self.ne.set_damping_metric(metric);
        self.assembled = true;
    }

    /// Iterate until the solve stops.
    pub(super) fn run(&mut self) -> Termination {
        loop {
            if let Err(t) = self.iterate() {
                return t;
            }
        }
    }

    /// The iterate, the iteration count and the cost history.
    pub(super) fn finish(self) -> (DMatrix<f64>, usize, Vec<f64>) {
        (self.x, self.iterations, self.costs)
    }

    /// One iteration: assemble the system at the iterate, then try dampings until a
    /// point is accepted (`Ok`) or the solve stops (`Err`, with why).
    fn iterate(&mut self) -> std::result::Result<(), Termination> {
        if !self.cost.is_finite() {
            return Err(Termination::NumericalFailure(
                "the cost is not finite".into(),
            ));
        }
        if !std::mem::take(&mut self.assembled) {
            self.ne.assemble(self.graph, &self.lin);
        }
        if let Some(o) = self.one_sided.as_mut() {
            o.model.reset(self.graph, &self.lin);
            o.moved = false;
        }
        loop {
            if self.iterations >= self.params.max_iterations {
                return Err(Termination::MaxIterations);
            }
            self.iterations += 1;
            if let Some(o) = self.one_sided.as_mut() {
                o.back_to_gauss_newton(self.graph, &self.lin, &mut self.ne);
            }
            match self.try_damping()? {
                Trial::Accepted(a) => return self.accept(a),
                Trial::Retry => {}
                Trial::Rejected { small: true } => return Err(self.stalled()),
                Trial::Rejected { small: false } => {
                    if !self.damping.rejected() {
                        return Err(Termination::DampingLimit);
                    }
                }
            }
        }
    }

    /// Solve for the step at the current damping (or keep the last one, when it still
    /// holds), refined by the one-sided model and the geodesic acceleration when on;
    /// returns the model's decrease along it.
    fn solve_step(&mut self) -> std::result::Result<f64, Termination> {
        if !std::mem::take(&mut self.reuse_step) {
            factor_damped(&mut self.ne, &mut self.damping)?;
            self.ne.solve_step(&mut self.step);
        }
        // The gain ratio compares with the model's decrease along the plain step (as
        // Transtrum & Sethna do): the bent one is not the model's minimiser.
        let mut predicted =
            self.ne
                .predicted_decrease(&self.step, self.damping.lambda, DIAGONAL_FLOOR);
        if let Some(o) = self.one_sided.as_mut().filter(|o| !o.model.is_empty()) {
            predicted = o.solve(
                self.graph,
                &self.lin,
                &mut self.ne,
                &mut self.step,
                &mut self.damping,
            )?;
        }
        if !norm(&self.step).is_finite() {
            return Err(Termination::NumericalFailure(
                "the step is not finite".into(),
            ));
        }
        if let Some(a) = self.accel.as_mut() {
            a.bend(self.graph, &mut self.ne, &self.lin, &self.x, &mut self.step);
        }
        Ok(predicted)
    }

    /// One trial at the current damping: the step, the cost at its end, and what the
    /// refinements make of it.
    fn try_damping(&mut self) -> std::result::Result<Trial, Termination> {
        let predicted = self.solve_step()?;
        let step_norm = norm(&self.step);
        for ((t, xi), s) in self.trial.iter_mut().zip(self.x.iter()).zip(&self.step) {
            *t = xi + s;
        }
        let tol = self.params.step_tolerance;
        let small = step_norm <= tol * (norm(self.x.as_slice()) + tol);
        let trial_cost = self.lin_trial.evaluate(self.graph, &self.trial, None, true);
        let rho = (self.cost - trial_cost) / predicted;
        let lower = trial_cost.is_finite() && trial_cost <= self.cost;
        if !lower && !small && self.one_sided.is_some() && self.widen_one_sided() {
            return Ok(Trial::Retry);
        }
        if lower {
            return Ok(Trial::Accepted(Accepted {
                cost: self.extend(trial_cost, rho),
                predicted,
                rho,
                backtracked: false,
                small,
            }));
        }
        if !small && self.iterations < self.params.max_iterations && self.slope() < 0.0 {
            self.iterations += 1;
            if let Some(a) = self.backtrack(trial_cost, small) {
                return Ok(Trial::Accepted(a));
            }
        }
        Ok(Trial::Rejected { small })
    }

    /// Move to the accepted point; stop (`Err`) when the stopping rule holds.
    fn accept(&mut self, a: Accepted) -> std::result::Result<(), Termination> {
        std::mem::swap(&mut self.x, &mut self.trial);
        std::mem::swap(&mut self.lin, &mut self.lin_trial);
        if self.one_sided.is_some() {
            // The next step starts from Gauss-Newton's model again.
            self.lin.forget_arguments();
            self.lin_trial.forget_arguments();
            if let Some(l) = self.lin_ext.as_mut() {
                l.forget_arguments();
            }
        }
        let decrease = (self.cost - a.cost) / self.cost.max(f64::MIN_POSITIVE);
        self.cost = a.cost;
        self.costs.push(a.cost);
        // A backtracked step keeps its damping (raised already).
        if a.backtracked {
            self.damping.kept();
        } else {
            let limited = self.shrink_when_limited
                && a.rho >= GOOD_MODEL
                && self.damping_share() > DAMPING_LIMITED;
            self.damping.accepted(a.rho);
            if limited {
                self.damping.lambda *= DAMPING_LIMITED_SHRINK;
            }
        }
        // Both the actual and the model's decrease must be small: near the minimum with
        // ρ > 1 (the hinges' curvature left out) the model converges before the cost
        // does, and stopping on it alone left 1.4e-5 of the cost on the growth scene.
        // A backtracked step says nothing about convergence.
        let modelled = a.predicted / self.cost.max(f64::MIN_POSITIVE);
        let tol = self.params.relative_tolerance;
        if !a.backtracked && decrease < tol && modelled < tol {
            return Err(Termination::RelativeDecrease);
        }
        if a.small {
            return Err(Termination::SmallStep);
        }
        Ok(())
    }

    /// The share of the step's model decrease that the damping took, `λΔᵀDΔ / (−gᵀΔ)`
    /// (`(JᵀJ + λD)Δ = −g`, so `−gᵀΔ = ΔᵀJᵀJΔ + λΔᵀDΔ`): near 1 the damping, not the
    /// model, shortened the step.
    fn damping_share(&self) -> f64 {
        let damped = self.damping.lambda * self.ne.damped_norm(&self.step, DIAGONAL_FLOOR);
        let total = -self.ne.directional_derivative(&self.step);
        if total > 0.0 {
            damped / total
        } else {
            0.0
        }
    }

    /// Why the solve stops after a rejected step below the step tolerance: converged
    /// ([`Termination::SmallStep`]) when the undamped model at the iterate promises no
    /// more than the relative tolerance (rounding keeps the last digits from falling),
    /// else [`Termination::DampingLimit`]: the damping shrank the steps to nothing
    /// without finding a lower cost where the model promised one (a factor whose
    /// Jacobian does not match its residual).
    fn stalled(&mut self) -> Termination {
        if let Some(o) = self.one_sided.as_mut() {
            o.back_to_gauss_newton(self.graph, &self.lin, &mut self.ne);
        }
        let mut undamped = Nielsen::new(0.0, self.params.damping_factor);
        if factor_damped(&mut self.ne, &mut undamped).is_err() {
            return Termination::DampingLimit;
        }
        self.ne.solve_step(&mut self.step);
        let promised = self
            .ne
            .predicted_decrease(&self.step, undamped.lambda, DIAGONAL_FLOOR);
        if promised <= self.params.relative_tolerance * self.cost.abs() {
            Termination::SmallStep
        } else {
            Termination::DampingLimit
        }
    }

    /// The cost's slope along the step at the iterate.
    pub(super) fn slope(&self) -> f64 {
        match &self.one_sided {
            Some(o) => o.slope(&self.ne, &self.step),
            None => self.ne.directional_derivative(&self.step),
        }
    }
}
