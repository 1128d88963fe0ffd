//! [`Demonstration`]: one recorded motion, the scene it was recorded in, and its source.

use std::sync::Arc;

use nalgebra::DMatrix;

use crate::error::{Error, InputKind, Location, Result};
use crate::scene::Scene;
use crate::trajectory::Trajectory;

/// Minimum number of samples of a demonstration (a cubic spline needs four).
pub const MIN_SAMPLES: usize = 4;

/// A recorded demonstration: sampled positions (and velocities when the recording gives
/// them), the scene it was recorded in, and where it came from.
///
/// Velocities that the file does not give are estimated later by the preprocessing of
/// `clamp-prior`; a demonstration with velocities converts directly to a [`Trajectory`].
#[derive(Debug, Clone)]
pub struct Demonstration {
    source: String,
    names: Vec<String>,
    times: Vec<f64>,
    positions: DMatrix<f64>,
    velocities: Option<DMatrix<f64>>,
    scene: Option<Arc<Scene>>,
}

impl Demonstration {
    /// Build a demonstration from `d` coordinate names, `n ≥ 4` strictly increasing
    /// times, a `d × n` position matrix and optionally a `d × n` velocity matrix.
    pub fn new(
        source: impl Into<String>,
        names: Vec<String>,
        times: Vec<f64>,
        positions: DMatrix<f64>,
        velocities: Option<DMatrix<f64>>,
    ) -> Result<Self> {
        let source = source.into();
        let n = times.len();
        if n < MIN_SAMPLES {
            return Err(Error::input(
                source,
                Location::Whole,
                InputKind::TooFewRows,
                format!("{n} samples, expected at least {MIN_SAMPLES}"),
            ));
        }
        let shape_ok = |m: &DMatrix<f64>| m.nrows() == names.len() && m.ncols() == n;
        if names.is_empty() || !shape_ok(&positions) || !velocities.as_ref().is_none_or(shape_ok) {
            return Err(Error::input(
                source,
                Location::Whole,
                InputKind::WrongShape,
                format!(
                    "expected {} coordinates × {n} samples for positions and velocities",
                    names.len()
                ),
            ));
        }
        // Reuse the trajectory checks on times and finiteness.
        let vel = velocities
            .clone()
            .unwrap_or_else(|| DMatrix::zeros(names.len(), n));
        let states = positions.clone().resize_vertically(2 * names.len(), 0.0);
        let mut states = states;
        states.rows_mut(names.len(), names.len()).copy_from(&vel);
        Trajectory::new(names.clone(), times.clone(), states)
            .map_err(|e| e.with_origin(&source))?;
        Ok(Demonstration {
            source,
            names,
            times,
            positions,
            velocities,
            scene: None,
        })
    }

    /// Attach the scene the demonstration was recorded in.
    pub fn with_scene(mut self, scene: Arc<Scene>) -> Self {
        self.scene = Some(scene);
        self
    }

    /// Where it came from (a file path, or a label).
    pub fn source(&self) -> &str {
        &self.source
    }

    /// Position coordinate names.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Number of position coordinates `d`.
    pub fn position_dim(&self) -> usize {
        self.names.len()
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Always false: a demonstration has at least [`MIN_SAMPLES`] samples.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// Sample times.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// Duration of the recording.
    pub fn duration(&self) -> f64 {
        self.times[self.times.len() - 1] - self.times[0]
    }

    /// `d × n` positions, column `i` = sample `i`.
    pub fn positions(&self) -> &DMatrix<f64> {
        &self.positions
    }

    /// `d × n` velocities, when the recording gives them.
    pub fn velocities(&self) -> Option<&DMatrix<f64>> {
        self.velocities.as_ref()
    }

    /// The scene it was recorded in, when known.
    pub fn scene(&self) -> Option<&Arc<Scene>> {
        self.scene.as_ref()
    }

    /// The demonstration as a trajectory, if the recording gives velocities.
    pub fn to_trajectory(&self) -> Option<Trajectory> {
        let vel = self.velocities.as_ref()?;
        let d = self.names.len();
        let mut states = DMatrix::zeros(2 * d, self.len());
        states.rows_mut(0, d).copy_from(&self.positions);
        states.rows_mut(d, d).copy_from(vel);
        Trajectory::new(self.names.clone(), self.times.clone(), states).ok()
    }

    /// Check that all demos have the same coordinates (names and count), naming the first
    /// that differs.
    pub fn check_consistent(demos: &[Demonstration]) -> Result<()> {
        let Some(first) = demos.first() else {
            return Err(Error::input(
                "demonstrations",
                Location::Whole,
                InputKind::TooFewRows,
                "at least one demonstration is needed",
            ));
        };
        for d in &demos[1..] {
            if d.names != first.names {
                return Err(Error::input(
                    d.source.clone(),
                    Location::Line(1),
                    InputKind::DimensionMismatch,
                    format!(
                        "coordinates [{}] differ from [{}] of {}",
                        d.names.join(", "),
                        first.names.join(", "),
                        first.source
                    ),
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn demo(names: &[&str], n: usize) -> Result<Demonstration> {
        let d = names.len();
        let times = (0..n).map(|i| i as f64 * 0.1).collect();
        Demonstration::new(
            "a.csv",
            names.iter().map(|s| s.to_string()).collect(),
            times,
            DMatrix::from_fn(d, n, |r, c| (r + c) as f64),
            None,
        )
    }

    #[test]
    fn too_few_samples_is_refused() {
        let e = demo(&["x"], 3).unwrap_err();
        assert_eq!(e.input_kind(), Some(InputKind::TooFewRows));
        assert!(e.to_string().starts_with("a.csv"));
    }

    #[test]
    fn inconsistent_dimensions_are_named() {
        let a = demo(&["x", "y"], 5).unwrap();
        let b = demo(&["x", "y", "z"], 5).unwrap();
        let e = Demonstration::check_consistent(&[a.clone(), b]).unwrap_err();
        assert_eq!(e.input_kind(), Some(InputKind::DimensionMismatch));
        assert!(Demonstration::check_consistent(&[a.clone(), a]).is_ok());
    }

    #[test]
    fn trajectory_needs_velocities() {
        let a = demo(&["x"], 5).unwrap();
        assert!(a.to_trajectory().is_none());
    }
}
