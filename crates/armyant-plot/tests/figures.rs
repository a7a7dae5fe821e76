//! End-to-end tests: figures are written, readable, deterministic and robust.

use std::path::{Path as FsPath, PathBuf};

use armyant_plot::{
    CURVE_SIZE, LearningCurve, MapShape, Path, PlotError, Series, TRAJECTORY_SIZE, TrajectoryPlot,
    learning_curve, trajectories,
};

const PNG_SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', b'\r', b'\n', 0x1a, b'\n'];

/// A decoded RGB image.
struct Image {
    width: u32,
    height: u32,
    rgb: Vec<u8>,
}

impl Image {
    fn pixel(&self, x: u32, y: u32) -> (u8, u8, u8) {
        let i = 3 * (y as usize * self.width as usize + x as usize);
        (self.rgb[i], self.rgb[i + 1], self.rgb[i + 2])
    }

    /// Pixels in rows `rows` that are clearly darker than the white background.
    fn dark_pixels(&self, rows: std::ops::Range<u32>) -> usize {
        rows.flat_map(|y| (0..self.width).map(move |x| (x, y)))
            .filter(|&(x, y)| {
                let (r, g, b) = self.pixel(x, y);
                u32::from(r) + u32::from(g) + u32::from(b) < 3 * 160
            })
            .count()
    }
}

fn read_png(path: &FsPath) -> Image {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(bytes[..8], PNG_SIGNATURE, "{} is not a PNG", path.display());
    // IHDR is the first chunk: length (4), "IHDR" (4), width (4), height (4).
    assert_eq!(&bytes[12..16], b"IHDR");
    let ihdr_w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let ihdr_h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());

    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().unwrap();
    let mut rgb = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut rgb).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    assert_eq!((info.width, info.height), (ihdr_w, ihdr_h));
    rgb.truncate(info.buffer_size());
    Image {
        width: info.width,
        height: info.height,
        rgb,
    }
}

fn read_svg(path: &FsPath) -> String {
    let text = std::fs::read_to_string(path).unwrap();
    let trimmed = text.trim();
    assert!(
        trimmed.starts_with("<svg"),
        "SVG starts with {:?}",
        &trimmed[..20]
    );
    assert!(trimmed.ends_with("</svg>"));
    assert_eq!(
        text.matches('<').count(),
        text.matches('>').count(),
        "unbalanced angle brackets"
    );
    text
}

fn series(name: &str, x: &[f64], mean: &[f64], sd: Option<&[f64]>) -> Series {
    Series {
        name: name.into(),
        x: x.to_vec(),
        mean: mean.to_vec(),
        sd: sd.map(<[f64]>::to_vec),
    }
}

fn sample_curve() -> LearningCurve {
    let x: Vec<f64> = (0..20).map(f64::from).collect();
    let a: Vec<f64> = x.iter().map(|g| 1.0 - (-g / 5.0).exp()).collect();
    let b: Vec<f64> = x.iter().map(|g| 0.5 * (1.0 - (-g / 9.0).exp())).collect();
    LearningCurve {
        title: "Mean return".into(),
        x_label: "generation".into(),
        y_label: "return".into(),
        series: vec![
            series("XCS & friends", &x, &a, Some(&[0.05; 20])),
            series("baseline", &x, &b, None),
        ],
    }
}

fn sample_map() -> TrajectoryPlot {
    TrajectoryPlot {
        title: "Paths".into(),
        bounds: (0.0, 0.0, 10.0, 10.0),
        obstacles: vec![
            MapShape::Rect {
                x: 3.0,
                y: 5.0,
                half_width: 1.5,
                half_height: 0.5,
                angle: 0.4,
            },
            MapShape::Circle {
                x: 6.0,
                y: 3.0,
                radius: 1.0,
            },
            MapShape::Ellipse {
                x: 7.0,
                y: 7.0,
                rx: 1.2,
                ry: 0.5,
                angle: -0.3,
            },
            MapShape::Wall {
                x1: 0.0,
                y1: 8.0,
                x2: 4.0,
                y2: 8.0,
            },
        ],
        goal: Some((9.0, 9.0, 0.8)),
        starts: vec![(1.0, 1.0), (1.0, 3.0)],
        paths: vec![
            Path {
                label: "robot-alpha".into(),
                points: vec![(1.0, 1.0), (5.0, 1.5), (8.5, 8.5), (9.0, 9.0)],
                reached_goal: true,
            },
            Path {
                label: "robot-beta".into(),
                points: vec![(1.0, 3.0), (2.0, 6.5), (4.0, 7.0)],
                reached_goal: false,
            },
        ],
    }
}

