//! Collision spheres fitted to URDF geometry (issue 17): every vertex of each test mesh
//! — a box, a prism and an irregular point cloud, as binary STL, ASCII STL and OBJ, with
//! a collision origin and a scale — and every sampled surface point of each primitive
//! lies inside a sphere; no sphere reaches farther beyond the geometry than the bound
//! (checked by sampling each sphere's surface against the geometry's exact distance);
//! meshes are found through `package://` search paths, and a missing one names the URI
//! and where it looked.

use clamp_jaco2::collision::{
    fit_spheres, on_frames, read_spheres, spheres_toml, FitOptions, LinkSphere, PackagePath,
};
use clamp_jaco2::{Pose, Robot, Sphere};
use nalgebra::{Point3, Rotation3, Translation3, Vector3};
use parry3d_f64::math::Vector;
use parry3d_f64::query::PointQuery;
use parry3d_f64::shape::ConvexPolyhedron;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

/// Triangles (vertex triples) as a binary STL.
fn binary_stl(tris: &[[Vector3<f64>; 3]]) -> Vec<u8> {
    let mut b = vec![0u8; 80];
    b.extend_from_slice(&(tris.len() as u32).to_le_bytes());
    for t in tris {
        b.extend_from_slice(&[0u8; 12]);
        for v in t {
            for x in v.iter() {
                b.extend_from_slice(&(*x as f32).to_le_bytes());
            }
        }
        b.extend_from_slice(&[0u8; 2]);
    }
    b
}

fn ascii_stl(tris: &[[Vector3<f64>; 3]]) -> String {
    let mut s = String::from("solid test\n");
    for t in tris {
        s += "facet normal 0 0 0\nouter loop\n";
        for v in t {
            s += &format!("vertex {} {} {}\n", v.x as f32, v.y as f32, v.z as f32);
        }
        s += "endloop\nendfacet\n";
    }
    s + "endsolid test\n"
}

fn obj(tris: &[[Vector3<f64>; 3]]) -> String {
    let mut s = String::new();
    for t in tris {
        for v in t {
            s += &format!("v {} {} {}\n", v.x as f32, v.y as f32, v.z as f32);
        }
    }
    s
}

/// A box's 12 triangles, a hexagonal prism's, and 60 random points on a lumpy ellipsoid
/// (grouped in threes: only the vertices matter).
fn meshes() -> Vec<(&'static str, Vec<[Vector3<f64>; 3]>)> {
    let corner = |i: usize| {
        Vector3::new(
            if i & 1 == 0 { -0.05 } else { 0.05 },
            if i & 2 == 0 { -0.03 } else { 0.03 },
            if i & 4 == 0 { 0.0 } else { 0.2 },
        )
    };
    let quads = [
        [0, 1, 3, 2],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 3, 7, 6],
        [0, 2, 6, 4],
        [1, 3, 7, 5],
    ];
    let boxy = quads
        .iter()
        .flat_map(|q| {
            [
                [corner(q[0]), corner(q[1]), corner(q[2])],
                [corner(q[0]), corner(q[2]), corner(q[3])],
            ]
        })
        .collect();
    let ring = |k: usize, z: f64| {
        let a = k as f64 * std::f64::consts::PI / 3.0;
        Vector3::new(0.04 * a.cos(), 0.04 * a.sin(), z)
    };
    let prism = (0..6)
        .flat_map(|k| {
            [
                [ring(k, 0.0), ring(k + 1, 0.0), ring(k, 0.3)],
                [ring(k + 1, 0.0), ring(k + 1, 0.3), ring(k, 0.3)],
            ]
        })
        .collect();
    let mut rng = StdRng::seed_from_u64(9);
    let mut lumpy = Vec::new();
    for _ in 0..20 {
        let mut t = [Vector3::zeros(); 3];
        for v in &mut t {
            let d: Vector3<f64> = Vector3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            )
            .normalize();
            let bump = 1.0 + 0.3 * (3.0 * d.x).sin();
            *v = Vector3::new(0.08 * d.x, 0.05 * d.y, 0.12 * d.z) * bump;
        }
        lumpy.push(t);
    }
    vec![("box", boxy), ("prism", prism), ("lumpy", lumpy)]
}

/// A one-joint arm whose moving link carries `collision` (XML), its tool a fixed link.
fn arm(collision: &str) -> String {
    format!(
        r#"<robot name="t">
  <link name="base"/>
  <link name="l1">{collision}</link>
  <link name="tool"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="1"/></joint>
  <joint name="f" type="fixed"><parent link="l1"/><child link="tool"/>
    <origin xyz="0 0 0.4"/></joint>
</robot>"#
    )
}

