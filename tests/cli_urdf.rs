//! Any serial arm from its URDF in `clamp fk` and `clamp ik` (issue 17): a chain's ends
//! by default and by `--base`/`--tip`, an IK round trip on an arm that is not the JACO2,
//! and bad URDFs — a cycle, two roots, a joint naming a missing link, a link with two
//! parents, a zero axis, a NaN origin, a mimic joint, a branching tree without `--tip` —
//! each a clear error with exit code 2 that names the file and writes nothing.

mod common;
use common::{clamp, write};

/// A three-joint arm (revolute, prismatic, continuous) with a fixed tool link.
const ARM: &str = r#"<robot name="arm">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="tool"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="2"/></joint>
  <joint name="j2" type="prismatic"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.1 0 0" rpy="0 1.5707963267948966 0"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="0.4" velocity="0.5"/></joint>
  <joint name="j3" type="continuous"><parent link="l2"/><child link="l3"/>
    <origin xyz="0 0 0.2"/><axis xyz="0 1 0"/></joint>
  <joint name="flange" type="fixed"><parent link="l3"/><child link="tool"/>
    <origin xyz="0 0 0.1"/></joint>
</robot>"#;

fn joints_csv(dof: usize, rows: &[Vec<f64>]) -> String {
    let names: Vec<String> = (1..=dof).map(|k| format!("q{k}")).collect();
    let mut s = format!("t,{}\n", names.join(","));
    for (i, q) in rows.iter().enumerate() {
        let q: Vec<String> = q.iter().map(|v| v.to_string()).collect();
        s += &format!("{},{}\n", i as f64 * 0.1, q.join(","));
    }
    s
}

fn rows(path: &str) -> Vec<Vec<f64>> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| l.split(',').map(|c| c.trim().parse().unwrap()).collect())
        .collect()
}

/// `clamp` with `args`: its exit code and stderr.
fn run(args: &[&str]) -> (Option<i32>, String) {
    let o = clamp(args);
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn fk_and_ik_of_a_urdf_arm_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = write(dir.path(), "arm.urdf", ARM);
    let q: Vec<Vec<f64>> = (0..5)
        .map(|i| {
            vec![
                0.2 + 0.1 * i as f64,
                0.1 + 0.02 * i as f64,
                -0.3 + 0.2 * i as f64,
            ]
        })
        .collect();
    let input = write(dir.path(), "q.csv", &joints_csv(3, &q));
    let ee = dir.path().join("ee.csv").display().to_string();
    let (code, err) = run(&["fk", "--robot", &urdf, &input, "-o", &ee]);
    assert_eq!(code, Some(0), "{err}");
    let tips = rows(&ee);
    // The tip by hand at q = 0: base z 0.3; j2 frame turned about y by 90°, so its z
    // (the slide) and the 0.2 + 0.1 m of l3 and the tool point along the base x.
    let (c1, s1) = (q[0][0].cos(), q[0][0].sin());
    let reach = 0.1 + q[0][1] + 0.2 + 0.1 * q[0][2].cos();
    let expected = [c1 * reach, s1 * reach, 0.3 - 0.1 * q[0][2].sin()];
    for k in 0..3 {
        assert!(
            (tips[0][k + 1] - expected[k]).abs() < 1e-12,
            "{:?} vs {expected:?}",
            tips[0]
        );
    }
    // A shorter chain by --tip: two joints, the tip at l2's origin.
    let short = dir.path().join("short.csv").display().to_string();
    let q2: Vec<Vec<f64>> = q.iter().map(|r| r[..2].to_vec()).collect();
    let input2 = write(dir.path(), "q2.csv", &joints_csv(2, &q2));
    let (code, err) = run(&["fk", "--robot", &urdf, "--tip", "l2", &input2, "-o", &short]);
    assert_eq!(code, Some(0), "{err}");
    let r = rows(&short);
    assert!((r[0][1] - c1 * (0.1 + q[0][1])).abs() < 1e-12, "{r:?}");
    // IK of the tip path, seeded at the middle of the ranges, reproduces the tip path.
    let back = dir.path().join("back.csv").display().to_string();
    let (code, err) = run(&["ik", "--robot", &urdf, &ee, "-o", &back]);
    assert_eq!(code, Some(0), "{err}");
    let again = dir.path().join("again.csv").display().to_string();
    let (code, err) = run(&["fk", "--robot", &urdf, &back, "-o", &again]);
    assert_eq!(code, Some(0), "{err}");
    for (a, b) in rows(&again).iter().zip(&tips) {
        for k in 1..4 {
            assert!((a[k] - b[k]).abs() < 1e-6, "{a:?} vs {b:?}");
        }
    }
}

