//! [`MappedFactor`]: an affine factor over *task* states composed with a [`TaskMap`], so
//! that a prior learned in task space (paper eqs. 4–5) or a task-space event acts on
//! joint states: `h(x) = Σ_k A_k m(x_{key_k}) − b`, with Jacobians `A_k ∂m/∂x` that keep
//! the `∂(J q̇)/∂q` block of the map.

use std::sync::Arc;

use clamp_api::{Factor, FactorStructure, GaussMarkovPrior, NoiseModel, Result, TaskMap};
use nalgebra::DMatrix;

use super::linear::LinearFactor;
use super::map_cache::MapCache;
use super::prior::{initial_factor, transition_factor};

/// A [`LinearFactor`] over task states `m(x)` of joint states `x`.
pub struct MappedFactor {
    inner: LinearFactor,
    map: Arc<dyn TaskMap>,
    /// Shared with the factors that map the same states, if any.
    cache: Option<Arc<MapCache>>,
}

impl MappedFactor {
    /// Compose `inner` (whose matrices have `2 m` columns, `m` the map's task positions)
    /// with `map`. Panics when the shapes disagree (a programming error: callers check
    /// the prior's and events' dimensions against the map first).
    pub fn new(inner: LinearFactor, map: Arc<dyn TaskMap>) -> Self {
        let task = 2 * map.task_position_dim();
        assert!(
            inner.coefficients().iter().all(|a| a.ncols() == task),
            "the factor's matrices must read task states of {task} entries"
        );
        MappedFactor {
            inner,
            map,
            cache: None,
        }
    }

    /// [`MappedFactor::new`] mapping its states through `cache`, shared with the other
    /// factors of the graph that read them.
    pub fn with_cache(inner: LinearFactor, map: Arc<dyn TaskMap>, cache: Arc<MapCache>) -> Self {
        MappedFactor {
            cache: Some(cache),
            ..MappedFactor::new(inner, map)
        }
    }

    /// The task-space factor it composes.
    pub fn inner(&self) -> &LinearFactor {
        &self.inner
    }
}

impl Factor for MappedFactor {
    fn kind(&self) -> &str {
        self.inner.kind()
    }

    fn keys(&self) -> &[usize] {
        self.inner.keys()
    }

    fn dim(&self) -> usize {
        self.inner.dim()
    }

    fn noise(&self) -> &NoiseModel {
        self.inner.noise()
    }

    fn structure(&self) -> FactorStructure<'_> {
        FactorStructure::Smooth(self.inner.role())
    }

    fn evaluate(
        &self,
        states: &DMatrix<f64>,
        residual: &mut [f64],
        mut jacobians: Option<&mut [DMatrix<f64>]>,
    ) {
        let task = 2 * self.map.task_position_dim();
        let joint = 2 * self.map.joint_position_dim();
        let mut y = vec![0.0; task];
        let mut m = jacobians.as_ref().map(|_| DMatrix::zeros(task, joint));
        for (r, b) in residual.iter_mut().zip(self.inner.target().iter()) {
            *r = -b;
        }
        for (p, (a, &key)) in self
            .inner
            .coefficients()
            .iter()
            .zip(self.inner.keys())
            .enumerate()
        {
            let x = states.column(key);
            let x = &x.as_slice()[..joint];
            match &self.cache {
                Some(c) => c.map(self.map.as_ref(), key, x, &mut y, m.as_mut()),
                None => self.map.map(x, &mut y, m.as_mut()),
            }
            for (i, r) in residual.iter_mut().enumerate() {
                *r += (0..task).map(|j| a[(i, j)] * y[j]).sum::<f64>();
            }
            if let (Some(jac), Some(m)) = (jacobians.as_deref_mut(), m.as_ref()) {
                jac[p].gemm(1.0, a, m, 0.0);
            }
        }
    }
}

/// The prior's factors acting through `map`: the initial factor
/// `‖m(x_0) − μ0‖²_{Σ0⁻¹}` and one transition factor `‖m(x_{i+1}) − Φ m(x_i) − u‖²_{Q⁻¹}`
/// per step, kind [`PRIOR_KIND`](super::PRIOR_KIND). The prior must be over the map's
/// task positions. The factors share one [`MapCache`], so each linearisation maps every
/// state once.
pub fn mapped_prior_factors(
    prior: &GaussMarkovPrior,
    map: &Arc<dyn TaskMap>,
) -> Result<Vec<Box<dyn Factor>>> {
    let cache = Arc::new(MapCache::new(prior.steps() + 1));
    let mut out: Vec<Box<dyn Factor>> = Vec::with_capacity(prior.steps() + 1);
    out.push(Box::new(MappedFactor::with_cache(
        initial_factor(prior)?,
        map.clone(),
        cache.clone(),
    )));
    for i in 0..prior.steps() {
        out.push(Box::new(MappedFactor::with_cache(
            transition_factor(prior, i)?,
            map.clone(),
            cache.clone(),
        )));
    }
    Ok(out)
}
