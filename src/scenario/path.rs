//! Geometric paths a person would draw: straight where the way is clear, a smooth detour
//! that keeps a clearance where an obstacle is in the way.

use crate::api::nalgebra::Vector3;
use crate::api::SignedDistance;

/// Points per path before timing.
pub const PATH_POINTS: usize = 400;

/// Straight line from `a` to `b` with `n` points.
pub fn straight(a: &Vector3<f64>, b: &Vector3<f64>, n: usize) -> Vec<Vector3<f64>> {
    (0..n)
        .map(|j| a + (b - a) * (j as f64 / (n - 1) as f64))
        .collect()
}

/// Smallest signed distance along a path and the index where it occurs.
pub fn min_clearance(path: &[Vector3<f64>], sdf: &dyn SignedDistance) -> (usize, f64) {
    path.iter()
        .enumerate()
        .map(|(j, p)| (j, sdf.distance(p)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("a path has points")
}

/// A smooth bell on `[lo, hi]` (zero outside, one in the middle): `sin²`.
fn bell(j: usize, lo: usize, hi: usize) -> f64 {
    if j <= lo || j >= hi {
        return 0.0;
    }
    let s = (j - lo) as f64 / (hi - lo) as f64;
    (std::f64::consts::PI * s).sin().powi(2)
}

/// Deform `path` (end points fixed) until every point keeps `margin` from the obstacles:
/// repeatedly take the worst point, choose the escape direction there (across the path:
/// along the distance gradient, up, or `prefer` — whichever needs the smallest lift, with
/// `prefer` at a discount), and lift the
/// stretch of path that is too close by a smooth bell. A detour a person would make:
/// one smooth bend per obstacle, no zig-zag.
pub fn detour(
    path: &mut [Vector3<f64>],
    sdf: &dyn SignedDistance,
    margin: f64,
    prefer: Option<Vector3<f64>>,
) {
    let n = path.len();
    for _round in 0..12 {
        let (jw, dw) = min_clearance(path, sdf);
        if dw >= margin - 1e-4 || jw == 0 || jw == n - 1 {
            return;
        }
        // The stretch around the worst point that is closer than the margin.
        let close = |j: usize| sdf.distance(&path[j]) < margin;
        let mut lo = jw;
        while lo > 0 && close(lo - 1) {
            lo -= 1;
        }
        let mut hi = jw;
        while hi < n - 1 && close(hi + 1) {
            hi += 1;
        }
        let pad = ((hi - lo) / 2).max(n / 10);
        let lo = lo.saturating_sub(pad);
        let hi = (hi + pad).min(n - 1);
        let tangent = (path[hi] - path[lo]).normalize();
        let (_, g) = sdf.distance_gradient(&path[jw]);
        let perp = |v: Vector3<f64>| {
            let p = v - tangent * v.dot(&tangent);
            (p.norm() > 1e-3).then(|| p.normalize())
        };
        // March the worst point out along a direction until it keeps the margin; take the
        // direction that needs the smallest lift, the preferred one at a discount.
        let lift_along = |dir: &Vector3<f64>| {
            let mut lift = 0.0;
            while lift < 1.0 && sdf.distance(&(path[jw] + dir * lift)) < margin {
                lift += 0.005;
            }
            lift
        };
        let mut candidates: Vec<(Vector3<f64>, f64)> = Vec::new();
        if let Some(p) = prefer.and_then(perp) {
            candidates.push((p, 1.0));
        }
        for (v, w) in [(g, 1.5), (Vector3::z(), 1.5)] {
            if let Some(p) = perp(v) {
                candidates.push((p, w));
            }
        }
        let (dir, lift) = candidates
            .iter()
            .map(|(d, w)| (*d, lift_along(d), *w))
            .min_by(|a, b| (a.1 * a.2).total_cmp(&(b.1 * b.2)))
            .map(|(d, l, _)| (d, l))
            .unwrap_or((Vector3::z(), lift_along(&Vector3::z())));
        let shift: Vec<Vector3<f64>> = (0..n).map(|j| dir * (lift * bell(j, lo, hi))).collect();
        for (p, s) in path.iter_mut().zip(shift) {
            *p += s;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::api::{Obstacle, Scene, Shape};

    #[test]
    fn detour_keeps_the_margin_and_the_ends() {
        let scene = Scene::new(vec![Obstacle::new(
            None,
            Shape::Box {
                size: [0.1, 0.1, 0.2],
            },
            Vector3::new(0.5, 0.01, 0.0),
            Vector3::zeros(),
        )
        .unwrap()]);
        let a = Vector3::new(0.0, 0.0, 0.0);
        let b = Vector3::new(1.0, 0.0, 0.0);
        let mut p = straight(&a, &b, PATH_POINTS);
        assert!(min_clearance(&p, &scene).1 < 0.0);
        detour(&mut p, &scene, 0.06, None);
        assert!(min_clearance(&p, &scene).1 >= 0.06 - 1e-3);
        assert_eq!(p[0], a);
        assert_eq!(p[PATH_POINTS - 1], b);
        // A smooth bend: no point turns sharply.
        for w in p.windows(3) {
            let (u, v) = (w[1] - w[0], w[2] - w[1]);
            assert!(u.angle(&v) < 0.2, "sharp turn");
        }
    }
}
