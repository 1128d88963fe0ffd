//! The collision spheres of a chain over its links at one configuration: the chain of
//! frame origins (forward kinematics) from the base to the tip as segments, and every
//! sphere as a circle of its radius, coloured by the link it is fixed on, in three
//! orthographic views (x–y, x–z, y–z, all at one scale) beside a legend of the links
//! with their sphere counts. Every sphere and joint lies inside its panel.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::{Circle, DrawingArea, DrawingBackend, PathElement, Polygon, Text};
use plotters::style::{Color, RGBColor, BLACK};

use super::axes::{captioned, spatial};
use super::render::{render_as, Drawn, Figure};
use super::style::{font, palette, CAPTION, LABEL, TITLE};
use super::view::{Bounds, View, P2};
use crate::api::nalgebra::{Point3, Vector3};
use crate::api::{Error, InputKind, Location, Result};
use crate::jaco2::collision::LinkSphere;
use crate::jaco2::{Pose, Robot};

/// Points on a drawn circle.
const ROUND: usize = 40;

/// Colour of the chain's segments and joints.
const CHAIN: RGBColor = RGBColor(40, 40, 40);

/// One sphere placed in the world.
struct Placed {
    centre: Vector3<f64>,
    radius: f64,
    /// Index of its link in the legend.
    link: usize,
}

struct SphereFigure<'a> {
    title: &'a str,
    chain: Vec<Vector3<f64>>,
    spheres: Vec<Placed>,
    /// Link names with their sphere counts, in chain order.
    links: Vec<(String, usize)>,
}

/// Draw `spheres` (in the frames of `robot`'s links) over the chain at configuration
/// `q`, in the format of `path`'s extension (`.svg` or `.png`), and return the file's
/// bytes. A sphere on a link that is not on the chain, a `q` of the wrong length or not
/// finite, or another extension is bad input naming `origin` (the flag).
pub fn spheres_figure(
    path: &Path,
    title: &str,
    robot: &Robot,
    spheres: &[LinkSphere],
    q: &[f64],
    origin: &str,
) -> Result<Vec<u8>> {
    robot.check_joints(q, origin)?;
    let mut frames = vec![Pose::identity(); robot.frame_count()];
    robot.fk(q, &mut frames);
    let chain: Vec<Vector3<f64>> = frames.iter().map(|f| f.translation.vector).collect();
    let mut links: Vec<(String, usize)> = Vec::new();
    let mut placed = Vec::with_capacity(spheres.len());
    for s in spheres {
        let Some(l) = robot.links().iter().find(|l| l.name == s.link) else {
            return Err(Error::input(
                origin,
                Location::Whole,
                InputKind::InvalidValue,
                format!(
                    "a sphere is on link `{}`, which is not on the chain",
                    s.link
                ),
            ));
        };
        let k = match links.iter().position(|(n, _)| *n == s.link) {
            Some(k) => k,
            None => {
                links.push((s.link.clone(), 0));
                links.len() - 1
            }
        };
        links[k].1 += 1;
        let c = frames[l.frame] * l.pose * Point3::from(Vector3::from(s.centre));
        placed.push(Placed {
            centre: c.coords,
            radius: s.radius,
            link: k,
        });
    }
    render_as(
        path,
        &SphereFigure {
            title,
            chain,
            spheres: placed,
            links,
        },
        origin,
    )
}

/// `ROUND` points on the circle of `radius` about `centre`.
fn circle(centre: P2, radius: f64) -> Vec<P2> {
    (0..=ROUND)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / ROUND as f64;
            (centre.0 + radius * a.cos(), centre.1 + radius * a.sin())
        })
        .collect()
}

impl SphereFigure<'_> {
    /// The panel's bounds: every joint and every sphere whole, with a margin.
    fn bounds(&self, view: &View) -> Bounds {
        let mut b = Bounds::empty();
        b.include_all(self.chain.iter().map(|p| view.project(p)));
        for s in &self.spheres {
            let (x, y) = view.project(&s.centre);
            b.include((x - s.radius, y - s.radius));
            b.include((x + s.radius, y + s.radius));
        }
        b.padded(0.05, 0.1)
    }

    fn panel<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, view: &View) -> Drawn<DB> {
        let area = captioned(area, view.name)?;
        let mut chart = spatial(&area, view, self.bounds(view))?;
        for s in &self.spheres {
            let colour = palette(s.link);
            let ring = circle(view.project(&s.centre), s.radius);
            chart.draw_series(std::iter::once(Polygon::new(
                ring.clone(),
                colour.mix(0.12).filled(),
            )))?;
            chart.draw_series(std::iter::once(PathElement::new(
                ring,
                colour.stroke_width(1),
            )))?;
        }
        let pts: Vec<P2> = self.chain.iter().map(|p| view.project(p)).collect();
        chart.draw_series(std::iter::once(PathElement::new(
            pts.clone(),
            CHAIN.stroke_width(3),
        )))?;
        chart.draw_series(pts.iter().map(|p| Circle::new(*p, 3, CHAIN.filled())))?;
        Ok(())
    }

    /// The links with their colours and counts, one line each.
    fn legend<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Drawn<DB> {
        let area = captioned(area, "links (spheres)")?;
        let line = 24;
        let chain = format!("chain: {} frames, base to tip", self.chain.len());
        area.draw(&PathElement::new(
            vec![(20, 20), (50, 20)],
            CHAIN.stroke_width(3),
        ))?;
        area.draw(&Text::new(chain, (60, 12), font(LABEL).color(&BLACK)))?;
        for (k, (name, count)) in self.links.iter().enumerate() {
            let y = 20 + line * (k as i32 + 1);
            area.draw(&Circle::new((35, y), 8, palette(k).filled()))?;
            area.draw(&Text::new(
                format!("{name}: {count}"),
                (60, y - 8),
                font(LABEL).color(&BLACK),
            ))?;
        }
        let total: usize = self.links.iter().map(|l| l.1).sum();
        let y = 20 + line * (self.links.len() as i32 + 1);
        area.draw(&Text::new(
            format!("{total} spheres"),
            (20, y),
            font(CAPTION).color(&BLACK),
        ))?;
        Ok(())
    }
}

impl Figure for SphereFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn<DB> {
        let body = root.titled(self.title, font(TITLE))?;
        let panels = body.split_evenly((2, 2));
        let views = [
            View::axes("x–y (from above)", 0, 1),
            View::axes("x–z (from the side)", 0, 2),
            View::axes("y–z (from the front)", 1, 2),
        ];
        for (area, view) in panels.iter().zip(&views) {
            self.panel(area, view)?;
        }
        self.legend(&panels[3])
    }

    fn size(&self) -> (u32, u32) {
        (1200, 1100)
    }
}
