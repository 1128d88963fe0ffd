//! [`Trajectory`]: states `x_i = [positions; velocities]` at times `t_i`.

use nalgebra::{DMatrix, DVectorView};

use crate::error::{Error, InputKind, Location, Result};
use crate::linalg::check_times;

/// Check coordinate names as every table of clamp writes them (`t,<names>,d<names>`): at
/// least one; each non-empty, without commas, quotes or line breaks, not `t`; all
/// distinct; and none the velocity name `d<other>` of another, so that the written header
/// has no duplicate column.
pub fn check_names(names: &[String], origin: &str) -> Result<()> {
    let bad = |k: usize, message: String| {
        Err(Error::input(
            origin,
            Location::Field(format!("names[{k}]")),
            InputKind::InvalidValue,
            message,
        ))
    };
    if names.is_empty() {
        return Err(Error::input(
            origin,
            Location::Field("names".into()),
            InputKind::DimensionMismatch,
            "found no coordinate name, expected at least one",
        ));
    }
    for (k, n) in names.iter().enumerate() {
        if n.trim().is_empty() || n == "t" || n.contains([',', '"', '\n', '\r']) {
            return bad(
                k,
                format!("found `{n}`, expected a non-empty name other than `t`, without commas, quotes or line breaks"),
            );
        }
        if let Some(j) = names[..k].iter().position(|m| m == n) {
            return bad(
                k,
                format!("found `{n}` again (also names[{j}]), expected distinct names"),
            );
        }
        if let Some(j) = names.iter().position(|m| format!("d{m}") == *n) {
            return bad(
                k,
                format!("found `{n}`, the velocity column of names[{j}] `{}`; expected names whose `d<name>` velocity columns are all distinct from them", names[j]),
            );
        }
    }
    Ok(())
}

/// A trajectory: `N+1` states at strictly increasing times. State `x_i ∈ R^D`, `D = 2d`,
/// holds the `d` positions followed by their `d` velocities.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    names: Vec<String>,
    times: Vec<f64>,
    /// `D × (N+1)`, column `i` is state `x_i`.
    states: DMatrix<f64>,
}

impl Trajectory {
    /// Build a trajectory from coordinate names (`d` of them), times and a `2d × (N+1)`
    /// state matrix (column `i` = state `i`). Checks sizes, finiteness and that times
    /// strictly increase.
    pub fn new(names: Vec<String>, times: Vec<f64>, states: DMatrix<f64>) -> Result<Self> {
        let origin = "trajectory";
        check_names(&names, origin)?;
        if states.nrows() != 2 * names.len() || states.ncols() != times.len() {
            return Err(Error::input(
                origin,
                Location::Field("states".into()),
                InputKind::WrongShape,
                format!(
                    "expected {}×{} (2·{} coordinates × {} times), found {}×{}",
                    2 * names.len(),
                    times.len(),
                    names.len(),
                    times.len(),
                    states.nrows(),
                    states.ncols()
                ),
            ));
        }
        if times.is_empty() {
            return Err(Error::input(
                origin,
                Location::Field("times".into()),
                InputKind::TooFewRows,
                "a trajectory needs at least one state",
            ));
        }
        check_times(&times, origin)?;
        if let Some(k) = states.iter().position(|v| !v.is_finite()) {
            return Err(Error::input(
                origin,
                Location::Field(format!(
                    "states[{}][{}]",
                    k / states.nrows(),
                    k % states.nrows()
                )),
                InputKind::NonFinite,
                "states must be finite",
            ));
        }
        Ok(Trajectory {
            names,
            times,
            states,
        })
    }

    /// Position coordinate names (`d` of them); velocities are named `d<name>`.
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

    /// Number of states `N+1`.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Always false: a trajectory has at least one state.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// Times `t_0..t_N`.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// Duration `t_N − t_0`.
    pub fn duration(&self) -> f64 {
        self.times[self.times.len() - 1] - self.times[0]
    }

    /// The `D × (N+1)` state matrix, column `i` = state `i`.
    pub fn states(&self) -> &DMatrix<f64> {
        &self.states
    }

    /// State `i` as a contiguous slice (positions, then velocities).
    pub fn state(&self, i: usize) -> &[f64] {
        let d = self.states.nrows();
        &self.states.as_slice()[i * d..(i + 1) * d]
    }

    /// State `i` as a vector view.
    pub fn state_view(&self, i: usize) -> DVectorView<'_, f64> {
        self.states.column(i)
    }

    /// Position part of state `i`.
    pub fn position(&self, i: usize) -> &[f64] {
        &self.state(i)[..self.position_dim()]
    }

    /// Velocity part of state `i`.
    pub fn velocity(&self, i: usize) -> &[f64] {
        &self.state(i)[self.position_dim()..]
    }

    /// Velocity column names `d<name>`.
    pub fn velocity_names(&self) -> Vec<String> {
        self.names.iter().map(|n| format!("d{n}")).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names() -> Vec<String> {
        vec!["x".into(), "y".into()]
    }

    #[test]
    fn names_that_would_collide_in_a_header_are_refused() {
        let v = |n: &[&str]| n.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        for bad in [
            &[][..],
            &["x", "x", "z"],
            &["x", "dx"],
            &["t"],
            &[""],
            &["a,b"],
        ] {
            let e = check_names(&v(bad), "p.json").unwrap_err();
            assert!(
                e.is_bad_input() && e.to_string().starts_with("p.json"),
                "{e}"
            );
        }
        check_names(&v(&["x", "y", "z"]), "p.json").unwrap();
        check_names(&v(&["q1", "q2"]), "p.json").unwrap();
    }

    #[test]
    fn accessors_split_positions_and_velocities() {
        let s = DMatrix::from_column_slice(4, 2, &[1., 2., 3., 4., 5., 6., 7., 8.]);
        let t = Trajectory::new(names(), vec![0.0, 0.5], s).unwrap();
        assert_eq!(t.position(1), &[5., 6.]);
        assert_eq!(t.velocity(0), &[3., 4.]);
        assert_eq!(t.duration(), 0.5);
        assert_eq!(t.velocity_names(), vec!["dx", "dy"]);
    }

    #[test]
    fn refuses_wrong_shape_and_bad_times() {
        let s = DMatrix::zeros(3, 2);
        let e = Trajectory::new(names(), vec![0.0, 1.0], s).unwrap_err();
        assert_eq!(e.input_kind(), Some(InputKind::WrongShape));
        let e = Trajectory::new(names(), vec![0.0, 0.0], DMatrix::zeros(4, 2)).unwrap_err();
        assert_eq!(e.input_kind(), Some(InputKind::TimeNotIncreasing));
        let mut s = DMatrix::zeros(4, 2);
        s[(1, 1)] = f64::NAN;
        let e = Trajectory::new(names(), vec![0.0, 1.0], s).unwrap_err();
        assert_eq!(e.input_kind(), Some(InputKind::NonFinite));
    }
}
