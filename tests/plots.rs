//! Plots: every figure writes `<stem>.svg` and `<stem>.png` whole, with the expected
//! elements and size, on ordinary, single-demo, 2-D, empty and degenerate data.

use std::path::{Path, PathBuf};

use clamp::api::nalgebra::{DMatrix, DVector, Vector3};
use clamp::api::{Error, GaussMarkovPrior, Obstacle, Scene, Shape, Trajectory, Transition};
use clamp::plot;

/// A trajectory through `points` (each `d` coordinates), 0.1 s apart, velocities zero.
fn traj(points: &[Vec<f64>]) -> Trajectory {
    let d = points[0].len();
    let names = ["x", "y", "z"][..d].iter().map(|s| s.to_string()).collect();
    let states = DMatrix::from_fn(
        2 * d,
        points.len(),
        |r, c| {
            if r < d {
                points[c][r]
            } else {
                0.0
            }
        },
    );
    Trajectory::new(
        names,
        (0..points.len()).map(|i| 0.1 * i as f64).collect(),
        states,
    )
    .unwrap()
}

/// A straight 3-D path from `a` to `b` in `n` steps, bulging by `bulge` in z.
fn line(a: [f64; 3], b: [f64; 3], n: usize, bulge: f64) -> Trajectory {
    let pts: Vec<Vec<f64>> = (0..=n)
        .map(|i| {
            let s = i as f64 / n as f64;
            (0..3)
                .map(|k| {
                    a[k] + s * (b[k] - a[k])
                        + if k == 2 {
                            bulge * (std::f64::consts::PI * s).sin()
                        } else {
                            0.0
                        }
                })
                .collect()
        })
        .collect();
    traj(&pts)
}

/// A constant-velocity prior in 3-D from `start` with velocity `v`, 1 s, `n` steps.
fn prior(start: [f64; 3], v: [f64; 3], n: usize) -> GaussMarkovPrior {
    let dt = 1.0 / n as f64;
    let mut phi = DMatrix::identity(6, 6);
    let mut q = DMatrix::zeros(6, 6);
    for k in 0..3 {
        phi[(k, 3 + k)] = dt;
        q[(k, k)] = 1e-3 * dt.powi(3) / 3.0;
        q[(k, 3 + k)] = 1e-3 * dt.powi(2) / 2.0;
        q[(3 + k, k)] = 1e-3 * dt.powi(2) / 2.0;
        q[(3 + k, 3 + k)] = 1e-3 * dt;
    }
    let tr = Transition {
        phi,
        u: DVector::zeros(6),
        q,
    };
    let mean = DVector::from_iterator(6, start.into_iter().chain(v));
    GaussMarkovPrior::new(
        "test",
        vec!["x".into(), "y".into(), "z".into()],
        (0..=n).map(|i| i as f64 * dt).collect(),
        mean,
        DMatrix::identity(6, 6) * 1e-4,
        vec![tr; n],
    )
    .unwrap()
}

fn obstacle(shape: Shape, position: [f64; 3], rpy: [f64; 3]) -> Obstacle {
    Obstacle::new(None, shape, Vector3::from(position), Vector3::from(rpy)).unwrap()
}

/// One obstacle of every shape, the box rotated.
fn room() -> Scene {
    Scene::new(vec![
        obstacle(
            Shape::Box {
                size: [0.09, 0.05, 0.25],
            },
            [0.28, -0.46, 0.075],
            [0.0, 0.0, 0.5],
        ),
        obstacle(Shape::Sphere { radius: 0.05 }, [0.1, -0.3, 0.1], [0.0; 3]),
        obstacle(
            Shape::Cylinder {
                radius: 0.03,
                length: 0.2,
            },
            [0.4, -0.2, 0.1],
            [0.3, 0.0, 0.0],
        ),
        obstacle(
            Shape::Capsule {
                radius: 0.02,
                length: 0.1,
            },
            [0.0, -0.5, 0.2],
            [0.0, 1.5, 0.0],
        ),
    ])
}

fn demos3() -> Vec<Trajectory> {
    vec![
        line([0.5, 0.0, 0.1], [0.0, -0.69, 0.07], 30, 0.1),
        line([-0.3, -0.1, 0.2], [0.0, -0.69, 0.07], 30, 0.0),
        line([0.2, 0.1, 0.15], [0.0, -0.69, 0.07], 30, 0.05),
    ]
}

