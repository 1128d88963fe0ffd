//! Reproduced paths of several variants in one room (paper Fig. 5): top and side views
//! with start and goal markers, and optionally the demonstrations behind them, each
//! path's certified closest point to an obstacle and the case's via-points.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::{DrawingArea, DrawingBackend, EmptyElement, SeriesLabelPosition, Text};
use plotters::style::Color;

use super::axes::{captioned, goals, legend, obstacles, path, shown, spatial, starts};
use super::demos::{planar, positions};
use super::marks::{backing, closest_points, via_points, Marks};
use super::render::{write_figure, Drawn, Figure};
use super::style::{font, palette, DEMO_GREY, LABEL, TITLE};
use super::view::{robust_bounds, Bounds, View, P2};
use crate::api::nalgebra::Vector3;
use crate::api::{Result, Scene, Trajectory};

/// What a reproduction figure draws besides the paths and their ends;
/// `ReproductionOptions::default()` draws nothing more.
#[derive(Debug, Clone, Copy, Default)]
pub struct ReproductionOptions<'a> {
    /// `marks[k]` marks `paths[k]` (its closest point, its via-points); paths beyond the
    /// end of `marks` have none.
    pub marks: &'a [Marks],
    /// Demonstrations drawn in light grey behind the paths (e.g. the learner's
    /// trajectories).
    pub demos: &'a [Trajectory],
}

/// Plot the named reproduced paths among the scene's obstacles, top view beside a side
/// view (only the top view for 2-D data), into `<stem>.svg` and `<stem>.png`.
///
/// `start_goal` marks the case's start and goal (as `[x, y, z]`); without it, every path's
/// first and last positions are marked. The same as [`reproductions_with`] with default
/// options.
pub fn reproductions(
    stem: &Path,
    title: &str,
    scene: &Scene,
    paths: &[(&str, &Trajectory)],
    start_goal: Option<([f64; 3], [f64; 3])>,
) -> Result<()> {
    reproductions_with(
        stem,
        title,
        scene,
        paths,
        start_goal,
        &ReproductionOptions::default(),
    )
}

/// [`reproductions`] with the demonstrations behind the paths and marks on them (see
/// [`ReproductionOptions`]).
///
/// The panels show the scene's obstacles, the start and goal, the marks and the
/// demonstrations whole; the reproductions widen them by at most half of that extent on
/// each side, and a path that goes further (a reproduction diving a metre below the
/// table, say) is cut at the panel's border instead of squashing the room, with a note
/// in the panel of how far it went (`diving runs off the panel, to z = -1.93 m`).
/// Nothing is drawn outside the axes.
pub fn reproductions_with(
    stem: &Path,
    title: &str,
    scene: &Scene,
    paths: &[(&str, &Trajectory)],
    start_goal: Option<([f64; 3], [f64; 3])>,
    options: &ReproductionOptions<'_>,
) -> Result<()> {
    write_figure(
        stem,
        &Reproductions {
            title,
            scene,
            paths,
            start_goal,
            options: *options,
        },
    )
}

struct Reproductions<'a> {
    title: &'a str,
    scene: &'a Scene,
    paths: &'a [(&'a str, &'a Trajectory)],
    start_goal: Option<([f64; 3], [f64; 3])>,
    options: ReproductionOptions<'a>,
}

impl Reproductions<'_> {
    /// The start and goal markers, in 3-D.
    fn ends(&self, paths: &[Vec<Vector3<f64>>]) -> (Vec<Vector3<f64>>, Vec<Vector3<f64>>) {
        match self.start_goal {
            Some((s, g)) => (vec![Vector3::from(s)], vec![Vector3::from(g)]),
            None => (
                paths.iter().filter_map(|p| p.first().copied()).collect(),
                paths.iter().filter_map(|p| p.last().copied()).collect(),
            ),
        }
    }
}

