//! The constraint side of the SQP and its share of the ℓ1 merit `f + μ·violation`:
//! [`Constraints`] evaluates the factors enforced as constraints (raw, unwhitened),
//! their violation (ℓ1 over the equalities plus the largest clearance violation, as the
//! subproblem's slacks measure it) and their linearised rows in the [`QpModel`].

use clamp_api::FactorGraph;
use nalgebra::DMatrix;

use super::qp::QpModel;

/// Role of each factor in the SQP.
#[derive(Clone, Copy, PartialEq)]
pub(super) enum Role {
    /// A cost factor of the objective.
    Cost,
    /// Equality rows (start, goal with `endpoints=equality`).
    Equality,
    /// Clearance rows `g(x) ≥ ε`.
    Clearance,
}

/// Per factor: a raw (unwhitened) residual and one Jacobian per key, as
/// [`clamp_api::Factor::evaluate`] writes them.
pub(super) struct RawBuffers {
    pub(super) residuals: Vec<Vec<f64>>,
    pub(super) jacobians: Vec<Vec<DMatrix<f64>>>,
}

impl RawBuffers {
    fn new(graph: &FactorGraph) -> Self {
        let d = graph.state_dim;
        RawBuffers {
            residuals: graph.factors.iter().map(|f| vec![0.0; f.dim()]).collect(),
            jacobians: graph
                .factors
                .iter()
                .map(|f| vec![DMatrix::zeros(f.dim(), d); f.keys().len()])
                .collect(),
        }
    }
}

/// The constraint side of the problem: raw (unwhitened) evaluations of the factors
/// enforced as constraints, and their rows in the [`QpModel`].
pub(super) struct Constraints<'g> {
    pub(super) graph: &'g FactorGraph,
    pub(super) roles: Vec<Role>,
    pub(super) buf: RawBuffers,
    pub(super) epsilon: f64,
    /// Per factor: index of its first equality or inequality row.
    pub(super) first_row: Vec<usize>,
    coefficients: Vec<f64>,
}

impl<'g> Constraints<'g> {
    pub(super) fn new(graph: &'g FactorGraph, roles: Vec<Role>, epsilon: f64) -> Self {
        let (mut me, mut mi) = (0, 0);
        let first_row = graph
            .factors
            .iter()
            .zip(&roles)
            .map(|(f, role)| {
                let counter = if *role == Role::Equality {
                    &mut me
                } else {
                    &mut mi
                };
                let first = *counter;
                if *role != Role::Cost {
                    *counter += f.dim();
                }
                first
            })
            .collect();
        Constraints {
            graph,
            roles,
            buf: RawBuffers::new(graph),
            epsilon,
            first_row,
            coefficients: Vec::new(),
        }
    }

    /// The columns read by every equality and every inequality row, for [`QpModel::new`].
    pub(super) fn row_columns(&self) -> (Vec<Vec<usize>>, Vec<Vec<usize>>) {
        let d = self.graph.state_dim;
        let (mut eq, mut ineq) = (Vec::new(), Vec::new());
        for (f, role) in self.graph.factors.iter().zip(&self.roles) {
            let cols: Vec<usize> = f
                .keys()
                .iter()
                .flat_map(|&key| key * d..(key + 1) * d)
                .collect();
            let target = match role {
                Role::Cost => continue,
                Role::Equality => &mut eq,
                Role::Clearance => &mut ineq,
            };
            target.extend(std::iter::repeat_n(cols, f.dim()));
        }
        (eq, ineq)
    }

    /// Evaluate at `x`: the violation of the merit function (ℓ1 over the equalities plus
    /// the largest clearance violation, as the subproblem's slacks measure it) and the
    /// largest violation; with a `model`, also
    /// its linearised rows, inequalities only within `activation` (the others relaxed).
    pub(super) fn evaluate(
        &mut self,
        x: &DMatrix<f64>,
        model: Option<(&mut QpModel, f64)>,
    ) -> (f64, f64) {
        let d = self.graph.state_dim;
        let with_jac = model.is_some();
        let (mut sum, mut max, mut clearance) = (0.0f64, 0.0f64, 0.0f64);
        let mut model = model;
        for (k, f) in self.graph.factors.iter().enumerate() {
            let role = self.roles[k];
            if role == Role::Cost {
                continue;
            }
            let r = &mut self.buf.residuals[k];
            let jac = &mut self.buf.jacobians[k];
            let j = with_jac.then_some(&mut jac[..]);
            if role == Role::Equality {
                f.evaluate(x, r, j);
            } else {
                if let Some(c) = f.structure().clearance() {
                    c.clearance(x, r, j);
                }
            }
            for (row, &v) in r.iter().enumerate() {
                let (viol, value) = match role {
                    Role::Equality => (v.abs(), v),
                    _ => ((self.epsilon - v).max(0.0), v - self.epsilon),
                };
                if role == Role::Equality {
                    sum += viol;
                } else {
                    clearance = clearance.max(viol);
                }
                max = max.max(viol);
                if let Some((qp, activation)) = model.as_mut() {
                    let index = self.first_row[k] + row;
                    if role == Role::Clearance && value > *activation {
                        qp.relax_inequality(index);
                        continue;
                    }
                    self.coefficients.clear();
                    for jp in jac.iter() {
                        self.coefficients.extend((0..d).map(|c| jp[(row, c)]));
                    }
                    if role == Role::Equality {
                        qp.set_equality(index, &self.coefficients, value);
                    } else {
                        qp.set_inequality(index, &self.coefficients, value);
                    }
                }
            }
        }
        (sum + clearance, max)
    }
}
