//! How inspect writes numbers, vectors, times and sampling rates: short, and exact enough
//! to compare.

/// A number in at most four decimals, or in scientific notation when it is very large or
/// small: `0.1742`, `1`, `-2.5e-7`.
pub(super) fn num(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    if x.abs() >= 1e5 || x.abs() < 1e-3 {
        return format!("{x:.3e}");
    }
    let s = format!("{x:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.into()
    }
}

/// A vector as `[a, b, c]`.
pub(super) fn vector(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|&x| num(x)).collect();
    format!("[{}]", parts.join(", "))
}

/// The time span of `times`: `t = 0 .. 5.413 s (5.413 s)`.
pub(super) fn span(times: &[f64]) -> String {
    match (times.first(), times.last()) {
        (Some(a), Some(b)) => format!("t = {} .. {} s ({} s)", num(*a), num(*b), num(b - a)),
        _ => "no times".into(),
    }
}

/// How `times` are spaced: `every 0.02174 s (46 Hz)` when uniformly, else the range of
/// the steps and the mean rate.
pub(super) fn sampling(times: &[f64]) -> String {
    let steps: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
    if steps.is_empty() {
        return "a single sample".into();
    }
    let min = steps.iter().copied().fold(f64::INFINITY, f64::min);
    let max = steps.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mean = (times[times.len() - 1] - times[0]) / steps.len() as f64;
    if max - min <= 1e-6 * max.abs() {
        format!("sampled every {} s ({} Hz)", num(mean), num(1.0 / mean))
    } else {
        format!(
            "sampled unevenly, steps {} .. {} s (mean {} Hz)",
            num(min),
            num(max),
            num(1.0 / mean)
        )
    }
}

/// `n thing` or `n things` (`n passes` for a word ending in `s`).
pub(super) fn count(n: usize, thing: &str) -> String {
    match (n, thing.ends_with('s')) {
        (1, _) => format!("1 {thing}"),
        (_, true) => format!("{n} {thing}es"),
        _ => format!("{n} {thing}s"),
    }
}

/// A fraction as a percentage with one decimal: `86.0%`.
pub(super) fn percent(fraction: f64) -> String {
    format!("{:.1}%", 100.0 * fraction)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short_and_parse_back() {
        assert_eq!(num(0.5), "0.5");
        assert_eq!(num(1.0), "1");
        assert_eq!(num(-0.30516), "-0.3052");
        assert_eq!(num(2.5e-7), "2.500e-7");
        assert_eq!(vector(&[0.0, -1.25]), "[0, -1.25]");
        assert_eq!(sampling(&[0.0, 0.5, 1.0]), "sampled every 0.5 s (2 Hz)");
        assert_eq!(count(1, "demo"), "1 demo");
        assert_eq!(count(0, "pass"), "0 passes");
        assert_eq!(percent(0.86), "86.0%");
    }
}
