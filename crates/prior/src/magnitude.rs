//! Range checks of the numbers the learners square and sum, so that a demonstration
//! whose values would overflow (or a time grid whose steps would under- or overflow) is
//! refused up front as bad input naming the demo and the column, instead of failing
//! deep inside a learner ("the normal equations do not factor") or blaming a derived
//! quantity.
//!
//! - **Values**: every coordinate's sum of squares over a demo's samples, and over all
//!   demos learned together, must stay below [`MAX_SUM_OF_SQUARES`]: the learners sum
//!   `w x xᵀ` over all states, and the headroom keeps the few further sums and products
//!   they form finite. A single value is thus at most `√MAX_SUM_OF_SQUARES ≈ 1.3e148`.
//! - **Times**: a demo's span and each of its steps must have a square that is a normal,
//!   finite number ([`MIN_TIME_STEP`] ≤ step, span ≤ [`MAX_TIME_SPAN`]): the spline and
//!   the Hermite curves multiply steps with steps.

use clamp_api::nalgebra::DMatrix;
use clamp_api::{Error, InputKind, Location, Result, Trajectory};

/// Largest sum of squares of one coordinate (over a demo, and over all demos learned
/// together): `f64::MAX · 2⁻⁴⁰ ≈ 1.6e296`.
pub const MAX_SUM_OF_SQUARES: f64 = f64::MAX / (1u64 << 40) as f64;

/// Smallest time step (s): `√f64::MIN_POSITIVE`, so that its square is a normal number.
pub const MIN_TIME_STEP: f64 = clamp_api::linalg::MIN_SQUARABLE;

/// Largest time span (s): `√f64::MAX`, so that its square is finite.
pub const MAX_TIME_SPAN: f64 = clamp_api::linalg::MAX_SQUARABLE;

