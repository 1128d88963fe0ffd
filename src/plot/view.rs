//! Orthographic views of 3-D scenes and paths: the projection onto a view's plane, the
//! outline of an obstacle in it, and the bounds that spatial panels show.

use crate::api::nalgebra::Vector3;
use crate::api::{Obstacle, Shape};

/// Points on a circle used for round outlines.
const ROUND: usize = 48;

/// A point in a view's plane.
pub(crate) type P2 = (f64, f64);

/// An orthographic view: the plane through `origin` spanned by the orthonormal axes `a`
/// (horizontal on the page) and `b` (vertical).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct View {
    /// Short name, e.g. `top view`.
    pub name: &'static str,
    /// Label of the horizontal axis.
    pub x_label: &'static str,
    /// Label of the vertical axis.
    pub y_label: &'static str,
    origin: Vector3<f64>,
    a: Vector3<f64>,
    b: Vector3<f64>,
}

impl View {
    /// Looking down: `x` to the right, `y` up.
    pub fn top() -> View {
        View {
            name: "top view",
            x_label: "x (m)",
            y_label: "y (m)",
            origin: Vector3::zeros(),
            a: Vector3::x(),
            b: Vector3::y(),
        }
    }

    /// From the side: `x` or `y` (`along_y`) to the right, `z` up.
    pub fn side(along_y: bool) -> View {
        View {
            name: "side view",
            x_label: if along_y { "y (m)" } else { "x (m)" },
            y_label: "z (m)",
            origin: Vector3::zeros(),
            a: if along_y { Vector3::y() } else { Vector3::x() },
            b: Vector3::z(),
        }
    }

    /// The plane of the world axes `a` and `b` (0: x, 1: y, 2: z), named `name`: e.g.
    /// `View::axes("x–z", 0, 2)` looks along `y` with `x` to the right and `z` up.
    pub fn axes(name: &'static str, a: usize, b: usize) -> View {
        const LABELS: [&str; 3] = ["x (m)", "y (m)", "z (m)"];
        let unit = |k: usize| {
            let mut v = Vector3::zeros();
            v[k] = 1.0;
            v
        };
        View {
            name,
            x_label: LABELS[a],
            y_label: LABELS[b],
            origin: Vector3::zeros(),
            a: unit(a),
            b: unit(b),
        }
    }

    /// The side view over the horizontal axis along which `points` spread more.
    pub fn side_for(points: &[Vector3<f64>]) -> View {
        let spread = |k: usize| {
            let (lo, hi) = points
                .iter()
                .map(|p| p[k])
                .filter(|v| v.is_finite())
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                    (lo.min(v), hi.max(v))
                });
            if hi >= lo {
                hi - lo
            } else {
                0.0
            }
        };
        View::side(spread(1) > spread(0))
    }

    /// The views of a spatial figure over `points`: the top view, and beside it the side
    /// view of [`View::side_for`] unless the data is `planar` (2-D, all in `z = 0`).
    pub fn pair(points: &[Vector3<f64>], planar: bool) -> Vec<View> {
        if planar {
            vec![View::top()]
        } else {
            vec![View::top(), View::side_for(points)]
        }
    }

    /// Height over the horizontal distance from `from` in the direction of `to`; the
    /// plain side view (over `x`) when `to` lies straight above or below `from`.
    pub fn along(from: &Vector3<f64>, to: &Vector3<f64>) -> View {
        let h = Vector3::new(to.x - from.x, to.y - from.y, 0.0);
        if h.norm().is_nan() || h.norm() <= 1e-9 {
            return View::side(false);
        }
        View {
            name: "side view",
            x_label: "horizontal distance from the start (m)",
            y_label: "z (m)",
            origin: Vector3::new(from.x, from.y, 0.0),
            a: h.normalize(),
            b: Vector3::z(),
        }
    }

    /// The view-plane coordinates of a point.
    pub fn project(&self, p: &Vector3<f64>) -> P2 {
        let r = p - self.origin;
        (r.dot(&self.a), r.dot(&self.b))
    }

    /// The projected 2×2 covariance `[aᵀCa, aᵀCb, bᵀCb]` of a 3×3 position covariance.
    pub fn project_cov(&self, c: &crate::api::nalgebra::Matrix3<f64>) -> [f64; 3] {
        [
            self.a.dot(&(c * self.a)),
            self.a.dot(&(c * self.b)),
            self.b.dot(&(c * self.b)),
        ]
    }

    /// The outline of an obstacle in this view: the convex hull of its projection
    /// (exact for boxes, round shapes sampled at [`ROUND`] points).
    pub fn outline(&self, o: &Obstacle) -> Vec<P2> {
        let rot = o.rotation();
        let c = o.position();
        let at = |local: Vector3<f64>| self.project(&(c + rot * local));
        let mut pts = Vec::new();
        // A circle of radius `r` in the view plane about the projection of a local point.
        let disc = |pts: &mut Vec<P2>, local: Vector3<f64>, r: f64| {
            let (x, y) = at(local);
            for k in 0..ROUND {
                let t = std::f64::consts::TAU * k as f64 / ROUND as f64;
                pts.push((x + r * t.cos(), y + r * t.sin()));
            }
        };
        match *o.shape() {
            Shape::Sphere { radius } => disc(&mut pts, Vector3::zeros(), radius),
            Shape::Box { size } => {
                let h = Vector3::from(size) * 0.5;
                for k in 0..8 {
                    let s = |bit: usize| if k & bit == 0 { -1.0 } else { 1.0 };
                    pts.push(at(Vector3::new(s(1) * h.x, s(2) * h.y, s(4) * h.z)));
                }
            }
            Shape::Cylinder { radius, length } => {
                for z in [-0.5 * length, 0.5 * length] {
                    for k in 0..ROUND {
                        let t = std::f64::consts::TAU * k as f64 / ROUND as f64;
                        pts.push(at(Vector3::new(radius * t.cos(), radius * t.sin(), z)));
                    }
                }
            }
            Shape::Capsule { radius, length } => {
                for z in [-0.5 * length, 0.5 * length] {
                    disc(&mut pts, Vector3::new(0.0, 0.0, z), radius);
                }
            }
        }
        convex_hull(pts)
    }
}

