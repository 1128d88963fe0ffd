//! [`OneSided`]: the one-sided model of hinge rows for Gauss-Newton. A hinge row is
//! `max(0, a(x))`. Gauss-Newton's model of it — `a + JΔ` where the row is on, nothing
//! where it is off — does not see a row that the step switches on: a long step runs
//! into an obstacle none of whose rows were on, and is rejected. The rows such a step
//! ran into join the model one-sided, `½ max(0, a + JΔ)²`: convex and piecewise
//! quadratic, so its damped minimiser is found by switching pieces (a semismooth
//! Newton iteration with line search): solve on the rows that are on, go along the way
//! to that piece's minimiser as far as the one-sided model keeps falling, switch on
//! exactly the rows whose moved argument is positive there, and repeat until no row
//! switches. The arguments and their Jacobians come from
//! [`Linearization::want_arguments`].

use clamp_api::FactorGraph;

use crate::linearize::Linearization;

/// Most safeguarded Newton steps of one line search.
const MAX_NEWTON: usize = 12;

/// One factor modelled one-sided: which rows are on in the piece in use, and its rows'
/// arguments at the current step `Δc` and at the piece's minimiser `Δ̂`.
struct Entry {
    factor: usize,
    on: Vec<bool>,
    current: Vec<f64>,
    target: Vec<f64>,
}

/// The one-sided model's piece in use, over the factors whose arguments a
/// linearisation keeps.
pub(crate) struct OneSided {
    entries: Vec<Entry>,
}

impl OneSided {
    /// An empty model.
    pub(crate) fn new() -> Self {
        OneSided {
            entries: Vec::new(),
        }
    }

    /// Whether no factor is modelled.
    pub(crate) fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// Start at the point of `lin` with `Δc = 0`, modelling every factor of `graph`
    /// whose arguments `lin` keeps; the rows on are those whose hinge is on there, so the
    /// first piece is Gauss-Newton's model.
    pub(crate) fn reset(&mut self, graph: &FactorGraph, lin: &Linearization) {
        self.entries.clear();
        for k in 0..graph.factors.len() {
            if let Some(a) = lin.arguments(k) {
                self.entries.push(Entry {
                    factor: k,
                    on: a.iter().map(|&v| v > 0.0).collect(),
                    current: a.to_vec(),
                    target: a.to_vec(),
                });
            }
        }
    }

    /// The moved arguments `a + JΔ̂` at the piece's minimiser `step` (`D (N+1)`,
    /// state-major).
    pub(crate) fn aim(&mut self, graph: &FactorGraph, lin: &Linearization, step: &[f64]) {
        let d = graph.state_dim;
        for e in &mut self.entries {
            let f = &graph.factors[e.factor];
            let Some(a) = lin.arguments(e.factor) else {
                continue;
            };
            let m = &mut e.target;
            m.copy_from_slice(a);
            let dim = m.len();
            for (p, &key) in f.keys().iter().enumerate() {
                let s = &step[key * d..(key + 1) * d];
                let j = lin.jacobian(e.factor, p);
                for (c, &sc) in s.iter().enumerate() {
                    if sc != 0.0 {
                        let col = &j[c * dim..(c + 1) * dim];
                        m.iter_mut().zip(col).for_each(|(v, x)| *v += x * sc);
                    }
                }
            }
        }
    }

    /// Slope and curvature of the damped one-sided model along `Δc + t (Δ̂ − Δc)` at
    /// `t`, given `kappa = dᵀ(JᵀJ + λD)d` of the piece in use (`d = Δ̂ − Δc`): the
    /// piece's damped quadratic falls along `d` to its minimum at `t = 1`; the rows on
    /// the other side from the piece's add their difference.
    fn derivatives(&self, kappa: f64, t: f64) -> (f64, f64) {
        let (mut slope, mut curv) = (kappa * (t - 1.0), kappa);
        for e in &self.entries {
            for ((&o, &c), &m) in e.on.iter().zip(&e.current).zip(&e.target) {
                let de = m - c;
                let v = c + t * de;
                if (v > 0.0) != o {
                    let sign = if o { -1.0 } else { 1.0 };
                    slope += sign * v * de;
                    curv += sign * de * de;
                }
            }
        }
        (slope, curv)
    }

    /// The step length `t ∈ (0, 1]` that minimises the damped one-sided model along
    /// `Δc + t (Δ̂ − Δc)` (convex and piecewise quadratic in `t`): safeguarded Newton
    /// on its slope, which is piecewise linear and increasing.
    pub(crate) fn search(&self, kappa: f64) -> f64 {
        if kappa.is_nan() || kappa <= 0.0 || self.derivatives(kappa, 1.0).0 <= 0.0 {
            return 1.0;
        }
        let (mut lo, mut hi, mut t) = (0.0, 1.0, 1.0);
        for _ in 0..MAX_NEWTON {
            let (slope, curv) = self.derivatives(kappa, t);
            if slope.abs() <= 1e-12 * kappa {
                break;
            }
            if slope > 0.0 {
                hi = t;
            } else {
                lo = t;
            }
            let newton = t - slope / curv;
            t = if curv > 0.0 && newton > lo && newton < hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
        }
        t
    }

