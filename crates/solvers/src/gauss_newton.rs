//! The `gauss-newton` solver: Levenberg-Marquardt on the sparse normal equations, with
//! the symbolic Cholesky analysis done once per problem ([`NormalEquations`]), Nielsen's
//! damping update on the gain ratio `ρ`, and an extension of a step along its direction
//! when the cost falls much faster than the model predicted (`ρ > 1.5`: the hinges'
//! curvature, which Gauss-Newton leaves out, makes the true cost flatter).

use std::time::Instant;

use clamp_api::registry::{Builder, ParamDefault, ParamSpec, ParamType, Params, Plugin};
use clamp_api::{FactorGraph, MapSolver, Result, Solution, SolveReport, Termination};
use nalgebra::DMatrix;

use crate::acceleration::GeodesicAcceleration;
use crate::check::check_initial;
use crate::linearize::Linearization;
use crate::normal::NormalEquations;
use crate::one_sided::OneSided;

/// Parameters of [`GaussNewton`].
#[derive(Debug, Clone, PartialEq)]
pub struct GaussNewtonParams {
    /// Iteration limit, counting rejected trial steps (default 100).
    pub max_iterations: usize,
    /// Stop when an accepted step lowers the cost, or the Gauss-Newton model predicted it
    /// to lower the cost, by less than this fraction (default 1e-5).
    pub relative_tolerance: f64,
    /// Stop when `‖Δ‖ ≤ tol · (‖x‖ + tol)` (default 1e-10).
    pub step_tolerance: f64,
    /// Initial damping `λ`, relative to the damping metric (default 1e-8).
    pub initial_damping: f64,
    /// Factor `ν` by which `λ` grows after a rejected step; it doubles with every further
    /// rejection in a row. After an accepted step with gain ratio `ρ`, `λ` is scaled by
    /// `max(1/3, 1 − (2ρ − 1)³)` (Nielsen's rule) and `ν` reset (default 10).
    pub damping_factor: f64,
    /// When to bend each step by its geodesic acceleration (one more residual
    /// evaluation of the nonlinear factors per iteration; default
    /// [`Acceleration::Auto`]).
    pub acceleration: Acceleration,
    /// The metric `D` of the damping `λ D` (default [`Damping::Marquardt`]).
    pub damping: Damping,
    /// After a rejected step, model the hinge rows it ran into one-sided
    /// ([`clamp_api::Factor::hinge_arguments`]) and solve again at the same damping
    /// before backtracking or damping more (default `false`).
    pub hinge_retry: bool,
}

/// The metric `D` of the Levenberg-Marquardt damping `λ D` of [`GaussNewton`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Damping {
    /// `D_i = 1 / (K σ_i²)`, `σ_i²` the marginal variance of unknown `i` under the
    /// affine factors alone (the prior and the quadratic events), `K` the number of
    /// states: `λ ΔᵀDΔ` is `λ` times the mean squared step in prior standard
    /// deviations, the same for a trajectory however finely it is discretised. Falls
    /// back to [`Damping::Marquardt`] when those factors' normal equations are not
    /// block tridiagonal or not positive definite. Costs a factorisation and the
    /// inverse's diagonal blocks per solve. Alone it lets long steps swing the path
    /// through obstacles none of whose rows were on (N = 800: 33 iterations); with
    /// [`GaussNewtonParams::hinge_retry`] the iteration counts are nearly flat in `N`.
    Variance,
    /// Marquardt's `D = diag(JᵀJ)` (the default). The prior's diagonal grows like
    /// `N³` (its precision between neighbouring states), so a given `λ` damps the
    /// smooth deformations of the path ever more as `N` grows: on the growth bench 15
    /// iterations at N = 800 against 11 at N = 100.
    Marquardt,
}

