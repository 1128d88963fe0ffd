//! The JACO2 body: sphere model, coverage of every link, centres and Jacobians through
//! the `Body` trait (against forward kinematics and central differences), and the
//! `jaco2` plugin.

mod common;

use clamp_api::registry::{PluginKind, PluginSpec, Registry};
use clamp_api::Body;
use clamp_jaco2::{jaco2, ArmBody, Pose, Sphere, JACO2_SPHERES};
use nalgebra::{DMatrix, Vector3};
use rand::rngs::StdRng;
use rand::SeedableRng;

/// Spheres of one rigid piece, in order along it, and the segment they must cover
/// (frame, from, to, in the frame).
type Piece = (Vec<Sphere>, usize, Vector3<f64>, Vector3<f64>);

fn pieces() -> Vec<Piece> {
    let arm = jaco2();
    let mut out = Vec::new();
    // Links 1..6: from the link origin to the next joint's origin, where the next link's
    // first sphere sits (on its own origin), so it closes the chain.
    for k in 1..=6 {
        let mut spheres: Vec<Sphere> = JACO2_SPHERES
            .iter()
            .filter(|s| s.frame == k)
            .copied()
            .collect();
        let to = arm.joints()[k].origin.translation.vector;
        let next = JACO2_SPHERES.iter().find(|s| s.frame == k + 1).unwrap();
        assert_eq!(next.centre, [0.0; 3]);
        spheres.push(Sphere::new(k, to.into(), next.radius));
        out.push((spheres, k, Vector3::zeros(), to));
    }
    // The hand body on link 7, then each finger (four spheres each) from its base to its tip.
    let hand: Vec<Sphere> = JACO2_SPHERES
        .iter()
        .filter(|s| s.frame == 7)
        .copied()
        .collect();
    out.push((
        hand[..3].to_vec(),
        7,
        Vector3::zeros(),
        Vector3::new(0.0, 0.0, -0.09),
    ));
    for f in 0..3 {
        let finger = hand[3 + 4 * f..7 + 4 * f].to_vec();
        let (a, b) = (finger[0].local_centre(), finger[3].local_centre());
        out.push((finger, 7, a, b));
    }
    out
}

#[test]
fn the_model_has_35_spheres_with_the_gpmp2_radii() {
    assert_eq!(JACO2_SPHERES.len(), 35);
    let body = ArmBody::jaco2();
    assert_eq!(body.sphere_count(), 35);
    assert_eq!(body.position_dim(), 7);
    for s in &JACO2_SPHERES {
        assert!((1..=7).contains(&s.frame), "no sphere on the fixed base");
    }
    let links = JACO2_SPHERES.iter().take(23);
    assert!(links.clone().all(|s| (0.035..=0.053).contains(&s.radius)));
    let fingers = JACO2_SPHERES.iter().skip(23);
    assert!(fingers.clone().all(|s| (0.013..=0.02).contains(&s.radius)));
    // Every link 1..7 carries spheres.
    for k in 1..=7 {
        assert!(JACO2_SPHERES.iter().any(|s| s.frame == k), "link {k}");
    }
}

#[test]
fn neighbouring_spheres_leave_no_gap_and_cover_each_link_axis() {
    for (spheres, frame, a, b) in pieces() {
        for w in spheres.windows(2) {
            let d = (w[0].local_centre() - w[1].local_centre()).norm();
            let gap = d - w[0].radius - w[1].radius;
            // The issue asks for gaps no larger than a radius; the model has none at all.
            assert!(
                gap <= 0.0,
                "frame {frame}: gap {gap} between {:?} and {:?}",
                w[0],
                w[1]
            );
            assert!(gap <= w[0].radius.min(w[1].radius));
        }
        // Every point of the segment lies inside a sphere; on the links 1..7 at a depth
        // of at least a third of the smallest radius there.
        let rmin = spheres
            .iter()
            .map(|s| s.radius)
            .fold(f64::INFINITY, f64::min);
        let want = if spheres.len() == 4 && rmin < 0.02 {
            0.0
        } else {
            rmin / 3.0
        };
        for i in 0..=200 {
            let p = a + (b - a) * (i as f64 / 200.0);
            let depth = spheres
                .iter()
                .map(|s| s.radius - (p - s.local_centre()).norm())
                .fold(f64::NEG_INFINITY, f64::max);
            assert!(
                depth > want,
                "frame {frame}: point {p:?} depth {depth} < {want}"
            );
        }
    }
}

