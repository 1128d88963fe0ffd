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

pub use fit::{cover_capsule, cover_polytope, Ball3, Polytope};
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

/// A collision sphere on a named link, its centre in the link's own frame: the form of
/// a spheres file ([`spheres_toml`], [`read_spheres`]).
#[derive(Debug, Clone, PartialEq)]
pub struct LinkSphere {
    /// The link.
    pub link: String,
    /// Centre in the link frame (m).
    pub centre: [f64; 3],
    /// Radius (m).
    pub radius: f64,
}

/// Spheres fitted to a chain, and what each link got.
#[derive(Debug, Clone, PartialEq)]
pub struct Fitted {
    /// The spheres.
    pub spheres: Vec<LinkSphere>,
    /// Per link of the chain, base first.
    pub links: Vec<FittedLink>,
}

/// `spheres` placed on the frames of `robot`'s [`Robot::fk`]: each on the frame that
/// carries its link. A link not on the chain is bad input naming `origin` and the
/// sphere.
pub fn on_frames(robot: &Robot, spheres: &[LinkSphere], origin: &str) -> Result<Vec<Sphere>> {
    spheres
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let link = robot
                .links()
                .iter()
                .find(|l| l.name == s.link)
                .ok_or_else(|| {
                    let names: Vec<&str> = robot.links().iter().map(|l| l.name.as_str()).collect();
                    Error::input(
                        origin,
                        Location::Field(format!("sphere[{k}].link")),
                        InputKind::InvalidValue,
                        format!(
                            "link `{}` is not on the chain; expected one of {}",
                            s.link,
                            names.join(", ")
                        ),
                    )
                })?;
            let c = link.pose.transform_point(&s.centre.into()).coords;
            Ok(Sphere::new(link.frame, c.into(), s.radius))
        })
        .collect()
}

/// A collision element as a convex solid in its own frame.
enum Solid {
    /// A polytope, and how far it may reach beyond the element (a prism around a
    /// cylinder).
    Polytope(Polytope, f64),
    /// A ball of this radius.
    Ball(f64),
    /// A capsule along `z`: radius, half length of its segment.
    Capsule(f64, f64),
}

impl Solid {
    /// Spheres covering the element within `protrusion` of it; `None` past `limit`.
    fn cover(&self, protrusion: f64, limit: usize) -> Option<Vec<Ball3>> {
        match self {
            Solid::Polytope(k, excess) => {
                let mut balls = cover_polytope(k, protrusion - excess, limit)?;
                balls.iter_mut().for_each(|b| b.protrusion += excess);
                Some(balls)
            }
            Solid::Ball(r) => Some(vec![Ball3 {
                centre: Vector3::zeros(),
                radius: *r,
                protrusion: 0.0,
            }]),
            Solid::Capsule(r, h) => {
                let balls = cover_capsule(*r, *h, protrusion);
                (balls.len() <= limit).then_some(balls)
            }
        }
    }
}

/// Sides of the prism that stands for a cylinder.
const PRISM_SIDES: usize = 48;

/// One collision element as a convex solid, and the pose of the solid's frame in the
/// element's (a flat mesh's box is centred on its vertices).
fn solid(
    geometry: &urdf_rs::Geometry,
    packages: &PackagePath,
    origin: &str,
    field: &str,
) -> Result<(Solid, Pose)> {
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
    Ok(match geometry {
        urdf_rs::Geometry::Sphere { radius } => {
            (Solid::Ball(size(*radius, "radius")?), Pose::identity())
        }
        urdf_rs::Geometry::Box { size: s } => {
            let [x, y, z] = s.0;
            let h = Vector3::new(size(x, "size")?, size(y, "size")?, size(z, "size")?) / 2.0;
            (Solid::Polytope(Polytope::cuboid(h), 0.0), Pose::identity())
        }
        urdf_rs::Geometry::Cylinder { radius, length } => {
            let (r, l) = (size(*radius, "radius")?, size(*length, "length")?);
            let (prism, excess) = Polytope::prism(r, l / 2.0, PRISM_SIDES);
            (Solid::Polytope(prism, excess), Pose::identity())
        }
        urdf_rs::Geometry::Capsule { radius, length } => {
            let (r, l) = (size(*radius, "radius")?, size(*length, "length")?);
            (Solid::Capsule(r, l / 2.0), Pose::identity())
        }
        urdf_rs::Geometry::Mesh { filename, scale } => {
            let path = packages.resolve(filename, origin, field)?;
            let [sx, sy, sz] = scale.map(|s| s.0).unwrap_or([1.0; 3]);
            if ![sx, sy, sz].iter().all(|v| v.is_finite()) {
                return Err(bad(format!("scale [{sx}, {sy}, {sz}] is not finite")));
            }
            let points: Vec<Vector3<f64>> = mesh::read_vertices(&path)?
                .iter()
                .map(|v| Vector3::new(v.x * sx, v.y * sy, v.z * sz))
                .collect();
            match Polytope::hull(&points) {
                Some(hull) => (Solid::Polytope(hull, 0.0), Pose::identity()),
                None => flat_box(&points),
            }
        }
    })
}

