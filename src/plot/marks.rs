//! Marks on a reproduced path besides the path itself: the certified point where it comes
//! closest to an obstacle, and the via-points of its case.

use plotters::prelude::{
    Circle, DrawingBackend, EmptyElement, PathElement, Polygon, Rectangle, Text, WHITE,
};
use plotters::style::{Color, RGBColor};

use super::axes::{shown, Chart};
use super::render::Drawn;
use super::style::{font, LABEL};
use super::view::{View, P2};
use crate::api::certificate::ClosestPoint;
use crate::api::nalgebra::Vector3;
use crate::api::PointBody;

/// Colour of via-point markers (shared by every path of a case).
const VIA: RGBColor = RGBColor(40, 40, 40);

/// What a figure marks on one reproduced path besides the path; `Marks::default()`
/// marks nothing.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Marks {
    /// Where the path comes closest to an obstacle, as certified
    /// (`clamp::api::certificate::certify_clearance(..)?.map(|c| c.closest)`): a ring
    /// in the path's colour at its `centre`, labelled with its `clearance` in mm. For an
    /// arm the centre is that of the body sphere that comes closest, which may lie off
    /// the hand's path.
    pub closest: Option<ClosestPoint>,
    /// The via-points of the path's case, `(t, position)` with the position 3-D (or 2-D,
    /// in `z = 0`): a hollow diamond each, labelled with its time. Via-points that
    /// several paths of a figure share are drawn once.
    pub via: Vec<(f64, Vec<f64>)>,
}

impl Marks {
    /// Every point the marks put on a figure (3-D), for its bounds.
    pub(crate) fn points(&self) -> impl Iterator<Item = Vector3<f64>> + '_ {
        self.closest
            .iter()
            .map(|c| Vector3::from(c.centre))
            .chain(self.via.iter().map(|(_, p)| PointBody::point(p)))
    }
}

/// The label of a clearance `c` (m) in millimetres, e.g. `12.5 mm`.
pub(crate) fn clearance_label(c: f64) -> String {
    let mm = c * 1e3;
    if mm.abs() < 0.05 {
        "0.0 mm".into()
    } else {
        format!("{mm:.1} mm")
    }
}

/// The closest-point ring of each path (`colours[k]` the colour of path `k`), with a
/// legend entry when `legend` and any is drawn. Labels of different paths are stacked so
/// that nearby points stay readable.
pub(crate) fn closest_points<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    view: &View,
    marks: &[(&Marks, RGBColor)],
    legend: bool,
) -> Drawn<DB> {
    let rect = shown(chart);
    let rings: Vec<(P2, &RGBColor, String, i32)> = marks
        .iter()
        .enumerate()
        .filter_map(|(k, (m, colour))| {
            let c = m.closest.as_ref()?;
            let p = view.project(&Vector3::from(c.centre));
            rect.contains(p)
                .then(|| (p, colour, clearance_label(c.clearance), k as i32))
        })
        .collect();
    let any = !rings.is_empty();
    let anno = chart.draw_series(rings.into_iter().map(|(p, colour, label, k)| {
        let at = (12, -7 - 16 * k);
        EmptyElement::at(p)
            + Circle::new((0, 0), 9, colour.stroke_width(2))
            + Circle::new((0, 0), 2, colour.filled())
            + backing(&label, at)
            + Text::new(label, at, font(LABEL).color(colour))
    }))?;
    if legend && any {
        anno.label("closest point (clearance)")
            .legend(|(x, y)| Circle::new((x + 11, y), 7, RGBColor(90, 90, 90).stroke_width(2)));
    }
    Ok(())
}

/// The via-points of every path, each distinct `(t, position)` once, as hollow diamonds
/// labelled `t = …s`; a legend entry when `legend` and any is drawn.
pub(crate) fn via_points<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    view: &View,
    marks: &[&Marks],
    legend: bool,
) -> Drawn<DB> {
    let rect = shown(chart);
    let mut seen: Vec<(f64, Vector3<f64>)> = Vec::new();
    for (t, p) in marks.iter().flat_map(|m| &m.via) {
        let p = PointBody::point(p);
        if !seen.contains(&(*t, p)) {
            seen.push((*t, p));
        }
    }
    let shown_points: Vec<(f64, P2)> = seen
        .iter()
        .map(|(t, p)| (*t, view.project(p)))
        .filter(|(_, p)| rect.contains(*p))
        .collect();
    let any = !shown_points.is_empty();
    let anno = chart.draw_series(shown_points.into_iter().map(|(t, p)| {
        let (label, at) = (format!("t = {t:.2} s"), (11, 4));
        EmptyElement::at(p)
            + Polygon::new(diamond(8), WHITE.filled())
            + PathElement::new(closed(diamond(8)), VIA.stroke_width(2))
            + backing(&label, at)
            + Text::new(label, at, font(LABEL).color(&VIA))
    }))?;
    if legend && any {
        anno.label("via-point").legend(|(x, y)| {
            EmptyElement::at((x + 11, y))
                + PathElement::new(closed(diamond(7)), VIA.stroke_width(2))
        });
    }
    Ok(())
}

/// A translucent white box behind a label of `text` whose top left is at `at` (pixels
/// from the marker), so that the label reads over lines.
pub(crate) fn backing(text: &str, at: (i32, i32)) -> Rectangle<(i32, i32)> {
    // DejaVu Sans at LABEL px: about 0.52 em per character.
    let width = (0.52 * LABEL as f64 * text.chars().count() as f64).ceil() as i32;
    Rectangle::new(
        [
            (at.0 - 2, at.1 - 1),
            (at.0 + width + 2, at.1 + LABEL as i32 + 1),
        ],
        WHITE.mix(0.8).filled(),
    )
}

/// A diamond of half-diagonal `r` pixels about the origin.
fn diamond(r: i32) -> Vec<(i32, i32)> {
    vec![(0, -r), (r, 0), (0, r), (-r, 0)]
}

/// `points` with the first repeated at the end.
fn closed(mut points: Vec<(i32, i32)>) -> Vec<(i32, i32)> {
    if let Some(&p) = points.first() {
        points.push(p);
    }
    points
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clearances_read_in_millimetres() {
        assert_eq!(clearance_label(0.0123), "12.3 mm");
        assert_eq!(clearance_label(-0.0042), "-4.2 mm");
        assert_eq!(clearance_label(-1e-6), "0.0 mm");
        assert_eq!(clearance_label(0.25), "250.0 mm");
    }

    #[test]
    fn marks_list_their_points_in_3d() {
        let m = Marks {
            closest: None,
            via: vec![(1.0, vec![0.1, 0.2]), (2.0, vec![0.1, 0.2, 0.3])],
        };
        let pts: Vec<_> = m.points().collect();
        assert_eq!(
            pts,
            vec![Vector3::new(0.1, 0.2, 0.0), Vector3::new(0.1, 0.2, 0.3)]
        );
    }
}
