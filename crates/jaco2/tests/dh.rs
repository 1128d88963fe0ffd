//! URDF chains written from published Denavit–Hartenberg tables, against an independent
//! implementation of those tables: forward kinematics and the geometric Jacobian to
//! 1e-12, for the UR5 (six revolute joints, standard DH) and a synthetic chain with a
//! prismatic joint and angle offsets. The chain's ends are left to their defaults (the
//! URDF's root and its only leaf).

mod common;

use clamp_jaco2::Robot;
use nalgebra::{DMatrix, Matrix4, Vector3};
use rand::rngs::StdRng;
use rand::SeedableRng;

/// One row of a standard DH table: `T = Rz(θ) Tz(d) Tx(a) Rx(α)`, with the joint adding
/// its position to `θ` (revolute) or to `d` (prismatic).
#[derive(Clone, Copy)]
struct Dh {
    prismatic: bool,
    theta: f64,
    d: f64,
    a: f64,
    alpha: f64,
}

/// The UR5's DH table (Universal Robots' published parameters).
const UR5: [Dh; 6] = [
    revolute(0.089159, 0.0, std::f64::consts::FRAC_PI_2),
    revolute(0.0, -0.425, 0.0),
    revolute(0.0, -0.39225, 0.0),
    revolute(0.10915, 0.0, std::f64::consts::FRAC_PI_2),
    revolute(0.09465, 0.0, -std::f64::consts::FRAC_PI_2),
    revolute(0.0823, 0.0, 0.0),
];

const fn revolute(d: f64, a: f64, alpha: f64) -> Dh {
    Dh {
        prismatic: false,
        theta: 0.0,
        d,
        a,
        alpha,
    }
}

/// A chain of another convention: offsets in θ, a prismatic joint, skewed twists.
const SYNTHETIC: [Dh; 4] = [
    Dh {
        prismatic: false,
        theta: 0.3,
        d: 0.2,
        a: 0.05,
        alpha: -0.7,
    },
    Dh {
        prismatic: true,
        theta: -1.1,
        d: 0.15,
        a: 0.3,
        alpha: 1.2,
    },
    Dh {
        prismatic: false,
        theta: 0.0,
        d: -0.1,
        a: 0.25,
        alpha: 0.0,
    },
    Dh {
        prismatic: false,
        theta: 2.0,
        d: 0.07,
        a: 0.0,
        alpha: 0.4,
    },
];

/// `Rz(θ) Tz(d) Tx(a) Rx(α)` as a homogeneous matrix.
fn dh_matrix(theta: f64, d: f64, a: f64, alpha: f64) -> Matrix4<f64> {
    let (ct, st) = (theta.cos(), theta.sin());
    let (ca, sa) = (alpha.cos(), alpha.sin());
    Matrix4::new(
        ct,
        -st * ca,
        st * sa,
        a * ct,
        st,
        ct * ca,
        -ct * sa,
        a * st,
        0.0,
        sa,
        ca,
        d,
        0.0,
        0.0,
        0.0,
        1.0,
    )
}

/// The DH frames `F_0 = I, F_i = F_{i-1} T_i(q_i)`.
fn dh_frames(table: &[Dh], q: &[f64]) -> Vec<Matrix4<f64>> {
    let mut frames = vec![Matrix4::identity()];
    for (row, &qi) in table.iter().zip(q) {
        let (theta, d) = if row.prismatic {
            (row.theta, row.d + qi)
        } else {
            (row.theta + qi, row.d)
        };
        let last = *frames.last().unwrap();
        frames.push(last * dh_matrix(theta, d, row.a, row.alpha));
    }
    frames
}

