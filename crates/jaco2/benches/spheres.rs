//! Sphere fitting of a 7-link arm whose every link is a 10⁴-vertex mesh (target ≤ 1 s):
//! a chain of revolute joints, each link's collision a binary STL of points on a lumpy
//! ellipsoid (a fresh random cloud per link), fitted at the default 2 cm protrusion.

use std::hint::black_box;
use std::io::Write;

use clamp_jaco2::collision::{fit_spheres, FitOptions};
use clamp_jaco2::Robot;
use criterion::{criterion_group, criterion_main, Criterion};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

/// A binary STL of `triangles` triangles of points on a lumpy ellipsoid of semi-axes
/// `(a, a, c)` along `z` from 0 to `2c`.
fn lumpy_stl(rng: &mut StdRng, triangles: usize, a: f64, c: f64) -> Vec<u8> {
    let mut b = vec![0u8; 80];
    b.extend_from_slice(&(triangles as u32).to_le_bytes());
    for _ in 0..triangles {
        b.extend_from_slice(&[0u8; 12]);
        for _ in 0..3 {
            let (x, y, z): (f64, f64, f64) = (
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            );
            let n = (x * x + y * y + z * z).sqrt().max(1e-9);
            let bump = 1.0 + 0.15 * (5.0 * x / n).sin() * (3.0 * y / n).cos();
            for v in [a * x / n * bump, a * y / n * bump, c + c * z / n * bump] {
                b.extend_from_slice(&(v as f32).to_le_bytes());
            }
        }
        b.extend_from_slice(&[0u8; 2]);
    }
    b
}

fn spheres(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    let mut rng = StdRng::seed_from_u64(1);
    let mut urdf = String::from("<robot name=\"seven\">\n<link name=\"base\"/>\n");
    for k in 1..=7 {
        let length = 0.3 - 0.025 * k as f64;
        let file = dir.path().join(format!("link{k}.stl"));
        let bytes = lumpy_stl(&mut rng, 3334, 0.06 - 0.004 * k as f64, length / 2.0);
        std::fs::File::create(&file)
            .and_then(|mut f| f.write_all(&bytes))
            .unwrap();
        let parent = if k == 1 {
            "base".to_string()
        } else {
            format!("link{}", k - 1)
        };
        let rise = if k == 1 {
            0.1
        } else {
            0.3 - 0.025 * (k - 1) as f64
        };
        urdf += &format!(
            "<link name=\"link{k}\"><collision><geometry><mesh filename=\"{}\"/></geometry></collision></link>\n\
             <joint name=\"j{k}\" type=\"revolute\"><parent link=\"{parent}\"/><child link=\"link{k}\"/>\
             <origin xyz=\"0 0 {rise}\" rpy=\"{} 0 0\"/><axis xyz=\"0 0 1\"/>\
             <limit lower=\"-3\" upper=\"3\" velocity=\"1\"/></joint>\n",
            file.display(),
            if k % 2 == 0 {
                std::f64::consts::FRAC_PI_2
            } else {
                0.0
            }
        );
    }
    urdf += "</robot>\n";
    let path = dir.path().join("seven.urdf");
    std::fs::write(&path, &urdf).unwrap();
    let source = path.to_str().unwrap();
    let robot = Robot::load_urdf(source, None, None).unwrap();
    let options = FitOptions::default();
    let fitted = fit_spheres(source, &robot, &options).unwrap();
    eprintln!(
        "fit_spheres_7_links_10k_vertices: {} spheres ({})",
        fitted.spheres.len(),
        fitted
            .links
            .iter()
            .map(|l| format!("{} {}", l.link, l.spheres))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let mut group = c.benchmark_group("spheres");
    group.sample_size(10);
    group.bench_function("fit_spheres_7_links_10k_vertices", |b| {
        b.iter(|| black_box(fit_spheres(source, &robot, &options).unwrap()))
    });
    group.finish();
}

criterion_group!(benches, spheres);
criterion_main!(benches);
