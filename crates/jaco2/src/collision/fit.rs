//! Spheres that cover a convex solid with a bounded protrusion. The solid's bounding box
//! is split in halves along its longest side until every cell that meets the solid has a
//! sphere — centred in the cell, through its corners, so it holds the cell and with it
//! the solid's part there — that reaches at most `protrusion` beyond the solid. A
//! centre at depth `t` inside a convex solid has its sphere of radius `r` within `r − t`
//! of the solid (the ball of radius `t` about it lies inside); a centre at distance `s`
//! outside, within `r + s`. Cells the solid does not meet are dropped; splitting ends
//! once `r ≤ protrusion / 2`, where every kept cell passes.

use nalgebra::Vector3;
use parry3d_f64::math::Vector;
use parry3d_f64::shape::Shape;

/// A sphere in the solid's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ball3 {
    /// Centre (m).
    pub centre: Vector3<f64>,
    /// Radius (m).
    pub radius: f64,
    /// How far it may reach beyond the solid (m): the bound the fit checked.
    pub protrusion: f64,
}

fn to_parry(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

/// The signed depth of `p` in `solid`: the distance to its boundary, positive inside.
pub fn depth(solid: &dyn Shape, p: &Vector3<f64>) -> f64 {
    let pt = to_parry(p);
    let proj = solid.project_local_point(pt, false);
    let d = (proj.point - pt).length();
    if proj.is_inside {
        d
    } else {
        -d
    }
}

/// Spheres covering `solid` (convex, in its local frame), each reaching at most
/// `protrusion` (> 0) beyond it; spheres inside another are left out. `None` when more
/// than `limit` would be needed (a solid large against the protrusion).
pub fn cover(solid: &dyn Shape, protrusion: f64, limit: usize) -> Option<Vec<Ball3>> {
    let aabb = solid.compute_local_aabb();
    let lo = Vector3::new(aabb.mins.x, aabb.mins.y, aabb.mins.z);
    let hi = Vector3::new(aabb.maxs.x, aabb.maxs.y, aabb.maxs.z);
    let mut out = Vec::new();
    let mut cells = vec![(lo, hi)];
    while let Some((lo, hi)) = cells.pop() {
        if out.len() + cells.len() > limit {
            return None;
        }
        let c = 0.5 * (lo + hi);
        let r = 0.5 * (hi - lo).norm();
        let t = depth(solid, &c);
        if t < -r {
            continue; // the cell does not meet the solid
        }
        if r - t <= protrusion || r <= 0.5 * protrusion {
            out.push(Ball3 {
                centre: c,
                radius: r,
                protrusion: (r - t).max(0.0),
            });
            continue;
        }
        let axis = (hi - lo).imax();
        let mid = 0.5 * (lo[axis] + hi[axis]);
        let (mut hi_a, mut lo_b) = (hi, lo);
        hi_a[axis] = mid;
        lo_b[axis] = mid;
        cells.push((lo, hi_a));
        cells.push((lo_b, hi));
    }
    let keep: Vec<bool> = (0..out.len())
        .map(|i| {
            !out.iter().enumerate().any(|(j, b)| {
                j != i
                    && (out[i].centre - b.centre).norm() + out[i].radius <= b.radius
                    && (b.radius > out[i].radius || j < i)
            })
        })
        .collect();
    Some(
        out.into_iter()
            .zip(keep)
            .filter_map(|(b, k)| k.then_some(b))
            .collect(),
    )
}
