//! Equality events held at their targets by a solver that only weighs them. `gauss-newton`
//! treats a start or goal (a factor whose structure declares
//! [`FactorRole::Equality`](clamp_api::FactorRole)) as a measurement with its σ; a prior
//! that is tight about demonstrations far from the task pulls the solution off it by many
//! σ. [`Held`] shifts each equality factor's target by its residual at the solution and
//! solves again from there — the method of multipliers, starting with the factor's own
//! weight as the penalty — until every equality factor is within `tolerance` σ of its true
//! target, at most `rounds` times, and only when one misses by more than `trigger` σ.
//!
//! Each round leaves about `ρ / (ρ + μ)` of a miss, the prior's stiffness against the
//! penalty's. When a round leaves more than `slow` of a factor's miss (a prior far
//! stiffer than the event: demonstrations that agree to the regularisation), that
//! factor's penalty grows by what would have left a tenth, `9c / (1 − c)` for the
//! fraction `c` left, at most `max_growth` per round and `max_penalty` in all; its
//! multiplier is kept (the shift divides by the growth). A solver that holds equalities
//! itself (`clarabel-sqp`) never triggers it.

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
    /// Re-solves at most (0: off). Default 8.
    pub rounds: usize,
    /// Hold only when an equality factor misses its target by more than this (σ).
    /// Default 3 (the verdict's default bound on an event's residual).
    pub trigger: f64,
    /// Stop once every equality factor is within this of its target (σ). Default 0.1.
    pub tolerance: f64,
    /// Grow the penalty after a round that left more than this fraction of the miss.
    /// Default 0.25.
    pub slow: f64,
    /// The most the penalty grows in one round. Default 1e4.
    pub max_growth: f64,
    /// The most the penalty grows in all, over the factor's own weight. Default 1e8.
    pub max_penalty: f64,
}

impl Default for HoldParams {
    fn default() -> Self {
        HoldParams {
            rounds: 8,
            trigger: 3.0,
            tolerance: 0.1,
            slow: 0.25,
            max_growth: 1e4,
            max_penalty: 1e8,
        }
    }
}

/// An equality factor, the shift of its residual and its penalty over its own weight,
/// shared with the graph's wrapper.
struct Slot {
    inner: Option<Box<dyn Factor>>,
    offset: Vec<f64>,
    penalty: f64,
}

/// The factor of a [`Slot`] with its residual shifted by the offset and scaled.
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
        let scale = slot.penalty.sqrt();
        if let Some(f) = &slot.inner {
            match jacobians {
                Some(jacobians) => {
                    f.evaluate(states, residual, Some(&mut *jacobians));
                    if scale != 1.0 {
                        jacobians.iter_mut().for_each(|j| *j *= scale);
                    }
                }
                None => f.evaluate(states, residual, None),
            }
        }
        residual
            .iter_mut()
            .zip(&slot.offset)
            .for_each(|(r, o)| *r = scale * (*r + o));
    }
}

/// The equality factors of a graph, wrapped so their targets can shift; [`Held::release`]
/// puts the factors back.
pub struct Held {
    slots: Vec<(usize, Arc<Mutex<Slot>>)>,
    /// Re-solves made so far.
    pub rounds: usize,
}

/// A penalty's growth after a round that left the fraction `c` of its factor's miss:
/// none when `c ≤ slow` (or undefined), else the growth that would have left a tenth
/// (`c ≈ ρ / (ρ + μ)`, so `μ' = 9ρ = 9μ·c / (1 − c)`), at most `max_growth`.
fn growth(c: f64, params: &HoldParams) -> f64 {
    if c.is_nan() || c <= params.slow {
        return 1.0;
    }
    if c >= 1.0 {
        return params.max_growth;
    }
    (9.0 * c / (1.0 - c)).clamp(1.0, params.max_growth)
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
                                penalty: 1.0,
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

    /// Every equality factor's unshifted residual at `states` and its miss (σ).
    fn misses(&self, states: &DMatrix<f64>) -> Vec<(Vec<f64>, f64)> {
        self.slots
            .iter()
            .map(|(_, slot)| {
                let slot = slot.lock().expect("not poisoned");
                let f = slot.inner.as_ref().expect("held until released");
                let mut r = vec![0.0; f.dim()];
                f.evaluate(states, &mut r, None);
                let mut w = r.clone();
                f.noise().whiten(&mut w);
                let miss = w.iter().map(|v| v * v).sum::<f64>().sqrt();
                (r, miss)
            })
            .collect()
    }

    /// The largest of `misses` (NaN if any is).
    fn worst(misses: &[(Vec<f64>, f64)]) -> f64 {
        misses
            .iter()
            .map(|(_, m)| *m)
            .fold(0.0, |w, m| if m.is_nan() { m } else { w.max(m) })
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
        let worst = Self::worst(&self.misses(&solution.states));
        if worst.is_nan() || worst <= params.trigger {
            return Ok(solution);
        }
        let mut previous: Option<Vec<f64>> = None;
        for _ in 0..params.rounds {
            let misses = self.misses(&solution.states);
            let worst = Self::worst(&misses);
            if worst.is_nan() || worst <= params.tolerance {
                break;
            }
            for (k, ((_, slot), (r, miss))) in self.slots.iter().zip(&misses).enumerate() {
                let mut slot = slot.lock().expect("not poisoned");
                // Only a factor still missing by more than the tolerance grows.
                let growth = previous
                    .as_ref()
                    .filter(|_| *miss > params.tolerance)
                    .map(|p| growth(miss / p[k], params))
                    .unwrap_or(1.0)
                    .min(params.max_penalty / slot.penalty)
                    .max(1.0);
                slot.penalty *= growth;
                // λ = μ·o: the multiplier's update λ += μ·r at the old penalty, then the
                // shift of the same multiplier at the new one.
                slot.offset
                    .iter_mut()
                    .zip(r)
                    .for_each(|(o, e)| *o = (*o + e) / growth);
            }
            previous = Some(misses.iter().map(|(_, m)| *m).collect());
            let next = solver.solve(graph, &solution.states)?;
            solution = merged(solution, next);
            self.rounds += 1;
        }
        Ok(solution)
    }

    /// The largest penalty now, over the factors' own weights (1: never grown).
    pub fn penalty(&self) -> f64 {
        self.slots
            .iter()
            .map(|(_, slot)| slot.lock().expect("not poisoned").penalty)
            .fold(1.0, f64::max)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_penalty_grows_to_leave_a_tenth_and_no_more_than_its_cap() {
        let p = HoldParams::default();
        // Within `slow`, or undefined: no growth.
        for c in [0.0, 0.1, 0.25, f64::NAN] {
            assert_eq!(growth(c, &p), 1.0, "{c}");
        }
        // c = ρ / (ρ + μ) → ρ = μ c / (1 − c); 9ρ leaves a tenth: ρ / (ρ + 9ρ).
        for c in [0.5, 0.9, 0.99] {
            let g = growth(c, &p);
            assert!((g - 9.0 * c / (1.0 - c)).abs() < 1e-9 * g, "{c}: {g}");
            let rho = c / (1.0 - c);
            assert!((rho / (rho + g) - 0.1).abs() < 1e-12, "{c}");
        }
        for c in [0.99999, 1.0, 2.0, f64::INFINITY] {
            assert_eq!(growth(c, &p), p.max_growth, "{c}");
        }
    }
}
