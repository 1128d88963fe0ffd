//! Small linear-algebra checks shared by readers and learners.

use nalgebra::DMatrix;

use crate::error::{Error, InputKind, Location, Result};

/// The largest magnitude clamp reads for any number a user gives (a coordinate, a size,
/// a time, a parameter): beyond it squares and sums of squares overflow, so larger
/// values are refused where they are read instead of turning into `inf` later.
pub const MAX_MAGNITUDE: f64 = 1e150;

/// `None` when `v` is finite and at most [`MAX_MAGNITUDE`] in magnitude, else what is
/// wrong with it, to follow "found `v`, ".
pub fn out_of_range(v: f64) -> Option<(InputKind, String)> {
    if !v.is_finite() {
        Some((InputKind::NonFinite, "expected a finite number".into()))
    } else if v.abs() > MAX_MAGNITUDE {
        Some((
            InputKind::InvalidValue,
            format!("expected a number of magnitude at most {MAX_MAGNITUDE:e} (its square must not overflow)"),
        ))
    } else {
        None
    }
}

/// Smallest positive number whose square is a normal number, `√f64::MIN_POSITIVE`: the
/// least standard deviation, width or time step clamp divides by its square.
pub const MIN_SQUARABLE: f64 = 1.4916681462400413e-154;

/// Largest number whose square is finite, `√f64::MAX`: the most a standard deviation,
/// length or time span may be before its square overflows.
pub const MAX_SQUARABLE: f64 = 1.3407807929942596e154;

/// Relative tolerance on asymmetry: `|A − Aᵀ| ≤ tol · max(1, max|A|)`.
pub const SYMMETRY_TOLERANCE: f64 = 1e-9;

/// Check that `m` is `n × n`, finite, symmetric (to [`SYMMETRY_TOLERANCE`]) and positive
/// definite (its Cholesky factorisation exists). Errors name `origin` and `field`.
pub fn check_spd(m: &DMatrix<f64>, n: usize, origin: &str, field: &str) -> Result<()> {
    let loc = || Location::Field(field.to_string());
    if m.nrows() != n || m.ncols() != n {
        return Err(Error::input(
            origin,
            loc(),
            InputKind::WrongShape,
            format!("expected {n}×{n}, found {}×{}", m.nrows(), m.ncols()),
        ));
    }
    if m.iter().any(|v| !v.is_finite()) {
        return Err(Error::input(
            origin,
            loc(),
            InputKind::NonFinite,
            "expected finite entries",
        ));
    }
    if let Some((i, j)) = asymmetry(m) {
        return Err(Error::input(
            origin,
            loc(),
            InputKind::NotPositiveDefinite,
            format!(
                "not symmetric: entry ({i},{j}) = {} but ({j},{i}) = {}",
                m[(i, j)],
                m[(j, i)]
            ),
        ));
    }
    if m.clone().cholesky().is_none() {
        return Err(Error::input(
            origin,
            loc(),
            InputKind::NotPositiveDefinite,
            "symmetric but not positive definite (Cholesky factorisation fails)",
        ));
    }
    Ok(())
}

/// Check that `times` are finite and strictly increasing; errors name `origin` and the
/// index in the field `times`.
pub fn check_times(times: &[f64], origin: &str) -> Result<()> {
    if let Some(i) = times.iter().position(|t| !t.is_finite()) {
        return Err(Error::input(
            origin,
            Location::Field(format!("times[{i}]")),
            InputKind::NonFinite,
            "expected a finite time",
        ));
    }
    if let Some(i) = times.windows(2).position(|w| w[1] <= w[0]) {
        return Err(Error::input(
            origin,
            Location::Field(format!("times[{}]", i + 1)),
            InputKind::TimeNotIncreasing,
            format!("{} follows {}", times[i + 1], times[i]),
        ));
    }
    Ok(())
}

/// The first entry `(i, j)`, `j < i`, of the square `m` that differs from `(j, i)` by more
/// than [`SYMMETRY_TOLERANCE`] `· max(1, max|m|)`; `None` when `m` is symmetric to it.
pub fn asymmetry(m: &DMatrix<f64>) -> Option<(usize, usize)> {
    let n = m.nrows().min(m.ncols());
    let scale = m.amax().max(1.0);
    (0..n)
        .flat_map(|i| (0..i).map(move |j| (i, j)))
        .find(|&(i, j)| (m[(i, j)] - m[(j, i)]).abs() > SYMMETRY_TOLERANCE * scale)
}

/// Average the column-major `n × n` matrix `m` with its transpose, in place: exactly
/// symmetric afterwards, and unchanged when it already was.
pub fn symmetrise(m: &mut [f64], n: usize) {
    for i in 0..n {
        for j in 0..i {
            let s = 0.5 * (m[i + j * n] + m[j + i * n]);
            m[i + j * n] = s;
            m[j + i * n] = s;
        }
    }
}

/// Check that `m` is `rows × cols` with finite entries.
pub fn check_matrix(
    m: &DMatrix<f64>,
    rows: usize,
    cols: usize,
    origin: &str,
    field: &str,
) -> Result<()> {
    if m.nrows() != rows || m.ncols() != cols {
        return Err(Error::input(
            origin,
            Location::Field(field.to_string()),
            InputKind::WrongShape,
            format!("expected {rows}×{cols}, found {}×{}", m.nrows(), m.ncols()),
        ));
    }
    if m.iter().any(|v| !v.is_finite()) {
        return Err(Error::input(
            origin,
            Location::Field(field.to_string()),
            InputKind::NonFinite,
            "expected finite entries",
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spd_check_tells_asymmetric_from_indefinite() {
        let a = DMatrix::from_row_slice(2, 2, &[2.0, 1.0, 0.0, 2.0]);
        let e = check_spd(&a, 2, "p.json", "q").unwrap_err();
        assert!(e.to_string().contains("not symmetric"));
        let b = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0]);
        let e = check_spd(&b, 2, "p.json", "q").unwrap_err();
        assert!(e.to_string().contains("Cholesky"));
        assert!(check_spd(&DMatrix::identity(2, 2), 2, "p", "q").is_ok());
        let e = check_spd(&DMatrix::identity(3, 3), 2, "p", "q").unwrap_err();
        assert_eq!(e.input_kind(), Some(InputKind::WrongShape));
    }

    #[test]
    fn squarable_range_is_tight() {
        let square = |v: f64| std::hint::black_box(v) * v;
        assert!(square(MIN_SQUARABLE) >= f64::MIN_POSITIVE);
        assert!(square(f64::MIN_POSITIVE.sqrt()) >= f64::MIN_POSITIVE);
        let below = f64::from_bits(MIN_SQUARABLE.to_bits() - 1);
        assert!(square(below) < f64::MIN_POSITIVE);
        assert!(square(MAX_SQUARABLE).is_finite());
        let above = f64::from_bits(MAX_SQUARABLE.to_bits() + 1);
        assert!(square(above).is_infinite());
    }
}
