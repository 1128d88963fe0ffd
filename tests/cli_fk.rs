//! `clamp fk` and `clamp ik` end to end: the upright pose, link columns, velocities, a
//! round trip through IK that keeps the joints continuous, and bad input with exit 2.

use std::f64::consts::PI;
use std::path::Path;
mod common;
use common::{clamp, write};

/// Header and rows of a CSV written by clamp.
fn read_csv(path: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|c| c.trim().parse().unwrap()).collect())
        .collect();
    (header, rows)
}

fn joint_csv(rows: &[(f64, [f64; 7])]) -> String {
    let mut s = String::from("t,q1,q2,q3,q4,q5,q6,q7\n");
    for (t, q) in rows {
        let q: Vec<String> = q.iter().map(|v| v.to_string()).collect();
        s.push_str(&format!("{t},{}\n", q.join(",")));
    }
    s
}

#[test]
fn fk_of_the_upright_pose_and_every_link() {
    let dir = tempfile::tempdir().unwrap();
    let rows: Vec<(f64, [f64; 7])> = (0..4).map(|i| (i as f64 * 0.5, [PI; 7])).collect();
    let input = write(dir.path(), "joints.csv", &joint_csv(&rows));
    let out = dir.path().join("ee.csv").display().to_string();
    let o = clamp(&["fk", "--robot", "jaco2", &input, "-o", &out]);
    assert_eq!(o.status.code(), Some(0), "{o:?}");
    let (header, rows) = read_csv(&out);
    assert_eq!(header, ["t", "x", "y", "z"]);
    assert_eq!(rows.len(), 4);
    for r in &rows {
        assert!(
            r[1].abs() < 1e-9 && (r[2] + 0.013).abs() < 1e-9 && (r[3] - 1.2603).abs() < 1e-9,
            "{r:?}"
        );
    }
    let all = dir.path().join("all.csv").display().to_string();
    let o = clamp(&["fk", &input, "-o", &all, "--frames", "all"]);
    assert_eq!(o.status.code(), Some(0), "{o:?}");
    let (header, rows) = read_csv(&all);
    assert_eq!(header.len(), 1 + 3 * 8);
    assert_eq!(&header[4..7], ["link_1_x", "link_1_y", "link_1_z"]);
    assert_eq!(header[header.len() - 1], "link_7_z");
    let elbow = header.iter().position(|h| h == "link_4_z").unwrap();
    assert!((rows[0][elbow] - 0.6855).abs() < 1e-9);
}

#[test]
fn fk_maps_joint_velocities_to_end_effector_velocities() {
    let dir = tempfile::tempdir().unwrap();
    let mut s = String::from("t,q1,q2,q3,q4,q5,q6,q7,dq1,dq2,dq3,dq4,dq5,dq6,dq7\n");
    for i in 0..4 {
        // Joint 1 turns at 1 rad/s in the upright pose: the hand (0.013 m off the axis)
        // moves at 0.013 m/s, horizontally.
        s.push_str(&format!(
            "{},{},{PI},{PI},{PI},{PI},{PI},{PI},1,0,0,0,0,0,0\n",
            i as f64,
            PI + i as f64
        ));
    }
    let input = write(dir.path(), "jv.csv", &s);
    let out = dir.path().join("ev.csv").display().to_string();
    let o = clamp(&["fk", &input, "-o", &out]);
    assert_eq!(o.status.code(), Some(0), "{o:?}");
    let (header, rows) = read_csv(&out);
    assert_eq!(header, ["t", "x", "y", "z", "dx", "dy", "dz"]);
    for r in rows {
        let speed = (r[4] * r[4] + r[5] * r[5]).sqrt();
        assert!((speed - 0.013).abs() < 1e-9 && r[6].abs() < 1e-12, "{r:?}");
    }
}

