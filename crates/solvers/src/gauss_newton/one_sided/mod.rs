//! The one-sided retry (`hinge_retry`): after a rejected step, the hinge factors whose
//! rows the trial point switched on join the model one-sided ([`model::OneSided`]) and
//! the step is solved again at the same damping ([`OneSidedStep::solve`]).

use clamp_api::{FactorGraph, Termination};

use super::state::{factor_damped, Solve};
use crate::damping::{Nielsen, DIAGONAL_FLOOR};
use crate::linear::NormalEquations;
use crate::linearize::Linearization;

mod model;

/// Most switches of the one-sided model's piece in one step (the growth bench: 2, 3 and
/// 8 take about as long; the later steps correct what is left).
const MAX_PIECES: usize = 3;

/// Buffers of the one-sided steps of one solve.
pub(super) struct OneSidedStep {
    pub(super) model: model::OneSided,
    /// The gradient at the iterate, kept when the assembly moves to another piece.
    gradient: Vec<f64>,
    current: Vec<f64>,
    direction: Vec<f64>,
    /// Per factor: whether the last rejected trial switched on rows of it that the model
    /// did not hold yet.
    new_rows: Vec<bool>,
    /// Whether the assembly holds another piece than Gauss-Newton's at the iterate.
    pub(super) moved: bool,
}

impl OneSidedStep {
    /// Buffers for `graph`, whose normal equations have `n` unknowns.
    pub(super) fn new(graph: &FactorGraph, n: usize) -> Self {
        OneSidedStep {
            model: model::OneSided::new(),
            gradient: vec![0.0; n],
            current: vec![0.0; n],
            direction: vec![0.0; n],
            new_rows: vec![false; graph.factors.len()],
            moved: false,
        }
    }

    /// Bring the assembly back to Gauss-Newton's piece at the iterate (of `lin`) and
    /// the model to its first piece.
    pub(super) fn back_to_gauss_newton(
        &mut self,
        graph: &FactorGraph,
        lin: &Linearization,
        ne: &mut NormalEquations,
    ) {
        if self.moved {
            ne.assemble(graph, lin);
            self.moved = false;
        }
        self.model.reset(graph, lin);
    }

    /// Turn the Gauss-Newton step in `step` (solved with the factorisation in `ne`)
    /// into the damped minimiser of the one-sided model of the modelled hinges, and
    /// return that model's decrease along it.
    pub(super) fn solve(
        &mut self,
        graph: &FactorGraph,
        lin: &Linearization,
        ne: &mut NormalEquations,
        step: &mut [f64],
        damping: &mut Nielsen,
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
            let t = m.search(ne.quadratic_form(&self.direction, damping.lambda, DIAGONAL_FLOOR));
            for (c, d) in self.current.iter_mut().zip(&self.direction) {
                *c += t * d;
            }
            if m.advance(t) == 0 || pass == MAX_PIECES {
                break;
            }
            // Only the rows that switch change the assembly.
            m.switch(|k, on, off| ne.switch_rows(graph, lin, k, on, off));
            self.moved = true;
            factor_damped(ne, damping)?;
            ne.solve_step(step);
        }
        step.copy_from_slice(&self.current);
        Ok(ne.model_decrease(step) + m.correction(lin))
    }

    /// The cost's slope along `step` at the iterate.
    pub(super) fn slope(&self, ne: &NormalEquations, step: &[f64]) -> f64 {
        if self.moved {
            self.gradient.iter().zip(step).map(|(g, s)| g * s).sum()
        } else {
            ne.directional_derivative(step)
        }
    }
}

impl Solve<'_> {
    /// After a rejected trial: let the hinges the step ran into join the model,
    /// one-sided, to solve the step again at the same damping (a long step into an
    /// obstacle none of whose rows were on is otherwise cut by raising λ, which then
    /// takes many iterations to fall again). Returns whether any did.
    pub(super) fn widen_one_sided(&mut self) -> bool {
        let Some(o) = self.one_sided.as_mut() else {
            return false;
        };
        let mut any = false;
        for (k, new) in o.new_rows.iter_mut().enumerate() {
            *new = self.lin_trial.active_rows(k).is_some_and(|r| !r.is_empty())
                && self.lin.want_arguments(k);
            if *new {
                self.lin_trial.want_arguments(k);
                if let Some(l) = self.lin_ext.as_mut() {
                    l.want_arguments(k);
                }
                any = true;
            }
        }
        if any {
            self.lin
                .evaluate(self.graph, &self.x, Some(&o.new_rows), true);
            // The rejected step is Gauss-Newton's at this damping unless it was bent or
            // came from another piece: then solve it again.
            self.reuse_step = !o.moved && self.accel.is_none();
        }
        any
    }
}