/// When [`GaussNewton`] bends its steps by their geodesic acceleration
/// (Transtrum & Sethna's second-order correction, `crate::acceleration`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Acceleration {
    /// When the graph has a nonlinear factor that is not a hinge: residuals that curve
    /// smoothly (an arm's forward kinematics). A hinge on the task-space point curves
    /// only at obstacle edges, where its rows switch on and off; there the bend costs
    /// iterations (measured: 13 instead of 11 at N = 100) as well as the evaluation.
    Auto,
    /// Always.
    On,
    /// Never: plain Levenberg-Marquardt steps.
    Off,
}

impl Acceleration {
    /// Whether to bend the steps of `graph`.
    pub fn applies_to(self, graph: &FactorGraph) -> bool {
        match self {
            Acceleration::On => true,
            Acceleration::Off => false,
            Acceleration::Auto => graph
                .factors
                .iter()
                .any(|f| !f.is_linear() && !f.zero_rows_are_inactive()),
        }
    }
}

impl Default for GaussNewtonParams {
    fn default() -> Self {
        GaussNewtonParams {
            max_iterations: 100,
            relative_tolerance: 1e-5,
            step_tolerance: 1e-10,
            initial_damping: 1e-8,
            damping_factor: 10.0,
            acceleration: Acceleration::Auto,
            damping: Damping::Marquardt,
            hinge_retry: false,
        }
    }
}

const PARAMS: &[ParamSpec] = &[
    ParamSpec::new(
        "max_iterations",
        ParamType::Int,
        ParamDefault::Int(100),
        "iteration limit, counting rejected trial steps",
    ),
    ParamSpec::new(
        "relative_tolerance",
        ParamType::Float,
        ParamDefault::Float(1e-5),
        "stop when a step lowers the cost (actual or predicted) by less than this fraction",
    ),
    ParamSpec::new(
        "step_tolerance",
        ParamType::Float,
        ParamDefault::Float(1e-10),
        "stop when |step| <= tol (|x| + tol)",
    ),
    ParamSpec::new(
        "initial_damping",
        ParamType::Float,
        ParamDefault::Float(1e-8),
        "initial Levenberg-Marquardt damping, relative to the damping metric (>= 0)",
    ),
    ParamSpec::new(
        "damping_factor",
        ParamType::Float,
        ParamDefault::Float(10.0),
        "damping grows by this after a rejected step, doubling while rejections continue (> 1)",
    ),
    ParamSpec::new(
        "acceleration",
        ParamType::Choice(&["auto", "on", "off"]),
        ParamDefault::Str("auto"),
        "bend each step by its geodesic acceleration: auto = when a nonlinear factor other than a hinge is present",
    ),
    ParamSpec::new(
        "damping",
        ParamType::Choice(&["variance", "marquardt"]),
        ParamDefault::Str("marquardt"),
        "metric of the damping: marquardt = diag(JtJ); variance = the prior's marginal variances (the same for any N)",
    ),
    ParamSpec::new(
        "hinge_retry",
        ParamType::Bool,
        ParamDefault::Bool(false),
        "after a rejected step, model the hinge rows it ran into one-sided and solve again at the same damping",
    ),
];

/// Levenberg-Marquardt Gauss-Newton with faer's sparse Cholesky.
#[derive(Debug, Clone, Default)]
pub struct GaussNewton {
    /// Its parameters.
    pub params: GaussNewtonParams,
}

fn build(p: &Params) -> Result<Box<dyn MapSolver>> {
    let damping_factor = crate::check::damping_factor(p)?;
    Ok(Box::new(GaussNewton {
        params: GaussNewtonParams {
            max_iterations: p.usize("max_iterations")?,
            relative_tolerance: p.non_negative("relative_tolerance")?,
            step_tolerance: p.non_negative("step_tolerance")?,
            initial_damping: p.non_negative("initial_damping")?,
            damping_factor,
            acceleration: match p.str("acceleration")? {
                "on" => Acceleration::On,
                "off" => Acceleration::Off,
                _ => Acceleration::Auto,
            },
            damping: match p.str("damping")? {
                "variance" => Damping::Variance,
                _ => Damping::Marquardt,
            },
            hinge_retry: p.bool("hinge_retry")?,
        },
    }))
}

