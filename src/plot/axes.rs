//! Panels shared by the figures: a spatial chart with equal scales for a view, a plain
//! chart, obstacles, paths, start/goal markers, legends and the weight colour bar. Lines
//! and areas are clipped to the chart's rectangle, markers outside it are left out.

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::{
    Cartesian2d, ChartBuilder, ChartContext, Circle, DrawingArea, DrawingBackend, EmptyElement,
    PathElement, Polygon, Rectangle, SeriesLabelPosition, Text, TriangleMarker, BLACK, WHITE,
};
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{Color, RGBColor, ShapeStyle};

use super::clip::{clip_polygon, clip_polyline};
use super::render::Drawn;
use super::style::{
    fade, font, obstacle_fill, weight_colour, CAPTION, GOAL, LABEL, OBSTACLE_EDGE, START,
};
use super::view::{convex_hull, Bounds, View, P2};
use crate::api::Scene;

/// A 2-D chart with `f64` axes.
pub(crate) type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// What building a chart returns.
type Built<'a, DB> = std::result::Result<
    Chart<'a, DB>,
    plotters::prelude::DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>,
>;

const MARGIN: u32 = 10;
const X_AREA: u32 = 44;
const Y_AREA: u32 = 66;

/// `area` below a caption of `text` (panel captions).
pub(crate) fn captioned<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
) -> std::result::Result<
    DrawingArea<DB, Shift>,
    plotters::prelude::DrawingAreaErrorKind<DB::ErrorType>,
> {
    area.titled(text, font(CAPTION))
}

/// The light and bold grid colours.
pub(crate) fn mesh_colours() -> (RGBColor, RGBColor) {
    (RGBColor(238, 238, 238), RGBColor(212, 212, 212))
}

/// A chart over `bounds` (widened so both axes share one scale) with the view's axis
/// labels and a light grid.
pub(crate) fn spatial<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    view: &View,
    bounds: Bounds,
) -> Built<'a, DB> {
    let (w, h) = area.dim_in_pixel();
    let b = bounds.equal_aspect(
        w.saturating_sub(2 * MARGIN + Y_AREA),
        h.saturating_sub(2 * MARGIN + X_AREA),
    );
    plain(area, b.x, b.y, view.x_label, view.y_label)
}

/// A chart over the given ranges (each must have `lo < hi`) with axis descriptions.
pub(crate) fn plain<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    x: (f64, f64),
    y: (f64, f64),
    x_desc: &str,
    y_desc: &str,
) -> Built<'a, DB> {
    let mut chart = ChartBuilder::on(area)
        .margin(MARGIN)
        .x_label_area_size(X_AREA)
        .y_label_area_size(Y_AREA)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)?;
    let (light, bold) = mesh_colours();
    let (fx, fy) = (|v: &f64| tick(*v, x.1 - x.0), |v: &f64| tick(*v, y.1 - y.0));
    chart
        .configure_mesh()
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style(font(LABEL))
        .axis_desc_style(font(LABEL))
        .light_line_style(light)
        .bold_line_style(bold)
        .x_labels(7)
        .y_labels(7)
        .draw()?;
    Ok(chart)
}

/// A tick label on an axis spanning `span`: enough decimals for ticks about `span / 8`
/// apart, trailing zeros dropped, and never `-0`.
pub(crate) fn tick(v: f64, span: f64) -> String {
    let digits = if span > 0.0 && span.is_finite() {
        ((-(span / 8.0).log10()).ceil() + 1.0).clamp(0.0, 9.0) as usize
    } else {
        2
    };
    let mut s = format!("{v:.digits$}");
    if s.contains('.') {
        s.truncate(s.trim_end_matches('0').trim_end_matches('.').len());
    }
    if s.trim_start_matches('-').chars().all(|c| c == '0') {
        s = "0".into();
    }
    s
}

/// The rectangle a chart shows, in data coordinates.
pub(crate) fn shown<DB: DrawingBackend>(chart: &Chart<'_, DB>) -> Bounds {
    let area = chart.plotting_area();
    let (x, y) = (area.get_x_range(), area.get_y_range());
    Bounds {
        x: (x.start, x.end),
        y: (y.start, y.end),
    }
}

/// The outlines of the scene's obstacles, filled translucent.
pub(crate) fn obstacles<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    view: &View,
    scene: &Scene,
) -> Drawn<DB> {
    let rect = shown(chart);
    for o in scene.obstacles() {
        let outline = view.outline(o);
        if outline.len() < 3 {
            continue;
        }
        let mut closed = outline.clone();
        closed.push(outline[0]);
        let fill = clip_polygon(&outline, &rect);
        if fill.len() >= 3 {
            chart.draw_series(std::iter::once(Polygon::new(fill, obstacle_fill())))?;
        }
        chart.draw_series(
            clip_polyline(&closed, &rect)
                .into_iter()
                .map(|piece| PathElement::new(piece, OBSTACLE_EDGE.stroke_width(2))),
        )?;
    }
    Ok(())
}