/// The geometric Jacobian of the last DH frame's origin: joint `i` moves about (along)
/// the `z` axis of frame `i − 1`.
fn dh_jacobian(table: &[Dh], q: &[f64]) -> DMatrix<f64> {
    let frames = dh_frames(table, q);
    let tip = frames.last().unwrap().fixed_view::<3, 1>(0, 3).into_owned();
    let mut j = DMatrix::zeros(6, table.len());
    for (i, row) in table.iter().enumerate() {
        let z: Vector3<f64> = frames[i].fixed_view::<3, 1>(0, 2).into_owned();
        let o: Vector3<f64> = frames[i].fixed_view::<3, 1>(0, 3).into_owned();
        let (lin, ang) = if row.prismatic {
            (z, Vector3::zeros())
        } else {
            (z.cross(&(tip - o)), z)
        };
        j.fixed_view_mut::<3, 1>(0, i).copy_from(&lin);
        j.fixed_view_mut::<3, 1>(3, i).copy_from(&ang);
    }
    j
}

/// A URDF of the DH table: joint `i` turns (slides) about `z` at the end of row `i − 1`'s
/// fixed part `Rz(θ) Tz(d) Tx(a) Rx(α)` (an origin `xyz = (a cos θ, a sin θ, d)`,
/// `rpy = (α, 0, θ)`), and a fixed joint carries the last row's part to the tip link.
fn urdf_of(name: &str, table: &[Dh]) -> String {
    let origin = |row: Option<&Dh>| match row {
        None => "<origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>".to_string(),
        Some(r) => format!(
            "<origin xyz=\"{} {} {}\" rpy=\"{} 0 {}\"/>",
            r.a * r.theta.cos(),
            r.a * r.theta.sin(),
            r.d,
            r.alpha,
            r.theta
        ),
    };
    let mut s = format!("<robot name=\"{name}\">\n<link name=\"base\"/>\n");
    for (i, row) in table.iter().enumerate() {
        let kind = if row.prismatic {
            "prismatic"
        } else {
            "revolute"
        };
        let parent = if i == 0 {
            "base".to_string()
        } else {
            format!("link{i}")
        };
        s += &format!(
            "<link name=\"link{}\"/>\n<joint name=\"j{}\" type=\"{kind}\"><parent link=\"{parent}\"/>\
             <child link=\"link{}\"/>{}<axis xyz=\"0 0 1\"/>\
             <limit lower=\"-6.3\" upper=\"6.3\" velocity=\"3\"/></joint>\n",
            i + 1,
            i + 1,
            i + 1,
            origin(i.checked_sub(1).map(|k| &table[k]))
        );
    }
    s += &format!(
        "<link name=\"tool\"/>\n<joint name=\"flange\" type=\"fixed\"><parent link=\"link{}\"/>\
         <child link=\"tool\"/>{}</joint>\n</robot>\n",
        table.len(),
        origin(table.last())
    );
    s
}

fn check_against_dh(name: &str, table: &[Dh]) {
    let robot = Robot::load_urdf(&urdf_of(name, table), None, None).unwrap();
    assert_eq!(robot.dof(), table.len());
    let mut rng = StdRng::seed_from_u64(11);
    let mut frames = vec![Default::default(); robot.frame_count()];
    for _ in 0..20 {
        let q = common::random_q(&robot, &mut rng);
        let pose = robot.tip_pose(&q, &mut frames).to_homogeneous();
        let dh = *dh_frames(table, &q).last().unwrap();
        assert!((pose - dh).amax() < 1e-12, "{name} at {q:?}:\n{pose}\n{dh}");
        let mut j = DMatrix::zeros(6, robot.dof());
        robot.tip_jacobian(&frames, &mut j);
        let expected = dh_jacobian(table, &q);
        assert!(
            (&j - &expected).amax() < 1e-12,
            "{name} at {q:?}:\n{j}\n{expected}"
        );
    }
}

#[test]
fn a_ur5_written_from_its_dh_table_matches_the_table() {
    check_against_dh("ur5", &UR5);
}

#[test]
fn a_chain_with_a_prismatic_joint_and_offsets_matches_its_table() {
    check_against_dh("synthetic", &SYNTHETIC);
}
