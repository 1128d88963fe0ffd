//! The SQP subproblem's Hessian with the clearances' curvature: the Lagrangian's
//! `H − Σ zᵢ ∇²cᵢ` (`∇²cᵢ` by central differences of the clearance Jacobians, `z` the
//! multipliers of the last subproblem), made convex by an augmented-Lagrangian term
//! `½ ρ ‖a Δ + v‖²` for every equality row and every active clearance row (`a` its
//! Jacobian row, `v` its value: zero at any subproblem solution that meets those rows,
//! so it changes no such solution, but it takes out the negative curvature along the
//! constraints' normals). [`is_positive_definite`] says whether the result is convex
//! (Clarabel needs it).

use clamp_api::FactorGraph;
use nalgebra::DMatrix;

use crate::linear::banded::BlockTridiagonal;

/// One constraint factor: where its rows and unknowns are.
struct Entry {
    /// Factor index in the graph.
    factor: usize,
    /// Whether it is an equality (else a clearance).
    equality: bool,
    /// Its first row among the subproblem's equalities or inequalities.
    first_row: usize,
    /// Its unknowns (state `key`, component `c` at `key · D + c`), in key order.
    cols: Vec<usize>,
    /// For every local pair `a ≤ b` (row-major over the upper triangle), the slot of
    /// entry `(min(cols[a], cols[b]), max(...))` in the pattern, if it is there.
    slots: Vec<Option<usize>>,
    /// Whether every entry of its blocks is in the pattern (else it is left out).
    complete: bool,
    /// Its values and Jacobians (one per key) at the last evaluation.
    values: Vec<f64>,
    jacobians: Vec<DMatrix<f64>>,
}

/// Builds the curvature and augmented terms of the constraint factors in the
/// upper-triangular pattern of the cost's Hessian.
pub struct LagrangianModel {
    d: usize,
    entries: Vec<Entry>,
    /// `−Σ zᵢ ∇²cᵢ` (values in the pattern).
    curvature: Vec<f64>,
    /// `Σ aᵢᵀaᵢ` over the augmented rows (values in the pattern).
    normal: Vec<f64>,
    /// `Σ vᵢ aᵢᵀ` over the augmented rows.
    normal_gradient: Vec<f64>,
    plus: Vec<f64>,
    minus: Vec<f64>,
    hessian: Vec<f64>,
    row: Vec<f64>,
}

/// Relative size of a multiplier (to the largest) above which its row counts as active.
const ACTIVE: f64 = 1e-6;

impl LagrangianModel {
    /// For the equality factors `(index, first equality row)` and clearance factors
    /// `(index, first inequality row)` of `graph`, and the pattern (`col_ptr`,
    /// `row_idx`: upper triangle, rows sorted within a column).
    pub fn new(
        graph: &FactorGraph,
        equalities: &[(usize, usize)],
        clearances: &[(usize, usize)],
        col_ptr: &[usize],
        row_idx: &[usize],
    ) -> Self {
        let d = graph.state_dim;
        let n = col_ptr.len() - 1;
        let slot = |r: usize, c: usize| -> Option<usize> {
            let (lo, hi) = (col_ptr[c], col_ptr[c + 1]);
            row_idx[lo..hi].binary_search(&r).ok().map(|p| lo + p)
        };
        let mut max_m = 0;
        let tagged = equalities
            .iter()
            .map(|&(k, r)| (k, r, true))
            .chain(clearances.iter().map(|&(k, r)| (k, r, false)));
        let entries = tagged
            .map(|(factor, first_row, equality)| {
                let f = &graph.factors[factor];
                let cols: Vec<usize> = f
                    .keys()
                    .iter()
                    .flat_map(|&key| key * d..(key + 1) * d)
                    .collect();
                let m = cols.len();
                max_m = max_m.max(m);
                let mut slots = Vec::with_capacity(m * (m + 1) / 2);
                for a in 0..m {
                    for b in a..m {
                        slots.push(slot(cols[a].min(cols[b]), cols[a].max(cols[b])));
                    }
                }
                Entry {
                    factor,
                    equality,
                    complete: slots.iter().all(|s| s.is_some()),
                    first_row,
                    cols,
                    slots,
                    values: vec![0.0; f.dim()],
                    jacobians: vec![DMatrix::zeros(f.dim(), d); f.keys().len()],
                }
            })
            .collect();
        LagrangianModel {
            d,
            entries,
            curvature: vec![0.0; row_idx.len()],
            normal: vec![0.0; row_idx.len()],
            normal_gradient: vec![0.0; n],
            plus: vec![0.0; max_m],
            minus: vec![0.0; max_m],
            hessian: vec![0.0; max_m * max_m],
            row: vec![0.0; max_m],
        }
    }

