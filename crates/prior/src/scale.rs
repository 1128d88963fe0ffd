//! The data scale of every coordinate, which makes the variance floor and the relative
//! ridge independent of units (1e-3 and 1e3 coordinates are treated alike).

use serde::{Deserialize, Serialize};

/// Running (Welford) statistics of every state coordinate over all states of all demos;
/// memory does not grow with the data.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CoordinateScale {
    /// Number of states seen.
    pub count: f64,
    /// Running mean per coordinate.
    pub mean: Vec<f64>,
    /// Running sum of squared deviations per coordinate.
    pub m2: Vec<f64>,
    /// Running sum of squares per coordinate.
    pub sq: Vec<f64>,
}

impl CoordinateScale {
    /// No data yet, `dim` coordinates.
    pub fn new(dim: usize) -> Self {
        CoordinateScale {
            count: 0.0,
            mean: vec![0.0; dim],
            m2: vec![0.0; dim],
            sq: vec![0.0; dim],
        }
    }

    /// Add one state.
    pub fn add(&mut self, x: &[f64]) {
        self.count += 1.0;
        for (j, &v) in x.iter().enumerate() {
            let delta = v - self.mean[j];
            self.mean[j] += delta / self.count;
            self.m2[j] += delta * (v - self.mean[j]);
            self.sq[j] += v * v;
        }
    }

    /// The scale² of every coordinate: its variance over all states; for a coordinate
    /// that never varies, its mean square; for one that is always zero, 1.
    pub fn variances(&self) -> Vec<f64> {
        (0..self.mean.len())
            .map(|j| {
                let n = self.count.max(1.0);
                let var = self.m2[j] / n;
                let ms = self.sq[j] / n;
                if var > 1e-300 && var > ms * 1e-24 {
                    var
                } else if ms > 1e-300 {
                    ms
                } else {
                    1.0
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn variance_then_mean_square_then_one() {
        let mut s = CoordinateScale::new(3);
        for x in [[1.0, 2.0, 0.0], [3.0, 2.0, 0.0]] {
            s.add(&x);
        }
        assert_eq!(s.variances(), vec![1.0, 4.0, 1.0]);
    }
}
