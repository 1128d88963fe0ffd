//! [`Obstacle`]: a shape placed in the world, with its parry3d-f64 geometry.

use nalgebra::{Rotation3, UnitQuaternion, Vector3};
use parry3d_f64::math::{Pose, Rotation, Vector};
use parry3d_f64::query::{PointProjection, PointQuery};
use parry3d_f64::shape::{Ball, Capsule, Cuboid, Cylinder};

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

    /// Signed distance from a world point to the obstacle's surface, negative inside.
    pub fn signed_distance(&self, p: &Vector3<f64>) -> f64 {
        let pt = to_parry(p);
        match &self.geometry {
            Geometry::Ball(s) => s.distance_to_point(&self.pose, pt, false),
            Geometry::Cuboid(s) => s.distance_to_point(&self.pose, pt, false),
            Geometry::Cylinder(s) => s.distance_to_point(&self.pose, pt, false),
            Geometry::Capsule(s) => s.distance_to_point(&self.pose, pt, false),
        }
    }

    /// Signed distance and its gradient, when the closest surface point gives a direction
    /// (`None` for the gradient on the surface or at a point with no unique closest point).
    pub fn distance_gradient(&self, p: &Vector3<f64>) -> (f64, Option<Vector3<f64>>) {
        let d = self.signed_distance(p);
        let (q, _) = self.project_point(p);
        let diff = p - q;
        let n = diff.norm();
        if n.is_finite() && n > 1e-9 {
            (d, Some(if d < 0.0 { -diff / n } else { diff / n }))
        } else {
            (d, None)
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
}
