//! Demonstrations in the room they were recorded in (paper Figs. 3 and 6): top and side
//! views, each state coloured by its importance weight when weights are given.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::{Circle, DrawingArea, DrawingBackend, PathElement};
use plotters::style::Color;

use super::axes::{captioned, colour_bar, obstacles, path, shown, spatial};
use super::clip::clip_polyline;
use super::render::{write_figure, Drawn, Figure};
use super::style::{font, palette, weight_colour, DEMO_GREY, TITLE};
use super::view::{bounds, View, P2};
use crate::api::{PointBody, Result, Scene, Trajectory};

/// Plot demonstrations among the scene's obstacles, top view beside a side view (only the
/// top view for 2-D data), into `<stem>.svg` and `<stem>.png`.
///
/// Without `weights` each demo has its own colour. With `weights` (`weights[k][i]` the
/// weight of state `i` of demo `k`, in [0, 1]) the path around every state (halfway to
/// each neighbour) is coloured by its weight on a scale shown in a colour bar; states
/// without a weight are grey.
pub fn demos(
    stem: &Path,
    title: &str,
    demos: &[Trajectory],
    weights: Option<&[Vec<f64>]>,
    scene: &Scene,
) -> Result<()> {
    write_figure(
        stem,
        &Demos {
            title,
            demos,
            weights,
            scene,
        },
    )
}

struct Demos<'a> {
    title: &'a str,
    demos: &'a [Trajectory],
    weights: Option<&'a [Vec<f64>]>,
    scene: &'a Scene,
}

/// Positions of every state of a trajectory (2-D data in `z = 0`).
pub(crate) fn positions(t: &Trajectory) -> Vec<crate::api::nalgebra::Vector3<f64>> {
    (0..t.len())
        .map(|i| PointBody::point(t.position(i)))
        .collect()
}

/// Whether every trajectory is 2-D or less (drawn in the top view only).
pub(crate) fn planar(trajectories: &[&Trajectory]) -> bool {
    trajectories.iter().all(|t| t.position_dim() < 3)
}

impl Demos<'_> {
    fn panel<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, view: &View) -> Drawn<DB> {
        let projected: Vec<Vec<P2>> = self
            .demos
            .iter()
            .map(|t| positions(t).iter().map(|p| view.project(p)).collect())
            .collect();
        let b = bounds(view, projected.iter().flatten().copied(), self.scene);
        let area = captioned(area, view.name)?;
        let mut chart = spatial(&area, view, b)?;
        obstacles(&mut chart, view, self.scene)?;
        for (k, pts) in projected.into_iter().enumerate() {
            match self.weights {
                None => path(&mut chart, pts.clone(), palette(k).stroke_width(2), None)?,
                Some(w) => {
                    let w = w.get(k).map_or(&[][..], |v| v.as_slice());
                    // State i colours the path from halfway back to halfway on, so
                    // neighbouring pieces meet flush on a straight line.
                    let mid = |a: P2, b: P2| (0.5 * (a.0 + b.0), 0.5 * (a.1 + b.1));
                    let n = pts.len();
                    let rect = shown(&chart);
                    chart.draw_series((0..n).filter(|_| n > 1).flat_map(|i| {
                        let colour = w.get(i).map_or(DEMO_GREY, |&x| weight_colour(x));
                        let mut piece = Vec::with_capacity(3);
                        if i > 0 {
                            piece.push(mid(pts[i - 1], pts[i]));
                        }
                        piece.push(pts[i]);
                        if i + 1 < n {
                            piece.push(mid(pts[i], pts[i + 1]));
                        }
                        clip_polyline(&piece, &rect)
                            .into_iter()
                            .map(move |p| PathElement::new(p, colour.stroke_width(3)))
                    }))?;
                }
            }
            // A hollow ring marks where each demo starts.
            if let Some(&p) = pts.first() {
                chart.draw_series(std::iter::once(Circle::new(
                    p,
                    4,
                    palette(k).stroke_width(2),
                )))?;
            }
        }
        Ok(())
    }
}

impl Figure for Demos<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn<DB> {
        let body = root.titled(self.title, font(TITLE))?;
        let all: Vec<_> = self.demos.iter().flat_map(positions).collect();
        let views = View::pair(&all, planar(&self.demos.iter().collect::<Vec<_>>()));
        let main = if self.weights.is_some() {
            let (w, _) = body.dim_in_pixel();
            let (main, bar) = body.split_horizontally(w.saturating_sub(120));
            colour_bar(&bar, "weight")?;
            main
        } else {
            body
        };
        for (area, view) in main.split_evenly((1, views.len())).iter().zip(&views) {
            self.panel(area, view)?;
        }
        Ok(())
    }
}
