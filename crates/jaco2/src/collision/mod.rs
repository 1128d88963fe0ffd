//! Collision spheres from a URDF's collision geometry: every `<collision>` of every link
//! of a chain — box, cylinder, capsule, sphere, or a mesh (STL, OBJ; see [`mesh`]) found
//! through the [`PackagePath`] — as a convex solid (a mesh: the convex hull of its
//! vertices, scaled), covered by spheres ([`fit::cover`]) that reach at most a given
//! protrusion beyond it, placed on the frame of [`Robot::fk`] that carries the link.
//!
//! A non-convex mesh is covered through its hull: the spheres hold every vertex and every
//! point of the mesh, and may fill its concavities. Links off the chain (fingers that
//! branch from the hand) are not covered.

pub mod fit;
pub mod mesh;
pub mod package;

use std::path::{Path, PathBuf};

use clamp_api::{Error, InputKind, Location, Result};
use nalgebra::{Rotation3, Translation3, Vector3};
use parry3d_f64::math::Vector;
use parry3d_f64::shape::{Ball, Capsule, ConvexPolyhedron, Cuboid, Cylinder, Shape};

pub use fit::{cover, Ball3};
pub use package::PackagePath;

use crate::robot::{Pose, Robot};
use crate::spheres::Sphere;
use crate::urdf::{parse, pose_of, read_source};

/// The most spheres one collision element may get.
pub const MAX_SPHERES: usize = 2000;

/// How spheres are fitted.
#[derive(Debug, Clone, PartialEq)]
pub struct FitOptions {
    /// How far a sphere may reach beyond the geometry it covers (m, > 0).
    pub protrusion: f64,
    /// Folders searched first for `package://` meshes (`--package-path`).
    pub package_dirs: Vec<PathBuf>,
}

impl Default for FitOptions {
    /// A protrusion of 2 cm, no extra package folders.
    fn default() -> Self {
        FitOptions {
            protrusion: 0.02,
            package_dirs: Vec::new(),
        }
    }
}

/// What the fit made of one link.
#[derive(Debug, Clone, PartialEq)]
pub struct FittedLink {
    /// The link's name.
    pub link: String,
    /// Its collision elements.
    pub elements: usize,
    /// Spheres covering them.
    pub spheres: usize,
    /// The largest protrusion bound of its spheres (m).
    pub protrusion: f64,
}

/// Spheres fitted to a chain, and what each link got.
#[derive(Debug, Clone, PartialEq)]
pub struct Fitted {
    /// The spheres, on the frames of [`Robot::fk`].
    pub spheres: Vec<Sphere>,
    /// Per link of the chain, base first.
    pub links: Vec<FittedLink>,
}

/// One collision element as a convex solid, and the pose of the solid's frame in the
/// element's (URDF cylinders are along `z`, the solid's along `y`).
fn solid(
    geometry: &urdf_rs::Geometry,
    packages: &PackagePath,
    origin: &str,
    field: &str,
) -> Result<(Box<dyn Shape>, Pose)> {
    let bad = |msg: String| {
        Error::input(
            origin,
            Location::Field(field.to_string()),
            InputKind::InvalidValue,
            msg,
        )
    };
    let size = |v: f64, what: &str| {
        if v.is_finite() && v >= 0.0 {
            Ok(v)
        } else {
            Err(bad(format!("{what} {v}: expected a finite size ≥ 0 (m)")))
        }
    };
    let upright = Pose::from_parts(
        Translation3::identity(),
        Rotation3::from_euler_angles(std::f64::consts::FRAC_PI_2, 0.0, 0.0),
    );
    Ok(match geometry {
        urdf_rs::Geometry::Sphere { radius } => (
            Box::new(Ball::new(size(*radius, "radius")?)),
            Pose::identity(),
        ),
        urdf_rs::Geometry::Box { size: s } => {
            let [x, y, z] = s.0;
            let h = Vector::new(
                size(x, "size")? / 2.0,
                size(y, "size")? / 2.0,
                size(z, "size")? / 2.0,
            );
            (Box::new(Cuboid::new(h)), Pose::identity())
        }
        urdf_rs::Geometry::Cylinder { radius, length } => {
            let (r, l) = (size(*radius, "radius")?, size(*length, "length")?);
            (Box::new(Cylinder::new(l / 2.0, r)), upright)
        }
        urdf_rs::Geometry::Capsule { radius, length } => {
            let (r, l) = (size(*radius, "radius")?, size(*length, "length")?);
            (Box::new(Capsule::new_z(l / 2.0, r)), Pose::identity())
        }
        urdf_rs::Geometry::Mesh { filename, scale } => {
            let path = packages.resolve(filename, origin, field)?;
            let [sx, sy, sz] = scale.map(|s| s.0).unwrap_or([1.0; 3]);
            if ![sx, sy, sz].iter().all(|v| v.is_finite()) {
                return Err(bad(format!("scale [{sx}, {sy}, {sz}] is not finite")));
            }
            let points: Vec<Vector> = mesh::read_vertices(&path)?
                .iter()
                .map(|v| Vector::new(v.x * sx, v.y * sy, v.z * sz))
                .collect();
            match ConvexPolyhedron::from_convex_hull(&points) {
                Some(hull) => (Box::new(hull), Pose::identity()),
                None => flat_box(&points),
            }
        }
    })
}

