//! `[[case_grid]]` tables: many cases from one, their starts (and goals) on a grid or
//! sampled with a seed in a box.
//!
//! ```toml
//! [[case_grid]]
//! name = "start"                       # the cases are start-01, start-02, ...
//! scene = "room_displaced"             # and every other key of a [[case]]
//! start = { min = [-0.4, -0.1, 0.15], max = [0.1, -0.05, 0.25], steps = [3, 1, 2] }
//! # start = { min = [..], max = [..], samples = 100, seed = 7 }   # uniform in the box
//! # goal = [0, -0.69, 0.07]            # a position, or a grid or samples as start
//! ```
//!
//! `steps` gives the number of points along each coordinate (from `min` to `max`; 1:
//! `min` only). Starts and goals combine as a Cartesian product, the goal varying
//! fastest; the cases are numbered from 1 with as many digits as the largest number.

use rand::{Rng, SeedableRng};

use super::err;
use super::sections::case;
use super::Case;
use crate::api::io::{deny_unknown, float_list};
use crate::api::{InputKind, Result};

/// The most cases one `[[case_grid]]` may make.
const MAX_CASES: usize = 100_000;

/// The cases of the `[[case_grid]]` table `t`, at `field` of `origin`.
pub(super) fn grid_cases(t: &toml::Table, origin: &str, field: &str) -> Result<Vec<Case>> {
    // Every key of a [[case]], checked as one (the name is the stem of the cases').
    let mut template = t.clone();
    template.remove("start");
    template.remove("goal");
    let template = case(&template, origin, field)?;
    let name = template.name.clone();
    let points = |key: &str| -> Result<Vec<Option<Vec<f64>>>> {
        match t.get(key) {
            None => Ok(vec![None]),
            Some(v) => Ok(positions(v, origin, &format!("{field}.{key}"))?
                .into_iter()
                .map(Some)
                .collect()),
        }
    };
    let (starts, goals) = (points("start")?, points("goal")?);
    let count = starts.len() * goals.len();
    if count > MAX_CASES {
        return Err(err(
            origin,
            field,
            InputKind::InvalidValue,
            format!("makes {count} cases; expected at most {MAX_CASES}"),
        ));
    }
    let digits = count.to_string().len();
    let mut cases = Vec::with_capacity(count);
    for s in &starts {
        for g in &goals {
            let mut c = template.clone();
            c.field = format!("{field}[{}]", cases.len() + 1);
            c.name = format!("{name}-{:0digits$}", cases.len() + 1);
            c.start = s.clone();
            c.goal = g.clone();
            cases.push(c);
        }
    }
    Ok(cases)
}

/// A position (a list), or a grid or samples in a box (a table), at `field`.
fn positions(v: &toml::Value, origin: &str, field: &str) -> Result<Vec<Vec<f64>>> {
    let t = match v {
        toml::Value::Table(t) => t,
        other => return Ok(vec![float_list(other, origin, field)?]),
    };
    deny_unknown(
        t,
        &["min", "max", "steps", "samples", "seed"],
        origin,
        field,
    )?;
    let corner = |key: &str| -> Result<Vec<f64>> {
        let f = format!("{field}.{key}");
        let v = t.get(key).ok_or_else(|| {
            err(
                origin,
                &f,
                InputKind::MissingField,
                format!("expected `{key}`, a corner of the box"),
            )
        })?;
        float_list(v, origin, &f)
    };
    let (min, max) = (corner("min")?, corner("max")?);
    if min.len() != max.len() || min.is_empty() {
        return Err(err(
            origin,
            &format!("{field}.max"),
            InputKind::InvalidValue,
            format!(
                "has {} coordinates and min {}; expected as many, at least one",
                max.len(),
                min.len()
            ),
        ));
    }
    match (t.get("steps"), t.get("samples")) {
        (Some(s), None) => {
            let f = format!("{field}.steps");
            let steps = counts(s, min.len(), origin, &f)?;
            let total = steps.iter().fold(1usize, |a, &n| a.saturating_mul(n));
            if total > MAX_CASES {
                return Err(err(
                    origin,
                    &f,
                    InputKind::InvalidValue,
                    format!("makes {total} points; expected at most {MAX_CASES}"),
                ));
            }
            Ok(lattice(&min, &max, &steps))
        }
        (None, Some(n)) => {
            let f = format!("{field}.samples");
            let n = count(n, origin, &f)?;
            let seed = match t.get("seed") {
                None => 1,
                Some(v) => count(v, origin, &format!("{field}.seed"))? as u64,
            };
            let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
            Ok((0..n)
                .map(|_| {
                    min.iter()
                        .zip(&max)
                        .map(|(a, b)| a + (b - a) * rng.random::<f64>())
                        .collect()
                })
                .collect())
        }
        _ => Err(err(
            origin,
            field,
            InputKind::InvalidValue,
            "expected either `steps` (a grid) or `samples` (with an optional `seed`)",
        )),
    }
}