fn expect_pair(written: &[PathBuf], dir: &FsPath, stem: &str) {
    assert_eq!(
        written,
        [
            dir.join(format!("{stem}.svg")),
            dir.join(format!("{stem}.png"))
        ]
    );
}

#[test]
fn a_learning_curve_writes_an_svg_naming_every_series_and_a_900_by_600_png() {
    let dir = tempfile::tempdir().unwrap();
    let written = learning_curve(&sample_curve(), dir.path(), "curve").unwrap();
    expect_pair(&written, dir.path(), "curve");

    let svg = read_svg(&written[0]);
    assert!(
        svg.contains("XCS &amp; friends"),
        "names are escaped and present"
    );
    assert!(svg.contains("baseline"));
    assert!(svg.contains("Mean return"));
    assert!(svg.contains("generation"));

    let png = read_png(&written[1]);
    assert_eq!((png.width, png.height), CURVE_SIZE);
    assert_eq!(CURVE_SIZE, (900, 600));
}

#[test]
fn a_trajectory_plot_writes_an_svg_naming_every_path_and_an_800_by_800_png() {
    let dir = tempfile::tempdir().unwrap();
    let written = trajectories(&sample_map(), dir.path(), "traj").unwrap();
    expect_pair(&written, dir.path(), "traj");

    let svg = read_svg(&written[0]);
    assert!(svg.contains("robot-alpha"));
    assert!(svg.contains("robot-beta (goal not reached)"));
    assert!(svg.contains("goal"));
    assert!(svg.contains("start"));
    assert!(svg.contains("<polygon"), "obstacles are filled polygons");

    let png = read_png(&written[1]);
    assert_eq!((png.width, png.height), TRAJECTORY_SIZE);
    assert_eq!(TRAJECTORY_SIZE, (800, 800));
}

#[test]
fn no_temporary_files_are_left_behind_and_a_missing_folder_is_created() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("figures").join("run-1");
    learning_curve(&sample_curve(), &out, "curve").unwrap();
    trajectories(&sample_map(), &out, "traj").unwrap();
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(names, ["curve.png", "curve.svg", "traj.png", "traj.svg"]);
}

#[test]
fn rewriting_a_figure_replaces_the_old_files() {
    let dir = tempfile::tempdir().unwrap();
    let mut fig = sample_curve();
    learning_curve(&fig, dir.path(), "curve").unwrap();
    fig.series[1].name = "renamed".into();
    let written = learning_curve(&fig, dir.path(), "curve").unwrap();
    let svg = read_svg(&written[0]);
    assert!(svg.contains("renamed") && !svg.contains("baseline"));
}

#[test]
fn the_same_input_gives_byte_identical_files() {
    let dir = tempfile::tempdir().unwrap();
    let a = learning_curve(&sample_curve(), dir.path(), "a").unwrap();
    let b = learning_curve(&sample_curve(), dir.path(), "b").unwrap();
    let c = trajectories(&sample_map(), dir.path(), "c").unwrap();
    let d = trajectories(&sample_map(), dir.path(), "d").unwrap();
    for (x, y) in [
        (&a[0], &b[0]),
        (&a[1], &b[1]),
        (&c[0], &d[0]),
        (&c[1], &d[1]),
    ] {
        assert_eq!(std::fs::read(x).unwrap(), std::fs::read(y).unwrap());
    }
}

#[test]
fn a_curve_title_is_rendered_as_text_pixels_in_the_png_title_band() {
    let dir = tempfile::tempdir().unwrap();
    // Same layout (both have a title), very different amounts of ink.
    let titled = LearningCurve {
        title: "Mean return of every classifier system".into(),
        ..sample_curve()
    };
    let untitled = LearningCurve {
        title: ".".into(),
        ..sample_curve()
    };
    let with = read_png(&learning_curve(&titled, dir.path(), "with").unwrap()[1]);
    let without = read_png(&learning_curve(&untitled, dir.path(), "without").unwrap()[1]);
    let (w, wo) = (with.dark_pixels(0..45), without.dark_pixels(0..45));
    assert!(
        w > wo + 1000,
        "title band: {w} dark pixels with a long title, {wo} with \".\""
    );
}

#[test]
fn a_trajectory_title_is_rendered_as_text_pixels_in_the_png_title_band() {
    let dir = tempfile::tempdir().unwrap();
    let titled = TrajectoryPlot {
        title: "Paths of every robot in the arena".into(),
        ..sample_map()
    };
    let untitled = TrajectoryPlot {
        title: ".".into(),
        ..sample_map()
    };
    let with = read_png(&trajectories(&titled, dir.path(), "with").unwrap()[1]);
    let without = read_png(&trajectories(&untitled, dir.path(), "without").unwrap()[1]);
    let (w, wo) = (with.dark_pixels(0..45), without.dark_pixels(0..45));
    assert!(
        w > wo + 1000,
        "title band: {w} dark pixels with a long title, {wo} with \".\""
    );
}

