//! Synthetic skills for the held-out benchmark, recorded as a person would: each demo has
//! its own start and goal, duration (2–4 s) and sampling rate (30–60 Hz), a 2-mm tremor,
//! and some were recorded in a room with a box in the way and detour around it.
//!
//! - `reach`: a straight reach between spread starts and goals; every other demo is
//!   recorded with a box on its way and bends around it;
//! - `stroke`: a curved stroke, bulging sideways and up by a third of its length;
//! - `place`: lift an object 0.15 m, carry it over, set it down.

use std::sync::Arc;

use crate::api::nalgebra::Vector3;
use crate::api::{Demonstration, Obstacle, Result, Scene, Shape};
use crate::scenario::path::{detour, straight, PATH_POINTS};
use crate::scenario::timing::Timing;
use rand::{Rng, SeedableRng};

/// The skills [`skill`] knows, in the order the benchmark runs them.
pub const SKILLS: &[&str] = &["reach", "stroke", "place"];

/// Standard deviation of the tremor (m).
pub const NOISE: f64 = 0.002;

/// Clearance (m) a person keeps from the box when going around it.
const MARGIN: f64 = 0.08;

/// `count` demonstrations of the skill `name` (one of [`SKILLS`]) with `seed`, each with
/// the scene it was recorded in.
pub fn skill(name: &str, count: usize, seed: u64) -> Result<Vec<Demonstration>> {
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed ^ hash(name));
    let empty = Arc::new(Scene::empty());
    (0..count)
        .map(|k| {
            let (path, scene) = match name {
                "reach" => reach(k, &mut rng, &empty)?,
                "stroke" => (stroke(&mut rng), empty.clone()),
                _ => (place(&mut rng), empty.clone()),
            };
            let duration = rng.random_range(2.0..4.0);
            let rate = [30.0, 46.0, 60.0][rng.random_range(0..3)];
            let timing = Timing {
                samples: (duration * rate) as usize + 1,
                rate,
                pace_spread: 0.15,
                noise: NOISE,
            };
            let (times, pos) = timing.sample(&path, &mut rng);
            let names = ["x", "y", "z"].map(String::from).to_vec();
            Ok(
                Demonstration::new(format!("{name} demo {}", k + 1), names, times, pos, None)?
                    .with_scene(scene),
            )
        })
        .collect()
}

fn hash(name: &str) -> u64 {
    name.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ b as u64).wrapping_mul(0x100_0000_01b3)
    })
}

fn uniform3(rng: &mut impl Rng, lo: [f64; 3], hi: [f64; 3]) -> Vector3<f64> {
    Vector3::from_fn(|r, _| rng.random_range(lo[r]..hi[r]))
}

/// A reach; odd demos are recorded with a box half-way and detour around it.
fn reach(
    k: usize,
    rng: &mut impl Rng,
    empty: &Arc<Scene>,
) -> Result<(Vec<Vector3<f64>>, Arc<Scene>)> {
    let start = uniform3(rng, [-0.5, -0.1, 0.1], [-0.4, 0.1, 0.25]);
    let goal = uniform3(rng, [0.3, -0.1, 0.05], [0.4, 0.1, 0.15]);
    let mut path = straight(&start, &goal, PATH_POINTS);
    if k % 2 == 0 {
        return Ok((path, empty.clone()));
    }
    let centre = (start + goal) / 2.0 + Vector3::new(0.0, 0.02, -0.02);
    let room = Arc::new(Scene::new(vec![Obstacle::new(
        Some("box".into()),
        Shape::Box {
            size: [0.08, 0.08, 0.1],
        },
        centre,
        Vector3::zeros(),
    )?]));
    detour(&mut path, room.as_ref(), MARGIN, Some(Vector3::z()));
    Ok((path, room))
}

/// A stroke bulging sideways and up: the straight line plus a `sin` bump.
fn stroke(rng: &mut impl Rng) -> Vec<Vector3<f64>> {
    let start = uniform3(rng, [-0.3, -0.45, 0.1], [-0.2, -0.35, 0.2]);
    let goal = uniform3(rng, [0.2, -0.45, 0.1], [0.3, -0.35, 0.2]);
    let bulge = Vector3::new(0.0, 0.8, 0.6) * ((goal - start).norm() / 3.0);
    let line = straight(&start, &goal, PATH_POINTS);
    line.iter()
        .enumerate()
        .map(|(j, p)| {
            let s = j as f64 / (PATH_POINTS - 1) as f64;
            p + bulge * (std::f64::consts::PI * s).sin()
        })
        .collect()
}

/// Lift 0.15 m, carry, set down: a smooth up-over-down profile.
fn place(rng: &mut impl Rng) -> Vec<Vector3<f64>> {
    let start = uniform3(rng, [0.4, -0.3, 0.03], [0.5, -0.2, 0.07]);
    let goal = uniform3(rng, [0.0, -0.65, 0.03], [0.1, -0.55, 0.07]);
    let line = straight(&start, &goal, PATH_POINTS);
    line.iter()
        .enumerate()
        .map(|(j, p)| {
            let s = j as f64 / (PATH_POINTS - 1) as f64;
            // Up fast, level over the middle, down fast: sin^(1/2) of the bump.
            let lift = (std::f64::consts::PI * s).sin().sqrt();
            p + Vector3::z() * (0.15 * lift)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::api::SignedDistance;

    #[test]
    fn demos_are_uneven_noisy_and_keep_clear_of_their_box() {
        for name in SKILLS {
            let demos = skill(name, 6, 3).unwrap();
            let durations: Vec<f64> = demos.iter().map(|d| d.times()[d.len() - 1]).collect();
            let lo = durations.iter().cloned().fold(f64::INFINITY, f64::min);
            let hi = durations.iter().cloned().fold(0.0, f64::max);
            assert!(hi - lo > 0.2, "{name}: durations {durations:?}");
            for d in &demos {
                let scene = d.scene().unwrap();
                let p = d.positions();
                for i in 0..d.len() {
                    let q = Vector3::new(p[(0, i)], p[(1, i)], p[(2, i)]);
                    assert!(scene.distance(&q) > 0.03, "{name}: into the box");
                }
            }
        }
        let reach = skill("reach", 4, 3).unwrap();
        assert!(reach[1].scene().unwrap().obstacles().len() == 1);
        assert!(reach[0].scene().unwrap().obstacles().is_empty());
    }
}
