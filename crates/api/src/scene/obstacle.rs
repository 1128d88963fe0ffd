//! [`Obstacle`]: a shape placed in the world, with its parry3d-f64 geometry.

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use parry3d_f64::math::{Pose, Rotation, Vector};
use parry3d_f64::query::{PointProjection, PointQuery};
use parry3d_f64::shape::{Ball, Capsule, Cuboid, Cylinder};

use super::local::Local;
use super::shape::Shape;
use crate::error::{Error, InputKind, Location, Result};

/// The parry3d-f64 geometry of an obstacle, in its local frame.
#[derive(Debug, Clone, Copy)]
enum Geometry {
    Ball(Ball),
    Cuboid(Cuboid),
    Cylinder(Cylinder),
    Capsule(Capsule),
}

/// An obstacle: a [`Shape`] at a `position` with roll-pitch-yaw orientation `rpy`
/// (URDF convention: `R = Rz(yaw) · Ry(pitch) · Rx(roll)`).
#[derive(Debug, Clone)]
pub struct Obstacle {
    name: Option<String>,
    shape: Shape,
    position: Vector3<f64>,
    rpy: Vector3<f64>,
    rotation: Rotation3<f64>,
    /// World pose of the parry geometry (for cylinders, includes the turn from parry's
    /// `y` axis to our `z` axis).
    pose: Pose,
    geometry: Geometry,
    /// The shape's closed-form distance in its local frame (the fast path).
    local: Local,
    /// `Rᵀ`: world directions to obstacle-frame directions.
    to_local: Matrix3<f64>,
    /// Radius of the ball about `position` that holds the shape.
    bound: f64,
}