/// Where `points` run farthest past `rect`, as `to z = -1.93 m`; `None` when all lie
/// within.
fn beyond(view: &View, rect: &Bounds, points: &[P2]) -> Option<String> {
    let mut far: Option<(f64, &str, f64)> = None;
    for &(x, y) in points {
        for (d, label, v) in [
            (rect.x.0 - x, view.x_label, x),
            (x - rect.x.1, view.x_label, x),
            (rect.y.0 - y, view.y_label, y),
            (y - rect.y.1, view.y_label, y),
        ] {
            if d > 0.0 && far.is_none_or(|f| d > f.0) {
                far = Some((d, label, v));
            }
        }
    }
    far.map(|(_, label, v)| format!("to {} = {v:.2} m", label.trim_end_matches(" (m)")))
}

impl Figure for Reproductions<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn<DB> {
        let body = root.titled(self.title, font(TITLE))?;
        let paths: Vec<Vec<Vector3<f64>>> = self.paths.iter().map(|(_, t)| positions(t)).collect();
        let demos: Vec<Vec<Vector3<f64>>> = self.options.demos.iter().map(positions).collect();
        let marks = &self.options.marks[..self.options.marks.len().min(self.paths.len())];
        let (s, g) = self.ends(&paths);
        // Anchors: shown whole; the paths only as far as REACH beyond them.
        let mut anchors: Vec<Vector3<f64>> = demos.iter().flatten().copied().collect();
        anchors.extend(s.iter().chain(&g));
        anchors.extend(marks.iter().flat_map(Marks::points));
        let drawn: Vec<&Trajectory> = self
            .paths
            .iter()
            .map(|p| p.1)
            .chain(self.options.demos)
            .collect();
        let flat = planar(&drawn)
            && anchors
                .iter()
                .chain(paths.iter().flatten())
                .all(|p| p.z == 0.0);
        let all: Vec<Vector3<f64>> = paths.iter().flatten().chain(&anchors).copied().collect();
        let views = View::pair(&all, flat);
        let coloured: Vec<(&Marks, _)> = marks
            .iter()
            .zip(0..)
            .map(|(m, k)| (m, palette(k)))
            .collect();
        let marks: Vec<&Marks> = marks.iter().collect();
        for (i, (area, view)) in body
            .split_evenly((1, views.len()))
            .iter()
            .zip(&views)
            .enumerate()
        {
            let project =
                |ps: &[Vector3<f64>]| -> Vec<P2> { ps.iter().map(|p| view.project(p)).collect() };
            let b = robust_bounds(
                view,
                anchors.iter().map(|p| view.project(p)),
                paths.iter().flatten().map(|p| view.project(p)),
                self.scene,
            );
            let area = captioned(area, view.name)?;
            let mut chart = spatial(&area, view, b)?;
            obstacles(&mut chart, view, self.scene)?;
            let first = i == 0;
            for (k, d) in demos.iter().enumerate() {
                let label = (first && k == 0).then_some("demonstrations");
                path(&mut chart, project(d), DEMO_GREY.stroke_width(1), label)?;
            }
            let rect = shown(&chart);
            let mut notes = Vec::new();
            for (k, ((name, _), pts)) in self.paths.iter().zip(&paths).enumerate() {
                let label = first.then_some(*name);
                let pts = project(pts);
                if let Some(far) = beyond(view, &rect, &pts) {
                    notes.push((format!("{name} runs off the panel, {far}"), palette(k)));
                }
                path(&mut chart, pts, palette(k).stroke_width(3), label)?;
            }
            // Notes stacked up from the panel's lower left corner.
            for (j, (note, colour)) in notes.iter().enumerate() {
                let at = (8, -(LABEL as i32) - 8 - 20 * j as i32);
                chart.draw_series(std::iter::once(
                    EmptyElement::at((rect.x.0, rect.y.0))
                        + backing(note, at)
                        + Text::new(note.clone(), at, font(LABEL).color(colour)),
                ))?;
            }
            starts(&mut chart, &project(&s), first)?;
            goals(&mut chart, &project(&g), first)?;
            via_points(&mut chart, view, &marks, first)?;
            closest_points(&mut chart, view, &coloured, first)?;
            if first {
                legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
            }
        }
        Ok(())
    }
}
