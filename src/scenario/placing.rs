//! The *placing* scenario: a common start, goals spread on a table; the first demos lift
//! the object over a large obstacle in the way, the later ones are recorded with it gone.

use std::sync::Arc;

use crate::api::nalgebra::Vector3;
use crate::api::{Demonstration, Location, Obstacle, Result, Scene, Shape};
use rand::{Rng, SeedableRng};

use super::path::{detour, straight, PATH_POINTS};
use super::timing::Timing;
use super::Scenario;

/// Where the object is picked up (m).
pub const START: [f64; 3] = [0.45, -0.25, 0.05];

/// Samples of each demonstration.
pub const SAMPLES: usize = 200;

/// Clearance (m) kept above the obstacle.
const HUMAN_MARGIN: f64 = 0.06;

/// Height (m) of the small lift a person makes even on a clear table.
const NATURAL_LIFT: f64 = 0.055;

/// Generate `influenced` demos over the obstacle followed by `clean` demos without it.
/// Rooms: `cluttered` (with the obstacle) and `clean`.
/// `influenced` must pass [`check_demos`](super::check_demos).
pub fn placing(influenced: usize, clean: usize, seed: u64) -> Result<Scenario> {
    let location = || Location::Field("demos".into());
    super::check_demos(
        "placing",
        influenced.max(clean),
        "scenario placing",
        location(),
    )?;
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let cluttered = Arc::new(Scene::new(vec![Obstacle::new(
        Some("crate".into()),
        Shape::Box {
            size: [0.12, 0.6, 0.22],
        },
        Vector3::new(0.15, -0.35, 0.06),
        Vector3::zeros(),
    )?]));
    let empty = Arc::new(Scene::empty());
    let timing = Timing {
        samples: SAMPLES,
        rate: 46.0,
        pace_spread: 0.12,
        noise: 0.001,
    };
    let start = Vector3::from(START);
    let mut demos = Vec::new();
    let mut demo_scene = Vec::new();
    for k in 0..influenced + clean {
        let goal = Vector3::new(
            rng.random_range(-0.3..-0.1),
            rng.random_range(-0.5..-0.25),
            0.05,
        );
        let mut path = straight(&start, &goal, PATH_POINTS);
        let (scene, name) = if k < influenced {
            detour(
                &mut path,
                cluttered.as_ref(),
                HUMAN_MARGIN,
                Some(Vector3::z()),
            );
            (cluttered.clone(), "cluttered")
        } else {
            let n = path.len();
            for (j, p) in path.iter_mut().enumerate() {
                let s = j as f64 / (n - 1) as f64;
                p.z += NATURAL_LIFT * (std::f64::consts::PI * s).sin().powi(2);
            }
            (empty.clone(), "clean")
        };
        let (times, pos) = timing.sample(&path, &mut rng);
        let names = ["x", "y", "z"].map(String::from).to_vec();
        demos.push(
            Demonstration::new(format!("placing demo {}", k + 1), names, times, pos, None)?
                .with_scene(scene),
        );
        demo_scene.push(name.to_string());
    }
    Ok(Scenario {
        name: "placing",
        demos,
        scenes: vec![("cluttered".into(), cluttered), ("clean".into(), empty)],
        demo_scene,
        anchor: START,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::api::SignedDistance;

    #[test]
    fn first_demos_clear_the_obstacle_later_ones_stay_low() {
        let s = placing(3, 3, 7).unwrap();
        let crate_room = &s.scenes[0].1;
        for (k, d) in s.demos.iter().enumerate() {
            let p = d.positions();
            let peak = (0..d.len()).map(|i| p[(2, i)]).fold(f64::MIN, f64::max);
            if k < 3 {
                assert_eq!(s.demo_scene[k], "cluttered");
                for i in 0..d.len() {
                    let q = Vector3::new(p[(0, i)], p[(1, i)], p[(2, i)]);
                    assert!(crate_room.distance(&q) > 0.03);
                }
                assert!(peak > 0.2, "lifted over the crate: {peak}");
            } else {
                assert!(peak < 0.05 + NATURAL_LIFT + 0.01, "{peak}");
            }
        }
    }
}
