//! Spheres that cover a convex solid with a bounded protrusion.
//!
//! A convex polytope `K` (a mesh's hull, a box, a prism circumscribing a cylinder) is
//! covered cell by cell: a cell (a box) gets one sphere through the farthest vertex of
//! `K ∩ cell` from their centroid, so the sphere holds that part of `K`. A sphere of
//! radius `r` whose centre lies at depth `t` inside `K` reaches at most `r − t` beyond
//! `K` (the ball of radius `t` about the centre lies inside `K`); a cell whose sphere
//! reaches farther is split in halves along its longest side. The vertices of
//! `K ∩ cell` are among `K`'s vertices inside the cell, `K`'s edges through the cell's
//! faces and the cell's edges clipped to `K`, so every candidate is computed exactly.
//! Balls are their own cover, capsules a row of spheres along their axis.

use nalgebra::Vector3;
use parry3d_f64::math::Vector;
use parry3d_f64::transformation::try_convex_hull;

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

/// A convex polytope: vertices, edges and outward face planes `n·x ≤ d`.
#[derive(Debug, Clone)]
pub struct Polytope {
    vertices: Vec<Vector3<f64>>,
    edges: Vec<(usize, usize)>,
    planes: Vec<(Vector3<f64>, f64)>,
}

/// Slack of the inside tests (m).
const EPS: f64 = 1e-12;

impl Polytope {
    /// The convex hull of `points`; `None` when it has no volume (flat or fewer than
    /// four points in general position).
    pub fn hull(points: &[Vector3<f64>]) -> Option<Polytope> {
        let pts: Vec<Vector> = points.iter().map(|p| Vector::new(p.x, p.y, p.z)).collect();
        let (v, tris) = try_convex_hull(&pts).ok()?;
        if tris.len() < 4 {
            return None;
        }
        let vertices: Vec<Vector3<f64>> = v.iter().map(|p| Vector3::new(p.x, p.y, p.z)).collect();
        let centroid = vertices.iter().sum::<Vector3<f64>>() / vertices.len() as f64;
        let mut edges = std::collections::BTreeSet::new();
        let mut planes = Vec::new();
        for t in &tris {
            let [a, b, c] = t.map(|i| vertices[i as usize]);
            let mut n = (b - a).cross(&(c - a));
            let len = n.norm();
            if len.is_nan() || len <= 1e-18 {
                continue;
            }
            n /= len;
            if n.dot(&(centroid - a)) > 0.0 {
                n = -n;
            }
            planes.push((n, n.dot(&a)));
            for (i, j) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                edges.insert((i.min(j) as usize, i.max(j) as usize));
            }
        }
        (planes.len() >= 4).then_some(Polytope {
            vertices,
            edges: edges.into_iter().collect(),
            planes,
        })
    }

    /// The box `|x_i| ≤ half_i` (a flat side thickened to 1 µm).
    pub fn cuboid(half: Vector3<f64>) -> Polytope {
        let h = half.map(|v| v.max(5e-7));
        let corners: Vec<Vector3<f64>> = (0..8)
            .map(|i| {
                Vector3::new(
                    if i & 1 == 0 { -h.x } else { h.x },
                    if i & 2 == 0 { -h.y } else { h.y },
                    if i & 4 == 0 { -h.z } else { h.z },
                )
            })
            .collect();
        Polytope::hull(&corners).expect("a box has volume")
    }

    /// The prism with `sides` sides circumscribing the cylinder of `radius` along `z`,
    /// `|z| ≤ half_length`, and how far it reaches beyond the cylinder.
    pub fn prism(radius: f64, half_length: f64, sides: usize) -> (Polytope, f64) {
        let outer = radius.max(5e-7) / (std::f64::consts::PI / sides as f64).cos();
        let h = half_length.max(5e-7);
        let mut points = Vec::with_capacity(2 * sides);
        for k in 0..sides {
            let a = std::f64::consts::TAU * k as f64 / sides as f64;
            for z in [-h, h] {
                points.push(Vector3::new(outer * a.cos(), outer * a.sin(), z));
            }
        }
        let p = Polytope::hull(&points).expect("a prism has volume");
        (p, outer - radius)
    }

    /// The depth of a point inside: its distance to the nearest face plane (negative
    /// outside; exact inside).
    pub fn depth(&self, p: &Vector3<f64>) -> f64 {
        self.planes
            .iter()
            .map(|(n, d)| d - n.dot(p))
            .fold(f64::INFINITY, f64::min)
    }

    /// The vertices of `self ∩ [lo, hi]` (and possibly more points of it).
    fn clipped(&self, lo: &Vector3<f64>, hi: &Vector3<f64>) -> Vec<Vector3<f64>> {
        let in_cell = |p: &Vector3<f64>| (0..3).all(|i| p[i] >= lo[i] - EPS && p[i] <= hi[i] + EPS);
        let mut out: Vec<Vector3<f64>> = self
            .vertices
            .iter()
            .filter(|p| in_cell(p))
            .copied()
            .collect();
        // The polytope's edges through the cell's faces.
        for &(i, j) in &self.edges {
            let (a, b) = (self.vertices[i], self.vertices[j]);
            for axis in 0..3 {
                for v in [lo[axis], hi[axis]] {
                    let (da, db) = (a[axis] - v, b[axis] - v);
                    if da * db < 0.0 {
                        let p = a + (b - a) * (da / (da - db));
                        if in_cell(&p) {
                            out.push(p);
                        }
                    }
                }
            }
        }
        // The cell's edges clipped to the polytope.
        for axis in 0..3 {
            let (u, w) = ((axis + 1) % 3, (axis + 2) % 3);
            for (cu, cw) in [
                (lo[u], lo[w]),
                (lo[u], hi[w]),
                (hi[u], lo[w]),
                (hi[u], hi[w]),
            ] {
                let mut p0 = Vector3::zeros();
                p0[u] = cu;
                p0[w] = cw;
                p0[axis] = lo[axis];
                let mut dir = Vector3::zeros();
                dir[axis] = hi[axis] - lo[axis];
                let (mut s0, mut s1) = (0.0f64, 1.0f64);
                for (n, d) in &self.planes {
                    let (a, b) = (n.dot(&p0), n.dot(&dir));
                    if b.abs() < 1e-300 {
                        if a > d + EPS {
                            s1 = -1.0;
                        }
                    } else if b > 0.0 {
                        s1 = s1.min((d - a) / b);
                    } else {
                        s0 = s0.max((d - a) / b);
                    }
                }
                if s0 <= s1 {
                    out.push(p0 + dir * s0);
                    out.push(p0 + dir * s1);
                }
            }
        }
        // Every candidate is in the polytope by construction: a vertex, a point of an
        // edge, or the end of a cell edge clipped to every face.
        out
    }
}

