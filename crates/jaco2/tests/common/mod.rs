//! Shared test helpers: seeded random configurations within the JACO2 limits.
#![allow(dead_code)]

use std::f64::consts::TAU;

use clamp_jaco2::Robot;
use rand::rngs::StdRng;
use rand::Rng;

/// A random configuration: limited joints uniform within their limits, unlimited ones
/// in [-2π, 2π).
pub fn random_q(robot: &Robot, rng: &mut StdRng) -> Vec<f64> {
    robot
        .joints()
        .iter()
        .map(|j| {
            if j.is_limited() {
                rng.random_range(j.lower..=j.upper)
            } else {
                rng.random_range(-TAU..TAU)
            }
        })
        .collect()
}
