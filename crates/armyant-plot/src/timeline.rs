//! Event time lines: one lane per process, bars for what happens when (the
//! seed 002 Figure 6 style).

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::PlotError;
use crate::common::{FONT, Figure, colour, data_mesh, draw_err, write_figure};

/// Size in pixels (width, height) of a time-line PNG; the SVG has the same
/// nominal size.
pub const TIMELINE_SIZE: (u32, u32) = (1400, 620);

/// One interval on a lane.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Bar {
    /// Start (x units).
    pub start: f64,
    /// End (x units); a bar with `end <= start` is drawn as a tick.
    pub end: f64,
    /// Text written at the bar's start, e.g. its start time; empty for none.
    pub label: String,
    /// Palette colour index.
    pub colour: usize,
}

/// One process line.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Lane {
    /// Name shown left of the lane.
    pub name: String,
    /// Its intervals.
    pub bars: Vec<Bar>,
}

/// A time-line figure: lanes top to bottom, a shared time axis.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TimelinePlot {
    /// Figure title; empty for none.
    pub title: String,
    /// X-axis label.
    pub x_label: String,
    /// The time window drawn `(from, to)`; bars outside it are clipped.
    pub window: (f64, f64),
    /// The lanes, first at the top.
    pub lanes: Vec<Lane>,
}

struct Plan<'a> {
    fig: &'a TimelinePlot,
    window: (f64, f64),
}

impl Figure for Plan<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let fig = self.fig;
        let n = fig.lanes.len().max(1);
        let mut builder = ChartBuilder::on(root);
        builder
            .margin(20)
            .x_label_area_size(50)
            .y_label_area_size(190);
        if !fig.title.trim().is_empty() {
            builder.caption(&fig.title, (FONT, 26).into_font());
        }
        let (x0, x1) = self.window;
        let mut chart = builder
            .build_cartesian_2d(x0..x1, -0.5..(n as f64 - 0.5))
            .map_err(draw_err)?;
        let names: Vec<String> = fig.lanes.iter().map(|l| l.name.clone()).collect();
        let fmt = move |v: &f64| {
            let i = v.round();
            if (v - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < names.len() {
                names[names.len() - 1 - i as usize].clone()
            } else {
                String::new()
            }
        };
        data_mesh(&mut chart)
            .x_desc(fig.x_label.as_str())
            .y_labels(n)
            .y_label_formatter(&fmt)
            .disable_y_mesh()
            .draw()
            .map_err(draw_err)?;
        for (i, lane) in fig.lanes.iter().enumerate() {
            let y = (n - 1 - i) as f64;
            for b in &lane.bars {
                if !(b.start.is_finite() && b.end.is_finite()) || b.end < x0 || b.start > x1 {
                    continue;
                }
                let (s, e) = (b.start.max(x0), b.end.min(x1));
                let c = colour(b.colour);
                if e > s {
                    chart
                        .draw_series(std::iter::once(Rectangle::new(
                            [(s, y - 0.3), (e, y + 0.3)],
                            c.mix(0.55).filled(),
                        )))
                        .map_err(draw_err)?;
                    chart
                        .draw_series(std::iter::once(Rectangle::new(
                            [(s, y - 0.3), (e, y + 0.3)],
                            c.stroke_width(1),
                        )))
                        .map_err(draw_err)?;
                } else {
                    chart
                        .draw_series(std::iter::once(PathElement::new(
                            vec![(s, y - 0.3), (s, y + 0.3)],
                            c.stroke_width(2),
                        )))
                        .map_err(draw_err)?;
                }
                if !b.label.is_empty() && b.start >= x0 {
                    chart
                        .draw_series(std::iter::once(Text::new(
                            b.label.clone(),
                            (b.start, y + 0.45),
                            (FONT, 13).into_font(),
                        )))
                        .map_err(draw_err)?;
                }
            }
        }
        Ok(())
    }
}

/// Draws a time line and writes `dir/stem.svg` and `dir/stem.png`
/// ([`TIMELINE_SIZE`] pixels). Returns the paths written, SVG first.
///
/// # Errors
///
/// [`PlotError::InvalidStem`] for an unusable `stem`,
/// [`PlotError::InvalidBounds`] for a window that is not finite or not
/// increasing, and I/O, font, drawing or encoding failures.
pub fn timeline(fig: &TimelinePlot, dir: &Path, stem: &str) -> Result<Vec<PathBuf>, PlotError> {
    let (a, b) = fig.window;
    if !(a.is_finite() && b.is_finite() && a < b) {
        return Err(PlotError::InvalidBounds((a, 0.0, b, 0.0)));
    }
    write_figure(
        dir,
        stem,
        TIMELINE_SIZE,
        &Plan {
            fig,
            window: (a, b),
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_timeline_writes_an_svg_and_a_png_with_its_lane_names() {
        let dir = tempfile::tempdir().unwrap();
        let fig = TimelinePlot {
            title: "t".into(),
            x_label: "ms".into(),
            window: (0.0, 100.0),
            lanes: vec![Lane {
                name: "sensing".into(),
                bars: vec![Bar {
                    start: 0.0,
                    end: 33.0,
                    label: "b1".into(),
                    colour: 0,
                }],
            }],
        };
        let files = timeline(&fig, dir.path(), "tl").unwrap();
        let svg = std::fs::read_to_string(&files[0]).unwrap();
        assert!(svg.contains("sensing"));
        assert!(std::fs::metadata(&files[1]).unwrap().len() > 1000);
    }

    #[test]
    fn an_empty_window_is_rejected() {
        let fig = TimelinePlot {
            window: (5.0, 5.0),
            ..Default::default()
        };
        let dir = tempfile::tempdir().unwrap();
        assert!(matches!(
            timeline(&fig, dir.path(), "x"),
            Err(PlotError::InvalidBounds(_))
        ));
    }
}