/// Spheres covering `k`, each reaching at most `protrusion` (> 0) beyond it; spheres
/// inside another are left out. `None` when more than `limit` would be needed.
pub fn cover_polytope(k: &Polytope, protrusion: f64, limit: usize) -> Option<Vec<Ball3>> {
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    for v in &k.vertices {
        lo = lo.inf(v);
        hi = hi.sup(v);
    }
    let mut out = Vec::new();
    let mut cells = vec![(lo, hi)];
    while let Some((lo, hi)) = cells.pop() {
        if out.len() + cells.len() > limit {
            return None;
        }
        let pts = k.clipped(&lo, &hi);
        if pts.is_empty() {
            continue;
        }
        let c = best_centre(k, &pts);
        let r = reach(&pts, &c);
        let t = k.depth(&c).max(0.0);
        // Shrink the cell to the part of the polytope in it before splitting it.
        let (mut plo, mut phi) = (pts[0], pts[0]);
        for p in &pts {
            plo = plo.inf(p);
            phi = phi.sup(p);
        }
        if r - t <= protrusion || (phi - plo).max() <= 1e-9 {
            out.push(Ball3 {
                centre: c,
                radius: r,
                protrusion: (r - t).max(0.0),
            });
            continue;
        }
        let axis = (phi - plo).imax();
        let mid = 0.5 * (plo[axis] + phi[axis]);
        let (mut hi_a, mut lo_b) = (phi, plo);
        hi_a[axis] = mid;
        lo_b[axis] = mid;
        cells.push((plo, hi_a));
        cells.push((lo_b, phi));
    }
    Some(without_nested(out))
}

/// The farthest of `pts` from `c`.
fn reach(pts: &[Vector3<f64>], c: &Vector3<f64>) -> f64 {
    pts.iter().map(|p| (p - c).norm()).fold(0.0, f64::max)
}

/// A centre for the sphere through `pts` (points of `k`) that reaches least beyond
/// `k`: the minimum of `reach(c) − depth(c)`, a convex function (both terms are), by a
/// pattern search from the points' centroid, kept inside `k`.
fn best_centre(k: &Polytope, pts: &[Vector3<f64>]) -> Vector3<f64> {
    let mut c = pts.iter().sum::<Vector3<f64>>() / pts.len() as f64;
    let cost = |c: &Vector3<f64>| {
        let t = k.depth(c);
        if t < 0.0 {
            f64::INFINITY
        } else {
            reach(pts, c) - t
        }
    };
    let mut best = cost(&c);
    let mut step = 0.5 * reach(pts, &c);
    let floor = 1e-4 * step;
    while step > floor {
        let mut moved = false;
        for axis in 0..3 {
            for sign in [1.0, -1.0] {
                let mut trial = c;
                trial[axis] += sign * step;
                let f = cost(&trial);
                if f < best {
                    (c, best, moved) = (trial, f, true);
                }
            }
        }
        if !moved {
            step *= 0.5;
        }
    }
    c
}

/// A capsule along `z` (segment `|z| ≤ half_length`, radius `radius`): spheres on the
/// segment, spaced so that each, of radius `√(ρ² + (s/2)²)`, reaches at most
/// `protrusion` beyond the capsule.
pub fn cover_capsule(radius: f64, half_length: f64, protrusion: f64) -> Vec<Ball3> {
    let gap = 2.0 * ((radius + protrusion).powi(2) - radius * radius).sqrt();
    let n = ((2.0 * half_length / gap).ceil() as usize).max(1);
    let s = 2.0 * half_length / n as f64;
    let r = (radius * radius + 0.25 * s * s).sqrt();
    (0..n)
        .map(|i| Ball3 {
            centre: Vector3::new(0.0, 0.0, -half_length + s * (i as f64 + 0.5)),
            radius: r,
            protrusion: r - radius,
        })
        .chain([-half_length, half_length].map(|z| Ball3 {
            centre: Vector3::new(0.0, 0.0, z),
            radius,
            protrusion: 0.0,
        }))
        .collect()
}

/// `balls` without those inside another.
fn without_nested(balls: Vec<Ball3>) -> Vec<Ball3> {
    let keep: Vec<bool> = (0..balls.len())
        .map(|i| {
            !balls.iter().enumerate().any(|(j, b)| {
                j != i
                    && (balls[i].centre - b.centre).norm() + balls[i].radius <= b.radius
                    && (b.radius > balls[i].radius || j < i)
            })
        })
        .collect();
    balls
        .into_iter()
        .zip(keep)
        .filter_map(|(b, k)| k.then_some(b))
        .collect()
}
