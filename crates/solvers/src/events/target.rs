//! Where a start or goal event puts the body: [`Target`], the typed value code builds
//! events from, and [`Space`], the `space` parameter of the `start` and `goal` words.

use clamp_api::registry::ParamValue;
use serde::Deserialize;

/// The coordinates a start or goal position is given in (the `space` parameter).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Space {
    /// `task` when the body has a task map (a robot arm), the position has the map's task
    /// dimension and not the joint count; `state` otherwise. For words and files only:
    /// code states the space with a [`Target`].
    Auto,
    /// The state's own position coordinates: a point's `x, y, z`, an arm's joint angles.
    State,
    /// The end effector's task position through the body's task map (a robot arm).
    Task,
}

/// The choices of the `space` parameter, as declared.
pub const SPACE_CHOICES: &[&str] = &["auto", "state", "task"];

impl Space {
    /// The parameter's word for this space.
    pub fn word(self) -> &'static str {
        match self {
            Space::Auto => "auto",
            Space::State => "state",
            Space::Task => "task",
        }
    }
}

/// A start or goal position as code gives it: the space it is in is part of the value,
/// never guessed from its length.
#[derive(Debug, Clone, PartialEq)]
pub enum Target {
    /// The state's own position coordinates (a point's position, an arm's joint angles).
    State(Vec<f64>),
    /// The end effector's task position (m), through the body's task map.
    Task(Vec<f64>),
}

impl Target {
    /// The position's coordinates.
    pub fn position(&self) -> &[f64] {
        match self {
            Target::State(p) | Target::Task(p) => p,
        }
    }

    /// The space the position is in.
    pub fn space(&self) -> Space {
        match self {
            Target::State(_) => Space::State,
            Target::Task(_) => Space::Task,
        }
    }

    /// The `position` and `space` parameters of this target.
    pub(super) fn values(&self) -> [(&'static str, ParamValue); 2] {
        [
            ("position", ParamValue::FloatList(self.position().to_vec())),
            ("space", ParamValue::Str(self.space().word().into())),
        ]
    }
}
