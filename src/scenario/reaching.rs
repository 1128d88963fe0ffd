//! The *reaching* scenario: a common goal, starts spread over the workspace, and the three
//! boxes of the authors' recording room in the way of some of them.

use std::sync::Arc;

use crate::api::nalgebra::Vector3;
use crate::api::{Demonstration, Location, Obstacle, Result, Scene, Shape};
use rand::{Rng, SeedableRng};

use super::path::{detour, straight, PATH_POINTS};
use super::timing::Timing;
use super::Scenario;

/// The goal all reaching demos share (m).
pub const GOAL: [f64; 3] = [0.0, -0.69, 0.07];

/// Samples of each demonstration.
pub const SAMPLES: usize = 250;

/// Clearance (m) a person keeps from a box when going around it.
const HUMAN_MARGIN: f64 = 0.1;

fn boxes(offset: Vector3<f64>) -> Result<Scene> {
    let specs = [
        ([0.28, -0.46, 0.075], [0.09, 0.05, 0.25]),
        ([0.45, -0.35, -0.005], [0.10, 0.04, 0.09]),
        ([0.20, -0.26, 0.04], [0.09, 0.045, 0.18]),
    ];
    let obstacles = specs
        .iter()
        .enumerate()
        .map(|(k, (c, s))| {
            Obstacle::new(
                Some(format!("box{}", k + 1)),
                Shape::Box { size: *s },
                Vector3::from(*c) + offset,
                Vector3::zeros(),
            )
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(Scene::new(obstacles))
}

/// Generate `count` reaching demos with the given seed. Half start on the open side of the
/// room and go nearly straight; the others start behind the boxes and detour around them.
/// Rooms: `room` (where the demos were recorded), `room_empty`, `room_displaced`.
/// `count` must pass [`check_demos`](super::check_demos).
pub fn reaching(count: usize, seed: u64) -> Result<Scenario> {
    super::check_demos(
        "reaching",
        count,
        "scenario reaching",
        Location::Field("demos".into()),
    )?;
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let room = Arc::new(boxes(Vector3::zeros())?);
    let displaced = Arc::new(boxes(Vector3::new(-0.12, -0.04, 0.0))?);
    let timing = Timing {
        samples: SAMPLES,
        rate: 46.0,
        pace_spread: 0.15,
        noise: 0.0015,
    };
    let goal = Vector3::from(GOAL);
    let mut demos = Vec::with_capacity(count);
    for k in 0..count {
        let cluttered = k % 2 == 1;
        // Behind the boxes the start is low, so the straight way runs into them.
        let start = if cluttered {
            Vector3::new(
                rng.random_range(0.3..0.55),
                rng.random_range(-0.2..-0.05),
                rng.random_range(0.03..0.12),
            )
        } else {
            // Far enough from the boxes that the whole way keeps the paper's ε = 0.3 m.
            Vector3::new(
                rng.random_range(-0.5..-0.3),
                rng.random_range(-0.15..0.0),
                rng.random_range(0.08..0.3),
            )
        };
        let mut path = straight(&start, &goal, PATH_POINTS);
        // People pass the boxes on the open side, towards the goal, a little higher.
        let side = Vector3::new(-1.0, 0.0, 0.5).normalize();
        detour(&mut path, room.as_ref(), HUMAN_MARGIN, Some(side));
        let (times, pos) = timing.sample(&path, &mut rng);
        let names = ["x", "y", "z"].map(String::from).to_vec();
        let demo = Demonstration::new(format!("reaching demo {}", k + 1), names, times, pos, None)?
            .with_scene(room.clone());
        demos.push(demo);
    }
    Ok(Scenario {
        name: "reaching",
        demo_scene: vec!["room".into(); demos.len()],
        demos,
        scenes: vec![
            ("room".into(), room),
            ("room_empty".into(), Arc::new(Scene::empty())),
            ("room_displaced".into(), displaced),
        ],
        anchor: GOAL,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::api::SignedDistance;

    #[test]
    fn demos_are_collision_free_and_reach_the_goal() {
        let s = reaching(8, 1).unwrap();
        assert_eq!(s.demos.len(), 8);
        let room = &s.scenes[0].1;
        let mut detours = 0;
        for d in &s.demos {
            assert_eq!(d.len(), 250);
            let p = d.positions();
            let end = Vector3::new(p[(0, 249)], p[(1, 249)], p[(2, 249)]);
            assert!((end - Vector3::from(GOAL)).norm() < 1e-9);
            let start = p.column(0).into_owned();
            let mut max_dev: f64 = 0.0;
            for i in 0..250 {
                let q = Vector3::new(p[(0, i)], p[(1, i)], p[(2, i)]);
                assert!(room.distance(&q) > 0.03, "demo runs into a box");
                let a = Vector3::new(start[0], start[1], start[2]);
                let u = (end - a).normalize();
                let r = q - a;
                max_dev = max_dev.max((r - u * r.dot(&u)).norm());
            }
            if max_dev > 0.05 {
                detours += 1;
            }
        }
        assert!(detours >= 2, "some demos must detour ({detours})");
    }
}
