//! [`GeodesicAcceleration`]: the second-order correction of a Levenberg-Marquardt step
//! (Transtrum & Sethna, "Improvements to the Levenberg-Marquardt algorithm for nonlinear
//! least-squares minimization", 2012). Along the step `v` the residuals curve,
//! `r(x + t v) ≈ r + t J v + ½ t² r_vv`; the acceleration `a = −(JᵀJ + λD)⁻¹ Jᵀ r_vv`
//! bends the step along that curve, `δ = v + ½ a`. It is what a narrow curved valley
//! needs (the arm's redundancy seen through forward kinematics): there plain
//! Gauss-Newton steps are tangent to the valley and make a few percent progress each.

use clamp_api::FactorGraph;
use nalgebra::DMatrix;

use crate::linear::NormalEquations;
use crate::linearize::Linearization;

/// Finite-difference step `h` of the directional second derivative, as a fraction of
/// the step (the value of Transtrum & Sethna).
const PROBE: f64 = 0.1;
/// Largest accepted `2 ‖a‖_D / ‖v‖_D`: a larger acceleration means the quadratic curve
/// is not a good model over the step (Transtrum & Sethna's `α`).
const MAX_RATIO: f64 = 0.75;

/// Buffers for the acceleration of one problem, allocated once.
pub(crate) struct GeodesicAcceleration {
    /// Which factors are nonlinear (the affine ones have `r_vv = 0`).
    nonlinear: Vec<bool>,
    /// Which factors are hinges ([`clamp_api::FactorStructure::is_hinge`]): a row's second
    /// derivative is not defined where it switches on or off, so only rows active at
    /// both ends of the probe count.
    hinge: Vec<bool>,
    probe: DMatrix<f64>,
    lin_probe: Linearization,
    /// Per factor: `J v`, then `r_vv`.
    jv: Vec<Vec<f64>>,
    accel: Vec<f64>,
}

impl GeodesicAcceleration {
    /// Buffers for `graph`.
    pub(crate) fn new(graph: &FactorGraph) -> Self {
        GeodesicAcceleration {
            nonlinear: graph
                .factors
                .iter()
                .map(|f| !f.structure().is_affine())
                .collect(),
            hinge: graph
                .factors
                .iter()
                .map(|f| f.structure().is_hinge())
                .collect(),
            probe: DMatrix::zeros(graph.state_dim, graph.num_states),
            lin_probe: Linearization::new(graph),
            jv: graph.factors.iter().map(|f| vec![0.0; f.dim()]).collect(),
            accel: vec![0.0; graph.state_dim * graph.num_states],
        }
    }

