//! A scene TOML (`clamp synth`, or written by hand): its obstacles, each with its shape,
//! size and place, and the box that holds them all.

use clamp::api::io;
use clamp::api::{Result, Scene};

use super::numbers::{count, num, vector};

/// The axis-aligned box of every obstacle's centre, when there is one.
fn extent(scene: &Scene) -> Option<String> {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for o in scene.obstacles() {
        let p = o.position();
        for (k, x) in [p.x, p.y, p.z].into_iter().enumerate() {
            lo[k] = lo[k].min(x);
            hi[k] = hi[k].max(x);
        }
    }
    (!scene.obstacles().is_empty())
        .then(|| format!("centres within {} .. {}", vector(&lo), vector(&hi)))
}

/// The summary of scene TOML `text` from `origin`.
pub(super) fn describe(text: &str, origin: &str) -> Result<String> {
    let scene = io::parse_scene(text, origin)?;
    let mut s = format!("scene: {}", count(scene.len(), "obstacle"));
    if let Some(e) = extent(&scene) {
        s.push_str(&format!(", {e}"));
    }
    for o in scene.obstacles() {
        let p = o.position();
        s.push_str(&format!(
            "\n  {:<10} {:<8} at [{}, {}, {}], bounding radius {} m",
            o.label(),
            o.shape().name(),
            num(p.x),
            num(p.y),
            num(p.z),
            num(o.bounding_radius())
        ));
    }
    Ok(s)
}
