//! Trajectory maps: obstacles, goal, starts and robot paths at equal aspect.

use std::f64::consts::TAU;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::common::{
    FONT, Figure, axis_range, colour, draw_err, draw_legend, finite_runs, legend_corner,
};
use crate::{MapShape, NOT_REACHED_SUFFIX, PlotError, TrajectoryPlot};

/// Vertices used to approximate a circle or ellipse.
const ROUND_VERTICES: usize = 72;
const OBSTACLE_FILL: RGBColor = RGBColor(0xb4, 0xb4, 0xb4);
const OBSTACLE_EDGE: RGBColor = RGBColor(0x60, 0x60, 0x60);
const WALL: RGBColor = RGBColor(0x40, 0x40, 0x40);
const GOAL: RGBColor = RGBColor(0x2c, 0xa0, 0x2c);
const GOAL_EDGE: RGBColor = RGBColor(0x14, 0x6e, 0x14);

/// A closed polygon (first vertex not repeated), in world coordinates.
type Ring = Vec<(f64, f64)>;

/// A validated trajectory plot with geometry converted to polygons.
pub(crate) struct TrajectoryPlan<'a> {
    fig: &'a TrajectoryPlot,
    /// The arena frame, `(min_x, min_y, max_x, max_y)`, widened if degenerate.
    arena: (f64, f64, f64, f64),
    /// Filled obstacles as closed polygons (first vertex not repeated).
    polygons: Vec<Ring>,
    /// Walls as segments.
    walls: Vec<[(f64, f64); 2]>,
    /// The goal disc as a polygon, and its centre.
    goal: Option<(Ring, (f64, f64))>,
    legend: SeriesLabelPosition,
}

fn finite(p: &[f64]) -> bool {
    p.iter().all(|v| v.is_finite())
}

/// A closed polygon approximating the ellipse with semi-axes `rx`, `ry`,
/// rotated by `angle`, centred at (`cx`, `cy`).
fn ellipse(cx: f64, cy: f64, rx: f64, ry: f64, angle: f64) -> Vec<(f64, f64)> {
    let (sin, cos) = angle.sin_cos();
    (0..ROUND_VERTICES)
        .map(|k| {
            let t = TAU * k as f64 / ROUND_VERTICES as f64;
            let (u, v) = (rx.abs() * t.cos(), ry.abs() * t.sin());
            (cx + u * cos - v * sin, cy + u * sin + v * cos)
        })
        .collect()
}

fn rect(cx: f64, cy: f64, hw: f64, hh: f64, angle: f64) -> Vec<(f64, f64)> {
    let (sin, cos) = angle.sin_cos();
    let (hw, hh) = (hw.abs(), hh.abs());
    [(-hw, -hh), (hw, -hh), (hw, hh), (-hw, hh)]
        .into_iter()
        .map(|(u, v)| (cx + u * cos - v * sin, cy + u * sin + v * cos))
        .collect()
}

/// Checks the bounds and converts the map geometry.
pub(crate) fn plan(fig: &TrajectoryPlot) -> Result<TrajectoryPlan<'_>, PlotError> {
    let (x0, y0, x1, y1) = fig.bounds;
    if !finite(&[x0, y0, x1, y1]) || x0 > x1 || y0 > y1 {
        return Err(PlotError::InvalidBounds(fig.bounds));
    }
    let (x0, x1) = axis_range(Some((x0, x1)), 0.0)?;
    let (y0, y1) = axis_range(Some((y0, y1)), 0.0)?;

    let mut polygons = Vec::new();
    let mut walls = Vec::new();
    for shape in &fig.obstacles {
        match *shape {
            MapShape::Rect {
                x,
                y,
                half_width,
                half_height,
                angle,
            } if finite(&[x, y, half_width, half_height, angle]) => {
                polygons.push(rect(x, y, half_width, half_height, angle));
            }
            MapShape::Circle { x, y, radius } if finite(&[x, y, radius]) => {
                polygons.push(ellipse(x, y, radius, radius, 0.0));
            }
            MapShape::Ellipse {
                x,
                y,
                rx,
                ry,
                angle,
            } if finite(&[x, y, rx, ry, angle]) => {
                polygons.push(ellipse(x, y, rx, ry, angle));
            }
            MapShape::Wall { x1, y1, x2, y2 } if finite(&[x1, y1, x2, y2]) => {
                walls.push([(x1, y1), (x2, y2)]);
            }
            _ => {}
        }
    }
    let goal = fig
        .goal
        .filter(|&(x, y, r)| finite(&[x, y, r]))
        .map(|(x, y, r)| (ellipse(x, y, r, r, 0.0), (x, y)));

    let crowd = fig
        .paths
        .iter()
        .flat_map(|p| p.points.iter().copied())
        .chain(fig.starts.iter().copied())
        .chain(polygons.iter().flatten().copied())
        .chain(walls.iter().flatten().copied())
        .chain(goal.iter().flat_map(|(g, _)| g.iter().copied()));
    let labelled = fig.paths.iter().filter(|p| !p.label.is_empty()).count() + 2;
    let legend_height = (0.045 * labelled as f64).clamp(0.12, 0.6);
    let legend = legend_corner(crowd, (x0, x1), (y0, y1), 0.4, legend_height);

    Ok(TrajectoryPlan {
        fig,
        arena: (x0, y0, x1, y1),
        polygons,
        walls,
        goal,
        legend,
    })
}

