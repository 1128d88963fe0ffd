//! The random-task harness of whole-arm reproductions (`clamp::arm_tasks`): tasks lie in
//! the room's region with every sphere clear of the boxes, are reproducible by seed, and
//! a task by the demos' own start and goal reproduces validly with the UR5 of
//! `examples/ur5.urdf` (the benchmark's valid fraction over random tasks is in the README).

use clamp::api::nalgebra::Vector3;
use clamp::api::SignedDistance;
use clamp::arm_tasks::{random_tasks, reaching_prior, run_task, summary, REGION};
use clamp::jaco2::collision::FitOptions;
use clamp::jaco2::{load_arm, ArmBody, ArmSpec, Ik, IkOptions, IkTarget};

fn ur5() -> ArmBody {
    let spec = ArmSpec {
        robot: concat!(env!("CARGO_MANIFEST_DIR"), "/examples/ur5.urdf").into(),
        fit: FitOptions::default(),
        ..ArmSpec::default()
    };
    load_arm(&spec, "test").unwrap()
}

#[test]
fn tasks_lie_in_the_region_clear_of_the_boxes_and_follow_the_seed() {
    let (_, room) = reaching_prior(50).unwrap();
    let body = ur5();
    let tasks = random_tasks(&body, &room, 5, 3);
    assert_eq!(tasks, random_tasks(&body, &room, 5, 3));
    assert_ne!(tasks, random_tasks(&body, &room, 5, 4));
    let (lo, hi) = REGION;
    let mut ik = Ik::new(body.robot(), IkOptions::default()).unwrap();
    for [a, b] in &tasks {
        assert!((a - b).norm() >= 0.2);
        for p in [a, b] {
            assert!((0..3).all(|i| p[i] >= lo[i] && p[i] <= hi[i]), "{p:?}");
            // Outside the boxes (the drawn configuration cleared them by TASK_CLEARANCE).
            assert!(room.distance(p) > 0.0, "{p:?}");
            // Reachable: IK finds a configuration with the tip there.
            let seed = clamp::jaco2::home_configuration(body.robot());
            assert!(ik.solve(&IkTarget::Position(*p), &seed).is_ok(), "{p:?}");
        }
    }
}

#[test]
fn the_demos_own_task_reproduces_validly_with_the_ur5() {
    let (prior, room) = reaching_prior(50).unwrap();
    let task = [
        Vector3::new(-0.3, -0.05, 0.17),
        Vector3::new(0.0, -0.69, 0.07),
    ];
    let o = run_task(&ur5(), &prior, &room, &task).unwrap();
    assert!(o.valid, "{o:?}");
    let (valid, median, p90) = summary(&[o.clone(), o]);
    assert_eq!(valid, 1.0);
    assert!(median > 0.0 && p90 >= median);
}

/// The benchmark's first 10 tasks (seed 7, as `cargo bench --bench arm_tasks` draws them)
/// for each arm: every one valid — converged, certified collision-free, within the
/// position and velocity limits, start and goal within 1 mm (issue 17's target is
/// ≥ 95 % over the benchmark's 100).
#[test]
fn the_benchmarks_first_ten_tasks_end_valid_on_both_arms() {
    let (prior, room) = reaching_prior(50).unwrap();
    for (name, body) in [("jaco2", ArmBody::jaco2()), ("ur5", ur5())] {
        let tasks = random_tasks(&body, &room, 10, 7);
        let outcomes: Vec<_> = tasks
            .iter()
            .map(|t| run_task(&body, &prior, &room, t).unwrap())
            .collect();
        let failed: Vec<String> = outcomes
            .iter()
            .enumerate()
            .filter(|(_, o)| !o.valid)
            .map(|(k, o)| format!("task {k}: {}", o.why.as_deref().unwrap_or("")))
            .collect();
        assert!(failed.is_empty(), "{name}: {failed:?}");
        assert_eq!(summary(&outcomes).0, 1.0);
    }
}

/// The UR5 tasks of the benchmark (seed 7) whose quickest start and goal configurations
/// fail from both initial guesses — task 23 (q3 would leave its range), 33 and 59 (a
/// forearm sphere stuck inside a thin box) — end valid between other configurations.
#[test]
fn tasks_the_quickest_configurations_fail_end_valid_between_others() {
    let (prior, room) = reaching_prior(50).unwrap();
    let body = ur5();
    let tasks = random_tasks(&body, &room, 60, 7);
    for k in [23, 33, 59] {
        let o = run_task(&body, &prior, &room, &tasks[k]).unwrap();
        assert!(o.valid, "task {k}: {o:?}");
        assert!(o.endpoints >= 1 && o.attempts >= 3, "task {k}: {o:?}");
    }
}