const ORIGIN: &str = r#"<origin xyz="0.01 -0.02 0.05" rpy="0.3 -0.2 0.5"/>"#;

fn place() -> Pose {
    Pose::from_parts(
        Translation3::new(0.01, -0.02, 0.05),
        Rotation3::from_euler_angles(0.3, -0.2, 0.5),
    )
}

/// Fibonacci points on the unit sphere.
fn directions(n: usize) -> Vec<Vector3<f64>> {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..n)
        .map(|i| {
            let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
            let r = (1.0 - z * z).sqrt();
            let a = golden * i as f64;
            Vector3::new(r * a.cos(), r * a.sin(), z)
        })
        .collect()
}

/// Every point of `points` (in the link frame) lies in a sphere, and no sphere's surface
/// reaches farther than `bound` from the geometry (`distance`, in the link frame).
fn check(
    spheres: &[Sphere],
    points: &[Vector3<f64>],
    distance: &dyn Fn(&Vector3<f64>) -> f64,
    bound: f64,
) {
    assert!(!spheres.is_empty());
    for p in points {
        let inside = spheres
            .iter()
            .any(|s| (Vector3::from(s.centre) - p).norm() <= s.radius + 1e-9);
        assert!(inside, "{p:?} is in no sphere");
    }
    let dirs = directions(400);
    for s in spheres {
        for d in &dirs {
            let q = Vector3::from(s.centre) + s.radius * d;
            let out = distance(&q);
            assert!(out <= bound + 1e-9, "sphere {s:?} reaches {out} beyond");
        }
    }
}

fn fit(urdf: &str, protrusion: f64) -> Vec<Sphere> {
    let robot = Robot::load_urdf(urdf, None, None).unwrap();
    let options = FitOptions {
        protrusion,
        ..FitOptions::default()
    };
    let fitted = fit_spheres(urdf, &robot, &options).unwrap();
    let l1 = fitted.links.iter().find(|l| l.link == "l1").unwrap();
    assert_eq!(l1.spheres, fitted.spheres.len());
    assert!(l1.protrusion <= protrusion);
    let spheres = on_frames(&robot, &fitted.spheres, "test").unwrap();
    assert!(spheres.iter().all(|s| s.frame == 1));
    spheres
}

#[test]
fn every_vertex_of_every_mesh_format_is_covered_within_the_protrusion() {
    let dir = tempfile::tempdir().unwrap();
    for (name, tris) in meshes() {
        let scale = [1.5, 0.8, 1.0];
        for (ext, bytes) in [
            ("stl", binary_stl(&tris)),
            ("ascii.stl", ascii_stl(&tris).into_bytes()),
            ("obj", obj(&tris).into_bytes()),
        ] {
            // The vertices as the file holds them (f32; text as printed), scaled and
            // placed on the link.
            let stored = |x: f64| -> f64 {
                if ext == "stl" {
                    x as f32 as f64
                } else {
                    format!("{}", x as f32).parse().unwrap()
                }
            };
            let vertices: Vec<Vector3<f64>> = tris
                .iter()
                .flatten()
                .map(|v| {
                    let f = v.map(stored);
                    let s = Vector3::new(f.x * scale[0], f.y * scale[1], f.z * scale[2]);
                    place().transform_point(&Point3::from(s)).coords
                })
                .collect();
            let hull = ConvexPolyhedron::from_convex_hull(
                &vertices
                    .iter()
                    .map(|v| Vector::new(v.x, v.y, v.z))
                    .collect::<Vec<_>>(),
            )
            .unwrap();
            let distance =
                |q: &Vector3<f64>| hull.distance_to_local_point(Vector::new(q.x, q.y, q.z), true);
            let file = dir.path().join(format!("{name}.{ext}"));
            std::fs::write(&file, bytes).unwrap();
            let collision = format!(
                r#"<collision>{ORIGIN}<geometry><mesh filename="{}" scale="1.5 0.8 1"/></geometry></collision>"#,
                file.display()
            );
            for bound in [0.02, 0.01] {
                let spheres = fit(&arm(&collision), bound);
                check(&spheres, &vertices, &distance, bound);
            }
        }
    }
}

