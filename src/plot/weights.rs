//! The importance weight along each demonstration over time: one line per demo,
//! weights in [0, 1].

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::{DrawingArea, DrawingBackend, PathElement, Text};
use plotters::style::Color;

use super::axes::{path, plain};
use super::render::{write_figure, Drawn, Figure};
use super::style::{font, palette, LABEL, TITLE};
use crate::api::Result;

/// Plot `weights[k][i]`, the weight of state `i` of demo `k` at `times[i]`, one line per
/// demo with a legend beside the chart, into `<stem>.svg` and `<stem>.png`. A demo with
/// more weights than times is cut to the times.
pub fn weights(stem: &Path, title: &str, times: &[f64], weights: &[Vec<f64>]) -> Result<()> {
    write_figure(
        stem,
        &Weights {
            title,
            times,
            weights,
        },
    )
}

struct Weights<'a> {
    title: &'a str,
    times: &'a [f64],
    weights: &'a [Vec<f64>],
}

const LEGEND_WIDTH: u32 = 130;
const LINE: i32 = 22;

impl Weights<'_> {
    fn time_range(&self) -> (f64, f64) {
        let (lo, hi) = self
            .times
            .iter()
            .filter(|t| t.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &t| {
                (lo.min(t), hi.max(t))
            });
        if lo > hi {
            (0.0, 1.0)
        } else if hi - lo < 1e-9 {
            (lo - 0.5, hi + 0.5)
        } else {
            (lo, hi)
        }
    }

    /// The demo names beside the chart, as many as fit, then `…`.
    fn legend<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Drawn<DB> {
        let (_, h) = area.dim_in_pixel();
        let fit = ((h as i32 - 2 * LINE) / LINE).max(1) as usize;
        for k in 0..self.weights.len() {
            let y = LINE * (k as i32 + 2);
            if k + 1 == fit && self.weights.len() > fit {
                area.draw(&Text::new("…", (14, y - 8), font(LABEL)))?;
                break;
            }
            area.draw(&PathElement::new(
                vec![(10, y), (36, y)],
                palette(k).stroke_width(3),
            ))?;
            area.draw(&Text::new(
                format!("demo {}", k + 1),
                (44, y - 8),
                font(LABEL),
            ))?;
        }
        Ok(())
    }
}

impl Figure for Weights<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn<DB> {
        let body = root.titled(self.title, font(TITLE))?;
        let (w, _) = body.dim_in_pixel();
        let (main, side) = body.split_horizontally(w.saturating_sub(LEGEND_WIDTH));
        let mut chart = plain(
            &main,
            self.time_range(),
            (-0.03, 1.05),
            "time (s)",
            "weight",
        )?;
        for (k, ws) in self.weights.iter().enumerate() {
            let pts: Vec<(f64, f64)> = self
                .times
                .iter()
                .zip(ws)
                .filter(|(t, w)| t.is_finite() && w.is_finite())
                .map(|(&t, &w)| (t, w))
                .collect();
            path(&mut chart, pts, palette(k).stroke_width(2), None)?;
        }
        self.legend(&side)
    }
}
