//! The joints of an arm over time: a row per joint, its position beside its velocity
//! against time, each with its limits dashed.

use std::path::Path;

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::{ChartBuilder, DrawingArea, DrawingBackend, EmptyElement, Text};
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::Color;

use super::axes::{mesh_colours, path, tick};
use super::marks::backing;
use super::render::{write_figure, Drawn, Figure};
use super::style::{font, palette, CAPTION, LABEL, OBSTACLE_EDGE, TITLE};
use super::view::P2;
use crate::api::{Result, Trajectory};
use crate::jaco2::Robot;

/// Height of one joint's row (px).
const ROW: u32 = 120;
/// Height of the column headers and of the time axis description below the grid (px).
const HEADER: u32 = 28;
/// A limit within this many data spans of the data is drawn in the panel; a farther
/// one is named at the panel's edge, so that the motion keeps the panel's height.
const NEAR: f64 = 1.0;
/// The least vertical span of a panel (rad, rad/s).
const MIN_SPAN: f64 = 0.1;

/// Position and velocity limits of each joint, for [`joints`]. An infinite entry (a
/// continuous joint, a URDF without a velocity limit) and a missing one draw no line.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct JointLimits {
    /// Lower position limit of each joint (rad, m for a prismatic joint).
    pub lower: Vec<f64>,
    /// Upper position limit of each joint.
    pub upper: Vec<f64>,
    /// Velocity limit of each joint (rad/s, m/s): the panel shows `±velocity`.
    pub velocity: Vec<f64>,
}

impl JointLimits {
    /// The limits of a robot's joints, base to tip (e.g. `JointLimits::of(&jaco2())`).
    pub fn of(robot: &Robot) -> JointLimits {
        let j = robot.joints();
        JointLimits {
            lower: j.iter().map(|j| j.lower).collect(),
            upper: j.iter().map(|j| j.upper).collect(),
            velocity: j.iter().map(|j| j.velocity).collect(),
        }
    }

    /// Joint `k`'s position limits and its velocity range, infinite where none is given.
    fn of_joint(&self, k: usize) -> ((f64, f64), (f64, f64)) {
        let get = |v: &[f64], default: f64| v.get(k).copied().unwrap_or(default);
        let v = get(&self.velocity, f64::INFINITY).abs();
        (
            (
                get(&self.lower, f64::NEG_INFINITY),
                get(&self.upper, f64::INFINITY),
            ),
            (-v, v),
        )
    }
}

/// Plot every joint of the joint-space `path` (`[q; q̇]`, e.g. a whole-arm reproduction)
/// against time: a row per joint, its position (left, with its position limits dashed)
/// beside its velocity (right, with `±` its velocity limit dashed), into `<stem>.svg`
/// and `<stem>.png`, 1200 px wide and [`ROW`] px per joint (at least 800 px) tall.
///
/// A limit far from the data (more than the data's own span away) is not drawn but
/// named at the panel's top or bottom edge (`↑ limit 5.46`), so that a small motion
/// keeps the panel's height; a limit the path crosses is always drawn.
pub fn joints(stem: &Path, title: &str, path: &Trajectory, limits: &JointLimits) -> Result<()> {
    write_figure(
        stem,
        &Joints {
            title,
            path,
            limits,
        },
    )
}

struct Joints<'a> {
    title: &'a str,
    path: &'a Trajectory,
    limits: &'a JointLimits,
}

/// The time range of `times` (a unit span about a single time).
fn time_range(times: &[f64]) -> (f64, f64) {
    match (times.first(), times.last()) {
        (Some(&a), Some(&b)) if b > a => (a, b),
        (Some(&a), _) => (a - 0.5, a + 0.5),
        _ => (0.0, 1.0),
    }
}

/// The vertical range of a panel over `values`: the data and the limits near it
/// (within [`NEAR`] data spans), padded by 8%.
fn value_range(values: &[f64], limits: (f64, f64)) -> (f64, f64) {
    let (lo, hi) = values
        .iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    let (mut lo, mut hi) = if lo > hi { (0.0, 0.0) } else { (lo, hi) };
    let reach = NEAR * (hi - lo).max(MIN_SPAN);
    for l in [limits.0, limits.1] {
        if l.is_finite() && l >= lo - reach && l <= hi + reach {
            (lo, hi) = (lo.min(l), hi.max(l));
        }
    }
    if hi - lo < MIN_SPAN {
        let c = 0.5 * (lo + hi);
        (lo, hi) = (c - 0.5 * MIN_SPAN, c + 0.5 * MIN_SPAN);
    }
    let pad = 0.08 * (hi - lo);
    (lo - pad, hi + pad)
}

