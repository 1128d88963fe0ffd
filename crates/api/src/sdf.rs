//! [`SignedDistance`]: distance to the nearest obstacle, negative inside, with gradient.

use nalgebra::Vector3;

/// A signed distance field over world space (m): positive outside every obstacle,
/// negative inside one. Implemented exactly by [`Scene`](crate::Scene) and approximately
/// by precomputed fields.
pub trait SignedDistance: Send + Sync {
    /// Signed distance at `p`.
    fn distance(&self, p: &Vector3<f64>) -> f64;

    /// Signed distance at `p` and its gradient. Where the gradient is not defined (the
    /// centre of a sphere, a medial surface) it is still a finite unit vector.
    fn distance_gradient(&self, p: &Vector3<f64>) -> (f64, Vector3<f64>);

    /// The signed distance at `p` when it is below `limit`, `None` when it is not. A
    /// field may answer `None` from a bound without evaluating the exact distance (a
    /// scene skips obstacles whose bounding ball is at least `limit` away): the collision
    /// hinge only needs the distances below its margin.
    fn distance_below(&self, p: &Vector3<f64>, limit: f64) -> Option<f64> {
        let d = self.distance(p);
        (d < limit).then_some(d)
    }
}
