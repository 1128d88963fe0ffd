//! [`DistanceField`]: node values of a scene's signed distance on a [`Grid`], queried by
//! trilinear interpolation with the gradient of the interpolant.

use std::sync::Arc;
use std::time::{Duration, Instant};

use clamp_api::nalgebra::Vector3;
use clamp_api::{Result, Scene, SignedDistance};
use rayon::prelude::*;

use super::grid::Grid;

/// A precomputed signed distance field of a [`Scene`] over a box of space.
///
/// Inside the box a query interpolates the eight nodes of its cell trilinearly and
/// returns the gradient *of that interpolant* (as GPMP2 does), so distance and gradient
/// are consistent for a Gauss-Newton step; the gradient is finite but not normalised
/// (about unit length where the distance is smooth, shorter where the cell straddles a
/// medial surface; each component lies in `[-1, 1]`). Away from obstacle edges and medial surfaces the interpolated distance is
/// within half a cell diagonal of the exact one. Outside the box a query falls back to the
/// scene's exact distance instead of reporting "no obstacle".
///
/// ```
/// use std::sync::Arc;
/// use clamp_api::{nalgebra::Vector3, Obstacle, Scene, Shape, SignedDistance};
/// use clamp_weights::DistanceField;
///
/// let ball = Obstacle::new(None, Shape::Sphere { radius: 0.2 }, Vector3::zeros(), Vector3::zeros())?;
/// let scene = Arc::new(Scene::new(vec![ball]));
/// let field = DistanceField::build(scene.clone(), Vector3::repeat(-1.0), Vector3::repeat(1.0), 0.02, 64 << 20)?;
/// let p = Vector3::new(0.5, 0.1, 0.0);
/// assert!((field.distance(&p) - scene.distance(&p)).abs() < 0.5 * field.grid().half_diagonal());
/// // Beyond the box: exact.
/// let q = Vector3::new(3.0, 0.0, 0.0);
/// assert_eq!(field.distance(&q), scene.distance(&q));
/// # Ok::<(), clamp_api::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct DistanceField {
    grid: Grid,
    /// Node values, x fastest, then y, then z.
    values: Vec<f32>,
    exact: Arc<Scene>,
    inv_cell: f64,
    /// Largest cell coordinate a query may have on each axis (`counts − 1`).
    upper: [f64; 3],
    /// Largest first-node index of a cell on each axis (`counts − 2`).
    last: [usize; 3],
    /// Index strides of y and z.
    stride: [usize; 2],
    build_time: Duration,
}

/// A query point located in the grid: index of the cell's first node and the fractional
/// position in the cell.
struct Located {
    base: usize,
    frac: [f64; 3],
}

impl DistanceField {
    /// Sample `scene`'s exact signed distance at the nodes of the grid over `[min, max]`
    /// with cell edge `cell` (m), in parallel over z-slices. Refused with a bad-input error
    /// naming the box or the cell, before allocating, when the box is not finite and
    /// positive or the values would take more than `memory_budget` bytes.
    pub fn build(
        scene: Arc<Scene>,
        min: Vector3<f64>,
        max: Vector3<f64>,
        cell: f64,
        memory_budget: usize,
    ) -> Result<DistanceField> {
        let grid = Grid::new(min, max, cell, memory_budget)?;
        let start = Instant::now();
        let [nx, ny, _] = grid.counts();
        let mut values = vec![0f32; grid.nodes()];
        values
            .par_chunks_mut(nx * ny)
            .enumerate()
            .for_each(|(k, slice)| {
                for j in 0..ny {
                    for i in 0..nx {
                        slice[i + nx * j] = scene.distance(&grid.node(i, j, k)) as f32;
                    }
                }
            });
        let counts = grid.counts();
        Ok(DistanceField {
            grid,
            values,
            exact: scene,
            inv_cell: 1.0 / cell,
            upper: counts.map(|n| (n - 1) as f64),
            last: counts.map(|n| n - 2),
            stride: [nx, nx * ny],
            build_time: start.elapsed(),
        })
    }

    /// The grid of nodes.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// The scene the field was built from (queried exactly beyond the grid).
    pub fn scene(&self) -> &Arc<Scene> {
        &self.exact
    }

