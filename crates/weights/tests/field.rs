//! The distance field against the exact scene distance.

use std::sync::Arc;

use clamp_api::nalgebra::Vector3;
use clamp_api::{InputKind, Obstacle, Scene, Shape, SignedDistance};
use clamp_weights::DistanceField;

fn room() -> Arc<Scene> {
    let o = |shape, p: [f64; 3], rpy: [f64; 3]| {
        Obstacle::new(None, shape, Vector3::from(p), Vector3::from(rpy)).unwrap()
    };
    Arc::new(Scene::new(vec![
        o(Shape::Sphere { radius: 0.15 }, [0.3, 0.3, 0.2], [0.0; 3]),
        o(
            Shape::Box {
                size: [0.3, 0.2, 0.4],
            },
            [-0.3, 0.1, 0.0],
            [0.0; 3],
        ),
        o(
            Shape::Box {
                size: [0.2, 0.5, 0.1],
            },
            [0.1, -0.35, -0.2],
            [0.3, -0.2, 0.8],
        ),
        o(
            Shape::Cylinder {
                radius: 0.08,
                length: 0.4,
            },
            [0.4, -0.1, 0.1],
            [1.0, 0.0, 0.0],
        ),
    ]))
}

const CELL: f64 = 0.05;

fn field(scene: &Arc<Scene>) -> DistanceField {
    DistanceField::build(
        scene.clone(),
        Vector3::repeat(-0.6),
        Vector3::repeat(0.6),
        CELL,
        16 << 20,
    )
    .unwrap()
}

/// Deterministic points spread over `[-s, s]³`.
fn points(n: usize, s: f64) -> impl Iterator<Item = Vector3<f64>> {
    (0..n).map(move |k| {
        let t = k as f64 + 0.5;
        Vector3::new(
            (t * 0.618).fract(),
            (t * 0.414).fract(),
            (t * 0.732).fract(),
        ) * (2.0 * s)
            - Vector3::repeat(s)
    })
}

#[test]
fn interpolation_is_within_half_a_cell_diagonal_away_from_edges() {
    let scene = room();
    let f = field(&scene);
    let half_diag = f.grid().half_diagonal();
    let (mut checked, mut worst) = (0, 0f64);
    for p in points(3000, 0.55) {
        // Away from edges and medial surfaces: the exact gradient is the same at the
        // corners of the cell around p, so the distance is smooth there.
        let (_, g) = scene.distance_gradient(&p);
        let smooth = (0..8).all(|c| {
            let o = Vector3::new((c & 1) as f64, ((c >> 1) & 1) as f64, (c >> 2) as f64);
            let q = p + (o - Vector3::repeat(0.5)) * (2.0 * CELL);
            scene.distance_gradient(&q).1.dot(&g) > 0.98
        });
        if !smooth {
            continue;
        }
        let err = (f.distance(&p) - scene.distance(&p)).abs();
        assert!(err <= 0.5 * half_diag, "{p}: error {err}");
        worst = worst.max(err);
        checked += 1;
    }
    assert!(checked > 300, "only {checked} smooth points");
    eprintln!(
        "{checked} smooth points, worst error {worst:.2e} m (bound {:.2e})",
        0.5 * half_diag
    );
}

#[test]
fn nodes_hold_the_exact_distance() {
    let scene = room();
    let f = field(&scene);
    let [nx, ny, nz] = f.grid().counts();
    for (i, j, k) in [
        (0, 0, 0),
        (3, 7, 11),
        (nx - 1, ny - 1, nz - 1),
        (nx / 2, 0, nz - 1),
    ] {
        let p = f.grid().node(i, j, k);
        assert!(
            (f.distance(&p) - scene.distance(&p)).abs() < 1e-6,
            "node {i},{j},{k}"
        );
    }
}

#[test]
fn gradient_is_the_gradient_of_the_interpolant() {
    let f = field(&room());
    let h = 1e-6;
    for p in points(400, 0.55) {
        let (d, g) = f.distance_gradient(&p);
        assert_eq!(d, f.distance(&p));
        let mut fd = Vector3::zeros();
        for a in 0..3 {
            let mut e = Vector3::zeros();
            e[a] = h;
            fd[a] = (f.distance(&(p + e)) - f.distance(&(p - e))) / (2.0 * h);
        }
        // Central differences straddle a cell face only within h of it.
        let u = (p - f.grid().origin()) / CELL;
        if u.iter().any(|x| (x - x.round()).abs() < 1e-3) {
            continue;
        }
        assert!((g - fd).norm() < 1e-5, "{p}: {g} vs {fd}");
        // Each component averages slopes of a 1-Lipschitz function along cell edges.
        assert!(g.iter().all(|v| v.is_finite() && v.abs() <= 1.0 + 1e-6));
    }
}

#[test]
fn queries_beyond_the_grid_are_exact() {
    let scene = room();
    let f = field(&scene);
    for p in [
        Vector3::new(0.61, 0.0, 0.0),
        Vector3::new(-2.0, 0.3, 0.1),
        Vector3::new(0.0, 0.0, 5.0),
    ] {
        assert!(!f.contains(&p));
        assert_eq!(f.distance(&p), scene.distance(&p));
        assert_eq!(f.distance_gradient(&p), scene.distance_gradient(&p));
    }
    assert!(f.contains(&Vector3::repeat(0.6)));
    assert!(f.contains(&Vector3::repeat(-0.6)));
}

#[test]
fn memory_is_reported_and_budget_enforced() {
    let scene = room();
    let f = field(&scene);
    let [nx, ny, nz] = f.grid().counts();
    assert_eq!([nx, ny, nz], [25, 25, 25]);
    assert_eq!(f.memory_bytes(), nx * ny * nz * 4);
    assert_eq!(f.memory_bytes(), f.grid().memory_bytes());
    let e = DistanceField::build(
        scene,
        Vector3::repeat(-1.0),
        Vector3::repeat(1.0),
        0.001,
        1 << 30,
    )
    .unwrap_err();
    assert_eq!(e.input_kind(), Some(InputKind::InvalidSize));
    assert!(e.to_string().contains("over the memory budget"), "{e}");
}

#[test]
fn empty_scene_field_is_far_everywhere() {
    let f = DistanceField::build(
        Arc::new(Scene::empty()),
        Vector3::zeros(),
        Vector3::repeat(0.1),
        0.05,
        1 << 20,
    )
    .unwrap();
    let (d, g) = f.distance_gradient(&Vector3::repeat(0.03));
    assert!((d - clamp_api::scene::FAR).abs() < 1.0);
    assert!(g.iter().all(|v| v.is_finite()));
}
