//! Priors side by side as mean ± 1σ tubes over the demonstrations (paper Fig. 4), the
//! tube the union of every state's 1σ ellipse:
//! one column per prior (e.g. weighted, unweighted), a row per view.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::{DrawingArea, DrawingBackend, SeriesLabelPosition};
use plotters::style::Color;

use super::axes::{captioned, legend, obstacles, path, spatial, tube};
use super::demos::{planar, positions};
use super::render::{write_figure, Drawn, Figure};
use super::style::{font, palette, DEMO_GREY, TITLE};
use super::tube::Spread;
use super::view::{bounds, View, P2};
use crate::api::{GaussMarkovPrior, Result, Scene, Trajectory};

/// Plot each named prior's mean rollout with its ±1σ tube (the union of the 1σ ellipses
/// of every state's rolled-out position covariance, projected into the view), over the `demos` in light grey and the scene's
/// obstacles, into `<stem>.svg` and `<stem>.png`. Priors are columns, the top and side
/// views rows (only the top view for 2-D data); every panel of a row has the same axes.
pub fn priors(
    stem: &Path,
    title: &str,
    priors: &[(&str, &GaussMarkovPrior)],
    scene: &Scene,
    demos: &[Trajectory],
) -> Result<()> {
    let spreads = priors
        .iter()
        .map(|(name, p)| (*name, Spread::of(p), p.position_dim() < 3))
        .collect();
    write_figure(
        stem,
        &Priors {
            title,
            spreads,
            scene,
            demos,
        },
    )
}

struct Priors<'a> {
    title: &'a str,
    /// Name, rollout, whether 2-D.
    spreads: Vec<(&'a str, Spread, bool)>,
    scene: &'a Scene,
    demos: &'a [Trajectory],
}

impl Figure for Priors<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn<DB> {
        let body = root.titled(self.title, font(TITLE))?;
        let demo_points: Vec<_> = self.demos.iter().flat_map(positions).collect();
        let mut all = demo_points.clone();
        all.extend(self.spreads.iter().flat_map(|s| s.1.mean.iter().copied()));
        let flat =
            planar(&self.demos.iter().collect::<Vec<_>>()) && self.spreads.iter().all(|s| s.2);
        let views = View::pair(&all, flat);
        let cols = self.spreads.len().max(1);
        let panels = body.split_evenly((views.len(), cols));
        for (r, view) in views.iter().enumerate() {
            let demos: Vec<Vec<P2>> = self
                .demos
                .iter()
                .map(|t| positions(t).iter().map(|p| view.project(p)).collect())
                .collect();
            let tubes: Vec<(Vec<P2>, Vec<Vec<P2>>)> =
                self.spreads.iter().map(|s| s.1.tube(view)).collect();
            let b = bounds(
                view,
                demos
                    .iter()
                    .flatten()
                    .chain(tubes.iter().flat_map(|t| t.1.iter().flatten()))
                    .copied(),
                self.scene,
            );
            for c in 0..cols {
                let area = &panels[r * cols + c];
                let name = self.spreads.get(c).map_or("no prior", |s| s.0);
                let area = captioned(area, &format!("{name} — {}", view.name))?;
                let mut chart = spatial(&area, view, b)?;
                // One legend, in the first panel.
                let first = r == 0 && c == 0;
                let colour = palette(c);
                if let Some((_, ellipses)) = tubes.get(c) {
                    tube(&mut chart, ellipses, colour, first.then_some("±1σ"))?;
                }
                obstacles(&mut chart, view, self.scene)?;
                for (k, d) in demos.iter().enumerate() {
                    let label = (first && k == 0).then_some("demonstrations");
                    path(&mut chart, d.clone(), DEMO_GREY.stroke_width(1), label)?;
                }
                if let Some((mean, _)) = tubes.get(c) {
                    let label = first.then_some("mean");
                    path(&mut chart, mean.clone(), colour.stroke_width(3), label)?;
                }
                if first {
                    legend(&mut chart, SeriesLabelPosition::UpperRight)?;
                }
            }
        }
        Ok(())
    }
}
