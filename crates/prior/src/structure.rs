//! The structure of the learned dynamics: the paper's full `D×(D+1)` model, or one
//! independent `[p; v]` system per axis.

use serde::{Deserialize, Serialize};

/// Which coordinates each regression sees.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Structure {
    /// One regression of the whole next state on `[1; x]` (`D×(D+1)` unknowns per step).
    Full,
    /// Every position coordinate with its velocity as an independent 2-state system on
    /// `[1; p; v]` (`2×3` unknowns per axis per step), assembled block-structured.
    PerAxis,
}

impl Structure {
    /// The choice names, as written in parameters.
    pub const NAMES: &'static [&'static str] = &["full", "per-axis"];

    /// Parse a choice name; `None` for a name not in [`Self::NAMES`].
    pub fn from_name(s: &str) -> Option<Structure> {
        match s {
            "full" => Some(Structure::Full),
            "per-axis" => Some(Structure::PerAxis),
            _ => None,
        }
    }

    /// The choice name.
    pub fn name(&self) -> &'static str {
        match self {
            Structure::Full => "full",
            Structure::PerAxis => "per-axis",
        }
    }

    /// The state indices of every block, for `d` position coordinates (`D = 2d`): one
    /// block `0..D`, or blocks `[a, d+a]`.
    pub fn blocks(&self, d: usize) -> Vec<Vec<usize>> {
        match self {
            Structure::Full => vec![(0..2 * d).collect()],
            Structure::PerAxis => (0..d).map(|a| vec![a, d + a]).collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocks_pair_each_position_with_its_velocity() {
        assert_eq!(
            Structure::PerAxis.blocks(3),
            vec![vec![0, 3], vec![1, 4], vec![2, 5]]
        );
        assert_eq!(Structure::Full.blocks(1), vec![vec![0, 1]]);
        assert_eq!(Structure::from_name("full"), Some(Structure::Full));
        assert_eq!(Structure::from_name("per-axis"), Some(Structure::PerAxis));
        assert_eq!(Structure::from_name("diagonal"), None);
    }
}
