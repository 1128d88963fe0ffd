//! Trajectory CSV: header `t,<names>,d<names>`, one row per state.

use std::path::Path;

use super::atomic::{read_text, write_atomic};
use super::demo_csv::split_columns;
use super::table::{format_table, parse_table};
use crate::error::{Error, InputKind, Location, Result};
use crate::trajectory::Trajectory;

/// Parse trajectory CSV text: every position column needs its `d<name>` velocity column.
pub fn parse_trajectory(text: &str, origin: &str) -> Result<Trajectory> {
    let table = parse_table(text, origin, 2)?;
    let (names, positions, velocities) = split_columns(&table, origin)?;
    let Some(velocities) = velocities else {
        return Err(Error::input(
            origin,
            Location::Line(1),
            InputKind::MissingField,
            format!(
                "a trajectory needs velocity columns {}",
                names
                    .iter()
                    .map(|n| format!("d{n}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        ));
    };
    let d = names.len();
    let mut states = positions.resize_vertically(2 * d, 0.0);
    states.rows_mut(d, d).copy_from(&velocities);
    Trajectory::new(names, table.times, states).map_err(|e| e.with_origin(origin))
}

/// `Ok` when every state of `t` is one [`parse_trajectory`] reads back (finite, at most
/// [`MAX_MAGNITUDE`](crate::linalg::MAX_MAGNITUDE)); else a numerical failure (a solver's
/// result from an unstable prior, say), so that nothing is written a reader refuses.
pub fn check_readable(t: &Trajectory) -> Result<()> {
    match t
        .states()
        .iter()
        .find(|v| crate::linalg::out_of_range(**v).is_some())
    {
        None => Ok(()),
        Some(v) => Err(Error::Numerical(format!(
            "the trajectory reaches {v:e}, beyond what clamp reads back (±{:e}); nothing written",
            crate::linalg::MAX_MAGNITUDE
        ))),
    }
}

/// Read a trajectory CSV file.
pub fn read_trajectory(path: &Path) -> Result<Trajectory> {
    let origin = path.display().to_string();
    parse_trajectory(&read_text(path)?, &origin)
}

/// Format a trajectory as CSV text `t,<names>,d<names>`.
pub fn format_trajectory(traj: &Trajectory) -> String {
    let mut header = traj.names().to_vec();
    header.extend(traj.velocity_names());
    format_table(&header, traj.times(), |i| traj.state(i).to_vec())
}

/// Write a trajectory CSV file, whole or not at all.
pub fn write_trajectory(path: &Path, traj: &Trajectory) -> Result<()> {
    write_atomic(path, format_trajectory(traj).as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    #[test]
    fn what_the_reader_would_refuse_is_not_readable() {
        let t = |v: f64| {
            let states = DMatrix::from_row_slice(2, 2, &[0.0, v, 0.0, 0.0]);
            Trajectory::new(vec!["x".into()], vec![0.0, 1.0], states).unwrap()
        };
        for v in [1.0, 1e150, -1e150] {
            let ok = t(v);
            assert!(check_readable(&ok).is_ok());
            assert_eq!(
                parse_trajectory(&format_trajectory(&ok), "t.csv").unwrap(),
                ok
            );
        }
        for v in [1.0000001e150, -7.6e155] {
            let bad = t(v);
            let e = check_readable(&bad).unwrap_err().to_string();
            assert!(e.contains("beyond what clamp reads back"), "{e}");
            assert!(parse_trajectory(&format_trajectory(&bad), "t.csv").is_err());
        }
    }
}