    /// Bend the step `v` (solved with the factorisation now in `ne`, at the point `x`
    /// linearised in `lin`) into `v + ½ a`, when the acceleration is small enough
    /// against it; returns whether it did. Costs one residual evaluation of the
    /// nonlinear factors and one solve with the existing factor.
    pub(crate) fn bend(
        &mut self,
        graph: &FactorGraph,
        ne: &mut NormalEquations,
        lin: &Linearization,
        x: &DMatrix<f64>,
        step: &mut [f64],
    ) -> bool {
        if !self.nonlinear.iter().any(|&n| n) {
            return false;
        }
        for ((p, xi), s) in self.probe.iter_mut().zip(x.iter()).zip(step.iter()) {
            *p = xi + PROBE * s;
        }
        self.lin_probe
            .evaluate(graph, &self.probe, Some(&self.nonlinear), false);
        lin.jacobian_times(graph, step, Some(&self.nonlinear), &mut self.jv);
        // r_vv ≈ (2/h) ((r(x + h v) − r(x)) / h − J v).
        for (k, jv) in self.jv.iter_mut().enumerate() {
            if !self.nonlinear[k] {
                continue;
            }
            let (rp, r) = (self.lin_probe.residual(k), lin.residual(k));
            for ((v, a), b) in jv.iter_mut().zip(rp).zip(r) {
                *v = if self.hinge[k] && (*a == 0.0 || *b == 0.0) {
                    0.0
                } else {
                    2.0 / PROBE * ((a - b) / PROBE - *v)
                };
            }
        }
        ne.transpose_times(graph, lin, &self.jv, &mut self.accel);
        self.accel.iter_mut().for_each(|a| *a = -*a);
        ne.solve_in_place(&mut self.accel);
        // Sizes in the Marquardt scaling D = diag(JᵀJ).
        let (mut aa, mut vv) = (0.0, 0.0);
        for ((a, v), dk) in self.accel.iter().zip(step.iter()).zip(ne.diagonal()) {
            let w = dk.max(f64::MIN_POSITIVE);
            aa += w * a * a;
            vv += w * v * v;
        }
        if !(aa.is_finite() && 4.0 * aa <= MAX_RATIO * MAX_RATIO * vv) {
            return false;
        }
        for (s, a) in step.iter_mut().zip(&self.accel) {
            *s += 0.5 * a;
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clamp_api::{Factor, FactorRole, FactorStructure, NoiseModel};

    /// `r_i = x_i² − c_i` on one state of dimension 2: `r_vv = 2 v∘v` exactly.
    struct Squares {
        c: [f64; 2],
        noise: NoiseModel,
    }

    impl Factor for Squares {
        fn kind(&self) -> &str {
            "squares"
        }
        fn keys(&self) -> &[usize] {
            &[0]
        }
        fn dim(&self) -> usize {
            2
        }
        fn noise(&self) -> &NoiseModel {
            &self.noise
        }
        fn structure(&self) -> FactorStructure<'_> {
            FactorStructure::Smooth(FactorRole::Cost)
        }
        fn evaluate(
            &self,
            states: &DMatrix<f64>,
            residual: &mut [f64],
            jacobians: Option<&mut [DMatrix<f64>]>,
        ) {
            for i in 0..2 {
                residual[i] = states[(i, 0)].powi(2) - self.c[i];
            }
            if let Some(j) = jacobians {
                j[0].fill(0.0);
                for i in 0..2 {
                    j[0][(i, i)] = 2.0 * states[(i, 0)];
                }
            }
        }
    }

    /// The plain step at `x = (1, 2)` and the bent one, for targets `c`.
    fn bend_at(c: [f64; 2]) -> (Vec<f64>, Vec<f64>, bool) {
        let graph = FactorGraph {
            state_dim: 2,
            num_states: 1,
            factors: vec![Box::new(Squares {
                c,
                noise: NoiseModel::isotropic(1.0),
            })],
        };
        let x = DMatrix::from_column_slice(2, 1, &[1.0, 2.0]);
        let mut lin = Linearization::new(&graph);
        lin.evaluate(&graph, &x, None, true);
        let mut ne = NormalEquations::new(&graph, vec![true]).unwrap();
        ne.assemble(&graph, &lin);
        assert!(ne.factor(0.0, 1e-12));
        let mut step = vec![0.0; 2];
        ne.solve_step(&mut step);
        let plain = step.clone();
        let bent = GeodesicAcceleration::new(&graph).bend(&graph, &mut ne, &lin, &x, &mut step);
        (plain, step, bent)
    }

    #[test]
    fn the_bend_is_the_closed_form_acceleration() {
        // r = (−0.2, −0.4), J = diag(2, 4): v = −r / 2x = (0.1, 0.1);
        // a = −J⁻¹ r_vv = −2 v² / 2x = (−0.01, −0.005); ratio 0.126 < 0.75.
        let (plain, step, bent) = bend_at([1.2, 4.4]);
        assert!(bent);
        for (p, want) in plain.iter().zip([0.1, 0.1]) {
            assert!((p - want).abs() < 1e-14, "{plain:?}");
        }
        for (s, want) in step.iter().zip([0.1 - 0.005, 0.1 - 0.0025]) {
            assert!((s - want).abs() < 1e-10, "{step:?}");
        }
    }

    #[test]
    fn a_large_acceleration_is_refused() {
        // v = (1, 0.1), a = (−1, −0.005): 2 ‖a‖_D / ‖v‖_D ≈ 1.96 > 0.75.
        let (plain, step, bent) = bend_at([3.0, 4.4]);
        assert!(!bent);
        assert_eq!(plain, step);
    }
}
