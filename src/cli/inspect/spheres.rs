//! A spheres file (`clamp spheres`): how many spheres on which links, and their radii.

use std::path::Path;

use clamp::api::Result;
use clamp::jaco2::collision::read_spheres;

use super::numbers::{count, num};

/// The summary of the spheres file at `path`.
pub(super) fn describe(path: &Path) -> Result<String> {
    let spheres = read_spheres(path)?;
    let mut links: Vec<(&str, usize)> = Vec::new();
    for s in &spheres {
        match links.iter_mut().find(|(l, _)| *l == s.link) {
            Some((_, n)) => *n += 1,
            None => links.push((&s.link, 1)),
        }
    }
    let radii = spheres.iter().map(|s| s.radius);
    let (lo, hi) = radii.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), r| {
        (a.min(r), b.max(r))
    });
    let mut s = format!(
        "spheres: {} on {}",
        count(spheres.len(), "sphere"),
        count(links.len(), "link")
    );
    if !spheres.is_empty() {
        s.push_str(&format!(", radii {} .. {} m", num(lo), num(hi)));
    }
    for (link, n) in links {
        s.push_str(&format!("\n  {link:<20} {n}"));
    }
    Ok(s)
}