    /// Bytes taken by the node values.
    pub fn memory_bytes(&self) -> usize {
        self.values.len() * std::mem::size_of::<f32>()
    }

    /// Wall-clock time the build took.
    pub fn build_time(&self) -> Duration {
        self.build_time
    }

    /// Whether `p` lies in the gridded box (where queries interpolate).
    pub fn contains(&self, p: &Vector3<f64>) -> bool {
        self.locate(p).is_some()
    }

    #[inline(always)]
    fn locate(&self, p: &Vector3<f64>) -> Option<Located> {
        let o = self.grid.origin();
        let u = [
            (p.x - o.x) * self.inv_cell,
            (p.y - o.y) * self.inv_cell,
            (p.z - o.z) * self.inv_cell,
        ];
        // Written so that NaN coordinates are "outside" (and go to the exact scene).
        if !(u[0] >= 0.0
            && u[1] >= 0.0
            && u[2] >= 0.0
            && u[0] <= self.upper[0]
            && u[1] <= self.upper[1]
            && u[2] <= self.upper[2])
        {
            return None;
        }
        // The last node of an axis belongs to the cell before it.
        let i = (u[0] as usize).min(self.last[0]);
        let j = (u[1] as usize).min(self.last[1]);
        let k = (u[2] as usize).min(self.last[2]);
        Some(Located {
            base: i + self.stride[0] * j + self.stride[1] * k,
            frac: [u[0] - i as f64, u[1] - j as f64, u[2] - k as f64],
        })
    }

    /// The eight node values of a cell, `c[a + 2b + 4c]` at offset `(a, b, c)`.
    #[inline(always)]
    fn corners(&self, base: usize) -> [f64; 8] {
        let [sy, sz] = self.stride;
        let v = &self.values[base..base + sz + sy + 2];
        [
            v[0],
            v[1],
            v[sy],
            v[sy + 1],
            v[sz],
            v[sz + 1],
            v[sz + sy],
            v[sz + sy + 1],
        ]
        .map(f64::from)
    }
}

impl SignedDistance for DistanceField {
    #[inline]
    fn distance(&self, p: &Vector3<f64>) -> f64 {
        let Some(Located {
            base,
            frac: [fx, fy, fz],
        }) = self.locate(p)
        else {
            return self.exact.distance(p);
        };
        let c = self.corners(base);
        let x00 = c[0] + fx * (c[1] - c[0]);
        let x10 = c[2] + fx * (c[3] - c[2]);
        let x01 = c[4] + fx * (c[5] - c[4]);
        let x11 = c[6] + fx * (c[7] - c[6]);
        let y0 = x00 + fy * (x10 - x00);
        let y1 = x01 + fy * (x11 - x01);
        y0 + fz * (y1 - y0)
    }

    #[inline]
    fn distance_gradient(&self, p: &Vector3<f64>) -> (f64, Vector3<f64>) {
        let Some(Located {
            base,
            frac: [fx, fy, fz],
        }) = self.locate(p)
        else {
            return self.exact.distance_gradient(p);
        };
        let c = self.corners(base);
        let (gy, gz) = (1.0 - fy, 1.0 - fz);
        // Differences along x of the four x-edges, and their interpolations.
        let dx00 = c[1] - c[0];
        let dx10 = c[3] - c[2];
        let dx01 = c[5] - c[4];
        let dx11 = c[7] - c[6];
        let x00 = c[0] + fx * dx00;
        let x10 = c[2] + fx * dx10;
        let x01 = c[4] + fx * dx01;
        let x11 = c[6] + fx * dx11;
        let y0 = x00 + fy * (x10 - x00);
        let y1 = x01 + fy * (x11 - x01);
        let d = y0 + fz * (y1 - y0);
        let ddx = gz * (gy * dx00 + fy * dx10) + fz * (gy * dx01 + fy * dx11);
        let ddy = gz * (x10 - x00) + fz * (x11 - x01);
        let ddz = y1 - y0;
        (d, Vector3::new(ddx, ddy, ddz) * self.inv_cell)
    }
}
