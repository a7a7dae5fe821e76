//! Learning curves: mean lines with ±sd bands.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::common::{
    FONT, Figure, axis_range, colour, data_mesh, draw_err, draw_legend, finite_extent, finite_runs,
    legend_corner,
};
use crate::{LearningCurve, PlotError, Series};

/// A validated learning curve with its axis ranges worked out.
pub(crate) struct CurvePlan<'a> {
    fig: &'a LearningCurve,
    x: (f64, f64),
    y: (f64, f64),
    legend: SeriesLabelPosition,
}

/// Checks the series and computes the axis ranges and legend corner.
pub(crate) fn plan(fig: &LearningCurve) -> Result<CurvePlan<'_>, PlotError> {
    for s in &fig.series {
        check_len(s, "mean", s.mean.len())?;
        if let Some(sd) = &s.sd {
            check_len(s, "sd", sd.len())?;
        }
    }
    let line_points = || fig.series.iter().flat_map(mean_points);
    let band_points = || {
        fig.series
            .iter()
            .flat_map(|s| band(s).into_iter().flatten())
            .flat_map(|(x, lo, hi)| [(x, lo), (x, hi)])
    };
    let x = axis_range(finite_extent(line_points().map(|p| p.0)), 0.0)?;
    let y = axis_range(
        finite_extent(line_points().chain(band_points()).map(|p| p.1)),
        0.05,
    )?;
    let labelled = fig.series.iter().filter(|s| !s.name.is_empty()).count();
    let legend_height = (0.08 * labelled as f64).clamp(0.15, 0.6);
    let legend = legend_corner(
        line_points().chain(band_points()),
        x,
        y,
        0.35,
        legend_height,
    );
    Ok(CurvePlan { fig, x, y, legend })
}

fn check_len(s: &Series, field: &'static str, found: usize) -> Result<(), PlotError> {
    if found == s.x.len() {
        Ok(())
    } else {
        Err(PlotError::LengthMismatch {
            series: s.name.clone(),
            field,
            expected: s.x.len(),
            found,
        })
    }
}

/// `(x, mean)` pairs, NaN included (they break the line).
fn mean_points(s: &Series) -> impl Iterator<Item = (f64, f64)> + '_ {
    s.x.iter().copied().zip(s.mean.iter().copied())
}

/// Runs of `(x, mean - sd, mean + sd)` where all three are finite.
fn band(s: &Series) -> Vec<Vec<(f64, f64, f64)>> {
    let Some(sd) = &s.sd else {
        return Vec::new();
    };
    let mut runs = Vec::new();
    let mut run = Vec::new();
    for ((&x, &m), &d) in s.x.iter().zip(&s.mean).zip(sd) {
        let (lo, hi) = (m - d.abs(), m + d.abs());
        if x.is_finite() && lo.is_finite() && hi.is_finite() {
            run.push((x, lo, hi));
        } else if !run.is_empty() {
            runs.push(std::mem::take(&mut run));
        }
    }
    if !run.is_empty() {
        runs.push(run);
    }
    runs
}

impl Figure for CurvePlan<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let fig = self.fig;
        let mut builder = ChartBuilder::on(root);
        builder
            .margin(20)
            .x_label_area_size(55)
            .y_label_area_size(80);
        if !fig.title.trim().is_empty() {
            builder.caption(&fig.title, (FONT, 28).into_font());
        }
        let mut chart = builder
            .build_cartesian_2d(self.x.0..self.x.1, self.y.0..self.y.1)
            .map_err(draw_err)?;
        data_mesh(&mut chart)
            .x_desc(fig.x_label.as_str())
            .y_desc(fig.y_label.as_str())
            .draw()
            .map_err(draw_err)?;

        // Bands first, so every mean line is drawn on top of every band.
        for (i, s) in fig.series.iter().enumerate() {
            let fill = colour(i).mix(0.2).filled();
            for run in band(s) {
                if run.iter().all(|p| p.0 == run[0].0) {
                    // A lone x: a vertical bar instead of an invisible polygon.
                    let x = run[0].0;
                    let lo = run.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
                    let hi = run.iter().map(|p| p.2).fold(f64::NEG_INFINITY, f64::max);
                    chart
                        .draw_series(std::iter::once(PathElement::new(
                            vec![(x, lo), (x, hi)],
                            colour(i).mix(0.4).stroke_width(6),
                        )))
                        .map_err(draw_err)?;
                    continue;
                }
                let outline: Vec<(f64, f64)> = run
                    .iter()
                    .map(|&(x, _, hi)| (x, hi))
                    .chain(run.iter().rev().map(|&(x, lo, _)| (x, lo)))
                    .collect();
                chart
                    .draw_series(std::iter::once(Polygon::new(outline, fill)))
                    .map_err(draw_err)?;
            }
        }

        let mut any_label = false;
        for (i, s) in fig.series.iter().enumerate() {
            let c = colour(i);
            let line = c.stroke_width(2);
            let runs = finite_runs(mean_points(s));
            let lone_points: Vec<(f64, f64)> = runs
                .iter()
                .filter(|r| r.iter().all(|&p| p == r[0]))
                .map(|r| r[0])
                .collect();
            chart
                .draw_series(
                    lone_points
                        .into_iter()
                        .map(|p| Circle::new(p, 3, c.filled())),
                )
                .map_err(draw_err)?;
            let mut runs = runs.into_iter();
            // The first run (possibly empty) carries the legend entry.
            let first = runs.next().unwrap_or_default();
            let entry = chart
                .draw_series(LineSeries::new(first, line))
                .map_err(draw_err)?;
            if !s.name.is_empty() {
                any_label = true;
                entry.label(s.name.as_str()).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 24, y)], c.stroke_width(3))
                });
            }
            for run in runs {
                chart
                    .draw_series(LineSeries::new(run, line))
                    .map_err(draw_err)?;
            }
        }

        if any_label {
            draw_legend(&mut chart, self.legend.clone(), 16)?;
        }
        Ok(())
    }
}
