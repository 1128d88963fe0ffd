//! [`GaussMarkovPrior`]: the learned skill model, a linear time-varying Gauss-Markov
//! process `x_{i+1} = Φ_{i+1} x_i + u_{i+1} + w`, `w ~ N(0, Q_{i+1})`, `x_0 ~ N(μ0, Σ0)`
//! (paper eqs. 4–5).

use nalgebra::{DMatrix, DVector};

use crate::error::{Error, InputKind, Location, Result};
use crate::linalg::{asymmetry, check_matrix, check_spd, check_times};

/// One step of the dynamics: `x_{i+1} = phi · x_i + u + w`, `w ~ N(0, q)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Transition {
    /// Transition matrix `Φ_{i+1}` (`D × D`).
    pub phi: DMatrix<f64>,
    /// Bias `u_{i+1}` (`D`).
    pub u: DVector<f64>,
    /// Process noise covariance `Q_{i+1}` (`D × D`, symmetric positive definite).
    pub q: DMatrix<f64>,
}

/// A Gaussian trajectory prior over `N+1` states of dimension `D = 2d`.
#[derive(Debug, Clone, PartialEq)]
pub struct GaussMarkovPrior {
    names: Vec<String>,
    times: Vec<f64>,
    initial_mean: DVector<f64>,
    initial_cov: DMatrix<f64>,
    transitions: Vec<Transition>,
}

impl GaussMarkovPrior {
    /// Build and validate a prior: `d` names, `N+1` strictly increasing finite times, an
    /// initial Gaussian of dimension `2d` with SPD covariance, and `N` transitions with
    /// `D × D` `phi`, `D` `u` and SPD `q`. `origin` names the source in errors.
    pub fn new(
        origin: &str,
        names: Vec<String>,
        times: Vec<f64>,
        initial_mean: DVector<f64>,
        initial_cov: DMatrix<f64>,
        transitions: Vec<Transition>,
    ) -> Result<Self> {
        crate::trajectory::check_names(&names, origin)?;
        if transitions.is_empty() {
            return Err(Error::input(
                origin,
                Location::Field("transitions".into()),
                InputKind::TooFewRows,
                "found no transition, expected at least one (a prior spans two times or more)",
            ));
        }
        let dim = 2 * names.len();
        if times.len() != transitions.len() + 1 {
            return Err(Error::input(
                origin,
                Location::Field("times".into()),
                InputKind::WrongShape,
                format!(
                    "{} times for {} transitions, expected {}",
                    times.len(),
                    transitions.len(),
                    transitions.len() + 1
                ),
            ));
        }
        check_times(&times, origin)?;
        let mean = DMatrix::from_column_slice(initial_mean.len(), 1, initial_mean.as_slice());
        check_matrix(&mean, dim, 1, origin, "initial.mean")?;
        check_spd(&initial_cov, dim, origin, "initial.cov")?;
        for (i, tr) in transitions.iter().enumerate() {
            check_matrix(&tr.phi, dim, dim, origin, &format!("transitions[{i}].phi"))?;
            let u = DMatrix::from_column_slice(tr.u.len(), 1, tr.u.as_slice());
            check_matrix(&u, dim, 1, origin, &format!("transitions[{i}].u"))?;
            check_spd(&tr.q, dim, origin, &format!("transitions[{i}].q"))?;
        }
        Ok(GaussMarkovPrior {
            names,
            times,
            initial_mean,
            initial_cov,
            transitions,
        })
    }

