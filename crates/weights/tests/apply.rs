//! Weighing whole demonstrations and trajectories, and what the helpers refuse.

use clamp_api::nalgebra::{DMatrix, Vector3};
use clamp_api::{io, Body, InputKind, Trajectory};
use clamp_weights::{
    weigh_demonstration, weigh_demonstration_with, weigh_trajectory, ObstacleHinge, Uniform,
    WeightSummary,
};

const ROOM: &str =
    "[[obstacle]]\nshape = \"box\"\nsize = [0.2, 0.2, 0.2]\nposition = [0.5, 0.0, 0.0]\n";

fn demo_text() -> String {
    let mut s = String::from("t,x,y\n");
    for i in 0..11 {
        s.push_str(&format!("{},{},0.15\n", i as f64 * 0.1, i as f64 * 0.1));
    }
    s
}

#[test]
fn a_pass_over_a_box_is_weighted_down_near_it() {
    let room = io::parse_scene(ROOM, "room.toml").unwrap();
    let demo = io::parse_demonstration(&demo_text(), "demo.csv").unwrap();
    let w = weigh_demonstration(&ObstacleHinge::default(), &demo, &room).unwrap();
    assert_eq!(w.len(), 11);
    // 2-D data lies in z = 0: at x = 0.5 the point is 0.05 above the box's +y face.
    assert!((w[5].clearance - 0.05).abs() < 1e-12);
    assert!(w[5].weight < 1e-6 && w[0].weight > 0.999);
    let s = WeightSummary::of(&w);
    assert_eq!(s.count, 11);
    assert!((s.min_clearance - 0.05).abs() < 1e-12);
    let below = w.iter().filter(|x| x.weight < 0.5).count();
    assert!((s.below_half - below as f64 / 11.0).abs() < 1e-15 && below > 0);
    let mean = w.iter().map(|x| x.weight).sum::<f64>() / 11.0;
    assert!((s.mean - mean).abs() < 1e-15);
}

#[test]
fn trajectories_weigh_their_states_like_demonstrations() {
    let room = io::parse_scene(ROOM, "room.toml").unwrap();
    let demo = io::parse_demonstration(&demo_text(), "demo.csv").unwrap();
    let mut states = DMatrix::zeros(4, demo.len());
    states.rows_mut(0, 2).copy_from(demo.positions());
    states.row_mut(2).fill(7.0); // velocities do not matter
    let traj = Trajectory::new(demo.names().to_vec(), demo.times().to_vec(), states).unwrap();
    let h = ObstacleHinge::new(0.2, 0.03).unwrap();
    assert_eq!(
        weigh_trajectory(&h, &traj, &room).unwrap(),
        weigh_demonstration(&h, &demo, &room).unwrap()
    );
}

/// A body that reads seven joint angles.
struct SevenJoints;
impl Body for SevenJoints {
    fn position_dim(&self) -> usize {
        7
    }
    fn sphere_count(&self) -> usize {
        1
    }
    fn radius(&self, _: usize) -> f64 {
        0.0
    }
    fn centres(&self, _: &[f64], c: &mut [Vector3<f64>], _: Option<&mut [DMatrix<f64>]>) {
        c[0] = Vector3::zeros();
    }
    fn centre_speed_bound(&self, _: usize, _: &[f64]) -> f64 {
        0.0
    }
}

#[test]
fn a_body_reading_more_coordinates_than_the_data_is_refused() {
    let room = io::parse_scene(ROOM, "room.toml").unwrap();
    let demo = io::parse_demonstration(&demo_text(), "demo.csv").unwrap();
    let e = weigh_demonstration_with(&Uniform, &demo, &room, &SevenJoints).unwrap_err();
    assert_eq!(e.input_kind(), Some(InputKind::DimensionMismatch));
    assert!(e.to_string().starts_with("demo.csv"), "{e}");
}

