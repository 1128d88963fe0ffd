//! Clipping to a panel's rectangle, so that nothing is drawn outside the axes: segments
//! and polylines (Liang–Barsky) and convex or concave polygons (Sutherland–Hodgman).
//! The rectangle is closed: a point on its edge is inside.

use super::view::{Bounds, P2};

/// The part of the segment `a → b` inside `rect` (Liang–Barsky), `None` when no part is.
/// An end inside is returned exactly as given; a segment that only touches the
/// rectangle (at a corner, say) comes back as that one point twice. A segment with a
/// non-finite end is `None`.
pub(crate) fn clip_segment(a: P2, b: P2, rect: &Bounds) -> Option<(P2, P2)> {
    if ![a.0, a.1, b.0, b.1].iter().all(|v| v.is_finite()) {
        return None;
    }
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    // Each edge as (p, q): the segment is inside that edge where p·t ≤ q.
    for (p, q) in [
        (-dx, a.0 - rect.x.0),
        (dx, rect.x.1 - a.0),
        (-dy, a.1 - rect.y.0),
        (dy, rect.y.1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None; // parallel to this edge and outside it
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    let at = |t: f64| (a.0 + t * dx, a.1 + t * dy);
    let start = if t0 == 0.0 { a } else { at(t0) };
    let end = if t1 == 1.0 { b } else { at(t1) };
    Some((start, end))
}

/// The pieces of the polyline `points` inside `rect`, each of at least two points: a
/// polyline that leaves and comes back is split where it leaves. Non-finite points
/// break the line.
pub(crate) fn clip_polyline(points: &[P2], rect: &Bounds) -> Vec<Vec<P2>> {
    let mut pieces: Vec<Vec<P2>> = Vec::new();
    let mut current: Vec<P2> = Vec::new();
    let mut finish = |current: &mut Vec<P2>| {
        if current.len() >= 2 {
            pieces.push(std::mem::take(current));
        } else {
            current.clear();
        }
    };
    for w in points.windows(2) {
        match clip_segment(w[0], w[1], rect) {
            Some((p, q)) => {
                if current.last() != Some(&p) {
                    finish(&mut current);
                    current.push(p);
                }
                if q != p {
                    current.push(q);
                }
                // Left the rectangle at `q`: the next piece starts afresh.
                if q != w[1] {
                    finish(&mut current);
                }
            }
            None => finish(&mut current),
        }
    }
    finish(&mut current);
    pieces
}

/// The polygon `points` cut to `rect` (Sutherland–Hodgman against each edge in turn);
/// empty when nothing of it is inside. A concave polygon may come back with edges along
/// the rectangle's border joining its parts, which is what a filled area wants.
/// Non-finite points are dropped first.
pub(crate) fn clip_polygon(points: &[P2], rect: &Bounds) -> Vec<P2> {
    let mut poly: Vec<P2> = points
        .iter()
        .copied()
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .collect();
    // Each edge: which coordinate (0: x, 1: y), the limit, and whether inside is above it.
    let edges = [
        (0, rect.x.0, true),
        (0, rect.x.1, false),
        (1, rect.y.0, true),
        (1, rect.y.1, false),
    ];
    for (axis, limit, above) in edges {
        if poly.is_empty() {
            break;
        }
        let coord = |p: &P2| if axis == 0 { p.0 } else { p.1 };
        let inside = |p: &P2| {
            if above {
                coord(p) >= limit
            } else {
                coord(p) <= limit
            }
        };
        let cross = |a: &P2, b: &P2| {
            let t = (limit - coord(a)) / (coord(b) - coord(a));
            let p = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
            // On the edge exactly, whatever the rounding.
            if axis == 0 {
                (limit, p.1)
            } else {
                (p.0, limit)
            }
        };
        let mut out = Vec::with_capacity(poly.len() + 4);
        for (k, b) in poly.iter().enumerate() {
            let a = &poly[(k + poly.len() - 1) % poly.len()];
            match (inside(a), inside(b)) {
                (true, true) => out.push(*b),
                (true, false) => out.push(cross(a, b)),
                (false, true) => {
                    out.push(cross(a, b));
                    out.push(*b);
                }
                (false, false) => {}
            }
        }
        poly = out;
    }
    poly.dedup();
    if poly.len() > 1 && poly.first() == poly.last() {
        poly.pop();
    }
    poly
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The unit square.
    fn unit() -> Bounds {
        Bounds {
            x: (0.0, 1.0),
            y: (0.0, 1.0),
        }
    }

    fn close(a: P2, b: P2) -> bool {
        (a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12
    }

    #[test]
    fn a_segment_inside_is_returned_exactly() {
        let (a, b) = ((0.1, 0.2), (0.9, 0.7));
        assert_eq!(clip_segment(a, b, &unit()), Some((a, b)));
        // On the border counts as inside.
        assert_eq!(
            clip_segment((0.0, 0.0), (1.0, 0.0), &unit()),
            Some(((0.0, 0.0), (1.0, 0.0)))
        );
    }

    #[test]
    fn a_crossing_segment_is_cut_at_the_edges() {
        // Leaves through the bottom edge.
        let (p, q) = clip_segment((0.5, 0.5), (0.5, -3.0), &unit()).unwrap();
        assert_eq!(p, (0.5, 0.5));
        assert!(close(q, (0.5, 0.0)), "{q:?}");
        // Crosses the whole square diagonally from outside to outside.
        let (p, q) = clip_segment((-1.0, -1.0), (2.0, 2.0), &unit()).unwrap();
        assert!(close(p, (0.0, 0.0)) && close(q, (1.0, 1.0)), "{p:?} {q:?}");
        // Enters through the left edge, ends inside.
        let (p, q) = clip_segment((-1.0, 0.5), (0.5, 0.5), &unit()).unwrap();
        assert!(close(p, (0.0, 0.5)) && q == (0.5, 0.5));
    }

    #[test]
    fn a_segment_outside_is_none() {
        let r = unit();
        assert_eq!(clip_segment((2.0, 0.0), (3.0, 1.0), &r), None); // beside
        assert_eq!(clip_segment((0.2, 1.5), (0.8, 1.5), &r), None); // parallel, above
        assert_eq!(clip_segment((1.5, 0.0), (2.5, 1.0), &r), None); // crosses the edge's line only
        assert_eq!(clip_segment((-0.5, 0.8), (0.2, 1.5), &r), None); // cuts past the corner
        assert_eq!(clip_segment((f64::NAN, 0.5), (0.5, 0.5), &r), None);
        assert_eq!(clip_segment((0.5, 0.5), (f64::INFINITY, 0.5), &r), None);
    }

    #[test]
    fn a_segment_touching_a_corner_is_that_point() {
        let (p, q) = clip_segment((-1.0, 1.0), (1.0, -1.0), &unit()).unwrap();
        assert!(close(p, (0.0, 0.0)) && close(q, (0.0, 0.0)), "{p:?} {q:?}");
        let (p, q) = clip_segment((0.5, -0.5), (1.5, 0.5), &unit()).unwrap();
        assert!(close(p, (1.0, 0.0)) && close(q, (1.0, 0.0)), "{p:?} {q:?}");
        // Through the corner (1, 1) from outside to outside.
        let (p, q) = clip_segment((0.5, 1.5), (1.5, 0.5), &unit()).unwrap();
        assert!(close(p, (1.0, 1.0)) && close(q, (1.0, 1.0)), "{p:?} {q:?}");
        // Ending on a corner from inside.
        assert_eq!(
            clip_segment((0.5, 0.5), (1.0, 1.0), &unit()),
            Some(((0.5, 0.5), (1.0, 1.0)))
        );
    }

    #[test]
    fn a_polyline_that_leaves_and_returns_is_split() {
        let pts = [(0.1, 0.5), (0.3, 0.5), (0.5, -2.0), (0.7, 0.5), (0.9, 0.5)];
        let pieces = clip_polyline(&pts, &unit());
        assert_eq!(pieces.len(), 2, "{pieces:?}");
        assert_eq!(pieces[0][..2], [(0.1, 0.5), (0.3, 0.5)]);
        assert!(close(*pieces[0].last().unwrap(), (0.34, 0.0)));
        assert!(close(pieces[1][0], (0.66, 0.0)));
        assert_eq!(pieces[1][1..], [(0.7, 0.5), (0.9, 0.5)]);
        for p in pieces.iter().flatten() {
            assert!((0.0..=1.0).contains(&p.0) && (0.0..=1.0).contains(&p.1));
        }
        // Inside whole: unchanged. Outside whole, a single point, a NaN: nothing or split.
        let inside = [(0.1, 0.1), (0.5, 0.9), (0.9, 0.1)];
        assert_eq!(clip_polyline(&inside, &unit()), vec![inside.to_vec()]);
        assert!(clip_polyline(&[(2.0, 2.0), (3.0, 3.0)], &unit()).is_empty());
        assert!(clip_polyline(&[(0.5, 0.5)], &unit()).is_empty());
        let broken = [
            (0.1, 0.1),
            (0.2, 0.2),
            (f64::NAN, 0.0),
            (0.3, 0.3),
            (0.4, 0.4),
        ];
        assert_eq!(clip_polyline(&broken, &unit()).len(), 2);
    }

    #[test]
    fn polygons_are_cut_to_the_rectangle() {
        // A square overhanging the right edge: a rectangle up to it.
        let sq = [(0.5, 0.2), (1.5, 0.2), (1.5, 0.8), (0.5, 0.8)];
        let c = clip_polygon(&sq, &unit());
        assert_eq!(c.len(), 4, "{c:?}");
        assert!(c.iter().all(|p| p.0 <= 1.0 && p.0 >= 0.5));
        assert!(c.contains(&(1.0, 0.2)) && c.contains(&(1.0, 0.8)));
        // Inside: unchanged; outside: empty; covering the rectangle: the rectangle.
        let inner = [(0.2, 0.2), (0.8, 0.2), (0.5, 0.8)];
        assert_eq!(clip_polygon(&inner, &unit()), inner.to_vec());
        assert!(clip_polygon(&[(2.0, 2.0), (3.0, 2.0), (3.0, 3.0)], &unit()).is_empty());
        let big = [(-1.0, -1.0), (2.0, -1.0), (2.0, 2.0), (-1.0, 2.0)];
        let c = clip_polygon(&big, &unit());
        assert_eq!(c.len(), 4);
        for corner in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
            assert!(c.contains(&corner), "{c:?}");
        }
    }
}