    /// Move `Δc` by `t` towards the piece's minimiser; returns how many rows are now on
    /// the other side from the piece in use.
    pub(crate) fn advance(&mut self, t: f64) -> usize {
        let mut switched = 0;
        for e in &mut self.entries {
            for ((&o, c), &m) in e.on.iter().zip(e.current.iter_mut()).zip(&e.target) {
                *c += t * (m - *c);
                switched += usize::from((*c > 0.0) != o);
            }
        }
        switched
    }

    /// Switch to the piece on which `Δc` lies, telling `apply` for every modelled
    /// factor the rows that switch on and off (the assembly's update).
    pub(crate) fn switch(&mut self, mut apply: impl FnMut(usize, &[usize], &[usize])) {
        let (mut on, mut off) = (Vec::new(), Vec::new());
        for e in &mut self.entries {
            on.clear();
            off.clear();
            for (i, (o, v)) in e.on.iter_mut().zip(&e.current).enumerate() {
                let now = *v > 0.0;
                if now != *o {
                    if now {
                        on.push(i)
                    } else {
                        off.push(i)
                    };
                    *o = now;
                }
            }
            if on.is_empty() && off.is_empty() {
                continue;
            }
            apply(e.factor, &on, &off);
        }
    }

    /// What turns the decrease of the piece in use at `Δc`, `q(0) − q(Δc)`, into the
    /// one-sided model's, `m(0) − m(Δc)`: `(m(0) − q(0)) + (q(Δc) − m(Δc))`.
    pub(crate) fn correction(&self, lin: &Linearization) -> f64 {
        let mut c = 0.0;
        for e in &self.entries {
            let Some(a) = lin.arguments(e.factor) else {
                continue;
            };
            for ((&o, &ai), &mi) in e.on.iter().zip(a).zip(&e.current) {
                let (q0, qd) = if o { (ai * ai, mi * mi) } else { (0.0, 0.0) };
                c += 0.5 * (ai.max(0.0).powi(2) - q0 + qd - mi.max(0.0).powi(2));
            }
        }
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::rngs::StdRng;
    use rand::{Rng, SeedableRng};

    /// The damped one-sided model along the segment, up to a constant:
    /// `κ(½t² − t) + Σ [½ max(0, c + t e)² − on · ½ (c + t e)²]`.
    fn along(m: &OneSided, kappa: f64, t: f64) -> f64 {
        let mut v = kappa * (0.5 * t * t - t);
        for e in &m.entries {
            for ((&o, &c), &g) in e.on.iter().zip(&e.current).zip(&e.target) {
                let x = c + t * (g - c);
                v += 0.5 * x.max(0.0).powi(2) - if o { 0.5 * x * x } else { 0.0 };
            }
        }
        v
    }

    #[test]
    fn search_finds_the_minimum_along_the_segment() {
        let mut rng = StdRng::seed_from_u64(3);
        let mut rnd = || rng.random_range(-0.5..0.5);
        for case in 0..200 {
            let rows = 1 + case % 7;
            let current: Vec<f64> = (0..rows).map(|_| 2.0 * rnd()).collect();
            let target: Vec<f64> = (0..rows).map(|_| 4.0 * rnd()).collect();
            let m = OneSided {
                entries: vec![Entry {
                    factor: 0,
                    on: current.iter().map(|&c| c > 0.0).collect(),
                    current,
                    target,
                }],
            };
            // κ = dᵀ(JᵀJ + λD)d holds the on rows' (J d)² and more: the model is convex.
            let e = &m.entries[0];
            let on_rows: f64 =
                e.on.iter()
                    .zip(e.current.iter().zip(&e.target))
                    .filter(|(o, _)| **o)
                    .map(|(_, (c, t))| (t - c).powi(2))
                    .sum();
            let kappa = on_rows + 0.05 + rnd().abs() * 3.0;
            let t = m.search(kappa);
            assert!(t > 0.0 && t <= 1.0, "{t}");
            let best = (0..=20000)
                .map(|i| along(&m, kappa, i as f64 / 20000.0))
                .fold(f64::INFINITY, f64::min);
            let at = along(&m, kappa, t);
            assert!(
                at <= best + 1e-9,
                "case {case}: φ({t}) = {at} > grid {best}"
            );
        }
    }
}