/// A number as people read it: plain when moderate, in scientific notation otherwise.
fn num(v: f64) -> String {
    if v == 0.0 || (1e-4..1e6).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// Check the time column of `origin` (field `t`): its span and every step within
/// [`MIN_TIME_STEP`] ..= [`MAX_TIME_SPAN`]. Times must already be finite and strictly
/// increasing.
pub fn check_time_steps(origin: &str, times: &[f64]) -> Result<()> {
    let bad = |message: String| {
        Error::input(
            origin,
            Location::Field("t".into()),
            InputKind::InvalidValue,
            message,
        )
    };
    let (first, last) = (times[0], times[times.len() - 1]);
    let span = last - first;
    if !(0.0..=MAX_TIME_SPAN).contains(&span) {
        return Err(bad(format!(
            "found a time span of {} s (t = {} .. {}), whose square overflows; expected a \
             span of at most {MAX_TIME_SPAN:.3e} s (rescale the time column)",
            num(span),
            num(first),
            num(last)
        )));
    }
    if let Some(i) = times
        .windows(2)
        .position(|w| !(MIN_TIME_STEP..=f64::INFINITY).contains(&(w[1] - w[0])))
    {
        return Err(bad(format!(
            "found a time step of {} s between samples {i} and {} (t = {} and {}), whose \
             square underflows; expected steps of at least {MIN_TIME_STEP:.3e} s (rescale \
             the time column)",
            num(times[i + 1] - times[i]),
            i + 1,
            num(times[i]),
            num(times[i + 1])
        )));
    }
    Ok(())
}

/// Check the values of `origin`: row `r` of `values` is the coordinate `names[r]` at
/// the samples `times` (`what` says what the values are, e.g. "sample" or "state of the
/// preprocessed demo"). Every value's square and every row's sum of squares must stay
/// below [`MAX_SUM_OF_SQUARES`]; with `totals` (one per row, running over the demos
/// learned together) the sums are added to it and the total must too. Errors name
/// `origin` and the column. Returns each row's sum of squares.
pub fn check_square_sums(
    origin: &str,
    names: &[String],
    times: &[f64],
    values: &DMatrix<f64>,
    what: &str,
    totals: Option<&mut [f64]>,
) -> Result<Vec<f64>> {
    let bad = |r: usize, message: String| {
        Error::input(
            origin,
            Location::Field(names[r].clone()),
            InputKind::InvalidValue,
            format!("{message}; expected values whose squares sum to at most {MAX_SUM_OF_SQUARES:.3e} (rescale the coordinate)"),
        )
    };
    let mut sums = vec![0.0; values.nrows()];
    for (c, column) in values.column_iter().enumerate() {
        for (r, &v) in column.iter().enumerate() {
            let sq = v * v;
            if !(0.0..=MAX_SUM_OF_SQUARES).contains(&sq) {
                return Err(bad(
                    r,
                    format!(
                        "found {} at {what} {c} (t = {}), whose square overflows",
                        num(v),
                        num(times[c])
                    ),
                ));
            }
            sums[r] += sq;
            if !(0.0..=MAX_SUM_OF_SQUARES).contains(&sums[r]) {
                return Err(bad(
                    r,
                    format!(
                        "the sum of squares of `{}` overflows at {what} {c} (t = {})",
                        names[r],
                        num(times[c])
                    ),
                ));
            }
        }
    }
    if let Some(totals) = totals {
        for (r, (t, s)) in totals.iter_mut().zip(&sums).enumerate() {
            *t += s;
            if !(0.0..=MAX_SUM_OF_SQUARES).contains(t) {
                return Err(bad(
                    r,
                    format!(
                        "the sum of squares of `{}` over the demos learned together \
                         overflows with this demo",
                        names[r]
                    ),
                ));
            }
        }
    }
    Ok(sums)
}

/// Check the states of trajectories learned together (`origin(k)` names trajectory
/// `k`): every coordinate's sums of squares per trajectory, and running in `totals`
/// (one per state coordinate; start from zeros, or from what a learner already holds)
/// over all of them, within [`MAX_SUM_OF_SQUARES`]. `what` says what the states are.
pub fn check_learned_together(
    trajectories: &[Trajectory],
    origin: &dyn Fn(usize) -> String,
    what: &str,
    totals: &mut [f64],
) -> Result<()> {
    let Some(first) = trajectories.first() else {
        return Ok(());
    };
    let mut names = first.names().to_vec();
    names.extend(first.velocity_names());
    for (k, t) in trajectories.iter().enumerate() {
        check_square_sums(
            &origin(k),
            &names,
            t.times(),
            t.states(),
            what,
            Some(&mut *totals),
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names() -> Vec<String> {
        vec!["x".into(), "dx".into()]
    }

    #[test]
    fn squares_that_overflow_are_named() {
        let t = [0.0, 1.0];
        let v = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 3.0, 1e200]);
        let e = check_square_sums("a.csv", &names(), &t, &v, "sample", None).unwrap_err();
        let s = e.to_string();
        assert!(e.is_bad_input());
        assert!(
            s.starts_with("a.csv: field `dx`") && s.contains("1e200"),
            "{s}"
        );
        let ok = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 3.0, 4.0]);
        let sums = check_square_sums("a.csv", &names(), &t, &ok, "sample", None).unwrap();
        assert_eq!(sums, vec![5.0, 25.0]);
    }

    #[test]
    fn sums_over_a_demo_and_over_the_demos_are_bounded() {
        let big = MAX_SUM_OF_SQUARES.sqrt() * 0.9;
        let t = [0.0, 1.0];
        let v = DMatrix::from_row_slice(2, 2, &[big, big, 0.0, 0.0]);
        let e = check_square_sums("a.csv", &names(), &t, &v, "sample", None).unwrap_err();
        assert!(e.to_string().contains("sum of squares of `x`"), "{e}");
        let one = DMatrix::from_row_slice(2, 2, &[big, 0.0, 0.0, 0.0]);
        let mut totals = vec![0.0; 2];
        check_square_sums("a.csv", &names(), &t, &one, "sample", Some(&mut totals)).unwrap();
        let e = check_square_sums("b.csv", &names(), &t, &one, "sample", Some(&mut totals))
            .unwrap_err();
        assert!(e.to_string().starts_with("b.csv: field `x`"), "{e}");
        assert!(e.to_string().contains("demos learned together"), "{e}");
    }

    #[test]
    fn time_spans_and_steps_are_bounded() {
        assert!(check_time_steps("a.csv", &[0.0, 1.0, 2.0]).is_ok());
        let e = check_time_steps("a.csv", &[0.0, 1e300, 2e300]).unwrap_err();
        assert!(e.to_string().starts_with("a.csv: field `t`"), "{e}");
        assert!(e.to_string().contains("span"), "{e}");
        let e = check_time_steps("a.csv", &[0.0, 1e-160, 1.0]).unwrap_err();
        assert!(e.to_string().contains("time step"), "{e}");
    }
}
