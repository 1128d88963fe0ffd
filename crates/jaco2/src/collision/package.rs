//! Where a URDF's mesh files are: `package://NAME/REST` looked up along a search path
//! (the `--package-path` folders, then the folders of `ROS_PACKAGE_PATH`, then the URDF's
//! own folder and the two above it — the layout `NAME/urdf/robot.urdf` beside
//! `NAME/meshes/` is found without any setting); `file://PATH` and plain paths are taken
//! as they are, relative ones against the URDF's folder.

use std::path::{Path, PathBuf};

use clamp_api::{Error, InputKind, Location, Result};

/// The search path of `package://` URIs.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PackagePath {
    roots: Vec<PathBuf>,
    urdf_dir: PathBuf,
}

impl PackagePath {
    /// The search path for a URDF in `urdf_dir`: `dirs` first, then the `:`-separated
    /// folders of `ros_package_path` (the environment variable's value), then
    /// `urdf_dir` and its parent and grandparent.
    pub fn new(dirs: &[PathBuf], ros_package_path: Option<&str>, urdf_dir: &Path) -> Self {
        let mut roots: Vec<PathBuf> = dirs.to_vec();
        roots.extend(
            ros_package_path
                .unwrap_or("")
                .split(':')
                .filter(|s| !s.is_empty())
                .map(PathBuf::from),
        );
        roots.extend(urdf_dir.ancestors().take(3).map(Path::to_path_buf));
        PackagePath {
            roots,
            urdf_dir: urdf_dir.to_path_buf(),
        }
    }

    /// [`PackagePath::new`] with `ROS_PACKAGE_PATH` read from the environment.
    pub fn from_env(dirs: &[PathBuf], urdf_dir: &Path) -> Self {
        let env = std::env::var("ROS_PACKAGE_PATH").ok();
        PackagePath::new(dirs, env.as_deref(), urdf_dir)
    }

    /// The file a mesh's `filename` names. A `package://` URI that is in no folder of
    /// the search path is bad input naming `origin` and `field`, the URI and every place
    /// looked.
    pub fn resolve(&self, filename: &str, origin: &str, field: &str) -> Result<PathBuf> {
        let missing = |looked: &[PathBuf]| {
            let places: Vec<String> = looked.iter().map(|p| p.display().to_string()).collect();
            Error::input(
                origin,
                Location::Field(field.to_string()),
                InputKind::Unreadable,
                format!(
                    "mesh `{filename}` not found; looked at {} (add its package's folder with \
                     --package-path or ROS_PACKAGE_PATH)",
                    places.join(", ")
                ),
            )
        };
        if let Some(rest) = filename.strip_prefix("package://") {
            let (name, inner) = rest.split_once('/').unwrap_or((rest, ""));
            let mut looked = Vec::new();
            for root in &self.roots {
                let mut candidates = vec![root.join(name).join(inner)];
                if root.file_name().is_some_and(|n| n == name) {
                    candidates.push(root.join(inner));
                }
                for c in candidates {
                    if c.is_file() {
                        return Ok(c);
                    }
                    if !looked.contains(&c) {
                        looked.push(c);
                    }
                }
            }
            return Err(missing(&looked));
        }
        let path = PathBuf::from(filename.strip_prefix("file://").unwrap_or(filename));
        let path = if path.is_absolute() {
            path
        } else {
            self.urdf_dir.join(path)
        };
        if path.is_file() {
            Ok(path)
        } else {
            Err(missing(&[path]))
        }
    }
}