/// How far paths may carry a panel's bounds past its anchors: this fraction of the
/// anchors' larger span on each side. What lies further is clipped at the border.
pub(crate) const REACH: f64 = 0.5;

/// The bounds of `points` and of the outlines of the scene's obstacles in `view`,
/// padded by 5% and at least 5 cm wide.
pub(crate) fn bounds(
    view: &View,
    points: impl IntoIterator<Item = P2>,
    scene: &crate::api::Scene,
) -> Bounds {
    robust_bounds(view, points, std::iter::empty(), scene)
}

/// The bounds of a panel that shows the `anchors` (markers, demonstrations, a prior)
/// and the scene's obstacles whole, and the `paths` (reproductions) as far as they stay
/// within [`REACH`] of the anchors' larger span beyond them: a reproduction that dives
/// a metre away widens the panel by that much at most, and is clipped at its border
/// instead of squashing the room. Without anchors or obstacles, the paths' whole extent.
/// Padded by 5% and at least 5 cm wide.
pub(crate) fn robust_bounds(
    view: &View,
    anchors: impl IntoIterator<Item = P2>,
    paths: impl IntoIterator<Item = P2>,
    scene: &crate::api::Scene,
) -> Bounds {
    let mut b = Bounds::empty();
    b.include_all(anchors);
    for o in scene.obstacles() {
        b.include_all(view.outline(o));
    }
    let cap = (!b.is_empty()).then(|| {
        let a = b.padded(0.0, 0.05);
        let reach = REACH * (a.x.1 - a.x.0).max(a.y.1 - a.y.0);
        Bounds {
            x: (a.x.0 - reach, a.x.1 + reach),
            y: (a.y.0 - reach, a.y.1 + reach),
        }
    });
    for p in paths {
        b.include(cap.map_or(p, |c| c.clamp(p)));
    }
    b.padded(0.05, 0.05)
}