fn to_parry(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

fn from_parry(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

impl Obstacle {
    /// Place `shape` at `position` with orientation `rpy` (radians). Sizes, position and
    /// angles must be finite; sizes positive.
    pub fn new(
        name: Option<String>,
        shape: Shape,
        position: Vector3<f64>,
        rpy: Vector3<f64>,
    ) -> Result<Self> {
        let label = name.clone().unwrap_or_else(|| shape.name().to_string());
        shape.validate("obstacle", &label)?;
        for (field, v) in [("position", &position), ("rpy", &rpy)] {
            if v.iter().any(|x| !x.is_finite()) {
                return Err(Error::input(
                    "obstacle",
                    Location::Field(format!("{label}.{field}")),
                    InputKind::NonFinite,
                    "expected three finite numbers",
                ));
            }
        }
        let rotation = Rotation3::from_euler_angles(rpy.x, rpy.y, rpy.z);
        let (geometry, local) = match shape {
            Shape::Sphere { radius } => (Geometry::Ball(Ball::new(radius)), Rotation3::identity()),
            Shape::Box { size } => (
                Geometry::Cuboid(Cuboid::new(Vector::new(size[0], size[1], size[2]) * 0.5)),
                Rotation3::identity(),
            ),
            Shape::Cylinder { radius, length } => (
                Geometry::Cylinder(Cylinder::new(0.5 * length, radius)),
                // parry's cylinder runs along y; turning about x by +90° maps y to z.
                Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2),
            ),
            Shape::Capsule { radius, length } => (
                Geometry::Capsule(Capsule::new_z(0.5 * length, radius)),
                Rotation3::identity(),
            ),
        };
        let q = UnitQuaternion::from_rotation_matrix(&(rotation * local));
        let pose = Pose::from_parts(to_parry(&position), Rotation::from_xyzw(q.i, q.j, q.k, q.w));
        Ok(Obstacle {
            name,
            shape,
            position,
            rpy,
            rotation,
            pose,
            geometry,
            local: Local::of(&shape),
            to_local: rotation.matrix().transpose(),
            bound: shape.bounding_radius(),
        })
    }

    /// Optional name given in the scene file.
    pub fn name(&self) -> Option<&str> {
        self.name.as_deref()
    }

    /// A label for messages: the name, or the shape's name.
    pub fn label(&self) -> &str {
        self.name.as_deref().unwrap_or(self.shape.name())
    }

    /// The shape and its sizes.
    pub fn shape(&self) -> &Shape {
        &self.shape
    }

    /// Position of the obstacle's centre (m).
    pub fn position(&self) -> &Vector3<f64> {
        &self.position
    }

    /// Roll, pitch, yaw (rad).
    pub fn rpy(&self) -> &Vector3<f64> {
        &self.rpy
    }

    /// Rotation from the obstacle frame to the world frame.
    pub fn rotation(&self) -> &Rotation3<f64> {
        &self.rotation
    }

    /// Projection of a world point onto the obstacle's surface (`solid = false`): the
    /// closest surface point, in world coordinates, and whether `p` is inside.
    pub fn project_point(&self, p: &Vector3<f64>) -> (Vector3<f64>, bool) {
        let pt = to_parry(p);
        let proj: PointProjection = match &self.geometry {
            Geometry::Ball(s) => s.project_point(&self.pose, pt, false),
            Geometry::Cuboid(s) => s.project_point(&self.pose, pt, false),
            Geometry::Cylinder(s) => s.project_point(&self.pose, pt, false),
            Geometry::Capsule(s) => s.project_point(&self.pose, pt, false),
        };
        (from_parry(proj.point), proj.is_inside)
    }

    /// Radius of the smallest ball about [`position`](Self::position) that holds the
    /// obstacle: `signed_distance(p) ≥ |p − position| − bounding_radius()` everywhere.
    pub fn bounding_radius(&self) -> f64 {
        self.bound
    }

    /// `p` in the obstacle's frame.
    #[inline]
    fn local_point(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.to_local * (p - self.position)
    }

    /// Signed distance from a world point to the obstacle's surface, negative inside
    /// (closed form in the obstacle's frame; equal to parry3d-f64's `distance_to_point`
    /// with `solid = false` to rounding).
    #[inline]
    pub fn signed_distance(&self, p: &Vector3<f64>) -> f64 {
        self.local.distance(&self.local_point(p))
    }

    /// Signed distance and its gradient, always a finite unit vector for a finite `p`:
    /// where the distance has no gradient (the centre of a sphere, the axis of a
    /// cylinder, a box's medial surface or edges) it is the gradient of one of the smooth
    /// pieces that meet there.
    #[inline]
    pub fn signed_distance_gradient(&self, p: &Vector3<f64>) -> (f64, Vector3<f64>) {
        let (d, g) = self.local.distance_gradient(&self.local_point(p));
        (d, self.to_local.tr_mul(&g))
    }

    /// Signed distance and its gradient. Kept for callers of the first version: the
    /// gradient is now always given (see [`signed_distance_gradient`](Self::signed_distance_gradient)).
    pub fn distance_gradient(&self, p: &Vector3<f64>) -> (f64, Option<Vector3<f64>>) {
        let (d, g) = self.signed_distance_gradient(p);
        (d, Some(g))
    }

    /// parry3d-f64's signed distance, the reference of the closed forms in tests.
    #[cfg(test)]
    pub(crate) fn parry_distance(&self, p: &Vector3<f64>) -> f64 {
        let pt = to_parry(p);
        match &self.geometry {
            Geometry::Ball(s) => s.distance_to_point(&self.pose, pt, false),
            Geometry::Cuboid(s) => s.distance_to_point(&self.pose, pt, false),
            Geometry::Cylinder(s) => s.distance_to_point(&self.pose, pt, false),
            Geometry::Capsule(s) => s.distance_to_point(&self.pose, pt, false),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cylinder_runs_along_z() {
        let o = Obstacle::new(
            None,
            Shape::Cylinder {
                radius: 0.1,
                length: 1.0,
            },
            Vector3::zeros(),
            Vector3::zeros(),
        )
        .unwrap();
        // 0.4 up the axis is inside (half length 0.5), 0.4 sideways is outside.
        assert!((o.signed_distance(&Vector3::new(0.0, 0.0, 0.4)) + 0.1).abs() < 1e-12);
        assert!((o.signed_distance(&Vector3::new(0.0, 0.4, 0.0)) - 0.3).abs() < 1e-12);
    }

    #[test]
    fn yaw_turns_a_box() {
        let o = Obstacle::new(
            None,
            Shape::Box {
                size: [2.0, 0.2, 0.2],
            },
            Vector3::new(1.0, 0.0, 0.0),
            Vector3::new(0.0, 0.0, std::f64::consts::FRAC_PI_2),
        )
        .unwrap();
        // Long axis now along y through (1, 0, 0).
        assert!(o.signed_distance(&Vector3::new(1.0, 0.9, 0.0)) < 0.0);
        assert!((o.signed_distance(&Vector3::new(1.5, 0.0, 0.0)) - 0.4).abs() < 1e-12);
    }

    fn obstacle(shape: Shape, position: [f64; 3], rpy: [f64; 3]) -> Obstacle {
        Obstacle::new(None, shape, Vector3::from(position), Vector3::from(rpy)).unwrap()
    }

    fn shapes() -> [Shape; 4] {
        [
            Shape::Sphere { radius: 0.3 },
            Shape::Box {
                size: [0.4, 0.6, 0.2],
            },
            Shape::Cylinder {
                radius: 0.15,
                length: 0.5,
            },
            Shape::Capsule {
                radius: 0.1,
                length: 0.4,
            },
        ]
    }

    #[test]
    fn rotated_box_is_closed_form() {
        // A unit cube turned 45° about z: along x its corner sticks out to √2/2.
        let o = obstacle(
            Shape::Box {
                size: [1.0, 1.0, 1.0],
            },
            [1.0, 2.0, 3.0],
            [0.0, 0.0, std::f64::consts::FRAC_PI_4],
        );
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let p = Vector3::new(1.0 + h + 0.5, 2.0, 3.0);
        // Nearest point is the vertical edge at x = 1 + h: distance 0.5, gradient +x.
        let (d, g) = o.signed_distance_gradient(&p);
        assert!((d - 0.5).abs() < 1e-12, "{d}");
        assert!((g - Vector3::x()).norm() < 1e-12, "{g}");
        // Along the face normal (1, 1, 0)/√2 from the centre.
        let n = Vector3::new(h, h, 0.0);
        let (d, g) = o.signed_distance_gradient(&(o.position() + n * 0.8));
        assert!((d - 0.3).abs() < 1e-12 && (g - n).norm() < 1e-12);
        let (d, g) = o.signed_distance_gradient(&(o.position() + n * 0.2));
        assert!((d + 0.3).abs() < 1e-12 && (g - n).norm() < 1e-12);
    }

    #[test]
    fn axis_aligned_box_is_closed_form() {
        let o = obstacle(
            Shape::Box {
                size: [2.0, 1.0, 0.5],
            },
            [0.0, 0.0, 0.0],
            [0.0; 3],
        );
        let (d, g) = o.signed_distance_gradient(&Vector3::new(1.0 + 0.3, 0.5 + 0.4, 0.1));
        assert!((d - 0.5).abs() < 1e-12);
        assert!((g - Vector3::new(0.6, 0.8, 0.0)).norm() < 1e-12);
        let (d, g) = o.signed_distance_gradient(&Vector3::new(0.1, 0.0, -0.2));
        assert!((d + 0.05).abs() < 1e-12);
        assert_eq!(g, -Vector3::z());
    }

    #[test]
    fn sign_is_negative_inside_and_positive_outside_for_every_shape() {
        for shape in shapes() {
            let o = obstacle(shape, [0.5, -0.2, 0.1], [0.3, -0.7, 1.1]);
            let c = *o.position();
            assert!(o.signed_distance(&c) < 0.0, "{shape:?}");
            let far = c + Vector3::new(0.0, 0.0, o.bounding_radius() + 0.01);
            assert!(o.signed_distance(&far) > 0.0, "{shape:?}");
            // Along the local z axis, 0.05 inside and outside the end or side.
            let axis = o.rotation() * Vector3::z();
            let reach = match shape {
                Shape::Sphere { radius } => radius,
                Shape::Box { size } => 0.5 * size[2],
                Shape::Cylinder { length, .. } => 0.5 * length,
                Shape::Capsule { radius, length } => radius + 0.5 * length,
            };
            for (s, sign) in [(reach - 0.05, -1.0), (reach + 0.05, 1.0)] {
                let d = o.signed_distance(&(c + axis * s));
                assert!((d - 0.05 * sign).abs() < 1e-12, "{shape:?}: {d}");
            }
        }
    }

    #[test]
    fn gradients_match_central_differences_away_from_kinks() {
        let h = 1e-6;
        for shape in shapes() {
            let o = obstacle(shape, [0.1, 0.2, -0.3], [0.4, 0.2, -0.9]);
            let mut checked = 0;
            for k in 0..200 {
                // A deterministic spray of points around the obstacle.
                let t = k as f64;
                let p = o.position()
                    + Vector3::new((t * 1.3).sin(), (t * 0.7).cos(), (t * 2.1).sin()) * 0.6;
                let (d, g) = o.signed_distance_gradient(&p);
                let mut fd = Vector3::zeros();
                for a in 0..3 {
                    let mut e = Vector3::zeros();
                    e[a] = h;
                    fd[a] = (o.signed_distance(&(p + e)) - o.signed_distance(&(p - e))) / (2.0 * h);
                }
                // Skip points where the two one-sided slopes disagree (edges, medial
                // surfaces): there the gradient is one of the pieces, not the FD mean.
                if (fd.norm() - 1.0).abs() > 1e-4 || d.abs() < 1e-3 {
                    continue;
                }
                assert!((g - fd).norm() < 1e-5, "{shape:?} at {p}: {g} vs {fd}");
                checked += 1;
            }
            assert!(checked > 100, "{shape:?}: only {checked} smooth points");
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::test_runner::Config {
            cases: 256,
            rng_seed: proptest::test_runner::RngSeed::Fixed(0x5eed),
            failure_persistence: None,
            ..proptest::test_runner::Config::default()
        })]

        #[test]
        fn closed_forms_agree_with_parry(
            kind in 0usize..4,
            a in 0.05f64..0.5, b in 0.05f64..0.5, c in 0.05f64..0.5,
            pos in proptest::array::uniform3(-1.0f64..1.0),
            rpy in proptest::array::uniform3(-3.2f64..3.2),
            p in proptest::array::uniform3(-1.5f64..1.5),
        ) {
            let shape = match kind {
                0 => Shape::Sphere { radius: a },
                1 => Shape::Box { size: [a, b, c] },
                2 => Shape::Cylinder { radius: a, length: b },
                _ => Shape::Capsule { radius: a, length: b },
            };
            let o = obstacle(shape, pos, rpy);
            let p = Vector3::from(p);
            let (d, g) = o.signed_distance_gradient(&p);
            proptest::prop_assert!((d - o.parry_distance(&p)).abs() < 1e-9);
            proptest::prop_assert!((o.signed_distance(&p) - d).abs() < 1e-12);
            proptest::prop_assert!((g.norm() - 1.0).abs() < 1e-12);
            // A small step along the gradient changes the distance by the step: the
            // gradient is the normal of the smooth piece the point is on.
            let s = 1e-4;
            proptest::prop_assert!((o.signed_distance(&(p + g * s)) - d - s).abs() < 1e-9);
            // The parry projection lies at |d| from p.
            let (q, inside) = o.project_point(&p);
            proptest::prop_assert!(((p - q).norm() - d.abs()).abs() < 1e-9);
            if d.abs() > 1e-9 {
                proptest::prop_assert_eq!(inside, d < 0.0);
            }
        }
    }
}
