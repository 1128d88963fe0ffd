//! [`Scene`]: the obstacles of a room, as parry3d-f64 shapes with poses.

mod local;
mod obstacle;
mod sdf;
mod shape;

pub use obstacle::Obstacle;
pub use sdf::FAR;
pub use shape::{Shape, SHAPE_NAMES};

/// The obstacles of a room. An empty scene is a room without obstacles.
#[derive(Debug, Clone, Default)]
pub struct Scene {
    obstacles: Vec<Obstacle>,
}

impl Scene {
    /// A scene with the given obstacles.
    pub fn new(obstacles: Vec<Obstacle>) -> Self {
        Scene { obstacles }
    }

    /// A room without obstacles.
    pub fn empty() -> Self {
        Scene::default()
    }

    /// The obstacles.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// Number of obstacles.
    pub fn len(&self) -> usize {
        self.obstacles.len()
    }

    /// Whether the room has no obstacles.
    pub fn is_empty(&self) -> bool {
        self.obstacles.is_empty()
    }

    /// Add an obstacle.
    pub fn push(&mut self, obstacle: Obstacle) {
        self.obstacles.push(obstacle);
    }
}
