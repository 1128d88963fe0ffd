//! The incremental prior after each update in small multiples (paper Figs. 7–8): height
//! over the horizontal distance along the final mean path, mean ± 1σ per panel.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::{DrawingArea, DrawingBackend};
use plotters::style::Color;

use super::axes::{captioned, obstacles, path, spatial, tube};
use super::render::{write_figure, Drawn, Figure};
use super::style::{font, palette, TITLE};
use super::tube::Spread;
use super::view::{Bounds, View};
use crate::api::{GaussMarkovPrior, Result, Scene};

/// Plot the prior after each update (`priors[k]`: after demo `k + 1`) as mean ± 1σ in one
/// small panel per update, into `<stem>.svg` and `<stem>.png`. The view is the height
/// over the horizontal distance from the final prior's mean start towards its mean end
/// (the top view for 2-D priors); all panels share its axes.
///
/// Panel `k` shows the obstacles of `scenes[k]` (the room demo `k + 1` was recorded in);
/// with fewer scenes than priors the last scene is used for the remaining panels, and no
/// scenes draws none.
pub fn incremental(
    stem: &Path,
    title: &str,
    priors: &[GaussMarkovPrior],
    scenes: &[&Scene],
) -> Result<()> {
    let spreads: Vec<Spread> = priors.iter().map(Spread::of).collect();
    let view = match (spreads.last(), priors.iter().all(|p| p.position_dim() < 3)) {
        (Some(s), false) => match (s.mean.first(), s.mean.last()) {
            (Some(a), Some(b)) => View::along(a, b),
            _ => View::side(false),
        },
        (Some(_), true) => View::top(),
        (None, _) => View::side(false),
    };
    write_figure(
        stem,
        &Incremental {
            title,
            spreads,
            scenes,
            view,
        },
    )
}

struct Incremental<'a> {
    title: &'a str,
    spreads: Vec<Spread>,
    scenes: &'a [&'a Scene],
    view: View,
}

/// Rows and columns for `n` panels on a 3:2 page.
fn grid(n: usize) -> (usize, usize) {
    let n = n.max(1);
    let cols = ((n as f64 * 1.5).sqrt().ceil() as usize).clamp(1, n);
    (n.div_ceil(cols), cols)
}

impl Incremental<'_> {
    fn scene(&self, k: usize) -> Option<&Scene> {
        self.scenes.get(k).or(self.scenes.last()).copied()
    }
}

impl Figure for Incremental<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn<DB> {
        let body = root.titled(self.title, font(TITLE))?;
        let view = &self.view;
        let tubes: Vec<_> = self.spreads.iter().map(|s| s.tube(view)).collect();
        let mut b = Bounds::empty();
        b.include_all(tubes.iter().flat_map(|t| t.1.iter().flatten().copied()));
        for k in 0..self.spreads.len() {
            for o in self.scene(k).map_or(&[][..], |s| s.obstacles()) {
                b.include_all(view.outline(o));
            }
        }
        let b = b.padded(0.05, 0.05);
        let (rows, cols) = grid(self.spreads.len());
        let panels = body.split_evenly((rows, cols));
        let empty = Scene::empty();
        for (k, ((mean, ellipses), area)) in tubes.iter().zip(&panels).enumerate() {
            let area = captioned(area, &format!("after demo {}", k + 1))?;
            let mut chart = spatial(&area, view, b)?;
            tube(&mut chart, ellipses, palette(0), None)?;
            obstacles(&mut chart, view, self.scene(k).unwrap_or(&empty))?;
            path(&mut chart, mean.clone(), palette(0).stroke_width(2), None)?;
        }
        if self.spreads.is_empty() {
            spatial(&panels[0], view, b)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_holds_every_panel_on_a_wide_page() {
        assert_eq!(grid(0), (1, 1));
        assert_eq!(grid(1), (1, 1));
        assert_eq!(grid(2), (1, 2));
        assert_eq!(grid(6), (2, 3));
        assert_eq!(grid(10), (3, 4));
        for n in 1..40 {
            let (r, c) = grid(n);
            assert!(r * c >= n && c >= r, "{n}: {r}×{c}");
        }
    }
}
