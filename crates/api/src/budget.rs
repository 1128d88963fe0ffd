//! The memory budget: every size a user controls (columns, states, steps, clearance
//! checks, the prior's blocks) is checked against it before anything is allocated, so no
//! input aborts the process or swaps the machine; the refusal is bad input naming what
//! was asked for, how much memory it needs and how to raise the limit.
//!
//! The limit is process-wide: [`DEFAULT_BYTES`] unless the environment variable
//! [`ENV_VAR`] (a number of GiB, e.g. `CLAMP_MEMORY_GB=16`) or the command line's
//! `--memory-gb` sets it ([`set_limit_bytes`]).

use std::sync::atomic::{AtomicU64, Ordering};

use crate::error::{Error, InputKind, Location, Result};

/// The default budget: 4 GiB.
pub const DEFAULT_BYTES: u64 = 4 << 30;

/// The environment variable that sets the budget in GiB.
pub const ENV_VAR: &str = "CLAMP_MEMORY_GB";

/// 0 = not set yet (read the environment on first use).
static LIMIT: AtomicU64 = AtomicU64::new(0);

/// Set the budget in bytes for the rest of the process (at least 1 MiB).
pub fn set_limit_bytes(bytes: u64) {
    LIMIT.store(bytes.max(1 << 20), Ordering::Relaxed);
}

/// Parse a budget in GiB as given on the command line or in [`ENV_VAR`]: a finite
/// positive number.
pub fn parse_gib(text: &str, origin: &str) -> Result<u64> {
    let gb: f64 = text.trim().parse().map_err(|_| {
        Error::input(
            origin,
            Location::Whole,
            InputKind::NotANumber,
            format!("found `{text}`, expected a memory budget in GiB, e.g. `8`"),
        )
    })?;
    if !(gb.is_finite() && gb > 0.0 && gb <= 1.0e6) {
        return Err(Error::input(
            origin,
            Location::Whole,
            InputKind::InvalidValue,
            format!("found `{text}`, expected a memory budget in GiB above 0 and at most 1e6"),
        ));
    }
    Ok((gb * (1u64 << 30) as f64) as u64)
}

/// The budget in bytes now in force.
pub fn limit_bytes() -> u64 {
    match LIMIT.load(Ordering::Relaxed) {
        0 => {
            let bytes = std::env::var(ENV_VAR)
                .ok()
                .and_then(|v| parse_gib(&v, ENV_VAR).ok())
                .unwrap_or(DEFAULT_BYTES);
            LIMIT.store(bytes, Ordering::Relaxed);
            bytes
        }
        b => b,
    }
}

/// The bytes of `count` values of `f64`, saturating (never overflows).
pub fn f64s(count: u128) -> u128 {
    count.saturating_mul(8)
}

/// Refuse a request of `bytes` above the budget: bad input from `origin` at `location`,
/// saying `what` was asked for (e.g. "100000 columns × 10000 rows"), the memory it needs
/// and how to raise the budget.
pub fn require(bytes: u128, origin: &str, location: Location, what: &str) -> Result<()> {
    let limit = limit_bytes() as u128;
    if bytes <= limit {
        return Ok(());
    }
    Err(Error::input(
        origin,
        location,
        InputKind::InvalidSize,
        format!(
            "{what} needs about {} of memory, above the budget of {}; expected a smaller \
             input, or raise the budget with `--memory-gb` or {ENV_VAR}",
            human(bytes),
            human(limit)
        ),
    ))
}

/// A byte count for people: `1.5 GiB`, `12 MiB`.
pub fn human(bytes: u128) -> String {
    let b = bytes as f64;
    const GIB: f64 = (1u64 << 30) as f64;
    const MIB: f64 = (1u64 << 20) as f64;
    if b >= GIB {
        format!("{:.1} GiB", b / GIB)
    } else {
        format!("{:.0} MiB", (b / MIB).max(1.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_above_and_names_what() {
        let e = require(u128::MAX, "demo.csv", Location::Whole, "300 columns").unwrap_err();
        let s = e.to_string();
        assert!(e.is_bad_input());
        assert!(
            s.contains("demo.csv") && s.contains("300 columns") && s.contains("--memory-gb"),
            "{s}"
        );
        assert!(require(1024, "x", Location::Whole, "a little").is_ok());
    }

    #[test]
    fn parses_gib() {
        assert_eq!(parse_gib("2", "--memory-gb").unwrap(), 2 << 30);
        for bad in ["0", "-1", "nan", "inf", "x", "1e9"] {
            assert!(parse_gib(bad, "--memory-gb").is_err(), "{bad}");
        }
    }
}
