//! [`HingeFactor`]: the collision hinge `h = max(0, ε − (sdf(c) − r))` for every sphere
//! `(c, r)` of the body, at one state or at points of the cubic Hermite curve between two
//! consecutive states.

use std::sync::Arc;

use clamp_api::{Body, ClearanceRows, Factor, FactorStructure, NoiseModel, SignedDistance};
use nalgebra::{DMatrix, Vector3};

use clamp_api::hermite::{hermite_position, hermite_weights};

/// Kind name of the collision factors.
pub const COLLISION_KIND: &str = "collision-hinge";

/// Collision hinge rows for the body's spheres at a set of points: either state `i`
/// itself (one key) or `checks` points strictly inside the Hermite curve from state `i`
/// to `i+1` (two keys). Row `j · spheres + k` is sphere `k` at point `j`.
pub struct HingeFactor {
    keys: Vec<usize>,
    weights: Vec<[f64; 4]>,
    epsilon: f64,
    noise: NoiseModel,
    sdf: Arc<dyn SignedDistance>,
    body: Arc<dyn Body>,
    position_dim: usize,
}

impl HingeFactor {
    /// The hinge at state `i` itself.
    pub fn at_state(
        i: usize,
        epsilon: f64,
        sigma: f64,
        sdf: Arc<dyn SignedDistance>,
        body: Arc<dyn Body>,
    ) -> Self {
        let position_dim = body.position_dim();
        HingeFactor {
            keys: vec![i],
            weights: vec![[1.0, 0.0, 0.0, 0.0]],
            epsilon,
            noise: NoiseModel::isotropic(sigma),
            sdf,
            body,
            position_dim,
        }
    }

    /// The hinge at `checks` equally spaced points `s = j / (checks + 1)` inside the
    /// Hermite curve from state `i` to state `i+1`, `dt = t_{i+1} − t_i` apart.
    pub fn between(
        i: usize,
        dt: f64,
        checks: usize,
        epsilon: f64,
        sigma: f64,
        sdf: Arc<dyn SignedDistance>,
        body: Arc<dyn Body>,
    ) -> Self {
        let fractions: Vec<f64> = (1..=checks)
            .map(|j| j as f64 / (checks + 1) as f64)
            .collect();
        Self::at_fractions(i, dt, &fractions, epsilon, sigma, sdf, body)
    }

    /// The hinge at the points `s ∈ fractions` of the Hermite curve from state `i` to
    /// state `i+1`, `dt = t_{i+1} − t_i` apart.
    pub fn at_fractions(
        i: usize,
        dt: f64,
        fractions: &[f64],
        epsilon: f64,
        sigma: f64,
        sdf: Arc<dyn SignedDistance>,
        body: Arc<dyn Body>,
    ) -> Self {
        let position_dim = body.position_dim();
        let weights = fractions.iter().map(|&s| hermite_weights(s, dt)).collect();
        HingeFactor {
            keys: vec![i, i + 1],
            weights,
            epsilon,
            noise: NoiseModel::isotropic(sigma),
            sdf,
            body,
            position_dim,
        }
    }

    /// The position `p` of a check point with curve weights `w` between states `a` and
    /// `b` (state `a` itself for the hinge at a state).
    fn point(&self, a: &[f64], b: &[f64], w: &[f64; 4], p: &mut [f64]) {
        if self.keys.len() == 1 {
            p.copy_from_slice(&a[..p.len()]);
        } else {
            hermite_position(a, b, w, p);
        }
    }

    /// Clearances `g = sdf(c) − r` of every row, and optionally `∂g/∂x_key`.
    fn clearances(
        &self,
        states: &DMatrix<f64>,
        values: &mut [f64],
        jacobians: Option<&mut [DMatrix<f64>]>,
    ) {
        SCRATCH.with_borrow_mut(|s| self.clearances_with(s, states, values, jacobians));
    }