#[test]
fn primitives_are_covered_at_every_surface_point() {
    let mut rng = StdRng::seed_from_u64(4);
    let local = |q: &Vector3<f64>| place().inverse_transform_point(&Point3::from(*q)).coords;
    let on_link = |p: Vector3<f64>| place().transform_point(&Point3::from(p)).coords;
    type Case = (
        &'static str,
        Box<dyn Fn(&Vector3<f64>) -> f64>,
        Box<dyn Fn(&mut StdRng) -> Vector3<f64>>,
    );
    let cases: Vec<Case> = vec![
        (
            r#"<box size="0.1 0.06 0.25"/>"#,
            Box::new(|p: &Vector3<f64>| {
                let h = Vector3::new(0.05, 0.03, 0.125);
                let q = p.abs() - h;
                q.map(|v| v.max(0.0)).norm()
            }),
            Box::new(|r: &mut StdRng| {
                let h = [0.05, 0.03, 0.125];
                let mut p = Vector3::new(
                    r.random_range(-h[0]..h[0]),
                    r.random_range(-h[1]..h[1]),
                    r.random_range(-h[2]..h[2]),
                );
                let k = r.random_range(0..3);
                p[k] = if r.random_bool(0.5) { h[k] } else { -h[k] };
                p
            }),
        ),
        (
            r#"<cylinder radius="0.04" length="0.3"/>"#,
            Box::new(|p: &Vector3<f64>| {
                let radial = (p.x.hypot(p.y) - 0.04).max(0.0);
                let axial = (p.z.abs() - 0.15).max(0.0);
                radial.hypot(axial)
            }),
            Box::new(|r: &mut StdRng| {
                let a: f64 = r.random_range(0.0..std::f64::consts::TAU);
                if r.random_bool(0.7) {
                    Vector3::new(0.04 * a.cos(), 0.04 * a.sin(), r.random_range(-0.15..0.15))
                } else {
                    let rho = 0.04 * r.random_range(0.0f64..1.0).sqrt();
                    let z = if r.random_bool(0.5) { 0.15 } else { -0.15 };
                    Vector3::new(rho * a.cos(), rho * a.sin(), z)
                }
            }),
        ),
        (
            r#"<capsule radius="0.03" length="0.2"/>"#,
            Box::new(|p: &Vector3<f64>| {
                let on_axis = Vector3::new(0.0, 0.0, p.z.clamp(-0.1, 0.1));
                ((p - on_axis).norm() - 0.03).max(0.0)
            }),
            Box::new(|r: &mut StdRng| {
                let d = Vector3::new(
                    r.random_range(-1.0..1.0),
                    r.random_range(-1.0..1.0),
                    r.random_range(-1.0..1.0),
                )
                .normalize()
                    * 0.03;
                let z: f64 = r.random_range(-0.13..0.13);
                if z.abs() <= 0.1 {
                    let radial = Vector3::new(d.x, d.y, 0.0).normalize() * 0.03;
                    radial + Vector3::new(0.0, 0.0, z)
                } else {
                    d + Vector3::new(0.0, 0.0, 0.1 * z.signum())
                        - Vector3::new(0.0, 0.0, if d.z * z < 0.0 { 2.0 * d.z } else { 0.0 })
                }
            }),
        ),
        (
            r#"<sphere radius="0.07"/>"#,
            Box::new(|p: &Vector3<f64>| (p.norm() - 0.07).max(0.0)),
            Box::new(|r: &mut StdRng| {
                Vector3::new(
                    r.random_range(-1.0..1.0),
                    r.random_range(-1.0..1.0),
                    r.random_range(-1.0..1.0),
                )
                .normalize()
                    * 0.07
            }),
        ),
    ];
    for (geometry, distance, sample) in cases {
        let collision = format!("<collision>{ORIGIN}<geometry>{geometry}</geometry></collision>");
        let spheres = fit(&arm(&collision), 0.02);
        let points: Vec<Vector3<f64>> = (0..3000).map(|_| on_link(sample(&mut rng))).collect();
        check(&spheres, &points, &|q| distance(&local(q)), 0.02);
    }
}

