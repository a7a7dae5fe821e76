//! Renders one learning curve and one trajectory map into a folder.
//!
//! ```text
//! cargo run -p armyant-plot --example demo -- /tmp/plot-demo
//! ```

use std::f64::consts::PI;

use armyant_plot::{
    LearningCurve, MapShape, Path, Series, TrajectoryPlot, learning_curve, trajectories,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "plot-demo".to_string());
    let dir = std::path::Path::new(&dir);

    let x: Vec<f64> = (0..=50).map(f64::from).collect();
    let curve = |rate: f64, top: f64, noise: f64| Series {
        name: String::new(),
        x: x.clone(),
        mean: x.iter().map(|g| top * (1.0 - (-g / rate).exp())).collect(),
        sd: Some(
            x.iter()
                .map(|g| noise * (1.0 + (g * 0.7).sin() * 0.3))
                .collect(),
        ),
    };
    let fig = LearningCurve {
        title: "Mean return over 10 seeds (±1 sd)".into(),
        x_label: "generation".into(),
        y_label: "mean return".into(),
        series: vec![
            Series {
                name: "XCS".into(),
                ..curve(8.0, 0.9, 0.06)
            },
            Series {
                name: "XCSF".into(),
                ..curve(15.0, 0.75, 0.09)
            },
            Series {
                name: "random".into(),
                sd: None,
                ..curve(1e9, 0.0, 0.0)
            },
        ],
    };
    for p in learning_curve(&fig, dir, "curve")? {
        println!("{}", p.display());
    }

    let path = |label: &str, start: (f64, f64), end: (f64, f64), wiggle: f64, reached: bool| Path {
        label: label.into(),
        points: (0..=60)
            .map(|k| {
                let t = f64::from(k) / 60.0;
                let (x, y) = (
                    start.0 + (end.0 - start.0) * t,
                    start.1 + (end.1 - start.1) * t,
                );
                (
                    x + wiggle * (t * PI * 2.0).sin(),
                    y - wiggle * (t * PI).sin(),
                )
            })
            .collect(),
        reached_goal: reached,
    };
    let fig = TrajectoryPlot {
        title: "Robot paths (Figure 4 style)".into(),
        bounds: (0.0, 0.0, 20.0, 12.0),
        obstacles: vec![
            MapShape::Rect {
                x: 6.0,
                y: 6.0,
                half_width: 2.0,
                half_height: 0.6,
                angle: PI / 6.0,
            },
            MapShape::Circle {
                x: 13.0,
                y: 4.0,
                radius: 1.2,
            },
            MapShape::Ellipse {
                x: 12.0,
                y: 9.0,
                rx: 2.0,
                ry: 0.8,
                angle: -PI / 8.0,
            },
            MapShape::Wall {
                x1: 9.0,
                y1: 0.0,
                x2: 9.0,
                y2: 3.0,
            },
        ],
        goal: Some((17.5, 9.5, 1.3)),
        starts: vec![(1.5, 1.5), (1.5, 6.0), (1.5, 10.5)],
        paths: vec![
            path("robot 1", (1.5, 1.5), (17.5, 9.5), 1.5, true),
            path("robot 2", (1.5, 6.0), (17.2, 9.8), -1.0, true),
            path("robot 3", (1.5, 10.5), (10.0, 11.0), 0.8, false),
        ],
    };
    for p in trajectories(&fig, dir, "trajectories")? {
        println!("{}", p.display());
    }
    Ok(())
}