/// Count of `needle` in `text`.
fn count(text: &str, needle: &str) -> usize {
    text.matches(needle).count()
}

/// Both files exist and are whole: the SVG text, the PNG's signature and size. Returns
/// the SVG text and leaves no temporary file in the folder.
fn check(stem: &Path) -> String {
    check_sized(stem, (1200, 800))
}

/// [`check`] of a figure of `size` pixels.
fn check_sized(stem: &Path, size: (u32, u32)) -> String {
    let svg = std::fs::read_to_string(stem.with_extension("svg")).expect("the SVG exists");
    assert!(
        svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"),
        "{svg:.200}"
    );
    assert!(
        svg.contains(&format!(r#"width="{}""#, size.0))
            && svg.contains(&format!(r#"height="{}""#, size.1))
    );
    let png = std::fs::read(stem.with_extension("png")).expect("the PNG exists");
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    assert_eq!(&png[12..16], b"IHDR");
    let w = u32::from_be_bytes(png[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(png[20..24].try_into().unwrap());
    assert_eq!((w, h), size);
    let (dir, own) = (
        stem.parent().unwrap(),
        stem.file_name().unwrap().to_string_lossy(),
    );
    for e in std::fs::read_dir(dir).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        let temporary = name.starts_with(&format!(".{own}.")) && name.ends_with(".tmp");
        assert!(!temporary, "temporary file left: {name}");
    }
    svg
}

/// Whether the SVG has a text element reading exactly `text`.
fn has_text(svg: &str, text: &str) -> bool {
    svg.contains(&format!(">\n{text}\n</text>"))
}

/// Lines drawn: plotters writes every path as a `<polyline`.
fn lines(svg: &str) -> usize {
    count(svg, "<polyline") + count(svg, "<path")
}

/// Where a test writes `name`: in `dir`, or in `$CLAMP_PLOT_KEEP` to look at the files.
fn stem(dir: &tempfile::TempDir, name: &str) -> PathBuf {
    match std::env::var_os("CLAMP_PLOT_KEEP") {
        Some(keep) => {
            std::fs::create_dir_all(&keep).unwrap();
            PathBuf::from(keep).join(name)
        }
        None => dir.path().join(name),
    }
}

#[test]
fn demos_with_and_without_weights() {
    let dir = tempfile::tempdir().unwrap();
    let demos = demos3();
    let s = stem(&dir, "demos");
    plot::demos(&s, "Reaching demonstrations", &demos, None, &room()).unwrap();
    let svg = check(&s);
    // Two views, each: the demos and the four obstacle outlines.
    assert!(lines(&svg) >= 2 * (demos.len() + 4), "{}", lines(&svg));
    assert!(count(&svg, "<polygon") >= 8);
    assert!(svg.contains("Reaching demonstrations") && svg.contains("top view"));
    assert!(svg.contains("side view") && svg.contains("z (m)"));

    let w: Vec<Vec<f64>> = demos
        .iter()
        .map(|d| (0..d.len()).map(|i| i as f64 / d.len() as f64).collect())
        .collect();
    let s = stem(&dir, "demos_weighted");
    // One demo has fewer weights than states: its tail is grey, not a panic.
    let mut short = w.clone();
    short[2].truncate(5);
    plot::demos(&s, "weighted", &demos, Some(&short), &room()).unwrap();
    let svg = check(&s);
    assert!(lines(&svg) >= 2 * 3 * 30, "a segment per state");
    assert!(has_text(&svg, "weight"));
}

#[test]
fn demos_single_empty_planar_and_degenerate() {
    let dir = tempfile::tempdir().unwrap();
    let one = [line([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], 10, 0.0)];
    let s = stem(&dir, "one");
    plot::demos(&s, "one demo", &one, None, &Scene::empty()).unwrap();
    assert!(lines(&check(&s)) >= 2);

    // 2-D data: the top view only.
    let flat = [traj(&[vec![0.0, 0.0], vec![0.5, 0.2], vec![1.0, 0.0]])];
    let s = stem(&dir, "flat");
    plot::demos(&s, "2-D", &flat, None, &room()).unwrap();
    let svg = check(&s);
    assert!(svg.contains("top view") && !svg.contains("side view"));

    // Nothing at all, and a demo that never moves.
    let s = stem(&dir, "none");
    plot::demos(&s, "no demos", &[], Some(&[]), &Scene::empty()).unwrap();
    check(&s);
    let still = [traj(&vec![vec![0.3, 0.3, 0.3]; 4])];
    let s = stem(&dir, "still");
    plot::demos(&s, "still", &still, None, &Scene::empty()).unwrap();
    check(&s);
}

#[test]
fn priors_side_by_side_with_tubes() {
    let dir = tempfile::tempdir().unwrap();
    let weighted = prior([0.5, 0.0, 0.1], [-0.5, -0.69, 0.0], 30);
    let unweighted = prior([0.5, 0.0, 0.1], [-0.4, -0.6, 0.1], 30);
    let s = stem(&dir, "priors");
    let demos = demos3();
    plot::priors(
        &s,
        "Priors",
        &[("weighted", &weighted), ("unweighted", &unweighted)],
        &room(),
        &demos,
    )
    .unwrap();
    let svg = check(&s);
    // Four panels: each a tube, the obstacles, the demos and the mean.
    assert!(
        count(&svg, "<polygon") >= 4 * (1 + 4),
        "{}",
        count(&svg, "<polygon")
    );
    assert!(lines(&svg) >= 4 * (demos.len() + 1));
    assert!(svg.contains("weighted — top view") && svg.contains("unweighted — side view"));
    assert!(svg.contains("±1σ"));

    let s = stem(&dir, "prior_alone");
    plot::priors(&s, "one", &[("only", &weighted)], &Scene::empty(), &[]).unwrap();
    check(&s);
    let s = stem(&dir, "no_prior");
    plot::priors(&s, "none", &[], &Scene::empty(), &demos).unwrap();
    check(&s);
    // A prior that stays put.
    let still = prior([0.1, 0.1, 0.1], [0.0; 3], 5);
    let s = stem(&dir, "still_prior");
    plot::priors(&s, "still", &[("still", &still)], &room(), &[]).unwrap();
    check(&s);
}

#[test]
fn reproductions_with_and_without_markers() {
    let dir = tempfile::tempdir().unwrap();
    let a = line([0.5, 0.0, 0.1], [0.0, -0.69, 0.07], 20, 0.0);
    let b = line([0.5, 0.0, 0.1], [0.0, -0.69, 0.07], 20, 0.2);
    let s = stem(&dir, "repro");
    plot::reproductions(
        &s,
        "Reproductions",
        &room(),
        &[("weighted", &a), ("unweighted", &b)],
        Some(([0.5, 0.0, 0.1], [0.0, -0.69, 0.07])),
    )
    .unwrap();
    let svg = check(&s);
    assert!(lines(&svg) >= 2 * 2);
    assert!(svg.contains("weighted") && svg.contains("unweighted"));
    assert!(has_text(&svg, "start") && has_text(&svg, "goal"));
    assert!(count(&svg, "<circle") >= 2, "start markers");

    let s = stem(&dir, "repro_plain");
    plot::reproductions(&s, "one", &Scene::empty(), &[("only", &a)], None).unwrap();
    assert!(count(&check(&s), "<circle") >= 2);
    let s = stem(&dir, "repro_none");
    plot::reproductions(&s, "none", &Scene::empty(), &[], None).unwrap();
    check(&s);
}

/// Every vertex of every `<polyline` of data in the SVG (paths and outlines, 2 px wide or
/// more; not the axes' 1 px ticks), in pixels.
fn polyline_points(svg: &str) -> Vec<(f64, f64)> {
    svg.split("<polyline")
        .skip(1)
        .filter(|e| !e.contains(r#"stroke-width="1""#))
        .filter_map(|e| e.split("points=\"").nth(1)?.split('"').next())
        .flat_map(|pts| {
            pts.split_whitespace().filter_map(|xy| {
                let (x, y) = xy.split_once(',')?;
                Some((x.parse().ok()?, y.parse().ok()?))
            })
        })
        .collect()
}

/// The numbers among the SVG's text elements (the tick labels).
fn numbers(svg: &str) -> Vec<f64> {
    svg.split("</text>")
        .filter_map(|e| e.rsplit('>').next()?.trim().parse().ok())
        .collect()
}

/// A 3-D path from `a` to `b` in `n` steps that dips to `z = depth` halfway (a
/// triangular dive).
fn dive(a: [f64; 3], b: [f64; 3], n: usize, depth: f64) -> Trajectory {
    let pts: Vec<Vec<f64>> = (0..=n)
        .map(|i| {
            let s = i as f64 / n as f64;
            let mut p: Vec<f64> = (0..3).map(|k| a[k] + s * (b[k] - a[k])).collect();
            p[2] += (depth - p[2]) * (1.0 - (2.0 * s - 1.0).abs());
            p
        })
        .collect();
    traj(&pts)
}

#[test]
fn reproductions_mark_closest_points_and_via_points() {
    use clamp::api::certificate::{certify_clearance, ClosestPoint};
    let dir = tempfile::tempdir().unwrap();
    let (start, goal) = ([0.5, 0.0, 0.1], [0.0, -0.69, 0.07]);
    let a = line(start, goal, 20, 0.0);
    let b = line(start, goal, 20, 0.2);
    let scene = room();
    let body = clamp::api::PointBody::new(3, 0.0);
    let certified = certify_clearance(&scene, &body, a.states(), a.times(), 1e-4)
        .unwrap()
        .expect("a room with obstacles");
    let by_hand = ClosestPoint {
        clearance: 0.0123,
        interval: 10,
        fraction: 0.5,
        time: 1.05,
        sphere: 0,
        obstacle: 1,
        obstacle_label: "sphere".into(),
        centre: [0.25, -0.35, 0.2],
    };
    let via = vec![(1.0, vec![0.25, -0.345, 0.085])];
    let marks = [
        plot::Marks {
            closest: Some(certified.closest.clone()),
            via: via.clone(),
        },
        plot::Marks {
            closest: Some(by_hand),
            via,
        },
    ];
    let demos = demos3();
    let s = stem(&dir, "repro_marked");
    plot::reproductions_with(
        &s,
        "Reproductions, marked",
        &scene,
        &[("weighted", &a), ("unweighted", &b)],
        Some((start, goal)),
        &plot::ReproductionOptions {
            marks: &marks,
            demos: &demos,
        },
    )
    .unwrap();
    let svg = check(&s);
    let label = format!("{:.1} mm", certified.closest.clearance * 1e3);
    // Each clearance label once per view; the shared via-point once per view.
    assert_eq!(count(&svg, &format!(">\n{label}\n</text>")), 2, "{label}");
    assert_eq!(count(&svg, ">\n12.3 mm\n</text>"), 2);
    assert_eq!(count(&svg, ">\nt = 1.00 s\n</text>"), 2);
    assert!(has_text(&svg, "closest point (clearance)") && has_text(&svg, "via-point"));
    assert!(has_text(&svg, "demonstrations"));
    // Circles: a ring and a dot per path and view, the start per view, two in the legend.
    assert!(
        count(&svg, "<circle") >= 2 * 2 * 2 + 2 + 2,
        "{}",
        count(&svg, "<circle")
    );

    // 2-D data with a 2-D via-point: the top view only, the marks in it.
    let flat = traj(&[vec![0.0, 0.0], vec![0.5, 0.2], vec![1.0, 0.0]]);
    let marks = [plot::Marks {
        closest: None,
        via: vec![(0.1, vec![0.5, 0.2])],
    }];
    let s = stem(&dir, "repro_marked_flat");
    plot::reproductions_with(
        &s,
        "2-D",
        &Scene::empty(),
        &[("only", &flat)],
        None,
        &plot::ReproductionOptions {
            marks: &marks,
            ..Default::default()
        },
    )
    .unwrap();
    let svg = check(&s);
    assert!(!svg.contains("side view") && count(&svg, ">\nt = 0.10 s\n</text>") == 1);
}

#[test]
fn a_reproduction_that_dives_is_clipped_to_the_axes() {
    let dir = tempfile::tempdir().unwrap();
    let (start, goal) = ([0.5, 0.0, 0.1], [0.0, -0.69, 0.07]);
    let good = line(start, goal, 20, 0.05);
    let bad = dive(start, goal, 20, -1.93);
    let s = stem(&dir, "repro_dive");
    plot::reproductions(
        &s,
        "A reproduction diving to z = -1.93 m",
        &room(),
        &[("good", &good), ("diving", &bad)],
        Some((start, goal)),
    )
    .unwrap();
    let svg = check(&s);
    // The room is not squashed: the side view's ticks stop well above the dive.
    let low = numbers(&svg).into_iter().fold(f64::INFINITY, f64::min);
    assert!(low > -1.0, "a tick at {low}: the dive sets the bounds");
    // Nothing drawn below the panels' x axes (margin 10 px, tick labels 44 px) or beside
    // the figure, though the dive goes far below.
    let pts = polyline_points(&svg);
    assert!(pts.len() > 40);
    for (x, y) in pts {
        assert!((0.0..=1200.0).contains(&x) && (0.0..=800.0 - 54.0 + 1.0).contains(&y));
    }
    assert!(has_text(&svg, "diving runs off the panel, to z = -1.93 m"));
    assert!(!svg.contains("good runs off"));
    // The diving path still shows: two pieces in the side view, one whole in the top view.
    assert!(count(&svg, "<polyline") >= 2 + 3 + 2);
}

#[test]
fn joints_against_their_limits() {
    let dir = tempfile::tempdir().unwrap();
    let home = clamp::jaco2::JACO2_HOME;
    let n = 40;
    let dt = 0.1;
    let names: Vec<String> = (1..=7).map(|k| format!("q{k}")).collect();
    // Joint 4 sweeps past its lower limit (0.52); joint 6 stays put.
    let q = |i: usize, k: usize| {
        let s = i as f64 * dt;
        match k {
            0 => home[0] + 0.3 * s,
            3 => 1.2 - 0.2 * s,
            5 => home[5],
            _ => home[k] + 0.1 * (s + k as f64).sin(),
        }
    };
    let states = DMatrix::from_fn(14, n + 1, |r, i| {
        if r < 7 {
            q(i, r)
        } else if i < n {
            (q(i + 1, r - 7) - q(i, r - 7)) / dt
        } else {
            (q(i, r - 7) - q(i - 1, r - 7)) / dt
        }
    });
    let path = Trajectory::new(names, (0..=n).map(|i| i as f64 * dt).collect(), states).unwrap();
    let limits = plot::JointLimits::of(&clamp::jaco2::jaco2());
    assert_eq!(limits.lower.len(), 7);
    assert!(limits.lower[0].is_infinite() && limits.lower[1].is_finite());
    let s = stem(&dir, "joints");
    plot::joints(&s, "JACO2 joints", &path, &limits).unwrap();
    let svg = check_sized(&s, (1200, 2 * 28 + 44 + 120 * 7));
    for k in 1..=7 {
        assert!(has_text(&svg, &format!("q{k}")) && has_text(&svg, &format!("dq{k}")));
    }
    assert!(svg.contains("dashed: limits") && has_text(&svg, "time (s)"));
    // Joint 2's limits and joint 6's are far from the still or slow data: named, not drawn.
    assert!(svg.contains("↑ limit 5.46") && svg.contains("↓ limit 0.82"));
    assert!(
        !svg.contains("limit 0.52"),
        "joint 4 crosses its lower limit: drawn"
    );
    let pts = polyline_points(&svg);
    assert!(pts
        .iter()
        .all(|&(x, y)| (0.0..=1200.0).contains(&x) && (0.0..=940.0).contains(&y)));

    // One joint, one state, no limits at all.
    let one = Trajectory::new(
        vec!["q1".into()],
        vec![0.0],
        DMatrix::from_element(2, 1, 0.5),
    )
    .unwrap();
    let s = stem(&dir, "joints_one");
    plot::joints(&s, "one", &one, &plot::JointLimits::default()).unwrap();
    check(&s);
}

#[test]
fn incremental_small_multiples() {
    let dir = tempfile::tempdir().unwrap();
    let priors: Vec<GaussMarkovPrior> = (0..5)
        .map(|k| prior([0.0, 0.0, 0.1], [0.3, -0.4, 0.1 - 0.05 * k as f64], 20))
        .collect();
    let (crate_room, clean) = (room(), Scene::empty());
    let s = stem(&dir, "incremental");
    plot::incremental(&s, "Placing, weighted", &priors, &[&crate_room, &clean]).unwrap();
    let svg = check(&s);
    assert!(count(&svg, "<polygon") >= priors.len(), "a tube per update");
    for k in 1..=5 {
        assert!(svg.contains(&format!("after demo {k}")));
    }
    assert!(svg.contains("horizontal distance from the start"));

    let s = stem(&dir, "incremental_one");
    plot::incremental(&s, "one", &priors[..1], &[]).unwrap();
    check(&s);
    let s = stem(&dir, "incremental_none");
    plot::incremental(&s, "none", &[], &[]).unwrap();
    check(&s);
}

#[test]
fn weights_over_time() {
    let dir = tempfile::tempdir().unwrap();
    let times: Vec<f64> = (0..50).map(|i| 0.1 * i as f64).collect();
    let w: Vec<Vec<f64>> = (0..3)
        .map(|k| {
            times
                .iter()
                .map(|t| (1.0 - (-(t - k as f64).powi(2)).exp()).clamp(0.0, 1.0))
                .collect()
        })
        .collect();
    let s = stem(&dir, "weights");
    plot::weights(&s, "Weights", &times, &w).unwrap();
    let svg = check(&s);
    assert!(lines(&svg) >= 3);
    assert!(svg.contains("demo 3") && svg.contains("time (s)"));

    // Many demos: the legend ends in an ellipsis; one time; none at all.
    let many = vec![vec![1.0; 50]; 60];
    let s = stem(&dir, "weights_many");
    plot::weights(&s, "many", &times, &many).unwrap();
    assert!(check(&s).contains('…'));
    let s = stem(&dir, "weights_one");
    plot::weights(&s, "one", &[2.0], &[vec![0.5, 0.7]]).unwrap();
    check(&s);
    let s = stem(&dir, "weights_none");
    plot::weights(&s, "none", &[], &[]).unwrap();
    check(&s);
}

#[test]
fn arm_at_a_few_states() {
    let dir = tempfile::tempdir().unwrap();
    let home = clamp::jaco2::JACO2_HOME;
    let path: Vec<[f64; 7]> = (0..9)
        .map(|i| {
            let mut q = home;
            q[0] += 0.1 * i as f64;
            q[1] -= 0.05 * i as f64;
            q
        })
        .collect();
    let s = stem(&dir, "arm");
    plot::arm(&s, "JACO2", &room(), &path, 3).unwrap();
    let svg = check(&s);
    // States 1, 4, 7 and the last, in two views, over the hand path.
    assert!(lines(&svg) >= 2 * (4 + 1));
    assert!(svg.contains("arm at state 1") && svg.contains("arm at state 9 (last)"));

    // With the closest point and a via-point of the hand.
    let marks = plot::Marks {
        closest: Some(clamp::api::certificate::ClosestPoint {
            clearance: -0.0042,
            interval: 3,
            fraction: 0.25,
            time: 0.325,
            sphere: 12,
            obstacle: 0,
            obstacle_label: "box".into(),
            centre: [0.1, -0.3, 0.3],
        }),
        via: vec![(0.5, vec![0.0, -0.4, 0.4])],
    };
    let s = stem(&dir, "arm_marked");
    plot::arm_with(&s, "JACO2, marked", &room(), &path, 3, &marks).unwrap();
    let svg = check(&s);
    assert_eq!(count(&svg, ">\n-4.2 mm\n</text>"), 2);
    assert_eq!(count(&svg, ">\nt = 0.50 s\n</text>"), 2);

    let s = stem(&dir, "arm_one");
    plot::arm(&s, "one", &Scene::empty(), &path[..1], 0).unwrap();
    check(&s);
    let s = stem(&dir, "arm_none");
    plot::arm(&s, "none", &Scene::empty(), &[], 5).unwrap();
    check(&s);
}

#[test]
fn a_folder_that_does_not_exist_is_a_write_error_and_leaves_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let s = dir.path().join("missing").join("demos");
    let e = plot::demos(&s, "x", &demos3(), None, &Scene::empty()).unwrap_err();
    assert!(matches!(e, Error::Io { .. }), "{e}");
    assert!(!dir.path().join("missing").exists());
}

/// Every plot on the example experiments, to look at:
/// `CLAMP_PLOT_GALLERY=DIR cargo test --release --test plots -- --ignored gallery`.
#[test]
#[ignore = "slow in debug builds; writes a gallery for inspection"]
fn gallery() {
    use clamp::experiment::{run, Data, Experiment};
    let out = PathBuf::from(
        std::env::var("CLAMP_PLOT_GALLERY").unwrap_or_else(|_| "target/plot-gallery".into()),
    );
    std::fs::create_dir_all(&out).unwrap();
    let registry = clamp::registry().unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for name in ["reaching", "placing", "jaco2_reaching"] {
        let file = root.join("examples").join(format!("{name}.toml"));
        let exp = Experiment::read(&file, registry).unwrap();
        let data = Data::load(&exp.data).unwrap();
        let runs = tempfile::tempdir().unwrap();
        let outcome = run(&exp, runs.path(), None, registry).unwrap();
        let first = &outcome.variants[0];
        let room = data.demos[0].scene().cloned().unwrap_or_default();
        let stem = |s: &str| out.join(format!("{name}_{s}"));
        plot::demos(&stem("demos"), name, &first.trajectories, None, &room).unwrap();
        plot::demos(
            &stem("demos_weighted"),
            &format!("{name}, coloured by weight"),
            &first.trajectories,
            Some(&first.weights),
            &room,
        )
        .unwrap();
        let priors: Vec<(&str, &GaussMarkovPrior)> = outcome
            .variants
            .iter()
            .map(|v| (v.name.as_str(), v.priors.last().unwrap()))
            .collect();
        plot::priors(&stem("priors"), name, &priors, &room, &first.trajectories).unwrap();
        plot::weights(
            &stem("weights"),
            name,
            first.trajectories[0].times(),
            &first.weights,
        )
        .unwrap();
        for (c, case) in exp.cases.iter().enumerate() {
            let scene = data
                .scene(case.scene.as_deref(), &exp.base, &exp.origin, "case")
                .unwrap();
            let paths: Vec<(&str, &Trajectory)> = outcome
                .variants
                .iter()
                .map(|v| {
                    let oc = &v.cases[c];
                    (
                        v.name.as_str(),
                        oc.end_effector.as_ref().unwrap_or(&oc.trajectory),
                    )
                })
                .collect();
            let oc = &first.cases[c];
            let sg = (oc.start.len() >= 3 && oc.goal.len() >= 3).then(|| {
                (
                    [oc.start[0], oc.start[1], oc.start[2]],
                    [oc.goal[0], oc.goal[1], oc.goal[2]],
                )
            });
            // Each path's certified closest point (as a point body) and the case's vias.
            let arm = clamp::jaco2::ArmBody::jaco2();
            let marks: Vec<plot::Marks> = outcome
                .variants
                .iter()
                .map(|v| {
                    let t = &v.cases[c].trajectory;
                    let point = clamp::api::PointBody::new(t.position_dim(), 0.0);
                    let body: &dyn clamp::api::Body = if v.cases[c].end_effector.is_some() {
                        &arm
                    } else {
                        &point
                    };
                    let closest = clamp::api::certificate::certify_clearance(
                        &scene,
                        body,
                        t.states(),
                        t.times(),
                        1e-4,
                    )
                    .unwrap()
                    .map(|c| c.closest);
                    plot::Marks {
                        closest,
                        via: case.via.clone(),
                    }
                })
                .collect();
            let options = plot::ReproductionOptions {
                marks: &marks,
                demos: &first.trajectories,
            };
            plot::reproductions_with(&stem(&case.name), &case.name, &scene, &paths, sg, &options)
                .unwrap();
            // Whole-arm cases: the arm and its joints.
            for (v, m) in outcome.variants.iter().zip(&marks) {
                let t = &v.cases[c].trajectory;
                if v.cases[c].end_effector.is_none() {
                    continue;
                }
                let q: Vec<[f64; 7]> = (0..t.len())
                    .map(|i| t.position(i).try_into().unwrap())
                    .collect();
                let what = format!("{}_{}", v.name, case.name);
                plot::arm_with(&stem(&format!("arm_{what}")), &what, &scene, &q, 8, m).unwrap();
                let limits = plot::JointLimits::of(&clamp::jaco2::jaco2());
                plot::joints(&stem(&format!("joints_{what}")), &what, t, &limits).unwrap();
            }
        }
        for v in &outcome.variants {
            if v.priors.len() > 1 {
                let scenes: Vec<&Scene> = data
                    .demos
                    .iter()
                    .map(|d| d.scene().map_or(&*room, |s| &**s))
                    .collect();
                plot::incremental(
                    &stem(&format!("incremental_{}", v.name)),
                    &format!("{name}, {}", v.name),
                    &v.priors,
                    &scenes,
                )
                .unwrap();
            }
        }
    }
    let path: Vec<[f64; 7]> = (0..40)
        .map(|i| {
            let mut q = clamp::jaco2::JACO2_HOME;
            q[0] += 0.03 * i as f64;
            q[1] -= 0.01 * i as f64;
            q[3] += 0.02 * i as f64;
            q
        })
        .collect();
    plot::arm(
        &out.join("arm"),
        "JACO2 along a joint path",
        &room(),
        &path,
        8,
    )
    .unwrap();
}
