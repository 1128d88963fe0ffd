//! The checks a URDF must pass before a chain is cut from it: its links and joints form
//! one tree (every joint names links the file defines, no link has two parent joints,
//! one root, no cycle), and the chain's ends when the user names none (the root, and the
//! tree's only leaf).

use std::collections::{HashMap, HashSet};

use clamp_api::{Error, InputKind, Location, Result};

/// A bad-input error about the URDF `origin`.
fn bad(origin: &str, kind: InputKind, msg: String) -> Error {
    Error::input(origin, Location::Whole, kind, msg)
}

/// The tree of a URDF: each link's parent joint, checked to form one tree.
pub(super) struct Tree<'u> {
    /// The joint whose child each non-root link is.
    pub parent: HashMap<&'u str, &'u urdf_rs::Joint>,
    /// The one link without a parent joint.
    pub root: &'u str,
}

impl<'u> Tree<'u> {
    /// Check that `urdf`'s links and joints form one tree rooted at one link.
    pub fn of(urdf: &'u urdf_rs::Robot, origin: &str) -> Result<Tree<'u>> {
        let mut links = HashSet::new();
        for l in &urdf.links {
            if !links.insert(l.name.as_str()) {
                return Err(bad(
                    origin,
                    InputKind::InvalidValue,
                    format!("link `{}` is defined twice", l.name),
                ));
            }
        }
        let mut parent: HashMap<&str, &urdf_rs::Joint> = HashMap::new();
        let mut names = HashSet::new();
        for j in &urdf.joints {
            if !names.insert(j.name.as_str()) {
                return Err(bad(
                    origin,
                    InputKind::InvalidValue,
                    format!("joint `{}` is defined twice", j.name),
                ));
            }
            for (role, link) in [("parent", &j.parent.link), ("child", &j.child.link)] {
                if !links.contains(link.as_str()) {
                    return Err(bad(
                        origin,
                        InputKind::MissingField,
                        format!(
                            "joint `{}` names {role} link `{link}`, which the URDF does not define",
                            j.name
                        ),
                    ));
                }
            }
            if let Some(other) = parent.insert(j.child.link.as_str(), j) {
                return Err(bad(
                    origin,
                    InputKind::InvalidValue,
                    format!(
                        "link `{}` has two parent joints, `{}` and `{}`; a URDF is a tree",
                        j.child.link, other.name, j.name
                    ),
                ));
            }
        }
        let roots: Vec<&str> = urdf
            .links
            .iter()
            .map(|l| l.name.as_str())
            .filter(|l| !parent.contains_key(l))
            .collect();
        let root = match roots.as_slice() {
            [one] => *one,
            [] if urdf.links.is_empty() => {
                return Err(bad(
                    origin,
                    InputKind::MissingField,
                    "the URDF has no links".into(),
                ))
            }
            [] => {
                return Err(bad(
                    origin,
                    InputKind::InvalidValue,
                    "the joints form a cycle: every link has a parent joint, none is the root"
                        .into(),
                ))
            }
            [a, b, ..] => {
                return Err(bad(
                    origin,
                    InputKind::InvalidValue,
                    format!(
                        "{} links have no parent joint (`{a}`, `{b}`, ...): a URDF has one root",
                        roots.len()
                    ),
                ))
            }
        };
        let tree = Tree { parent, root };
        // One root and one parent each: a link that cannot reach the root is on a cycle.
        for l in &urdf.links {
            tree.path_to_root(&l.name, origin)?;
        }
        Ok(tree)
    }

    /// The joints from the root down to `link`, root first; an `Err` when `link` is on a
    /// cycle.
    pub fn path_to_root(&self, link: &'u str, origin: &str) -> Result<Vec<&'u urdf_rs::Joint>> {
        let mut path = Vec::new();
        let mut at = link;
        while let Some(j) = self.parent.get(at) {
            if path.len() > self.parent.len() {
                return Err(bad(
                    origin,
                    InputKind::InvalidValue,
                    format!("the joints above link `{link}` form a cycle"),
                ));
            }
            path.push(*j);
            at = j.parent.link.as_str();
        }
        path.reverse();
        Ok(path)
    }

    /// The chain's tip when the user names none: the tree's only leaf (a link no joint
    /// has as parent). A tree that branches (a hand with fingers) needs `--tip`.
    pub fn only_leaf(&self, urdf: &'u urdf_rs::Robot, origin: &str) -> Result<&'u str> {
        let parents: HashSet<&str> = urdf.joints.iter().map(|j| j.parent.link.as_str()).collect();
        let leaves: Vec<&str> = urdf
            .links
            .iter()
            .map(|l| l.name.as_str())
            .filter(|l| !parents.contains(l))
            .collect();
        match leaves.as_slice() {
            [one] => Ok(*one),
            _ => Err(bad(
                origin,
                InputKind::MissingField,
                format!(
                    "the URDF branches into {} leaf links ({}); name the chain's tip link \
                     (`--tip LINK`, or `tip` of the body)",
                    leaves.len(),
                    leaves
                        .iter()
                        .map(|l| format!("`{l}`"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            )),
        }
    }
}