    fn clearances_with(
        &self,
        s: &mut Scratch,
        states: &DMatrix<f64>,
        values: &mut [f64],
        mut jacobians: Option<&mut [DMatrix<f64>]>,
    ) {
        let d = self.position_dim;
        let spheres = self.body.sphere_count();
        let want_jac = jacobians.is_some();
        s.fit(d, spheres, want_jac);
        let a = states.column(self.keys[0]);
        let b = states.column(*self.keys.last().unwrap_or(&self.keys[0]));
        if let Some(jac) = jacobians.as_deref_mut() {
            jac.iter_mut().for_each(|j| j.as_mut_slice().fill(0.0));
        }
        for (j, w) in self.weights.iter().enumerate() {
            let p = &mut s.p[..d];
            self.point(a.as_slice(), b.as_slice(), w, p);
            let centres = &mut s.centres[..spheres];
            let cj = &mut s.cj[..if want_jac { spheres } else { 0 }];
            self.body
                .centres(p, centres, want_jac.then_some(&mut cj[..]));
            for k in 0..spheres {
                let row = j * spheres + k;
                let (dist, grad) = if want_jac {
                    self.sdf.distance_gradient(&centres[k])
                } else {
                    (self.sdf.distance(&centres[k]), Vector3::zeros())
                };
                values[row] = dist - self.body.radius(k);
                if let Some(jac) = jacobians.as_deref_mut() {
                    // ∂g/∂p = ∇sdfᵀ ∂c/∂p, then the curve's weights into [p; v] of each key.
                    for c in 0..d {
                        let gp = grad.dot(&cj[k].column(c));
                        jac[0][(row, c)] += w[0] * gp;
                        jac[0][(row, d + c)] += w[1] * gp;
                        if jac.len() > 1 {
                            jac[1][(row, c)] += w[2] * gp;
                            jac[1][(row, d + c)] += w[3] * gp;
                        }
                    }
                }
            }
        }
    }
}

impl HingeFactor {
    /// The hinge residuals `max(0, ε − g)` of every row with their Jacobians
    /// `−∂g/∂x_key`, computing a sphere's gradient and centre Jacobian only where the
    /// hinge is active (its distance first); inactive rows get zero Jacobian rows.
    fn hinge_with(
        &self,
        s: &mut Scratch,
        states: &DMatrix<f64>,
        residual: &mut [f64],
        jac: &mut [DMatrix<f64>],
    ) {
        let d = self.position_dim;
        let spheres = self.body.sphere_count();
        s.fit(d, spheres, true);
        let a = states.column(self.keys[0]);
        let b = states.column(*self.keys.last().unwrap_or(&self.keys[0]));
        jac.iter_mut().for_each(|j| j.as_mut_slice().fill(0.0));
        for (j, w) in self.weights.iter().enumerate() {
            let p = &mut s.p[..d];
            self.point(a.as_slice(), b.as_slice(), w, p);
            let rows = &mut residual[j * spheres..(j + 1) * spheres];
            let (sdf, body, eps) = (&self.sdf, &self.body, self.epsilon);
            let mut active = |k: usize, c: &Vector3<f64>| {
                let r = body.radius(k);
                // Beyond the margin the row is inactive: `eps` marks it so.
                rows[k] = sdf.distance_below(c, eps + r).map_or(eps, |d| d - r);
                rows[k] < eps
            };
            let centres = &mut s.centres[..spheres];
            let cj = &mut s.cj[..spheres];
            self.body
                .centres_with_jacobians_of(p, centres, cj, &mut active);
            for k in 0..spheres {
                let row = j * spheres + k;
                if residual[row] >= eps {
                    residual[row] = 0.0;
                    continue;
                }
                let (dist, grad) = self.sdf.distance_gradient(&centres[k]);
                let h = eps - (dist - self.body.radius(k));
                if h <= 0.0 {
                    residual[row] = 0.0;
                    continue;
                }
                residual[row] = h;
                // ∂h/∂p = −∇sdfᵀ ∂c/∂p, then the curve's weights into [p; v] of each key.
                for c in 0..d {
                    let gp = -grad.dot(&cj[k].column(c));
                    jac[0][(row, c)] += w[0] * gp;
                    jac[0][(row, d + c)] += w[1] * gp;
                    if jac.len() > 1 {
                        jac[1][(row, c)] += w[2] * gp;
                        jac[1][(row, d + c)] += w[3] * gp;
                    }
                }
            }
        }
    }

