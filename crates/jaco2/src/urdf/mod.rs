//! [`Robot::load_urdf`]: build a serial chain from URDF text or a URDF file, with
//! urdf-rs, after checking that the file describes one tree ([`tree`]).

use std::path::{Path, PathBuf};

use clamp_api::{io, Error, InputKind, Location, Result};
use nalgebra::{Rotation3, Translation3, Unit, Vector3};

use crate::robot::{ChainLink, Joint, JointKind, Pose, Robot, MAX_DOF};

mod tree;

use tree::Tree;

/// URDF text and where it came from: `source` itself when it starts with `<`, else the
/// file at that path; the folder of that file (for the meshes' relative paths).
pub(crate) fn read_source(source: &str) -> Result<(String, String, Option<PathBuf>)> {
    if source.trim_start().starts_with('<') {
        return Ok((source.to_string(), "URDF text".to_string(), None));
    }
    let path = Path::new(source);
    let dir = path.parent().map(Path::to_path_buf);
    Ok((io::read_text(path)?, path.display().to_string(), dir))
}

/// URDF text parsed; a syntax error is bad input naming `origin`.
pub(crate) fn parse(text: &str, origin: &str) -> Result<urdf_rs::Robot> {
    urdf_rs::read_from_string(text).map_err(|e| {
        Error::input(
            origin,
            Location::Whole,
            InputKind::Syntax,
            format!("not a valid URDF: {e}"),
        )
    })
}

/// The pose of a URDF `<origin xyz rpy>` (rpy: fixed-axis roll, pitch, yaw).
pub(crate) fn pose_of(origin: &urdf_rs::Pose) -> Pose {
    let [x, y, z] = origin.xyz.0;
    let [r, p, yaw] = origin.rpy.0;
    Pose::from_parts(
        Translation3::new(x, y, z),
        Rotation3::from_euler_angles(r, p, yaw),
    )
}

/// Refuse a joint origin that is not finite (a `nan` or `inf` the XML parser accepts).
fn check_origin(j: &urdf_rs::Joint, origin: &str) -> Result<()> {
    let values = j.origin.xyz.0.iter().chain(&j.origin.rpy.0);
    if values.clone().all(|v| v.is_finite()) {
        return Ok(());
    }
    let text: Vec<String> = values.map(|v| v.to_string()).collect();
    Err(Error::input(
        origin,
        Location::Field(format!("joint `{}`.origin", j.name)),
        InputKind::NonFinite,
        format!(
            "xyz rpy [{}] is not finite; expected metres and radians",
            text.join(", ")
        ),
    ))
}

impl Robot {
    /// Build the chain from link `base` to link `tip` of a URDF. `source` is either URDF
    /// text (it starts with `<`) or the path of a URDF file. As [`Robot::load_urdf`]
    /// with both ends named.
    pub fn from_urdf(source: &str, base: &str, tip: &str) -> Result<Robot> {
        Robot::load_urdf(source, Some(base), Some(tip))
    }