#[test]
fn axis_labels_are_rendered_as_text_in_the_png() {
    let dir = tempfile::tempdir().unwrap();
    let labelled = sample_curve();
    let bare = LearningCurve {
        x_label: String::new(),
        ..sample_curve()
    };
    let with = read_png(&learning_curve(&labelled, dir.path(), "with").unwrap()[1]);
    let without = read_png(&learning_curve(&bare, dir.path(), "without").unwrap()[1]);
    let rows = CURVE_SIZE.1 - 40..CURVE_SIZE.1;
    assert!(with.dark_pixels(rows.clone()) > without.dark_pixels(rows) + 50);
}

#[test]
fn a_circle_stays_round_in_the_png_of_a_wide_arena() {
    let dir = tempfile::tempdir().unwrap();
    let fig = TrajectoryPlot {
        title: String::new(),
        bounds: (0.0, 0.0, 20.0, 5.0),
        obstacles: vec![MapShape::Circle {
            x: 10.0,
            y: 2.5,
            radius: 2.0,
        }],
        goal: None,
        starts: vec![],
        paths: vec![],
    };
    let png = read_png(&trajectories(&fig, dir.path(), "round").unwrap()[1]);
    // The widest row and the tallest column of the obstacle fill colour give
    // the circle's diameter in pixels (stray anti-aliased text pixels of the
    // same grey cannot outnumber them).
    let fill = |x, y| png.pixel(x, y) == (0xb4, 0xb4, 0xb4);
    let w = (0..png.height)
        .map(|y| (0..png.width).filter(|&x| fill(x, y)).count())
        .max()
        .unwrap() as f64;
    let h = (0..png.width)
        .map(|x| (0..png.height).filter(|&y| fill(x, y)).count())
        .max()
        .unwrap() as f64;
    assert!(w > 50.0, "the circle is drawn ({w} px wide)");
    assert!((w - h).abs() <= 3.0, "circle is {w} x {h} pixels");
}

#[test]
fn odd_curve_data_still_gives_valid_figures() {
    let nan = f64::NAN;
    let inf = f64::INFINITY;
    let cases: Vec<(&str, Vec<Series>)> = vec![
        ("no series", vec![]),
        ("empty series", vec![series("empty", &[], &[], Some(&[]))]),
        (
            "single point",
            vec![series("one", &[3.0], &[0.5], Some(&[0.1]))],
        ),
        (
            "all nan",
            vec![series("nan", &[nan, nan], &[nan, nan], Some(&[nan, nan]))],
        ),
        (
            "nan gaps",
            vec![series(
                "gaps",
                &[0.0, 1.0, 2.0, 3.0, 4.0, 5.0],
                &[0.0, nan, 2.0, 3.0, inf, 5.0],
                Some(&[0.1, 0.1, nan, 0.1, 0.1, -0.2]),
            )],
        ),
        (
            "constant",
            vec![series("flat", &[1.0, 1.0], &[7.0, 7.0], Some(&[0.0, 0.0]))],
        ),
        (
            "huge",
            vec![series("big", &[0.0, 1.0], &[-1e300, 1e300], None)],
        ),
        (
            "tiny",
            vec![series("small", &[0.0, 1e-12], &[1e-300, 2e-300], None)],
        ),
        (
            "many series",
            (0..13)
                .map(|i| series(&format!("s{i}"), &[0.0, 1.0], &[0.0, f64::from(i)], None))
                .collect(),
        ),
        ("unnamed", vec![series("", &[0.0, 1.0], &[0.0, 1.0], None)]),
    ];
    let dir = tempfile::tempdir().unwrap();
    for (i, (what, series)) in cases.into_iter().enumerate() {
        let fig = LearningCurve {
            title: what.into(),
            x_label: String::new(),
            y_label: String::new(),
            series,
        };
        let written = learning_curve(&fig, dir.path(), &format!("case{i}"))
            .unwrap_or_else(|e| panic!("{what}: {e}"));
        read_svg(&written[0]);
        assert_eq!(read_png(&written[1]).width, CURVE_SIZE.0, "{what}");
    }
}

#[test]
fn a_range_wider_than_f64_is_a_clear_error() {
    let fig = LearningCurve {
        series: vec![series("x", &[0.0, 1.0], &[-f64::MAX, f64::MAX], None)],
        ..LearningCurve::default()
    };
    let dir = tempfile::tempdir().unwrap();
    let err = learning_curve(&fig, dir.path(), "wide").unwrap_err();
    assert!(matches!(err, PlotError::RangeTooWide { .. }), "{err}");
}