    /// Evaluate entry `e` at `x` (values and Jacobians).
    fn evaluate(&mut self, graph: &FactorGraph, e: usize, x: &DMatrix<f64>) {
        let entry = &mut self.entries[e];
        let f = &graph.factors[entry.factor];
        if entry.equality {
            f.evaluate(x, &mut entry.values, Some(&mut entry.jacobians));
        } else {
            // Entries are made for clearance factors only.
            if let Some(c) = f.structure().clearance() {
                c.clearance(x, &mut entry.values, Some(&mut entry.jacobians));
            }
        }
    }

    /// `Σ_rows z_r ∂c_r/∂x` of entry `e` at its last evaluation into `out`.
    fn weighted_gradient(&self, e: usize, z: &[f64], out: &mut [f64]) {
        let entry = &self.entries[e];
        for (p, jac) in entry.jacobians.iter().enumerate() {
            for c in 0..self.d {
                out[p * self.d + c] = (0..entry.values.len())
                    .map(|r| z[entry.first_row + r] * jac[(r, c)])
                    .sum();
            }
        }
    }

    /// Add `scale · M` into `out` for the symmetric local matrix `M` (`m × m`,
    /// row-major) of entry `e`.
    fn scatter(entry: &Entry, local: &[f64], scale: f64, out: &mut [f64]) {
        let m = entry.cols.len();
        let mut s = 0;
        for a in 0..m {
            for b in a..m {
                if let Some(slot) = entry.slots[s] {
                    out[slot] += scale * 0.5 * (local[a * m + b] + local[b * m + a]);
                }
                s += 1;
            }
        }
    }

    /// Linearise at `x` with the inequality multipliers `z` of the last subproblem and
    /// the hard clearance `epsilon`: the curvature `−Σ zᵢ ∇²cᵢ` of the active clearance
    /// rows and the augmented terms of the equality rows and active clearance rows.
    /// Returns whether any clearance row is active; factors with an active row whose
    /// blocks are not all in the pattern are left out and pushed to `uncovered`. `x` is
    /// perturbed and restored.
    pub fn linearize(
        &mut self,
        graph: &FactorGraph,
        x: &mut DMatrix<f64>,
        z: &[f64],
        epsilon: f64,
        uncovered: &mut Vec<usize>,
    ) -> bool {
        self.curvature.iter_mut().for_each(|v| *v = 0.0);
        self.normal.iter_mut().for_each(|v| *v = 0.0);
        self.normal_gradient.iter_mut().for_each(|v| *v = 0.0);
        let threshold = ACTIVE * z.iter().fold(0.0f64, |m, v| m.max(*v));
        let mut plus = std::mem::take(&mut self.plus);
        let mut minus = std::mem::take(&mut self.minus);
        let mut hessian = std::mem::take(&mut self.hessian);
        let mut row = std::mem::take(&mut self.row);
        let mut any = false;
        for e in 0..self.entries.len() {
            let (equality, first, dim, m) = {
                let entry = &self.entries[e];
                let dim = entry.values.len();
                (entry.equality, entry.first_row, dim, entry.cols.len())
            };
            let active: Vec<bool> = (0..dim)
                .map(|r| equality || (threshold > 0.0 && z[first + r] > threshold))
                .collect();
            if !active.iter().any(|&a| a) {
                continue;
            }
            if !self.entries[e].complete {
                uncovered.push(self.entries[e].factor);
                continue;
            }
            if !equality {
                any = true;
                // Curvature: central differences of the weighted clearance gradient.
                for j in 0..m {
                    let col = self.entries[e].cols[j];
                    let (comp, state) = (col % self.d, col / self.d);
                    let x0 = x[(comp, state)];
                    let h = 1e-5 * (1.0 + x0.abs());
                    x[(comp, state)] = x0 + h;
                    self.evaluate(graph, e, x);
                    self.weighted_gradient(e, z, &mut plus[..m]);
                    x[(comp, state)] = x0 - h;
                    self.evaluate(graph, e, x);
                    self.weighted_gradient(e, z, &mut minus[..m]);
                    x[(comp, state)] = x0;
                    for i in 0..m {
                        hessian[i * m + j] = (plus[i] - minus[i]) / (2.0 * h);
                    }
                }
                Self::scatter(
                    &self.entries[e],
                    &hessian[..m * m],
                    -1.0,
                    &mut self.curvature,
                );
            }
            self.evaluate(graph, e, x);
            let entry = &self.entries[e];
            for (r, _) in active.iter().enumerate().filter(|(_, a)| **a) {
                for (p, jac) in entry.jacobians.iter().enumerate() {
                    for c in 0..self.d {
                        row[p * self.d + c] = jac[(r, c)];
                    }
                }
                let v = if equality {
                    entry.values[r]
                } else {
                    entry.values[r] - epsilon
                };
                for a in 0..m {
                    for b in 0..m {
                        hessian[a * m + b] = row[a] * row[b];
                    }
                    self.normal_gradient[entry.cols[a]] += v * row[a];
                }
                Self::scatter(entry, &hessian[..m * m], 1.0, &mut self.normal);
            }
        }
        self.plus = plus;
        self.minus = minus;
        self.hessian = hessian;
        self.row = row;
        any
    }

