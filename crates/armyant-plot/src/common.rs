//! Shared plumbing: font registration, palette, ranges, legend placement and
//! atomic file output.

use std::fs;
use std::io::Write;
use std::path::{Path as FsPath, PathBuf};
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use crate::PlotError;

/// The fixed series palette (Matplotlib's "tab10"), as `(r, g, b)`. Series and
/// paths take colours in order, cycling after ten.
pub const PALETTE: [(u8, u8, u8); 10] = [
    (0x1f, 0x77, 0xb4),
    (0xff, 0x7f, 0x0e),
    (0x2c, 0xa0, 0x2c),
    (0xd6, 0x27, 0x28),
    (0x94, 0x67, 0xbd),
    (0x8c, 0x56, 0x4b),
    (0xe3, 0x77, 0xc2),
    (0x7f, 0x7f, 0x7f),
    (0xbc, 0xbd, 0x22),
    (0x17, 0xbe, 0xcf),
];

/// Font family every text element uses; registered with the embedded DejaVu
/// Sans by [`ensure_font`].
pub(crate) const FONT: &str = "sans-serif";

/// The palette colour for series number `i`.
pub(crate) fn colour(i: usize) -> RGBColor {
    let (r, g, b) = PALETTE[i % PALETTE.len()];
    RGBColor(r, g, b)
}

/// Registers DejaVu Sans (regular and bold) as the `sans-serif` family, once per
/// process.
pub(crate) fn ensure_font() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            let fonts: [(FontStyle, &'static [u8]); 2] = [
                (FontStyle::Normal, dejavu::sans::regular()),
                (FontStyle::Bold, dejavu::sans::bold()),
            ];
            for (style, bytes) in fonts {
                plotters::style::register_font(FONT, style, bytes)
                    .map_err(|_| format!("DejaVu Sans ({}) is not a valid font", style.as_str()))?;
            }
            Ok(())
        })
        .clone()
        .map_err(PlotError::Font)
}

/// Turns any plotting-library error into a [`PlotError::Draw`].
pub(crate) fn draw_err<E: std::fmt::Display>(e: E) -> PlotError {
    PlotError::Draw(e.to_string())
}

/// A figure that can be drawn onto any plotters backend.
pub(crate) trait Figure {
    /// Draws the whole figure onto `root`, which is already filled white.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError>;
}

/// Renders `figure` as SVG and PNG of the given size and writes
/// `dir/stem.svg` and `dir/stem.png` (each via a `.tmp` file and a rename).
pub(crate) fn write_figure<F: Figure>(
    dir: &FsPath,
    stem: &str,
    size: (u32, u32),
    figure: &F,
) -> Result<Vec<PathBuf>, PlotError> {
    check_stem(stem)?;
    ensure_font()?;

    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        figure.draw(&root)?;
        root.present().map_err(draw_err)?;
    }

    let (w, h) = size;
    let mut rgb = vec![0u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        figure.draw(&root)?;
        root.present().map_err(draw_err)?;
    }
    let png = encode_png(&rgb, size)?;

    fs::create_dir_all(dir).map_err(|source| PlotError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let svg_path = dir.join(format!("{stem}.svg"));
    let png_path = dir.join(format!("{stem}.png"));
    write_atomically(&svg_path, svg.as_bytes())?;
    write_atomically(&png_path, &png)?;
    Ok(vec![svg_path, png_path])
}

fn check_stem(stem: &str) -> Result<(), PlotError> {
    let bad = stem.is_empty()
        || stem == "."
        || stem == ".."
        || stem.contains(['/', '\\', '\0'])
        || stem.trim() != stem;
    if bad {
        Err(PlotError::InvalidStem(stem.to_string()))
    } else {
        Ok(())
    }
}

fn encode_png(rgb: &[u8], (w, h): (u32, u32)) -> Result<Vec<u8>, PlotError> {
    let mut out = Vec::new();
    let mut encoder = png::Encoder::new(&mut out, w, h);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder
        .write_header()
        .map_err(|e| PlotError::Png(e.to_string()))?;
    writer
        .write_image_data(rgb)
        .map_err(|e| PlotError::Png(e.to_string()))?;
    writer.finish().map_err(|e| PlotError::Png(e.to_string()))?;
    Ok(out)
}