inventory::submit! {
    Plugin::new(
        "gauss-newton",
        "Levenberg-Marquardt Gauss-Newton on the sparse normal equations (faer Cholesky)",
        PARAMS,
        Builder::Solver(build),
    )
}

/// Largest damping tried before giving up on a step.
const MAX_DAMPING: f64 = 1e16;
/// Damping used when a factorisation fails at zero damping.
const MIN_RETRY_DAMPING: f64 = 1e-9;
/// Floor of the diagonal in the Marquardt damping (a state no factor reads still moves
/// nowhere, but stays positive definite).
const DIAGONAL_FLOOR: f64 = 1e-12;
/// Gain ratio above which an accepted step is extended along its direction.
const EXTRAPOLATE: f64 = 1.5;
/// Longest extension of a step, as a multiple of it.
const MAX_EXTRAPOLATION: f64 = 8.0;
/// Shortest and longest backtrack along a rejected step, as a fraction of it.
const MIN_BACKTRACK: f64 = 0.1;
const MAX_BACKTRACK: f64 = 0.5;
/// Sufficient decrease (Armijo) of a backtracked step, as a fraction of its slope.
const ARMIJO: f64 = 1e-4;
/// Factor on `λ` after a backtracked step (the full step was too long: damp a little
/// more, far less than after a rejection). Measured on the whole-arm bench: 1 → 51
/// iterations, 2 → 39, 4 → 67.
const BACKTRACK_DAMPING: f64 = 2.0;

/// Most switches of the one-sided model's piece in one step (the growth bench: 2, 3 and
/// 8 take about as long; the later steps correct what is left).
const MAX_PIECES: usize = 3;

/// Factor the assembled system with damping `lambda`, raising it (by `nu`, which
/// doubles) until the factorisation succeeds.
fn factor_damped(ne: &mut NormalEquations, lambda: &mut f64, nu: &mut f64) -> Option<Termination> {
    while !ne.factor(*lambda, DIAGONAL_FLOOR) {
        *lambda = (*lambda * *nu).max(MIN_RETRY_DAMPING);
        *nu *= 2.0;
        if *lambda > MAX_DAMPING {
            return Some(Termination::NumericalFailure(
                "the normal equations are not positive definite".into(),
            ));
        }
    }
    None
}

/// Buffers of the one-sided steps of one solve.
struct OneSidedStep {
    model: OneSided,
    /// The gradient at the iterate, kept when the assembly moves to another piece.
    gradient: Vec<f64>,
    current: Vec<f64>,
    direction: Vec<f64>,
    /// Whether the assembly holds another piece than Gauss-Newton's at the iterate.
    moved: bool,
}

impl OneSidedStep {
    fn new(n: usize) -> Self {
        OneSidedStep {
            model: OneSided::new(),
            gradient: vec![0.0; n],
            current: vec![0.0; n],
            direction: vec![0.0; n],
            moved: false,
        }
    }

    /// Turn the Gauss-Newton step in `step` (solved with the factorisation in `ne`)
    /// into the damped minimiser of the one-sided model of the modelled hinges, and
    /// return that model's decrease along it.
    #[allow(clippy::too_many_arguments)]
    fn solve(
        &mut self,
        graph: &FactorGraph,
        lin: &Linearization,
        ne: &mut NormalEquations,
        step: &mut [f64],
        lambda: &mut f64,
        nu: &mut f64,
    ) -> Result<f64, Termination> {
        let m = &mut self.model;
        if !self.moved {
            self.gradient.copy_from_slice(ne.gradient());
        }
        self.current.iter_mut().for_each(|v| *v = 0.0);
        for pass in 0.. {
            m.aim(graph, lin, step);
            for ((d, s), c) in self.direction.iter_mut().zip(&*step).zip(&self.current) {
                *d = s - c;
            }
            let t = m.search(ne.quadratic_form(&self.direction, *lambda, DIAGONAL_FLOOR));
            for (c, d) in self.current.iter_mut().zip(&self.direction) {
                *c += t * d;
            }
            if m.advance(t) == 0 || pass == MAX_PIECES {
                break;
            }
            // Only the rows that switch change the assembly.
            m.switch(|k, on, off| ne.switch_rows(graph, lin, k, on, off));
            self.moved = true;
            if let Some(t) = factor_damped(ne, lambda, nu) {
                return Err(t);
            }
            ne.solve_step(step);
        }
        step.copy_from_slice(&self.current);
        Ok(ne.model_decrease(step) + m.correction(lin))
    }