/// A positive integer at `field`.
fn count(v: &toml::Value, origin: &str, field: &str) -> Result<usize> {
    match v {
        toml::Value::Integer(i) if *i >= 1 && (*i as u64) <= MAX_CASES as u64 => Ok(*i as usize),
        other => Err(err(
            origin,
            field,
            InputKind::InvalidValue,
            format!("found `{other}`, expected an integer from 1 to {MAX_CASES}"),
        )),
    }
}

/// Points per coordinate: one integer for every coordinate, or one each.
fn counts(v: &toml::Value, dim: usize, origin: &str, field: &str) -> Result<Vec<usize>> {
    match v {
        toml::Value::Array(a) if a.len() == dim => a
            .iter()
            .enumerate()
            .map(|(k, x)| count(x, origin, &format!("{field}[{k}]")))
            .collect(),
        toml::Value::Array(a) => Err(err(
            origin,
            field,
            InputKind::InvalidValue,
            format!("has {} counts; expected {dim}, one per coordinate", a.len()),
        )),
        other => Ok(vec![count(other, origin, field)?; dim]),
    }
}

/// The grid from `min` to `max` with `steps` points per coordinate, the last coordinate
/// varying fastest.
fn lattice(min: &[f64], max: &[f64], steps: &[usize]) -> Vec<Vec<f64>> {
    super::index_product(steps)
        .into_iter()
        .map(|p| {
            p.iter()
                .zip(min.iter().zip(max).zip(steps))
                .map(|(&i, ((a, b), &n))| {
                    let f = if n == 1 {
                        0.0
                    } else {
                        i as f64 / (n - 1) as f64
                    };
                    // Rounded to 1e-12 so that grid points read as written (0.1, not
                    // 0.09999999999999998).
                    ((a + (b - a) * f) * 1e12).round() / 1e12
                })
                .collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cases(text: &str) -> Result<Vec<Case>> {
        let t: toml::Table = toml::from_str(text).unwrap();
        grid_cases(&t, "exp.toml", "case_grid[1]")
    }

    #[test]
    fn a_grid_and_samples_make_numbered_cases() {
        let c = cases(
            "name = \"s\"\nscene = \"room\"\nstart = { min = [0, 0, 0.1], max = [1, 0.5, 0.1], steps = [3, 2, 1] }\ngoal = [0, -0.69, 0.07]",
        )
        .unwrap();
        assert_eq!(c.len(), 6);
        assert_eq!(c[0].name, "s-1");
        assert_eq!(c[1].start.as_deref(), Some(&[0.0, 0.5, 0.1][..]));
        assert_eq!(c[5].start.as_deref(), Some(&[1.0, 0.5, 0.1][..]));
        assert_eq!(c[3].scene.as_deref(), Some("room"));
        assert_eq!(c[3].goal.as_deref(), Some(&[0.0, -0.69, 0.07][..]));
        let a =
            cases("name = \"r\"\nstart = { min = [0, 0], max = [1, 2], samples = 12, seed = 3 }")
                .unwrap();
        let b =
            cases("name = \"r\"\nstart = { min = [0, 0], max = [1, 2], samples = 12, seed = 3 }")
                .unwrap();
        assert_eq!(a, b);
        assert_eq!(a[11].name, "r-12");
        assert!(a.iter().all(|c| {
            let s = c.start.as_ref().unwrap();
            (0.0..=1.0).contains(&s[0]) && (0.0..=2.0).contains(&s[1])
        }));
    }

    #[test]
    fn bad_grids_name_their_field() {
        for (text, expect) in [
            ("start = [0, 0]", "needs a `name`"),
            (
                "name = \"s\"\nstart = { min = [0], max = [1, 2], steps = 2 }",
                "case_grid[1].start.max",
            ),
            (
                "name = \"s\"\nstart = { min = [0], max = [1], steps = 0 }",
                "case_grid[1].start.steps",
            ),
            (
                "name = \"s\"\nstart = { min = [0], max = [1] }",
                "either `steps`",
            ),
            (
                "name = \"s\"\nstart = { min = [0], max = [1], steps = [2, 2] }",
                "one per coordinate",
            ),
            (
                "name = \"s\"\nstart = { min = [0, 0, 0], max = [1, 1, 1], steps = 100 }",
                "at most",
            ),
            ("name = \"s\"\nstarts = [0]", "unknown key `starts`"),
        ] {
            let e = cases(text).unwrap_err().to_string();
            assert!(e.contains(expect), "{text}: {e}");
        }
    }
}