/// Writes `bytes` to `path.tmp`, then renames it over `path`.
fn write_atomically(path: &FsPath, bytes: &[u8]) -> Result<(), PlotError> {
    let mut tmp_name = path.as_os_str().to_owned();
    tmp_name.push(".tmp");
    let tmp = PathBuf::from(tmp_name);
    let io = |path: &FsPath| {
        let path = path.to_path_buf();
        move |source| PlotError::Io { path, source }
    };
    let result = fs::File::create(&tmp)
        .and_then(|mut f| {
            f.write_all(bytes)?;
            f.sync_all()
        })
        .map_err(io(&tmp))
        .and_then(|()| fs::rename(&tmp, path).map_err(io(path)));
    if result.is_err() {
        // Best effort: do not leave a stray temporary file behind.
        let _ = fs::remove_file(&tmp);
    }
    result
}

/// Builds the plain Cartesian chart the map-style figures share: 20 px margin,
/// a caption of `title` at `caption_size`, 40/50 px label areas over
/// `x` × `y`, and a mesh with the given axis descriptions at 14 pt.
pub(crate) fn plain_chart<'a, DB: DrawingBackend>(
    root: &'a DrawingArea<DB, Shift>,
    title: &str,
    caption_size: u32,
    (x, y): ((f64, f64), (f64, f64)),
    (x_desc, y_desc): (&str, &str),
) -> Result<ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>, PlotError> {
    let mut chart = ChartBuilder::on(root)
        .margin(20)
        .caption(title, (FONT, caption_size).into_font())
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
        .map_err(draw_err)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style((FONT, 14))
        .draw()
        .map_err(draw_err)?;
    Ok(chart)
}

/// A chart over `f64` × `f64`.
pub(crate) type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The mesh of the data figures (curves, time lines): labels at 16 pt, axis
/// descriptions at 18 pt, faint grid lines; the caller adds its labels and
/// draws it.
pub(crate) fn data_mesh<'m, 'a, DB: DrawingBackend>(
    chart: &'m mut Chart<'a, DB>,
) -> plotters::chart::MeshStyle<'a, 'm, RangedCoordf64, RangedCoordf64, DB> {
    let mut mesh = chart.configure_mesh();
    mesh.label_style((FONT, 16))
        .axis_desc_style((FONT, 18))
        .bold_line_style(BLACK.mix(0.12))
        .light_line_style(BLACK.mix(0.04));
    mesh
}

/// Draws the legend of `chart`'s labelled series at `position`: labels at
/// `font_size`, a 12 px margin, a translucent white box with a grey border.
pub(crate) fn draw_legend<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    position: SeriesLabelPosition,
    font_size: u32,
) -> Result<(), PlotError> {
    chart
        .configure_series_labels()
        .position(position)
        .margin(12)
        .label_font((FONT, font_size))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .draw()
        .map_err(draw_err)
}

/// Equal aspect for a figure of pixel `size` drawn by [`plain_chart`]: widens
/// the narrower of the ranges `x`, `y` (about its centre) to the plotting
/// area's proportions.
pub(crate) fn equal_aspect_ranges(
    mut x: (f64, f64),
    mut y: (f64, f64),
    size: (u32, u32),
) -> ((f64, f64), (f64, f64)) {
    let aspect = (size.0 - 70) as f64 / (size.1 - 100) as f64;
    let (w, h) = (x.1 - x.0, y.1 - y.0);
    if w / h < aspect {
        let extra = 0.5 * (h * aspect - w);
        x = (x.0 - extra, x.1 + extra);
    } else {
        let extra = 0.5 * (w / aspect - h);
        y = (y.0 - extra, y.1 + extra);
    }
    (x, y)
}