    /// The hinge residuals `max(0, ε − g)` alone: a sphere's distance is evaluated only
    /// when it can be below the margin ([`SignedDistance::distance_below`]).
    fn hinge_values(&self, s: &mut Scratch, states: &DMatrix<f64>, residual: &mut [f64]) {
        let d = self.position_dim;
        let spheres = self.body.sphere_count();
        s.fit(d, spheres, false);
        let a = states.column(self.keys[0]);
        let b = states.column(*self.keys.last().unwrap_or(&self.keys[0]));
        for (j, w) in self.weights.iter().enumerate() {
            let p = &mut s.p[..d];
            self.point(a.as_slice(), b.as_slice(), w, p);
            let centres = &mut s.centres[..spheres];
            self.body.centres(p, centres, None);
            for (k, c) in centres.iter().enumerate() {
                let r = self.body.radius(k);
                residual[j * spheres + k] = self
                    .sdf
                    .distance_below(c, self.epsilon + r)
                    .map_or(0.0, |dist| (self.epsilon - (dist - r)).max(0.0));
            }
        }
    }
}

/// Per-thread buffers of the hinge evaluation (positions, sphere centres and their
/// Jacobians), grown on demand, so evaluating allocates nothing after the first call.
#[derive(Default)]
struct Scratch {
    p: Vec<f64>,
    centres: Vec<Vector3<f64>>,
    cj: Vec<DMatrix<f64>>,
}

impl Scratch {
    fn fit(&mut self, d: usize, spheres: usize, jacobians: bool) {
        if self.p.len() < d {
            self.p.resize(d, 0.0);
        }
        if self.centres.len() < spheres {
            self.centres.resize(spheres, Vector3::zeros());
        }
        if jacobians {
            if self.cj.len() < spheres {
                self.cj.resize(spheres, DMatrix::zeros(3, d));
            }
            for m in &mut self.cj[..spheres] {
                if m.ncols() != d {
                    *m = DMatrix::zeros(3, d);
                }
            }
        }
    }
}

thread_local! {
    static SCRATCH: std::cell::RefCell<Scratch> = std::cell::RefCell::new(Scratch::default());
}

impl ClearanceRows for HingeFactor {
    fn margin(&self) -> f64 {
        self.epsilon
    }

    fn clearance(
        &self,
        states: &DMatrix<f64>,
        values: &mut [f64],
        jacobians: Option<&mut [DMatrix<f64>]>,
    ) {
        self.clearances(states, values, jacobians);
    }
}

impl Factor for HingeFactor {
    fn kind(&self) -> &str {
        COLLISION_KIND
    }

    fn keys(&self) -> &[usize] {
        &self.keys
    }

    fn dim(&self) -> usize {
        self.weights.len() * self.body.sphere_count()
    }

    fn noise(&self) -> &NoiseModel {
        &self.noise
    }

    fn structure(&self) -> FactorStructure<'_> {
        FactorStructure::Clearance(self)
    }

    fn evaluate(
        &self,
        states: &DMatrix<f64>,
        residual: &mut [f64],
        jacobians: Option<&mut [DMatrix<f64>]>,
    ) {
        match jacobians {
            Some(jac) => {
                SCRATCH.with_borrow_mut(|s| self.hinge_with(s, states, residual, jac));
            }
            None => SCRATCH.with_borrow_mut(|s| self.hinge_values(s, states, residual)),
        }
    }
}