/// A flat mesh (its hull has no volume): the box of its vertices.
fn flat_box(points: &[Vector3<f64>]) -> (Solid, Pose) {
    let (mut lo, mut hi) = (points[0], points[0]);
    for p in points {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    let c = (lo + hi) / 2.0;
    let pose = Pose::from_parts(Translation3::new(c.x, c.y, c.z), Rotation3::identity());
    (
        Solid::Polytope(Polytope::cuboid((hi - lo) / 2.0), 0.0),
        pose,
    )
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
            let place = pose_of(&c.origin) * inner;
            let balls = shape
                .cover(options.protrusion, MAX_SPHERES)
                .ok_or_else(|| {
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
                fitted.spheres.push(LinkSphere {
                    link: link.name.clone(),
                    centre: centre.into(),
                    radius: b.radius,
                });
                summary.spheres += 1;
                summary.protrusion = summary.protrusion.max(b.protrusion);
            }
        }
        fitted.links.push(summary);
    }
    Ok(fitted)
}

/// The format name of a spheres file.
pub const SPHERES_FORMAT: &str = "clamp-spheres";

/// `spheres` as a spheres file: `format`, then one `[[sphere]]` table per sphere with
/// its `link`, `centre` (in the link frame, m) and `radius` (m).
pub fn spheres_toml(spheres: &[LinkSphere]) -> String {
    let mut s = format!("format = \"{SPHERES_FORMAT}\"\n");
    for b in spheres {
        let [x, y, z] = b.centre;
        s += &format!(
            "\n[[sphere]]\nlink = {}\ncentre = [{x:?}, {y:?}, {z:?}]\nradius = {:?}\n",
            toml::Value::String(b.link.clone()),
            b.radius
        );
    }
    s
}

/// The spheres of the spheres file at `path`. A missing field, a field of the wrong
/// type, a negative or non-finite radius or centre is bad input naming the file and the
/// sphere.
pub fn read_spheres(path: &Path) -> Result<Vec<LinkSphere>> {
    use clamp_api::io;
    let origin = path.display().to_string();
    let text = io::read_text(path)?;
    let doc = io::parse_toml(&text, &origin)?;
    let bad = |field: String, kind: InputKind, msg: String| {
        Error::input(&origin, Location::Field(field), kind, msg)
    };
    match doc.get("format").and_then(|v| v.as_str()) {
        Some(SPHERES_FORMAT) => {}
        other => {
            return Err(bad(
                "format".into(),
                InputKind::UnknownFormat,
                format!("found {other:?}, expected \"{SPHERES_FORMAT}\""),
            ))
        }
    }
    let tables = doc
        .get("sphere")
        .and_then(|v| v.as_array())
        .ok_or_else(|| {
            bad(
                "sphere".into(),
                InputKind::MissingField,
                "expected [[sphere]] tables".into(),
            )
        })?;
    tables
        .iter()
        .enumerate()
        .map(|(k, t)| {
            let field = |f: &str| format!("sphere[{k}].{f}");
            let link = t.get("link").and_then(|v| v.as_str()).ok_or_else(|| {
                bad(
                    field("link"),
                    InputKind::MissingField,
                    "expected a link name".into(),
                )
            })?;
            let number =
                |v: &toml::Value| v.as_float().or_else(|| v.as_integer().map(|i| i as f64));
            let centre: Vec<f64> = t
                .get("centre")
                .and_then(|v| v.as_array())
                .map(|a| a.iter().filter_map(number).collect())
                .filter(|c: &Vec<f64>| c.len() == 3 && c.iter().all(|x| x.is_finite()))
                .ok_or_else(|| {
                    bad(
                        field("centre"),
                        InputKind::WrongType,
                        "expected [x, y, z] of finite numbers (m)".into(),
                    )
                })?;
            let radius = t
                .get("radius")
                .and_then(number)
                .filter(|r| r.is_finite() && *r >= 0.0)
                .ok_or_else(|| {
                    bad(
                        field("radius"),
                        InputKind::InvalidValue,
                        "expected a finite radius ≥ 0 (m)".into(),
                    )
                })?;
            Ok(LinkSphere {
                link: link.to_string(),
                centre: [centre[0], centre[1], centre[2]],
                radius,
            })
        })
        .collect()
}
