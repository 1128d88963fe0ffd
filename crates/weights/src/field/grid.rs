//! [`Grid`]: the nodes of a distance field, and the memory they need.

use clamp_api::nalgebra::Vector3;
use clamp_api::{Error, InputKind, Location, Result};

/// Where field errors come from.
const ORIGIN: &str = "distance field";

/// Bytes stored per node (values are kept as `f32`: 0.1 µm resolution over metres).
pub(crate) const NODE_BYTES: usize = std::mem::size_of::<f32>();

/// A regular grid of nodes `origin + cell · (i, j, k)`, `i < counts[0]`, …, covering an
/// axis-aligned box: the last node on each axis lies at or beyond the box's maximum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    origin: Vector3<f64>,
    cell: f64,
    counts: [usize; 3],
}

fn field_error(field: &str, kind: InputKind, message: String) -> Error {
    Error::input(ORIGIN, Location::Field(field.into()), kind, message)
}

fn megabytes(bytes: f64) -> String {
    format!("{:.1} MB", bytes / 1e6)
}

impl Grid {
    /// The grid over the box `[min, max]` (finite, `min < max` on every axis) with cubic
    /// cells of edge `cell` (m, finite, > 0). Refused, before anything is allocated, when
    /// its values would need more than `memory_budget` bytes.
    pub fn new(
        min: Vector3<f64>,
        max: Vector3<f64>,
        cell: f64,
        memory_budget: usize,
    ) -> Result<Grid> {
        for (name, v) in [("min", &min), ("max", &max)] {
            if v.iter().any(|x| !x.is_finite()) {
                return Err(field_error(
                    name,
                    InputKind::NonFinite,
                    format!("found [{}, {}, {}], expected finite numbers", v.x, v.y, v.z),
                ));
            }
        }
        if let Some(a) = (0..3).find(|&a| min[a] >= max[a]) {
            return Err(field_error(
                "max",
                InputKind::InvalidSize,
                format!(
                    "axis {a}: max {} is not above min {}, expected a box of positive size",
                    max[a], min[a]
                ),
            ));
        }
        if !(cell.is_finite() && cell > 0.0) {
            return Err(field_error(
                "cell",
                InputKind::InvalidSize,
                format!("found {cell}, expected a cell size > 0 m"),
            ));
        }
        // Count in floating point first so that absurd sizes cannot overflow.
        let counts_f = (max - min).map(|e| (e / cell).ceil() + 1.0);
        let nodes_f = counts_f.x * counts_f.y * counts_f.z;
        let bytes_f = nodes_f * NODE_BYTES as f64;
        if bytes_f > memory_budget as f64 {
            return Err(field_error(
                "cell",
                InputKind::InvalidSize,
                format!(
                    "a {}×{}×{} field at cell {cell} m needs {}, over the memory budget of {}; \
                     expected a larger cell, a smaller box or a larger budget",
                    counts_f.x,
                    counts_f.y,
                    counts_f.z,
                    megabytes(bytes_f),
                    megabytes(memory_budget as f64)
                ),
            ));
        }
        Ok(Grid {
            origin: min,
            cell,
            counts: [
                counts_f.x as usize,
                counts_f.y as usize,
                counts_f.z as usize,
            ],
        })
    }

    /// The first node (the box's minimum corner).
    pub fn origin(&self) -> &Vector3<f64> {
        &self.origin
    }

    /// Cell edge (m).
    pub fn cell(&self) -> f64 {
        self.cell
    }

    /// Nodes along x, y, z (each ≥ 2).
    pub fn counts(&self) -> [usize; 3] {
        self.counts
    }

    /// Number of nodes.
    pub fn nodes(&self) -> usize {
        self.counts.iter().product()
    }

    /// The last node (at or beyond the box's maximum corner).
    pub fn end(&self) -> Vector3<f64> {
        self.origin + Vector3::from(self.counts.map(|n| (n - 1) as f64)) * self.cell
    }

    /// Bytes the field's values take.
    pub fn memory_bytes(&self) -> usize {
        self.nodes() * NODE_BYTES
    }

    /// Position of node `(i, j, k)`.
    pub fn node(&self, i: usize, j: usize, k: usize) -> Vector3<f64> {
        self.origin + Vector3::new(i as f64, j as f64, k as f64) * self.cell
    }

    /// Half the diagonal of a cell: the accuracy scale of trilinear interpolation.
    pub fn half_diagonal(&self) -> f64 {
        0.5 * self.cell * 3f64.sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_cover_the_box() {
        let g = Grid::new(Vector3::zeros(), Vector3::new(1.0, 0.5, 0.25), 0.1, 1 << 20).unwrap();
        assert_eq!(g.counts(), [11, 6, 4]);
        assert!(g
            .end()
            .iter()
            .zip([1.0, 0.5, 0.25])
            .all(|(e, m)| *e >= m - 1e-12));
        assert_eq!(g.memory_bytes(), 11 * 6 * 4 * NODE_BYTES);
    }

    #[test]
    fn too_large_a_field_is_refused_before_allocating() {
        // 1e9 nodes per axis would overflow any allocation.
        let e = Grid::new(Vector3::zeros(), Vector3::repeat(1e3), 1e-6, 1 << 30).unwrap_err();
        assert_eq!(e.input_kind(), Some(InputKind::InvalidSize));
        let s = e.to_string();
        assert!(
            s.contains("distance field: field `cell`") && s.contains("budget"),
            "{s}"
        );
    }

    #[test]
    fn bad_boxes_and_cells_are_named() {
        let z = Vector3::zeros();
        let one = Vector3::repeat(1.0);
        let nan = Vector3::new(0.0, f64::NAN, 0.0);
        assert!(Grid::new(nan, one, 0.1, usize::MAX)
            .unwrap_err()
            .to_string()
            .contains("`min`"));
        assert!(Grid::new(one, z, 0.1, usize::MAX)
            .unwrap_err()
            .to_string()
            .contains("`max`"));
        for cell in [0.0, -0.1, f64::INFINITY] {
            let e = Grid::new(z, one, cell, usize::MAX).unwrap_err();
            assert!(e.to_string().contains("`cell`"), "{e}");
        }
    }
}