/// One panel: `values` against `times`, the limits dashed (or named at the edge when
/// off the panel), the y axis described as `name`.
fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    times: &[f64],
    values: &[f64],
    name: &str,
    limits: (f64, f64),
) -> Drawn<DB> {
    let x = time_range(times);
    let y = value_range(values, limits);
    let mut chart = ChartBuilder::on(area)
        .margin(5)
        .margin_right(16)
        .x_label_area_size(22)
        .y_label_area_size(62)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)?;
    let (light, bold) = mesh_colours();
    let (fx, fy) = (|v: &f64| tick(*v, x.1 - x.0), |v: &f64| tick(*v, y.1 - y.0));
    chart
        .configure_mesh()
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .y_desc(name)
        .label_style(font(LABEL))
        .axis_desc_style(font(LABEL))
        .light_line_style(light)
        .bold_line_style(bold)
        .x_labels(8)
        .y_labels(4)
        .draw()?;
    // The data first: the names of off-panel limits go over it.
    let pts: Vec<P2> = times.iter().copied().zip(values.iter().copied()).collect();
    path(&mut chart, pts, palette(0).stroke_width(2), None)?;
    for l in [limits.0, limits.1].into_iter().filter(|l| l.is_finite()) {
        if l >= y.0 && l <= y.1 {
            chart.draw_series(std::iter::once(DashedPathElement::new(
                vec![(x.0, l), (x.1, l)],
                7,
                5,
                OBSTACLE_EDGE.stroke_width(2),
            )))?;
        } else {
            // Named at the top or bottom edge, on a white backing over the data.
            let (corner, arrow, at) = if l > y.1 {
                ((x.0, y.1), "↑", (6, 3))
            } else {
                ((x.0, y.0), "↓", (6, -3 - LABEL as i32))
            };
            let text = format!("{arrow} limit {}", tick(l, 0.8));
            chart.draw_series(std::iter::once(
                EmptyElement::at(corner)
                    + backing(&text, at)
                    + Text::new(text, at, font(LABEL).color(&OBSTACLE_EDGE)),
            ))?;
        }
    }
    Ok(())
}

impl Figure for Joints<'_> {
    fn size(&self) -> (u32, u32) {
        let n = self.path.position_dim() as u32;
        (1200, (2 * HEADER + 44 + ROW * n).max(800))
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn<DB> {
        let body = root.titled(self.title, font(TITLE))?;
        let (w, h) = body.dim_in_pixel();
        let (header, rest) = body.split_vertically(HEADER);
        let (grid, footer) = rest.split_vertically(h.saturating_sub(2 * HEADER));
        let centred = font(CAPTION).pos(Pos::new(HPos::Center, VPos::Top));
        let quarter = (w / 4) as i32;
        header.draw(&Text::new(
            "position (rad); dashed: limits",
            (quarter, 2),
            centred.clone(),
        ))?;
        header.draw(&Text::new(
            "velocity (rad/s); dashed: ± limit",
            (3 * quarter, 2),
            centred,
        ))?;
        let time = font(LABEL).pos(Pos::new(HPos::Center, VPos::Top));
        for c in [1, 3] {
            footer.draw(&Text::new("time (s)", (c * quarter, 2), time.clone()))?;
        }
        let n = self.path.position_dim();
        let names = self.path.names();
        let velocity_names = self.path.velocity_names();
        let panels = grid.split_evenly((n, 2));
        let times = self.path.times();
        for k in 0..n {
            let column = |velocity: bool| -> Vec<f64> {
                (0..self.path.len())
                    .map(|i| {
                        if velocity {
                            self.path.velocity(i)[k]
                        } else {
                            self.path.position(i)[k]
                        }
                    })
                    .collect()
            };
            let (position_limits, velocity_limits) = self.limits.of_joint(k);
            panel(
                &panels[2 * k],
                times,
                &column(false),
                &names[k],
                position_limits,
            )?;
            panel(
                &panels[2 * k + 1],
                times,
                &column(true),
                &velocity_names[k],
                velocity_limits,
            )?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn far_limits_leave_the_range_to_the_data() {
        // Data 2.5..3.0 (span 0.5): a limit 0.3 above is in, limits 2 rad away are not.
        let (lo, hi) = value_range(&[2.5, 3.0], (0.82, 3.3));
        assert!((hi - (3.3 + 0.08 * 0.8)).abs() < 1e-12, "{hi}");
        assert!((lo - (2.5 - 0.08 * 0.8)).abs() < 1e-12, "{lo}");
        // A still joint without limits: the least span about its value.
        let (lo, hi) = value_range(&[1.0, 1.0], (f64::NEG_INFINITY, f64::INFINITY));
        assert!((hi - lo - MIN_SPAN * 1.16).abs() < 1e-12 && (lo + hi - 2.0).abs() < 1e-12);
        // A crossed limit is always inside.
        let (lo, _) = value_range(&[-0.9, 0.1], (-0.63, 0.63));
        assert!(lo < -0.9);
    }

    #[test]
    fn missing_limits_are_infinite_and_velocity_limits_symmetric() {
        let l = JointLimits {
            lower: vec![0.5],
            upper: vec![5.0],
            velocity: vec![0.6, -0.8],
        };
        assert_eq!(l.of_joint(0), ((0.5, 5.0), (-0.6, 0.6)));
        assert_eq!(l.of_joint(1).1, (-0.8, 0.8));
        assert!(l.of_joint(1).0 .0.is_infinite() && l.of_joint(2).1 .1.is_infinite());
        assert_eq!(time_range(&[2.0]), (1.5, 2.5));
    }
}