#[test]
fn ik_round_trips_a_path_with_continuous_joints() {
    let dir = tempfile::tempdir().unwrap();
    // A joint-space path that winds joint 1 past 2π, within the limits of 2, 4, 6.
    let rows: Vec<(f64, [f64; 7])> = (0..30)
        .map(|i| {
            let s = i as f64 / 29.0;
            (
                s * 3.0,
                [
                    4.0 + 3.5 * s,
                    2.6 + 0.4 * s,
                    0.3 * s,
                    0.8 + 0.5 * s,
                    4.6,
                    4.5 - 0.6 * s,
                    4.9,
                ],
            )
        })
        .collect();
    let joints = write(dir.path(), "joints.csv", &joint_csv(&rows));
    let ee = dir.path().join("ee.csv").display().to_string();
    assert_eq!(clamp(&["fk", &joints, "-o", &ee]).status.code(), Some(0));
    let back = dir.path().join("back.csv").display().to_string();
    let seed: Vec<String> = rows[0].1.iter().map(|v| v.to_string()).collect();
    let o = clamp(&[
        "ik",
        "--robot",
        "jaco2",
        &ee,
        "-o",
        &back,
        "--initial",
        &seed.join(","),
    ]);
    assert_eq!(o.status.code(), Some(0), "{o:?}");
    let (header, q) = read_csv(&back);
    assert_eq!(header, ["t", "q1", "q2", "q3", "q4", "q5", "q6", "q7"]);
    for w in q.windows(2) {
        for k in 1..8 {
            assert!(
                (w[1][k] - w[0][k]).abs() < 0.5,
                "joint {k} jumps: {:?} → {:?}",
                w[0],
                w[1]
            );
        }
    }
    let again = dir.path().join("again.csv").display().to_string();
    assert_eq!(clamp(&["fk", &back, "-o", &again]).status.code(), Some(0));
    let (_, a) = read_csv(&again);
    let (_, e) = read_csv(&ee);
    for (ra, re) in a.iter().zip(&e) {
        for k in 1..4 {
            assert!((ra[k] - re[k]).abs() < 1e-6, "{ra:?} vs {re:?}");
        }
    }
}

#[test]
fn six_joints_are_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    let input = write(
        dir.path(),
        "six.csv",
        "t,q1,q2,q3,q4,q5,q6\n0,1,2,3,1,1,2\n1,1,2,3,1,1,2\n2,1,2,3,1,1,2\n3,1,2,3,1,1,2\n",
    );
    let out = dir.path().join("o.csv").display().to_string();
    let o = clamp(&["fk", &input, "-o", &out]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8(o.stderr).unwrap();
    assert!(
        err.contains(&format!("{input}:1")) && err.contains("q7"),
        "{err}"
    );
    assert!(!Path::new(&out).exists());
}

#[test]
fn an_unreachable_row_names_its_line() {
    let dir = tempfile::tempdir().unwrap();
    let input = write(
        dir.path(),
        "far.csv",
        "t,x,y,z\n0,0.3,0.2,0.5\n1,0.3,0.2,0.51\n2,2.0,0.0,0.5\n3,0.3,0.2,0.5\n",
    );
    let out = dir.path().join("o.csv").display().to_string();
    let o = clamp(&["ik", &input, "-o", &out]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8(o.stderr).unwrap();
    assert!(
        err.contains(&format!("{input}:4:")) && err.contains("out of reach"),
        "{err}"
    );
    // Wrong columns and a bad --initial are named too.
    let bad = write(dir.path(), "bad.csv", "t,x,y\n0,0,0\n1,0,0\n2,0,0\n3,0,0\n");
    let o = clamp(&["ik", &bad, "-o", &out]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("x, y, z"));
    let o = clamp(&["ik", &input, "-o", &out, "--initial", "1,2,3"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--initial"));
    // A NaN angle is named as such, not as a count ("found 7 values, expected 7").
    let o = clamp(&["ik", &input, "-o", &out, "--initial", "0,0,nan,0,0,0,0"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("field `q3`") && err.contains("finite"),
        "{err}"
    );
}