    /// Build the chain from link `base` (default: the URDF's root) to link `tip`
    /// (default: its only leaf; a tree that branches needs it named) of a URDF. `source`
    /// is either URDF text (it starts with `<`) or the path of a URDF file.
    ///
    /// The links and joints must form one tree (every joint's links defined, one parent
    /// joint per link, one root, no cycle). Fixed joints are folded into the origin of
    /// the next moving joint (or into the tip offset). Continuous joints, and limits the
    /// URDF leaves out (infinite in URDF ≥ 1.2), have no position limits; a missing or
    /// zero velocity limit is `+∞`. Floating, planar and spherical joints, and `mimic`
    /// joints on the chain, are refused, as are origins and axes that are not finite.
    pub fn load_urdf(source: &str, base: Option<&str>, tip: Option<&str>) -> Result<Robot> {
        let (text, origin, _) = read_source(source)?;
        let bad =
            |loc: Location, kind: InputKind, msg: String| Error::input(&origin, loc, kind, msg);
        let urdf = parse(&text, &origin)?;
        let tree = Tree::of(&urdf, &origin)?;
        let base = base.unwrap_or(tree.root);
        let tip = match tip {
            Some(t) => t,
            None => tree.only_leaf(&urdf, &origin)?,
        };
        for (what, link) in [("base", base), ("tip", tip)] {
            if !urdf.links.iter().any(|l| l.name == link) {
                return Err(bad(
                    Location::Whole,
                    InputKind::MissingField,
                    format!("no link `{link}` (the {what} of the chain)"),
                ));
            }
        }
        // The joints from the root to the tip, cut at the base.
        let from_root = tree.path_to_root(tip, &origin)?;
        let start = if base == tree.root {
            0
        } else {
            from_root
                .iter()
                .position(|j| j.parent.link == base)
                .ok_or_else(|| {
                    bad(
                        Location::Whole,
                        InputKind::InvalidValue,
                        format!("link `{tip}` is not below link `{base}`"),
                    )
                })?
        };
        let path = &from_root[start..];
        for j in path {
            check_origin(j, &origin)?;
            if let Some(m) = &j.mimic {
                return Err(bad(
                    Location::Field(format!("joint `{}`.mimic", j.name)),
                    InputKind::InvalidValue,
                    format!(
                        "joint `{}` mimics `{}`: mimic joints on the chain are not supported; \
                         cut the chain above it (`--tip`) or make it fixed",
                        j.name, m.joint
                    ),
                ));
            }
        }
        let mut joints = Vec::new();
        let mut pending = Pose::identity();
        let mut links = vec![ChainLink {
            name: base.to_string(),
            frame: 0,
            pose: Pose::identity(),
        }];
        for j in path.iter().copied() {
            let field = |f: &str| Location::Field(format!("joint `{}`.{f}", j.name));
            let kind = match j.joint_type {
                urdf_rs::JointType::Fixed => {
                    pending *= pose_of(&j.origin);
                    links.push(ChainLink {
                        name: j.child.link.clone(),
                        frame: joints.len(),
                        pose: pending,
                    });
                    continue;
                }
                urdf_rs::JointType::Revolute => JointKind::Revolute,
                urdf_rs::JointType::Continuous => JointKind::Continuous,
                urdf_rs::JointType::Prismatic => JointKind::Prismatic,
                ref other => {
                    return Err(bad(
                        field("type"),
                        InputKind::InvalidValue,
                        format!("{other:?} joints are not supported; expected revolute, continuous, prismatic or fixed"),
                    ))
                }
            };
            let [ax, ay, az] = j.axis.xyz.0;
            let axis = Vector3::new(ax, ay, az);
            if !(axis.norm() > 1e-12 && axis.iter().all(|v| v.is_finite())) {
                return Err(bad(
                    field("axis"),
                    InputKind::InvalidValue,
                    format!("axis [{ax}, {ay}, {az}] is not a direction"),
                ));
            }
            // Omitted limits of URDF ≥ 1.2 arrive as ±∞: unlimited on that side.
            let (lower, upper) = match kind {
                JointKind::Continuous => (f64::NEG_INFINITY, f64::INFINITY),
                _ => (j.limit.lower, j.limit.upper),
            };
            if lower.is_nan() || upper.is_nan() || lower > upper {
                return Err(bad(
                    field("limit"),
                    InputKind::InvalidValue,
                    format!("lower {lower} above upper {upper}"),
                ));
            }
            let velocity = if j.limit.velocity > 0.0 {
                j.limit.velocity
            } else {
                f64::INFINITY
            };
            joints.push(Joint {
                name: j.name.clone(),
                link: j.child.link.clone(),
                kind,
                origin: pending * pose_of(&j.origin),
                axis: Unit::new_normalize(axis),
                lower,
                upper,
                velocity,
            });
            pending = Pose::identity();
            links.push(ChainLink {
                name: j.child.link.clone(),
                frame: joints.len(),
                pose: Pose::identity(),
            });
        }
        if joints.is_empty() || joints.len() > MAX_DOF {
            return Err(bad(
                Location::Whole,
                InputKind::InvalidSize,
                format!(
                    "the chain `{base}` → `{tip}` has {} moving joints, expected 1 to {MAX_DOF}",
                    joints.len()
                ),
            ));
        }
        Ok(Robot {
            name: urdf.name.clone(),
            base: base.to_string(),
            tip: tip.to_string(),
            joints,
            tip_offset: pending,
            links,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TWO_LINK: &str = r#"<robot name="two" version="1.2">
      <link name="a"/><link name="b"/><link name="c"/><link name="d"/>
      <joint name="j1" type="revolute"><parent link="a"/><child link="b"/>
        <axis xyz="0 0 2"/><limit velocity="1"/></joint>
      <joint name="fix" type="fixed"><parent link="b"/><child link="c"/>
        <origin xyz="1 0 0"/></joint>
      <joint name="j2" type="prismatic"><parent link="c"/><child link="d"/>
        <origin xyz="0 1 0"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" velocity="0"/></joint>
    </robot>"#;

    #[test]
    fn fixed_joints_fold_and_omitted_limits_are_infinite() {
        let r = Robot::from_urdf(TWO_LINK, "a", "d").unwrap();
        assert_eq!(r.dof(), 2);
        let j = &r.joints()[0];
        assert_eq!((j.lower, j.upper), (f64::NEG_INFINITY, f64::INFINITY));
        assert_eq!(j.axis.into_inner(), Vector3::z());
        let k = &r.joints()[1];
        assert_eq!(k.origin.translation.vector, Vector3::new(1.0, 1.0, 0.0));
        assert_eq!(k.velocity, f64::INFINITY);
        assert_eq!(r.frame_names(), ["a", "b", "d", "d"]);
        assert_eq!(r.reach(), None);
    }

    #[test]
    fn bad_chains_are_input_errors() {
        let e = Robot::from_urdf(TWO_LINK, "a", "nope").unwrap_err();
        assert!(e.to_string().contains("no link `nope`"), "{e}");
        let e = Robot::from_urdf(TWO_LINK, "d", "a").unwrap_err();
        assert!(e.to_string().contains("is not below"), "{e}");
        let e = Robot::from_urdf(TWO_LINK, "b", "c").unwrap_err();
        assert_eq!(e.input_kind(), Some(InputKind::InvalidSize));
        let e = Robot::from_urdf("<robot", "a", "b").unwrap_err();
        assert_eq!(e.input_kind(), Some(InputKind::Syntax));
        let e = Robot::from_urdf("/no/such.urdf", "a", "b").unwrap_err();
        assert_eq!(e.input_kind(), Some(InputKind::Unreadable));
    }
}