/// A flat mesh (its hull has no volume): the box of its vertices.
fn flat_box(points: &[Vector]) -> (Box<dyn Shape>, Pose) {
    let (mut lo, mut hi) = (points[0], points[0]);
    for p in points {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    let c = (lo + hi) * 0.5;
    let pose = Pose::from_parts(Translation3::new(c.x, c.y, c.z), Rotation3::identity());
    (Box::new(Cuboid::new((hi - lo) * 0.5)), pose)
}

/// Fit spheres to the collision geometry of `robot`'s chain in the URDF `source` (text,
/// or the path of the file `robot` was loaded from). A missing mesh, a mesh that cannot
/// be read and a negative or non-finite size are bad input naming the URDF and the link.
pub fn fit_spheres(source: &str, robot: &Robot, options: &FitOptions) -> Result<Fitted> {
    if !(options.protrusion.is_finite() && options.protrusion > 0.0) {
        return Err(Error::input(
            "--protrusion",
            Location::Whole,
            InputKind::InvalidValue,
            format!("found {}, expected a distance > 0 (m)", options.protrusion),
        ));
    }
    let (text, origin, dir) = read_source(source)?;
    let urdf = parse(&text, &origin)?;
    let here = dir.unwrap_or_else(|| Path::new(".").to_path_buf());
    let packages = PackagePath::from_env(&options.package_dirs, &here);
    let mut fitted = Fitted {
        spheres: Vec::new(),
        links: Vec::new(),
    };
    for link in robot.links() {
        let Some(l) = urdf.links.iter().find(|l| l.name == link.name) else {
            continue;
        };
        let mut summary = FittedLink {
            link: link.name.clone(),
            elements: l.collision.len(),
            spheres: 0,
            protrusion: 0.0,
        };
        for (k, c) in l.collision.iter().enumerate() {
            let field = format!("link `{}`.collision[{k}]", link.name);
            let (shape, inner) = solid(&c.geometry, &packages, &origin, &field)?;
            let place = link.pose * pose_of(&c.origin) * inner;
            let balls =
                cover(shape.as_ref(), options.protrusion, MAX_SPHERES).ok_or_else(|| {
                    Error::input(
                        &origin,
                        Location::Field(field.clone()),
                        InputKind::InvalidSize,
                        format!(
                            "covering it within {} m needs more than {MAX_SPHERES} spheres; \
                         allow a larger protrusion",
                            options.protrusion
                        ),
                    )
                })?;
            for b in balls {
                let centre: Vector3<f64> = place.transform_point(&b.centre.into()).coords;
                fitted
                    .spheres
                    .push(Sphere::new(link.frame, centre.into(), b.radius));
                summary.spheres += 1;
                summary.protrusion = summary.protrusion.max(b.protrusion);
            }
        }
        fitted.links.push(summary);
    }
    Ok(fitted)
}