    /// The subproblem's Hessian `H − Σ zᵢ ∇²cᵢ + ρ Σ aᵢᵀaᵢ` into `p` and gradient
    /// `g + ρ Σ vᵢ aᵢᵀ` into `q`, from the cost's `h` and `g`.
    pub fn combine(&self, h: &[f64], g: &[f64], rho: f64, p: &mut [f64], q: &mut [f64]) {
        for (((p, h), w), a) in p.iter_mut().zip(h).zip(&self.curvature).zip(&self.normal) {
            *p = h + w + rho * a;
        }
        for ((q, g), a) in q.iter_mut().zip(g).zip(&self.normal_gradient) {
            *q = g + rho * a;
        }
    }
}

/// Whether the symmetric matrix with upper triangle `values` in the pattern
/// (`col_ptr`, `row_idx`) is positive definite, when the pattern is block tridiagonal
/// in blocks of `d` (`None` otherwise): the entries are laid out as the state-block
/// pattern of the normal equations (absent ones zero) and factored by the
/// block-tridiagonal Cholesky kernel.
pub fn is_positive_definite(
    col_ptr: &[usize],
    row_idx: &[usize],
    values: &[f64],
    d: usize,
) -> Option<bool> {
    let n = col_ptr.len() - 1;
    if d == 0 || n % d != 0 {
        return None;
    }
    // Column `b d + c` of the layout: the d rows of the block above (b > 0), then rows
    // `b d ..= b d + c`.
    let mut dense_ptr = Vec::with_capacity(n + 1);
    dense_ptr.push(0);
    for col in 0..n {
        let (b, c) = (col / d, col % d);
        let above = if b > 0 { d } else { 0 };
        dense_ptr.push(dense_ptr[col] + above + c + 1);
    }
    let mut dense = vec![0.0; dense_ptr[n]];
    for col in 0..n {
        let b = col / d;
        let first = if b > 0 { (b - 1) * d } else { 0 };
        for idx in col_ptr[col]..col_ptr[col + 1] {
            let r = row_idx[idx];
            if r < first || r > col {
                return None;
            }
            dense[dense_ptr[col] + r - first] = values[idx];
        }
    }
    let coupled = (0..n / d).map(|b| b > 0).collect();
    Some(BlockTridiagonal::new(d, coupled).factor(&dense_ptr, &dense, 0.0, 0.0))
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use clamp_api::{FactorGraph, Obstacle, PointBody, Scene, Shape};
    use nalgebra::{DMatrix, Vector3};

    use super::{is_positive_definite, LagrangianModel};
    use crate::factors::HingeFactor;

    /// The full upper-triangular pattern of an `n × n` matrix.
    fn dense_pattern(n: usize) -> (Vec<usize>, Vec<usize>) {
        let mut col_ptr = vec![0];
        let mut row_idx = Vec::new();
        for c in 0..n {
            row_idx.extend(0..=c);
            col_ptr.push(row_idx.len());
        }
        (col_ptr, row_idx)
    }

    #[test]
    fn the_block_cholesky_test_agrees_with_the_eigenvalues() {
        // Block tridiagonal, 5 blocks of 3: pseudo-random entries, then diagonal shifts
        // on both sides of the smallest eigenvalue.
        let (d, blocks) = (3, 5);
        let n = d * blocks;
        let mut seed = 7u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut m = DMatrix::<f64>::zeros(n, n);
        for r in 0..n {
            for c in r..n {
                if c / d <= r / d + 1 {
                    let v = next();
                    m[(r, c)] = v;
                    m[(c, r)] = v;
                }
            }
        }
        let lowest = m.clone().symmetric_eigen().eigenvalues.min();
        // The block-tridiagonal part of the upper triangle, in a banded pattern.
        let mut col_ptr = vec![0];
        let mut row_idx = Vec::new();
        for c in 0..n {
            let first = (c / d).saturating_sub(1) * d;
            row_idx.extend(first..=c);
            col_ptr.push(row_idx.len());
        }
        for (shift, want) in [(-lowest + 1e-3, true), (-lowest - 1e-3, false)] {
            let values: Vec<f64> = (0..n)
                .flat_map(|c| (col_ptr[c]..col_ptr[c + 1]).map(move |i| (i, c)))
                .map(|(i, c)| {
                    let r = row_idx[i];
                    m[(r, c)] + if r == c { shift } else { 0.0 }
                })
                .collect();
            assert_eq!(
                is_positive_definite(&col_ptr, &row_idx, &values, d),
                Some(want),
                "shift {shift}"
            );
        }
        // A coupling two blocks apart is not block tridiagonal.
        let (cp, ri) = dense_pattern(n);
        let identity: Vec<f64> = (0..n)
            .flat_map(|c| (0..=c).map(move |r| if r == c { 1.0 } else { 0.0 }))
            .collect();
        assert_eq!(is_positive_definite(&cp, &ri, &identity, d), None);
    }

    #[test]
    fn the_curvature_near_a_box_edge_is_the_distance_to_the_edge() {
        // A point outside the box's vertical edge at (0.1, 0.1): sdf = distance to the
        // edge line, whose Hessian is (I − u uᵀ) / r in the horizontal plane.
        let scene = Scene::new(vec![Obstacle::new(
            None,
            Shape::Box {
                size: [0.2, 0.2, 0.4],
            },
            Vector3::zeros(),
            Vector3::zeros(),
        )
        .unwrap()]);
        let (epsilon, z) = (0.05, 3.0);
        let hinge = HingeFactor::at_state(
            0,
            epsilon,
            0.01,
            Arc::new(scene),
            Arc::new(PointBody::new(3, 0.0)),
        );
        let graph = FactorGraph {
            state_dim: 6,
            num_states: 1,
            factors: vec![Box::new(hinge)],
        };
        let (col_ptr, row_idx) = dense_pattern(6);
        let mut model = LagrangianModel::new(&graph, &[], &[(0, 0)], &col_ptr, &row_idx);
        let (dx, dy) = (0.03f64, 0.04f64);
        let r = (dx * dx + dy * dy).sqrt();
        let mut x = DMatrix::from_column_slice(6, 1, &[0.1 + dx, 0.1 + dy, 0.05, 1.0, 0.0, 0.0]);
        let x0 = x.clone();
        let mut uncovered = Vec::new();
        assert!(model.linearize(&graph, &mut x, &[z], epsilon, &mut uncovered));
        assert!(uncovered.is_empty());
        assert_eq!(x, x0, "the point is restored");
        let u = [dx / r, dy / r, 0.0];
        let slot = |r: usize, c: usize| col_ptr[c] + r;
        for c in 0..6 {
            for row in 0..=c {
                let want = if c < 2 {
                    let delta = if row == c { 1.0 } else { 0.0 };
                    -z * (delta - u[row] * u[c]) / r
                } else {
                    0.0
                };
                let got = model.curvature[slot(row, c)];
                assert!((got - want).abs() < 1e-5, "({row}, {c}): {got} vs {want}");
                // The augmented term: a aᵀ with a = ∇c = (u, 0).
                let a = |k: usize| if k < 3 { u[k] } else { 0.0 };
                let normal = model.normal[slot(row, c)];
                assert!((normal - a(row) * a(c)).abs() < 1e-9);
            }
        }
        for (k, g) in model.normal_gradient.iter().enumerate() {
            let a = if k < 3 { u[k] } else { 0.0 };
            assert!((g - (r - epsilon) * a).abs() < 1e-9, "{k}: {g}");
        }
    }
}
