//! Closed-form signed distances of the obstacle shapes in their own frame, with unit
//! gradients. These are the fast path of [`Obstacle`](super::Obstacle); parry3d-f64's
//! point queries are the reference they are tested against.

use nalgebra::{Vector2, Vector3};

use super::shape::Shape;

/// A shape with the half sizes its distance needs, in its local frame (cylinders and
/// capsules along local `z`).
#[derive(Debug, Clone, Copy)]
pub(crate) enum Local {
    /// Ball of radius `r` about the origin.
    Sphere { r: f64 },
    /// Box of half extents `h`.
    Box { h: Vector3<f64> },
    /// Cylinder of radius `r` and half length `h` along `z`.
    Cylinder { r: f64, h: f64 },
    /// Segment `[-h, h]` along `z` swept by a ball of radius `r`.
    Capsule { r: f64, h: f64 },
}

/// `+1` for non-negative values (so that a point on a symmetry plane picks a side).
fn sign(v: f64) -> f64 {
    if v < 0.0 {
        -1.0
    } else {
        1.0
    }
}

/// `v / |v|` when `|v| > 0`, else `fallback`.
fn unit_or(v: Vector3<f64>, n: f64, fallback: Vector3<f64>) -> Vector3<f64> {
    if n > f64::MIN_POSITIVE {
        v / n
    } else {
        fallback
    }
}

/// Signed distance and gradient of a 2-D box `|a| ≤ h` (with `a ≥ 0` already folded),
/// returning the distance and the gradient in the folded coordinates.
fn box2(q: Vector2<f64>) -> (f64, Vector2<f64>) {
    if q.x > 0.0 || q.y > 0.0 {
        let o = q.sup(&Vector2::zeros());
        let n = o.norm();
        (n, o / n)
    } else if q.x >= q.y {
        (q.x, Vector2::x())
    } else {
        (q.y, Vector2::y())
    }
}

impl Local {
    /// The local shape of `shape`.
    pub(crate) fn of(shape: &Shape) -> Local {
        match *shape {
            Shape::Sphere { radius } => Local::Sphere { r: radius },
            Shape::Box { size } => Local::Box {
                h: Vector3::from(size) * 0.5,
            },
            Shape::Cylinder { radius, length } => Local::Cylinder {
                r: radius,
                h: 0.5 * length,
            },
            Shape::Capsule { radius, length } => Local::Capsule {
                r: radius,
                h: 0.5 * length,
            },
        }
    }

    /// Signed distance at the local point `p`, negative inside.
    #[inline]
    pub(crate) fn distance(&self, p: &Vector3<f64>) -> f64 {
        match *self {
            Local::Sphere { r } => p.norm() - r,
            Local::Box { h } => {
                let q = p.abs() - h;
                q.sup(&Vector3::zeros()).norm() + q.max().min(0.0)
            }
            Local::Cylinder { r, h } => {
                let q = Vector2::new(p.xy().norm() - r, p.z.abs() - h);
                q.sup(&Vector2::zeros()).norm() + q.max().min(0.0)
            }
            Local::Capsule { r, h } => Vector3::new(p.x, p.y, p.z - p.z.clamp(-h, h)).norm() - r,
        }
    }

    /// Signed distance and its gradient at the local point `p`. The gradient is a unit
    /// vector everywhere: where the distance is not differentiable (the centre of a ball,
    /// the axis of a cylinder, a capsule's segment, a box's medial surface, an edge) it
    /// is the gradient of one of the pieces that meet there.
    #[inline]
    pub(crate) fn distance_gradient(&self, p: &Vector3<f64>) -> (f64, Vector3<f64>) {
        match *self {
            Local::Sphere { r } => {
                let n = p.norm();
                (n - r, unit_or(*p, n, Vector3::z()))
            }
            Local::Box { h } => {
                let s = Vector3::new(sign(p.x), sign(p.y), sign(p.z));
                let q = p.abs() - h;
                if q.x > 0.0 || q.y > 0.0 || q.z > 0.0 {
                    let o = q.sup(&Vector3::zeros());
                    let n = o.norm();
                    (n, o.component_mul(&s) / n)
                } else {
                    let k = q.imax();
                    let mut g = Vector3::zeros();
                    g[k] = s[k];
                    (q[k], g)
                }
            }
            Local::Cylinder { r, h } => {
                let rr = p.xy().norm();
                let (ux, uy) = if rr > f64::MIN_POSITIVE {
                    (p.x / rr, p.y / rr)
                } else {
                    (1.0, 0.0)
                };
                let (d, g) = box2(Vector2::new(rr - r, p.z.abs() - h));
                (d, Vector3::new(g.x * ux, g.x * uy, g.y * sign(p.z)))
            }
            Local::Capsule { r, h } => {
                let v = Vector3::new(p.x, p.y, p.z - p.z.clamp(-h, h));
                let n = v.norm();
                (n - r, unit_or(v, n, Vector3::x()))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_inside_picks_the_nearest_face() {
        let b = Local::Box {
            h: Vector3::new(1.0, 0.5, 0.25),
        };
        let (d, g) = b.distance_gradient(&Vector3::new(0.2, -0.3, 0.0));
        assert!((d + 0.2).abs() < 1e-15);
        assert_eq!(g, -Vector3::y());
        assert!((b.distance(&Vector3::new(0.2, -0.3, 0.0)) - d).abs() < 1e-15);
    }

    #[test]
    fn box_outside_corner_is_euclidean() {
        let b = Local::Box {
            h: Vector3::new(1.0, 1.0, 1.0),
        };
        let p = Vector3::new(2.0, -3.0, 1.0 + 2.0);
        let (d, g) = b.distance_gradient(&p);
        let o = Vector3::new(1.0, -2.0, 2.0);
        assert!((d - 3.0).abs() < 1e-15);
        assert!((g - o / 3.0).norm() < 1e-15);
    }

    #[test]
    fn degenerate_points_give_unit_gradients() {
        let shapes = [
            Local::Sphere { r: 0.3 },
            Local::Box {
                h: Vector3::new(0.2, 0.2, 0.2),
            },
            Local::Cylinder { r: 0.2, h: 0.5 },
            Local::Capsule { r: 0.2, h: 0.5 },
        ];
        let points = [
            Vector3::zeros(),
            Vector3::new(0.0, 0.0, 0.3),
            Vector3::new(0.2, 0.2, 0.2),
            Vector3::new(0.0, 0.0, 0.5),
        ];
        for s in &shapes {
            for p in &points {
                let (d, g) = s.distance_gradient(p);
                assert!(d.is_finite());
                assert!((g.norm() - 1.0).abs() < 1e-12, "{s:?} at {p}: {g}");
                assert!((s.distance(p) - d).abs() < 1e-15);
            }
        }
    }
}