/// Widens `view` (`(x0, x1)`, `(y0, y1)`) about its centre so that a plotting
/// area of `pixels` has the same number of pixels per world unit on both axes.
fn equal_aspect(
    (x, y): ((f64, f64), (f64, f64)),
    (pw, ph): (u32, u32),
) -> ((f64, f64), (f64, f64)) {
    let (w, h) = (x.1 - x.0, y.1 - y.0);
    let (pw, ph) = (f64::from(pw.max(1)), f64::from(ph.max(1)));
    let units_per_pixel = (w / pw).max(h / ph);
    let grow = |(lo, hi): (f64, f64), span: f64| {
        let mid = lo / 2.0 + hi / 2.0;
        (mid - span / 2.0, mid + span / 2.0)
    };
    (grow(x, units_per_pixel * pw), grow(y, units_per_pixel * ph))
}

impl Figure for TrajectoryPlan<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let fig = self.fig;
        let area = if fig.title.trim().is_empty() {
            root.clone()
        } else {
            root.margin(10, 0, 0, 0)
                .titled(&fig.title, (FONT, 28))
                .map_err(draw_err)?
        };

        let (x0, y0, x1, y1) = self.arena;
        let pad = 0.03 * (x1 - x0).max(y1 - y0);
        let view = ((x0 - pad, x1 + pad), (y0 - pad, y1 + pad));
        let builder = || {
            let mut b = ChartBuilder::on(&area);
            b.margin(20).x_label_area_size(40).y_label_area_size(60);
            b
        };
        // Building a chart draws nothing, so a first build tells us the size of
        // the plotting area, from which the equal-aspect view follows.
        let pixels = builder()
            .build_cartesian_2d(view.0.0..view.0.1, view.1.0..view.1.1)
            .map_err(draw_err)?
            .plotting_area()
            .dim_in_pixel();
        let ((vx0, vx1), (vy0, vy1)) = equal_aspect(view, pixels);
        let mut chart = builder()
            .build_cartesian_2d(vx0..vx1, vy0..vy1)
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .label_style((FONT, 15))
            .bold_line_style(BLACK.mix(0.07))
            .light_line_style(TRANSPARENT)
            .draw()
            .map_err(draw_err)?;

        // Arena frame.
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)],
                BLACK.mix(0.6).stroke_width(1),
            )))
            .map_err(draw_err)?;

        // Obstacles: filled, then outlined.
        chart
            .draw_series(
                self.polygons
                    .iter()
                    .map(|p| Polygon::new(p.clone(), OBSTACLE_FILL.filled())),
            )
            .map_err(draw_err)?;
        chart
            .draw_series(self.polygons.iter().map(|p| {
                let mut ring = p.clone();
                ring.extend(p.first().copied());
                PathElement::new(ring, OBSTACLE_EDGE.stroke_width(1))
            }))
            .map_err(draw_err)?;
        chart
            .draw_series(
                self.walls
                    .iter()
                    .map(|w| PathElement::new(w.to_vec(), WALL.stroke_width(4))),
            )
            .map_err(draw_err)?;

        // Goal.
        if let Some((disc, centre)) = &self.goal {
            chart
                .draw_series(std::iter::once(Polygon::new(
                    disc.clone(),
                    GOAL.mix(0.22).filled(),
                )))
                .map_err(draw_err)?;
            let mut ring = disc.clone();
            ring.extend(disc.first().copied());
            chart
                .draw_series(std::iter::once(PathElement::new(
                    ring,
                    GOAL_EDGE.stroke_width(2),
                )))
                .map_err(draw_err)?;
            chart
                .draw_series(std::iter::once(Cross::new(
                    *centre,
                    4,
                    GOAL_EDGE.stroke_width(1),
                )))
                .map_err(draw_err)?
                .label("goal")
                .legend(|(x, y)| {
                    EmptyElement::at((x + 12, y))
                        + Circle::new((0, 0), 7, GOAL.mix(0.22).filled())
                        + Circle::new((0, 0), 7, GOAL_EDGE.stroke_width(2))
                });
        }

        // Paths.
        for (i, path) in fig.paths.iter().enumerate() {
            let c = colour(i);
            let style = c.stroke_width(2);
            let runs = finite_runs(path.points.iter().copied());
            let mut legend_done = path.label.is_empty();
            let label = if path.reached_goal {
                path.label.clone()
            } else {
                format!("{}{NOT_REACHED_SUFFIX}", path.label)
            };
            // An empty path still gets its legend entry.
            let runs = if runs.is_empty() {
                vec![Vec::new()]
            } else {
                runs
            };
            for run in runs {
                if path.reached_goal {
                    let drawn = chart
                        .draw_series(LineSeries::new(run, style))
                        .map_err(draw_err)?;
                    if !legend_done {
                        legend_done = true;
                        drawn.label(label.as_str()).legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 24, y)], c.stroke_width(3))
                        });
                    }
                } else {
                    let drawn = chart
                        .draw_series(DashedLineSeries::new(run, 8, 5, style))
                        .map_err(draw_err)?;
                    if !legend_done {
                        legend_done = true;
                        drawn.label(label.as_str()).legend(move |(x, y)| {
                            EmptyElement::at((x, y))
                                + PathElement::new(vec![(0, 0), (9, 0)], c.stroke_width(3))
                                + PathElement::new(vec![(15, 0), (24, 0)], c.stroke_width(3))
                        });
                    }
                }
            }
            // End marker: a dot if the goal was reached, a cross if not.
            let end = path
                .points
                .iter()
                .rev()
                .find(|p| p.0.is_finite() && p.1.is_finite());
            if let Some(&end) = end {
                if path.reached_goal {
                    chart
                        .draw_series(std::iter::once(Circle::new(end, 4, c.filled())))
                        .map_err(draw_err)?;
                } else {
                    chart
                        .draw_series(std::iter::once(Cross::new(end, 5, c.stroke_width(2))))
                        .map_err(draw_err)?;
                }
            }
        }

        // Starts, on top of everything.
        let starts: Vec<(f64, f64)> = fig
            .starts
            .iter()
            .copied()
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect();
        if !starts.is_empty() {
            chart
                .draw_series(
                    starts
                        .into_iter()
                        .map(|p| TriangleMarker::new(p, 7, BLACK.filled())),
                )
                .map_err(draw_err)?
                .label("start")
                .legend(|(x, y)| TriangleMarker::new((x + 12, y), 7, BLACK.filled()));
        }

        draw_legend(&mut chart, self.legend.clone(), 15)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_aspect_gives_the_same_units_per_pixel_on_both_axes() {
        let ((x0, x1), (y0, y1)) = equal_aspect(((0.0, 10.0), (0.0, 2.0)), (500, 400));
        let ux = (x1 - x0) / 500.0;
        let uy = (y1 - y0) / 400.0;
        assert!((ux - uy).abs() < 1e-12, "{ux} vs {uy}");
        assert!(x0 <= 0.0 && x1 >= 10.0 && y0 <= 0.0 && y1 >= 2.0);
    }

    #[test]
    fn a_rotated_rect_keeps_its_centre_and_half_extents() {
        let r = rect(1.0, 2.0, 3.0, 1.0, std::f64::consts::FRAC_PI_2);
        let cx = r.iter().map(|p| p.0).sum::<f64>() / 4.0;
        let cy = r.iter().map(|p| p.1).sum::<f64>() / 4.0;
        assert!((cx - 1.0).abs() < 1e-12 && (cy - 2.0).abs() < 1e-12);
        // Rotated a quarter turn, the long side is vertical.
        let max_y = r.iter().map(|p| p.1).fold(f64::MIN, f64::max);
        assert!((max_y - 5.0).abs() < 1e-12);
    }
}