/// A path as a polyline clipped to the chart (one piece per stretch inside), with a
/// legend entry when `label` is given.
pub(crate) fn path<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    points: Vec<P2>,
    style: ShapeStyle,
    label: Option<&str>,
) -> Drawn<DB> {
    let pieces = clip_polyline(&points, &shown(chart));
    let anno = chart.draw_series(
        pieces
            .into_iter()
            .map(|piece| PathElement::new(piece, style)),
    )?;
    if let Some(label) = label {
        anno.label(label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], style));
    }
    Ok(())
}

/// A ±1σ tube: the convex hulls of consecutive states' ellipses (so the tube has no
/// gaps where the mean moves more than σ along itself between states), in an opaque tint
/// of `colour` (so the overlaps do not darken), with a legend entry when `label` is given.
pub(crate) fn tube<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    ellipses: &[Vec<P2>],
    colour: RGBColor,
    label: Option<&str>,
) -> Drawn<DB> {
    let tint = fade(colour, 0.1);
    let rect = shown(chart);
    let pieces: Vec<Vec<P2>> = if ellipses.len() == 1 {
        vec![convex_hull(ellipses[0].clone())]
    } else {
        ellipses
            .windows(2)
            .map(|w| convex_hull(w[0].iter().chain(&w[1]).copied().collect()))
            .collect()
    };
    let anno = chart.draw_series(
        pieces
            .into_iter()
            .map(|p| clip_polygon(&p, &rect))
            .filter(|p| p.len() >= 3)
            .map(|p| Polygon::new(p, tint.filled())),
    )?;
    if let Some(label) = label {
        anno.label(label)
            .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 22, y + 6)], tint.filled()));
    }
    Ok(())
}

/// A start marker (green disc) at each point; legend entry `start` when `legend`.
pub(crate) fn starts<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    points: &[P2],
    legend: bool,
) -> Drawn<DB> {
    let rect = shown(chart);
    let anno = chart.draw_series(
        points
            .iter()
            .filter(|p| rect.contains(**p))
            .map(|p| Circle::new(*p, 7, START.filled())),
    )?;
    if legend && !points.is_empty() {
        anno.label("start")
            .legend(|(x, y)| Circle::new((x + 11, y), 6, START.filled()));
    }
    Ok(())
}

/// A goal marker (red triangle) at each point; legend entry `goal` when `legend`.
pub(crate) fn goals<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    points: &[P2],
    legend: bool,
) -> Drawn<DB> {
    let rect = shown(chart);
    let anno = chart.draw_series(
        points
            .iter()
            .filter(|p| rect.contains(**p))
            .map(|p| TriangleMarker::new(*p, 9, GOAL.filled())),
    )?;
    if legend && !points.is_empty() {
        anno.label("goal")
            .legend(|(x, y)| TriangleMarker::new((x + 11, y), 8, GOAL.filled()));
    }
    Ok(())
}

/// The legend of the labelled series, in the corner `position`.
pub(crate) fn legend<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    position: SeriesLabelPosition,
) -> Drawn<DB> {
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .label_font(font(LABEL))
        .draw()
}

/// A vertical colour bar of the weight scale from 0 (bottom) to 1 (top), captioned
/// `label`, ticks on its right.
pub(crate) fn colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    label: &str,
) -> Drawn<DB> {
    let (_, h) = area.dim_in_pixel();
    let area = area.margin(h / 6, h / 6, 16, 0);
    let area = area.titled(label, font(LABEL))?;
    let mut chart = ChartBuilder::on(&area)
        .margin_right(56)
        .margin_top(8)
        .build_cartesian_2d(0.0..1.0, 0.0..1.0)?;
    const BANDS: usize = 64;
    chart.draw_series((0..BANDS).map(|k| {
        let (lo, hi) = (k as f64 / BANDS as f64, (k + 1) as f64 / BANDS as f64);
        Rectangle::new(
            [(0.0, lo), (1.0, hi)],
            weight_colour(0.5 * (lo + hi)).filled(),
        )
    }))?;
    chart.draw_series(std::iter::once(Rectangle::new(
        [(0.0, 0.0), (1.0, 1.0)],
        BLACK.mix(0.6),
    )))?;
    chart.draw_series((0..=4).map(|k| {
        let v = k as f64 / 4.0;
        EmptyElement::at((1.0, v))
            + PathElement::new(vec![(0, 0), (6, 0)], BLACK.mix(0.6))
            + Text::new(
                tick(v, 1.0),
                (10, 0),
                font(LABEL).pos(Pos::new(HPos::Left, VPos::Center)),
            )
    }))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::tick;

    #[test]
    fn ticks_are_short_and_never_negative_zero() {
        assert_eq!(tick(-1e-17, 0.8), "0");
        assert_eq!(tick(-0.0, 0.8), "0");
        assert_eq!(tick(0.2, 0.8), "0.2");
        assert_eq!(tick(-0.45, 0.8), "-0.45");
        assert_eq!(tick(0.0125, 0.05), "0.0125");
        assert_eq!(tick(120.0, 600.0), "120");
        assert_eq!(tick(1.5, f64::NAN), "1.5");
    }
}