/// The convex hull of `points`, counter-clockwise, without repeating the first point
/// (Andrew's monotone chain). Non-finite points are dropped.
pub(crate) fn convex_hull(mut points: Vec<P2>) -> Vec<P2> {
    points.retain(|p| p.0.is_finite() && p.1.is_finite());
    points.sort_by(|p, q| p.0.total_cmp(&q.0).then(p.1.total_cmp(&q.1)));
    points.dedup();
    if points.len() < 3 {
        return points;
    }
    let cross = |o: P2, a: P2, b: P2| (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0);
    let mut hull: Vec<P2> = Vec::with_capacity(2 * points.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &P2>> = if pass == 0 {
            Box::new(points.iter())
        } else {
            Box::new(points.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

/// A rectangle of the view plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Bounds {
    /// Horizontal range.
    pub x: (f64, f64),
    /// Vertical range.
    pub y: (f64, f64),
}

impl Bounds {
    /// Nothing yet.
    pub fn empty() -> Bounds {
        Bounds {
            x: (f64::INFINITY, f64::NEG_INFINITY),
            y: (f64::INFINITY, f64::NEG_INFINITY),
        }
    }

    /// Whether no point has been included.
    pub fn is_empty(&self) -> bool {
        self.x.0 > self.x.1 || self.y.0 > self.y.1
    }

    /// Whether `p` lies within (borders included).
    pub fn contains(&self, p: P2) -> bool {
        p.0 >= self.x.0 && p.0 <= self.x.1 && p.1 >= self.y.0 && p.1 <= self.y.1
    }

    /// `p` moved to the nearest point within (NaN stays NaN).
    pub fn clamp(&self, p: P2) -> P2 {
        (p.0.clamp(self.x.0, self.x.1), p.1.clamp(self.y.0, self.y.1))
    }

    /// Grow to hold `p` (non-finite points are ignored).
    pub fn include(&mut self, p: P2) {
        if p.0.is_finite() && p.1.is_finite() {
            self.x = (self.x.0.min(p.0), self.x.1.max(p.0));
            self.y = (self.y.0.min(p.1), self.y.1.max(p.1));
        }
    }

    /// Grow to hold every point.
    pub fn include_all(&mut self, points: impl IntoIterator<Item = P2>) {
        for p in points {
            self.include(p);
        }
    }

    /// Padded by `frac` of the larger span on every side, with a range of at least
    /// `min_span` along each axis (empty bounds become `±min_span/2` about 0).
    pub fn padded(self, frac: f64, min_span: f64) -> Bounds {
        let fix = |(lo, hi): (f64, f64)| {
            if lo > hi {
                (-0.5 * min_span, 0.5 * min_span)
            } else if hi - lo < min_span {
                let c = 0.5 * (lo + hi);
                (c - 0.5 * min_span, c + 0.5 * min_span)
            } else {
                (lo, hi)
            }
        };
        let (x, y) = (fix(self.x), fix(self.y));
        let pad = frac * (x.1 - x.0).max(y.1 - y.0);
        Bounds {
            x: (x.0 - pad, x.1 + pad),
            y: (y.0 - pad, y.1 + pad),
        }
    }

    /// Widened along one axis so that a plot of `width × height` pixels shows both axes
    /// at the same scale (metres per pixel).
    pub fn equal_aspect(self, width: u32, height: u32) -> Bounds {
        let (w, h) = (f64::from(width.max(1)), f64::from(height.max(1)));
        let (sx, sy) = (self.x.1 - self.x.0, self.y.1 - self.y.0);
        let scale = (sx / w).max(sy / h);
        let grow = |(lo, hi): (f64, f64), span: f64| {
            let c = 0.5 * (lo + hi);
            (c - 0.5 * span, c + 0.5 * span)
        };
        Bounds {
            x: grow(self.x, scale * w),
            y: grow(self.y, scale * h),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn obstacle(shape: Shape, position: [f64; 3], rpy: [f64; 3]) -> Obstacle {
        Obstacle::new(None, shape, Vector3::from(position), Vector3::from(rpy))
            .expect("a valid obstacle")
    }

    fn extent(points: &[P2]) -> Bounds {
        let mut b = Bounds::empty();
        b.include_all(points.iter().copied());
        b
    }

    #[test]
    fn hull_of_a_square_with_inner_points_is_its_corners() {
        let pts = vec![
            (0.0, 0.0),
            (1.0, 0.0),
            (0.5, 0.5),
            (1.0, 1.0),
            (0.0, 1.0),
            (0.2, 0.9),
        ];
        let h = convex_hull(pts);
        assert_eq!(h, vec![(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]);
        assert_eq!(convex_hull(vec![(1.0, 1.0), (1.0, 1.0)]), vec![(1.0, 1.0)]);
        assert!(convex_hull(vec![(f64::NAN, 0.0)]).is_empty());
    }

    #[test]
    fn rotated_box_outline_is_a_rotated_rectangle() {
        // 0.2 × 0.1 × 0.4 box turned 90° about z: in the top view 0.1 wide, 0.2 tall.
        let o = obstacle(
            Shape::Box {
                size: [0.2, 0.1, 0.4],
            },
            [1.0, 2.0, 3.0],
            [0.0, 0.0, std::f64::consts::FRAC_PI_2],
        );
        let top = View::top().outline(&o);
        assert_eq!(top.len(), 4);
        let b = extent(&top);
        assert!((b.x.0 - 0.95).abs() < 1e-12 && (b.x.1 - 1.05).abs() < 1e-12);
        assert!((b.y.0 - 1.9).abs() < 1e-12 && (b.y.1 - 2.1).abs() < 1e-12);
        let side = extent(&View::side(false).outline(&o));
        assert!((side.y.0 - 2.8).abs() < 1e-12 && (side.y.1 - 3.2).abs() < 1e-12);
        // Turned 45°: the corners stick out to half the diagonal.
        let o = obstacle(
            Shape::Box {
                size: [1.0, 1.0, 1.0],
            },
            [0.0; 3],
            [0.0, 0.0, std::f64::consts::FRAC_PI_4],
        );
        let b = extent(&View::top().outline(&o));
        assert!((b.x.1 - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-12);
    }

    #[test]
    fn round_outlines_have_their_closed_form_extents() {
        let tol = 0.01; // sampled circles fall short of the true extent by < r(1 − cos(π/48))
        let s = obstacle(Shape::Sphere { radius: 0.3 }, [1.0, 0.0, 0.0], [0.0; 3]);
        let b = extent(&View::side(false).outline(&s));
        assert!((b.x.0 - 0.7).abs() < tol && (b.y.1 - 0.3).abs() < tol);
        // A cylinder along z seen from the side is a 2r × length rectangle.
        let c = obstacle(
            Shape::Cylinder {
                radius: 0.1,
                length: 0.5,
            },
            [0.0; 3],
            [0.0; 3],
        );
        let b = extent(&View::side(false).outline(&c));
        assert!((b.x.1 - 0.1).abs() < tol && (b.y.1 - 0.25).abs() < 1e-12);
        // A capsule lying along x (pitch 90°) seen from above: length + 2r long.
        let k = obstacle(
            Shape::Capsule {
                radius: 0.1,
                length: 0.4,
            },
            [0.0; 3],
            [0.0, std::f64::consts::FRAC_PI_2, 0.0],
        );
        let b = extent(&View::top().outline(&k));
        assert!((b.x.1 - 0.3).abs() < tol && (b.y.1 - 0.1).abs() < tol);
    }

    #[test]
    fn along_measures_horizontal_distance_from_the_start() {
        let v = View::along(&Vector3::new(1.0, 1.0, 0.5), &Vector3::new(4.0, 5.0, 0.0));
        let (s, z) = v.project(&Vector3::new(4.0, 5.0, 0.2));
        assert!((s - 5.0).abs() < 1e-12 && (z - 0.2).abs() < 1e-12);
        // Straight up: falls back to the side view over x.
        let v = View::along(&Vector3::zeros(), &Vector3::new(0.0, 0.0, 1.0));
        assert_eq!(v, View::side(false));
    }

    #[test]
    fn side_for_picks_the_wider_horizontal_axis() {
        let pts = [Vector3::new(0.0, 0.0, 0.0), Vector3::new(0.1, 1.0, 0.0)];
        assert_eq!(View::side_for(&pts).x_label, "y (m)");
        assert_eq!(View::side_for(&[]).x_label, "x (m)");
    }

    #[test]
    fn paths_widen_robust_bounds_only_within_reach_of_the_anchors() {
        let scene = crate::api::Scene::empty();
        let view = View::side(false);
        let anchors = [(0.0, 0.0), (1.0, 0.2)];
        // A path that dives to z = −1.93: the panel stops REACH · 1 m below the anchors.
        let dive = [(0.5, 0.1), (0.6, -1.93), (0.7, 0.1)];
        let b = robust_bounds(&view, anchors, dive, &scene);
        let pad = 0.05; // 5% of the larger span, x's 1 m
        assert!((b.y.0 - (-REACH - pad)).abs() < 1e-12, "{b:?}");
        assert!((b.x.0 - (-pad)).abs() < 1e-12 && (b.x.1 - (1.0 + pad)).abs() < 1e-12);
        // A small excursion is shown whole.
        let b = robust_bounds(&view, anchors, [(0.5, -0.1)], &scene);
        assert!((b.y.0 - (-0.1 - 0.05 * 1.0)).abs() < 1e-12, "{b:?}");
        // No anchors: the paths' whole extent.
        let b = robust_bounds(&view, [], dive, &scene);
        assert!(b.y.0 < -1.93 && b.contains((0.6, -1.93)));
        assert!(b.clamp((f64::NAN, 5.0)).0.is_nan() && !Bounds::empty().contains((0.0, 0.0)));
    }

    #[test]
    fn bounds_guard_degenerate_ranges_and_keep_equal_scales() {
        let b = Bounds::empty().padded(0.0, 0.1);
        assert_eq!(b.x, (-0.05, 0.05));
        let mut b = Bounds::empty();
        b.include((2.0, 3.0));
        b.include((f64::NAN, 1.0));
        let b = b.padded(0.0, 0.2);
        assert!((b.x.0 - 1.9).abs() < 1e-12 && (b.y.1 - 3.1).abs() < 1e-12);
        let mut b = Bounds::empty();
        b.include_all([(0.0, 0.0), (1.0, 0.1)]);
        let e = b.padded(0.0, 0.0).equal_aspect(400, 200);
        let (sx, sy) = (e.x.1 - e.x.0, e.y.1 - e.y.0);
        assert!((sx / 400.0 - sy / 200.0).abs() < 1e-12 && (sx - 1.0).abs() < 1e-12);
        assert!((0.5 * (e.y.0 + e.y.1) - 0.05).abs() < 1e-12);
    }
}
