//! [`End`]: a reproduction's start or goal as given — a position or an arm's
//! configuration — with the flag or file field that gave it, for errors.

use crate::api::nalgebra::Vector3;
use crate::api::{Error, InputKind, Location, PointBody, Result};
use crate::body::ReproductionBody;
use crate::jaco2::Endpoint;

/// What a start or goal gives.
#[derive(Debug, Clone, PartialEq)]
pub enum EndValue {
    /// A position: the prior's coordinates in task space, an arm's end effector `x, y, z`.
    Position(Vec<f64>),
    /// A joint configuration of an arm (rad, or m for a prismatic joint).
    Configuration(Vec<f64>),
}

/// A start or goal with where it was given (a flag, or a file and its field), for errors.
#[derive(Debug, Clone, PartialEq)]
pub struct End {
    /// The values.
    pub value: EndValue,
    /// The flag or the file that gave it.
    pub origin: String,
    /// Its field in the file; empty for a flag.
    pub field: String,
}

impl End {
    /// A position given at `origin`'s `field`.
    pub fn position(values: Vec<f64>, origin: &str, field: &str) -> End {
        End {
            value: EndValue::Position(values),
            origin: origin.into(),
            field: field.into(),
        }
    }

    /// A configuration given at `origin`'s `field`.
    pub fn configuration(values: Vec<f64>, origin: &str, field: &str) -> End {
        End {
            value: EndValue::Configuration(values),
            origin: origin.into(),
            field: field.into(),
        }
    }

    /// An end told by its number of values, as an experiment file gives it: for a body
    /// in task space always a position; for an arm 3 values are its end effector's
    /// position and as many as it has joints a configuration (a three-joint arm: a
    /// position); any other count is bad input naming the field.
    pub fn by_count(
        values: Vec<f64>,
        body: &ReproductionBody,
        origin: &str,
        field: &str,
    ) -> Result<End> {
        let Some(robot) = body.robot() else {
            return Ok(End::position(values, origin, field));
        };
        match values.len() {
            3 => Ok(End::position(values, origin, field)),
            n if n == robot.dof() => Ok(End::configuration(values, origin, field)),
            n => Err(Error::input(
                origin,
                Location::Field(field.into()),
                InputKind::DimensionMismatch,
                format!(
                    "{n} values, expected an end-effector position (3) or a configuration of \
                     the {} joints of `{}`",
                    robot.dof(),
                    robot.robot
                ),
            )),
        }
    }

    /// How errors name it: `origin: field`, or the flag.
    pub fn label(&self) -> String {
        if self.field.is_empty() {
            self.origin.clone()
        } else {
            format!("{}: {}", self.origin, self.field)
        }
    }

    /// The position it gives, as a point in 3-D.
    pub(super) fn point(&self) -> Option<Vector3<f64>> {
        match &self.value {
            EndValue::Position(p) => Some(PointBody::point(p)),
            EndValue::Configuration(_) => None,
        }
    }

    /// The arm's endpoint: an end-effector position (3 values) or a configuration.
    pub(super) fn endpoint(&self) -> Result<Endpoint> {
        match &self.value {
            EndValue::Configuration(q) => Ok(Endpoint::Configuration(q.clone())),
            EndValue::Position(p) if p.len() == 3 => {
                Ok(Endpoint::Position(Vector3::new(p[0], p[1], p[2])))
            }
            EndValue::Position(p) => Err(self.error(
                InputKind::DimensionMismatch,
                format!(
                    "{} values, expected an end-effector position x,y,z",
                    p.len()
                ),
            )),
        }
    }

    pub(super) fn error(&self, kind: InputKind, message: String) -> Error {
        let location = if self.field.is_empty() {
            Location::Whole
        } else {
            Location::Field(self.field.clone())
        };
        Error::input(self.origin.clone(), location, kind, message)
    }
}