#[test]
fn meshes_are_found_through_package_paths_or_named_when_missing() {
    let dir = tempfile::tempdir().unwrap();
    // The usual layout: pkg/urdf/arm.urdf beside pkg/meshes/link.stl.
    let pkg = dir.path().join("my_robot");
    std::fs::create_dir_all(pkg.join("urdf")).unwrap();
    std::fs::create_dir_all(pkg.join("meshes")).unwrap();
    let (_, tris) = &meshes()[0];
    std::fs::write(pkg.join("meshes/link.stl"), binary_stl(tris)).unwrap();
    let collision = r#"<collision><geometry><mesh filename="package://my_robot/meshes/link.stl"/></geometry></collision>"#;
    let urdf = pkg.join("urdf/arm.urdf");
    std::fs::write(&urdf, arm(collision)).unwrap();
    let source = urdf.to_str().unwrap();
    let robot = Robot::load_urdf(source, None, None).unwrap();
    let fitted = fit_spheres(source, &robot, &FitOptions::default()).unwrap();
    assert!(fitted.spheres.len() > 1);
    // Elsewhere, through a search folder (a flag's, or ROS_PACKAGE_PATH's).
    let other = tempfile::tempdir().unwrap();
    let found = PackagePath::new(
        &[],
        Some(&format!("/nowhere:{}", dir.path().display())),
        other.path(),
    )
    .resolve("package://my_robot/meshes/link.stl", "u", "f")
    .unwrap();
    assert_eq!(found, pkg.join("meshes/link.stl"));
    let found = PackagePath::new(&[dir.path().to_path_buf()], None, other.path())
        .resolve("package://my_robot/meshes/link.stl", "u", "f")
        .unwrap();
    assert_eq!(found, pkg.join("meshes/link.stl"));
    // A missing mesh names the URDF, the link, the URI and the places looked.
    let gone = arm(&collision.replace("link.stl", "gone.stl"));
    std::fs::write(&urdf, gone).unwrap();
    let e = fit_spheres(source, &robot, &FitOptions::default()).unwrap_err();
    let msg = e.to_string();
    assert!(e.is_bad_input(), "{msg}");
    for part in [
        "arm.urdf",
        "link `l1`.collision[0]",
        "package://my_robot/meshes/gone.stl",
        "my_robot/meshes/gone.stl",
    ] {
        assert!(msg.contains(part), "`{part}` in {msg}");
    }
    // COLLADA is refused with what to do instead.
    std::fs::write(pkg.join("meshes/link.dae"), "<COLLADA/>").unwrap();
    std::fs::write(&urdf, arm(&collision.replace("link.stl", "link.dae"))).unwrap();
    let e = fit_spheres(source, &robot, &FitOptions::default()).unwrap_err();
    assert!(e.to_string().contains("convert COLLADA"), "{e}");
    // A truncated binary STL that is not text either.
    let mut bytes = binary_stl(tris);
    bytes.truncate(100);
    bytes[90] = 0xff;
    std::fs::write(pkg.join("meshes/link.stl"), bytes).unwrap();
    std::fs::write(&urdf, arm(collision)).unwrap();
    let e = fit_spheres(source, &robot, &FitOptions::default()).unwrap_err();
    assert!(
        e.is_bad_input() && e.to_string().contains("link.stl"),
        "{e}"
    );
}

#[test]
fn a_spheres_file_round_trips_and_places_spheres_on_their_links() {
    let urdf = arm(r#"<collision><geometry><sphere radius="0.05"/></geometry></collision>"#);
    let robot = Robot::load_urdf(&urdf, None, None).unwrap();
    let spheres = vec![
        LinkSphere {
            link: "l1".into(),
            centre: [0.1, -0.2, 0.3],
            radius: 0.05,
        },
        LinkSphere {
            link: "tool".into(),
            centre: [0.0, 0.01, 0.02],
            radius: 0.04,
        },
    ];
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("spheres.toml");
    std::fs::write(&file, spheres_toml(&spheres)).unwrap();
    assert_eq!(read_spheres(&file).unwrap(), spheres);
    // The tool rides on frame 1, 0.4 m up its z.
    let placed = on_frames(&robot, &spheres, "s").unwrap();
    assert_eq!(placed[0], Sphere::new(1, [0.1, -0.2, 0.3], 0.05));
    assert_eq!(placed[1].frame, 1);
    assert!((Vector3::from(placed[1].centre) - Vector3::new(0.0, 0.01, 0.42)).norm() < 1e-15);
    let off = [LinkSphere {
        link: "elsewhere".into(),
        centre: [0.0; 3],
        radius: 0.1,
    }];
    let e = on_frames(&robot, &off, "s.toml").unwrap_err();
    assert!(e.to_string().contains("sphere[0].link"), "{e}");
    for (text, field) in [
        ("format = \"clamp-spheres\"\n[[sphere]]\nlink = \"l1\"\ncentre = [0, 0]\nradius = 0.1\n", "sphere[0].centre"),
        ("format = \"clamp-spheres\"\n[[sphere]]\nlink = \"l1\"\ncentre = [0, 0, 0]\nradius = -1\n", "sphere[0].radius"),
        ("format = \"clamp-spheres\"\n[[sphere]]\ncentre = [0, 0, 0]\nradius = 1\n", "sphere[0].link"),
        ("[[sphere]]\nlink = \"l1\"\n", "format"),
    ] {
        std::fs::write(&file, text).unwrap();
        let e = read_spheres(&file).unwrap_err();
        assert!(e.is_bad_input() && e.to_string().contains(field), "{field}: {e}");
    }
}