/// `text` as a URDF is refused by `clamp fk` with exit 2, naming the file and `expect`.
fn refused(text: &str, extra: &[&str], expect: &str) {
    let dir = tempfile::tempdir().unwrap();
    let urdf = write(dir.path(), "bad.urdf", text);
    let input = write(dir.path(), "q.csv", &joints_csv(3, &[vec![0.0; 3]]));
    let out = dir.path().join("out.csv");
    let mut args = vec!["fk", "--robot", &urdf, &input, "-o", out.to_str().unwrap()];
    args.extend_from_slice(extra);
    let (code, err) = run(&args);
    assert_eq!(code, Some(2), "{expect}: {err}");
    assert!(err.contains("bad.urdf"), "names the file: {err}");
    assert!(err.contains(expect), "expected `{expect}` in: {err}");
    assert!(!out.exists(), "{expect}: wrote output");
}

#[test]
fn bad_urdfs_are_refused_naming_the_file_and_the_fault() {
    let cycle = ARM.replace(
        "</robot>",
        r#"<link name="x"/><link name="y"/>
  <joint name="xy" type="fixed"><parent link="x"/><child link="y"/></joint>
  <joint name="yx" type="fixed"><parent link="y"/><child link="x"/></joint></robot>"#,
    );
    refused(&cycle, &[], "form a cycle");
    let two_roots = ARM.replace("</robot>", r#"<link name="stray"/></robot>"#);
    refused(&two_roots, &[], "2 links have no parent joint");
    let missing = ARM.replace(r#"<parent link="l2"/>"#, r#"<parent link="ghost"/>"#);
    refused(
        &missing,
        &[],
        "names parent link `ghost`, which the URDF does not define",
    );
    let two_parents = ARM.replace(
        "</robot>",
        r#"<joint name="again" type="fixed"><parent link="base"/><child link="l2"/></joint></robot>"#,
    );
    refused(&two_parents, &[], "link `l2` has two parent joints");
    let zero_axis = ARM.replace(r#"<axis xyz="0 1 0"/>"#, r#"<axis xyz="0 0 0"/>"#);
    refused(&zero_axis, &[], "is not a direction");
    let nan = ARM.replace(r#"<origin xyz="0 0 0.2"/>"#, r#"<origin xyz="nan 0 0.2"/>"#);
    refused(&nan, &[], "joint `j3`.origin");
    let mimic = ARM.replace(
        r#"<axis xyz="0 1 0"/>"#,
        r#"<axis xyz="0 1 0"/><mimic joint="j1" multiplier="1"/>"#,
    );
    refused(&mimic, &[], "mimic joints on the chain are not supported");
    let branching = ARM.replace(
        "</robot>",
        r#"<link name="finger"/><joint name="f" type="fixed"><parent link="l3"/><child link="finger"/></joint></robot>"#,
    );
    refused(&branching, &[], "name the chain's tip link");
    refused(ARM, &["--tip", "nowhere"], "no link `nowhere`");
    refused(
        ARM,
        &["--base", "l2", "--tip", "l1"],
        "is not below link `l2`",
    );
    refused("<robot name=\"r\"><link", &[], "not a valid URDF");
}

#[test]
fn an_unknown_robot_word_says_what_is_accepted() {
    let dir = tempfile::tempdir().unwrap();
    let input = write(dir.path(), "q.csv", &joints_csv(3, &[vec![0.0; 3]]));
    let out = dir.path().join("out.csv").display().to_string();
    let (code, err) = run(&["fk", "--robot", "panda", &input, "-o", &out]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("`jaco2` or the path of a URDF file"), "{err}");
}

#[test]
fn every_link_of_a_urdf_chain_and_ik_within_its_limits() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = write(dir.path(), "arm.urdf", ARM);
    let q = vec![vec![0.2, 0.1, -0.3]; 4];
    let input = write(dir.path(), "q.csv", &joints_csv(3, &q));
    let all = dir.path().join("all.csv").display().to_string();
    let (code, err) = run(&[
        "fk", "--robot", &urdf, &input, "-o", &all, "--frames", "all",
    ]);
    assert_eq!(code, Some(0), "{err}");
    let text = std::fs::read_to_string(&all).unwrap();
    let header = text.lines().find(|l| !l.starts_with('#')).unwrap();
    assert_eq!(
        header,
        "t,x,y,z,l1_x,l1_y,l1_z,l2_x,l2_y,l2_z,l3_x,l3_y,l3_z"
    );
    // l2's origin: j2's origin 0.1 m along x plus the slide q2, turned by q1, at z 0.3.
    let r = &rows(&all)[0];
    let (c1, s1) = (0.2f64.cos(), 0.2f64.sin());
    let expected = [0.2 * c1, 0.2 * s1, 0.3];
    for k in 0..3 {
        assert!((r[7 + k] - expected[k]).abs() < 1e-12, "{r:?}");
    }
    // 2 m away needs the slide beyond its 0.4 m limit: refused, nothing written.
    let far = write(
        dir.path(),
        "far.csv",
        "t,x,y,z\n0,2,0,0.3\n0.1,2,0,0.3\n0.2,2,0,0.3\n0.3,2,0,0.3\n",
    );
    let out = dir.path().join("qf.csv");
    let (code, err) = run(&["ik", "--robot", &urdf, &far, "-o", out.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("not reachable within the joint limits"),
        "{err}"
    );
    assert!(!out.exists());
}

/// `examples/ur5.urdf`: the UR5 written from its DH table, with collision cylinders.
fn ur5() -> String {
    concat!(env!("CARGO_MANIFEST_DIR"), "/examples/ur5.urdf").to_string()
}

#[test]
fn spheres_are_written_per_link_and_read_back() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s.toml");
    let o = clamp(&["spheres", "--robot", &ur5(), "-o", out.to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{o:?}");
    for link in ["base_link", "link1", "link2", "link6"] {
        assert!(
            stdout.contains(&format!("{link}: 1 collision elements")),
            "{stdout}"
        );
    }
    let spheres = clamp::jaco2::collision::read_spheres(&out).unwrap();
    assert!(
        spheres.len() > 7 && spheres.len() < 200,
        "{}",
        spheres.len()
    );
    // Too fine a protrusion for the budget of spheres is refused, naming the link.
    let o = clamp(&[
        "spheres",
        "--robot",
        &ur5(),
        "--protrusion",
        "0.00001",
        "-o",
        dir.path().join("fine.toml").to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("collision[0]") && err.contains("spheres"),
        "{err}"
    );
}

#[test]
fn a_ur5_from_its_urdf_reproduces_the_reaching_skill_whole_arm() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let syn = d.join("syn");
    let o = clamp(&["synth", "reaching", "-o", syn.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{o:?}");
    let demos: Vec<String> = (1..=8)
        .map(|k| syn.join(format!("demo_0{k}.csv")).display().to_string())
        .collect();
    let prior = d.join("prior.json").display().to_string();
    let room = syn.join("room.toml").display().to_string();
    let mut learn = vec!["learn"];
    learn.extend(demos.iter().map(String::as_str));
    learn.extend(["--scene", &room, "-o", &prior]);
    let o = clamp(&learn);
    assert_eq!(o.status.code(), Some(0), "{o:?}");
    let report = d.join("r.json");
    let o = clamp(&[
        "reproduce",
        "--robot",
        &ur5(),
        "--prior",
        &prior,
        "--scene",
        &room,
        "--start=-0.3,-0.05,0.17",
        "--goal=0,-0.69,0.07",
        "-o",
        d.join("ur5.csv").to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{err}");
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    assert_eq!(r["valid"], true, "{r}");
    assert!(r["clearance"]["lower_bound"].as_f64().unwrap() > 0.0, "{r}");
    // Six joints, and the end effector at the goal.
    let ee = rows(d.join("ur5_ee.csv").to_str().unwrap());
    let last = ee.last().unwrap();
    let miss =
        ((last[1] - 0.0).powi(2) + (last[2] + 0.69).powi(2) + (last[3] - 0.07).powi(2)).sqrt();
    assert!(miss < 1e-3, "{last:?}");
    let joints = std::fs::read_to_string(d.join("ur5.csv")).unwrap();
    assert!(
        joints
            .lines()
            .any(|l| l.starts_with("t,q1,q2,q3,q4,q5,q6,")),
        "{joints:.200}"
    );
    assert_eq!(r["body"]["kind"], "robot");
    assert_eq!(r["body"]["joints"], 6);

    // The same arm chosen as a body plugin reproduces the same joints.
    let by_body = d.join("body.csv");
    let o = clamp(&[
        "reproduce",
        &format!("--body=urdf:path={}", ur5()),
        "--prior",
        &prior,
        "--scene",
        &room,
        "--start=-0.3,-0.05,0.17",
        "--goal=0,-0.69,0.07",
        "-o",
        by_body.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{o:?}");
    assert_eq!(std::fs::read_to_string(&by_body).unwrap(), joints);
    assert!(d.join("body_ee.csv").is_file());

    // The point writes a report of the same shape: the same keys, the arm's null.
    let point = d.join("point.json");
    let o = clamp(&[
        "reproduce",
        "--prior",
        &prior,
        "--scene",
        &room,
        "--start=-0.3,-0.05,0.17",
        "--goal=0,-0.69,0.07",
        "-o",
        d.join("point.csv").to_str().unwrap(),
        "--report",
        point.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{o:?}");
    let p: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&point).unwrap()).unwrap();
    let keys = |v: &serde_json::Value| {
        let mut k: Vec<String> = v.as_object().unwrap().keys().cloned().collect();
        k.sort();
        k
    };
    assert_eq!(keys(&p), keys(&r));
    assert_eq!(keys(&p["body"]), keys(&r["body"]));
    assert_eq!(keys(&p["outputs"]), keys(&r["outputs"]));
    assert_eq!(p["body"]["kind"], "task");
    assert!(
        p["robot"].is_null() && p["outputs"]["end_effector"].is_null(),
        "{p}"
    );
}

/// The `points` of every `<polygon>` of an SVG.
fn polygons(svg: &str) -> Vec<Vec<(f64, f64)>> {
    svg.split("<polygon")
        .skip(1)
        .map(|p| {
            let points = p
                .split("points=\"")
                .nth(1)
                .unwrap()
                .split('"')
                .next()
                .unwrap();
            points
                .split_whitespace()
                .map(|xy| {
                    let (x, y) = xy.split_once(',').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect()
        })
        .collect()
}

#[test]
fn spheres_are_plotted_over_the_links_in_three_views() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for (robot, count) in [("jaco2".to_string(), 35), (ur5(), 84)] {
        let svg = d.join("s.svg");
        let o = clamp(&[
            "spheres",
            "--robot",
            &robot,
            "-o",
            d.join("s.toml").to_str().unwrap(),
            "--plot",
            svg.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(0), "{o:?}");
        let text = std::fs::read_to_string(&svg).unwrap();
        assert!(text.starts_with("<svg") && text.trim_end().ends_with("</svg>"));
        // One filled circle per sphere in each of the three views, each inside one
        // half of the figure (its panel), none beyond the page.
        let circles = polygons(&text);
        assert_eq!(circles.len(), 3 * count, "{robot}");
        for c in &circles {
            let (lo, hi) = c.iter().fold((f64::MAX, f64::MIN), |(lo, hi), p| {
                (lo.min(p.0), hi.max(p.0))
            });
            assert!(lo >= 0.0 && hi <= 1200.0, "{robot}: {lo}..{hi}");
            assert!(
                hi <= 600.0 || lo >= 600.0,
                "{robot}: a circle across panels"
            );
            assert!(c.iter().all(|p| (0.0..=1100.0).contains(&p.1)), "{robot}");
        }
    }
    // A PNG at a configuration of our choosing.
    let png = d.join("s.png");
    let o = clamp(&[
        "spheres",
        "--robot",
        &ur5(),
        "-o",
        d.join("u.toml").to_str().unwrap(),
        "--plot",
        png.to_str().unwrap(),
        "--config=0.3,-1.2,1.5,-0.4,1.2,0",
    ]);
    assert_eq!(o.status.code(), Some(0), "{o:?}");
    let image = image::open(&png).unwrap();
    assert_eq!((image.width(), image.height()), (1200, 1100));
    // Bad flags: refused with exit 2, nothing written.
    let bad: [&[&str]; 4] = [
        &["--plot", "s.jpg"],
        &["--plot", "b.svg", "--config", "1,2"],
        &["--plot", "b.svg", "--config", "1,2,x,4,5,6,7"],
        &["--config", "1,2,3,4,5,6,7"],
    ];
    for extra in bad {
        let out = d.join("bad.toml");
        let extra: Vec<String> = extra
            .iter()
            .map(|a| match a.ends_with(".svg") || a.ends_with(".jpg") {
                true => d.join(a).display().to_string(),
                false => a.to_string(),
            })
            .collect();
        let mut args = vec!["spheres", "--robot", "jaco2", "-o", out.to_str().unwrap()];
        args.extend(extra.iter().map(String::as_str));
        let o = clamp(&args);
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {o:?}");
        assert!(!out.exists() && !d.join("b.svg").exists(), "{extra:?}");
    }
}