    /// The cost's slope along `step` at the iterate.
    fn slope(&self, ne: &NormalEquations, step: &[f64]) -> f64 {
        if self.moved {
            self.gradient.iter().zip(step).map(|(g, s)| g * s).sum()
        } else {
            ne.directional_derivative(step)
        }
    }
}

/// The cost's slope along `step` at the iterate.
fn slope(one_sided: &Option<OneSidedStep>, ne: &NormalEquations, step: &[f64]) -> f64 {
    match one_sided {
        Some(o) => o.slope(ne, step),
        None => ne.directional_derivative(step),
    }
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

impl MapSolver for GaussNewton {
    fn solve(&self, graph: &FactorGraph, initial: &DMatrix<f64>) -> Result<Solution> {
        check_initial(graph, initial)?;
        let start = Instant::now();
        let p = &self.params;
        let mask = vec![true; graph.factors.len()];
        let mut ne = NormalEquations::new(graph, mask)?;
        // The linearisation at the iterate and at the trial point: a trial is evaluated
        // with its Jacobians, so an accepted one needs no second evaluation.
        let mut lin = Linearization::new(graph);
        let mut accel = p
            .acceleration
            .applies_to(graph)
            .then(|| GeodesicAcceleration::new(graph));
        let mut one_sided = p.hinge_retry.then(|| OneSidedStep::new(ne.size()));
        let mut new_rows = vec![false; graph.factors.len()];
        // Whether the system holds the assembly at the iterate already, and whether its
        // factorisation and `step` still hold the last Gauss-Newton step.
        let mut assembled = false;
        let mut reuse_step = false;
        let mut ext = initial.clone();
        let mut x = initial.clone();
        let mut trial = initial.clone();
        let mut step = vec![0.0; ne.size()];
        let mut cost = lin.evaluate(graph, &x, None, true);
        // Copies hold the affine factors' constant Jacobians already.
        let mut lin_trial = lin.clone();
        // The extension's and backtrack's, made when first needed.
        let mut lin_ext: Option<Linearization> = None;
        if p.damping == Damping::Variance {
            // One assembly makes the affine factors' blocks; the marginal variances of
            // the unknowns under them set the metric.
            ne.assemble(graph, &lin);
            let k = graph.num_states as f64;
            let metric = ne
                .affine_variances()
                .map(|v| v.iter().map(|s| 1.0 / (k * s)).collect());
            ne.set_damping_metric(metric);
            assembled = true;
        }
        let mut costs = vec![cost];
        let mut lambda = p.initial_damping;
        // Nielsen's growth factor of the damping after a rejected step.
        let mut nu = p.damping_factor;
        let mut iterations = 0;
        let termination = 'outer: loop {
            if !cost.is_finite() {
                break Termination::NumericalFailure("the cost is not finite".into());
            }
            if !assembled {
                ne.assemble(graph, &lin);
            }
            assembled = false;
            if let Some(o) = one_sided.as_mut() {
                o.model.reset(graph, &lin);
                o.moved = false;
            }
            loop {
                if iterations >= p.max_iterations {
                    break 'outer Termination::MaxIterations;
                }
                iterations += 1;
                if let Some(o) = one_sided.as_mut() {
                    if o.moved {
                        // Back to Gauss-Newton's piece at the iterate.
                        ne.assemble(graph, &lin);
                        o.moved = false;
                    }
                    o.model.reset(graph, &lin);
                }
                if !std::mem::take(&mut reuse_step) {
                    if let Some(t) = factor_damped(&mut ne, &mut lambda, &mut nu) {
                        break 'outer t;
                    }
                    ne.solve_step(&mut step);
                }
                // The gain ratio compares with the model's decrease along the plain step
                // (as Transtrum & Sethna do): the bent one is not the model's minimiser.
                let mut predicted = ne.predicted_decrease(&step, lambda, DIAGONAL_FLOOR);
                if let Some(o) = one_sided.as_mut().filter(|o| !o.model.is_empty()) {
                    match o.solve(graph, &lin, &mut ne, &mut step, &mut lambda, &mut nu) {
                        Ok(decrease) => predicted = decrease,
                        Err(t) => break 'outer t,
                    }
                }
                if !norm(&step).is_finite() {
                    break 'outer Termination::NumericalFailure("the step is not finite".into());
                }
                if let Some(a) = accel.as_mut() {
                    a.bend(graph, &mut ne, &lin, &x, &mut step);
                }
                let step_norm = norm(&step);
                for ((t, xi), s) in trial.iter_mut().zip(x.iter()).zip(&step) {
                    *t = xi + s;
                }
                let small = step_norm <= p.step_tolerance * (norm(x.as_slice()) + p.step_tolerance);
                let trial_cost = lin_trial.evaluate(graph, &trial, None, true);
                let rho = (cost - trial_cost) / predicted;
                // The cost taken, the model's decrease for the step taken, its gain ratio,
                // and whether it was backtracked, when a point is accepted.
                let mut accepted = None;
                let lower = trial_cost.is_finite() && trial_cost <= cost;
                if let Some(o) = one_sided.as_mut().filter(|_| !lower && !small) {
                    // The hinges the step ran into join the model, one-sided, and the
                    // step is solved again at the same damping: a long step into an
                    // obstacle none of whose rows were on is otherwise cut by raising λ,
                    // which then takes many iterations to fall again.
                    let mut any = false;
                    for (k, new) in new_rows.iter_mut().enumerate() {
                        *new = lin_trial.active_rows(k).is_some_and(|r| !r.is_empty())
                            && lin.want_arguments(k);
                        if *new {
                            lin_trial.want_arguments(k);
                            if let Some(l) = lin_ext.as_mut() {
                                l.want_arguments(k);
                            }
                            any = true;
                        }
                    }
                    if any {
                        lin.evaluate(graph, &x, Some(&new_rows), true);
                        // The rejected step is Gauss-Newton's at this damping unless it
                        // was bent or came from another piece: then solve it again.
                        reuse_step = !o.moved && accel.is_none();
                        continue;
                    }
                }
                if lower {
                    let mut trial_cost = trial_cost;
                    if rho > EXTRAPOLATE {
                        // The true cost is flatter than the model along Δ (the hinges'
                        // curvature, which Gauss-Newton leaves out): go to the minimum of
                        // the parabola through cost(0), its slope gᵀΔ and cost(Δ).
                        let slope = slope(&one_sided, &ne, &step);
                        let curv = trial_cost - cost - slope;
                        if curv > 0.0 {
                            let alpha = (-slope / (2.0 * curv)).min(MAX_EXTRAPOLATION);
                            if alpha > 1.0 {
                                for ((t, xi), s) in ext.iter_mut().zip(x.iter()).zip(&step) {
                                    *t = xi + alpha * s;
                                }
                                let le = lin_ext.get_or_insert_with(|| lin.clone());
                                let c = le.evaluate(graph, &ext, None, true);
                                if c < trial_cost {
                                    trial_cost = c;
                                    std::mem::swap(&mut trial, &mut ext);
                                    std::mem::swap(&mut lin_trial, le);
                                }
                            }
                        }
                    }
                    accepted = Some((trial_cost, predicted, rho, false));
                } else if !small
                    && iterations < p.max_iterations
                    && slope(&one_sided, &ne, &step) < 0.0
                {
                    // Backtrack along the rejected direction before damping more: the
                    // step is usually right but too long (it ran into an obstacle the
                    // model did not see), and raising λ costs a factorisation and
                    // shrinks the step by far more than needed.
                    iterations += 1;
                    let slope = slope(&one_sided, &ne, &step);
                    // ΔᵀJᵀJΔ of the assembled model.
                    let quad = ne.quadratic_form(&step, 0.0, 0.0);
                    let curv = trial_cost - cost - slope;
                    let alpha = if trial_cost.is_finite() && curv > 0.0 {
                        (-slope / (2.0 * curv)).clamp(MIN_BACKTRACK, MAX_BACKTRACK)
                    } else {
                        MIN_BACKTRACK
                    };
                    for ((t, xi), s) in ext.iter_mut().zip(x.iter()).zip(&step) {
                        *t = xi + alpha * s;
                    }
                    let le = lin_ext.get_or_insert_with(|| lin.clone());
                    let c = le.evaluate(graph, &ext, None, true);
                    if c.is_finite() && c <= cost + ARMIJO * alpha * slope {
                        // The model's decrease along αΔ.
                        let pa = -alpha * slope - 0.5 * alpha * alpha * quad;
                        std::mem::swap(&mut trial, &mut ext);
                        std::mem::swap(&mut lin_trial, le);
                        accepted = Some((c, pa, (cost - c) / pa, true));
                        lambda *= BACKTRACK_DAMPING;
                    }
                }
                if let Some((trial_cost, predicted, rho, backtracked)) = accepted {
                    std::mem::swap(&mut x, &mut trial);
                    std::mem::swap(&mut lin, &mut lin_trial);
                    if one_sided.is_some() {
                        // The next step starts from Gauss-Newton's model again.
                        lin.forget_arguments();
                        lin_trial.forget_arguments();
                        if let Some(l) = lin_ext.as_mut() {
                            l.forget_arguments();
                        }
                    }
                    let decrease = (cost - trial_cost) / cost.max(f64::MIN_POSITIVE);
                    cost = trial_cost;
                    costs.push(cost);
                    // Nielsen's update: shrink by up to 3 on a step the model predicted
                    // well, keep it on a poor one (a backtracked step keeps it).
                    if !backtracked {
                        let r = if rho.is_finite() {
                            rho.clamp(0.0, 1.0)
                        } else {
                            0.0
                        };
                        lambda *= (1.0 - (2.0 * r - 1.0).powi(3)).max(1.0 / 3.0);
                    }
                    nu = p.damping_factor;
                    // The model's decrease too: near the minimum with ρ > 1 (the hinges'
                    // curvature left out) the actual decrease lags a converged model.
                    // A backtracked step says nothing about convergence.
                    let modelled = predicted / cost.max(f64::MIN_POSITIVE);
                    if !backtracked
                        && (decrease < p.relative_tolerance || modelled < p.relative_tolerance)
                    {
                        break 'outer Termination::RelativeDecrease;
                    }
                    if small {
                        break 'outer Termination::SmallStep;
                    }
                    continue 'outer;
                }
                if small {
                    break 'outer Termination::SmallStep;
                }
                lambda = (lambda * nu).max(MIN_RETRY_DAMPING);
                nu *= 2.0;
                if lambda > MAX_DAMPING {
                    break 'outer Termination::SmallStep;
                }
            }
        };
        let converged = termination.converged();
        Ok(Solution {
            states: x,
            report: SolveReport {
                solver: "gauss-newton".into(),
                iterations,
                cost: costs,
                constraint_violation: Vec::new(),
                seconds: start.elapsed().as_secs_f64(),
                termination,
                converged,
                coarse: None,
            },
        })
    }
}
