//! The figures of a run, drawn from its [`RunRecord`] by `armyant-plot`.

use crate::record::RunRecord;
use armyant_envs::animat::AnimatMap;
use armyant_plot::{LearningCurve, MapShape, Path as PlotPath, PlotError, Series, TrajectoryPlot};
use armyant_scenario::{EnvironmentConfig, Scenario, TrialsConfig};
use armyant_sim::Shape;
use std::path::{Path, PathBuf};

/// The learning curve: steps to the goal per trial, mean ± sd over repetitions.
pub fn learning_curve(record: &RunRecord, scenario: &Scenario) -> LearningCurve {
    let series = record
        .controllers
        .iter()
        .map(|c| {
            let curve = record.steps_curve(c);
            Series {
                name: c.clone(),
                x: (1..=curve.len()).map(|t| t as f64).collect(),
                mean: curve.iter().map(|p| p.0).collect(),
                sd: Some(curve.iter().map(|p| p.1).collect()),
            }
        })
        .collect();
    let reps = record.rows.iter().map(|r| r.rep + 1).max().unwrap_or(0);
    LearningCurve {
        title: format!(
            "{}: steps to goal per trial (mean ± sd over {reps} seeds)",
            scenario.name
        ),
        x_label: "trial".into(),
        y_label: "steps (timeouts count max_steps)".into(),
        series,
    }
}

/// A simulator shape as the plot crate draws it.
pub fn map_shape(s: &Shape) -> MapShape {
    match *s {
        Shape::Rect {
            x,
            y,
            half_width,
            half_height,
            angle,
        } => MapShape::Rect {
            x,
            y,
            half_width,
            half_height,
            angle,
        },
        Shape::Circle { x, y, radius } => MapShape::Circle { x, y, radius },
        Shape::Ellipse {
            x,
            y,
            rx,
            ry,
            angle,
        } => MapShape::Ellipse {
            x,
            y,
            rx,
            ry,
            angle,
        },
        Shape::Wall { x1, y1, x2, y2 } => MapShape::Wall { x1, y1, x2, y2 },
    }
}

/// The trajectory plot (like the SPIE paper's Figure 4): the map, the goal,
/// and each controller's recorded paths (first and last trials).
pub fn trajectories(record: &RunRecord, map: &AnimatMap, goal_radius: f64) -> TrajectoryPlot {
    let paths = record
        .trajectories
        .iter()
        .map(|t| PlotPath {
            label: format!("{} seed {} trial {}", t.controller, t.rep, t.trial + 1),
            points: t.points.clone(),
            reached_goal: t.reached_goal,
        })
        .collect();
    let mut starts: Vec<(f64, f64)> = record
        .trajectories
        .iter()
        .filter_map(|t| t.points.first().copied())
        .collect();
    starts.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    starts.dedup();
    TrajectoryPlot {
        title: format!("map `{}`: recorded paths", map.name),
        bounds: map.bounds,
        obstacles: map.obstacles.iter().map(map_shape).collect(),
        goal: Some((map.goal.0, map.goal.1, goal_radius)),
        starts,
        paths,
    }
}

/// Renders every figure of a trial run into `dir`, returning the files written.
pub fn render(
    record: &RunRecord,
    scenario: &Scenario,
    trials: &TrialsConfig,
    dir: &Path,
) -> Result<Vec<PathBuf>, PlotError> {
    let mut files =
        armyant_plot::learning_curve(&learning_curve(record, scenario), dir, "learning_curve")?;
    let EnvironmentConfig::Animat { map, params } = &trials.environment;
    if !record.trajectories.is_empty() {
        files.extend(armyant_plot::trajectories(
            &trajectories(record, map, params.goal_radius),
            dir,
            "trajectories",
        )?);
    }
    Ok(files)
}
