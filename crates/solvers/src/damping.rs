//! [`Nielsen`]: the Levenberg-Marquardt damping `λ` both solvers share, and the
//! constants of its range. After an accepted step with gain ratio `ρ` (actual over
//! predicted decrease) `λ ← λ · max(1/3, 1 − (2ρ − 1)³)` and the growth factor `ν` is
//! reset; after a rejected one `λ ← max(λν, λ_min)`, `ν ← 2ν` (Nielsen, "Damping
//! parameter in Marquardt's method", 1999; Madsen, Nielsen & Tingleff, "Methods for
//! non-linear least squares problems", 2004, §3.2).

/// Largest damping tried before giving up on a step.
pub(crate) const MAX_DAMPING: f64 = 1e16;
/// Damping used when a step fails at zero damping (a factorisation or a subproblem).
pub(crate) const MIN_RETRY_DAMPING: f64 = 1e-9;
/// Floor of the diagonal in the Marquardt damping (a state no factor reads still moves
/// nowhere, but stays positive definite).
pub(crate) const DIAGONAL_FLOOR: f64 = 1e-12;

/// `Ok` for a damping factor `ν` a solve can use (finite, `> 1`), else the field and
/// what was expected.
pub(crate) fn check_factor(nu: f64) -> Result<(), crate::check::FieldProblem> {
    if nu.is_finite() && nu > 1.0 {
        Ok(())
    } else {
        Err((
            "damping_factor",
            format!("found {nu}, expected a finite value > 1"),
        ))
    }
}

/// The damping `λ` of a Levenberg-Marquardt solve and Nielsen's growth factor `ν`.
#[derive(Debug, Clone)]
pub(crate) struct Nielsen {
    /// The damping `λ`.
    pub(crate) lambda: f64,
    /// The growth factor after a rejection, `ν`; doubles with each rejection in a row.
    nu: f64,
    /// `ν` after an accepted step (the solver's `damping_factor`).
    factor: f64,
}

impl Nielsen {
    /// Start at `lambda` with growth factor `factor` (`> 1`).
    pub(crate) fn new(lambda: f64, factor: f64) -> Self {
        Nielsen {
            lambda,
            nu: factor,
            factor,
        }
    }

    /// After an accepted step of gain ratio `rho` (non-finite counts as 0): shrink `λ`
    /// by up to 3 on a step the model predicted well, keep it on a poor one; reset `ν`.
    pub(crate) fn accepted(&mut self, rho: f64) {
        let r = if rho.is_finite() {
            rho.clamp(0.0, 1.0)
        } else {
            0.0
        };
        self.lambda *= (1.0 - (2.0 * r - 1.0).powi(3)).max(1.0 / 3.0);
        self.nu = self.factor;
    }

    /// After an accepted step that says nothing about the model (a backtracked one):
    /// `λ` stays, `ν` is reset.
    pub(crate) fn kept(&mut self) {
        self.nu = self.factor;
    }

    /// After a rejected step: raise `λ`. Returns `false` once it passes
    /// [`MAX_DAMPING`] (the step cannot be made to work by damping).
    pub(crate) fn rejected(&mut self) -> bool {
        self.lambda = (self.lambda * self.nu).max(MIN_RETRY_DAMPING);
        self.nu *= 2.0;
        self.lambda <= MAX_DAMPING
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_perfect_step_divides_by_three_and_a_poor_one_keeps_lambda() {
        let mut d = Nielsen::new(9.0, 10.0);
        d.accepted(1.0);
        assert_eq!(d.lambda, 3.0);
        d.accepted(0.5);
        assert_eq!(d.lambda, 3.0, "1 − 0³ = 1");
        d.accepted(0.0);
        assert_eq!(d.lambda, 6.0, "1 − (−1)³ = 2");
        d.accepted(f64::NAN);
        assert_eq!(d.lambda, 12.0);
        d.accepted(7.0);
        assert_eq!(d.lambda, 4.0, "ρ above 1 counts as 1");
    }

    #[test]
    fn rejections_grow_lambda_by_a_doubling_factor_until_the_limit() {
        let mut d = Nielsen::new(0.0, 10.0);
        assert!(d.rejected());
        assert_eq!(
            d.lambda, MIN_RETRY_DAMPING,
            "zero damping retries at the floor"
        );
        assert!(d.rejected());
        assert_eq!(d.lambda, MIN_RETRY_DAMPING * 20.0);
        assert!(d.rejected());
        assert_eq!(d.lambda, MIN_RETRY_DAMPING * 20.0 * 40.0);
        d.kept();
        assert!(d.rejected());
        assert_eq!(d.lambda, MIN_RETRY_DAMPING * 20.0 * 40.0 * 10.0, "ν reset");
        let mut d = Nielsen::new(1e15, 10.0);
        assert!(d.rejected());
        assert!(!d.rejected(), "1e17 is past the limit");
    }
}
