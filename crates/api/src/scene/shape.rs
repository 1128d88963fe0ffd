//! [`Shape`]: the obstacle shapes of a scene file, with their sizes.

use serde::{Deserialize, Serialize};

use crate::error::{Error, InputKind, Location, Result};

/// Names of the shapes a scene file accepts.
pub const SHAPE_NAMES: [&str; 4] = ["sphere", "box", "cylinder", "capsule"];

/// An obstacle shape in its own frame, sizes in metres.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "lowercase", deny_unknown_fields)]
pub enum Shape {
    /// A ball of `radius` centred at the origin.
    Sphere {
        /// Radius (m), > 0.
        radius: f64,
    },
    /// A box with full edge lengths `size = [x, y, z]`, centred at the origin.
    Box {
        /// Full edge lengths (m), each > 0.
        size: [f64; 3],
    },
    /// A cylinder along the local `z` axis (as in URDF), centred at the origin.
    Cylinder {
        /// Radius (m), > 0.
        radius: f64,
        /// Full length along `z` (m), > 0.
        length: f64,
    },
    /// A capsule: the segment of `length` along the local `z` axis, centred at the
    /// origin, swept by a ball of `radius`.
    Capsule {
        /// Radius (m), > 0.
        radius: f64,
        /// Length of the inner segment along `z` (m), ≥ 0.
        length: f64,
    },
}

impl Shape {
    /// The shape's name as written in scene files.
    pub fn name(&self) -> &'static str {
        match self {
            Shape::Sphere { .. } => "sphere",
            Shape::Box { .. } => "box",
            Shape::Cylinder { .. } => "cylinder",
            Shape::Capsule { .. } => "capsule",
        }
    }

    /// Check that every size is finite and positive (a capsule's length may be 0).
    /// `field` names the obstacle in errors, e.g. `obstacle[2]`.
    pub fn validate(&self, origin: &str, field: &str) -> Result<()> {
        let check = |name: &str, v: f64, allow_zero: bool| -> Result<()> {
            let ok = v.is_finite() && (v > 0.0 || (allow_zero && v == 0.0));
            if ok {
                Ok(())
            } else {
                Err(Error::input(
                    origin,
                    Location::Field(format!("{field}.{name}")),
                    if v.is_finite() {
                        InputKind::InvalidSize
                    } else {
                        InputKind::NonFinite
                    },
                    format!(
                        "found {v}, expected a {} number of metres",
                        if allow_zero {
                            "non-negative"
                        } else {
                            "positive"
                        }
                    ),
                ))
            }
        };
        match *self {
            Shape::Sphere { radius } => check("radius", radius, false),
            Shape::Box { size } => {
                for (k, s) in size.iter().enumerate() {
                    check(&format!("size[{k}]"), *s, false)?;
                }
                Ok(())
            }
            Shape::Cylinder { radius, length } => {
                check("radius", radius, false)?;
                check("length", length, false)
            }
            Shape::Capsule { radius, length } => {
                check("radius", radius, false)?;
                check("length", length, true)
            }
        }
    }

    /// Radius of the smallest ball about the origin that holds the shape.
    pub fn bounding_radius(&self) -> f64 {
        match *self {
            Shape::Sphere { radius } => radius,
            Shape::Box { size } => {
                0.5 * (size[0].powi(2) + size[1].powi(2) + size[2].powi(2)).sqrt()
            }
            Shape::Cylinder { radius, length } => (radius.powi(2) + (0.5 * length).powi(2)).sqrt(),
            Shape::Capsule { radius, length } => radius + 0.5 * length,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_must_be_positive() {
        let e = Shape::Box {
            size: [0.1, -0.2, 0.3],
        }
        .validate("room.toml", "obstacle[1]")
        .unwrap_err();
        assert_eq!(e.input_kind(), Some(InputKind::InvalidSize));
        assert!(e.to_string().contains("obstacle[1].size[1]"), "{e}");
        assert!(Shape::Capsule {
            radius: 0.1,
            length: 0.0
        }
        .validate("r", "o")
        .is_ok());
        assert!(Shape::Cylinder {
            radius: 0.1,
            length: 0.0
        }
        .validate("r", "o")
        .is_err());
    }

    #[test]
    fn bounding_radius_of_a_box_is_half_its_diagonal() {
        let r = Shape::Box {
            size: [2.0, 2.0, 1.0],
        }
        .bounding_radius();
        assert!((r - 1.5).abs() < 1e-15);
    }
}