#[test]
fn series_vectors_of_different_lengths_are_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    let mut fig = sample_curve();
    fig.series[0].mean.pop();
    let err = learning_curve(&fig, dir.path(), "bad").unwrap_err();
    assert!(
        matches!(&err, PlotError::LengthMismatch { series, field: "mean", expected: 20, found: 19 }
            if series == "XCS & friends"),
        "{err:?}"
    );
    let mut fig = sample_curve();
    fig.series[0].sd = Some(vec![0.1; 3]);
    let err = learning_curve(&fig, dir.path(), "bad").unwrap_err();
    assert!(matches!(err, PlotError::LengthMismatch { field: "sd", .. }));
    assert!(
        std::fs::read_dir(dir.path()).unwrap().next().is_none(),
        "nothing written"
    );
}

#[test]
fn unusable_stems_are_rejected() {
    let dir = tempfile::tempdir().unwrap();
    for stem in ["", "..", "a/b"] {
        let err = learning_curve(&sample_curve(), dir.path(), stem).unwrap_err();
        assert!(matches!(err, PlotError::InvalidStem(_)), "{stem:?}: {err}");
    }
}

#[test]
fn odd_trajectory_data_still_gives_valid_figures() {
    let nan = f64::NAN;
    let mut cases: Vec<(&str, TrajectoryPlot)> = vec![
        ("nothing", TrajectoryPlot::default()),
        (
            "zero width",
            TrajectoryPlot {
                bounds: (2.0, 0.0, 2.0, 10.0),
                ..sample_map()
            },
        ),
        (
            "a point arena",
            TrajectoryPlot {
                bounds: (3.0, 3.0, 3.0, 3.0),
                ..sample_map()
            },
        ),
    ];
    let mut odd = sample_map();
    odd.obstacles.push(MapShape::Circle {
        x: nan,
        y: 1.0,
        radius: 1.0,
    });
    odd.obstacles.push(MapShape::Rect {
        x: 5.0,
        y: 5.0,
        half_width: 0.0,
        half_height: -1.0,
        angle: 0.0,
    });
    odd.obstacles.push(MapShape::Wall {
        x1: 1.0,
        y1: 1.0,
        x2: 1.0,
        y2: 1.0,
    });
    odd.goal = Some((5.0, 5.0, 0.0));
    odd.starts.push((nan, 2.0));
    odd.paths.push(Path {
        label: "empty".into(),
        points: vec![],
        reached_goal: false,
    });
    odd.paths.push(Path {
        label: "single".into(),
        points: vec![(4.0, 4.0)],
        reached_goal: true,
    });
    odd.paths.push(Path {
        label: "holes".into(),
        points: vec![(1.0, 1.0), (nan, 2.0), (3.0, 3.0), (4.0, f64::INFINITY)],
        reached_goal: true,
    });
    odd.paths.push(Path {
        label: String::new(),
        points: vec![(100.0, 100.0), (-50.0, 3.0)],
        reached_goal: false,
    });
    for i in 0..12 {
        odd.paths.push(Path {
            label: format!("extra {i}"),
            points: vec![(0.0, f64::from(i) * 0.5), (10.0, f64::from(i) * 0.5)],
            reached_goal: i % 2 == 0,
        });
    }
    cases.push(("odd geometry", odd));
    cases.push((
        "goal only",
        TrajectoryPlot {
            goal: Some((nan, 1.0, 1.0)),
            ..TrajectoryPlot::default()
        },
    ));

    let dir = tempfile::tempdir().unwrap();
    for (i, (what, fig)) in cases.into_iter().enumerate() {
        let written = trajectories(&fig, dir.path(), &format!("case{i}"))
            .unwrap_or_else(|e| panic!("{what}: {e}"));
        let svg = read_svg(&written[0]);
        for p in &fig.paths {
            assert!(svg.contains(p.label.as_str()), "{what}: {}", p.label);
        }
        assert_eq!(read_png(&written[1]).width, TRAJECTORY_SIZE.0, "{what}");
    }
}

#[test]
fn non_finite_or_inverted_bounds_are_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    for bounds in [
        (0.0, 0.0, f64::NAN, 1.0),
        (0.0, f64::NEG_INFINITY, 1.0, 1.0),
        (5.0, 0.0, 1.0, 1.0),
    ] {
        let fig = TrajectoryPlot {
            bounds,
            ..sample_map()
        };
        let err = trajectories(&fig, dir.path(), "bad").unwrap_err();
        assert!(
            matches!(err, PlotError::InvalidBounds(_)),
            "{bounds:?}: {err}"
        );
    }
}