#[test]
fn bad_scenes_and_positions_are_clear_errors() {
    let e = io::parse_scene(
        "[[obstacle]]\nshape = \"cone\"\nposition = [0, 0, 0]\n",
        "room.toml",
    )
    .unwrap_err();
    assert_eq!(e.input_kind(), Some(InputKind::UnknownShape));
    assert!(e.to_string().contains("obstacle[1].shape"), "{e}");
    let e = io::parse_scene(
        "[[obstacle]]\nshape = \"box\"\nsize = [0.1, -0.2, 0.1]\nposition = [0, 0, 0]\n",
        "room.toml",
    )
    .unwrap_err();
    assert_eq!(e.input_kind(), Some(InputKind::InvalidSize));
    assert!(e.to_string().contains("obstacle[1].size[1]"), "{e}");
    let e = io::parse_demonstration("t,x,y\n0,0,0\n0.1,NaN,0\n0.2,0,0\n0.3,0,0\n", "d.csv")
        .unwrap_err();
    assert_eq!(e.input_kind(), Some(InputKind::NonFinite));
    assert!(e.to_string().starts_with("d.csv:3"), "{e}");
    let e = clamp_api::Obstacle::new(
        None,
        clamp_api::Shape::Sphere { radius: 0.1 },
        Vector3::new(f64::NAN, 0.0, 0.0),
        Vector3::zeros(),
    )
    .unwrap_err();
    assert_eq!(e.input_kind(), Some(InputKind::NonFinite));
}

/// A weight function that gives NaN where the clearance is small (as `obstacle-hinge`
/// with `sigma = 1e-200` did): the helpers refuse it, naming the data and the state,
/// rather than letting a NaN reach a learner or a weights CSV.
struct Rogue;

impl clamp_api::WeightFunction for Rogue {
    fn weight(&self, state: &[f64], _ctx: &clamp_api::WeightContext<'_>) -> clamp_api::Weight {
        clamp_api::Weight {
            clearance: 0.0,
            weight: if state[0] > 0.25 { f64::NAN } else { 1.0 },
        }
    }
}

#[test]
fn a_weight_that_is_not_in_0_1_is_refused_naming_the_demo_and_state() {
    let room = io::parse_scene(ROOM, "room.toml").unwrap();
    let demo = io::parse_demonstration(&demo_text(), "demo.csv").unwrap();
    let e = weigh_demonstration(&Rogue, &demo, &room).unwrap_err();
    assert_eq!(e.input_kind(), Some(InputKind::InvalidValue));
    let s = e.to_string();
    assert!(
        s.starts_with("demo.csv: field `states[3]`") && s.contains("NaN"),
        "{s}"
    );
    let mut states = DMatrix::zeros(4, demo.len());
    states.rows_mut(0, 2).copy_from(demo.positions());
    let traj = Trajectory::new(demo.names().to_vec(), demo.times().to_vec(), states).unwrap();
    let body = clamp_api::PointBody::new(2, 0.0);
    let e =
        clamp_weights::weigh_trajectory_from(&Rogue, &traj, "demo.csv", &room, &body).unwrap_err();
    assert!(
        e.to_string().starts_with("demo.csv: field `states[3]`"),
        "{e}"
    );
    let e = weigh_trajectory(&Rogue, &traj, &room).unwrap_err();
    assert!(
        e.to_string().starts_with("trajectory: field `states[3]`"),
        "{e}"
    );
}

/// The case end to end: `obstacle-hinge:sigma=1e-200` is refused when built,
/// naming the parameter.
#[test]
fn a_hinge_whose_sigma_squared_underflows_is_refused_by_the_registry() {
    let registry = clamp_api::registry::Registry::global().unwrap();
    let spec =
        clamp_api::registry::PluginSpec::parse_word("obstacle-hinge:sigma=1e-200", "--weight")
            .unwrap();
    let e = registry.weight(&spec).err().unwrap();
    assert!(e.is_bad_input());
    let s = e.to_string();
    assert!(s.starts_with("--weight: field `sigma`"), "{s}");
    assert!(s.contains("underflows"), "{s}");
}
