//! Colours, line widths and text sizes shared by every plot.

use plotters::style::{Color, FontFamily, RGBAColor, RGBColor, TextStyle};

/// Size of every figure in pixels (PNG) and SVG user units.
pub(crate) const SIZE: (u32, u32) = (1200, 800);

/// Text size of figure titles.
pub(crate) const TITLE: u32 = 26;
/// Text size of panel captions.
pub(crate) const CAPTION: u32 = 18;
/// Text size of tick labels and axis descriptions.
pub(crate) const LABEL: u32 = 14;

/// Colour of demonstrations drawn as background.
pub(crate) const DEMO_GREY: RGBColor = RGBColor(175, 175, 175);
/// Outline colour of obstacles.
pub(crate) const OBSTACLE_EDGE: RGBColor = RGBColor(150, 60, 45);
/// Start markers.
pub(crate) const START: RGBColor = RGBColor(20, 140, 60);
/// Goal markers.
pub(crate) const GOAL: RGBColor = RGBColor(200, 30, 30);

/// Fill of obstacles: translucent, so paths behind them stay visible.
pub(crate) fn obstacle_fill() -> RGBAColor {
    RGBColor(225, 120, 95).mix(0.35)
}

/// The sans-serif text style of `size` pixels (the embedded DejaVu Sans in PNGs).
pub(crate) fn font(size: u32) -> TextStyle<'static> {
    TextStyle::from((FontFamily::SansSerif, size))
}

/// Colours that tell series apart (the Tableau 10 palette), cycled.
pub(crate) fn palette(k: usize) -> RGBColor {
    const P: [RGBColor; 10] = [
        RGBColor(31, 119, 180),
        RGBColor(255, 127, 14),
        RGBColor(44, 160, 44),
        RGBColor(214, 39, 40),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
        RGBColor(127, 127, 127),
        RGBColor(188, 189, 34),
        RGBColor(23, 190, 207),
    ];
    P[k % P.len()]
}

/// The colour of weight `w` ∈ [0, 1] (clamped; NaN as 0) on a viridis-like scale: dark
/// purple at 0, green at ½, yellow at 1.
pub(crate) fn weight_colour(w: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let w = if w.is_nan() { 0.0 } else { w.clamp(0.0, 1.0) };
    let s = w * (STOPS.len() - 1) as f64;
    let k = (s.floor() as usize).min(STOPS.len() - 2);
    let f = s - k as f64;
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    let mix = |x: f64, y: f64| (x + f * (y - x)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// A colour from light to full `base` as `f` goes from 0 to 1 (for sequences in time).
pub(crate) fn fade(base: RGBColor, f: f64) -> RGBColor {
    let f = if f.is_nan() { 1.0 } else { f.clamp(0.0, 1.0) };
    let t = 0.75 * (1.0 - f);
    let mix = |c: u8| (f64::from(c) + t * (255.0 - f64::from(c))).round() as u8;
    RGBColor(mix(base.0), mix(base.1), mix(base.2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weight_scale_hits_its_stops_and_clamps() {
        assert_eq!(weight_colour(0.0), RGBColor(68, 1, 84));
        assert_eq!(weight_colour(1.0), RGBColor(253, 231, 37));
        assert_eq!(weight_colour(0.5), RGBColor(33, 145, 140));
        assert_eq!(weight_colour(-3.0), weight_colour(0.0));
        assert_eq!(weight_colour(7.0), weight_colour(1.0));
        assert_eq!(weight_colour(f64::NAN), weight_colour(0.0));
    }

    #[test]
    fn fade_runs_from_light_to_the_base() {
        let c = RGBColor(0, 100, 200);
        assert_eq!(fade(c, 1.0), c);
        let l = fade(c, 0.0);
        assert!(l.0 > 150 && l.1 > 150 && l.2 > 200);
        assert_eq!(palette(10), palette(0));
    }
}
