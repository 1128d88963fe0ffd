//! Equality events held at their targets by a solver that only weighs them. `gauss-newton`
//! treats a start or goal (a factor whose structure declares
//! [`FactorRole::Equality`](clamp_api::FactorRole)) as a measurement with its σ; a prior
//! that is tight about demonstrations far from the task pulls the solution off it by many
//! σ. [`Held`] shifts each equality factor's target by its residual at the solution and
//! solves again from there — the method of multipliers with the factor's own weight as the
//! penalty — until every equality factor is within `tolerance` σ of its true target, at
//! most `rounds` times, and only when one misses by more than `trigger` σ. A solver that
//! holds equalities itself (`clarabel-sqp`) never triggers it.

use std::sync::{Arc, Mutex};

use clamp_api::{
    ConstraintKind, Factor, FactorGraph, FactorRole, FactorStructure, MapSolver, NoiseModel,
    Result, Solution,
};
use nalgebra::DMatrix;

use crate::refine::merged;

/// When and how hard equality events are held.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HoldParams {
    /// Re-solves at most (0: off). Default 4.
    pub rounds: usize,
    /// Hold only when an equality factor misses its target by more than this (σ).
    /// Default 3 (the verdict's default bound on an event's residual).
    pub trigger: f64,
    /// Stop once every equality factor is within this of its target (σ). Default 0.1.
    pub tolerance: f64,
}

impl Default for HoldParams {
    fn default() -> Self {
        HoldParams {
            rounds: 4,
            trigger: 3.0,
            tolerance: 0.1,
        }
    }
}

/// An equality factor and the shift of its residual, shared with the graph's wrapper.
struct Slot {
    inner: Option<Box<dyn Factor>>,
    offset: Vec<f64>,
}

/// The factor of a [`Slot`] with its residual shifted by the offset.
struct Shifted {
    slot: Arc<Mutex<Slot>>,
    kind: String,
    keys: Vec<usize>,
    dim: usize,
    noise: NoiseModel,
    /// Affine (or smooth), and its role.
    structure: (bool, FactorRole),
}

impl Factor for Shifted {
    fn kind(&self) -> &str {
        &self.kind
    }

    fn keys(&self) -> &[usize] {
        &self.keys
    }

    fn dim(&self) -> usize {
        self.dim
    }

    fn noise(&self) -> &NoiseModel {
        &self.noise
    }

    fn structure(&self) -> FactorStructure<'_> {
        match self.structure {
            (true, role) => FactorStructure::Affine(role),
            (false, role) => FactorStructure::Smooth(role),
        }
    }

    fn evaluate(
        &self,
        states: &DMatrix<f64>,
        residual: &mut [f64],
        jacobians: Option<&mut [DMatrix<f64>]>,
    ) {
        let slot = self
            .slot
            .lock()
            .expect("no evaluation panics while holding it");
        if let Some(f) = &slot.inner {
            f.evaluate(states, residual, jacobians);
        }
        residual
            .iter_mut()
            .zip(&slot.offset)
            .for_each(|(r, o)| *r += o);
    }
}

/// The equality factors of a graph, wrapped so their targets can shift; [`Held::release`]
/// puts the factors back.
pub struct Held {
    slots: Vec<(usize, Arc<Mutex<Slot>>)>,
    /// Re-solves made so far.
    pub rounds: usize,
}

/// The structure of an affine or smooth factor as a value that outlives the factor.
fn owned(s: FactorStructure<'_>) -> Option<(bool, FactorRole)> {
    match s {
        FactorStructure::Affine(r) => Some((true, r)),
        FactorStructure::Smooth(r) => Some((false, r)),
        _ => None,
    }
}

impl Held {
    /// Wrap every equality factor of `graph` (its targets unshifted).
    pub fn new(graph: &mut FactorGraph) -> Self {
        let mut slots = Vec::new();
        let factors = std::mem::take(&mut graph.factors);
        graph.factors = factors
            .into_iter()
            .enumerate()
            .map(|(k, f)| {
                let equality = f.structure().constraint_kind() == Some(ConstraintKind::Equality);
                match owned(f.structure()).filter(|_| equality) {
                    Some(structure) => {
                        let wrapper = Shifted {
                            kind: f.kind().to_string(),
                            keys: f.keys().to_vec(),
                            dim: f.dim(),
                            noise: f.noise().clone(),
                            structure,
                            slot: Arc::new(Mutex::new(Slot {
                                offset: vec![0.0; f.dim()],
                                inner: Some(f),
                            })),
                        };
                        slots.push((k, wrapper.slot.clone()));
                        Box::new(wrapper) as Box<dyn Factor>
                    }
                    None => f,
                }
            })
            .collect();
        Held { slots, rounds: 0 }
    }

    /// Every equality factor's unshifted residual at `states`, and the largest miss (σ).
    fn misses(&self, states: &DMatrix<f64>) -> (Vec<Vec<f64>>, f64) {
        let mut worst = 0.0f64;
        let residuals = self
            .slots
            .iter()
            .map(|(_, slot)| {
                let slot = slot.lock().expect("not poisoned");
                let f = slot.inner.as_ref().expect("held until released");
                let mut r = vec![0.0; f.dim()];
                f.evaluate(states, &mut r, None);
                let mut w = r.clone();
                f.noise().whiten(&mut w);
                worst = worst.max(w.iter().map(|v| v * v).sum::<f64>().sqrt());
                r
            })
            .collect();
        (residuals, worst)
    }

    /// Re-solve `graph` from `solution` with the targets shifted until every equality
    /// factor is held (see the module docs); the returned solution's report covers
    /// every solve.
    pub fn enforce(
        &mut self,
        graph: &FactorGraph,
        mut solution: Solution,
        solver: &dyn MapSolver,
        params: &HoldParams,
    ) -> Result<Solution> {
        let (_, worst) = self.misses(&solution.states);
        if worst.is_nan() || worst <= params.trigger {
            return Ok(solution);
        }
        for _ in 0..params.rounds {
            let (residuals, worst) = self.misses(&solution.states);
            if worst.is_nan() || worst <= params.tolerance {
                break;
            }
            for ((_, slot), r) in self.slots.iter().zip(&residuals) {
                let mut slot = slot.lock().expect("not poisoned");
                slot.offset.iter_mut().zip(r).for_each(|(o, e)| *o += e);
            }
            let next = solver.solve(graph, &solution.states)?;
            solution = merged(solution, next);
            self.rounds += 1;
        }
        Ok(solution)
    }

    /// Put the original factors back into `graph`.
    pub fn release(self, graph: &mut FactorGraph) {
        for (k, slot) in self.slots {
            let inner = slot.lock().expect("not poisoned").inner.take();
            if let Some(f) = inner {
                graph.factors[k] = f;
            }
        }
    }
}
