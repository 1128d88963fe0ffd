//! A robot arm (the JACO2, or any chain) along a joint-space path: the chain of link
//! origins (forward kinematics) at every few states, light to dark in time, over the
//! hand's path, in two views; and optionally the certified closest point to an obstacle
//! and the via-points.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::{Circle, DrawingArea, DrawingBackend, SeriesLabelPosition};
use plotters::style::{Color, RGBColor};

use super::axes::{captioned, legend, obstacles, path, shown, spatial};
use super::marks::{closest_points, via_points, Marks};
use super::render::{write_figure, Drawn, Figure};
use super::style::{fade, font, palette, DEMO_GREY, TITLE};
use super::view::{robust_bounds, View, P2};
use crate::api::nalgebra::Vector3;
use crate::api::{Error, Result, Scene};
use crate::jaco2::{jaco2, Pose, Robot};

/// Plot the JACO2 at states `0, every, 2·every, …` and the last state of `joint_path`
/// (joint positions `q1..q7` in radians), each as the polyline of its link origins from
/// the base to the hand, among the scene's obstacles, with the hand's path over all
/// states; top view beside a side view, into `<stem>.svg` and `<stem>.png`. `every = 0`
/// is taken as 1. The same as [`arm_with`] without marks.
pub fn arm(
    stem: &Path,
    title: &str,
    scene: &Scene,
    joint_path: &[[f64; 7]],
    every: usize,
) -> Result<()> {
    arm_with(stem, title, scene, joint_path, every, &Marks::default())
}

/// [`arm`] with `marks` on the path: the certified closest point of the arm's spheres
/// to an obstacle (a ring at the sphere's centre, labelled with the clearance in mm)
/// and the via-points of the hand (diamonds labelled with their time). The panels show
/// the drawn arms, the obstacles and the marks whole; the hand's path between drawn
/// states is clipped to them.
pub fn arm_with(
    stem: &Path,
    title: &str,
    scene: &Scene,
    joint_path: &[[f64; 7]],
    every: usize,
    marks: &Marks,
) -> Result<()> {
    let path: Vec<&[f64]> = joint_path.iter().map(|q| q.as_slice()).collect();
    chain_with(stem, title, &jaco2(), scene, &path, every, marks)
}

/// [`arm_with`] for any chain `robot`: `joint_path` holds its joint positions (as many
/// as it has joints) at every state.
pub fn chain_with(
    stem: &Path,
    title: &str,
    robot: &Robot,
    scene: &Scene,
    joint_path: &[&[f64]],
    every: usize,
    marks: &Marks,
) -> Result<()> {
    if let Some(q) = joint_path.iter().find(|q| q.len() != robot.dof()) {
        return Err(Error::Numerical(format!(
            "the arm `{}` has {} joints, a state of the path {}",
            robot.name(),
            robot.dof(),
            q.len()
        )));
    }
    let mut frames = vec![Pose::identity(); robot.frame_count()];
    let mut chain = |q: &[f64]| -> Vec<Vector3<f64>> {
        robot.fk(q, &mut frames);
        frames.iter().map(|f| f.translation.vector).collect()
    };
    let hand: Vec<Vector3<f64>> = joint_path
        .iter()
        .map(|q| *chain(q).last().expect("a chain has frames"))
        .collect();
    let n = joint_path.len();
    let mut shown: Vec<usize> = (0..n).step_by(every.max(1)).collect();
    if n > 0 && shown.last() != Some(&(n - 1)) {
        shown.push(n - 1);
    }
    let arms = shown.iter().map(|&i| (i, chain(joint_path[i]))).collect();
    write_figure(
        stem,
        &Arm {
            title,
            scene,
            hand,
            arms,
            states: n,
            marks,
        },
    )
}

struct Arm<'a> {
    title: &'a str,
    scene: &'a Scene,
    /// Hand position at every state.
    hand: Vec<Vector3<f64>>,
    /// State index and link origins (base to hand) of each arm drawn.
    arms: Vec<(usize, Vec<Vector3<f64>>)>,
    states: usize,
    marks: &'a Marks,
}

/// Colour of the closest-point mark, apart from the arm's blues and the hand's grey.
const CLOSEST: RGBColor = RGBColor(214, 39, 40);

impl Figure for Arm<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn<DB> {
        let body = root.titled(self.title, font(TITLE))?;
        let mut anchors: Vec<Vector3<f64>> =
            self.arms.iter().flat_map(|a| a.1.iter().copied()).collect();
        anchors.extend(self.marks.points());
        let mut all = self.hand.clone();
        all.extend(&anchors);
        let views = View::pair(&all, false);
        let last = self.states.saturating_sub(1).max(1) as f64;
        for (v, (area, view)) in body
            .split_evenly((1, views.len()))
            .iter()
            .zip(&views)
            .enumerate()
        {
            let project =
                |ps: &[Vector3<f64>]| -> Vec<P2> { ps.iter().map(|p| view.project(p)).collect() };
            let b = robust_bounds(view, project(&anchors), project(&self.hand), self.scene);
            let area = captioned(area, view.name)?;
            let mut chart = spatial(&area, view, b)?;
            obstacles(&mut chart, view, self.scene)?;
            let first = v == 0;
            path(
                &mut chart,
                project(&self.hand),
                DEMO_GREY.stroke_width(2),
                first.then_some("hand path"),
            )?;
            for (k, (i, links)) in self.arms.iter().enumerate() {
                let colour = fade(palette(0), *i as f64 / last);
                let pts = project(links);
                let label = if !first {
                    None
                } else if k == 0 {
                    Some(format!("arm at state {}", i + 1))
                } else if k + 1 == self.arms.len() {
                    Some(format!("arm at state {} (last)", i + 1))
                } else {
                    None
                };
                path(
                    &mut chart,
                    pts.clone(),
                    colour.stroke_width(3),
                    label.as_deref(),
                )?;
                let rect = shown(&chart);
                chart.draw_series(
                    pts.iter()
                        .filter(|p| rect.contains(**p))
                        .map(|p| Circle::new(*p, 3, colour.filled())),
                )?;
            }
            via_points(&mut chart, view, &[self.marks], first)?;
            closest_points(&mut chart, view, &[(self.marks, CLOSEST)], first)?;
            if first {
                legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
            }
        }
        Ok(())
    }
}