/// Smallest and largest finite value, if any.
pub(crate) fn finite_extent(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// Turns an optional extent into a drawable axis range: missing → `0..1`, zero
/// width → widened around the value, and `pad` (a fraction of the width) added
/// on both sides.
pub(crate) fn axis_range(extent: Option<(f64, f64)>, pad: f64) -> Result<(f64, f64), PlotError> {
    let (lo, hi) = match extent {
        None => return Ok((0.0, 1.0)),
        Some(e) => e,
    };
    let width = hi - lo;
    if !width.is_finite() {
        return Err(PlotError::RangeTooWide { min: lo, max: hi });
    }
    if width <= f64::EPSILON * lo.abs().max(hi.abs()) {
        let half = if lo == 0.0 { 1.0 } else { lo.abs() * 0.1 };
        return Ok((lo - half, hi + half));
    }
    let (a, b) = (lo - pad * width, hi + pad * width);
    if a.is_finite() && b.is_finite() {
        Ok((a, b))
    } else {
        Ok((lo, hi))
    }
}

/// Splits a point sequence into maximal runs of finite points.
pub(crate) fn finite_runs(points: impl IntoIterator<Item = (f64, f64)>) -> Vec<Vec<(f64, f64)>> {
    let mut runs = Vec::new();
    let mut run = Vec::new();
    for p in points {
        if p.0.is_finite() && p.1.is_finite() {
            run.push(p);
        } else if !run.is_empty() {
            runs.push(std::mem::take(&mut run));
        }
    }
    if !run.is_empty() {
        runs.push(run);
    }
    runs
}

/// Picks the plot corner holding the fewest of `points` (ties broken in the
/// order upper right, upper left, lower right, lower left), for the legend.
pub(crate) fn legend_corner(
    points: impl IntoIterator<Item = (f64, f64)>,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
    corner_width: f64,
    corner_height: f64,
) -> SeriesLabelPosition {
    let wx = (x1 - x0) * corner_width;
    let wy = (y1 - y0) * corner_height;
    let mut counts = [0usize; 4];
    for (x, y) in points {
        if !(x.is_finite() && y.is_finite()) {
            continue;
        }
        let right = x >= x1 - wx;
        let left = x <= x0 + wx;
        let upper = y >= y1 - wy;
        let lower = y <= y0 + wy;
        counts[0] += usize::from(upper && right);
        counts[1] += usize::from(upper && left);
        counts[2] += usize::from(lower && right);
        counts[3] += usize::from(lower && left);
    }
    let best = (0..4).min_by_key(|&i| (counts[i], i)).unwrap_or(0);
    match best {
        0 => SeriesLabelPosition::UpperRight,
        1 => SeriesLabelPosition::UpperLeft,
        2 => SeriesLabelPosition::LowerRight,
        _ => SeriesLabelPosition::LowerLeft,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finite_runs_break_at_nan_and_drop_empty_runs() {
        let nan = f64::NAN;
        let runs = finite_runs([(nan, 0.0), (0.0, 0.0), (1.0, 1.0), (2.0, nan), (3.0, 3.0)]);
        assert_eq!(runs, vec![vec![(0.0, 0.0), (1.0, 1.0)], vec![(3.0, 3.0)]]);
    }

    #[test]
    fn axis_range_widens_a_single_value_and_defaults_when_empty() {
        assert_eq!(axis_range(None, 0.05).unwrap(), (0.0, 1.0));
        assert_eq!(axis_range(Some((0.0, 0.0)), 0.05).unwrap(), (-1.0, 1.0));
        let (lo, hi) = axis_range(Some((5.0, 5.0)), 0.05).unwrap();
        assert!(lo < 5.0 && hi > 5.0);
    }

    #[test]
    fn axis_range_rejects_a_width_that_overflows() {
        assert!(matches!(
            axis_range(Some((-f64::MAX, f64::MAX)), 0.05),
            Err(PlotError::RangeTooWide { .. })
        ));
    }

    #[test]
    fn stems_with_separators_or_nothing_are_rejected() {
        for stem in ["", ".", "..", "a/b", "a\\b", " x"] {
            assert!(check_stem(stem).is_err(), "{stem:?}");
        }
        assert!(check_stem("fig-4_traj").is_ok());
    }
}