#[test]
fn centres_follow_forward_kinematics_and_jacobians_match_differences() {
    let body = ArmBody::jaco2();
    let arm = jaco2();
    let n = body.sphere_count();
    let mut rng = StdRng::seed_from_u64(21);
    let mut centres = vec![Vector3::zeros(); n];
    let mut jacs = vec![DMatrix::zeros(3, 7); n];
    let mut frames = vec![Pose::identity(); arm.frame_count()];
    for _ in 0..10 {
        let q = common::random_q(&arm, &mut rng);
        body.centres(&q, &mut centres, Some(&mut jacs));
        arm.fk(&q, &mut frames);
        for (k, s) in body.spheres().iter().enumerate() {
            let want = frames[s.frame] * nalgebra::Point3::from(s.local_centre());
            assert!((centres[k] - want.coords).norm() < 1e-12);
        }
        let h = 1e-6;
        let mut cp = vec![Vector3::zeros(); n];
        let mut cm = vec![Vector3::zeros(); n];
        for c in 0..7 {
            let (mut qp, mut qm) = (q.clone(), q.clone());
            qp[c] += h;
            qm[c] -= h;
            body.centres(&qp, &mut cp, None);
            body.centres(&qm, &mut cm, None);
            for k in 0..n {
                let num = (cp[k] - cm[k]) / (2.0 * h);
                let col = jacs[k].column(c);
                assert!((col - num).amax() < 1e-8, "sphere {k} joint {c}");
            }
        }
    }
}

#[test]
fn a_body_is_validated() {
    let bad = vec![Sphere::new(12, [0.0; 3], 0.1)];
    assert!(ArmBody::new(jaco2(), bad).is_err());
    let bad = vec![Sphere::new(1, [0.0; 3], f64::NAN)];
    assert!(ArmBody::new(jaco2(), bad).is_err());
    assert!(ArmBody::new(jaco2(), JACO2_SPHERES.to_vec()).is_ok());
}

#[test]
fn the_jaco2_body_plugin_is_registered() {
    let reg = Registry::global().unwrap();
    assert!(reg.names(PluginKind::Body).contains(&"jaco2"));
    let body = reg
        .body(
            &PluginSpec::parse_word("jaco2", "--body").unwrap(),
            &clamp_api::BodyContext { position_dim: 7 },
        )
        .unwrap();
    assert_eq!(body.sphere_count(), 35);
    assert_eq!(body.position_dim(), 7);
    assert!(reg.names(PluginKind::Weight).contains(&"body-hinge"));
}

#[test]
fn the_urdf_body_plugin_builds_any_arm_from_its_parameters() {
    let reg = Registry::global().unwrap();
    let ur5 = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/ur5.urdf");
    let ctx = clamp_api::BodyContext { position_dim: 3 };
    let spec =
        PluginSpec::parse_word(&format!("urdf:path={ur5},protrusion=0.03"), "--body").unwrap();
    let body = reg.body(&spec, &ctx).unwrap();
    assert_eq!(body.position_dim(), 6);
    assert!(body.sphere_count() > 6, "{}", body.sphere_count());
    // A finer bound needs more spheres.
    let fine =
        PluginSpec::parse_word(&format!("urdf:path={ur5},protrusion=0.01"), "--body").unwrap();
    assert!(reg.body(&fine, &ctx).unwrap().sphere_count() > body.sphere_count());
    // The path is required, the velocity factor > 0; each error names its field.
    let e = reg
        .body(&PluginSpec::parse_word("urdf", "--body").unwrap(), &ctx)
        .err()
        .unwrap();
    assert!(e.to_string().contains("path"), "{e}");
    let e = reg
        .body(
            &PluginSpec::parse_word(&format!("urdf:path={ur5},velocity_scale=0"), "--body")
                .unwrap(),
            &ctx,
        )
        .err()
        .unwrap();
    assert!(
        e.is_bad_input() && e.to_string().contains("velocity_scale"),
        "{e}"
    );
    // The JACO2 by name takes the same chain parameters.
    let spec = PluginSpec::parse_word("jaco2:velocity_scale=0.5", "--body").unwrap();
    assert_eq!(reg.body(&spec, &ctx).unwrap().sphere_count(), 35);
}
