//! Reproduced paths of several variants in one room (paper Fig. 5): top and side views
//! with start and goal markers.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::{DrawingArea, DrawingBackend, SeriesLabelPosition};
use plotters::style::Color;

use super::axes::{captioned, goals, legend, obstacles, path, spatial, starts};
use super::demos::{planar, positions};
use super::render::{write_figure, Drawn, Figure};
use super::style::{font, palette, TITLE};
use super::view::{bounds, View, P2};
use crate::api::nalgebra::Vector3;
use crate::api::{Result, Scene, Trajectory};

/// Plot the named reproduced paths among the scene's obstacles, top view beside a side
/// view (only the top view for 2-D data), into `<stem>.svg` and `<stem>.png`.
///
/// `start_goal` marks the case's start and goal (as `[x, y, z]`); without it, every path's
/// first and last positions are marked.
pub fn reproductions(
    stem: &Path,
    title: &str,
    scene: &Scene,
    paths: &[(&str, &Trajectory)],
    start_goal: Option<([f64; 3], [f64; 3])>,
) -> Result<()> {
    write_figure(
        stem,
        &Reproductions {
            title,
            scene,
            paths,
            start_goal,
        },
    )
}

struct Reproductions<'a> {
    title: &'a str,
    scene: &'a Scene,
    paths: &'a [(&'a str, &'a Trajectory)],
    start_goal: Option<([f64; 3], [f64; 3])>,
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

impl Figure for Reproductions<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn<DB> {
        let body = root.titled(self.title, font(TITLE))?;
        let paths: Vec<Vec<Vector3<f64>>> = self.paths.iter().map(|(_, t)| positions(t)).collect();
        let (s, g) = self.ends(&paths);
        let mut all: Vec<Vector3<f64>> = paths.iter().flatten().copied().collect();
        all.extend(s.iter().chain(&g));
        let flat = planar(&self.paths.iter().map(|p| p.1).collect::<Vec<_>>())
            && all.iter().all(|p| p.z == 0.0);
        let views = View::pair(&all, flat);
        for (i, (area, view)) in body
            .split_evenly((1, views.len()))
            .iter()
            .zip(&views)
            .enumerate()
        {
            let project =
                |ps: &[Vector3<f64>]| -> Vec<P2> { ps.iter().map(|p| view.project(p)).collect() };
            let b = bounds(view, all.iter().map(|p| view.project(p)), self.scene);
            let area = captioned(area, view.name)?;
            let mut chart = spatial(&area, view, b)?;
            obstacles(&mut chart, view, self.scene)?;
            let first = i == 0;
            for (k, ((name, _), pts)) in self.paths.iter().zip(&paths).enumerate() {
                let label = first.then_some(*name);
                path(&mut chart, project(pts), palette(k).stroke_width(3), label)?;
            }
            starts(&mut chart, &project(&s), first)?;
            goals(&mut chart, &project(&g), first)?;
            if first {
                legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
            }
        }
        Ok(())
    }
}