    /// [`GaussMarkovPrior::new`] for producers that have already factored every covariance
    /// (a learner that floors them through a Cholesky test): in release builds everything
    /// `new` checks is checked except the Cholesky factorisation of `Σ0` and every `Q`
    /// (without per-field allocation); whenever a check fails, and in debug builds always,
    /// `new` itself runs and reports. Readers of files use `new`.
    pub fn new_factored(
        origin: &str,
        names: Vec<String>,
        times: Vec<f64>,
        initial_mean: DVector<f64>,
        initial_cov: DMatrix<f64>,
        transitions: Vec<Transition>,
    ) -> Result<Self> {
        let dim = 2 * names.len();
        let finite = |m: &[f64]| m.iter().all(|v| v.is_finite());
        let fits = |m: &DMatrix<f64>| m.shape() == (dim, dim) && finite(m.as_slice());
        let sym = |m: &DMatrix<f64>| fits(m) && asymmetry(m).is_none();
        let vector = |v: &DVector<f64>| v.len() == dim && finite(v.as_slice());
        let cheap = !cfg!(debug_assertions)
            && crate::trajectory::check_names(&names, origin).is_ok()
            && !transitions.is_empty()
            && times.len() == transitions.len() + 1
            && check_times(&times, origin).is_ok()
            && vector(&initial_mean)
            && sym(&initial_cov)
            && transitions
                .iter()
                .all(|t| fits(&t.phi) && vector(&t.u) && sym(&t.q));
        if !cheap {
            return Self::new(origin, names, times, initial_mean, initial_cov, transitions);
        }
        Ok(GaussMarkovPrior {
            names,
            times,
            initial_mean,
            initial_cov,
            transitions,
        })
    }

    /// Position coordinate names (`d`).
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Number of position coordinates `d`.
    pub fn position_dim(&self) -> usize {
        self.names.len()
    }

    /// State dimension `D = 2d`.
    pub fn state_dim(&self) -> usize {
        2 * self.names.len()
    }

    /// Number of transitions `N` (the prior covers `N+1` states).
    pub fn steps(&self) -> usize {
        self.transitions.len()
    }

    /// Times `t_0..t_N`.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// Initial mean `μ0`.
    pub fn initial_mean(&self) -> &DVector<f64> {
        &self.initial_mean
    }

    /// Initial covariance `Σ0`.
    pub fn initial_cov(&self) -> &DMatrix<f64> {
        &self.initial_cov
    }

    /// Transitions `1..N`; entry `i` maps state `i` to state `i+1`.
    pub fn transitions(&self) -> &[Transition] {
        &self.transitions
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) fn tiny(n: usize) -> (Vec<String>, Vec<f64>, Vec<Transition>) {
        let tr = Transition {
            phi: DMatrix::identity(2, 2),
            u: DVector::zeros(2),
            q: DMatrix::identity(2, 2) * 0.01,
        };
        (
            vec!["x".into()],
            (0..=n).map(|i| i as f64).collect(),
            vec![tr; n],
        )
    }

    #[test]
    fn valid_prior_is_accepted() {
        let (names, times, trs) = tiny(3);
        let p = GaussMarkovPrior::new(
            "p",
            names,
            times,
            DVector::zeros(2),
            DMatrix::identity(2, 2),
            trs,
        )
        .unwrap();
        assert_eq!(p.steps(), 3);
        assert_eq!(p.state_dim(), 2);
    }

    #[test]
    fn new_factored_accepts_what_new_accepts_and_reports_its_errors() {
        let (names, times, trs) = tiny(2);
        let make = |trs: Vec<Transition>| {
            GaussMarkovPrior::new_factored(
                "p",
                names.clone(),
                times.clone(),
                DVector::zeros(2),
                DMatrix::identity(2, 2),
                trs,
            )
        };
        assert_eq!(make(trs.clone()).unwrap().steps(), 2);
        let mut bad = trs;
        bad[1].q[(0, 1)] = 1.0;
        let e = make(bad).unwrap_err();
        assert!(e.to_string().contains("transitions[1].q"), "{e}");
    }

    #[test]
    fn indefinite_q_is_named() {
        let (names, times, mut trs) = tiny(3);
        trs[2].q[(1, 1)] = -1.0;
        let e = GaussMarkovPrior::new(
            "p.json",
            names,
            times,
            DVector::zeros(2),
            DMatrix::identity(2, 2),
            trs,
        )
        .unwrap_err();
        assert_eq!(e.input_kind(), Some(InputKind::NotPositiveDefinite));
        assert!(e.to_string().contains("transitions[2].q"), "{e}");
    }
}
